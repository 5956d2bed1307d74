//! The FMUs as a Windows or Linux FMI tool sees them: the C master `tests/c_master/` (master.c
//! with its FMI 2.0 and FMI 3.0 slaves) runs the closed loop (20000 steps of 2 ms, built-in
//! reference) for all four laws on the reduced and the nonlinear plant, compiled with gcc and
//! loading the Linux binaries, and compiled with mingw-w64 and run under Wine loading the Windows
//! ones, in three modes: both FMUs in FMI 2.0 Co-Simulation, both in FMI 3.0 Co-Simulation, and
//! the controller in FMI 3.0 Scheduled Execution (one activation of its clock per step) with the
//! plant in FMI 3.0 Co-Simulation. Every run prints every output with `%.17g`: the texts must be
//! equal, byte for byte, across the platforms and across the modes. The FMI 3.0 modes run a
//! third time on aarch64 Linux: the master cross-compiled by zig, run by `qemu-aarch64`, loading
//! the FMI 3.0 archives' aarch64-linux binaries.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

const SOURCES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/c_master");
/// The master's translation units (beside them master.h and the FMI 3.0 headers in fmi3/).
const MASTER: [&str; 3] = ["master.c", "fmi2.c", "fmi3.c"];
const PAIRS: [&str; 8] = ["1:1", "2:1", "3:1", "4:1", "1:2", "2:2", "3:2", "4:2"];
const STEPS: usize = 20000;

/// The master's modes, with the folders (below the work folder) of the controller and the plant.
const FMI2: (&str, &str, &str) = ("fmi2", "fmi2/controller", "fmi2/plant");
const FMI3: (&str, &str, &str) = ("fmi3", "fmi3/controller", "fmi3/plant");
const FMI3_SE: (&str, &str, &str) = ("fmi3-se", "fmi3/controller_clocked", "fmi3/plant");

fn succeed(command: &mut Command) -> Output {
    let shown = format!("{command:?}");
    let out = command
        .output()
        .unwrap_or_else(|e| panic!("{shown}: {e} (`cargo xtask setup` installs it)"));
    assert!(
        out.status.success(),
        "{shown} failed with {}:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn extract(fmu: &Path, into: &Path) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let path = into.join(entry.enclosed_name().unwrap());
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        std::fs::write(path, bytes).unwrap();
    }
    std::fs::create_dir_all(into.join("resources")).unwrap();
}

/// A work folder below target/ holding the FMUs extracted, the masters and the stand-in DLL.
fn work_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"));
    let dir = target.join("c-master-test");
    let run = dir.join(format!("run-{}", std::process::id()));
    std::fs::create_dir_all(&run).unwrap();
    for (fmu, folder) in [
        ("tsmcspo", FMI2.1),
        ("hydraulic_servo", FMI2.2),
        ("fmi3/tsmcspo", FMI3.1),
        ("fmi3/hydraulic_servo", FMI3.2),
        ("fmi3/tsmcspo_clocked", FMI3_SE.1),
    ] {
        extract(&devtools::paths::portable_fmu(fmu), &run.join(folder));
    }
    run
}

/// Builds the master for Linux (gcc) and for Windows (mingw-w64, static: the executable needs
/// no mingw runtime DLL either), and the stand-in bcryptprimitives.dll.
fn build(run: &Path) {
    let sources: Vec<PathBuf> = MASTER.iter().map(|f| Path::new(SOURCES).join(f)).collect();
    succeed(
        Command::new("gcc")
            .args(["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-o"])
            .arg(run.join("c_master"))
            .args(&sources)
            .arg("-ldl"),
    );
    succeed(
        Command::new("x86_64-w64-mingw32-gcc")
            .args(["-O2", "-Wall", "-Wextra", "-Werror", "-static", "-o"])
            .arg(run.join("c_master.exe"))
            .args(&sources),
    );
    // aarch64 Linux, glibc 2.17 as the FMUs, with the zig the set-up puts in the venv.
    succeed(
        Command::new(Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python"))
            .args(["-m", "ziglang", "cc", "-target", "aarch64-linux-gnu.2.17"])
            .args(["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-o"])
            .arg(run.join("c_master_aarch64"))
            .args(&sources)
            .arg("-ldl"),
    );
    // Wine 8 lacks bcryptprimitives.dll; Windows loads the one beside the executable first.
    succeed(
        Command::new("x86_64-w64-mingw32-gcc")
            .args(["-O2", "-Wall", "-Werror", "-shared", "-o"])
            .arg(run.join("bcryptprimitives.dll"))
            .arg(Path::new(SOURCES).join("bcryptprimitives.c"))
            .arg("-ladvapi32"),
    );
}

/// The stdout of one mode on Linux and under Wine. The cost of a step on each platform is
/// printed (a benchmark, not asserted).
fn run_mode(run: &Path, (mode, controller, plant): (&str, &str, &str)) -> [String; 2] {
    let linux = succeed(
        Command::new(run.join("c_master"))
            .current_dir(run)
            .args([mode, controller, plant])
            .args(PAIRS),
    );
    let windows = succeed(
        Command::new("wine")
            .current_dir(run)
            .env("WINEPREFIX", run.parent().unwrap().join("wineprefix"))
            .env("WINEDEBUG", "-all")
            // No Mono or Gecko installer dialogs when the prefix is made; no display needed.
            .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
            .env_remove("DISPLAY")
            .args(["c_master.exe", mode, controller, plant])
            .args(PAIRS),
    );
    eprint!("{}", String::from_utf8_lossy(&linux.stderr));
    for line in String::from_utf8_lossy(&windows.stderr).lines() {
        if line.starts_with("timing") {
            eprintln!("{line} (under Wine)");
        }
    }
    [linux.stdout, windows.stdout].map(|text| String::from_utf8(text).unwrap())
}

/// The stdout of one mode on aarch64 Linux, under qemu-user with Debian's arm64 glibc.
fn run_mode_aarch64(run: &Path, (mode, controller, plant): (&str, &str, &str)) -> String {
    let out = succeed(
        Command::new("qemu-aarch64")
            .current_dir(run)
            .args(["-L", "/usr/aarch64-linux-gnu"])
            .arg(run.join("c_master_aarch64"))
            .args([mode, controller, plant])
            .args(PAIRS),
    );
    for line in String::from_utf8_lossy(&out.stderr).lines() {
        if line.starts_with("timing") {
            eprintln!("{line} (aarch64 under qemu-user)");
        }
    }
    String::from_utf8(out.stdout).unwrap()
}

/// The outputs of every mode, [Linux, Windows] each, and the FMI 3.0 ones on aarch64 Linux;
/// computed once for the tests below.
struct Runs {
    fmi2: [String; 2],
    fmi3: [String; 2],
    fmi3_se: [String; 2],
    fmi3_aarch64: String,
    fmi3_se_aarch64: String,
}

fn runs() -> &'static Runs {
    // A failure is kept, so that the other tests report it instead of building and running
    // everything again.
    static RUNS: OnceLock<Result<Runs, String>> = OnceLock::new();
    let runs = RUNS.get_or_init(|| {
        std::panic::catch_unwind(|| {
            let run = work_dir();
            build(&run);
            // The emulated aarch64 runs beside the Linux and Wine ones: each is one process
            // that waits for nothing, and this test binary would otherwise hold one core.
            let runs = std::thread::scope(|s| {
                let aarch64 = s.spawn(|| run_mode_aarch64(&run, FMI3));
                let aarch64_se = s.spawn(|| run_mode_aarch64(&run, FMI3_SE));
                let native = [FMI2, FMI3, FMI3_SE].map(|mode| run_mode(&run, mode));
                let joined = |h: std::thread::ScopedJoinHandle<'_, String>| {
                    h.join()
                        .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
                };
                let [fmi2, fmi3, fmi3_se] = native;
                Runs {
                    fmi2,
                    fmi3,
                    fmi3_se,
                    fmi3_aarch64: joined(aarch64),
                    fmi3_se_aarch64: joined(aarch64_se),
                }
            });
            std::fs::remove_dir_all(&run).ok();
            runs
        })
        .map_err(|panic| {
            let text = panic.downcast_ref::<String>().cloned();
            text.or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default()
        })
    });
    runs.as_ref()
        .unwrap_or_else(|e| panic!("building or running the C master failed: {e}"))
}

/// The master's stdout: per pair a heading and STEPS rows of four numbers.
fn sections(text: &str) -> Vec<(String, Vec<[f64; 4]>)> {
    let mut out: Vec<(String, Vec<[f64; 4]>)> = Vec::new();
    for line in text.lines() {
        if let Some(heading) = line.strip_prefix("# ") {
            out.push((heading.to_string(), Vec::new()));
        } else {
            let values: Vec<f64> = line.split(' ').map(|v| v.parse().unwrap()).collect();
            out.last_mut().unwrap().1.push(values.try_into().unwrap());
        }
    }
    out
}

/// `actual` is `expected`, loop by loop (naming the first row that differs) and byte for byte.
fn assert_same_bits(expected: &str, actual: &str, what: &str) {
    let (expected_runs, actual_runs) = (sections(expected), sections(actual));
    assert_eq!(expected_runs.len(), actual_runs.len(), "{what}");
    for (e, a) in expected_runs.iter().zip(&actual_runs) {
        assert_eq!(e.0, a.0, "{what}");
        if e != a {
            let first = e.1.iter().zip(&a.1).position(|(x, y)| x != y);
            panic!("{}: {what} differs from row {first:?} on", e.0);
        }
    }
    assert_eq!(expected, actual, "{what}");
}

#[test]
fn linux64_and_win64_give_the_same_bits_in_a_c_master() {
    let [linux_text, windows_text] = &runs().fmi2;
    let linux_runs = sections(linux_text);
    assert_eq!(linux_runs.len(), PAIRS.len());
    for ((heading, rows), pair) in linux_runs.iter().zip(PAIRS) {
        let (law, model) = pair.split_once(':').unwrap();
        assert_eq!(*heading, format!("controller={law} model={model}"));
        assert_eq!(rows.len(), STEPS, "{heading}");
        assert!(rows.iter().flatten().all(|v| v.is_finite()), "{heading}");
        // Every loop holds the reference's final 15° at 40 s within 1° (SMC on the nonlinear
        // plant, the worst, is 0.8° off: the paper's point about SMC).
        let theta_end = rows[STEPS - 1][0];
        eprintln!(
            "{heading}: θ(40 s) − 15° = {:.4}°",
            theta_end.to_degrees() - 15.0
        );
        assert!(
            (theta_end - 15f64.to_radians()).abs() < 1f64.to_radians(),
            "{heading}: θ(40 s) = {theta_end}"
        );
    }
    // The laws and plants differ, so the comparisons compare eight different loops.
    for i in 0..PAIRS.len() {
        for j in 0..i {
            assert_ne!(
                linux_runs[i].1, linux_runs[j].1,
                "{} and {}",
                PAIRS[i], PAIRS[j]
            );
        }
    }
    assert_same_bits(linux_text, windows_text, "FMI 2.0: win64 against linux64");
}

/// Both platforms' outputs of an FMI 3.0 mode are the FMI 2.0 ones, and each other's.
fn assert_fmi2_bits(mode: &str, [linux, windows]: &[String; 2]) {
    let fmi2 = &runs().fmi2;
    assert_same_bits(
        &fmi2[0],
        linux,
        &format!("{mode} against FMI 2.0 CS, on Linux"),
    );
    assert_same_bits(
        &fmi2[1],
        windows,
        &format!("{mode} against FMI 2.0 CS, under Wine"),
    );
    let platforms = "x86_64-windows against x86_64-linux";
    assert_same_bits(linux, windows, &format!("{mode}: {platforms}"));
}

#[test]
fn fmi3_co_simulation_gives_the_fmi2_bits_natively_and_under_wine() {
    assert_fmi2_bits("FMI 3.0 CS", &runs().fmi3);
}

#[test]
fn fmi3_scheduled_execution_gives_the_fmi2_bits_natively_and_under_wine() {
    assert_fmi2_bits("FMI 3.0 SE", &runs().fmi3_se);
}

#[test]
fn fmi3_on_aarch64_linux_gives_the_x86_64_bits() {
    let r = runs();
    assert_same_bits(
        &r.fmi3[0],
        &r.fmi3_aarch64,
        "FMI 3.0 CS: aarch64-linux against x86_64-linux",
    );
    assert_same_bits(
        &r.fmi3_se[0],
        &r.fmi3_se_aarch64,
        "FMI 3.0 SE: aarch64-linux against x86_64-linux",
    );
}

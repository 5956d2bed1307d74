//! `cargo xtask <task>`: the project's developer tasks; `cargo xtask <task> --help` prints what a
//! task does and takes, and builds nothing (`HELP` is the list).

mod bench;
mod demo;
mod embedded;
mod fresh;
mod pack;
mod pack3;
mod setup;
mod ssp;
mod study;
mod tune;
mod wheel;

use std::process::ExitCode;

type Result<T = ()> = std::result::Result<T, Box<dyn std::error::Error>>;

/// Each task and its help: what it does and what it takes. `cargo xtask --help` prints the list,
/// `cargo xtask <task> --help` the one entry, both before anything is built.
const HELP: &[(&str, &str)] = &[
    (
        "fmu",
        "cargo xtask fmu [--host]
  Builds the FMUs in release mode and packs them with the SSP archives of their systems.
  Without --host: every platform (linux64 and win64 at glibc 2.17, aarch64-linux in FMI 3.0),
  the portable FMUs that ship, into target/fmu/ (*.fmu FMI 2.0, fmi3/*.fmu FMI 3.0,
  hydraulic_servo_tsmcspo.ssp the loop, hydraulic_servo_split.ssp the plant as valve +
  cylinder, hydraulic_servo_split_tsmcspo.ssp the loop on the split plant).
  --host: this host's binary only (a plain cargo build --release, quicker), into
  target/fmu-host/ with the same layout; target/fmu/ is left as it was.",
    ),
    (
        "embedded",
        "cargo xtask embedded
  The controller core on a Cortex-M4F: builds its C library and the test firmware for
  thumbv7em-none-eabihf, replays the FMU's closed loop in QEMU (u bit for bit), measures it.",
    ),
    (
        "setup",
        "cargo xtask setup
  Installs what the builds and tests need on a fresh machine (apt-get when root): the .venv
  (fmu-test/requirements.txt, with zig and cargo-zigbuild), libclang for the fmi crate's bindgen,
  the cross toolchains (mingw-w64, Debian's rustc-web), Wine, qemu, the SSP masters, the
  Cortex-M toolchain.",
    ),
    (
        "test",
        "cargo xtask test
  Runs setup, then every test (cargo test, clippy, fmt, rustdoc, pytest), the demo and every
  benchmark as `bench --quick` runs them, and prints the wall time of each phase.",
    ),
    (
        "bench",
        "cargo xtask bench [--quick]
  Every benchmark of benches/README.md, as its table shows it (the numbers are printed, not judged).
  --quick runs the Python ones with --quick: the same commands without their longest measurements
  (the robust tune, the 10-plant tune, the wheel's [studies] install), as cargo xtask test does.",
    ),
    (
        "demo",
        "cargo xtask demo [--fmu-dir DIR] [--out DIR] [--no-plots]
  The paper's closed loop end to end: packs this host's FMUs (as fmu --host, into
  target/fmu-host/), runs `closed-loop demo` on them (Section 4's Table 2, Section 5's analogue,
  Figure 2) and draws the plots. --fmu-dir runs the FMUs of another folder (e.g. target/fmu).",
    ),
    (
        "identify",
        "cargo xtask identify PLANT [--param NAME=VALUE ...] [--model N]
                      [--amplitude A] [--offset U0] [--kp KP] [--duration S] [--out DIR]
  J1, D1 (D1_retract, the dead band) of eq. 32 for any plant, and the controller's recommended
  parameters (DIR/identified.txt, DIR/controller.ssv). Packs this host's FMUs (target/fmu-host/),
  then runs `closed-loop identify`. PLANT is
    --ssd FILE.ssd                         connections and parameters from an SSP description, or
    --plant PATH [--input NAME[:GAIN[:OFFSET]] --position NAME[:GAIN] [--velocity NAME[:GAIN]]]
        PATH an FMU (.fmu) or an SSP system (.ssp, .ssd, or a folder with SystemStructure.ssd);
  with, for a system: [--amplifier CARD.fmu --coils A,B] (a two-coil valve's amplifier card
  between the command and the coils), [--substeps N] (components step N times per step),
  [--step H] (the communication step, default 0.002 s).
  `cargo run -p closed-loop -- identify --help` describes every option.",
    ),
    (
        "loop",
        "cargo xtask loop PLANT [--controller-params FILE.ssv] [--reference-csv FILE.csv] [--law LAW]
                  [--t-end T] [--fmu-dir DIR] [--out DIR] [--no-plots] (and identify's options)
  The closed loop on any plant through a mapping, with the demo's metrics and plot; PLANT as for
  identify, which runs first without --controller-params. Packs this host's FMUs
  (target/fmu-host/, the controller unless --fmu-dir names another folder), then runs
  `closed-loop loop`. `cargo run -p closed-loop -- loop --help` describes every option.",
    ),
    ("study", study::USAGE),
    ("tune", tune::USAGE),
    (
        "wheel",
        "cargo xtask wheel
  The Python wheel target/wheels/tsmcspo_fmu-<version>-<tags>.whl (maturin, glibc 2.17): packs
  the portable FMUs (as cargo xtask fmu), builds the master's binaries, and puts them with the
  Python API tsmcspo_fmu and the study runner into one wheel (docs/python.md).",
    ),
];

/// The list of tasks, or the help of `task` when it is one.
fn help(task: Option<&str>) -> String {
    if let Some((_, text)) = HELP.iter().find(|(name, _)| Some(*name) == task) {
        return text.to_string();
    }
    let mut text = String::from(
        "usage: cargo xtask <task> [ARGS]; cargo xtask <task> --help prints the task's help\n",
    );
    for (_, entry) in HELP {
        // Each task's first line, its synopsis.
        text.push('\n');
        let synopsis = entry.lines().next().unwrap_or_default();
        text.push_str(synopsis.trim_start_matches("usage: "));
    }
    text
}

fn is_help(arg: &str) -> bool {
    arg == "--help" || arg == "-h"
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let task = args.first().map(String::as_str);
    // A task's help is printed before the task builds anything; a task without an entry in
    // HELP reads its own arguments.
    let task_has_help = task.is_some_and(|t| HELP.iter().any(|(name, _)| *name == t));
    if task.is_none_or(is_help) || (task_has_help && args[1..].iter().any(|a| is_help(a))) {
        println!("{}", help(task.filter(|t| !is_help(t))));
        return ExitCode::SUCCESS;
    }
    let result = match task {
        Some("fmu") => match args[1..].iter().map(String::as_str).collect::<Vec<_>>()[..] {
            [] => ssp::pack_with_systems(pack::Scope::AllPlatforms),
            ["--host"] => ssp::pack_with_systems(pack::Scope::HostOnly),
            _ => Err(help(Some("fmu")).into()),
        },
        Some("setup") => setup::setup(),
        Some("embedded") => embedded::embedded(),
        Some("demo") => demo::demo(&args[1..]),
        Some("identify") => demo::identify(&args[1..]),
        Some("loop") => demo::plant_loop(&args[1..]),
        Some("test") => setup::run_all_tests(),
        Some("bench") => match args[1..].iter().map(String::as_str).collect::<Vec<_>>()[..] {
            [] => bench::bench(false),
            [bench::QUICK] => bench::bench(true),
            _ => Err(help(Some("bench")).into()),
        },
        Some("study") => study::study(&args[1..]),
        Some("tune") => tune::tune(&args[1..]),
        Some("wheel") if args.len() == 1 => wheel::wheel(),
        _ => Err(help(None).into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_task_has_a_help_that_starts_with_its_synopsis_and_the_list_names_them_all() {
        let list = help(None);
        for (name, text) in HELP {
            let synopsis = text.lines().next().unwrap_or_default();
            let command = format!("cargo xtask {name}");
            assert!(
                synopsis.trim_start_matches("usage: ").starts_with(&command),
                "{synopsis}"
            );
            assert!(list.contains(&format!("\n{command}")), "{list}");
            assert_eq!(help(Some(name)), *text);
        }
        assert_eq!(help(Some("no-such-task")), list);
    }
}

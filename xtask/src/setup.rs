//! What the builds and tests need, made sure of on a fresh machine (`cargo xtask setup`; `test`,
//! `demo` and `fmu` do the parts they need first):
//!
//! - libclang for the `fmi` crate's bindgen (Rust integration tests, native master): found where
//!   bindgen looks, else the PyPI wheel `libclang` in the venv, used through `LIBCLANG_PATH` (no
//!   root needed);
//! - a Python venv in `.venv` (`fmu-test/requirements.txt`: fmpy, pytest, numpy, scipy,
//!   matplotlib, Dask, pythonfmu, cargo-zigbuild with ziglang, the linker it uses, and maturin,
//!   which packs the Python wheel);
//! - linux64 for glibc 2.17: `cargo-zigbuild` and zig from the venv;
//! - win64: the `x86_64-pc-windows-gnu` standard library (rustup's target when installed, else
//!   Debian's `rustc-web` + `rust-web-src`, built with `-Z build-std`) and the mingw-w64 linker;
//! - for the tests of the win64 binaries: Wine;
//! - for the tests in the SSP masters OSP libcosim and Ecos (`libcosimpy`, `ecospy` in the venv):
//!   Debian's `libtbb12`, which Ecos's library links against;
//! - aarch64-linux (FMI 3.0): Debian's rustc-web with `-Z build-std`, zig; its test runs under
//!   `qemu-aarch64` (qemu-user, libc6-arm64-cross);
//! - the Cortex-M firmware (`cargo xtask embedded`): binutils-arm-none-eabi, qemu-system-arm.
//!
//! Debian packages are installed with apt-get when running as root, else named in a clear error.

use crate::Result;
use crate::pack::workspace_root;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The wheel whose `clang/native/libclang.so` bindgen loads when the system has no libclang.
const LIBCLANG_WHEEL: &str = "libclang==18.1.1";
pub const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";
pub const WINDOWS_TARGET: &str = "x86_64-pc-windows-gnu";
/// Debian's `rustc-web`: a rustc with the standard library's sources (`rust-web-src`) beside it.
pub const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
const DEBIAN_RUST_SOURCES: &str = "/usr/lib/rustlib/src/rust/library/std";

pub fn run(command: &mut Command) -> Result {
    let shown = format!("{command:?}");
    println!("xtask: running {shown}");
    let status = command.status()?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{shown} failed with {status}").into())
    }
}

pub fn cargo() -> Command {
    let mut command = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    command.current_dir(workspace_root());
    command
}

/// `program args` runs and succeeds (the program is installed).
fn runs(program: &str, args: &[&str]) -> bool {
    Command::new(program)
        .args(args)
        .output()
        .is_ok_and(|o| o.status.success())
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

/// Installs Debian packages (`why` says what for) with apt-get when root, else fails naming them.
fn apt_install(packages: &[&str], why: &str) -> Result {
    if packages.is_empty() {
        return Ok(());
    }
    let list = packages.join(" ");
    if !is_root() {
        return Err(format!(
            "{why} needs the Debian packages {list}: install them with \
`sudo apt-get install --no-install-recommends {list}` (or the equivalents of your distribution) \
and run the command again"
        )
        .into());
    }
    println!("xtask: installing {list} ({why})");
    // Wait for another apt (unattended-upgrades on a fresh machine, a second build) instead of
    // failing at once on its lock.
    let wait_for_lock = ["-o", "DPkg::Lock::Timeout=600"];
    run(Command::new("apt-get")
        .args(wait_for_lock)
        .args(["update", "-qq"]))?;
    run(Command::new("apt-get")
        .env("DEBIAN_FRONTEND", "noninteractive")
        .args(wait_for_lock)
        .args(["install", "-y", "-qq", "--no-install-recommends"])
        .args(packages))
}

// ---- libclang ------------------------------------------------------------------------------

/// A file name bindgen (clang-sys) takes for libclang: `libclang.so`, `libclang-<version>.so`,
/// `libclang.so.<version>`, `libclang-<version>.so.<version>`. Not `libclang-cpp.so.14`, which
/// Debian installs without libclang (the C++ library, useless to bindgen).
pub fn is_bindgen_libclang(file_name: &str) -> bool {
    let versioned = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_digit() || c == '.');
    if file_name == "libclang.so" {
        return true;
    }
    if let Some(version) = file_name.strip_prefix("libclang.so.") {
        return versioned(version);
    }
    let Some(rest) = file_name.strip_prefix("libclang-") else {
        return false;
    };
    match rest.split_once(".so") {
        Some((version, "")) => versioned(version),
        Some((version, tail)) => {
            versioned(version) && tail.strip_prefix('.').is_some_and(versioned)
        }
        None => false,
    }
}

/// The first of `dirs` holding a libclang bindgen takes.
pub fn find_libclang(dirs: &[PathBuf]) -> Option<PathBuf> {
    dirs.iter()
        .find(|dir| {
            std::fs::read_dir(dir).is_ok_and(|entries| {
                entries
                    .filter_map(|e| e.ok())
                    .any(|e| is_bindgen_libclang(&e.file_name().to_string_lossy()))
            })
        })
        .cloned()
}

/// Where bindgen finds a system libclang on Linux (Debian keeps it in /usr/lib/llvm-N/lib).
fn system_library_dirs() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = [
        "/usr/lib",
        "/usr/lib/x86_64-linux-gnu",
        "/usr/lib64",
        "/usr/local/lib",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    for parent in ["/usr/lib", "/usr/lib64"] {
        if let Ok(entries) = std::fs::read_dir(parent) {
            dirs.extend(
                entries
                    .filter_map(|e| e.ok())
                    .filter(|e| e.file_name().to_string_lossy().starts_with("llvm"))
                    .map(|e| e.path().join("lib")),
            );
        }
    }
    dirs
}

/// `clang/native` of the libclang wheel in the venv.
fn wheel_libclang_dir(python: &Path) -> Result<PathBuf> {
    let out = Command::new(python)
        .args([
            "-c",
            "import sysconfig; print(sysconfig.get_paths()['platlib'])",
        ])
        .output()?;
    let site = String::from_utf8_lossy(&out.stdout).trim().to_string();
    Ok(Path::new(&site).join("clang").join("native"))
}

/// Where the set-up links the libclang bindgen uses, and the C headers it needs: the
/// `[env]` of `.cargo/config.toml` points `LIBCLANG_PATH` and `C_INCLUDE_PATH` here, so that a
/// plain `cargo build`, `cargo test` or `cargo bench` finds them as `cargo xtask` does.
pub fn libclang_link_dir() -> PathBuf {
    workspace_root().join(".venv").join("libclang")
}

/// Makes sure bindgen finds libclang: links the system's (else the PyPI wheel's, installed into
/// the venv when missing) into [`libclang_link_dir`], with gcc's C headers (the wheel has no
/// clang resource headers such as stddef.h, and a libclang loaded through a link may not find
/// its own). A `LIBCLANG_PATH` of the user's elsewhere is taken as it is.
/// `XTASK_IGNORE_SYSTEM_LIBCLANG=1` takes the wheel even where the system has libclang: the
/// path a fresh machine takes, tried on a machine that has it.
pub fn ensure_libclang() -> Result {
    if std::env::var_os("XTASK_IGNORE_SYSTEM_LIBCLANG").is_some() {
        ensure_libclang_in(&[])
    } else {
        ensure_libclang_in(&system_library_dirs())
    }
}

fn ensure_libclang_in(system_dirs: &[PathBuf]) -> Result {
    let link_dir = libclang_link_dir();
    if let Some(dir) = std::env::var_os("LIBCLANG_PATH").filter(|d| Path::new(d) != link_dir) {
        return match find_libclang(&[PathBuf::from(&dir)]) {
            Some(_) => Ok(()),
            None => Err(format!(
                "LIBCLANG_PATH={} holds no libclang.so (nor libclang-N.so, libclang.so.N)",
                dir.to_string_lossy()
            )
            .into()),
        };
    }
    let library = match find_libclang(system_dirs) {
        Some(dir) => libclang_in(&dir)?,
        None => {
            let python = ensure_venv(VenvUse::Bare)?;
            let dir = wheel_libclang_dir(&python)?;
            if find_libclang(std::slice::from_ref(&dir)).is_none() {
                println!(
                    "xtask: no libclang on this system; installing the wheel {LIBCLANG_WHEEL}"
                );
                run(Command::new(&python).args([
                    "-m",
                    "pip",
                    "install",
                    "--quiet",
                    LIBCLANG_WHEEL,
                ]))?;
            }
            libclang_in(&dir).map_err(|_| {
                format!(
                    "the wheel {LIBCLANG_WHEEL} has no libclang.so in {}",
                    dir.display()
                )
            })?
        }
    };
    let gcc_include = Command::new("gcc")
        .arg("-print-file-name=include")
        .output()
        .ok()
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()))
        .filter(|d| d.join("stddef.h").exists())
        .ok_or("bindgen needs gcc's stddef.h (`gcc -print-file-name=include`)")?;
    // The files themselves, not a path through a link that may go (a worktree's `.venv`).
    let library = std::fs::canonicalize(&library)?;
    let gcc_include = std::fs::canonicalize(&gcc_include)?;
    link_libclang(&link_dir, &library, &gcc_include)?;
    println!(
        "xtask: libclang {} and the C headers {} linked in {}",
        library.display(),
        gcc_include.display(),
        link_dir.display()
    );
    // SAFETY: set before xtask starts any thread (the demo's pip thread starts after this
    // returns); nothing reads the environment concurrently.
    unsafe {
        std::env::set_var("LIBCLANG_PATH", &link_dir);
        std::env::set_var("C_INCLUDE_PATH", link_dir.join("include"));
    }
    Ok(())
}

/// The libclang file bindgen takes in `dir`.
fn libclang_in(dir: &Path) -> Result<PathBuf> {
    std::fs::read_dir(dir)?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|f| is_bindgen_libclang(&f.to_string_lossy()))
        })
        .min()
        .ok_or_else(|| format!("no libclang in {}", dir.display()).into())
}

/// `link_dir/libclang.so` to `library` and `link_dir/include` to `include`, replacing older links.
pub fn link_libclang(link_dir: &Path, library: &Path, include: &Path) -> Result {
    std::fs::create_dir_all(link_dir)?;
    for (link, target) in [
        (link_dir.join("libclang.so"), library),
        (link_dir.join("include"), include),
    ] {
        if std::fs::read_link(&link).is_ok_and(|t| t == target) {
            continue;
        }
        if std::fs::symlink_metadata(&link).is_ok() {
            std::fs::remove_file(&link)?;
        }
        symlink(target, &link)?;
    }
    Ok(())
}

#[cfg(unix)]
fn symlink(target: &Path, link: &Path) -> std::io::Result<()> {
    std::os::unix::fs::symlink(target, link)
}

#[cfg(not(unix))]
fn symlink(_target: &Path, link: &Path) -> std::io::Result<()> {
    Err(std::io::Error::other(format!(
        "cannot link {}: the set-up links libclang on Unix hosts only",
        link.display()
    )))
}

// ---- Python venv ---------------------------------------------------------------------------

pub fn venv_python() -> PathBuf {
    venv_bin().join("python")
}

fn venv_bin() -> PathBuf {
    workspace_root().join(".venv").join("bin")
}

/// What a task takes from the venv.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VenvUse {
    /// The venv and its pip alone: where the libclang wheel goes when the system has none.
    Bare,
    /// The demo's and `loop`'s plots: a newcomer's first command downloads matplotlib only,
    /// not the test tools.
    Plots,
    /// Everything in `fmu-test/requirements.txt`: the tests, studies, cross linking with zig.
    Everything,
}

impl VenvUse {
    /// The programs (not modules) the venv's packages must have put in `.venv/bin`.
    fn programs(self) -> &'static [&'static str] {
        match self {
            Self::Bare | Self::Plots => &[],
            Self::Everything => &["cargo-zigbuild", "maturin"],
        }
    }

    /// The import names that must be found, and the requirements.txt packages that give them.
    fn modules_and_packages(self) -> (&'static [&'static str], Option<&'static [&'static str]>) {
        match self {
            Self::Bare => (&[], Some(&[])),
            Self::Plots => (&["matplotlib"], Some(&["matplotlib"])),
            Self::Everything => (
                &[
                    "fmpy",
                    "pytest",
                    "numpy",
                    "scipy",
                    "matplotlib",
                    "distributed",
                    "pythonfmu",
                    "ziglang",
                    "libcosimpy",
                    "ecospy",
                    "cma",
                    "pandas",
                    "nbclient",
                    "ipykernel",
                ],
                None,
            ),
        }
    }
}

/// The lines of a requirements file that a use installs: all of them, or those naming one of
/// `packages` (so the pins stay in requirements.txt alone).
pub fn requirement_lines(requirements: &str, packages: Option<&[&str]>) -> Vec<String> {
    requirements
        .lines()
        .map(str::trim)
        .filter(|line| !line.is_empty() && !line.starts_with('#'))
        .filter(|line| {
            packages.is_none_or(|wanted| {
                let name_end = line
                    .find(|c: char| {
                        !(c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.')
                    })
                    .unwrap_or(line.len());
                wanted
                    .iter()
                    .any(|w| w.eq_ignore_ascii_case(&line[..name_end]))
            })
        })
        .map(str::to_string)
        .collect()
}

/// The venv with `fmu-test/requirements.txt` (or the part of it `usage` needs); created or
/// completed when missing.
pub fn ensure_venv(usage: VenvUse) -> Result<PathBuf> {
    let python = venv_python();
    let requirements = workspace_root().join("fmu-test").join("requirements.txt");
    let (modules, packages) = usage.modules_and_packages();
    // find_spec, not import: quick enough to run before every pack.
    let ready = python.exists()
        && usage
            .programs()
            .iter()
            .all(|p| venv_bin().join(p).is_file())
        && Command::new(&python)
            .arg("-c")
            .arg(format!(
                "import importlib.util as u, sys; sys.exit(any(u.find_spec(m) is None for m in {modules:?}))"
            ))
            .status()
            .is_ok_and(|s| s.success());
    if ready {
        return Ok(python);
    }
    if !python.exists() {
        let system_python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
        run(Command::new(system_python)
            .args(["-m", "venv"])
            .arg(workspace_root().join(".venv")))?;
    }
    if usage == VenvUse::Bare {
        return Ok(python);
    }
    run(Command::new(&python).args(["-m", "pip", "install", "--quiet", "--upgrade", "pip"]))?;
    let mut install = Command::new(&python);
    install.args(["-m", "pip", "install", "--quiet"]);
    match packages {
        None => install.arg("-r").arg(&requirements),
        Some(_) => install.args(requirement_lines(
            &std::fs::read_to_string(&requirements)?,
            packages,
        )),
    };
    run(&mut install)?;
    Ok(python)
}

// ---- cross builds --------------------------------------------------------------------------

/// Where the `x86_64-pc-windows-gnu` standard library comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindowsStd {
    /// rustup's prebuilt target (`rustup target add x86_64-pc-windows-gnu`).
    Rustup,
    /// Debian's rustc-web with rust-web-src: std built from source (`-Z build-std`).
    DebianBuildStd,
}

pub fn windows_std() -> Option<WindowsStd> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let prebuilt = Command::new(rustc)
        .args(["--print", "target-libdir", "--target", WINDOWS_TARGET])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()))
        .is_some_and(|dir| {
            std::fs::read_dir(dir).is_ok_and(|entries| {
                entries
                    .filter_map(|e| e.ok())
                    .any(|e| e.file_name().to_string_lossy().starts_with("libstd-"))
            })
        });
    if prebuilt {
        Some(WindowsStd::Rustup)
    } else if Path::new(DEBIAN_RUSTC).exists() && Path::new(DEBIAN_RUST_SOURCES).is_dir() {
        Some(WindowsStd::DebianBuildStd)
    } else {
        None
    }
}

fn cross_packages() -> Vec<&'static str> {
    let mut packages = Vec::new();
    if !runs(MINGW_GCC, &["--version"]) {
        packages.push("gcc-mingw-w64-x86-64");
    }
    // aarch64-linux builds std from Debian's sources whatever provides the Windows std.
    if windows_std().is_none()
        || !(Path::new(DEBIAN_RUSTC).exists() && Path::new(DEBIAN_RUST_SOURCES).is_dir())
    {
        packages.extend(["rustc-web", "rust-web-src"]);
    }
    packages
}

fn wine_packages() -> Vec<&'static str> {
    if runs("wine", &["--version"]) {
        Vec::new()
    } else {
        vec!["wine", "wine64"]
    }
}

/// Ecos (`ecospy`) loads Intel TBB's runtime, which its wheel does not carry.
fn ssp_master_packages() -> Vec<&'static str> {
    if runs("dpkg", &["-s", "libtbb12"]) {
        Vec::new()
    } else {
        vec!["libtbb12"]
    }
}

/// strace: the study tests watch every file a Dask worker opens, to show that it runs from what
/// Dask shipped and touches nothing of the project's tree.
fn trace_packages() -> Vec<&'static str> {
    if runs("strace", &["-V"]) {
        Vec::new()
    } else {
        vec!["strace"]
    }
}

/// `cargo zigbuild`, run as the venv's `cargo-zigbuild` (its PyPI wheel, pinned in
/// requirements.txt: a download instead of compiling it with `cargo install`), not whichever
/// cargo finds first in `~/.cargo/bin` or on the PATH.
pub fn cargo_zigbuild() -> Command {
    let mut command = Command::new(venv_bin().join("cargo-zigbuild"));
    command.arg("zigbuild").current_dir(workspace_root()).env(
        "CARGO",
        std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()),
    );
    command
}

/// What `cargo xtask fmu` needs to build every platform: zigbuild and zig (the venv),
/// mingw-w64, a Windows standard library.
pub fn ensure_cross_toolchains() -> Result {
    apt_install(&cross_packages(), "building binaries/win64")?;
    ensure_venv(VenvUse::Everything)?;
    Ok(())
}

/// The controller core on a Cortex-M4F (`cargo xtask embedded`): Debian's rustc with the
/// library sources (`-Z build-std`), binutils' ld for ARM (Debian's rustc has no rust-lld), QEMU
/// with the MPS2 boards.
fn embedded_packages() -> Vec<&'static str> {
    let mut packages = Vec::new();
    if !Path::new(DEBIAN_RUSTC).exists() || !Path::new(DEBIAN_RUST_SOURCES).is_dir() {
        packages.extend(["rustc-web", "rust-web-src"]);
    }
    if !runs("arm-none-eabi-ld", &["--version"]) {
        packages.push("binutils-arm-none-eabi");
    }
    if !runs("arm-none-eabi-size", &["--version"]) {
        packages.push("binutils-arm-none-eabi");
    }
    if !runs("qemu-system-arm", &["--version"]) {
        packages.push("qemu-system-arm");
    }
    packages.dedup();
    packages
}

/// The aarch64 Linux binaries' test (tests/c_master.rs): qemu-user runs the cross-compiled C
/// master with Debian's arm64 glibc.
fn aarch64_packages() -> Vec<&'static str> {
    let mut packages = Vec::new();
    if !runs("qemu-aarch64", &["--version"]) {
        packages.push("qemu-user");
    }
    if !Path::new("/usr/aarch64-linux-gnu/lib").is_dir() {
        packages.push("libc6-arm64-cross");
    }
    packages
}

pub fn ensure_embedded_toolchain() -> Result {
    apt_install(
        &embedded_packages(),
        "building and running the Cortex-M firmware",
    )
}

/// Everything, with one apt-get call: `cargo xtask setup`, and the start of `cargo xtask test`.
pub fn setup() -> Result {
    let mut packages = cross_packages();
    packages.extend(wine_packages());
    packages.extend(ssp_master_packages());
    packages.extend(trace_packages());
    packages.extend(embedded_packages());
    packages.extend(aarch64_packages());
    packages.sort();
    packages.dedup();
    apt_install(
        &packages,
        "building and testing binaries/win64, running the SSP masters, tracing study workers, the Cortex-M firmware",
    )?;
    ensure_cross_toolchains()?;
    ensure_libclang()?;
    println!("xtask: set-up complete");
    Ok(())
}

pub fn run_all_tests() -> Result {
    let mut phases = Phases::default();
    phases.run("set-up", setup)?;
    let python = venv_python();
    phases.run("FMUs for every platform", || {
        crate::ssp::pack_with_systems(crate::pack::Scope::AllPlatforms)
    })?;
    // The firmware tests/embedded.rs runs in QEMU against the FMU's closed loop.
    phases.run("firmware", crate::embedded::build_firmware)?;
    phases.run("cargo test", || {
        run(cargo().args(["test", "--workspace", "--all-features"]))
    })?;
    phases.run("clippy, fmt, rustdoc", || {
        run(cargo().args([
            "clippy",
            "--workspace",
            "--all-targets",
            "--all-features",
            "--",
            "-D",
            "warnings",
        ]))?;
        run(cargo().args(["fmt", "--all", "--", "--check"]))?;
        // The API docs build without a warning (broken intra-doc links, unclosed HTML tags):
        // a few seconds once the tests have built everything.
        run(cargo()
            .args(["doc", "--workspace", "--no-deps", "--all-features"])
            .env("RUSTDOCFLAGS", "-D warnings"))
    })?;
    phases.run("pytest", || {
        let status = Command::new(&python)
            .args(["-m", "pytest", "-q", "fmu-test"])
            .current_dir(workspace_root())
            .status()?;
        // pytest exits 5 when it collected no test: that is a failure here too.
        match status.success() {
            true => Ok(()),
            false => Err(format!("pytest fmu-test failed with {status}").into()),
        }
    })?;
    // The README's first command as a newcomer types it: this host's FMUs, the paper's loop,
    // Table 2 (the next `cargo xtask fmu` packs every platform again).
    phases.run("demo", || crate::demo::demo(&[]))?;
    // Every command benches/README.md shows, so none of them rots (the numbers are printed,
    // not judged); quick: the robust tune's 5 minutes and the like are `cargo xtask bench`'s.
    phases.run("benchmarks, quick", || crate::bench::bench(true))?;
    println!("xtask: all tests passed ({})", phases.summary());
    Ok(())
}

/// The wall time of each part of `cargo xtask test`, printed at its end.
#[derive(Default)]
struct Phases(Vec<(&'static str, std::time::Duration)>);

impl Phases {
    fn run(&mut self, name: &'static str, part: impl FnOnce() -> Result) -> Result {
        let start = std::time::Instant::now();
        let outcome = part();
        self.0.push((name, start.elapsed()));
        if outcome.is_err() {
            eprintln!("xtask: `{name}` failed after: {}", self.summary());
        }
        outcome
    }

    fn summary(&self) -> String {
        let total: std::time::Duration = self.0.iter().map(|(_, d)| *d).sum();
        let parts: Vec<String> = self
            .0
            .iter()
            .map(|(name, d)| format!("{name} {:.0} s", d.as_secs_f64()))
            .collect();
        format!("{:.0} s: {}", total.as_secs_f64(), parts.join(", "))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn the_plots_take_matplotlib_alone_with_the_pin_of_requirements_txt() {
        let requirements =
            std::fs::read_to_string(workspace_root().join("fmu-test/requirements.txt")).unwrap();
        let plots = requirement_lines(&requirements, VenvUse::Plots.modules_and_packages().1);
        assert_eq!(plots.len(), 1, "{plots:?}");
        assert!(
            plots[0].starts_with("matplotlib") && plots[0] != "matplotlib",
            "{plots:?}"
        );
        let all = requirement_lines(&requirements, None);
        assert!(all.len() > 8 && all.contains(&plots[0]), "{all:?}");
        assert!(all.iter().all(|l| !l.starts_with('#')), "{all:?}");
        assert_eq!(
            requirement_lines("# c\nNumPy>=1\nnumpyx==2\n\nscipy\n", Some(&["numpy"])),
            ["NumPy>=1"]
        );
    }

    #[test]
    fn libclang_file_names_are_the_ones_bindgen_takes() {
        for name in [
            "libclang.so",
            "libclang.so.1",
            "libclang.so.14.0.6",
            "libclang-14.so",
            "libclang-14.so.1",
            "libclang-14.0.6.so.14",
        ] {
            assert!(is_bindgen_libclang(name), "{name}");
        }
        for name in [
            "libclang-cpp.so.14",
            "libclang-cpp.so",
            "libclang-cpp14.so",
            "libclangBasic.a",
            "libclang.a",
            "libclang.so.x",
            "libclang-.so",
            "libclang-14.so.",
        ] {
            assert!(!is_bindgen_libclang(name), "{name}");
        }
    }

    #[test]
    fn the_link_directory_points_at_the_chosen_libclang_and_headers() {
        let root = std::env::temp_dir().join(format!("xtask-link-{}", std::process::id()));
        let (a, b) = (root.join("a"), root.join("b"));
        for dir in [&a, &b] {
            std::fs::create_dir_all(dir.join("include")).unwrap();
            std::fs::write(dir.join("libclang.so"), b"").unwrap();
        }
        let link = root.join("link");
        link_libclang(&link, &a.join("libclang.so"), &a.join("include")).unwrap();
        assert_eq!(
            find_libclang(std::slice::from_ref(&link)),
            Some(link.clone())
        );
        // Set up again with another libclang (the system's now): the links follow.
        link_libclang(&link, &b.join("libclang.so"), &b.join("include")).unwrap();
        assert_eq!(
            std::fs::read_link(link.join("libclang.so")).unwrap(),
            b.join("libclang.so")
        );
        assert_eq!(
            std::fs::read_link(link.join("include")).unwrap(),
            b.join("include")
        );
        std::fs::remove_dir_all(root).unwrap();
    }

    #[test]
    fn libclang_cpp_alone_is_not_libclang() {
        // A fresh Debian 12: the LLVM 14 folder holds libclang-cpp.so.14 only.
        let root = std::env::temp_dir().join(format!("xtask-libclang-{}", std::process::id()));
        let llvm = root.join("llvm-14").join("lib");
        let other = root.join("other");
        std::fs::create_dir_all(&llvm).unwrap();
        std::fs::create_dir_all(&other).unwrap();
        std::fs::write(llvm.join("libclang-cpp.so.14"), b"").unwrap();
        let dirs = [other.clone(), llvm.clone()];
        assert_eq!(find_libclang(&dirs), None);
        // Once libclang1-14 is there, its file is found in its folder.
        std::fs::write(llvm.join("libclang-14.so.1"), b"").unwrap();
        assert_eq!(find_libclang(&dirs), Some(llvm));
        std::fs::remove_dir_all(root).unwrap();
    }
}

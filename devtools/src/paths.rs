//! Where the workspace, its target directory and the packed FMUs are.

use std::path::{Path, PathBuf};

/// The workspace root (devtools/ sits directly below it).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// `$CARGO_TARGET_DIR`, else `<workspace>/target`, as cargo itself chooses.
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

/// Where `cargo xtask fmu` packs the portable FMUs (a binary for every platform): the archives
/// that ship. Nothing else writes here.
pub fn fmu_dir() -> PathBuf {
    target_dir().join("fmu")
}

/// Where a host-only pack goes (`cargo xtask fmu --host`, and the demo, identify and loop that
/// run it): this host's binary alone, for development. Kept apart from [`fmu_dir`] so that the
/// archives there are always the portable ones.
pub fn host_fmu_dir() -> PathBuf {
    target_dir().join("fmu-host")
}

/// Which FMUs a test binary asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pack {
    /// This host's binary (`cargo xtask fmu --host`): what a test of the FMUs' behaviour needs.
    Host,
    /// Every platform (`cargo xtask fmu`): for the tests of the shipped archives themselves
    /// (packaging, Wine, the platforms' binaries).
    Portable,
}

impl Pack {
    fn dir(self) -> PathBuf {
        match self {
            Pack::Host => host_fmu_dir(),
            Pack::Portable => fmu_dir(),
        }
    }
}

/// Packs the FMUs once per test binary and kind by `cargo xtask fmu [--host]` (a build with
/// nothing to do when nothing changed). A failed pack fails the test that asked.
#[allow(clippy::panic)]
fn pack_once(pack: Pack) {
    static HOST: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    static PORTABLE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    let (once, args): (_, &[&str]) = match pack {
        Pack::Host => (&HOST, &["fmu", "--host"]),
        Pack::Portable => (&PORTABLE, &["fmu"]),
    };
    let packed = once.get_or_init(|| {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = std::process::Command::new(cargo)
            .current_dir(workspace_root())
            .args(["run", "--quiet", "-p", "xtask", "--"])
            .args(args)
            .status()
            .map_err(|e| format!("running cargo xtask {}: {e}", args.join(" ")))?;
        match status.success() {
            true => Ok(()),
            false => Err(format!("cargo xtask {} failed: {status}", args.join(" "))),
        }
    });
    if let Err(e) = packed {
        panic!("{e}");
    }
}

/// The packed archive `<relative>/<name>.fmu` below the folder of `pack`, packed first.
fn packed(pack: Pack, relative: &str, name: &str) -> PathBuf {
    pack_once(pack);
    let path = pack.dir().join(relative).join(format!("{name}.fmu"));
    assert!(
        path.exists(),
        "{} is missing after cargo xtask fmu",
        path.display()
    );
    path
}

/// Every FMU `cargo xtask fmu` packs, by modelIdentifier (the controller's Scheduled Execution
/// FMU `tsmcspo_clocked` aside): the tests that hold for every FMU go through this list.
pub const PACKED_FMUS: [&str; 5] = [
    "tsmcspo",
    "hydraulic_servo",
    "valve_amplifier",
    "hydraulic_servo_valve",
    "hydraulic_servo_cylinder",
];

/// The FMI 2.0 archive `target/fmu-host/<name>.fmu` (this host's binary), packed once per test
/// binary.
pub fn packed_fmu(name: &str) -> PathBuf {
    packed(Pack::Host, "", name)
}

/// The FMI 3.0 archive `target/fmu-host/fmi3/<name>.fmu` (this host's binary), packed once per
/// test binary.
pub fn packed_fmu3(name: &str) -> PathBuf {
    packed(Pack::Host, "fmi3", name)
}

/// The shipped FMI 2.0 archive `target/fmu/<name>.fmu` (every platform), packed once per test
/// binary: for the tests of the archives and of the other platforms' binaries.
pub fn portable_fmu(name: &str) -> PathBuf {
    packed(Pack::Portable, "", name)
}

/// The shipped FMI 3.0 archive `target/fmu/fmi3/<name>.fmu` (every platform), packed once per
/// test binary.
pub fn portable_fmu3(name: &str) -> PathBuf {
    packed(Pack::Portable, "fmi3", name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_is_the_workspace_of_this_crate() {
        let root = workspace_root();
        assert!(root.join("Cargo.toml").is_file());
        assert!(root.join("devtools").join("Cargo.toml").is_file());
        assert!(fmu_dir().ends_with("fmu"));
        assert!(host_fmu_dir().ends_with("fmu-host"));
    }
}

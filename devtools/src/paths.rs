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

/// Where `cargo xtask fmu` packs the FMUs.
pub fn fmu_dir() -> PathBuf {
    target_dir().join("fmu")
}

/// Packs the FMUs once per test binary by `cargo xtask fmu` (a build with nothing to do when
/// nothing changed). A failed pack fails the test that asked.
#[allow(clippy::panic)]
fn pack_once() {
    static PACKED: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    let packed = PACKED.get_or_init(|| {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = std::process::Command::new(cargo)
            .current_dir(workspace_root())
            .args(["run", "--quiet", "-p", "xtask", "--", "fmu"])
            .status()
            .map_err(|e| format!("running cargo xtask fmu: {e}"))?;
        match status.success() {
            true => Ok(()),
            false => Err(format!("cargo xtask fmu failed: {status}")),
        }
    });
    if let Err(e) = packed {
        panic!("{e}");
    }
}

/// The packed archive `<dir>/<name>.fmu` below [`fmu_dir`], packed first.
fn packed(dir: PathBuf, name: &str) -> PathBuf {
    pack_once();
    let path = dir.join(format!("{name}.fmu"));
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

/// The FMI 2.0 archive `target/fmu/<name>.fmu`, packed once per test binary.
pub fn packed_fmu(name: &str) -> PathBuf {
    packed(fmu_dir(), name)
}

/// The FMI 3.0 archive `target/fmu/fmi3/<name>.fmu`, packed once per test binary.
pub fn packed_fmu3(name: &str) -> PathBuf {
    packed(fmu_dir().join("fmi3"), name)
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
    }
}

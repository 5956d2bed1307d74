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

/// The shared library of this host in an unpacked FMI 3.0 archive `dir`:
/// `binaries/<arch>-<os>/<model_identifier>.<so|dll|dylib>`.
pub fn fmi3_host_binary(dir: &Path, model_identifier: &str) -> PathBuf {
    dir.join("binaries")
        .join(format!(
            "{}-{}",
            std::env::consts::ARCH,
            std::env::consts::OS
        ))
        .join(format!(
            "{model_identifier}{}",
            std::env::consts::DLL_SUFFIX
        ))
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

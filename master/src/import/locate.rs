//! Where the master finds what `cargo xtask fmu` packed when the command line names no folder:
//! the workspace it was built in, its target directory, the FMUs there.

use std::path::{Path, PathBuf};

/// The workspace the master was built in (master/ sits directly below it).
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

/// Where `cargo xtask fmu` packs the FMUs: the default of `--fmu-dir`.
pub fn fmu_dir() -> PathBuf {
    target_dir().join("fmu")
}

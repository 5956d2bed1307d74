//! An `.ssp` archive unpacked into a temporary folder, and the rule that keeps archive entries
//! and referenced sources inside their folder.

use crate::Result;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A temporary folder of this process to unpack the archive at `path` into, named after it
/// and unique (a counter, with the importer's `prefix`), not yet created.
pub fn fresh_dir(prefix: &str, path: &Path) -> PathBuf {
    static UNPACKED: AtomicU64 = AtomicU64::new(0);
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    std::env::temp_dir().join(format!(
        "{prefix}-{}-{}-{stem}",
        std::process::id(),
        UNPACKED.fetch_add(1, Ordering::Relaxed)
    ))
}

/// Whether an archive entry's name lands inside the folder it is unpacked into: relative (no
/// leading `/` or `\\`, no drive letter) and without a `..` component (either separator).
pub fn stays_inside(name: &str) -> bool {
    let bytes = name.as_bytes();
    let absolute = name.starts_with(['/', '\\'])
        || (bytes.len() >= 2 && bytes[1] == b':' && bytes[0].is_ascii_alphabetic());
    !absolute && !name.contains('\0') && name.split(['/', '\\']).all(|part| part != "..")
}

/// Unpacks a `.ssp` archive into a fresh temporary folder; an entry that would land outside
/// it (`..`, an absolute path, a drive letter) or a symbolic link is refused before anything
/// is written.
pub fn unpack_ssp(path: &Path) -> Result<PathBuf> {
    let file =
        std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| format!("{} is not an SSP archive: {e}", path.display()))?;
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i)?;
        if !stays_inside(entry.name()) || entry.is_symlink() {
            return Err(format!(
                "{}: the entry `{}` would land outside the archive's folder; refused",
                path.display(),
                entry.name()
            )
            .into());
        }
    }
    let dir = fresh_dir("ssp", path);
    zip.extract(&dir).map_err(|e| {
        let _ = std::fs::remove_dir_all(&dir);
        format!("unpacking {}: {e}", path.display())
    })?;
    Ok(dir)
}

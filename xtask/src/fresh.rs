//! Packing skipped when nothing it reads changed: every test binary asks `cargo xtask fmu` for
//! the FMUs (devtools::paths), and re-compressing a dozen archives each time cost seconds per
//! binary. What an archive was written from (each input's path, size and modification time,
//! and this xtask's own executable) is recorded beside the target directory's archives; an
//! archive is written again when that record differs, or when an archive it lists is gone or
//! was touched since.

use crate::Result;
use crate::pack::target_dir;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::UNIX_EPOCH;

/// What a set of archives is written from.
pub struct Inputs {
    /// The file's name in `target/pack-inputs/`.
    key: String,
    fingerprint: String,
}

/// `path size mtime-ns` of a file, the line an input or an archive is recorded by.
fn line(path: &Path) -> Result<String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let modified = meta.modified()?.duration_since(UNIX_EPOCH)?.as_nanos();
    Ok(format!("{} {} {modified}\n", path.display(), meta.len()))
}

/// Every regular file below `dir`, in a stable order.
fn files_below(dir: &Path, out: &mut Vec<PathBuf>) -> Result {
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.collect::<std::io::Result<_>>()?;
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let kind = e.file_type()?;
        if kind.is_dir() {
            files_below(&e.path(), out)?;
        } else if kind.is_file() {
            out.push(e.path());
        }
    }
    Ok(())
}

impl Inputs {
    /// The files `files` and those below the folders `dirs`, with this executable.
    pub fn new(key: &str, files: &[&Path], dirs: &[&Path]) -> Result<Inputs> {
        let mut all: Vec<PathBuf> = files.iter().map(|p| p.to_path_buf()).collect();
        for d in dirs {
            files_below(d, &mut all)?;
        }
        all.push(std::env::current_exe()?);
        let mut fingerprint = String::new();
        for p in &all {
            fingerprint.push_str(&line(p)?);
        }
        Ok(Inputs {
            key: key.to_string(),
            fingerprint,
        })
    }

    fn record_path(&self) -> PathBuf {
        target_dir()
            .join("pack-inputs")
            .join(format!("{}.txt", self.key))
    }

    /// Whether the archives recorded were written from these very inputs and are untouched.
    pub fn fresh(&self) -> bool {
        let Ok(record) = std::fs::read_to_string(self.record_path()) else {
            return false;
        };
        let Some((inputs, archives)) = record.split_once("--\n") else {
            return false;
        };
        inputs == self.fingerprint
            && !archives.is_empty()
            && archives.lines().all(|recorded| {
                // `path size mtime`: the path may hold spaces, the two numbers do not.
                recorded
                    .rsplitn(3, ' ')
                    .nth(2)
                    .and_then(|path| line(Path::new(path)).ok())
                    .is_some_and(|now| now.trim_end() == recorded)
            })
    }

    /// Records that `archives` were written from these inputs.
    pub fn record(&self, archives: &[PathBuf]) -> Result {
        let mut text = format!("{}--\n", self.fingerprint);
        for a in archives {
            write!(text, "{}", line(a)?)?;
        }
        let path = self.record_path();
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        std::fs::write(path, text)?;
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn an_archive_is_fresh_until_an_input_or_the_archive_changes() {
        let dir = target_dir().join("pack-inputs-test");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("out/sub")).unwrap();
        let (input, nested, archive) = (
            dir.join("lib.so"),
            dir.join("out/sub/modelDescription.xml"),
            dir.join("a.fmu"),
        );
        std::fs::write(&input, "binary").unwrap();
        std::fs::write(&nested, "<xml/>").unwrap();
        let inputs = || Inputs::new("fresh-test", &[&input], &[&dir.join("out")]).unwrap();
        assert!(!inputs().fresh(), "nothing recorded yet");
        std::fs::write(&archive, "zip").unwrap();
        inputs().record(std::slice::from_ref(&archive)).unwrap();
        assert!(inputs().fresh());
        // An input below a folder changes (another size): written again.
        std::fs::write(&nested, "<xml a=''/>").unwrap();
        assert!(!inputs().fresh());
        inputs().record(std::slice::from_ref(&archive)).unwrap();
        assert!(inputs().fresh());
        // The archive is touched or removed: written again.
        std::fs::write(&archive, "zip, edited").unwrap();
        assert!(!inputs().fresh());
        inputs().record(std::slice::from_ref(&archive)).unwrap();
        std::fs::remove_file(&archive).unwrap();
        assert!(!inputs().fresh());
        // Another set of inputs under the same key (a host-only pack after a full one).
        std::fs::write(&archive, "zip").unwrap();
        inputs().record(std::slice::from_ref(&archive)).unwrap();
        let fewer = Inputs::new("fresh-test", &[], &[&dir.join("out")]).unwrap();
        assert!(!fewer.fresh());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

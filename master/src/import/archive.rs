//! A packed FMU unpacked into a directory of its own (removed on drop), with its checked
//! modelDescription.xml.

use crate::Result;
use fmi_description::ModelDescription;
use ssp_description::Unit;
use std::collections::{HashMap, HashSet};
use std::io::Read;
use std::path::{Path, PathBuf};

pub struct Unpacked {
    pub path: PathBuf,
    pub dir: PathBuf,
    pub description: ModelDescription,
}

impl Unpacked {
    /// Checks the description first, so that a refused FMU is not unpacked.
    pub fn new(path: &Path) -> Result<Unpacked> {
        let archive = std::fs::File::open(path)
            .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
        let mut zip = zip::ZipArchive::new(archive)
            .map_err(|e| format!("{} is not an FMU archive: {e}", path.display()))?;
        let mut xml = String::new();
        zip.by_name("modelDescription.xml")
            .map_err(|e| format!("{}: {e}", path.display()))?
            .read_to_string(&mut xml)?;
        let description = ModelDescription::parse(&xml)
            .map_err(|e| format!("cannot import {}: {e}", path.display()))?;
        let dir = ssp_description::fresh_dir("closed-loop", path);
        zip.extract(&dir)
            .map_err(|e| format!("unpacking {}: {e}", path.display()))?;
        Ok(Unpacked {
            path: path.to_path_buf(),
            dir,
            description,
        })
    }

    /// The FMI 2.0 binary of this host: `binaries/<linux64|win64|darwin64>/<id>.<so|dll|dylib>`.
    pub fn fmi2_library(&self, model_identifier: &str) -> Result<PathBuf> {
        let folder = match (std::env::consts::OS, std::env::consts::ARCH) {
            ("linux", "x86_64") => "linux64",
            ("windows", "x86_64") => "win64",
            ("macos", "x86_64") => "darwin64",
            ("linux", "x86") => "linux32",
            ("windows", "x86") => "win32",
            (os, arch) => {
                return Err(format!("FMI 2.0 has no binary folder for {os} {arch}").into());
            }
        };
        let library = self.dir.join("binaries").join(folder).join(format!(
            "{model_identifier}{}",
            std::env::consts::DLL_SUFFIX
        ));
        if library.exists() {
            Ok(library)
        } else {
            Err(format!(
                "{} has no binary for this host (binaries/{folder}/{model_identifier}{})",
                self.path.display(),
                std::env::consts::DLL_SUFFIX
            )
            .into())
        }
    }

    /// `resources/` as the file URI FMI 2.0 instantiation takes.
    pub fn resource_uri(&self) -> String {
        file_uri(&self.dir.join("resources"))
    }
}

impl Drop for Unpacked {
    fn drop(&mut self) {
        // A loaded library stays mapped; its files can go.
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// What a system master needs of a component's FMU, from its description: the interfaces,
/// the inputs some output depends on directly (ModelStructure; for the stepping order) and the
/// units (for values given in other units).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Structure {
    pub co_simulation: bool,
    pub model_exchange: bool,
    /// The inputs some output depends on directly (an output without `dependencies` depends
    /// on every input, as both standards say).
    pub feedthrough: HashSet<String>,
    /// The declared unit of each variable that has one.
    pub units: HashMap<String, String>,
    /// `UnitDefinitions`, as the SSD's units.
    pub unit_definitions: HashMap<String, Unit>,
}

impl Structure {
    pub fn of(d: &ModelDescription) -> Structure {
        Structure {
            co_simulation: d.co_simulation.is_some(),
            model_exchange: d.model_exchange.is_some(),
            feedthrough: d.direct_inputs(),
            units: d
                .variables
                .iter()
                .filter_map(|v| Some((v.name.clone(), v.unit.clone()?)))
                .collect(),
            unit_definitions: d
                .unit_definitions
                .iter()
                .map(|(name, u)| {
                    let unit = Unit {
                        exponents: u.exponents,
                        factor: u.factor,
                        offset: u.offset,
                    };
                    (name.clone(), unit)
                })
                .collect(),
        }
    }

    /// The structure of the FMU at `fmu`.
    pub fn of_fmu(fmu: &Path) -> Result<Structure> {
        Ok(Structure::of(&ModelDescription::from_fmu(fmu)?))
    }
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

/// `file:///...` with every byte outside RFC 3986's unreserved characters and `/` escaped.
pub fn file_uri(path: &Path) -> String {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let text = absolute.to_string_lossy().replace('\\', "/");
    let mut uri = String::from("file://");
    if !text.starts_with('/') {
        uri.push('/');
    }
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/:".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_escape_what_a_uri_cannot_hold() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/ü#")),
            "file:///tmp/a%20b/%C3%BC%23"
        );
    }
}

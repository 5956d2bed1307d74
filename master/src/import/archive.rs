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
        extract_for_this_host(&mut zip, &dir)
            .map_err(|e| format!("unpacking {}: {e}", path.display()))?;
        Ok(Unpacked {
            path: path.to_path_buf(),
            dir,
            description,
        })
    }

    /// The FMI 2.0 binary of this host: `binaries/<linux64|win64|darwin64>/<id>.<so|dll|dylib>`.
    pub fn fmi2_library(&self, model_identifier: &str) -> Result<PathBuf> {
        let folder = fmi2_platform().ok_or_else(|| {
            format!(
                "FMI 2.0 has no binary folder for {} {}",
                std::env::consts::OS,
                std::env::consts::ARCH
            )
        })?;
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

/// This host's folder of FMI 2.0 binaries (`binaries/linux64`, ...), if the standard names one.
fn fmi2_platform() -> Option<&'static str> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Some("linux64"),
        ("windows", "x86_64") => Some("win64"),
        ("macos", "x86_64") => Some("darwin64"),
        ("linux", "x86") => Some("linux32"),
        ("windows", "x86") => Some("win32"),
        _ => None,
    }
}

/// This host's folder of FMI 3.0 binaries: `<arch>-<os>`.
fn fmi3_platform() -> String {
    format!("{}-{}", std::env::consts::ARCH, std::env::consts::OS)
}

/// Whether `relative` (a path inside an FMU) lies in another platform's binary folder, one this
/// host cannot load: `binaries/<platform>/...` for a platform of neither standard's name here.
fn is_other_platforms_binary(relative: &Path, fmi3_here: &str) -> bool {
    let mut parts = relative
        .components()
        .map(|c| c.as_os_str().to_string_lossy());
    match (parts.next(), parts.next(), parts.next()) {
        (Some(top), Some(platform), Some(_)) if top == "binaries" => {
            Some(platform.as_ref()) != fmi2_platform() && platform != fmi3_here
        }
        _ => false,
    }
}

/// Unpacks an FMU into `dir`, all but the other platforms' binaries: a portable FMU is mostly
/// those (linux64, win64 and aarch64 builds of one model), and a batch of runs unpacks its FMUs
/// once per chunk. An entry that would land outside `dir` is refused.
fn extract_for_this_host(zip: &mut zip::ZipArchive<std::fs::File>, dir: &Path) -> Result<()> {
    let fmi3_here = fmi3_platform();
    std::fs::create_dir_all(dir)?;
    for index in 0..zip.len() {
        let mut entry = zip.by_index(index)?;
        let relative = entry.enclosed_name().ok_or_else(|| {
            format!(
                "entry {:?} would land outside the FMU's folder",
                entry.name()
            )
        })?;
        if is_other_platforms_binary(&relative, &fmi3_here) {
            continue;
        }
        let target = dir.join(&relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&target)?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)?;
        }
        std::io::copy(&mut entry, &mut std::fs::File::create(&target)?)?;
    }
    Ok(())
}

/// The shared library of this host in an unpacked FMI 3.0 archive `dir`:
/// `binaries/<arch>-<os>/<model_identifier>.<so|dll|dylib>`.
pub fn fmi3_host_binary(dir: &Path, model_identifier: &str) -> PathBuf {
    dir.join("binaries").join(fmi3_platform()).join(format!(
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
    fn only_this_hosts_binaries_are_unpacked() {
        let here = fmi3_platform();
        let other = |p: &str| is_other_platforms_binary(Path::new(p), &here);
        assert!(!other("modelDescription.xml"));
        assert!(!other("resources/data.txt"));
        assert!(!other(&format!("binaries/{here}/m.so")));
        assert!(!other("binaries/readme.txt"));
        if let Some(fmi2) = fmi2_platform() {
            assert!(!other(&format!("binaries/{fmi2}/m.so")));
        }
        for elsewhere in ["binaries/riscv64-none/m.so", "binaries/sparc32/m.dll"] {
            assert!(other(elsewhere), "{elsewhere}");
        }
    }

    #[test]
    fn file_uris_escape_what_a_uri_cannot_hold() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/ü#")),
            "file:///tmp/a%20b/%C3%BC%23"
        );
    }
}

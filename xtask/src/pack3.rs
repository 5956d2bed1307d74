//! Packs the FMI 3.0 Co-Simulation FMUs, `target/fmu/fmi3/<modelIdentifier>.fmu`, beside the
//! FMI 2.0 ones (the Reference FMUs keep the standards in separate folders the same way).
//!
//! Each FMU's shared library exports the `fmi2*` and the `fmi3*` entry points (the symbol sets
//! are disjoint), so the FMI 3.0 archive carries the very binary of the FMI 2.0 one, under the
//! FMI 3.0 platform tuple, with the FMI 3.0 modelDescription.xml that the same build script
//! generated from the same variable table into `OUT_DIR/fmi3/`.

use crate::Result;
use crate::pack::{FmuPackage, Platform};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The FMI 3.0 platform tuple (`<arch>-<os>`) of a Rust target's arch and OS.
pub fn platform_tuple(arch: &str, os: &str) -> String {
    let os = match os {
        "macos" => "darwin",
        other => other,
    };
    format!("{arch}-{os}")
}

/// One platform's shared library for an FMI 3.0 archive.
pub struct PlatformBinary<'a> {
    /// `<arch>-<os>` as `platform_tuple` gives it, e.g. `x86_64-windows`.
    pub tuple: String,
    /// `so`, `dll` or `dylib`.
    pub suffix: &'static str,
    pub bytes: &'a [u8],
}

/// The FMI 3.0 archive of the binaries `pack` built, each under its FMI 3.0 platform tuple
/// (linux64 is x86_64-linux, win64 is x86_64-windows; aarch64-linux is FMI 3.0's only).
pub fn write_fmi3_fmu_for_platforms(
    fmu: &FmuPackage,
    out_dir: &Path,
    dir: &Path,
    built: &[(Platform, Vec<u8>)],
) -> Result<Vec<PathBuf>> {
    let binaries: Vec<PlatformBinary> = built
        .iter()
        .map(|(platform, bytes)| {
            let (arch, os, suffix) = match platform {
                Platform::Linux64 => ("x86_64", "linux", "so"),
                Platform::Win64 => ("x86_64", "windows", "dll"),
                Platform::Aarch64Linux => ("aarch64", "linux", "so"),
            };
            PlatformBinary {
                tuple: platform_tuple(arch, os),
                suffix,
                bytes,
            }
        })
        .collect();
    let mut written = vec![write_fmi3_fmu_for(fmu, out_dir, dir, &binaries)?];
    // A model with a Scheduled Execution FMU: its build wrote `fmi3_scheduled/` too.
    if out_dir
        .join(SCHEDULED)
        .join("modelDescription.xml")
        .exists()
    {
        written.push(write_archive(out_dir, SCHEDULED, dir, &binaries)?);
    }
    Ok(written)
}

/// The folder of `OUT_DIR` where `fmi3::scheduled_execution_codegen` writes.
const SCHEDULED: &str = "fmi3_scheduled";

/// The modelIdentifier of an FMI 3.0 description (of its first interface element), read as the
/// master reads descriptions.
fn model_identifier_of(xml: &str) -> Result<String> {
    let d = fmi_description::ModelDescription::parse(xml)?;
    [&d.model_exchange, &d.co_simulation, &d.scheduled_execution]
        .into_iter()
        .flatten()
        .next()
        .map(|i| i.model_identifier.clone())
        .ok_or_else(|| "the FMI 3.0 modelDescription.xml declares no interface".into())
}

/// Writes the FMI 3.0 `.fmu` of one FMU whose build wrote `out_dir` into `dir/fmi3/`, with one
/// binary per platform, each under `binaries/<tuple>/`. Returns its path.
pub fn write_fmi3_fmu_for(
    fmu: &FmuPackage,
    out_dir: &Path,
    dir: &Path,
    binaries: &[PlatformBinary],
) -> Result<PathBuf> {
    let path = write_archive(out_dir, "fmi3", dir, binaries)?;
    let expected = dir
        .join("fmi3")
        .join(format!("{}.fmu", fmu.model_identifier));
    if path != expected {
        return Err(format!(
            "{}: the FMI 3.0 description names another modelIdentifier ({})",
            fmu.package,
            path.display()
        )
        .into());
    }
    Ok(path)
}

/// Writes `<dir>/fmi3/<modelIdentifier>.fmu` from the description and documentation page
/// in `out_dir/<folder>/`, with the binaries under the description's modelIdentifier (one
/// binary serves every FMU of a model: the FMI 3.0 functions tell them apart by token).
fn write_archive(
    out_dir: &Path,
    folder: &str,
    dir: &Path,
    binaries: &[PlatformBinary],
) -> Result<PathBuf> {
    let xml = std::fs::read_to_string(out_dir.join(folder).join("modelDescription.xml"))?;
    let model_identifier = model_identifier_of(&xml)?;
    let dir = dir.join("fmi3");
    std::fs::create_dir_all(&dir)?;
    let path = dir.join(format!("{model_identifier}.fmu"));
    let file = std::fs::File::create(&path)?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        // A fixed timestamp keeps the archive the same from build to build.
        .last_modified_time(zip::DateTime::default());
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(xml.as_bytes())?;
    for b in binaries {
        let name = format!("binaries/{}/{model_identifier}.{}", b.tuple, b.suffix);
        zip.start_file(name, options.unix_permissions(0o755))?;
        zip.write_all(b.bytes)?;
    }
    zip.start_file("documentation/index.html", options)?;
    // Generated from the variable table by the FMU's build script, like the FMI 2.0 page.
    let page_path = out_dir.join(folder).join("documentation.html");
    let page = std::fs::read_to_string(&page_path).map_err(|e| {
        format!(
            "{}: {e} (written by the FMU's build script)",
            page_path.display()
        )
    })?;
    zip.write_all(page.as_bytes())?;
    zip.finish()?;
    println!("packed {}", path.display());
    Ok(path)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn the_archive_is_named_by_the_description() {
        let xml = r#"<fmiModelDescription xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" fmiVersion="3.0" modelName="m" instantiationToken="{t}">
  <ScheduledExecution modelIdentifier="m_clocked" needsExecutionTool="false"/>
  <ModelVariables><Clock name="c" valueReference="1" causality="input" intervalVariability="fixed"/></ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;
        assert_eq!(model_identifier_of(xml).unwrap(), "m_clocked");
        let none = xml.replace(
            "<ScheduledExecution modelIdentifier=\"m_clocked\" needsExecutionTool=\"false\"/>",
            "",
        );
        assert!(
            model_identifier_of(&none)
                .unwrap_err()
                .to_string()
                .contains("no interface")
        );
        assert!(model_identifier_of("<fmiModelDescription/>").is_err());
    }

    #[test]
    fn platform_tuples_are_those_of_fmi3() {
        assert_eq!(platform_tuple("x86_64", "linux"), "x86_64-linux");
        assert_eq!(platform_tuple("x86_64", "windows"), "x86_64-windows");
        assert_eq!(platform_tuple("aarch64", "macos"), "aarch64-darwin");
    }
}

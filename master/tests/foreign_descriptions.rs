//! The master imports an FMU whose modelDescription.xml is written the way Dymola, OpenModelica
//! and Simulink write theirs (namespace declarations, `xsi:` attributes, vendor annotations,
//! annotations on a variable, a date of generation): the packed plant with its description so
//! rewritten identifies to the very numbers of the packed plant, and a description the FMI
//! XSD refuses stops the master with the line and the reason.
//! The FMUs are the packed ones (`cargo xtask fmu`; `cargo xtask test` packs first).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;

fn packed_plant() -> PathBuf {
    let path = closed_loop::fmu_dir().join("hydraulic_servo.fmu");
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask fmu`",
        path.display()
    );
    path
}

/// A copy of `fmu` at `out` with its modelDescription.xml passed through `edit`.
fn repack(fmu: &Path, out: &Path, edit: impl Fn(&str) -> String) {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut writer = zip::ZipWriter::new(std::fs::File::create(out).unwrap());
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).unwrap();
        let name = entry.name().to_string();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if name == "modelDescription.xml" {
            bytes = edit(&String::from_utf8(bytes).unwrap()).into_bytes();
        }
        let options = zip::write::SimpleFileOptions::default().unix_permissions(0o755);
        writer.start_file(name, options).unwrap();
        writer.write_all(&bytes).unwrap();
    }
    writer.finish().unwrap();
}

/// The description as an exporting tool writes it: what the `fmi` crate 0.8 refuses.
fn as_exporters_write_it(xml: &str) -> String {
    let xml = xml.replacen(
        "<fmiModelDescription ",
        "<fmiModelDescription xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" \
xsi:noNamespaceSchemaLocation=\"fmi2ModelDescription.xsd\" \
generationDateAndTime=\"2024-03-11T09:15:42Z\" ",
        1,
    );
    let xml = xml.replacen(
        "  <ModelVariables>",
        "  <VendorAnnotations>\n    <Tool name=\"Dymola\"><Dymola version=\"2024x\"><Setting name=\"translateInOneShot\" value=\"true\"/></Dymola></Tool>\n  </VendorAnnotations>\n  <ModelVariables>\n    <!-- Index for next variable = 1 -->",
        1,
    );
    xml.replacen(
        "    </ScalarVariable>",
        "      <Annotations><Tool name=\"Dymola\"><State stateSelect=\"prefer\"/></Tool></Annotations>\n    </ScalarVariable>",
        1,
    )
}

fn identify(plant: &Path) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_closed-loop"))
        .args(["identify", "--plant"])
        .arg(plant)
        .args(["--model", "2", "--duration", "5"])
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn summary(stdout: &str) -> String {
    stdout
        .lines()
        .find(|l| l.starts_with("controller parameters:"))
        .unwrap_or_else(|| panic!("no summary line in:\n{stdout}"))
        .to_string()
}

#[test]
fn an_exporter_style_description_identifies_as_the_packed_plant_does() {
    let dir = closed_loop::target_dir().join("foreign-descriptions");
    std::fs::create_dir_all(&dir).unwrap();
    let foreign = dir.join("hydraulic_servo_dymola_style.fmu");
    repack(&packed_plant(), &foreign, as_exporters_write_it);
    let (ok, packed, _) = identify(&packed_plant());
    assert!(ok, "{packed}");
    let (ok, stdout, stderr) = identify(&foreign);
    assert!(ok, "{stdout}\n{stderr}");
    assert_eq!(summary(&stdout), summary(&packed));
    // What it carries and the master does not use is named, once.
    assert!(
        stderr.contains("not used: VendorAnnotations of Dymola"),
        "{stderr}"
    );
    assert!(stderr.contains("xsi:noNamespaceSchemaLocation"), "{stderr}");
    assert!(stderr.contains("Annotations on 1 element(s)"), "{stderr}");
}

#[test]
fn a_description_the_xsd_refuses_stops_the_master_with_its_line() {
    let dir = closed_loop::target_dir().join("foreign-descriptions");
    std::fs::create_dir_all(&dir).unwrap();
    let refused = dir.join("hydraulic_servo_refused.fmu");
    repack(&packed_plant(), &refused, |xml| {
        xml.replacen(
            "<ScalarVariable ",
            "<ScalarVariable exportedBy=\"tool\" ",
            1,
        )
    });
    let xml = {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&refused).unwrap()).unwrap();
        let mut text = String::new();
        zip.by_name("modelDescription.xml")
            .unwrap()
            .read_to_string(&mut text)
            .unwrap();
        text
    };
    let expected_line = xml.lines().position(|l| l.contains("exportedBy=")).unwrap() + 1;
    let (ok, stdout, stderr) = identify(&refused);
    assert!(!ok, "{stdout}");
    assert!(
        stderr.contains(&format!(
            "line {expected_line}: <ScalarVariable> has no attribute exportedBy"
        )),
        "{stderr}"
    );
}

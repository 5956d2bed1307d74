//! `target/fmu/hydraulic_servo_tsmcspo.ssp`: the closed loop as an SSP 1.0 archive, written by
//! `cargo xtask fmu` after packing the two FMUs.
//!
//! ```text
//! hydraulic_servo_tsmcspo.ssp
//! ├── SystemStructure.ssd           system `loop`: components, connectors, connections,
//! │                                 the Section 4 parameters as an inline ParameterBinding
//! └── resources/
//!     ├── tsmcspo.fmu               component `controller`
//!     └── hydraulic_servo.fmu       component `plant`
//! ```
//!
//! Connections (INTERFACE.md): plant.theta → controller.theta, plant.omega → controller.omega,
//! controller.u → plant.u. The parameter set is the paper's Section 4 with TSMCSPO: the reduced
//! plant (`plant.model` = 1) and the built-in Figure 6 reference (`controller.reference` = 1).
//! Enumeration parameters are given as `ssv:Integer` with the item's value, which is what tools
//! that set them through fmi2SetInteger (fmpy among them) understand.
//!
//! What a user of fmpy.ssp must know (fmpy 0.3.x; see docs/loop.md): `simulate_ssp` ignores
//! the ParameterBindings (pass them as its `parameter_set` argument, read back with
//! `fmpy.ssp.ssd.read_ssd`), starts every connector at 0 instead of the FMUs' initial outputs,
//! and steps the components in parallel (Jacobi: the plant gets the controller's u of the
//! previous step, one step of delay compared with the native master's sequential coupling).

use crate::Result;
use crate::pack::fmu_dir;
use std::io::Write;
use std::path::{Path, PathBuf};

pub const SSP_NAME: &str = "hydraulic_servo_tsmcspo.ssp";

/// A component: name, FMU file, connectors as (name, kind).
type Component = (
    &'static str,
    &'static str,
    &'static [(&'static str, &'static str)],
);

const COMPONENTS: &[Component] = &[
    (
        "controller",
        "tsmcspo.fmu",
        &[
            ("theta", "input"),
            ("omega", "input"),
            ("u", "output"),
            ("theta_d", "output"),
            ("psi_hat", "output"),
        ],
    ),
    (
        "plant",
        "hydraulic_servo.fmu",
        &[
            ("u", "input"),
            ("theta", "output"),
            ("omega", "output"),
            ("theta_meas", "output"),
        ],
    ),
];

/// (start element, start connector, end element, end connector).
const CONNECTIONS: &[(&str, &str, &str, &str)] = &[
    ("plant", "theta", "controller", "theta"),
    ("plant", "omega", "controller", "omega"),
    ("controller", "u", "plant", "u"),
];

/// Integer-valued parameters of the Section 4 run (name, value).
const PARAMETERS: &[(&str, i32)] = &[
    ("controller.controller", 4),
    ("controller.reference", 1),
    ("plant.model", 1),
];

pub fn system_structure() -> String {
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str(
        "<ssd:SystemStructureDescription\n  xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\"\n  \
xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"\n  \
xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"\n  \
version=\"1.0\" name=\"hydraulic_servo_tsmcspo\"\n  \
generationTool=\"cargo xtask fmu (tsmcspo-fmu)\">\n",
    );
    s.push_str(
        "  <ssd:System name=\"loop\" description=\"TSMCSPO controller closing the loop around the hydraulic servo plant, 2 ms communication step (paper Section 4)\">\n",
    );
    s.push_str("    <ssd:ParameterBindings>\n      <ssd:ParameterBinding>\n        <ssd:ParameterValues>\n");
    s.push_str("          <ssv:ParameterSet version=\"1.0\" name=\"section4_tsmcspo\">\n            <ssv:Parameters>\n");
    for (name, v) in PARAMETERS {
        s.push_str(&format!(
            "              <ssv:Parameter name=\"{name}\"><ssv:Integer value=\"{v}\"/></ssv:Parameter>\n"
        ));
    }
    s.push_str("            </ssv:Parameters>\n          </ssv:ParameterSet>\n");
    s.push_str("        </ssd:ParameterValues>\n      </ssd:ParameterBinding>\n    </ssd:ParameterBindings>\n");
    s.push_str("    <ssd:Elements>\n");
    for (name, fmu, connectors) in COMPONENTS {
        s.push_str(&format!(
            "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{fmu}\">\n        <ssd:Connectors>\n"
        ));
        for (c, kind) in *connectors {
            s.push_str(&format!(
                "          <ssd:Connector name=\"{c}\" kind=\"{kind}\"><ssc:Real/></ssd:Connector>\n"
            ));
        }
        s.push_str("        </ssd:Connectors>\n      </ssd:Component>\n");
    }
    s.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for (se, sc, ee, ec) in CONNECTIONS {
        s.push_str(&format!(
            "      <ssd:Connection startElement=\"{se}\" startConnector=\"{sc}\" endElement=\"{ee}\" endConnector=\"{ec}\"/>\n"
        ));
    }
    s.push_str("    </ssd:Connections>\n  </ssd:System>\n");
    s.push_str("  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"40.0\"/>\n");
    s.push_str("</ssd:SystemStructureDescription>\n");
    s
}

/// Writes the SSP next to the packed FMUs (`fmus` as returned by `pack::build_and_pack`).
pub fn write_ssp(fmus: &[PathBuf]) -> Result {
    let path = fmu_dir().join(SSP_NAME);
    write_ssp_to(&path, fmus)?;
    println!("wrote {}", path.display());
    Ok(())
}

pub fn write_ssp_to(path: &Path, fmus: &[PathBuf]) -> Result {
    let file = std::fs::File::create(path)?;
    let mut zip = zip::ZipWriter::new(file);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    // The FMUs are zip archives already.
    let stored = deflated.compression_method(zip::CompressionMethod::Stored);
    zip.start_file("SystemStructure.ssd", deflated)?;
    zip.write_all(system_structure().as_bytes())?;
    for (_, fmu, _) in COMPONENTS {
        let source = fmus
            .iter()
            .find(|p| p.file_name().is_some_and(|f| f == *fmu))
            .ok_or_else(|| format!("{fmu} was not packed; cannot write the SSP"))?;
        zip.start_file(format!("resources/{fmu}"), stored)?;
        zip.write_all(&std::fs::read(source)?)?;
    }
    zip.finish()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_input_connector_is_connected() {
        for (name, _, connectors) in COMPONENTS {
            for (c, kind) in *connectors {
                if *kind == "input" {
                    assert!(
                        CONNECTIONS
                            .iter()
                            .any(|(_, _, ee, ec)| ee == name && ec == c),
                        "{name}.{c} is not connected"
                    );
                }
            }
        }
        assert!(system_structure().contains("endConnector=\"u\""));
    }
}

//! `target/fmu/hydraulic_servo_tsmcspo.ssp`: the closed loop as an SSP 1.0 archive, written by
//! `cargo xtask fmu` after packing the two FMUs.
//!
//! ```text
//! hydraulic_servo_tsmcspo.ssp
//! ├── SystemStructure.ssd           system `loop`: components, connectors, connections,
//! │                                 each component's Section 4 parameters as its inline
//! │                                 ParameterBinding
//! └── resources/
//!     ├── tsmcspo.fmu               component `controller`
//!     └── hydraulic_servo.fmu       component `plant`
//! ```
//!
//! Connections (INTERFACE.md): plant.theta → controller.theta, plant.omega → controller.omega,
//! controller.u → plant.u. The parameter set `section4_tsmcspo` is the paper's Section 4 with
//! TSMCSPO: the reduced plant (`model` = 1) and the built-in Figure 6 reference
//! (`reference` = 1). Each component carries its own part as a ParameterBinding on the
//! component, named without the component prefix: the placement OSP libcosim and Ecos apply
//! (both ignore system-level bindings named `controller.reference`; SSP allows either). The
//! selectors are Integer variables, given as `ssv:Integer`.
//!
//! What a user of each master does (docs/loop.md): libcosim applies the bindings by itself;
//! Ecos applies them when `init(parameter_set="section4_tsmcspo")` names the set; fmpy.ssp
//! 0.3.x ignores them (pass them, prefixed with the component name, as `simulate_ssp`'s
//! `parameter_set`), starts every connector at 0 instead of the FMUs' initial outputs. All three
//! step the components in parallel (Jacobi: the plant gets the controller's u of the previous
//! step, one step of delay compared with the native master's sequential coupling).

use crate::Result;
use crate::pack::fmu_dir;
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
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

/// The name of the parameter set, which Ecos's `init(parameter_set=...)` names.
pub const PARAMETER_SET: &str = "section4_tsmcspo";

/// Integer-valued parameters of the Section 4 run: (component, variable, value).
const PARAMETERS: &[(&str, &str, i32)] = &[
    ("controller", "controller", 4),
    ("controller", "reference", 1),
    ("plant", "model", 1),
];

/// An element with attributes, as quick-xml events (quick-xml escapes the attribute values).
fn start<'a>(name: &'a str, attrs: &[(&'a str, &'a str)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for a in attrs {
        e.push_attribute(*a);
    }
    e
}

/// `SystemStructure.ssd`, written with quick-xml.
pub fn system_structure() -> Result<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    w.write_event(Event::Start(start(
        "ssd:SystemStructureDescription",
        &[
            (
                "xmlns:ssc",
                "http://ssp-standard.org/SSP1/SystemStructureCommon",
            ),
            (
                "xmlns:ssd",
                "http://ssp-standard.org/SSP1/SystemStructureDescription",
            ),
            (
                "xmlns:ssv",
                "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
            ),
            ("version", "1.0"),
            ("name", "hydraulic_servo_tsmcspo"),
            ("generationTool", "cargo xtask fmu (tsmcspo-fmu)"),
        ],
    )))?;
    w.write_event(Event::Start(start(
        "ssd:System",
        &[
            ("name", "loop"),
            (
                "description",
                "TSMCSPO controller closing the loop around the hydraulic servo plant, 2 ms communication step (paper Section 4)",
            ),
        ],
    )))?;
    w.write_event(Event::Start(BytesStart::new("ssd:Elements")))?;
    for (name, fmu, connectors) in COMPONENTS {
        let source = format!("resources/{fmu}");
        w.write_event(Event::Start(start(
            "ssd:Component",
            &[
                ("name", name),
                ("type", "application/x-fmu-sharedlibrary"),
                ("source", &source),
            ],
        )))?;
        w.write_event(Event::Start(BytesStart::new("ssd:Connectors")))?;
        for (c, kind) in *connectors {
            w.write_event(Event::Start(start(
                "ssd:Connector",
                &[("name", c), ("kind", kind)],
            )))?;
            w.write_event(Event::Empty(BytesStart::new("ssc:Real")))?;
            w.write_event(Event::End(BytesEnd::new("ssd:Connector")))?;
        }
        w.write_event(Event::End(BytesEnd::new("ssd:Connectors")))?;
        parameter_binding(&mut w, name)?;
        w.write_event(Event::End(BytesEnd::new("ssd:Component")))?;
    }
    w.write_event(Event::End(BytesEnd::new("ssd:Elements")))?;
    w.write_event(Event::Start(BytesStart::new("ssd:Connections")))?;
    for (se, sc, ee, ec) in CONNECTIONS {
        w.write_event(Event::Empty(start(
            "ssd:Connection",
            &[
                ("startElement", se),
                ("startConnector", sc),
                ("endElement", ee),
                ("endConnector", ec),
            ],
        )))?;
    }
    w.write_event(Event::End(BytesEnd::new("ssd:Connections")))?;
    w.write_event(Event::End(BytesEnd::new("ssd:System")))?;
    w.write_event(Event::Empty(start(
        "ssd:DefaultExperiment",
        &[("startTime", "0.0"), ("stopTime", "40.0")],
    )))?;
    w.write_event(Event::End(BytesEnd::new("ssd:SystemStructureDescription")))?;
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    Ok(String::from_utf8(bytes)?)
}

/// The component's part of the parameter set, as its inline ParameterBinding (after its
/// Connectors, as SSP 1.0 orders them), the names without the component prefix.
fn parameter_binding(w: &mut Writer<Vec<u8>>, component: &str) -> Result {
    let own: Vec<_> = PARAMETERS
        .iter()
        .filter(|(c, ..)| *c == component)
        .collect();
    if own.is_empty() {
        return Ok(());
    }
    for tag in [
        "ssd:ParameterBindings",
        "ssd:ParameterBinding",
        "ssd:ParameterValues",
    ] {
        w.write_event(Event::Start(BytesStart::new(tag)))?;
    }
    w.write_event(Event::Start(start(
        "ssv:ParameterSet",
        &[("version", "1.0"), ("name", PARAMETER_SET)],
    )))?;
    w.write_event(Event::Start(BytesStart::new("ssv:Parameters")))?;
    for (_, name, v) in own {
        w.write_event(Event::Start(start("ssv:Parameter", &[("name", name)])))?;
        let value = v.to_string();
        w.write_event(Event::Empty(start("ssv:Integer", &[("value", &value)])))?;
        w.write_event(Event::End(BytesEnd::new("ssv:Parameter")))?;
    }
    for tag in [
        "ssv:Parameters",
        "ssv:ParameterSet",
        "ssd:ParameterValues",
        "ssd:ParameterBinding",
        "ssd:ParameterBindings",
    ] {
        w.write_event(Event::End(BytesEnd::new(tag)))?;
    }
    Ok(())
}

/// Writes the SSP next to the packed FMUs (`fmus` as returned by `pack::build_and_pack`).
pub fn write_ssp(fmus: &[PathBuf]) -> Result {
    let path = fmu_dir().join(SSP_NAME);
    let sources: Vec<&Path> = fmus.iter().map(PathBuf::as_path).collect();
    let inputs = crate::fresh::Inputs::new(SSP_NAME, &sources, &[])?;
    if inputs.fresh() {
        println!("up to date: {}", path.display());
        return Ok(());
    }
    write_ssp_to(&path, fmus)?;
    inputs.record(std::slice::from_ref(&path))?;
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
    zip.write_all(system_structure()?.as_bytes())?;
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
    #![allow(clippy::unwrap_used, clippy::expect_used)]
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
        assert!(system_structure().unwrap().contains("endConnector=\"u\""));
    }

    #[test]
    fn system_structure_is_well_formed_xml_with_every_connection() {
        let xml = system_structure().unwrap();
        let mut reader = quick_xml::Reader::from_str(&xml);
        let (mut depth, mut connections, mut parameters) = (0i32, 0, 0);
        loop {
            match reader.read_event().unwrap() {
                Event::Start(_) => depth += 1,
                Event::End(_) => depth -= 1,
                Event::Empty(e) if e.name().as_ref() == b"ssd:Connection" => connections += 1,
                Event::Empty(e) if e.name().as_ref() == b"ssv:Integer" => parameters += 1,
                Event::Eof => break,
                _ => {}
            }
        }
        assert_eq!(depth, 0);
        assert_eq!(connections, CONNECTIONS.len());
        assert_eq!(parameters, PARAMETERS.len());
    }

    #[test]
    fn parameters_are_bound_on_their_component_without_its_prefix() {
        let xml = system_structure().unwrap();
        let mut reader = quick_xml::Reader::from_str(&xml);
        let (mut component, mut bound) = (None, Vec::new());
        loop {
            match reader.read_event().unwrap() {
                Event::Start(e) if e.name().as_ref() == b"ssd:Component" => {
                    let name = e.try_get_attribute("name").unwrap().unwrap();
                    component = Some(String::from_utf8(name.value.to_vec()).unwrap());
                }
                Event::End(e) if e.name().as_ref() == b"ssd:Component" => component = None,
                Event::Start(e) if e.name().as_ref() == b"ssv:Parameter" => {
                    let name = e.try_get_attribute("name").unwrap().unwrap();
                    let name = String::from_utf8(name.value.to_vec()).unwrap();
                    bound.push((
                        component.clone().expect("a binding outside a component"),
                        name,
                    ));
                }
                Event::Eof => break,
                _ => {}
            }
        }
        let expected: Vec<_> = PARAMETERS
            .iter()
            .map(|(c, n, _)| (c.to_string(), n.to_string()))
            .collect();
        assert_eq!(bound, expected);
    }
}

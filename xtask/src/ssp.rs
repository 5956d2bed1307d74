//! The SSP 1.0 archives `cargo xtask fmu` writes beside the packed FMUs, from one writer and
//! one table per archive ([`ARCHIVES`]):
//!
//! ```text
//! target/fmu/hydraulic_servo_tsmcspo.ssp      the closed loop (system `loop`)
//! ├── SystemStructure.ssd                     components, connectors, connections, each
//! │                                           component's Section 4 parameters as its inline
//! │                                           ParameterBinding
//! └── resources/
//!     ├── tsmcspo.fmu                         component `tsmcspo`
//!     └── hydraulic_servo.fmu                 component `servo`
//!
//! target/fmu/hydraulic_servo_split.ssp        the plant as two FMUs (system `hydraulic_servo`)
//! ├── SystemStructure.ssd                     system connectors u [V] in, theta [rad],
//! │                                           omega [rad/s], theta_meas [rad] out; the seam
//! │                                           valve.Q1, Q2 -> cylinder, cylinder.p1, p2 -> valve
//! └── resources/
//!     ├── hydraulic_servo_valve.fmu           component `valve`
//!     └── hydraulic_servo_cylinder.fmu        component `cylinder`
//!
//! target/fmu/hydraulic_servo_split_tsmcspo.ssp   the loop on the split plant, flat (system
//!                                                `loop`: tsmcspo, valve, cylinder), for
//!                                                SSP masters that read no nested systems
//! ```
//!
//! The loop's connections (INTERFACE.md): servo.theta → tsmcspo.theta, servo.omega →
//! tsmcspo.omega, tsmcspo.u → servo.u. The parameter set `section4_tsmcspo` is the paper's
//! Section 4 with TSMCSPO: the reduced plant (`model` = 1) and the built-in Figure 6 reference
//! (`reference` = 1). Each component carries its own part as a ParameterBinding on the
//! component, named without the component prefix: the placement OSP libcosim and Ecos apply
//! (both ignore system-level bindings named `tsmcspo.reference`; SSP allows either). The
//! selectors are Integer variables, given as `ssv:Integer`.
//!
//! OMSimulator's Python front end resolves a binding's name against the component's path
//! (`model.root.tsmcspo`): a declared connector of that name is found as it is; any other name
//! loses each segment that equals a segment of the path. So the components are named after no
//! variable (a component `controller` turned its selector `controller` into the component
//! itself), and every bound parameter is also declared as a `parameter` connector of its
//! component (the plant's `model` is otherwise dropped as OMSimulator's own top level).
//!
//! What a user of each master does with the loop (docs/loop.md): libcosim applies the bindings
//! by itself; Ecos applies them when `init(parameter_set="section4_tsmcspo")` names the set;
//! fmpy.ssp 0.3.x ignores them (pass them, prefixed with the component name, as
//! `simulate_ssp`'s `parameter_set`), starts every connector at 0 instead of the FMUs' initial
//! outputs. All three step the components in parallel (Jacobi: the plant gets the controller's
//! u of the previous step, one step of delay compared with the native master's sequential
//! coupling).
//!
//! The split plant is a plant system for `closed-loop identify`, `loop` and the studies
//! (`--plant target/fmu/hydraulic_servo_split.ssp`): its top connectors carry the plant's own
//! names, so it needs no mapping, and its parameters are `valve.NAME` and `cylinder.NAME`.
//! The valve's flows depend directly on the pressures (its ModelStructure), the cylinder's
//! outputs on no input (its pressures are states): a Gauss-Seidel master steps the cylinder
//! first on the flows of the previous step, then the valve on the new pressures.

use crate::Result;
use crate::pack::{Scope, build_and_pack_with, pack_key};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use std::io::Write;
use std::path::{Path, PathBuf};

/// A connector: name, kind and unit (empty: none declared).
type Connector = (&'static str, &'static str, &'static str);

/// A component: name, FMU file, connectors.
type Component = (&'static str, &'static str, &'static [Connector]);

/// (start element, start connector, end element, end connector); an empty element is the
/// system's own connector.
type Connection = (&'static str, &'static str, &'static str, &'static str);

/// An SSP unit: name, the SI base-unit exponents as `ssc:BaseUnit` attributes.
type Unit = (&'static str, &'static [(&'static str, &'static str)]);

/// A parameter set: its name and its Integer values as (component, variable, value).
type ParameterSet = (&'static str, &'static [(&'static str, &'static str, i32)]);

/// One SSP archive: its file in target/fmu/, the system and what it holds.
pub struct Archive {
    pub file: &'static str,
    name: &'static str,
    system: &'static str,
    description: &'static str,
    connectors: &'static [Connector],
    components: &'static [Component],
    connections: &'static [Connection],
    parameters: Option<ParameterSet>,
    units: &'static [Unit],
    /// `ssd:DefaultExperiment`'s stop time, when the archive is an experiment.
    stop_time: Option<&'static str>,
}

/// The controller's component in the loops: named after no variable of its FMU (nor of the
/// plant's), so OMSimulator resolves the selector `controller` to the variable.
pub const CONTROLLER: &str = "tsmcspo";

/// The one-FMU plant's component in [`LOOP`].
pub const PLANT: &str = "servo";

/// The closed loop of Section 4.
pub const LOOP: Archive = Archive {
    file: "hydraulic_servo_tsmcspo.ssp",
    name: "hydraulic_servo_tsmcspo",
    system: "loop",
    description: "TSMCSPO controller closing the loop around the hydraulic servo plant, 2 ms communication step (paper Section 4)",
    connectors: &[],
    components: &[
        (
            CONTROLLER,
            "tsmcspo.fmu",
            &[
                ("theta", "input", ""),
                ("omega", "input", ""),
                ("u", "output", ""),
                ("theta_d", "output", ""),
                ("psi_hat", "output", ""),
            ],
        ),
        (
            PLANT,
            "hydraulic_servo.fmu",
            &[
                ("u", "input", ""),
                ("theta", "output", ""),
                ("omega", "output", ""),
                ("theta_meas", "output", ""),
            ],
        ),
    ],
    connections: &[
        (PLANT, "theta", CONTROLLER, "theta"),
        (PLANT, "omega", CONTROLLER, "omega"),
        (CONTROLLER, "u", PLANT, "u"),
    ],
    parameters: Some((
        PARAMETER_SET,
        &[
            (CONTROLLER, "controller", 4),
            (CONTROLLER, "reference", 1),
            (PLANT, "model", 1),
        ],
    )),
    units: &[],
    stop_time: Some("40.0"),
};

/// The name of the loop's parameter set, which Ecos's `init(parameter_set=...)` names.
pub const PARAMETER_SET: &str = "section4_tsmcspo";

/// The nonlinear plant split at the valve/cylinder seam, as a plant system.
pub const SPLIT_PLANT: Archive = Archive {
    file: "hydraulic_servo_split.ssp",
    name: "hydraulic_servo_split",
    system: "hydraulic_servo",
    description: "The nonlinear hydraulic servo (plant/README.md) as two FMUs coupled at the valve/cylinder seam: the valve's flows into the cylinder's chambers, the chamber pressures back",
    connectors: &[
        ("u", "input", "V"),
        ("theta", "output", "rad"),
        ("omega", "output", "rad/s"),
        ("theta_meas", "output", "rad"),
    ],
    components: &[VALVE, CYLINDER],
    connections: &[
        ("", "u", "valve", "u"),
        SEAM[0],
        SEAM[1],
        SEAM[2],
        SEAM[3],
        ("cylinder", "theta", "", "theta"),
        ("cylinder", "omega", "", "omega"),
        ("cylinder", "theta_meas", "", "theta_meas"),
    ],
    parameters: None,
    units: SPLIT_UNITS,
    stop_time: None,
};

/// The split plant's valve: command and chamber pressures in, flows out.
const VALVE: Component = (
    "valve",
    "hydraulic_servo_valve.fmu",
    &[
        ("u", "input", "V"),
        ("p1", "input", "Pa"),
        ("p2", "input", "Pa"),
        ("Q1", "output", "m3/s"),
        ("Q2", "output", "m3/s"),
    ],
);

/// The split plant's cylinder: flows in, the link and the chamber pressures out.
const CYLINDER: Component = (
    "cylinder",
    "hydraulic_servo_cylinder.fmu",
    &[
        ("Q1", "input", "m3/s"),
        ("Q2", "input", "m3/s"),
        ("theta", "output", "rad"),
        ("omega", "output", "rad/s"),
        ("theta_meas", "output", "rad"),
        ("p1", "output", "Pa"),
        ("p2", "output", "Pa"),
    ],
);

/// The valve/cylinder seam: the flows into the chambers, the chamber pressures back.
const SEAM: [Connection; 4] = [
    ("valve", "Q1", "cylinder", "Q1"),
    ("valve", "Q2", "cylinder", "Q2"),
    ("cylinder", "p1", "valve", "p1"),
    ("cylinder", "p2", "valve", "p2"),
];

/// The units of the split plant's connectors (and the controller's beside it).
const SPLIT_UNITS: &[Unit] = &[
    ("V", &[("kg", "1"), ("m", "2"), ("s", "-3"), ("A", "-1")]),
    ("Pa", &[("kg", "1"), ("m", "-1"), ("s", "-2")]),
    ("m3/s", &[("m", "3"), ("s", "-1")]),
    ("rad", &[("rad", "1")]),
    ("rad/s", &[("rad", "1"), ("s", "-1")]),
];

/// The closed loop with the split plant, one flat system of three components (SSP masters
/// such as OSP libcosim and Ecos read neither nested systems nor system connectors): the
/// controller's part of the Section 4 set as in [`LOOP`], the plant the nonlinear one.
pub const SPLIT_LOOP: Archive = Archive {
    file: "hydraulic_servo_split_tsmcspo.ssp",
    name: "hydraulic_servo_split_tsmcspo",
    system: "loop",
    description: "TSMCSPO controller closing the loop around the nonlinear hydraulic servo as two FMUs, valve and cylinder, 2 ms communication step",
    connectors: &[],
    components: &[
        (
            CONTROLLER,
            "tsmcspo.fmu",
            &[
                ("theta", "input", "rad"),
                ("omega", "input", "rad/s"),
                ("u", "output", "V"),
                ("theta_d", "output", "rad"),
            ],
        ),
        VALVE,
        CYLINDER,
    ],
    connections: &[
        (CONTROLLER, "u", "valve", "u"),
        SEAM[0],
        SEAM[1],
        SEAM[2],
        SEAM[3],
        ("cylinder", "theta", CONTROLLER, "theta"),
        ("cylinder", "omega", CONTROLLER, "omega"),
    ],
    parameters: Some((
        PARAMETER_SET,
        &[(CONTROLLER, "controller", 4), (CONTROLLER, "reference", 1)],
    )),
    units: SPLIT_UNITS,
    stop_time: Some("40.0"),
};

/// Every archive `cargo xtask fmu` writes.
pub const ARCHIVES: &[&Archive] = &[&LOOP, &SPLIT_PLANT, &SPLIT_LOOP];

/// An element with attributes, as quick-xml events (quick-xml escapes the attribute values).
fn start<'a>(name: &'a str, attrs: &[(&'a str, &'a str)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for a in attrs {
        e.push_attribute(*a);
    }
    e
}

/// `ssd:Connectors`: each connector with its `ssc:Real` (and its unit), then each bound
/// parameter in `bound` as a `parameter` connector with its `ssc:Integer` (the name under which
/// OMSimulator finds a binding as it is written).
fn connectors(w: &mut Writer<Vec<u8>>, connectors: &[Connector], bound: &[&str]) -> Result {
    if connectors.is_empty() && bound.is_empty() {
        return Ok(());
    }
    w.write_event(Event::Start(BytesStart::new("ssd:Connectors")))?;
    let reals = connectors.iter().map(|(name, kind, unit)| {
        let real = if unit.is_empty() {
            start("ssc:Real", &[])
        } else {
            start("ssc:Real", &[("unit", unit)])
        };
        (*name, *kind, real)
    });
    let integers = bound
        .iter()
        .map(|name| (*name, "parameter", start("ssc:Integer", &[])));
    for (name, kind, value_type) in reals.chain(integers) {
        w.write_event(Event::Start(start(
            "ssd:Connector",
            &[("name", name), ("kind", kind)],
        )))?;
        w.write_event(Event::Empty(value_type))?;
        w.write_event(Event::End(BytesEnd::new("ssd:Connector")))?;
    }
    w.write_event(Event::End(BytesEnd::new("ssd:Connectors")))?;
    Ok(())
}

impl Archive {
    /// `SystemStructure.ssd`, written with quick-xml.
    pub fn system_structure(&self) -> Result<String> {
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
                ("name", self.name),
                ("generationTool", "cargo xtask fmu (tsmcspo-fmu)"),
            ],
        )))?;
        w.write_event(Event::Start(start(
            "ssd:System",
            &[("name", self.system), ("description", self.description)],
        )))?;
        connectors(&mut w, self.connectors, &[])?;
        w.write_event(Event::Start(BytesStart::new("ssd:Elements")))?;
        for (name, fmu, own) in self.components {
            let source = format!("resources/{fmu}");
            w.write_event(Event::Start(start(
                "ssd:Component",
                &[
                    ("name", name),
                    ("type", "application/x-fmu-sharedlibrary"),
                    ("source", &source),
                ],
            )))?;
            let bound: Vec<&str> = self.bound(name).map(|(_, n, _)| *n).collect();
            connectors(&mut w, own, &bound)?;
            self.parameter_binding(&mut w, name)?;
            w.write_event(Event::End(BytesEnd::new("ssd:Component")))?;
        }
        w.write_event(Event::End(BytesEnd::new("ssd:Elements")))?;
        w.write_event(Event::Start(BytesStart::new("ssd:Connections")))?;
        for (se, sc, ee, ec) in self.connections {
            let mut attrs = Vec::new();
            if !se.is_empty() {
                attrs.push(("startElement", *se));
            }
            attrs.push(("startConnector", *sc));
            if !ee.is_empty() {
                attrs.push(("endElement", *ee));
            }
            attrs.push(("endConnector", *ec));
            w.write_event(Event::Empty(start("ssd:Connection", &attrs)))?;
        }
        w.write_event(Event::End(BytesEnd::new("ssd:Connections")))?;
        w.write_event(Event::End(BytesEnd::new("ssd:System")))?;
        if !self.units.is_empty() {
            w.write_event(Event::Start(BytesStart::new("ssd:Units")))?;
            for (name, exponents) in self.units {
                w.write_event(Event::Start(start("ssc:Unit", &[("name", name)])))?;
                w.write_event(Event::Empty(start("ssc:BaseUnit", exponents)))?;
                w.write_event(Event::End(BytesEnd::new("ssc:Unit")))?;
            }
            w.write_event(Event::End(BytesEnd::new("ssd:Units")))?;
        }
        if let Some(stop) = self.stop_time {
            w.write_event(Event::Empty(start(
                "ssd:DefaultExperiment",
                &[("startTime", "0.0"), ("stopTime", stop)],
            )))?;
        }
        w.write_event(Event::End(BytesEnd::new("ssd:SystemStructureDescription")))?;
        let mut bytes = w.into_inner();
        bytes.push(b'\n');
        Ok(String::from_utf8(bytes)?)
    }

    /// The component's part of the parameter set: (component, variable, value).
    fn bound<'a>(
        &self,
        component: &'a str,
    ) -> impl Iterator<Item = &'static (&'static str, &'static str, i32)> + 'a {
        let parameters = self.parameters.map_or(&[][..], |(_, p)| p);
        parameters.iter().filter(move |(c, ..)| *c == component)
    }

    /// The component's part of the parameter set, as its inline ParameterBinding (after its
    /// Connectors, as SSP 1.0 orders them), the names without the component prefix.
    fn parameter_binding(&self, w: &mut Writer<Vec<u8>>, component: &str) -> Result {
        let Some((set, _)) = self.parameters else {
            return Ok(());
        };
        let own: Vec<_> = self.bound(component).collect();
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
            &[("version", "1.0"), ("name", set)],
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

    /// Writes the archive to `path`, its FMUs taken from `fmus` (FMI 2.0, as
    /// `pack::build_and_pack_with` returns them).
    pub fn write_to(&self, path: &Path, fmus: &[PathBuf]) -> Result {
        let file = std::fs::File::create(path)?;
        let mut zip = zip::ZipWriter::new(file);
        let deflated = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .last_modified_time(zip::DateTime::default());
        // The FMUs are zip archives already.
        let stored = deflated.compression_method(zip::CompressionMethod::Stored);
        zip.start_file("SystemStructure.ssd", deflated)?;
        zip.write_all(self.system_structure()?.as_bytes())?;
        for (_, fmu, _) in self.components {
            let source = fmus
                .iter()
                .find(|p| p.file_name().is_some_and(|f| f == *fmu))
                .ok_or_else(|| format!("{fmu} was not packed; cannot write {}", self.file))?;
            zip.start_file(format!("resources/{fmu}"), stored)?;
            zip.write_all(&std::fs::read(source)?)?;
        }
        zip.finish()?;
        Ok(())
    }
}

/// Writes every archive into `dir`, next to the packed FMUs (`fmus` as returned by
/// `pack::build_and_pack_with`).
pub fn write_ssp(dir: &Path, fmus: &[PathBuf]) -> Result {
    let sources: Vec<&Path> = fmus.iter().map(PathBuf::as_path).collect();
    for archive in ARCHIVES {
        let path = dir.join(archive.file);
        let inputs = crate::fresh::Inputs::new(&pack_key(dir, archive.file), &sources, &[])?;
        if inputs.fresh() {
            println!("up to date: {}", path.display());
            continue;
        }
        archive.write_to(&path, fmus)?;
        inputs.record(std::slice::from_ref(&path))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Builds and packs the FMUs for `scope`, then writes the archives of their systems: what every
/// task that runs them needs in the scope's folder (`Scope::dir`).
pub fn pack_with_systems(scope: Scope) -> Result {
    write_ssp(&scope.dir(), &build_and_pack_with(scope)?)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;

    /// The declared connector at one end of a connection: (kind, unit).
    fn end(archive: &Archive, element: &str, connector: &str) -> (&'static str, &'static str) {
        let own = if element.is_empty() {
            archive.connectors
        } else {
            archive
                .components
                .iter()
                .find(|(name, ..)| *name == element)
                .unwrap_or_else(|| panic!("{}: no component {element}", archive.file))
                .2
        };
        let (_, kind, unit) = own
            .iter()
            .find(|(name, ..)| *name == connector)
            .unwrap_or_else(|| panic!("{}: no connector {element}.{connector}", archive.file));
        (kind, unit)
    }

    #[test]
    fn every_input_connector_is_connected_from_a_source_of_its_unit() {
        for archive in ARCHIVES {
            // Values flow into component inputs and out of the system's outputs.
            let sinks = archive
                .components
                .iter()
                .flat_map(|(name, _, cs)| cs.iter().map(move |c| (*name, c)))
                .filter(|(_, (_, kind, _))| *kind == "input")
                .chain(
                    archive
                        .connectors
                        .iter()
                        .map(|c| ("", c))
                        .filter(|(_, (_, kind, _))| *kind == "output"),
                );
            for (element, (connector, _, unit)) in sinks {
                let incoming: Vec<_> = archive
                    .connections
                    .iter()
                    .filter(|(_, _, ee, ec)| *ee == element && ec == connector)
                    .collect();
                assert_eq!(incoming.len(), 1, "{}: {element}.{connector}", archive.file);
                let (se, sc, ..) = incoming[0];
                let (kind, source_unit) = end(archive, se, sc);
                let source_kind = if se.is_empty() { "input" } else { "output" };
                assert_eq!(kind, source_kind, "{}: {se}.{sc}", archive.file);
                assert_eq!(source_unit, *unit, "{}: {se}.{sc}", archive.file);
                let defined = unit.is_empty() || archive.units.iter().any(|(u, _)| u == unit);
                assert!(defined, "{}: the unit {unit} is not defined", archive.file);
            }
        }
        assert!(
            LOOP.system_structure()
                .unwrap()
                .contains("endConnector=\"u\"")
        );
    }

    #[test]
    fn system_structure_is_well_formed_xml_with_every_connection() {
        for archive in ARCHIVES {
            let xml = archive.system_structure().unwrap();
            let mut reader = quick_xml::Reader::from_str(&xml);
            let (mut depth, mut connections, mut parameters, mut units) = (0i32, 0, 0, 0);
            loop {
                match reader.read_event().unwrap() {
                    Event::Start(e) => {
                        depth += 1;
                        units += usize::from(e.name().as_ref() == b"ssc:Unit");
                    }
                    Event::End(_) => depth -= 1,
                    Event::Empty(e) if e.name().as_ref() == b"ssd:Connection" => connections += 1,
                    Event::Empty(e) if e.name().as_ref() == b"ssv:Integer" => parameters += 1,
                    Event::Eof => break,
                    _ => {}
                }
            }
            assert_eq!(depth, 0, "{}", archive.file);
            assert_eq!(connections, archive.connections.len(), "{}", archive.file);
            assert_eq!(
                parameters,
                archive.parameters.map_or(0, |(_, p)| p.len()),
                "{}",
                archive.file
            );
            assert_eq!(units, archive.units.len(), "{}", archive.file);
        }
    }

    #[test]
    fn parameters_are_bound_on_their_component_without_its_prefix_and_declared_as_its_connectors() {
        let name_of = |e: &BytesStart| {
            let name = e.try_get_attribute("name").unwrap().unwrap();
            String::from_utf8(name.value.to_vec()).unwrap()
        };
        for archive in [&LOOP, &SPLIT_LOOP] {
            let xml = archive.system_structure().unwrap();
            let mut reader = quick_xml::Reader::from_str(&xml);
            let (mut component, mut connector) = (None, None);
            let (mut bound, mut declared) = (Vec::new(), Vec::new());
            loop {
                match reader.read_event().unwrap() {
                    Event::Start(e) if e.name().as_ref() == b"ssd:Component" => {
                        component = Some(name_of(&e));
                    }
                    Event::End(e) if e.name().as_ref() == b"ssd:Component" => component = None,
                    Event::Start(e) if e.name().as_ref() == b"ssd:Connector" => {
                        let kind = e.try_get_attribute("kind").unwrap().unwrap();
                        connector = (kind.value.as_ref() == b"parameter").then(|| name_of(&e));
                    }
                    Event::Empty(e) if e.name().as_ref() == b"ssc:Integer" => {
                        let name = connector
                            .take()
                            .expect("an Integer connector not a parameter");
                        declared.push((component.clone().expect("outside a component"), name));
                    }
                    Event::Start(e) if e.name().as_ref() == b"ssv:Parameter" => {
                        let name = component.clone().expect("a binding outside a component");
                        bound.push((name, name_of(&e)));
                    }
                    Event::Eof => break,
                    _ => {}
                }
            }
            let expected: Vec<_> = archive
                .parameters
                .unwrap()
                .1
                .iter()
                .map(|(c, n, _)| (c.to_string(), n.to_string()))
                .collect();
            assert_eq!(bound, expected, "{}", archive.file);
            assert_eq!(declared, expected, "{}", archive.file);
        }
    }
}

//! A wrapper: an SSP 1.0 system that holds the user's plant unchanged as one element (a
//! referenced `.ssp` or `.ssd`, see [`system`](crate::ssp::system)) beside a component named
//! `controller`, and says with its connections where the controller plugs in:
//!
//! ```text
//!   controller.u      -> X   (LinearTransformation: X = factor · u + offset)  the command
//!   Y -> controller.theta    (factor: theta = factor · Y)                    the position
//!   Z -> controller.omega    (factor, optional)                              the velocity
//! ```
//!
//! X, Y and Z are connectors of the wrapper's elements (`plant.position`, `amplifier.u`) or,
//! with a dotted name, connectors inside the plant (`plant.axis.coil_a`). Anything else in the
//! wrapper (an amplifier card between `controller.u` and the coils, other components) is part
//! of the plant system the master steps. The controller component stands for the controller
//! the master runs (its own FMU); its ParameterBindings, and the wrapper's bindings of
//! `controller.NAME`, are the controller's parameters. What the master cannot feed the
//! controller (other connections into it, an offset on the position) is refused by name.

use crate::Result;
use crate::import::archive::Structure;
use crate::plant::is_system;
use crate::plant::mapping::{Mapping, Port};
use crate::ssp::system::{Element, End, Flat, Ports, SystemDescription, compose, conversion, role};
use std::path::Path;

/// The component a wrapper's controller is.
pub const CONTROLLER: &str = "controller";

/// A wrapper split into the plant the master steps and the controller's mapping.
#[derive(Debug)]
pub struct Wrapper {
    /// The wrapper without the controller and its connections.
    pub plant: SystemDescription,
    pub mapping: Mapping,
    /// What the master tells the user about the split.
    pub notes: Vec<String>,
}

/// A connection end as the master names connectors: `element.connector`, or a connector of
/// the top system.
fn master_name(end: &End) -> String {
    match &end.element {
        Some(e) => format!("{e}.{}", end.connector),
        None => end.connector.clone(),
    }
}

impl Wrapper {
    /// `Some` when the top system holds a component `controller`: the description is a wrapper.
    pub fn split(description: &SystemDescription) -> Result<Option<Wrapper>> {
        let top = &description.system;
        let Some(controller) = top.elements.iter().find_map(|e| match e {
            Element::Component(c) if c.name == CONTROLLER => Some(c),
            _ => None,
        }) else {
            return Ok(None);
        };
        let mut plant = description.clone();
        plant.system.elements.retain(|e| match e {
            Element::Component(c) => c.name != CONTROLLER,
            Element::System(_) => true,
        });
        let prefix = format!("{CONTROLLER}.");
        // The controller's parameters: its own bindings, then the wrapper's (which win), in
        // the controller's units.
        let of_controller = |p: &&crate::ssp::system::Parameter| p.name.starts_with(&prefix);
        if let Some(p) = controller
            .parameters
            .iter()
            .chain(plant.system.parameters.iter().filter(of_controller))
            .find(|p| p.unit.is_some())
        {
            return Err(format!(
                "the controller's parameter {} has a unit: give it in the controller's unit (docs/INTERFACE.md), without one",
                p.name
            )
            .into());
        }
        let mut controller_params: Vec<(String, String)> = controller
            .parameters
            .iter()
            .map(|p| (p.name.clone(), p.value.clone()))
            .collect();
        plant
            .system
            .parameters
            .retain(|p| match p.name.strip_prefix(&prefix) {
                Some(rest) => {
                    controller_params.push((rest.to_string(), p.value.clone()));
                    false
                }
                None => true,
            });
        let (mut input, mut position, mut velocity) = (None, None, None);
        let mut kept = Vec::new();
        for c in &top.connections {
            let side = |e: &End| e.element.as_deref() == Some(CONTROLLER);
            let (ours, other) = match (side(&c.start), side(&c.end)) {
                (false, false) => {
                    kept.push(c.clone());
                    continue;
                }
                (true, false) => (&c.start, &c.end),
                (false, true) => (&c.end, &c.start),
                (true, true) => {
                    return Err("a connection from the controller to itself".into());
                }
            };
            let written = format!(
                "the wrapper's connection {} -> {}",
                master_name(&c.start),
                master_name(&c.end)
            );
            // The units of both ends, when both declare one and the connection converts.
            let unit = |e: &End| role(top, e).1;
            let mut transformation = (c.factor, c.offset);
            if let (false, Some(a), Some(b)) = (
                c.suppress_unit_conversion,
                unit(if ours.connector == "u" { ours } else { other }),
                unit(if ours.connector == "u" { other } else { ours }),
            ) {
                if a != b {
                    let converted = conversion(&description.units, &a, &b)
                        .map_err(|e| format!("{written}: {e}"))?;
                    transformation = compose(converted, transformation);
                }
            }
            let port = Port {
                name: master_name(other),
                gain: transformation.0,
                offset: transformation.1,
            };
            if port.gain == 0.0 {
                return Err(format!("{written}: a factor of 0 disconnects the controller").into());
            }
            let slot = match ours.connector.as_str() {
                "u" => &mut input,
                "theta" | "omega" if port.offset != 0.0 => {
                    return Err(format!(
                        "{written}: an offset into controller.{} is not supported (the controller takes a gain on its measurements); shift the plant's output instead",
                        ours.connector
                    )
                    .into());
                }
                "theta" => &mut position,
                "omega" => &mut velocity,
                other => {
                    return Err(format!(
                        "{written}: this master feeds the controller u, theta and omega only (controller.{other} is its own: the reference is built in or --reference-csv)"
                    )
                    .into());
                }
            };
            if slot.replace(port).is_some() {
                return Err(format!(
                    "{written}: controller.{} is connected twice",
                    ours.connector
                )
                .into());
            }
        }
        plant.system.connections = kept;
        let input = input.ok_or("the wrapper has no connection from controller.u")?;
        let position = position.ok_or("the wrapper has no connection to controller.theta")?;
        let notes = vec![format!(
            "wrapper {}: the controller plugs in at {} (= {} * u + {}), theta = {} * {}{}; the component controller ({}) stands for the controller this master runs",
            description.name,
            input.name,
            input.gain,
            input.offset,
            position.gain,
            position.name,
            velocity
                .as_ref()
                .map(|v: &Port| format!(", omega = {} * {}", v.gain, v.name))
                .unwrap_or_default(),
            controller.source.display()
        )];
        Ok(Some(Wrapper {
            plant,
            mapping: Mapping {
                plant: None,
                input,
                position,
                velocity,
                truth: None,
                measured: None,
                plant_params: Vec::new(),
                controller_params,
            },
            notes,
        }))
    }

    /// The master's ports on the plant: it drives the command connector and reads the
    /// position and the velocity.
    pub fn ports(&self) -> Ports {
        Ports {
            drive: vec![self.mapping.input.name.clone()],
            read: std::iter::once(&self.mapping.position)
                .chain(&self.mapping.velocity)
                .map(|p| p.name.clone())
                .collect(),
            insert: Vec::new(),
        }
    }
}

/// The annotation type of the mapping form's `<Truth connector="..." factor="..."/>`.
const MAPPING_ANNOTATION: &str = "org.tsmcspo.mapping";

impl Mapping {
    /// Reads the mapping form of an SSP 1.0 `.ssd`: a wrapper whose plant is one FMU component
    /// (see [`crate::plant::mapping`]), read by the same reader and with the same rules as any
    /// wrapper; its connectors are named as the plant FMU names them.
    pub fn from_ssd(path: &Path) -> Result<Mapping> {
        Mapping::from_description(&SystemDescription::open(path)?, &Structure::of_fmu)
            .map_err(|e| format!("{}: {e}", path.display()).into())
    }

    /// The mapping form of a read description; `structure_of` reads the units the plant FMU
    /// declares, to which its parameter values are converted.
    pub fn from_description(
        description: &SystemDescription,
        structure_of: &dyn Fn(&Path) -> Result<Structure>,
    ) -> Result<Mapping> {
        let wrapper = Wrapper::split(description)?.ok_or("no component named `controller`")?;
        let plant = match wrapper.plant.system.elements.as_slice() {
            [Element::Component(c)] => c,
            elements => {
                return Err(format!(
                    "expected one plant component beside `controller`, found {}",
                    elements.len()
                )
                .into());
            }
        };
        let prefix = format!("{}.", plant.name);
        let of_plant = |port: Port| Port {
            name: port
                .name
                .strip_prefix(&prefix)
                .map_or(port.name.clone(), str::to_string),
            ..port
        };
        let flat = Flat::with_ports(&wrapper.plant, &Ports::default(), structure_of)?;
        let plant_params = flat
            .components
            .into_iter()
            .next()
            .map(|c| c.parameters)
            .unwrap_or_default();
        let mut truth = None;
        for annotation in &description.annotations {
            if annotation.kind != MAPPING_ANNOTATION {
                continue;
            }
            for t in annotation.content.iter().filter(|t| t.name == "Truth") {
                truth = Some(Port {
                    name: t
                        .attr("connector")
                        .ok_or("<Truth> needs connector=")?
                        .to_string(),
                    gain: t.number("factor", 1.0)?,
                    offset: 0.0,
                });
            }
        }
        let mapping = wrapper.mapping;
        Ok(Mapping {
            plant: Some(plant.source.clone()),
            input: of_plant(mapping.input),
            position: of_plant(mapping.position),
            velocity: mapping.velocity.map(of_plant),
            truth,
            measured: None,
            plant_params,
            controller_params: mapping.controller_params,
        })
    }
}

/// The wrapper at `path`, if the system there is one (its top holds a component
/// `controller`); `None` for an FMU or a plain system.
pub fn open(path: &Path) -> Result<Option<Wrapper>> {
    if !is_system(path) {
        return Ok(None);
    }
    Wrapper::split(&SystemDescription::open(path)?)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// A wrapper around an inline plant system (a referenced one is the same to the split):
    /// the command through an amplifier component, the position and the velocity out of the
    /// plant's connectors, parameters of the controller at two places.
    const WRAPPER: &str = r#"<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="w">
  <ssd:System name="loop">
    <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
      <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
        <ssv:Parameter name="controller.J1"><ssv:Real value="0.8"/></ssv:Parameter>
        <ssv:Parameter name="plant.cyl.mass"><ssv:Real value="100"/></ssv:Parameter>
      </ssv:Parameters></ssv:ParameterSet>
    </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:Component name="controller" source="resources/tsmcspo.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="output"><ssc:Real unit="V"/></ssd:Connector>
          <ssd:Connector name="theta" kind="input"/>
          <ssd:Connector name="omega" kind="input"/>
        </ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="c"><ssv:Parameters>
            <ssv:Parameter name="D1"><ssv:Real value="15"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="amplifier" source="resources/valve_amplifier.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real unit="mV"/></ssd:Connector>
          <ssd:Connector name="i_a" kind="output"/>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:System name="plant">
        <ssd:Connectors><ssd:Connector name="x" kind="output"/></ssd:Connectors>
        <ssd:Elements>
          <ssd:Component name="cyl" source="resources/cyl.fmu">
            <ssd:Connectors>
              <ssd:Connector name="i" kind="input"/>
              <ssd:Connector name="x" kind="output"/>
              <ssd:Connector name="v" kind="output"/>
            </ssd:Connectors>
          </ssd:Component>
        </ssd:Elements>
        <ssd:Connections>
          <ssd:Connection startElement="cyl" startConnector="x" endConnector="x"/>
        </ssd:Connections>
      </ssd:System>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="controller" startConnector="u" endElement="amplifier" endConnector="u">
        <ssc:LinearTransformation factor="2" offset="0.5"/>
      </ssd:Connection>
      <ssd:Connection startElement="amplifier" startConnector="i_a" endElement="plant" endConnector="cyl.i"/>
      <ssd:Connection startElement="plant" startConnector="x" endElement="controller" endConnector="theta">
        <ssc:LinearTransformation factor="2"/>
      </ssd:Connection>
      <ssd:Connection startElement="controller" startConnector="omega" endElement="plant" endConnector="cyl.v">
        <ssc:LinearTransformation factor="3"/>
      </ssd:Connection>
    </ssd:Connections>
  </ssd:System>
  <ssd:Units>
    <ssc:Unit name="V"><ssc:BaseUnit kg="1" m="2" s="-3" A="-1"/></ssc:Unit>
    <ssc:Unit name="mV"><ssc:BaseUnit kg="1" m="2" s="-3" A="-1" factor="0.001"/></ssc:Unit>
  </ssd:Units>
</ssd:SystemStructureDescription>"#;

    fn split(text: &str) -> Result<Option<Wrapper>> {
        Wrapper::split(&SystemDescription::parse(text, Path::new("/d"))?)
    }

    #[test]
    fn the_connections_to_the_controller_are_the_mapping_and_the_rest_is_the_plant() {
        let w = split(WRAPPER).unwrap().unwrap();
        let m = &w.mapping;
        // u [V] -> amplifier.u [mV]: converted, then transformed in mV (as every connection).
        assert_eq!(
            (m.input.name.as_str(), m.input.gain, m.input.offset),
            ("amplifier.u", 2000.0, 0.5)
        );
        assert_eq!(
            (m.position.name.as_str(), m.position.gain),
            ("plant.x", 2.0)
        );
        // Written end to start, and reaching into the plant.
        let v = m.velocity.as_ref().unwrap();
        assert_eq!((v.name.as_str(), v.gain), ("plant.cyl.v", 3.0));
        assert_eq!(
            m.controller_params,
            vec![("D1".into(), "15".into()), ("J1".into(), "0.8".into())]
        );
        let plant = &w.plant.system;
        assert!(
            plant
                .elements
                .iter()
                .all(|e| !matches!(e, Element::Component(c) if c.name == CONTROLLER))
        );
        assert_eq!(plant.connections.len(), 1);
        let bound: Vec<(&str, &str)> = plant
            .parameters
            .iter()
            .map(|p| (p.name.as_str(), p.value.as_str()))
            .collect();
        assert_eq!(bound, [("plant.cyl.mass", "100")]);
        let ports = w.ports();
        assert_eq!(ports.drive, vec!["amplifier.u"]);
        assert_eq!(ports.read, vec!["plant.x", "plant.cyl.v"]);
        // A system without a controller is no wrapper.
        let plain = WRAPPER.replace(r#"name="controller""#, r#"name="pilot""#);
        assert!(split(&plain).unwrap().is_none());
    }

    #[test]
    fn what_the_master_cannot_feed_the_controller_is_refused_by_name() {
        let refused = |from: &str, to: &str| {
            assert!(WRAPPER.contains(from), "{from}");
            split(&WRAPPER.replacen(from, to, 1))
                .unwrap_err()
                .to_string()
        };
        let theta = r#"endElement="controller" endConnector="theta">
        <ssc:LinearTransformation factor="2"/>"#;
        let e = refused(
            theta,
            r#"endElement="controller" endConnector="theta_ref">
        <ssc:LinearTransformation factor="2"/>"#,
        );
        assert!(
            e.contains("plant.x -> controller.theta_ref: this master feeds the controller u, theta and omega only"),
            "{e}"
        );
        let e = refused(
            theta,
            r#"endElement="controller" endConnector="theta">
        <ssc:LinearTransformation factor="2" offset="1"/>"#,
        );
        assert!(
            e.contains("an offset into controller.theta is not supported"),
            "{e}"
        );
        let e = refused(theta, r#"endElement="controller" endConnector="omega">"#);
        assert!(e.contains("controller.omega is connected twice"), "{e}");
        let e = refused(
            r#"startElement="controller" startConnector="u" endElement="amplifier""#,
            r#"startElement="amplifier" startConnector="i_a" endElement="amplifier""#,
        );
        assert!(e.contains("no connection from controller.u"), "{e}");
    }

    /// The mapping form: the controller and one plant FMU, parameters bound at the top.
    const MAPPING_FORM: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="x">
  <ssd:System name="loop">
    <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
      <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
        <ssv:Parameter name="cyl.x_start"><ssv:Real value="0.1"/></ssv:Parameter>
        <ssv:Parameter name="controller.reference"><ssv:Integer value="1"/></ssv:Parameter>
      </ssv:Parameters></ssv:ParameterSet>
    </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:Component name="controller" source="resources/tsmcspo.fmu"/>
      <ssd:Component name="cyl" source="Cyl &amp; Co.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="controller" startConnector="u" endElement="cyl" endConnector="i_coil">
        <ssc:LinearTransformation factor="80" offset="2.5"/>
      </ssd:Connection>
      <ssd:Connection startElement="cyl" startConnector="rod" endElement="controller" endConnector="theta">
        <ssc:LinearTransformation factor="2"/>
      </ssd:Connection>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>"#;

    fn no_fmu(_: &Path) -> Result<Structure> {
        Err("no FMU".into())
    }

    fn mapping_form(
        text: &str,
        structure_of: &dyn Fn(&Path) -> Result<Structure>,
    ) -> Result<Mapping> {
        Mapping::from_description(
            &SystemDescription::parse(text, Path::new("/d"))?,
            structure_of,
        )
    }

    #[test]
    fn the_mapping_form_reads_connections_transformations_and_parameters() {
        let m = mapping_form(MAPPING_FORM, &no_fmu).unwrap();
        assert_eq!(m.plant, Some(std::path::PathBuf::from("/d/Cyl & Co.fmu")));
        assert_eq!(
            (m.input.name.as_str(), m.input.gain, m.input.offset),
            ("i_coil", 80.0, 2.5)
        );
        assert_eq!((m.position.name.as_str(), m.position.gain), ("rod", 2.0));
        assert_eq!(m.velocity, None);
        assert_eq!(m.plant_params, vec![("x_start".into(), "0.1".into())]);
        assert_eq!(m.controller_params, vec![("reference".into(), "1".into())]);
    }

    /// `--ssd FILE` and a wrapper read a file with one reader: the binding's prefix, the
    /// connectors' units, a value's unit and the refusals count the same for both.
    #[test]
    fn the_mapping_form_and_a_wrapper_read_a_file_the_same_way() {
        let text = MAPPING_FORM
            .replace(
                r#"<ssd:ParameterBinding><ssd:ParameterValues>"#,
                r#"<ssd:ParameterBinding prefix="cyl."><ssd:ParameterValues>"#,
            )
            .replace(r#"name="cyl.x_start"><ssv:Real value="0.1"/>"#, r#"name="mass"><ssv:Real value="500" unit="g"/>"#)
            .replace(r#"name="controller.reference"><ssv:Integer value="1"/>"#, r#"name="x_start"><ssv:Real value="0.1"/>"#)
            .replace(
                r#"<ssd:Component name="controller" source="resources/tsmcspo.fmu"/>"#,
                r#"<ssd:Component name="controller" source="resources/tsmcspo.fmu">
        <ssd:Connectors><ssd:Connector name="u" kind="output"><ssc:Real unit="V"/></ssd:Connector></ssd:Connectors>
      </ssd:Component>"#,
            )
            .replace(
                r#"<ssd:Component name="cyl" source="Cyl &amp; Co.fmu"/>"#,
                r#"<ssd:Component name="cyl" source="Cyl &amp; Co.fmu">
        <ssd:Connectors><ssd:Connector name="i_coil" kind="input"><ssc:Real unit="mV"/></ssd:Connector></ssd:Connectors>
      </ssd:Component>"#,
            )
            .replace(
                "</ssd:SystemStructureDescription>",
                r#"<ssd:Units>
    <ssc:Unit name="V"><ssc:BaseUnit kg="1" m="2" s="-3" A="-1"/></ssc:Unit>
    <ssc:Unit name="mV"><ssc:BaseUnit kg="1" m="2" s="-3" A="-1" factor="0.001"/></ssc:Unit>
    <ssc:Unit name="g"><ssc:BaseUnit kg="1" factor="0.001"/></ssc:Unit>
    <ssc:Unit name="kg"><ssc:BaseUnit kg="1"/></ssc:Unit>
  </ssd:Units>
</ssd:SystemStructureDescription>"#,
            );
        let kilograms = |_: &Path| -> Result<Structure> {
            Ok(Structure {
                units: [("mass".to_string(), "kg".to_string())].into(),
                ..Structure::default()
            })
        };
        let m = mapping_form(&text, &kilograms).unwrap();
        let w = split(&text).unwrap().unwrap();
        // The same command port (V to mV converted, then the transformation), named as the
        // plant FMU names it beside the wrapper's element path.
        assert_eq!((m.input.gain, m.input.offset), (80_000.0, 2.5));
        assert_eq!(
            (
                w.mapping.input.name.as_str(),
                w.mapping.input.gain,
                w.mapping.input.offset
            ),
            ("cyl.i_coil", m.input.gain, m.input.offset)
        );
        assert_eq!(w.mapping.position.name, format!("cyl.{}", m.position.name));
        // The prefix applied, the grams converted to the FMU's kilograms, as the system plant
        // of the wrapper gets them.
        assert_eq!(
            m.plant_params,
            vec![
                ("mass".into(), "0.5".into()),
                ("x_start".into(), "0.1".into())
            ]
        );
        let flat = Flat::with_ports(&w.plant, &w.ports(), &kilograms).unwrap();
        assert_eq!(flat.components[0].parameters, m.plant_params);
        // What one refuses the other refuses, with the same words.
        let refused = text.replace("<ssd:Elements>", "<ssd:SignalDictionaries/><ssd:Elements>");
        let e = mapping_form(&refused, &no_fmu).unwrap_err().to_string();
        assert!(
            e.contains(
                "<SignalDictionaries> in system loop: signal dictionaries are not supported"
            ),
            "{e}"
        );
        assert_eq!(e, split(&refused).unwrap_err().to_string());
    }
}

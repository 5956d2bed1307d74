//! A wrapper: an SSP 1.0 system that holds the user's plant unchanged as one element (a
//! referenced `.ssp` or `.ssd`, see [`system`](crate::system)) beside a component named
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
use crate::mapping::{Mapping, Port};
use crate::system::{Element, End, Ports, SystemDescription, compose, conversion, role};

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
        let mut controller_params = controller.parameters.clone();
        plant
            .system
            .parameters
            .retain(|(name, value)| match name.strip_prefix(&prefix) {
                Some(rest) => {
                    controller_params.push((rest.to_string(), value.clone()));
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

//! What an SSD says, its references resolved: systems, their elements, connectors,
//! connections and parameter bindings.

use crate::units::Unit;
use crate::xml::Node;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

/// A connector of a component or a system.
#[derive(Clone, Debug, PartialEq)]
pub struct Connector {
    pub name: String,
    /// `input`, `output`, `parameter`, `calculatedParameter` or `inout`.
    pub kind: String,
    /// The unit of a Real connector (`ssc:Real unit`), a name in the description's units.
    pub unit: Option<String>,
}

/// One end of a connection: a connector of an element of the system, or of the system itself.
#[derive(Clone, Debug, PartialEq)]
pub struct End {
    pub element: Option<String>,
    pub connector: String,
}

/// A connection with its linear transformation (`end = factor · start + offset`).
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    pub start: End,
    pub end: End,
    pub factor: f64,
    pub offset: f64,
    /// `suppressUnitConversion="true"`: the linear transformation alone, no unit conversion.
    pub suppress_unit_conversion: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub name: String,
    pub source: PathBuf,
    /// `implementation`: `CoSimulation`, `ModelExchange` or `any` (absent).
    pub implementation: Option<String>,
    pub connectors: Vec<Connector>,
    /// In binding order, the prefixes applied.
    pub parameters: Vec<Parameter>,
}

/// A value a ParameterBinding gives.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// The name in its set, the binding's prefix prepended.
    pub name: String,
    /// As the set writes it.
    pub value: String,
    /// The `unit` of an `ssv:Real`.
    pub unit: Option<String>,
    /// That unit's definition in the parameter set's own `ssv:Units`, if it has one (else
    /// `ssd:Units` defines it).
    pub unit_in_set: Option<Unit>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Element {
    Component(Component),
    System(System),
}

#[derive(Clone, Debug, PartialEq)]
pub struct System {
    pub name: String,
    pub connectors: Vec<Connector>,
    pub elements: Vec<Element>,
    pub connections: Vec<Connection>,
    /// Named relative to this system, in binding order, the prefixes applied.
    pub parameters: Vec<Parameter>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start: f64,
    pub stop: Option<f64>,
}

/// A `SystemStructure.ssd`, its sources resolved against the folder it lies in.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemDescription {
    pub name: String,
    pub system: System,
    pub default_experiment: Option<DefaultExperiment>,
    /// `ssd:Units` by name, those of referenced descriptions included.
    pub units: HashMap<String, Unit>,
    /// What reading referenced systems did, for the user.
    pub notes: Vec<String>,
    /// The folders referenced `.ssp` archives were unpacked into (removed with the last copy
    /// of the description).
    pub unpacked: Arc<Scratch>,
    /// The `ssc:Annotation`s of the description and of its top system, for the tools whose
    /// `type` they are (this reader gives them as written and interprets none).
    pub annotations: Vec<Annotation>,
}

/// An `ssc:Annotation`: its `type` and the elements inside it.
#[derive(Clone, Debug, PartialEq)]
pub struct Annotation {
    pub kind: String,
    pub content: Vec<Node>,
}

impl SystemDescription {
    /// The declared unit of a connector named by [`System::locate`].
    pub fn unit_of(&self, name: &str) -> Option<String> {
        let (element, connector) = self.system.locate(name);
        let mut connectors = &self.system.connectors;
        let mut system = &self.system;
        if !element.is_empty() {
            for part in element.split('.') {
                match system.elements.iter().find(|e| match e {
                    Element::Component(c) => c.name == part,
                    Element::System(s) => s.name == part,
                })? {
                    Element::Component(c) => connectors = &c.connectors,
                    Element::System(s) => {
                        connectors = &s.connectors;
                        system = s;
                    }
                }
            }
        }
        connectors
            .iter()
            .find(|c| c.name == connector)
            .and_then(|c| c.unit.clone())
    }
}

impl System {
    /// A connector named by one dotted name: a connector of this system (`command`), else
    /// the qualified connector of an element inside it (`axis.valve.i`, `axis.x`), as
    /// (element path, connector).
    pub fn locate(&self, name: &str) -> (String, String) {
        if self.connectors.iter().any(|c| c.name == name) {
            return (String::new(), name.to_string());
        }
        match name.rsplit_once('.') {
            Some((element, connector)) => (element.to_string(), connector.to_string()),
            None => (String::new(), name.to_string()),
        }
    }
}

/// Temporary folders, removed on drop.
#[derive(Debug, Default, PartialEq)]
pub struct Scratch(pub Vec<PathBuf>);

impl Drop for Scratch {
    fn drop(&mut self) {
        for dir in &self.0 {
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}

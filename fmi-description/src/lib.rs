//! A reader of modelDescription.xml, FMI 2.0 and 3.0, for the native master and the developer
//! tasks: it takes every document the standard's XSDs take (namespace declarations, `xsi:`
//! attributes, vendor annotations, every optional attribute of 2.0.x and 3.0.x) and refuses the
//! others with the line and the reason, as an XSD validator does; what a document carries and
//! an importer here does not use is listed in [`ModelDescription::unused`].
//!
//! The `fmi` crate's own reader (0.8, fmi-schema 0.8.0) refuses any attribute it does not know
//! (`xmlns:xsi` of Dymola's and OpenModelica's files, the standard's `BaseUnit A` in FMI 3.0),
//! so the master reads the description here and drives the binary through the crate's raw
//! bindings.

mod fmi2_schema;
mod fmi3_schema;
mod model_structure;
pub mod schema;
mod shared_schema;

pub use model_structure::{BaseUnit, Output};
use schema::{Node, Refusal, Unused};

/// What reading an FMU archive can fail of: the file, the archive, the description.
pub type Error = Box<dyn std::error::Error + Send + Sync>;
use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

/// The FMI major version of a description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

/// One interface of an FMU (`<CoSimulation>`, `<ModelExchange>`, `<ScheduledExecution>`).
#[derive(Clone, Debug, PartialEq)]
pub struct Interface {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_be_instantiated_only_once_per_process: bool,
}

/// A declared variable: the parts the master uses.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    /// The type element: `Real`, `Integer`, `Boolean`, `String`, `Enumeration` (FMI 2.0);
    /// `Float64`, `Int32`, `Clock`, ... (FMI 3.0).
    pub kind: String,
    pub causality: String,
    pub variability: String,
    /// The range, from the variable or else from its declared type.
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub start: Option<String>,
    /// The declared unit (FMI 2.0: of a `Real`), a name in [`ModelDescription::unit_definitions`].
    pub unit: Option<String>,
    /// The line of the variable's element.
    pub line: usize,
}

impl Variable {
    /// A real number in FMI 2.0 (`Real`) or 3.0 (`Float64`, `Float32`).
    pub fn is_real(&self) -> bool {
        matches!(self.kind.as_str(), "Real" | "Float64" | "Float32")
    }

    /// An integer or an enumeration (whose values are integers).
    pub fn is_integer(&self) -> bool {
        matches!(
            self.kind.as_str(),
            "Integer"
                | "Enumeration"
                | "Int8"
                | "UInt8"
                | "Int16"
                | "UInt16"
                | "Int32"
                | "UInt32"
                | "Int64"
                | "UInt64"
        )
    }
}

/// A modelDescription.xml the schema takes.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    pub standard: Standard,
    pub fmi_version: String,
    pub model_name: String,
    /// `guid` (FMI 2.0) or `instantiationToken` (FMI 3.0).
    pub instantiation_token: String,
    pub co_simulation: Option<Interface>,
    pub model_exchange: Option<Interface>,
    pub scheduled_execution: Option<Interface>,
    pub variables: Vec<Variable>,
    /// `UnitDefinitions` by name.
    pub unit_definitions: HashMap<String, BaseUnit>,
    /// ModelStructure's outputs and the variables they depend on.
    pub outputs: Vec<Output>,
    /// What the document carries that this master does not use, one line each (for a warning).
    pub unused: Vec<String>,
}

/// Why a description is refused: the line and the reason.
#[derive(Clone, Debug, PartialEq)]
pub struct DescriptionError(pub Refusal);

impl std::fmt::Display for DescriptionError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "modelDescription.xml {}", self.0)
    }
}

impl std::error::Error for DescriptionError {}

impl ModelDescription {
    /// Reads and checks a modelDescription.xml of FMI 2.0 or 3.0 (by its `fmiVersion`).
    pub fn parse(xml: &str) -> Result<ModelDescription, DescriptionError> {
        parse(xml).map_err(DescriptionError)
    }

    /// The description inside a packed FMU.
    pub fn from_fmu(fmu: &Path) -> Result<ModelDescription, Error> {
        let file =
            std::fs::File::open(fmu).map_err(|e| format!("cannot open {}: {e}", fmu.display()))?;
        let mut zip = zip::ZipArchive::new(file)
            .map_err(|e| format!("{} is not an FMU archive: {e}", fmu.display()))?;
        let mut xml = String::new();
        zip.by_name("modelDescription.xml")
            .map_err(|e| format!("{}: no modelDescription.xml: {e}", fmu.display()))?
            .read_to_string(&mut xml)
            .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?;
        ModelDescription::parse(&xml)
            .map_err(|e| format!("cannot import {}: {e}", fmu.display()).into())
    }

    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Prints what the document carries and the importer does not use, once per FMU.
    pub fn warn_unused(&self, importer: &str, fmu: &Path) {
        for line in &self.unused {
            eprintln!("{importer}: {}: not used: {line}", fmu.display());
        }
    }
}

fn parse(xml: &str) -> Result<ModelDescription, Refusal> {
    let root = schema::read_tree(xml)?;
    let version = root.attribute("fmiVersion").unwrap_or_default();
    let (standard, rule) = if version.starts_with('2') {
        (Standard::Fmi2, &fmi2_schema::FMI_MODEL_DESCRIPTION)
    } else if version.starts_with('3') {
        (Standard::Fmi3, &fmi3_schema::FMI_MODEL_DESCRIPTION)
    } else {
        return Err(Refusal {
            line: root.line,
            reason: format!(
                "<{}> fmiVersion=\"{version}\": this master reads FMI 2.0 and 3.0",
                root.name
            ),
        });
    };
    let mut unused = Unused::default();
    schema::check(&root, rule, &mut unused)?;
    let interface = |name: &str| {
        root.child(name).map(|n| Interface {
            model_identifier: n.attribute("modelIdentifier").unwrap_or_default().into(),
            needs_execution_tool: is_true(n.attribute("needsExecutionTool")),
            can_be_instantiated_only_once_per_process: is_true(
                n.attribute("canBeInstantiatedOnlyOncePerProcess"),
            ),
        })
    };
    let variables = match standard {
        Standard::Fmi2 => fmi2_variables(&root),
        Standard::Fmi3 => fmi3_variables(&root),
    };
    let token = match standard {
        Standard::Fmi2 => "guid",
        Standard::Fmi3 => "instantiationToken",
    };
    let description = ModelDescription {
        standard,
        fmi_version: version.into(),
        model_name: root.attribute("modelName").unwrap_or_default().into(),
        instantiation_token: root.attribute(token).unwrap_or_default().into(),
        co_simulation: interface("CoSimulation"),
        model_exchange: interface("ModelExchange"),
        scheduled_execution: interface("ScheduledExecution"),
        variables,
        unit_definitions: model_structure::unit_definitions(&root),
        outputs: model_structure::outputs(&root, standard)?,
        unused: Vec::new(),
    };
    check_value_references(&description)?;
    Ok(ModelDescription {
        unused: unused_lines(&root, &unused, &description),
        ..description
    })
}

fn is_true(value: Option<&str>) -> bool {
    matches!(value.map(str::trim), Some("true" | "1"))
}

pub(crate) fn number(value: Option<&str>) -> Option<f64> {
    value.and_then(|v| v.trim().parse().ok())
}

/// The type definitions' ranges by name: `<SimpleType name><Real min max/>` (FMI 2.0),
/// `<Float64Type name min max/>` (FMI 3.0).
fn declared_ranges(root: &Node) -> HashMap<&str, (Option<f64>, Option<f64>)> {
    let mut ranges = HashMap::new();
    for t in root
        .child("TypeDefinitions")
        .map(|d| d.children.as_slice())
        .unwrap_or_default()
    {
        let holder = match t.name.as_str() {
            "SimpleType" => t.children.first(),
            _ => Some(t),
        };
        if let (Some(name), Some(h)) = (t.attribute("name"), holder) {
            ranges.insert(
                name,
                (number(h.attribute("min")), number(h.attribute("max"))),
            );
        }
    }
    ranges
}

fn fmi2_variables(root: &Node) -> Vec<Variable> {
    let ranges = declared_ranges(root);
    root.child("ModelVariables")
        .into_iter()
        .flat_map(|m| m.children("ScalarVariable"))
        .filter_map(|v| {
            let ty = v.children.first()?;
            let declared = ty
                .attribute("declaredType")
                .and_then(|d| ranges.get(d))
                .copied()
                .unwrap_or_default();
            Some(Variable {
                name: v.attribute("name")?.into(),
                value_reference: v.attribute("valueReference")?.trim().parse().ok()?,
                kind: ty.name.clone(),
                causality: v.attribute("causality").unwrap_or("local").into(),
                variability: v.attribute("variability").unwrap_or("continuous").into(),
                min: number(ty.attribute("min")).or(declared.0),
                max: number(ty.attribute("max")).or(declared.1),
                start: ty.attribute("start").map(str::to_owned),
                unit: (ty.name == "Real")
                    .then(|| ty.attribute("unit").map(str::to_owned))
                    .flatten(),
                line: v.line,
            })
        })
        .collect()
}

fn fmi3_variables(root: &Node) -> Vec<Variable> {
    let ranges = declared_ranges(root);
    root.child("ModelVariables")
        .into_iter()
        .flat_map(|m| m.children.iter())
        .filter_map(|v| {
            let declared = v
                .attribute("declaredType")
                .and_then(|d| ranges.get(d))
                .copied()
                .unwrap_or_default();
            let kind = v.name.as_str();
            let variability = match kind {
                "Float32" | "Float64" => "continuous",
                _ => "discrete",
            };
            Some(Variable {
                name: v.attribute("name")?.into(),
                value_reference: v.attribute("valueReference")?.trim().parse().ok()?,
                kind: kind.into(),
                causality: v.attribute("causality").unwrap_or("local").into(),
                variability: v.attribute("variability").unwrap_or(variability).into(),
                min: number(v.attribute("min")).or(declared.0),
                max: number(v.attribute("max")).or(declared.1),
                start: v.attribute("start").map(str::to_owned),
                unit: v.attribute("unit").map(str::to_owned),
                line: v.line,
            })
        })
        .collect()
}

/// Two variables of one name, or (FMI 3.0) of one value reference, would make the master set
/// or read the wrong one: the standard forbids both.
fn check_value_references(d: &ModelDescription) -> Result<(), Refusal> {
    let mut names = HashMap::new();
    let mut references = HashMap::new();
    for v in &d.variables {
        if let Some(first) = names.insert(v.name.as_str(), v.line) {
            return Err(Refusal {
                line: v.line,
                reason: format!(
                    "a second variable named `{}` (the first is on line {first})",
                    v.name
                ),
            });
        }
        if d.standard == Standard::Fmi3 {
            if let Some(first) = references.insert(v.value_reference, v) {
                return Err(Refusal {
                    line: v.line,
                    reason: format!(
                        "`{}` has valueReference {}, as `{}` on line {} (FMI 3.0 value references are unique)",
                        v.name, v.value_reference, first.name, first.line
                    ),
                });
            }
        }
    }
    Ok(())
}

/// One line per kind of content this master takes and does not use.
fn unused_lines(root: &Node, unused: &Unused, d: &ModelDescription) -> Vec<String> {
    let mut lines = Vec::new();
    if !unused.xsi.is_empty() {
        lines.push(format!(
            "{} (the schema is checked here)",
            unused.xsi.iter().cloned().collect::<Vec<_>>().join(", ")
        ));
    }
    if !unused.extra_attributes.is_empty() {
        lines.push(format!(
            "attributes beyond the schema's list, which it allows there: {}",
            unused
                .extra_attributes
                .iter()
                .cloned()
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let tools: Vec<&str> = root
        .child("VendorAnnotations")
        .into_iter()
        .flat_map(|a| a.children("Tool"))
        .filter_map(|t| t.attribute("name"))
        .collect();
    if !tools.is_empty() {
        lines.push(format!("VendorAnnotations of {}", tools.join(", ")));
    }
    let annotated = count_annotations(root);
    if annotated > 0 {
        lines.push(format!("Annotations on {annotated} element(s)"));
    }
    for i in [&d.co_simulation, &d.model_exchange, &d.scheduled_execution]
        .into_iter()
        .flatten()
    {
        if i.needs_execution_tool {
            lines.push(format!(
                "needsExecutionTool=\"true\" of {}: the importer starts no tool, so the FMU runs only where the one it needs is reachable (an FMU that embeds Python needs that Python's libpython in the process, e.g. through LD_PRELOAD)",
                i.model_identifier
            ));
        }
        if i.can_be_instantiated_only_once_per_process {
            lines.push(format!(
                "canBeInstantiatedOnlyOncePerProcess=\"true\" of {}: the master may run more than one instance (identify does)",
                i.model_identifier
            ));
        }
    }
    lines
}

fn count_annotations(node: &Node) -> usize {
    node.children
        .iter()
        .map(|c| match c.name.as_str() {
            "Annotations" => 1,
            "VendorAnnotations" => 0,
            _ => count_annotations(c),
        })
        .sum()
}

#[cfg(test)]
mod tests;

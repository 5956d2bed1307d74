//! The XML writing both standards' `modelDescription.xml` generators share: the writer, the
//! attribute helpers, the attribute texts of the table's enums and the `<UnitDefinitions>`
//! element (the same in FMI 2.0 and FMI 3.0).

use super::TableError;
use crate::description::{
    BaseType, Causality, DefaultExperiment, EnumerationType, Flag, Initial, LOG_CATEGORIES,
    ModelDescription, Unit, Value, Variability, Variable,
};
use crate::model_exchange::ContinuousState;
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

/// Shortest text that reads back as the same f64.
pub fn real_text(x: f64) -> String {
    let plain = format!("{x}");
    let sci = format!("{x:e}");
    if sci.len() < plain.len() { sci } else { plain }
}

pub fn causality_text(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

pub fn variability_text(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub fn initial_text(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

pub type XmlResult = Result<(), TableError>;

pub fn xml_err(e: impl std::fmt::Display) -> TableError {
    TableError(format!("writing XML: {e}"))
}

pub struct Xml {
    pub writer: Writer<Vec<u8>>,
}

impl Xml {
    pub fn start(&mut self, name: &str, attrs: &[(&str, String)], empty: bool) -> XmlResult {
        let mut element = BytesStart::new(name);
        for (k, v) in attrs {
            element.push_attribute((*k, v.as_str()));
        }
        let event = if empty {
            Event::Empty(element)
        } else {
            Event::Start(element)
        };
        self.writer.write_event(event).map_err(xml_err)
    }
    pub fn end(&mut self, name: &str) -> XmlResult {
        self.writer
            .write_event(Event::End(BytesEnd::new(name)))
            .map_err(xml_err)
    }
}

pub fn attrs<'a>(pairs: &[(&'a str, Option<String>)]) -> Vec<(&'a str, String)> {
    pairs
        .iter()
        .filter_map(|(k, v)| v.as_ref().map(|v| (*k, v.clone())))
        .collect()
}

pub fn some(s: impl Into<String>) -> Option<String> {
    Some(s.into())
}

/// `<UnitDefinitions>` with every unit of the table, its base unit and display units.
pub fn unit_definitions(x: &mut Xml, units: &[Unit]) -> XmlResult {
    x.start("UnitDefinitions", &[], false)?;
    for u in units {
        x.start("Unit", &attrs(&[("name", some(u.name))]), false)?;
        let b = &u.base_unit;
        let exp = |e: i32| (e != 0).then(|| e.to_string());
        x.start(
            "BaseUnit",
            &attrs(&[
                ("kg", exp(b.kg)),
                ("m", exp(b.m)),
                ("s", exp(b.s)),
                ("A", exp(b.a)),
                ("K", exp(b.k)),
                ("mol", exp(b.mol)),
                ("cd", exp(b.cd)),
                ("rad", exp(b.rad)),
                ("factor", (b.factor != 1.0).then(|| real_text(b.factor))),
                ("offset", (b.offset != 0.0).then(|| real_text(b.offset))),
            ]),
            true,
        )?;
        for d in u.display_units {
            x.start(
                "DisplayUnit",
                &attrs(&[
                    ("name", some(d.name)),
                    ("factor", some(real_text(d.factor))),
                    ("offset", (d.offset != 0.0).then(|| real_text(d.offset))),
                ]),
                true,
            )?;
        }
        x.end("Unit")?;
    }
    x.end("UnitDefinitions")
}

impl Xml {
    /// A writer that has written the XML declaration.
    pub fn new() -> Result<Xml, TableError> {
        let mut x = Xml {
            writer: Writer::new_with_indent(Vec::new(), b' ', 2),
        };
        x.writer
            .write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
            .map_err(xml_err)?;
        Ok(x)
    }

    /// The document written, with a final newline.
    pub fn finish(self) -> Result<String, TableError> {
        let mut text = String::from_utf8(self.writer.into_inner()).map_err(xml_err)?;
        text.push('\n');
        Ok(text)
    }
}

/// The attributes of `<fmiModelDescription>` both standards write, in their order: the version,
/// the model's name, the FMU's identity (FMI 2.0 `guid`, FMI 3.0 `instantiationToken`), the
/// table's description, author and version, the generation tool with the standard's `layer`.
pub fn model_description_attrs(
    md: &ModelDescription,
    fmi_version: &str,
    (identity, value): (&'static str, &str),
    layer: &str,
) -> Vec<(&'static str, String)> {
    attrs(&[
        ("fmiVersion", some(fmi_version)),
        ("modelName", some(md.model_name)),
        (identity, some(value)),
        ("description", some(md.description)),
        ("author", some(md.author)),
        ("version", some(md.version)),
        (
            "generationTool",
            some(format!("{} {layer}", md.generation_tool)),
        ),
        ("variableNamingConvention", some("flat")),
    ])
}

/// The attributes of an interface element (`<CoSimulation>`, ...): `modelIdentifier`, then the
/// capability flags of each group, in their order.
pub fn interface_attrs(model_identifier: &str, flags: &[&[Flag]]) -> Vec<(&'static str, String)> {
    let mut a = attrs(&[("modelIdentifier", some(model_identifier))]);
    a.extend(
        flags
            .iter()
            .flat_map(|group| group.iter())
            .map(|f| (f.attribute, f.value.to_string())),
    );
    a
}

/// `<TypeDefinitions>`, if the table declares enumerations: each one's items inside `elements`
/// (FMI 2.0 `SimpleType`, `Enumeration`; FMI 3.0 `EnumerationType`), the first named after it.
pub fn type_definitions(x: &mut Xml, md: &ModelDescription, elements: &[&str]) -> XmlResult {
    if md.declared_enumerations().next().is_none() {
        return Ok(());
    }
    x.start("TypeDefinitions", &[], false)?;
    for e in md.declared_enumerations() {
        let mut named = attrs(&[("name", some(e.name))]);
        for element in elements {
            x.start(element, &std::mem::take(&mut named), false)?;
        }
        enumeration_items(x, e)?;
        for element in elements.iter().rev() {
            x.end(element)?;
        }
    }
    x.end("TypeDefinitions")
}

/// The `<Item>`s of an enumeration type.
pub fn enumeration_items(x: &mut Xml, e: &EnumerationType) -> XmlResult {
    for item in e.items {
        x.start(
            "Item",
            &attrs(&[
                ("name", some(item.name)),
                ("value", some(item.value.to_string())),
                ("description", some(item.description)),
            ]),
            true,
        )?;
    }
    Ok(())
}

/// `<LogCategories>`: the shared categories, their descriptions naming the statuses with
/// `status_prefix` ("fmi2", "fmi3").
pub fn log_categories(x: &mut Xml, status_prefix: &str) -> XmlResult {
    x.start("LogCategories", &[], false)?;
    for (name, description) in LOG_CATEGORIES {
        let description = description.replace("fmi2", status_prefix);
        x.start(
            "Category",
            &attrs(&[("name", some(*name)), ("description", some(description))]),
            true,
        )?;
    }
    x.end("LogCategories")
}

pub fn default_experiment(x: &mut Xml, de: &DefaultExperiment) -> XmlResult {
    x.start(
        "DefaultExperiment",
        &attrs(&[
            ("startTime", some(real_text(de.start_time))),
            ("stopTime", some(real_text(de.stop_time))),
            ("stepSize", some(real_text(de.step_size))),
        ]),
        true,
    )
}

/// The attributes every variable of the table has, in both standards.
pub fn variable_attrs(v: &Variable) -> Vec<(&'static str, String)> {
    attrs(&[
        ("name", some(v.name)),
        ("valueReference", some(v.value_reference.to_string())),
        ("description", some(v.described(false))),
        ("causality", some(causality_text(v.causality))),
        ("variability", some(variability_text(v.variability))),
        ("initial", v.initial.map(|i| initial_text(i).to_string())),
    ])
}

/// The attributes of a variable's type: unit, range (and `nominal` where the standard's
/// element carries it, `with_nominal`), start.
pub fn type_attrs(v: &Variable, with_nominal: bool) -> Vec<(&'static str, String)> {
    let start = v.start.map(|s| match s {
        Value::Real(r) => real_text(r),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
    });
    let integer = |m: f64| (m as i64).to_string();
    match v.base_type {
        BaseType::Real => attrs(&[
            ("unit", v.unit.map(String::from)),
            ("displayUnit", v.display_unit.map(String::from)),
            ("min", v.min.map(real_text)),
            ("max", v.max.map(real_text)),
            ("nominal", v.nominal.filter(|_| with_nominal).map(real_text)),
            ("start", start),
        ]),
        BaseType::Integer => attrs(&[
            ("min", v.min.map(integer)),
            ("max", v.max.map(integer)),
            ("start", start),
        ]),
        BaseType::Boolean => attrs(&[("start", start)]),
        BaseType::Enumeration(t) => attrs(&[("declaredType", some(t)), ("start", start)]),
    }
}

/// The attributes of the generated variable `der(<state>)`, in both standards.
pub fn derivative_attrs(st: &ContinuousState) -> Vec<(&'static str, String)> {
    attrs(&[
        ("name", some(format!("der({})", st.state))),
        (
            "valueReference",
            some(st.derivative_value_reference.to_string()),
        ),
        (
            "description",
            some(format!("time derivative of {}", st.state)),
        ),
        ("causality", some("local")),
        ("variability", some("continuous")),
    ])
}

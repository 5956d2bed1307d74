//! The XML writing both standards' `modelDescription.xml` generators share: the writer, the
//! attribute helpers, the attribute texts of the table's enums and the `<UnitDefinitions>`
//! element (the same in FMI 2.0 and FMI 3.0).

use super::TableError;
use crate::description::{Causality, Initial, Unit, Variability};
use quick_xml::Writer;
use quick_xml::events::{BytesEnd, BytesStart, Event};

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

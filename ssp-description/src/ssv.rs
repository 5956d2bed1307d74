//! SSV parameter sets (`.ssv` files and inline `ssv:ParameterSet`s): read with their units,
//! and written.

use crate::Result;
use crate::model::Parameter;
use crate::units::read_units;
use crate::xml::{Node, parse_tree};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use std::collections::HashMap;
use std::path::Path;

/// The parameters of a `.ssv` file.
pub fn read_ssv(path: &Path) -> Result<Vec<Parameter>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let set = parse_tree(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    if set.name != "ParameterSet" {
        return Err(format!(
            "{}: <{}> is not an ssv:ParameterSet",
            path.display(),
            set.name
        )
        .into());
    }
    parameter_set(&set, &path.display().to_string())
}

/// The parameters of an `ssv:ParameterSet`, each with its unit and that unit's definition in
/// the set's own `ssv:Units`.
pub(crate) fn parameter_set(set: &Node, inside: &str) -> Result<Vec<Parameter>> {
    let mut units = HashMap::new();
    for list in set.children_named("Units") {
        units.extend(read_units(list)?);
    }
    let mut out = Vec::new();
    for list in set.children_named("Parameters") {
        for p in list.children_named("Parameter") {
            let name = p.need("name")?;
            let value = p
                .children
                .iter()
                .find(|v| v.attr("value").is_some())
                .ok_or_else(|| format!("<Parameter name=\"{name}\"> in {inside} has no value"))?;
            let unit = (value.name == "Real")
                .then(|| value.attr("unit"))
                .flatten()
                .map(str::to_string);
            out.push(Parameter {
                name: name.to_string(),
                value: value.attr("value").unwrap_or_default().to_string(),
                unit_in_set: unit.as_ref().and_then(|u| units.get(u).cloned()),
                unit,
            });
        }
    }
    Ok(out)
}

/// A value to write into a parameter set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
}

/// Writes a `.ssv` parameter set (SSP 1.0) with quick-xml, which escapes names and values.
pub fn write_ssv(path: &Path, set_name: &str, params: &[(String, Value)]) -> Result {
    let mut w = quick_xml::Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let mut set = BytesStart::new("ssv:ParameterSet");
    set.push_attribute((
        "xmlns:ssv",
        "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    ));
    set.push_attribute(("version", "1.0"));
    set.push_attribute(("name", set_name));
    w.write_event(Event::Start(set))?;
    w.write_event(Event::Start(BytesStart::new("ssv:Parameters")))?;
    for (name, v) in params {
        let mut p = BytesStart::new("ssv:Parameter");
        p.push_attribute(("name", name.as_str()));
        w.write_event(Event::Start(p))?;
        let (tag, text) = match v {
            Value::Real(x) => ("ssv:Real", format!("{x:e}")),
            Value::Integer(i) => ("ssv:Integer", i.to_string()),
        };
        let mut e = BytesStart::new(tag);
        e.push_attribute(("value", text.as_str()));
        w.write_event(Event::Empty(e))?;
        w.write_event(Event::End(BytesEnd::new("ssv:Parameter")))?;
    }
    w.write_event(Event::End(BytesEnd::new("ssv:Parameters")))?;
    w.write_event(Event::End(BytesEnd::new("ssv:ParameterSet")))?;
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    std::fs::write(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()).into())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn a_written_set_reads_back_with_its_names_and_values_escaped() {
        let path = std::env::temp_dir().join(format!("ssv_test_{}.ssv", std::process::id()));
        let params = vec![
            ("J1".to_string(), Value::Real(0.025)),
            ("a<&\"b".to_string(), Value::Integer(3)),
        ];
        write_ssv(&path, "x & y", &params).unwrap();
        let back = read_ssv(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        let read: Vec<(&str, &str)> = back
            .iter()
            .map(|p| (p.name.as_str(), p.value.as_str()))
            .collect();
        assert_eq!(read, [("J1", "2.5e-2"), ("a<&\"b", "3")]);
        assert!(back.iter().all(|p| p.unit.is_none()));
    }
}

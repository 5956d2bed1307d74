//! Build-time generation of an FMU's `documentation/index.html` from the variable table: the
//! model's hand-written fragment (what it is, its equations) followed by the table of every
//! variable, with the same names, types, units and start values as `modelDescription.xml`.
//! A build script writes it into OUT_DIR beside `modelDescription.xml`, where the packer reads
//! it; a missing fragment fails the build.

use super::TableError;
use super::xml::{causality_text, real_text, variability_text};
use crate::description::{BaseType, ModelDescription, Value, Variable};
use std::fmt::Write as _;
use std::path::Path;

/// The file a build script writes into OUT_DIR; packed as `documentation/index.html`.
pub const FILE_NAME: &str = "documentation.html";

/// Text as HTML shows it.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The start value as modelDescription.xml writes it (empty for calculated variables).
fn start_text(v: &Variable) -> String {
    match v.start {
        Some(Value::Real(r)) => real_text(r),
        Some(Value::Integer(i)) => i.to_string(),
        Some(Value::Boolean(b)) => b.to_string(),
        None => String::new(),
    }
}

fn unit_text(v: &Variable) -> String {
    match (v.unit, v.display_unit) {
        (Some(unit), Some(display)) => format!("{unit} (shown in {display})"),
        (Some(unit), None) => unit.into(),
        (None, _) => String::new(),
    }
}

/// One row of the variable table, in plain text (the page escapes it).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Row {
    pub name: String,
    pub value_reference: u32,
    pub type_name: String,
    pub causality: String,
    pub variability: String,
    pub unit: String,
    pub start: String,
    pub description: String,
    /// The clocks the variable is clocked by, by name (FMI 3.0 `clocks`); the page has a
    /// clock column only when some row has one.
    pub clocks: String,
}

impl Row {
    /// The row of a table variable as the table declares it, with the standard's type names.
    pub fn of(v: &Variable, type_name: &dyn Fn(BaseType) -> String) -> Row {
        Row {
            name: v.name.to_string(),
            value_reference: v.value_reference,
            type_name: type_name(v.base_type),
            causality: causality_text(v.causality).to_string(),
            variability: variability_text(v.variability).to_string(),
            unit: unit_text(v),
            start: start_text(v),
            description: v.described(true),
            clocks: String::new(),
        }
    }
}

/// The rows of the table's variables, as the table declares them (`Row::of`).
pub fn rows(md: &ModelDescription, type_name: &dyn Fn(BaseType) -> String) -> Vec<Row> {
    md.variables.iter().map(|v| Row::of(v, type_name)).collect()
}

/// The page of any FMI standard: title, `standard` (an HTML sentence naming the standard and
/// the description's identity), `fragment`, and the variable table of `rows` (the layer's
/// rows of the table's variables, `rows`, adapted to what its XML declares, and the variables
/// the standard adds).
pub fn documentation_page(
    md: &ModelDescription,
    standard: &str,
    rows: &[Row],
    fragment: &str,
) -> String {
    let clocked = rows.iter().any(|r| !r.clocks.is_empty());
    let mut cells = String::new();
    for r in rows {
        let clock = if clocked {
            format!("<td>{}</td>", escape(&r.clocks))
        } else {
            String::new()
        };
        let _ = writeln!(
            cells,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>{clock}<td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&r.name),
            r.value_reference,
            escape(&r.type_name),
            escape(&r.causality),
            escape(&r.variability),
            escape(&r.unit),
            escape(&r.start),
            escape(&r.description),
        );
    }
    let clock_header = if clocked { "<th>clocks</th>" } else { "" };
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{name}</title>\n\
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}</style>\n\
</head>\n<body>\n<h1>{name}</h1>\n<p>{standard}</p>\n{fragment}\n\
<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th>{clock_header}<th>unit</th><th>start</th><th>description</th></tr>\n{cells}</table>\n</body>\n</html>\n",
        name = escape(md.model_name),
    )
}

/// For a build script: the hand-written fragment at `fragment` (relative to the package),
/// refused when missing or empty; tells cargo to rerun when it changes.
pub fn read_fragment(
    md: &ModelDescription,
    fragment: &Path,
) -> Result<String, Box<dyn std::error::Error>> {
    println!("cargo::rerun-if-changed={}", fragment.display());
    let text = std::fs::read_to_string(fragment).map_err(|e| {
        TableError(format!(
            "the documentation fragment {} of {}: {e}",
            fragment.display(),
            md.model_identifier
        ))
    })?;
    if text.trim().is_empty() {
        return Err(TableError(format!(
            "the documentation fragment {} of {} is empty",
            fragment.display(),
            md.model_identifier
        ))
        .into());
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    const TABLE: ModelDescription = crate::fixture::PAGE_TABLE;

    #[test]
    fn a_missing_or_empty_fragment_fails_the_build_with_its_path() {
        let dir = std::env::temp_dir().join(format!("core-html-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fragment = dir.join("fragment.html");
        let missing = read_fragment(&TABLE, &fragment).unwrap_err();
        assert!(
            missing.to_string().contains("fragment.html of m"),
            "{missing}"
        );
        std::fs::write(&fragment, " \n").unwrap();
        let empty = read_fragment(&TABLE, &fragment).unwrap_err();
        assert!(empty.to_string().contains("is empty"), "{empty}");
        std::fs::write(&fragment, "<p>f</p>").unwrap();
        assert_eq!(read_fragment(&TABLE, &fragment).unwrap(), "<p>f</p>");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

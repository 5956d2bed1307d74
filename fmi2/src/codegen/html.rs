//! Build-time generation of an FMU's `documentation/index.html` from the variable table: the
//! model's hand-written fragment (what it is, its equations) followed by the table of every
//! variable, with the same names, types, units and start values as `modelDescription.xml`.
//! A build script writes it into OUT_DIR beside `modelDescription.xml`, where the packer reads
//! it; a missing fragment fails the build.

use super::{
    TableError, causality_text, guid, guid_with_model_exchange, real_text, variability_text,
};
use fmi_core::description::{BaseType, ModelDescription, Value, Variable};
use fmi_core::model_exchange::ModelExchangeDescription;
use std::fmt::Write as _;
use std::path::Path;

/// The file a build script writes into OUT_DIR; packed as `documentation/index.html`.
pub const FILE_NAME: &str = "documentation.html";

fn escape(s: &str) -> String {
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

/// FMI 2.0's type names.
fn type_text(t: BaseType) -> String {
    match t {
        BaseType::Real => "Real".into(),
        BaseType::Integer => "Integer".into(),
        BaseType::Boolean => "Boolean".into(),
        BaseType::Enumeration(declared) => format!("Enumeration {declared}"),
    }
}

fn unit_text(v: &Variable) -> String {
    match (v.unit, v.display_unit) {
        (Some(unit), Some(display)) => format!("{unit} (shown in {display})"),
        (Some(unit), None) => unit.into(),
        (None, _) => String::new(),
    }
}

/// The complete `documentation/index.html`: title and GUID, `fragment`, the variable table.
pub fn documentation_html(md: &ModelDescription, fragment: &str) -> Result<String, TableError> {
    let standard = format!(
        "FMI 2.0 Co-Simulation FMU, GUID <code>{}</code>.",
        escape(&guid(md)?)
    );
    Ok(documentation_page(
        md,
        &standard,
        &rows(md, &type_text),
        fragment,
    ))
}

/// As `documentation_html`, for an FMU that declares Model Exchange too: its GUID, and the
/// `der(state)` variables after the table's (FMI 2.0 event indicators are no variables).
pub fn documentation_html_with_model_exchange(
    md: &ModelDescription,
    me: &ModelExchangeDescription,
    fragment: &str,
) -> Result<String, TableError> {
    let standard = format!(
        "FMI 2.0 Co-Simulation and Model Exchange FMU, GUID <code>{}</code>.",
        escape(&guid_with_model_exchange(md, me)?)
    );
    let derivatives = me.states.iter().map(|st| Row {
        name: format!("der({})", st.state),
        value_reference: st.derivative_value_reference,
        type_name: type_text(BaseType::Real),
        causality: "local".into(),
        variability: "continuous".into(),
        description: format!("time derivative of {}", st.state),
        ..Row::default()
    });
    let all: Vec<Row> = rows(md, &type_text)
        .into_iter()
        .chain(derivatives)
        .collect();
    Ok(documentation_page(md, &standard, &all, fragment))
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
            description: v.description.to_string(),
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

/// For a build script: reads the hand-written fragment at `fragment` (relative to the
/// package), fails if it is missing or empty, and writes [`FILE_NAME`] into `out_dir`.
pub fn write_documentation(
    md: &ModelDescription,
    fragment: &Path,
    out_dir: &Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let text = read_fragment(md, fragment)?;
    std::fs::write(out_dir.join(FILE_NAME), documentation_html(md, &text)?)?;
    Ok(())
}

/// As `write_documentation`, for an FMU that declares Model Exchange too.
pub fn write_documentation_with_model_exchange(
    md: &ModelDescription,
    me: &ModelExchangeDescription,
    fragment: &Path,
    out_dir: &Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let text = read_fragment(md, fragment)?;
    std::fs::write(
        out_dir.join(FILE_NAME),
        documentation_html_with_model_exchange(md, me, &text)?,
    )?;
    Ok(())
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

    const VARIABLES: &[Variable] = &[
        Variable::real("x", 7, 1.5, "an \"input\" <x> & more")
            .input()
            .unit("rad")
            .display_unit("deg"),
        Variable::real("k2", 8, 0.0, "derived").calculated_parameter(),
        Variable::enumeration("mode", 9, "Mode", 1, "a mode").parameter(),
    ];

    const TABLE: ModelDescription = fmi_core::fixture::table("m<1>", "m", &[], VARIABLES);

    #[test]
    fn every_variable_is_a_row_as_the_xml_describes_it() {
        let html = documentation_html(&TABLE, "<p>fragment</p>\n").unwrap();
        assert!(html.contains("<title>m&lt;1&gt;</title>"), "{html}");
        assert!(html.contains(&format!("GUID <code>{}</code>", guid(&TABLE).unwrap())));
        assert!(
            html.contains("<p>fragment</p>\n\n<h2>Variables</h2>"),
            "{html}"
        );
        let rows: Vec<&str> = html.lines().filter(|l| l.starts_with("<tr><td>")).collect();
        assert_eq!(
            rows,
            [
                "<tr><td><code>x</code></td><td>7</td><td>Real</td><td>input</td><td>continuous</td><td>rad (shown in deg)</td><td>1.5</td><td>an &quot;input&quot; &lt;x&gt; &amp; more</td></tr>",
                "<tr><td><code>k2</code></td><td>8</td><td>Real</td><td>calculatedParameter</td><td>fixed</td><td></td><td></td><td>derived</td></tr>",
                "<tr><td><code>mode</code></td><td>9</td><td>Enumeration Mode</td><td>parameter</td><td>fixed</td><td></td><td>1</td><td>a mode</td></tr>",
            ]
        );
    }

    #[test]
    fn model_exchange_adds_the_derivatives_and_its_own_guid() {
        const ME: ModelExchangeDescription = ModelExchangeDescription {
            states: &[fmi_core::model_exchange::ContinuousState {
                state: "x",
                derivative_value_reference: 20,
                nominal: 1.0,
            }],
            event_indicators: &[],
        };
        let html = documentation_html_with_model_exchange(&TABLE, &ME, "<p>f</p>").unwrap();
        let guid = guid_with_model_exchange(&TABLE, &ME).unwrap();
        assert!(html.contains(&format!("Model Exchange FMU, GUID <code>{guid}</code>")));
        let last = html.lines().rfind(|l| l.starts_with("<tr><td>"));
        assert_eq!(
            last,
            Some(
                "<tr><td><code>der(x)</code></td><td>20</td><td>Real</td><td>local</td><td>continuous</td><td></td><td></td><td>time derivative of x</td></tr>"
            )
        );
    }

    #[test]
    fn a_missing_or_empty_fragment_fails_the_build_with_its_path() {
        let dir = std::env::temp_dir().join(format!("fmi2-html-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fragment = dir.join("fragment.html");
        let missing = write_documentation(&TABLE, &fragment, &dir).unwrap_err();
        assert!(
            missing.to_string().contains("fragment.html of m"),
            "{missing}"
        );
        std::fs::write(&fragment, " \n").unwrap();
        let empty = write_documentation(&TABLE, &fragment, &dir).unwrap_err();
        assert!(empty.to_string().contains("is empty"), "{empty}");
        std::fs::write(&fragment, "<p>f</p>").unwrap();
        write_documentation(&TABLE, &fragment, &dir).unwrap();
        let written = std::fs::read_to_string(dir.join(FILE_NAME)).unwrap();
        assert_eq!(written, documentation_html(&TABLE, "<p>f</p>").unwrap());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

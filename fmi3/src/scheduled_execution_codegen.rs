//! Build-time generation of a model's FMI 3.0 Scheduled Execution modelDescription.xml from
//! the same variable table as its Co-Simulation one (`scheduled_execution`).
//!
//! The description is rendered by `codegen`'s one renderer of the table, with what Scheduled
//! Execution changes: `<ScheduledExecution>` with the common capability flags in place of
//! `<CoSimulation>`, the input `<Clock>`, every input and output clocked by it (`clocks`,
//! `variability="discrete"`, as the standard requires of clocked variables), each output
//! depending on the clock besides its inputs, and no clocked variable among the initial unknowns
//! (optional for them).

use crate::TIME_VALUE_REFERENCE;
use crate::scheduled_execution::{ClockDescription, ScheduledExecutionDescription};
use fmi_core::codegen::TableError;
use fmi_core::codegen::html::{self, Row};
use fmi_core::codegen::xml::variability_text;
use fmi_core::description::{Causality, ModelDescription, Variability, Variable};
use fmi_core::hash::guid_of;

/// How the FMU of a table variable declares it: in the Scheduled Execution FMU (`se`) every
/// input and output is clocked by the clock, and so discrete (the standard requires it of
/// clocked variables); anything else, and every variable of the other FMUs, as the table says.
/// The XML (`codegen::render`) and the documentation page both declare the variables with it.
pub(crate) struct Declared<'a> {
    pub(crate) variability: Variability,
    pub(crate) clock: Option<&'a ClockDescription>,
}

pub(crate) fn declared<'a>(
    v: &Variable,
    se: Option<&'a ScheduledExecutionDescription>,
) -> Declared<'a> {
    match se {
        Some(se) if matches!(v.causality, Causality::Input | Causality::Output) => Declared {
            variability: Variability::Discrete,
            clock: Some(&se.clock),
        },
        _ => Declared {
            variability: v.variability,
            clock: None,
        },
    }
}

/// What the clock asks of the table: a free value reference, a fixed parameter as interval.
pub fn check(md: &ModelDescription, se: &ScheduledExecutionDescription) -> Result<(), TableError> {
    fmi_core::codegen::check(md)?;
    crate::codegen::check_time(md)?;
    let clock = &se.clock;
    if clock.value_reference == TIME_VALUE_REFERENCE
        || md
            .variables
            .iter()
            .any(|v| v.value_reference == clock.value_reference)
    {
        return Err(TableError(format!(
            "clock {}: value reference {} is used already",
            clock.name, clock.value_reference
        )));
    }
    if md.variable(clock.name).is_some() || clock.name == "time" {
        return Err(TableError(format!(
            "clock {}: the name is used already",
            clock.name
        )));
    }
    match md.variable(clock.interval_parameter) {
        Some(v)
            if v.causality == Causality::Parameter
                && v.variability == Variability::Fixed
                && v.unit == Some("s") => {}
        _ => {
            return Err(TableError(format!(
                "clock {}: its interval {} must be a fixed parameter in s",
                clock.name, clock.interval_parameter
            )));
        }
    }
    if se.model_identifier == md.model_identifier {
        return Err(TableError(format!(
            "the Scheduled Execution FMU needs a modelIdentifier of its own, not {}",
            md.model_identifier
        )));
    }
    Ok(())
}

/// The Scheduled Execution FMU's token: the hash of its description rendered with an empty
/// token, as for the other FMI 3.0 descriptions.
pub fn instantiation_token(
    md: &ModelDescription,
    se: &ScheduledExecutionDescription,
) -> Result<String, TableError> {
    Ok(guid_of(&crate::codegen::render(md, None, Some(se), "")?))
}

/// The complete Scheduled Execution modelDescription.xml with its token.
pub fn model_description_xml(
    md: &ModelDescription,
    se: &ScheduledExecutionDescription,
) -> Result<String, TableError> {
    check(md, se)?;
    crate::codegen::render(md, None, Some(se), &instantiation_token(md, se)?)
}

/// The documentation page of the Scheduled Execution FMU: the table's page around the FMU's
/// `fragment`, with FMI 3.0 type names, each variable declared as in the XML (`declared`: the
/// inputs and outputs discrete, with their clock), then `time` and the clock.
fn documentation_page(
    md: &ModelDescription,
    se: &ScheduledExecutionDescription,
    fragment: &str,
    token: &str,
) -> Result<String, Box<dyn std::error::Error>> {
    let clock = &se.clock;
    let standard = format!(
        "FMI 3.0 Scheduled Execution FMU <code>{}</code>, instantiation token <code>{}</code>: the input clock <code>{}</code> ticks every <code>{}</code> from the start time.",
        se.model_identifier,
        token.replace('&', "&amp;").replace('<', "&lt;"),
        clock.name,
        clock.interval_parameter
    );
    let type_name = |t| crate::codegen::element_name(t).to_string();
    let mut rows: Vec<Row> = md
        .variables
        .iter()
        .map(|v| {
            let mut row = Row::of(v, &type_name);
            let declared = declared(v, Some(se));
            row.variability = variability_text(declared.variability).to_string();
            row.clocks = declared
                .clock
                .map_or_else(String::new, |c| c.name.to_string());
            row
        })
        .collect();
    rows.push(Row {
        name: "time".into(),
        value_reference: TIME_VALUE_REFERENCE,
        type_name: "Float64".into(),
        causality: "independent".into(),
        variability: "continuous".into(),
        description: "Simulation time".into(),
        ..Row::default()
    });
    rows.push(Row {
        name: clock.name.into(),
        value_reference: clock.value_reference,
        type_name: "Clock".into(),
        causality: "input".into(),
        variability: "discrete".into(),
        description: format!(
            "{}. Periodic, intervalVariability fixed, interval {}, priority {}.",
            clock.description, clock.interval_parameter, clock.priority
        ),
        ..Row::default()
    });
    Ok(html::documentation_page(md, &standard, &rows, fragment))
}

/// For the FMI 3.0 generator (`codegen::Fmi3`): writes `fmi3_scheduled/modelDescription.xml`,
/// `fmi3_scheduled/documentation.html` (around the FMU's `fragment`) and `fmi3_scheduled.rs`
/// (`INSTANTIATION_TOKEN`, `MODEL_DESCRIPTION_XML`) into `out_dir`.
pub(crate) fn write(
    md: &ModelDescription,
    se: &ScheduledExecutionDescription,
    fragment: &str,
    out_dir: &std::path::Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let xml = model_description_xml(md, se)?;
    let token = instantiation_token(md, se)?;
    let dir = out_dir.join("fmi3_scheduled");
    std::fs::create_dir_all(&dir)?;
    std::fs::write(dir.join("modelDescription.xml"), &xml)?;
    std::fs::write(
        dir.join(html::FILE_NAME),
        documentation_page(md, se, fragment, &token)?,
    )?;
    let rust = format!(
        "// Generated by fmi3::scheduled_execution_codegen from the variable table. Do not edit.\n\
         /// Hash of the generated FMI 3.0 Scheduled Execution modelDescription.xml.\n\
         pub const INSTANTIATION_TOKEN: &str = {token:?};\n\
         /// The generated Scheduled Execution modelDescription.xml, as packed into its .fmu.\n\
         pub const MODEL_DESCRIPTION_XML: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/fmi3_scheduled/modelDescription.xml\"));\n"
    );
    std::fs::write(out_dir.join("fmi3_scheduled.rs"), rust)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::indexing_slicing)]
    use super::*;
    use crate::scheduled_execution::ClockDescription;
    use fmi_core::codegen::Description;
    use fmi_core::units;

    const VARIABLES: &[Variable] = &[
        Variable::real("x", 0, 1.0, "an input").input().unit("rad"),
        Variable::real("y", 1, 0.0, "an output")
            .output()
            .unit("rad"),
        Variable::real("T", 2, 0.01, "the period")
            .parameter()
            .unit("s"),
        Variable::real("k", 3, 2.0, "a gain").tunable(),
        Variable::real("k2", 4, 0.0, "derived").calculated_parameter(),
    ];

    const TABLE: ModelDescription =
        fmi_core::fixture::table("t", "t", &[units::RAD, units::S], VARIABLES);

    const fn se(
        vr: u32,
        interval: &'static str,
        id: &'static str,
    ) -> ScheduledExecutionDescription {
        ScheduledExecutionDescription {
            model_identifier: id,
            clock: ClockDescription {
                name: "tick",
                value_reference: vr,
                description: "the ticks",
                priority: 0,
                interval_parameter: interval,
            },
        }
    }

    #[test]
    fn the_clocked_description_is_the_cs_one_with_the_clock() {
        let xml = model_description_xml(&TABLE, &se(50, "T", "t_clocked")).unwrap();
        assert!(xml.contains("<ScheduledExecution modelIdentifier=\"t_clocked\""));
        assert!(!xml.contains("CoSimulation") && !xml.contains("hasEventMode"));
        assert!(xml.contains("<Clock name=\"tick\" valueReference=\"50\""));
        assert!(xml.contains("intervalVariability=\"fixed\" priority=\"0\"/>"));
        assert!(!xml.contains("intervalDecimal"));
        // Input and output clocked and discrete; parameters not.
        assert!(xml.contains("name=\"x\" valueReference=\"0\" description=\"an input\" causality=\"input\" variability=\"discrete\""));
        assert_eq!(xml.matches("clocks=\"50\"").count(), 2);
        assert!(xml.contains("<Output valueReference=\"1\" dependencies=\"50 0\"/>"));
        // The clocked output is no initial unknown; the calculated parameter is.
        assert!(!xml.contains("<InitialUnknown valueReference=\"1\""));
        assert!(xml.contains("<InitialUnknown valueReference=\"4\""));
        let token = instantiation_token(&TABLE, &se(50, "T", "t_clocked")).unwrap();
        assert!(xml.contains(&format!("instantiationToken=\"{token}\"")));
        assert_ne!(token, crate::codegen::Fmi3.identity(&TABLE, None).unwrap());
    }

    /// The cells of the page's row of `name`.
    fn row_cells(page: &str, name: &str) -> Vec<String> {
        let start = format!("<tr><td><code>{name}</code></td>");
        let row = page.lines().find(|l| l.starts_with(&start)).unwrap();
        row.trim_end_matches("</td></tr>")
            .split("</td><td>")
            .map(str::to_string)
            .collect()
    }

    /// The value of `attribute` in the XML element of `name`.
    fn xml_attribute(xml: &str, name: &str, attribute: &str) -> Option<String> {
        let element = xml
            .lines()
            .find(|l| l.contains(&format!(" name=\"{name}\"")))
            .unwrap();
        let rest = element.split(&format!(" {attribute}=\"")).nth(1)?;
        rest.split('"').next().map(str::to_string)
    }

    #[test]
    fn the_page_declares_every_variable_and_the_clock_as_the_xml_does() {
        let d = se(50, "T", "t_clocked");
        let token = instantiation_token(&TABLE, &d).unwrap();
        let page = documentation_page(&TABLE, &d, "<p>f</p>", &token).unwrap();
        let xml = model_description_xml(&TABLE, &d).unwrap();
        assert!(page.contains("<th>variability</th><th>clocks</th><th>unit</th>"));
        // name, vr, type, causality, variability, clocks, ...: as the XML declares them.
        for name in ["x", "y", "T", "k", "k2", "tick"] {
            let cells = row_cells(&page, name);
            let variability = xml_attribute(&xml, name, "variability").unwrap();
            assert_eq!(cells[4], variability, "{name}");
            let clocks = xml_attribute(&xml, name, "clocks").map(|vr| {
                assert_eq!(vr, "50");
                "tick".to_string()
            });
            assert_eq!(cells[5], clocks.unwrap_or_default(), "{name}");
        }
        assert_eq!(row_cells(&page, "x")[4], "discrete");
        assert_eq!(row_cells(&page, "T")[4], "fixed");
        let clock = row_cells(&page, "tick");
        assert_eq!(clock[1..4], ["50", "Clock", "input"]);
        assert!(clock[8].contains("interval T, priority 0"), "{clock:?}");
    }

    #[test]
    fn bad_clocks_are_refused_with_the_reason() {
        for (d, reason) in [
            (se(1, "T", "t_clocked"), "is used already"),
            (
                se(crate::TIME_VALUE_REFERENCE, "T", "t_clocked"),
                "is used already",
            ),
            (se(50, "k", "t_clocked"), "must be a fixed parameter in s"),
            (
                se(50, "nothing", "t_clocked"),
                "must be a fixed parameter in s",
            ),
            (se(50, "T", "t"), "modelIdentifier of its own"),
        ] {
            let err = check(&TABLE, &d).unwrap_err();
            assert!(err.0.contains(reason), "{err}");
        }
    }
}

//! Build-time generation of the FMI 3.0 `modelDescription.xml`, its instantiation token and its
//! documentation page from the same variable table as FMI 2.0, as one [`Generator`] of
//! `fmi_core::codegen::Fmu::generate`. The table is checked by `fmi_core::codegen::check`, so
//! both standards accept and refuse the same tables.

use crate::TIME_VALUE_REFERENCE;
use crate::capabilities;
use crate::model_exchange::ModelExchangeDescription;
use crate::scheduled_execution::ScheduledExecutionDescription;
use fmi_core::codegen::html::{self, Row};
use fmi_core::codegen::xml::*;
use fmi_core::codegen::{Description, Fmu, Generator, TableError};
use fmi_core::description::*;
use std::fmt::Write as _;

/// The FMI 3.0 element of a table base type: Real is Float64, Integer is Int32.
pub fn element_name(t: BaseType) -> &'static str {
    match t {
        BaseType::Real => "Float64",
        BaseType::Integer => "Int32",
        BaseType::Boolean => "Boolean",
        BaseType::Enumeration(_) => "Enumeration",
    }
}

/// What FMI 3.0 asks of a table beyond the checks both standards share: `time` is its own.
pub fn check_time(md: &ModelDescription) -> Result<(), TableError> {
    if md
        .variables
        .iter()
        .any(|v| v.value_reference == TIME_VALUE_REFERENCE)
    {
        return Err(TableError(format!(
            "value reference {TIME_VALUE_REFERENCE} is reserved for the independent variable time of FMI 3.0"
        )));
    }
    if md.variables.iter().any(|v| v.name == "time") {
        return Err(TableError(
            "the name time is reserved for the independent variable of FMI 3.0".into(),
        ));
    }
    Ok(())
}

/// What FMI 3.0 asks of a Model Exchange description beyond the checks both standards share:
/// no generated value reference on the one of `time`.
fn check_time_model_exchange(me: &ModelExchangeDescription) -> Result<(), TableError> {
    let generated = me
        .states
        .iter()
        .map(|s| (format!("der({})", s.state), s.derivative_value_reference))
        .chain(
            me.event_indicators
                .iter()
                .map(|z| (format!("event indicator {}", z.name), z.value_reference)),
        );
    for (name, vr) in generated {
        if vr == TIME_VALUE_REFERENCE {
            return Err(TableError(format!(
                "{name}: value reference {vr} is reserved for the independent variable time of FMI 3.0"
            )));
        }
    }
    Ok(())
}

/// The FMI 3.0 description of the Co-Simulation FMU, with `<ModelExchange>` beside
/// `<CoSimulation>` where the FMU declares Model Exchange (`me`); its instantiation token is the
/// identity (`Description::identity`) of the description rendered with an empty token.
impl Description for Fmi3 {
    fn check_more(
        &self,
        md: &ModelDescription,
        me: Option<&ModelExchangeDescription>,
    ) -> Result<(), TableError> {
        check_time(md)?;
        me.map_or(Ok(()), check_time_model_exchange)
    }

    fn render(
        &self,
        md: &ModelDescription,
        me: Option<&ModelExchangeDescription>,
        token: &str,
    ) -> Result<String, TableError> {
        render(md, me, None, token)
    }
}

/// The FMI 3.0 generator: `fmi3/modelDescription.xml`, `fmi3/documentation.html` and `fmi3.rs`
/// (`INSTANTIATION_TOKEN`, `MODEL_DESCRIPTION_XML`) in OUT_DIR, and the separate Scheduled
/// Execution FMU where the FMU declares one (`scheduled_execution_codegen`).
pub struct Fmi3;

impl Generator for Fmi3 {
    fn generate(
        &self,
        fmu: &Fmu<'_>,
        fragment: &str,
        out_dir: &std::path::Path,
    ) -> Result<(), Box<dyn std::error::Error>> {
        let (md, me) = (fmu.table, fmu.model_exchange);
        write(
            md,
            me,
            fragment,
            out_dir,
            &Fmi3.model_description_xml(md, me)?,
            &Fmi3.identity(md, me)?,
        )?;
        if let Some(se) = fmu.scheduled_execution {
            crate::scheduled_execution_codegen::write(md, se, fragment, out_dir)?;
        }
        Ok(())
    }
}

/// The description of the table's FMU: Co-Simulation, with Model Exchange (`me`), or the
/// separate Scheduled Execution FMU (`se`, see `scheduled_execution_codegen`), which declares
/// `<ScheduledExecution>` alone, its clock, every input and output clocked by it and discrete,
/// the outputs depending on it, and no clocked variable among the initial unknowns (optional
/// for clocked variables, and checkers such as fmpy's expect them left out).
pub(crate) fn render(
    md: &ModelDescription,
    me: Option<&ModelExchangeDescription>,
    se: Option<&ScheduledExecutionDescription>,
    token: &str,
) -> Result<String, TableError> {
    let clock_vr = se.map(|se| se.clock.value_reference.to_string());
    let clocked = |v: &Variable| {
        crate::scheduled_execution_codegen::declared(v, se)
            .clock
            .is_some()
    };
    let mut x = Xml::new()?;
    let description =
        model_description_attrs(md, "3.0", ("instantiationToken", token), "fmi3 layer");
    x.start("fmiModelDescription", &description, false)?;
    // What every interface element of these FMUs declares alike, then what it adds.
    let interface = |specific: &[Flag]| {
        let identifier = se.map_or(md.model_identifier, |se| se.model_identifier);
        interface_attrs(identifier, &[&capabilities::EVERY_INTERFACE, specific])
    };
    if me.is_some() {
        x.start(
            "ModelExchange",
            &interface(&capabilities::MODEL_EXCHANGE),
            true,
        )?;
    }
    if se.is_some() {
        x.start("ScheduledExecution", &interface(&[]), true)?;
    } else {
        x.start(
            "CoSimulation",
            &interface(&capabilities::CO_SIMULATION),
            true,
        )?;
    }
    unit_definitions(&mut x, md.units)?;
    type_definitions(&mut x, md, &["EnumerationType"])?;

    // The shared category names; the descriptions speak of FMI 3.0 statuses.
    log_categories(&mut x, "fmi3")?;
    default_experiment(&mut x, &md.default_experiment)?;

    x.start("ModelVariables", &[], false)?;
    x.start(
        "Float64",
        &attrs(&[
            ("name", some("time")),
            ("valueReference", some(TIME_VALUE_REFERENCE.to_string())),
            ("description", some("Simulation time")),
            ("causality", some("independent")),
            ("variability", some("continuous")),
        ]),
        true,
    )?;
    if let (Some(se), Some(vr)) = (se, &clock_vr) {
        let clock = &se.clock;
        x.start(
            "Clock",
            &attrs(&[
                ("name", some(clock.name)),
                ("valueReference", some(vr.as_str())),
                ("description", some(clock.description)),
                ("causality", some("input")),
                ("variability", some("discrete")),
                ("intervalVariability", some("fixed")),
                ("priority", some(clock.priority.to_string())),
            ]),
            true,
        )?;
    }
    for v in md.variables {
        let mut a = variable_attrs(v);
        // FMI 3.0 writes the type's attributes on the variable's own element.
        a.extend(type_attrs(v, false));
        let declared = crate::scheduled_execution_codegen::declared(v, se);
        if let Some(clock) = declared.clock {
            for (k, value) in a.iter_mut() {
                if *k == "variability" {
                    *value = variability_text(declared.variability).into();
                }
            }
            a.push(("clocks", clock.value_reference.to_string()));
        }
        x.start(element_name(v.base_type), &a, true)?;
    }
    let states = me.map_or(&[][..], |me| me.states);
    let indicators = me.map_or(&[][..], |me| me.event_indicators);
    for st in states {
        let state_vr = md.variable(st.state).map_or(0, |v| v.value_reference);
        let mut a = derivative_attrs(st);
        a.extend(attrs(&[
            ("initial", some("calculated")),
            ("derivative", some(state_vr.to_string())),
        ]));
        x.start("Float64", &a, true)?;
    }
    for z in indicators {
        x.start(
            "Float64",
            &attrs(&[
                ("name", some(z.name)),
                ("valueReference", some(z.value_reference.to_string())),
                ("description", some(z.description)),
                ("causality", some("local")),
                ("variability", some("continuous")),
                ("initial", some("calculated")),
            ]),
            true,
        )?;
    }
    x.end("ModelVariables")?;

    // FMI 3.0 names the unknowns by value reference; which unknowns there are and what they
    // depend on is the FMI 2.0 layer's `model_structure` of the same table (by index there).
    let structure = fmi_core::codegen::model_structure(md);
    let vr_of = |index: usize| md.variables.get(index - 1).map_or(0, |v| v.value_reference);
    // An output of the Scheduled Execution FMU depends on its clock besides its inputs.
    let unknown_attrs = |u: &fmi_core::codegen::Unknown, clock: Option<&String>| {
        let deps: Vec<String> = clock
            .cloned()
            .into_iter()
            .chain(u.dependencies.iter().map(|&i| vr_of(i).to_string()))
            .collect();
        attrs(&[
            ("valueReference", some(vr_of(u.index).to_string())),
            ("dependencies", some(deps.join(" "))),
        ])
    };
    x.start("ModelStructure", &[], false)?;
    for u in &structure.outputs {
        x.start("Output", &unknown_attrs(u, clock_vr.as_ref()), true)?;
    }
    for st in states {
        x.start(
            "ContinuousStateDerivative",
            &attrs(&[(
                "valueReference",
                some(st.derivative_value_reference.to_string()),
            )]),
            true,
        )?;
    }
    for u in &structure.initial_unknowns {
        if md.variables.get(u.index - 1).is_some_and(clocked) {
            continue;
        }
        x.start("InitialUnknown", &unknown_attrs(u, None), true)?;
    }
    // The derivatives are initial unknowns too (computed at initialization).
    for st in states {
        x.start(
            "InitialUnknown",
            &attrs(&[(
                "valueReference",
                some(st.derivative_value_reference.to_string()),
            )]),
            true,
        )?;
    }
    for z in indicators {
        x.start(
            "EventIndicator",
            &attrs(&[("valueReference", some(z.value_reference.to_string()))]),
            true,
        )?;
    }
    x.end("ModelStructure")?;
    x.end("fmiModelDescription")?;

    x.finish()
}

/// The documentation rows of the variables FMI 3.0 adds to the table: the independent
/// variable `time` and, with Model Exchange, one `der(state)` per continuous state and the
/// event indicators (as the XML declares them).
fn added_variables(me: Option<&ModelExchangeDescription>) -> Vec<Row> {
    let row = |name: String, vr: u32, causality: &str, description: String| Row {
        name,
        value_reference: vr,
        type_name: "Float64".to_string(),
        causality: causality.to_string(),
        variability: "continuous".to_string(),
        description,
        ..Default::default()
    };
    let mut rows = vec![row(
        "time".into(),
        TIME_VALUE_REFERENCE,
        "independent",
        "Simulation time".into(),
    )];
    for st in me.map_or(&[][..], |me| me.states) {
        rows.push(row(
            format!("der({})", st.state),
            st.derivative_value_reference,
            "local",
            format!("time derivative of {}", st.state),
        ));
    }
    for z in me.map_or(&[][..], |me| me.event_indicators) {
        rows.push(row(
            z.name.to_string(),
            z.value_reference,
            "local",
            z.description.to_string(),
        ));
    }
    rows
}

/// Writes `fmi3/modelDescription.xml`, `fmi3/documentation.html` (the page of the same table
/// around the FMU's hand-written `fragment`, with FMI 3.0 type names) and `fmi3.rs`.
fn write(
    md: &ModelDescription,
    me: Option<&ModelExchangeDescription>,
    fragment: &str,
    out_dir: &std::path::Path,
    xml: &str,
    token: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut rust =
        String::from("// Generated by fmi3::codegen from the variable table. Do not edit.\n");
    let _ = writeln!(
        rust,
        "/// Hash of the generated FMI 3.0 modelDescription.xml.\npub const INSTANTIATION_TOKEN: &str = {token:?};"
    );
    let _ = writeln!(
        rust,
        "/// The generated FMI 3.0 modelDescription.xml, as packed into the FMI 3.0 .fmu.\npub const MODEL_DESCRIPTION_XML: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/fmi3/modelDescription.xml\"));"
    );
    let interfaces = if me.is_some() {
        "Co-Simulation FMU with Model Exchange"
    } else {
        "Co-Simulation FMU"
    };
    let standard = format!(
        "FMI 3.0 {interfaces}, instantiation token <code>{}</code>.",
        token.replace('&', "&amp;").replace('<', "&lt;")
    );
    let mut rows = html::rows(md, &|t| element_name(t).to_string());
    rows.extend(added_variables(me));
    let page = html::documentation_page(md, &standard, &rows, fragment);
    let dir = out_dir.join("fmi3");
    std::fs::create_dir_all(&dir)?;
    std::fs::write(dir.join("modelDescription.xml"), xml)?;
    std::fs::write(dir.join(html::FILE_NAME), page)?;
    std::fs::write(out_dir.join("fmi3.rs"), rust)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use fmi_core::fixture::{EVERY_KIND as VARIABLES, table_of as table};

    #[test]
    fn variables_take_the_fmi3_types_and_time_is_the_independent_variable() {
        let xml = Fmi3.model_description_xml(&table(VARIABLES), None).unwrap();
        assert!(xml.contains("fmiVersion=\"3.0\""));
        assert!(xml.contains("<Float64 name=\"x\" valueReference=\"0\""));
        assert!(xml.contains("displayUnit=\"deg\""));
        assert!(xml.contains("<Enumeration name=\"mode\" valueReference=\"4\""));
        assert!(xml.contains("declaredType=\"Mode\""));
        assert!(xml.contains("<Int32 name=\"n\" valueReference=\"5\""));
        assert!(xml.contains("min=\"1\""));
        assert!(xml.contains("<Boolean name=\"on\" valueReference=\"6\""));
        assert!(xml.contains("<EnumerationType name=\"Mode\">"));
        assert_eq!(xml.matches("causality=\"independent\"").count(), 1);
        assert!(xml.contains(&format!("valueReference=\"{TIME_VALUE_REFERENCE}\"")));
        assert!(!xml.contains("fmi2"));
    }

    #[test]
    fn model_structure_names_outputs_and_initial_unknowns_by_value_reference() {
        let xml = Fmi3.model_description_xml(&table(VARIABLES), None).unwrap();
        assert_eq!(xml.matches("<Output ").count(), 1);
        // y depends on the input x (value reference 0).
        assert!(xml.contains("<Output valueReference=\"1\" dependencies=\"0\"/>"));
        assert!(xml.contains("<InitialUnknown valueReference=\"1\""));
        assert!(xml.contains("<InitialUnknown valueReference=\"3\""));
        assert_eq!(xml.matches("<InitialUnknown ").count(), 2);
    }

    #[test]
    fn token_follows_the_description_and_differs_from_the_fmi2_guid() {
        const OTHER: &[Variable] = &[Variable::real("x", 0, 1.5, "an input").input().unit("rad")];
        let a = Fmi3.identity(&table(VARIABLES), None).unwrap();
        assert_eq!(a, Fmi3.identity(&table(VARIABLES), None).unwrap());
        assert_ne!(a, Fmi3.identity(&table(OTHER), None).unwrap());
        assert_ne!(
            a,
            fmi2::codegen::Fmi2
                .identity(&table(VARIABLES), None)
                .unwrap()
        );
        let xml = Fmi3.model_description_xml(&table(VARIABLES), None).unwrap();
        assert!(xml.contains(&format!("instantiationToken=\"{a}\"")));
    }

    const ME: ModelExchangeDescription = fmi_core::fixture::MODEL_EXCHANGE;

    #[test]
    fn model_exchange_adds_derivatives_indicators_and_their_structure() {
        let xml = Fmi3
            .model_description_xml(&table(VARIABLES), Some(&ME))
            .unwrap();
        assert!(xml.contains("<ModelExchange modelIdentifier=\"t\""));
        assert!(xml.contains("<CoSimulation modelIdentifier=\"t\""));
        assert!(xml.contains("name=\"der(y)\" valueReference=\"10\""));
        assert!(xml.contains("derivative=\"1\""));
        assert!(xml.contains("<ContinuousStateDerivative valueReference=\"10\"/>"));
        assert!(xml.contains("<InitialUnknown valueReference=\"10\"/>"));
        assert!(xml.contains("<EventIndicator valueReference=\"11\"/>"));
        assert_ne!(
            Fmi3.identity(&table(VARIABLES), Some(&ME)).unwrap(),
            Fmi3.identity(&table(VARIABLES), None).unwrap()
        );
    }

    #[test]
    fn bad_state_tables_are_refused_with_the_reason() {
        for (me, reason) in fmi_core::fixture::BAD_STATE_TABLES {
            let err = Fmi3
                .model_description_xml(&table(VARIABLES), Some(&me))
                .unwrap_err();
            assert!(err.0.contains(reason), "{err}");
        }
    }

    #[test]
    fn the_reserved_time_variable_is_refused_in_a_table() {
        const RESERVED_VR: &[Variable] =
            &[Variable::real("a", TIME_VALUE_REFERENCE, 0.0, "").input()];
        const RESERVED_NAME: &[Variable] = &[Variable::real("time", 1, 0.0, "").input()];
        const TWICE: &[Variable] = &[
            Variable::real("a", 0, 0.0, "").input(),
            Variable::real("b", 0, 0.0, "").input(),
        ];
        for (variables, reason) in [
            (RESERVED_VR, "reserved for the independent"),
            (RESERVED_NAME, "name time is reserved"),
            (TWICE, "used twice"),
        ] {
            let err = Fmi3
                .model_description_xml(&table(variables), None)
                .unwrap_err();
            assert!(err.0.contains(reason), "{err}");
        }
    }
}

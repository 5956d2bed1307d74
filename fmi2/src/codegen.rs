//! Build-time generation from the variable table: `modelDescription.xml`, its GUID, and the Rust
//! struct that holds the values with its value-reference dispatch. Used by the FMUs' build
//! scripts (which write only into OUT_DIR) and by xtask.

use fmi_core::description::*;
use fmi_core::hash::guid_of;
use fmi_core::model_exchange::ModelExchangeDescription;
use quick_xml::events::{BytesText, Event};
use std::fmt::Write as _;

pub mod html;
pub mod parameters;
pub mod xml;

use xml::*;

/// What the generator found wrong with a table.
#[derive(Debug)]
pub struct TableError(pub String);

impl core::fmt::Display for TableError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for TableError {}

fn fail<T>(message: String) -> Result<T, TableError> {
    Err(TableError(message))
}

/// Checks the table for what the standard and the generated Rust require.
pub fn check(md: &ModelDescription) -> Result<(), TableError> {
    let mut seen_vr = std::collections::HashSet::new();
    let mut seen_name = std::collections::HashSet::new();
    for v in md.variables {
        if !seen_vr.insert(v.value_reference) {
            return fail(format!(
                "value reference {} is used twice",
                v.value_reference
            ));
        }
        if !seen_name.insert(v.name) {
            return fail(format!("variable name {} is used twice", v.name));
        }
        let ident_ok = v
            .name
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic())
            && v.name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ident_ok {
            return fail(format!(
                "variable name {:?} is not a plain identifier",
                v.name
            ));
        }
        if let Some(unit) = v.unit {
            let Some(u) = md.units.iter().find(|u| u.name == unit) else {
                return fail(format!("{}: unit {unit} is not in the unit table", v.name));
            };
            if let Some(du) = v.display_unit
                && !u.display_units.iter().any(|d| d.name == du)
            {
                return fail(format!(
                    "{}: display unit {du} is not defined for {unit}",
                    v.name
                ));
            }
        } else if v.display_unit.is_some() {
            return fail(format!("{}: a display unit needs a unit", v.name));
        }
        if let BaseType::Enumeration(t) = v.base_type {
            let Some(e) = md.enumeration(t) else {
                return fail(format!("{}: enumeration type {t} is not defined", v.name));
            };
            if let Some(Value::Integer(s)) = v.start
                && !e.contains(s)
            {
                return fail(format!("{}: start {s} is not an item of {t}", v.name));
            }
        }
        if v.is_calculated() == v.start.is_some() {
            return fail(format!(
                "{}: a calculated variable has no start value, every other one has",
                v.name
            ));
        }
        if let (Some(Value::Real(s)), Some(min)) = (v.start, v.min)
            && s < min
        {
            return fail(format!("{}: start {s} is below min {min}", v.name));
        }
        if let (Some(Value::Real(s)), Some(max)) = (v.start, v.max)
            && s > max
        {
            return fail(format!("{}: start {s} is above max {max}", v.name));
        }
    }
    Ok(())
}

/// One `<Unknown>` of ModelStructure: 1-based indices into ModelVariables.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unknown {
    pub index: usize,
    pub dependencies: Vec<usize>,
}

/// ModelStructure, derived from the table.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelStructure {
    pub outputs: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

/// Outputs (constant ones included, as the standard requires) and, for Co-Simulation, the
/// initial unknowns: outputs with initial approx or calculated, and calculated parameters.
/// Dependencies follow from causality and the description's `feedthrough`: an output depends
/// on the inputs if the outputs feed through, a constant on nothing; at initialization every
/// unknown may also depend on every parameter with an exact or approximate start value.
pub fn model_structure(md: &ModelDescription) -> ModelStructure {
    let indices = |pred: &dyn Fn(&Variable) -> bool| -> Vec<usize> {
        md.variables
            .iter()
            .enumerate()
            .filter(|(_, v)| pred(v))
            .map(|(i, _)| i + 1)
            .collect()
    };
    let inputs = match md.feedthrough {
        Feedthrough::None => Vec::new(),
        Feedthrough::AllInputs => indices(&|v| v.causality == Causality::Input),
    };
    let parameters = indices(&|v| {
        v.causality == Causality::Parameter
            && matches!(
                v.effective_initial(),
                Some(Initial::Exact | Initial::Approx)
            )
    });
    let is_constant = |i: usize| {
        md.variables
            .get(i - 1)
            .is_some_and(|v| v.variability == Variability::Constant)
    };
    let outputs = indices(&|v| v.causality == Causality::Output)
        .into_iter()
        .map(|index| Unknown {
            index,
            dependencies: if is_constant(index) {
                Vec::new()
            } else {
                inputs.clone()
            },
        })
        .collect();
    let initial_unknowns = indices(&|v| {
        (v.causality == Causality::Output
            && v.variability != Variability::Constant
            && matches!(
                v.effective_initial(),
                Some(Initial::Approx | Initial::Calculated)
            ))
            || v.causality == Causality::CalculatedParameter
    })
    .into_iter()
    .map(|index| {
        let output = md
            .variables
            .get(index - 1)
            .is_some_and(|v| v.causality == Causality::Output);
        let mut dependencies = if output { inputs.clone() } else { Vec::new() };
        dependencies.extend(&parameters);
        dependencies.sort_unstable();
        Unknown {
            index,
            dependencies,
        }
    })
    .collect();
    ModelStructure {
        outputs,
        initial_unknowns,
    }
}

/// What an initial unknown that depends on inputs may depend on at initialization: the inputs
/// (if the outputs feed through) and the parameters with an exact or approximate start.
fn initial_dependencies(md: &ModelDescription) -> Vec<usize> {
    md.variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (md.feedthrough == Feedthrough::AllInputs && v.causality == Causality::Input)
                || (v.causality == Causality::Parameter
                    && matches!(
                        v.effective_initial(),
                        Some(Initial::Exact | Initial::Approx)
                    ))
        })
        .map(|(i, _)| i + 1)
        .collect()
}

/// The GUID: the FNV-1a 128 hash of the description rendered with an empty GUID, formatted as
/// a UUID. It changes whenever anything in modelDescription.xml changes, and never otherwise.
pub fn guid(md: &ModelDescription) -> Result<String, TableError> {
    Ok(guid_of(&render(md, None, "")?))
}

/// The complete modelDescription.xml with its GUID.
pub fn model_description_xml(md: &ModelDescription) -> Result<String, TableError> {
    check(md)?;
    render(md, None, &guid(md)?)
}

/// What Model Exchange asks of the state table (in both standards): every state a continuous
/// Real table variable computed by the model, with a positive nominal, and every generated
/// name and value reference free.
pub fn check_model_exchange(
    md: &ModelDescription,
    me: &ModelExchangeDescription,
) -> Result<(), TableError> {
    let mut used: std::collections::HashSet<u32> =
        md.variables.iter().map(|v| v.value_reference).collect();
    let most = fmi_core::model_exchange::MAX_STATES;
    if me.states.len() > most || me.event_indicators.len() > most {
        return fail(format!(
            "{} states and {} event indicators: at most {most} of each (model_exchange::MAX_STATES)",
            me.states.len(),
            me.event_indicators.len()
        ));
    }
    for s in me.states {
        let Some(v) = md.variable(s.state) else {
            return fail(format!("state {} is not in the variable table", s.state));
        };
        if v.base_type != BaseType::Real
            || v.variability != Variability::Continuous
            || !v.is_calculated()
        {
            return fail(format!(
                "state {} must be a continuous Real (Float64) variable the model computes",
                s.state
            ));
        }
        if !(s.nominal.is_finite() && s.nominal > 0.0) {
            return fail(format!(
                "state {}: nominal {} must be > 0",
                s.state, s.nominal
            ));
        }
        if !used.insert(s.derivative_value_reference) {
            return fail(format!(
                "der({}): value reference {} is used twice",
                s.state, s.derivative_value_reference
            ));
        }
    }
    for z in me.event_indicators {
        if !used.insert(z.value_reference) || md.variable(z.name).is_some() {
            return fail(format!(
                "event indicator {}: its name or value reference {} is taken",
                z.name, z.value_reference
            ));
        }
    }
    Ok(())
}

/// The GUID of an FMU that declares `<ModelExchange>` beside `<CoSimulation>`.
pub fn guid_with_model_exchange(
    md: &ModelDescription,
    me: &ModelExchangeDescription,
) -> Result<String, TableError> {
    Ok(guid_of(&render(md, Some(me), "")?))
}

/// The complete modelDescription.xml of an FMU with Model Exchange: the `der(...)` variables
/// after the table's, `<Derivatives>` in ModelStructure, numberOfEventIndicators.
pub fn model_description_xml_with_model_exchange(
    md: &ModelDescription,
    me: &ModelExchangeDescription,
) -> Result<String, TableError> {
    check(md)?;
    check_model_exchange(md, me)?;
    render(md, Some(me), &guid_with_model_exchange(md, me)?)
}

fn render(
    md: &ModelDescription,
    me: Option<&ModelExchangeDescription>,
    guid: &str,
) -> Result<String, TableError> {
    let states = me.map_or(&[][..], |me| me.states);
    let indicator_count = me.map_or(0, |me| me.event_indicators.len());
    let mut x = Xml::new()?;
    x.start(
        "fmiModelDescription",
        &attrs(&[
            ("fmiVersion", some("2.0")),
            ("modelName", some(md.model_name)),
            ("guid", some(guid)),
            ("description", some(md.description)),
            ("author", some(md.author)),
            ("version", some(md.version)),
            ("generationTool", some(md.generation_tool)),
            ("variableNamingConvention", some("flat")),
            ("numberOfEventIndicators", some(indicator_count.to_string())),
        ]),
        false,
    )?;
    // Both interface elements begin and end alike; what each adds stands in between.
    let interface = |specific: &[(&'static str, Option<String>)]| {
        let mut a = attrs(&[
            ("modelIdentifier", some(md.model_identifier)),
            ("needsExecutionTool", some("false")),
        ]);
        a.extend(attrs(specific));
        a.extend(attrs(&[
            ("canBeInstantiatedOnlyOncePerProcess", some("false")),
            ("canNotUseMemoryManagementFunctions", some("true")),
            ("canGetAndSetFMUstate", some("true")),
            ("canSerializeFMUstate", some("true")),
            ("providesDirectionalDerivative", some("false")),
        ]));
        a
    };
    if me.is_some() {
        x.start(
            "ModelExchange",
            &interface(&[("completedIntegratorStepNotNeeded", some("true"))]),
            true,
        )?;
    }
    x.start(
        "CoSimulation",
        &interface(&[
            ("canHandleVariableCommunicationStepSize", some("true")),
            ("canInterpolateInputs", some("false")),
            ("maxOutputDerivativeOrder", some("0")),
            ("canRunAsynchronuously", some("false")),
        ]),
        true,
    )?;

    unit_definitions(&mut x, md.units)?;

    if !md.enumerations.is_empty() {
        x.start("TypeDefinitions", &[], false)?;
        for e in md.enumerations {
            x.start("SimpleType", &attrs(&[("name", some(e.name))]), false)?;
            x.start("Enumeration", &[], false)?;
            enumeration_items(&mut x, e)?;
            x.end("Enumeration")?;
            x.end("SimpleType")?;
        }
        x.end("TypeDefinitions")?;
    }

    log_categories(&mut x, "fmi2")?;
    default_experiment(&mut x, &md.default_experiment)?;

    x.start("ModelVariables", &[], false)?;
    for (i, v) in md.variables.iter().enumerate() {
        // ModelStructure refers to variables by this 1-based index.
        x.writer
            .write_event(Event::Comment(BytesText::new(&format!(
                " index {} ",
                i + 1
            ))))
            .map_err(xml_err)?;
        x.start("ScalarVariable", &variable_attrs(v), false)?;
        let element = match v.base_type {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::Enumeration(_) => "Enumeration",
        };
        x.start(element, &type_attrs(v, true), true)?;
        x.end("ScalarVariable")?;
    }
    // Model Exchange: der(state) for each state, after the table's variables.
    let state_index = |name: &str| {
        md.variables
            .iter()
            .position(|v| v.name == name)
            .map_or(0, |i| i + 1)
    };
    for (k, st) in states.iter().enumerate() {
        x.writer
            .write_event(Event::Comment(BytesText::new(&format!(
                " index {} ",
                md.variables.len() + k + 1
            ))))
            .map_err(xml_err)?;
        x.start("ScalarVariable", &derivative_attrs(st), false)?;
        x.start(
            "Real",
            &attrs(&[("derivative", some(state_index(st.state).to_string()))]),
            true,
        )?;
        x.end("ScalarVariable")?;
    }
    x.end("ModelVariables")?;

    x.start("ModelStructure", &[], false)?;
    let mut structure = model_structure(md);
    // The derivatives depend on the states and inputs (no dependencies attribute: on all of
    // them); at initialization, like the outputs, on the inputs and the parameters.
    let derivatives: Vec<Unknown> = (0..states.len())
        .map(|k| Unknown {
            index: md.variables.len() + k + 1,
            dependencies: Vec::new(),
        })
        .collect();
    let initial_dependencies = initial_dependencies(md);
    structure
        .initial_unknowns
        .extend(derivatives.iter().map(|d| Unknown {
            index: d.index,
            dependencies: initial_dependencies.clone(),
        }));
    for (element, unknowns) in [
        ("Outputs", &structure.outputs),
        ("Derivatives", &derivatives),
        ("InitialUnknowns", &structure.initial_unknowns),
    ] {
        if unknowns.is_empty() {
            continue;
        }
        x.start(element, &[], false)?;
        for u in unknowns {
            let list = |items: &[usize]| {
                items
                    .iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            let kinds = vec!["dependent"; u.dependencies.len()].join(" ");
            // A derivative lists no dependencies: it depends on every state and input.
            let all = element == "Derivatives";
            x.start(
                "Unknown",
                &attrs(&[
                    ("index", some(u.index.to_string())),
                    ("dependencies", (!all).then(|| list(&u.dependencies))),
                    (
                        "dependenciesKind",
                        (!u.dependencies.is_empty()).then_some(kinds),
                    ),
                ]),
                true,
            )?;
        }
        x.end(element)?;
    }
    x.end("ModelStructure")?;
    x.end("fmiModelDescription")?;

    x.finish()
}

/// One documented struct field of type `rust_type` for the variable `v`.
fn rust_field(w: &mut String, v: &Variable) {
    // Brackets escaped: rustdoc would read `[V]` as a link.
    let unit = v.unit.map(|u| format!(" \\[{u}\\]")).unwrap_or_default();
    let _ = writeln!(
        w,
        "    /// {}{unit}\n    pub {}: {},",
        v.description.replace('[', "\\[").replace(']', "\\]"),
        v.name,
        rust_type(v.base_type)
    );
}

fn rust_type(t: BaseType) -> &'static str {
    match t {
        BaseType::Real => "f64",
        BaseType::Integer | BaseType::Enumeration(_) => "i32",
        BaseType::Boolean => "bool",
    }
}

fn rust_literal(v: Option<Value>, t: BaseType) -> String {
    match (v, t) {
        (Some(Value::Real(r)), _) => format!("{r:?}"),
        (Some(Value::Integer(i)), _) => format!("{i}"),
        (Some(Value::Boolean(b)), _) => format!("{b}"),
        (None, BaseType::Real) => "0.0".into(),
        (None, BaseType::Boolean) => "false".into(),
        (None, _) => "0".into(),
    }
}

/// The Rust source of `struct Values` (one field per variable, at its start value in
/// `Default`), its `VariableValues` impl and a `vr` module with one constant per variable.
pub fn rust_values(md: &ModelDescription) -> Result<String, TableError> {
    check(md)?;
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "// Generated by fmi2::codegen from the variable table. Do not edit.\n"
    );
    let _ = writeln!(
        w,
        "/// The value of every variable of `{}`, one field per variable.",
        md.model_identifier
    );
    let _ = writeln!(
        w,
        "#[allow(non_snake_case)]\n#[derive(Clone, Debug, PartialEq)]\npub struct Values {{"
    );
    for v in md.variables {
        rust_field(w, v);
    }
    let _ = writeln!(
        w,
        "}}\n\nimpl Default for Values {{\n    fn default() -> Self {{\n        Values {{"
    );
    for v in md.variables {
        let _ = writeln!(
            w,
            "            {}: {},",
            v.name,
            rust_literal(v.start, v.base_type)
        );
    }
    let _ = writeln!(w, "        }}\n    }}\n}}\n");
    let _ = writeln!(
        w,
        "/// Value references, one constant per variable.\n#[allow(dead_code, non_upper_case_globals)]\npub mod vr {{"
    );
    for v in md.variables {
        let _ = writeln!(w, "    pub const {}: u32 = {};", v.name, v.value_reference);
    }
    let _ = writeln!(w, "}}\n");
    rust_enumerations(w, md);
    let _ = writeln!(w, "impl fmi_core::VariableValues for Values {{");
    let _ = writeln!(
        w,
        "    fn index_of(vr: u32) -> Option<usize> {{\n        match vr {{"
    );
    for (i, v) in md.variables.iter().enumerate() {
        let _ = writeln!(w, "            {} => Some({i}),", v.value_reference);
    }
    let _ = writeln!(w, "            _ => None,\n        }}\n    }}");
    for (kind, ty, pred) in [
        (
            "real",
            "f64",
            (|t: BaseType| t == BaseType::Real) as fn(BaseType) -> bool,
        ),
        ("integer", "i32", |t: BaseType| {
            matches!(t, BaseType::Integer | BaseType::Enumeration(_))
        }),
        ("boolean", "bool", |t: BaseType| t == BaseType::Boolean),
    ] {
        let vars: Vec<&Variable> = md.variables.iter().filter(|v| pred(v.base_type)).collect();
        // One match per accessor; a type without variables answers None without a match.
        let arms = |mutable: bool| -> String {
            if vars.is_empty() {
                return "        let _ = vr;\n        None\n".to_string();
            }
            let mut m = String::from("        match vr {\n");
            for v in &vars {
                let borrow = if mutable { "&mut " } else { "" };
                let _ = writeln!(
                    m,
                    "            {} => Some({borrow}self.{}),",
                    v.value_reference, v.name
                );
            }
            m.push_str("            _ => None,\n        }\n");
            m
        };
        let _ = writeln!(
            w,
            "    fn {kind}(&self, vr: u32) -> Option<{ty}> {{\n{}    }}",
            arms(false)
        );
        let _ = writeln!(
            w,
            "    fn {kind}_mut(&mut self, vr: u32) -> Option<&mut {ty}> {{\n{}    }}",
            arms(true)
        );
    }
    let _ = writeln!(w, "}}");
    Ok(s)
}

/// One Rust enum per enumeration type of the table, in `mod enums`, variants named as the
/// items, so that code and scripts use the table's names instead of repeating the numbers.
fn rust_enumerations(w: &mut String, md: &ModelDescription) {
    let _ = writeln!(
        w,
        "/// The enumeration types of the table as Rust types (`value()` is the FMI Integer).\n#[allow(dead_code, non_camel_case_types, clippy::upper_case_acronyms)]\npub mod enums {{"
    );
    for e in md.enumerations {
        let _ = writeln!(
            w,
            "    /// Enumeration type `{}`.\n    #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]\n    #[repr(i32)]\n    pub enum {} {{",
            e.name, e.name
        );
        for item in e.items {
            let _ = writeln!(
                w,
                "        /// {}\n        {} = {},",
                item.description, item.name, item.value
            );
        }
        let _ = writeln!(w, "    }}\n\n    impl {} {{", e.name);
        let all: Vec<String> = e
            .items
            .iter()
            .map(|i| format!("Self::{}", i.name))
            .collect();
        let _ = writeln!(
            w,
            "        /// Every item, in table order.\n        pub const ALL: [Self; {}] = [{}];",
            e.items.len(),
            all.join(", ")
        );
        let _ = writeln!(
            w,
            "        /// The FMI Integer value of the item.\n        pub const fn value(self) -> i32 {{\n            self as i32\n        }}"
        );
        let _ = writeln!(
            w,
            "        /// The item with this value, if any.\n        pub const fn from_value(value: i32) -> Option<Self> {{\n            match value {{"
        );
        for item in e.items {
            let _ = writeln!(
                w,
                "                {} => Some(Self::{}),",
                item.value, item.name
            );
        }
        let _ = writeln!(
            w,
            "                _ => None,\n            }}\n        }}\n        /// The item's name in modelDescription.xml.\n        pub const fn name(self) -> &'static str {{\n            match self {{"
        );
        for item in e.items {
            let _ = writeln!(w, "                Self::{} => {:?},", item.name, item.name);
        }
        let _ = writeln!(w, "            }}\n        }}\n    }}\n");
    }
    let _ = writeln!(w, "}}\n");
}

/// Everything a build script needs: writes `modelDescription.xml` and `values.rs` (with
/// `GUID` and `MODEL_DESCRIPTION_XML`) into `out_dir`.
pub fn generate(
    md: &ModelDescription,
    out_dir: &std::path::Path,
) -> Result<(), Box<dyn std::error::Error>> {
    write(md, out_dir, &model_description_xml(md)?, &guid(md)?)
}

/// As `generate`, for an FMU that provides Model Exchange as well.
pub fn generate_with_model_exchange(
    md: &ModelDescription,
    me: &ModelExchangeDescription,
    out_dir: &std::path::Path,
) -> Result<(), Box<dyn std::error::Error>> {
    write(
        md,
        out_dir,
        &model_description_xml_with_model_exchange(md, me)?,
        &guid_with_model_exchange(md, me)?,
    )
}

fn write(
    md: &ModelDescription,
    out_dir: &std::path::Path,
    xml: &str,
    guid: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut rust = rust_values(md)?;
    let _ = writeln!(
        rust,
        "\n/// Hash of the generated modelDescription.xml.\npub const GUID: &str = {guid:?};"
    );
    let _ = writeln!(
        rust,
        "/// The generated modelDescription.xml, as packed into the .fmu.\npub const MODEL_DESCRIPTION_XML: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/modelDescription.xml\"));"
    );
    std::fs::write(out_dir.join("modelDescription.xml"), xml)?;
    std::fs::write(out_dir.join("values.rs"), rust)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use fmi_core::units;

    const VARIABLES: &[Variable] = &[
        Variable::real("x", 0, 1.0, "an input")
            .input()
            .unit("rad")
            .display_unit("deg"),
        Variable::real("y", 1, 0.0, "an output")
            .output()
            .unit("rad"),
        Variable::real("k", 2, 2.0, "a gain").tunable().min(0.0),
        Variable::real("k2", 3, 0.0, "derived").calculated_parameter(),
        Variable::enumeration("mode", 4, "Mode", 1, "a mode").parameter(),
    ];

    const fn table(variables: &'static [Variable]) -> ModelDescription {
        fmi_core::fixture::table("t", "t", &[units::RAD], variables)
    }

    const ME: ModelExchangeDescription = ModelExchangeDescription {
        states: &[fmi_core::model_exchange::ContinuousState {
            state: "y",
            derivative_value_reference: 10,
            nominal: 1.0,
        }],
        event_indicators: &[fmi_core::model_exchange::EventIndicator {
            name: "z",
            value_reference: 11,
            description: "a crossing",
        }],
    };

    #[test]
    fn model_exchange_adds_derivatives_indicators_and_their_structure() {
        let md = table(VARIABLES);
        let xml = model_description_xml_with_model_exchange(&md, &ME).unwrap();
        assert!(xml.contains("numberOfEventIndicators=\"1\""));
        assert!(xml.contains("<ModelExchange modelIdentifier=\"t\""));
        assert!(xml.contains("<CoSimulation modelIdentifier=\"t\""));
        // der(y) is variable 6, its state y variable 2.
        assert!(xml.contains("name=\"der(y)\" valueReference=\"10\""));
        assert!(xml.contains("<Real derivative=\"2\"/>"));
        assert!(xml.contains("<Derivatives>\n      <Unknown index=\"6\"/>\n    </Derivatives>"));
        assert!(xml.contains("<Unknown index=\"6\" dependencies=\"1 3 5\""));
        // Without Model Exchange the description is the Co-Simulation one, unchanged.
        let cs = model_description_xml(&md).unwrap();
        assert!(cs.contains("numberOfEventIndicators=\"0\""));
        assert!(
            !cs.contains("ModelExchange") && !cs.contains("der(") && !cs.contains("Derivatives")
        );
        assert_ne!(
            guid_with_model_exchange(&md, &ME).unwrap(),
            guid(&md).unwrap()
        );
    }

    #[test]
    fn bad_state_tables_are_refused_with_the_reason() {
        use fmi_core::model_exchange::ContinuousState;
        const NOMINAL: ModelExchangeDescription = ModelExchangeDescription {
            states: &[ContinuousState {
                state: "y",
                derivative_value_reference: 10,
                nominal: 0.0,
            }],
            event_indicators: &[],
        };
        let bad = fmi_core::fixture::BAD_STATE_TABLES;
        for (me, reason) in bad.into_iter().chain([(NOMINAL, "must be > 0")]) {
            let err = check_model_exchange(&table(VARIABLES), &me).unwrap_err();
            assert!(err.0.contains(reason), "{err}");
        }
    }

    #[test]
    fn xml_lists_outputs_and_initial_unknowns_by_index() {
        let xml = model_description_xml(&table(VARIABLES)).unwrap();
        let outputs = xml
            .split("<Outputs>")
            .nth(1)
            .unwrap()
            .split("</Outputs>")
            .next()
            .unwrap();
        assert_eq!(outputs.matches("<Unknown").count(), 1);
        assert!(outputs.contains("index=\"2\""));
        let initial = xml
            .split("<InitialUnknowns>")
            .nth(1)
            .unwrap()
            .split("</InitialUnknowns>")
            .next()
            .unwrap();
        assert!(initial.contains("index=\"2\"") && initial.contains("index=\"4\""));
        assert!(xml.contains("displayUnit=\"deg\"") && xml.contains("declaredType=\"Mode\""));
        assert!(xml.contains("canHandleVariableCommunicationStepSize=\"true\""));
    }

    #[test]
    fn constant_outputs_are_listed_without_dependencies_and_others_depend_on_the_inputs() {
        const WITH_CONSTANT: &[Variable] = &[
            Variable::real("x", 0, 1.0, "an input").input(),
            Variable::real("y", 1, 0.0, "an output")
                .output()
                .nominal(10.0),
            Variable {
                variability: Variability::Constant,
                initial: Some(Initial::Exact),
                start: Some(Value::Real(4.0)),
                ..Variable::real("c", 2, 4.0, "a constant output").output()
            },
            Variable::real("k", 3, 2.0, "a gain")
                .tunable()
                .non_negative(),
        ];
        let xml = model_description_xml(&table(WITH_CONSTANT)).unwrap();
        let outputs = xml.split("<Outputs>").nth(1).unwrap();
        let outputs = outputs.split("</Outputs>").next().unwrap();
        assert!(
            outputs.contains(
                "<Unknown index=\"2\" dependencies=\"1\" dependenciesKind=\"dependent\"/>"
            ),
            "{outputs}"
        );
        assert!(
            outputs.contains("<Unknown index=\"3\" dependencies=\"\"/>"),
            "{outputs}"
        );
        let initial = xml.split("<InitialUnknowns>").nth(1).unwrap();
        assert!(
            initial.contains("<Unknown index=\"2\" dependencies=\"1 4\""),
            "{initial}"
        );
        assert!(xml.contains("nominal=\"10\"") && xml.contains("min=\"0\""));

        let mut plant = table(WITH_CONSTANT);
        plant.feedthrough = Feedthrough::None;
        let s = model_structure(&plant);
        assert!(s.outputs.iter().all(|u| u.dependencies.is_empty()));
    }

    #[test]
    fn enumerations_become_rust_enums_with_the_table_values() {
        let rust = rust_values(&table(VARIABLES)).unwrap();
        assert!(rust.contains("pub enum Mode {"), "{rust}");
        assert!(rust.contains("one = 1,"));
        assert!(rust.contains("1 => Some(Self::one),"));
    }

    #[test]
    fn guid_follows_the_description_and_nothing_else() {
        const OTHER: &[Variable] = &[Variable::real("x", 0, 1.5, "an input").input().unit("rad")];
        let a = guid(&table(VARIABLES)).unwrap();
        assert_eq!(a, guid(&table(VARIABLES)).unwrap());
        assert_ne!(a, guid(&table(OTHER)).unwrap());
        assert_eq!(a.len(), 38);
    }

    #[test]
    fn bad_tables_are_refused_with_the_reason() {
        const TWICE: &[Variable] = &[
            Variable::real("a", 0, 0.0, "").input(),
            Variable::real("b", 0, 0.0, "").input(),
        ];
        const NO_UNIT: &[Variable] = &[Variable::real("a", 0, 0.0, "").input().unit("furlong")];
        const BAD_START: &[Variable] = &[Variable::enumeration("m", 0, "Mode", 7, "").parameter()];
        const BELOW_MIN: &[Variable] = &[Variable::real("a", 0, -1.0, "").parameter().min(0.0)];
        for (variables, reason) in [
            (TWICE, "used twice"),
            (NO_UNIT, "not in the unit table"),
            (BAD_START, "not an item"),
            (BELOW_MIN, "below min"),
        ] {
            let err = check(&table(variables)).unwrap_err();
            assert!(err.0.contains(reason), "{err}");
        }
    }

    #[test]
    fn generated_rust_dispatches_every_value_reference() {
        let rust = rust_values(&table(VARIABLES)).unwrap();
        for (vr, name) in [(0, "x"), (1, "y"), (2, "k"), (3, "k2")] {
            assert!(
                rust.contains(&format!("{vr} => Some(self.{name}),")),
                "{name}"
            );
        }
        assert!(rust.contains("4 => Some(&mut self.mode),"));
        assert!(rust.contains("x: 1.0,") && rust.contains("k: 2.0,"));
    }

    #[test]
    fn generated_docs_show_units_and_brackets_as_text_not_as_rustdoc_links() {
        const BRACKETS: &[Variable] = &[Variable::real("x", 0, 1.0, "a list [a, b]")
            .input()
            .unit("rad")];
        let rust = rust_values(&table(BRACKETS)).unwrap();
        assert!(
            rust.contains("    /// a list \\[a, b\\] \\[rad\\]\n    pub x: f64,"),
            "{rust}"
        );
    }
}

//! Build-time generation from the variable table, for every standard: the table's checks, the
//! model structure, the Rust struct that holds the values with its value-reference dispatch,
//! the XML writer and the documentation page; and the one entry of a build script
//! ([`Fmu::generate`]), which hands one declaration of the FMU to each standard's
//! [`Generator`]. Used by the FMUs' build scripts only (which write only into OUT_DIR): the FMU
//! binaries never link quick-xml.

use crate::description::*;
use crate::model_exchange::ModelExchangeDescription;
use std::fmt::Write as _;
use std::path::Path;

pub mod html;
pub mod interface;
pub mod parameters;
pub mod xml;

/// One FMU as its build script declares it, once for every standard: its variable table, the
/// interfaces it provides beside Co-Simulation, and the hand-written fragment of its
/// documentation page. The capabilities are each layer's (its `capabilities` module), the same
/// declaration its XML and its refusals come from.
#[derive(Clone, Copy, Debug)]
pub struct Fmu<'a> {
    pub table: &'a ModelDescription,
    /// Model Exchange, for a `ContinuousModel`.
    pub model_exchange: Option<&'a ModelExchangeDescription>,
    /// A separate Scheduled Execution FMU of the same model (FMI 3.0).
    pub scheduled_execution: Option<&'a ScheduledExecutionDescription>,
    /// The fragment's path, relative to the package.
    pub documentation: &'a Path,
}

/// A standard's generator: what it writes into OUT_DIR for one FMU.
pub trait Generator {
    /// Writes the standard's modelDescription.xml(s), documentation page(s) and the Rust
    /// constants of its identity into `out_dir`; `fragment` is the documentation fragment.
    fn generate(
        &self,
        fmu: &Fmu<'_>,
        fragment: &str,
        out_dir: &Path,
    ) -> Result<(), Box<dyn std::error::Error>>;
}

/// A standard's `modelDescription.xml` of a table: the checks it asks beyond the shared ones,
/// and the XML with the FMU's identity (FMI 2.0 GUID, FMI 3.0 instantiation token) written in.
pub trait Description {
    /// What the standard asks of the table and its Model Exchange description beyond [`check`]
    /// and [`check_model_exchange`].
    fn check_more(
        &self,
        _md: &ModelDescription,
        _me: Option<&ModelExchangeDescription>,
    ) -> Result<(), TableError> {
        Ok(())
    }

    /// The description with `identity` written in.
    fn render(
        &self,
        md: &ModelDescription,
        me: Option<&ModelExchangeDescription>,
        identity: &str,
    ) -> Result<String, TableError>;

    /// The identity: the FNV-1a 128 hash of the description rendered with an empty identity,
    /// formatted as a UUID. It follows every change of the XML and nothing else.
    fn identity(
        &self,
        md: &ModelDescription,
        me: Option<&ModelExchangeDescription>,
    ) -> Result<String, TableError> {
        Ok(crate::hash::guid_of(&self.render(md, me, "")?))
    }

    /// The complete, checked description with its identity.
    fn model_description_xml(
        &self,
        md: &ModelDescription,
        me: Option<&ModelExchangeDescription>,
    ) -> Result<String, TableError> {
        check(md)?;
        if let Some(me) = me {
            check_model_exchange(md, me)?;
        }
        self.check_more(md, me)?;
        self.render(md, me, &self.identity(md, me)?)
    }
}

impl Fmu<'_> {
    /// The one call of a build script: checks the declaration, writes `values.rs` (the value
    /// struct and its dispatch) and hands the FMU to each standard's generator.
    pub fn generate(
        &self,
        out_dir: &Path,
        standards: &[&dyn Generator],
    ) -> Result<(), Box<dyn std::error::Error>> {
        check(self.table)?;
        if let Some(me) = self.model_exchange {
            check_model_exchange(self.table, me)?;
        }
        let fragment = html::read_fragment(self.table, self.documentation)?;
        std::fs::write(out_dir.join("values.rs"), rust_values(self.table)?)?;
        for standard in standards {
            standard.generate(self, &fragment, out_dir)?;
        }
        Ok(())
    }

    /// A build script's work for this FMU: [`Fmu::generate`] into `OUT_DIR` (returned), and
    /// cargo told to run the script again when the documentation fragment or one of `sources`
    /// (the files of the tables it compiles, relative to the package) changes.
    pub fn build_script(
        &self,
        sources: &[&str],
        standards: &[&dyn Generator],
    ) -> Result<std::path::PathBuf, Box<dyn std::error::Error>> {
        for source in sources {
            println!("cargo::rerun-if-changed={source}");
        }
        println!("cargo::rerun-if-changed={}", self.documentation.display());
        let out_dir = std::path::PathBuf::from(std::env::var("OUT_DIR")?);
        self.generate(&out_dir, standards)?;
        Ok(out_dir)
    }
}

/// What the generator found wrong with a table.
#[derive(Debug)]
pub struct TableError(pub String);

impl core::fmt::Display for TableError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for TableError {}

pub fn fail<T>(message: String) -> Result<T, TableError> {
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
        if let Some(e) = v.items {
            if e.items.is_empty() || !md.enumerations.iter().any(|d| d.name == e.name) {
                return fail(format!(
                    "{}: selector items {} must be one of the description's enumerations, with items",
                    v.name, e.name
                ));
            }
            if let Some(Value::Integer(s)) = v.start
                && !e.contains(s)
            {
                return fail(format!(
                    "{}: start {s} is not one of the values of {}",
                    v.name, e.name
                ));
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
/// on the inputs if the outputs feed through, a constant on nothing; at initialization an output
/// depends on the inputs unless its outputs are the state's alone, and every unknown may also
/// depend on every parameter with an exact or approximate start value.
pub fn model_structure(md: &ModelDescription) -> ModelStructure {
    let indices = |pred: &dyn Fn(&Variable) -> bool| -> Vec<usize> {
        md.variables
            .iter()
            .enumerate()
            .filter(|(_, v)| pred(v))
            .map(|(i, _)| i + 1)
            .collect()
    };
    let inputs_if = |feed: bool| {
        if feed {
            indices(&|v| v.causality == Causality::Input)
        } else {
            Vec::new()
        }
    };
    let inputs = inputs_if(md.feedthrough.at_communication_points());
    let initial_inputs = inputs_if(md.feedthrough.at_initialization());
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
        let mut dependencies = if output {
            initial_inputs.clone()
        } else {
            Vec::new()
        };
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
/// (if the initial outputs depend on them) and the parameters with an exact or approximate
/// start.
pub fn initial_dependencies(md: &ModelDescription) -> Vec<usize> {
    md.variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (md.feedthrough.at_initialization() && v.causality == Causality::Input)
                || (v.causality == Causality::Parameter
                    && matches!(
                        v.effective_initial(),
                        Some(Initial::Exact | Initial::Approx)
                    ))
        })
        .map(|(i, _)| i + 1)
        .collect()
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
    let most = crate::model_exchange::MAX_STATES;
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

/// One documented struct field of type `rust_type` for the variable `v`.
fn rust_field(w: &mut String, v: &Variable) {
    // Brackets escaped: rustdoc would read `[V]` as a link.
    let unit = v.unit.map(|u| format!(" \\[{u}\\]")).unwrap_or_default();
    let _ = writeln!(
        w,
        "    /// {}{unit}\n    pub {}: {},",
        v.described(false).replace('[', "\\[").replace(']', "\\]"),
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
        "// Generated by fmi_core::codegen from the variable table. Do not edit.\n"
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
    // The accessors are inlined into the typed get and set bodies (one jump table each), where
    // an importer calls them every step.
    let _ = writeln!(w, "impl fmi_core::VariableValues for Values {{");
    let _ = writeln!(
        w,
        "    #[inline(always)]\n    fn index_of(vr: u32) -> Option<usize> {{\n        match vr {{"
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
            "    #[inline(always)]\n    fn {kind}(&self, vr: u32) -> Option<{ty}> {{\n{}    }}",
            arms(false)
        );
        let _ = writeln!(
            w,
            "    #[inline(always)]\n    fn {kind}_mut(&mut self, vr: u32) -> Option<&mut {ty}> {{\n{}    }}",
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
    // A blank line between the types, none before the module's end (rustfmt's layout: the
    // reviewed copies of this output are formatted source).
    if w.ends_with("\n\n") {
        w.pop();
    }
    let _ = writeln!(w, "}}\n");
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::fixture::{GEAR, GEARS, VARIABLES, table_of as table};

    #[test]
    fn selectors_are_integers_with_their_range_and_values_named() {
        let md = ModelDescription {
            enumerations: &[GEAR],
            ..table(GEARS)
        };
        let v = md.variable("gear").unwrap();
        assert_eq!(
            (v.base_type, v.min, v.max),
            (BaseType::Integer, Some(1.0), Some(3.0))
        );
        assert_eq!(v.described(false), "gear: 1 low, 3 high");
        let row = html::Row::of(v, &|_| String::new());
        assert_eq!(row.description, "gear: 1 low (slow), 3 high (fast)");
        // 2 lies in [1, 3] but is none of the values.
        assert_eq!(
            md.check_value(v, Value::Integer(2)),
            Err("gear = 2 is not one of its values: it must be 1 (low), 3 (high)".into())
        );
        assert_eq!(md.check_value(v, Value::Integer(3)), Ok(()));
        assert_eq!(md.declared_enumerations().count(), 0);
        assert!(rust_values(&md).unwrap().contains("pub enum Gear {"));
        const BAD_START: &[Variable] =
            &[Variable::selector("gear", 0, &GEAR, 2, "gear").parameter()];
        let bad = ModelDescription {
            enumerations: &[GEAR],
            ..table(BAD_START)
        };
        let error = check(&bad).unwrap_err().0;
        assert!(
            error.contains("start 2 is not one of the values of Gear"),
            "{error}"
        );
        // Its values must be one of the description's enumerations (the Rust enum).
        let error = check(&table(GEARS)).unwrap_err().0;
        assert!(
            error.contains("must be one of the description's enumerations"),
            "{error}"
        );
    }

    #[test]
    fn bad_state_tables_are_refused_with_the_reason() {
        use crate::model_exchange::ContinuousState;
        const NOMINAL: ModelExchangeDescription = ModelExchangeDescription {
            states: &[ContinuousState {
                state: "y",
                derivative_value_reference: 10,
                nominal: 0.0,
            }],
            event_indicators: &[],
        };
        let bad = crate::fixture::BAD_STATE_TABLES;
        for (me, reason) in bad.into_iter().chain([(NOMINAL, "must be > 0")]) {
            let err = check_model_exchange(&table(VARIABLES), &me).unwrap_err();
            assert!(err.0.contains(reason), "{err}");
        }
    }

    #[test]
    fn enumerations_become_rust_enums_with_the_table_values() {
        let rust = rust_values(&table(VARIABLES)).unwrap();
        assert!(rust.contains("pub enum Mode {"), "{rust}");
        assert!(rust.contains("one = 1,"));
        assert!(rust.contains("1 => Some(Self::one),"));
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

//! The variable table: the one source of truth of an FMU's interface.
//!
//! Each FMU writes one `ModelDescription` constant. The build script turns it into
//! `modelDescription.xml`, the GUID and the Rust struct that holds the values
//! (see `codegen`); at run time the FMI layer uses the same table to check every
//! get and set against causality, variability, type and range.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The FMI base type of a variable; enumerations name their `EnumerationType`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    Enumeration(&'static str),
}

/// A start value (or a value in general) of one of the FMI 2.0 base types.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One model variable. Build it with the `const fn` constructors and modifiers below.
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub description: &'static str,
    pub base_type: BaseType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None`: no `initial` attribute (the standard's default for the combination).
    pub initial: Option<Initial>,
    /// `None` for calculated variables, which carry no start value.
    pub start: Option<Value>,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    /// Allowed range, inclusive as FMI's `min` and `max` are: the layer accepts exactly what the
    /// XML declares. A quantity that must be > 0 declares the smallest value its numerics
    /// can compute with, not 0.
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// The `nominal` attribute: the magnitude a solver scales this variable by.
    pub nominal: Option<f64>,
    /// A selector ([`Variable::selector`]): an Integer whose values are the items of this
    /// enumeration type, named in its description.
    pub items: Option<&'static EnumerationType>,
}

impl Variable {
    const fn new(
        name: &'static str,
        value_reference: u32,
        base_type: BaseType,
        start: Value,
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            value_reference,
            description,
            base_type,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            start: Some(start),
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            nominal: None,
            items: None,
        }
    }

    pub const fn real(name: &'static str, vr: u32, start: f64, description: &'static str) -> Self {
        Self::new(name, vr, BaseType::Real, Value::Real(start), description)
    }

    pub const fn integer(
        name: &'static str,
        vr: u32,
        start: i32,
        description: &'static str,
    ) -> Self {
        Self::new(
            name,
            vr,
            BaseType::Integer,
            Value::Integer(start),
            description,
        )
    }

    pub const fn boolean(
        name: &'static str,
        vr: u32,
        start: bool,
        description: &'static str,
    ) -> Self {
        Self::new(
            name,
            vr,
            BaseType::Boolean,
            Value::Boolean(start),
            description,
        )
    }

    /// An enumeration of type `type_name` (one of the description's `enumerations`).
    pub const fn enumeration(
        name: &'static str,
        vr: u32,
        type_name: &'static str,
        start: i32,
        description: &'static str,
    ) -> Self {
        Self::new(
            name,
            vr,
            BaseType::Enumeration(type_name),
            Value::Integer(start),
            description,
        )
    }

    /// A selector: an Integer variable whose values are the items of `items`, with `min` and
    /// `max` their smallest and largest value and the items named in its description (and in
    /// the documentation page, with their descriptions). Masters that know no Enumeration type
    /// (OSP libcosim, Ecos) set it as the Integer it is; the layer refuses any value that is
    /// not an item. `items` must be one of the description's `enumerations`.
    pub const fn selector(
        name: &'static str,
        vr: u32,
        items: &'static EnumerationType,
        start: i32,
        description: &'static str,
    ) -> Self {
        let mut v = Self::new(
            name,
            vr,
            BaseType::Integer,
            Value::Integer(start),
            description,
        );
        let (min, max) = item_bounds(items.items, i32::MAX, i32::MIN);
        v.min = Some(min as f64);
        v.max = Some(max as f64);
        v.items = Some(items);
        v
    }

    /// The description as the XML and the documentation give it: a selector's values named
    /// after it ("control law: 1 SMC, 2 SMCSPO"), with `item_descriptions` each item's
    /// description too.
    pub fn described(&self, item_descriptions: bool) -> String {
        let Some(items) = self.items else {
            return self.description.to_string();
        };
        let named: Vec<String> = items
            .items
            .iter()
            .map(|item| {
                if item_descriptions {
                    format!("{} {} ({})", item.value, item.name, item.description)
                } else {
                    format!("{} {}", item.value, item.name)
                }
            })
            .collect();
        format!("{}: {}", self.description, named.join(", "))
    }

    /// A continuous input; its start value is the value used until the master sets it.
    pub const fn input(mut self) -> Self {
        self.causality = Causality::Input;
        self.variability = match self.base_type {
            BaseType::Real => Variability::Continuous,
            _ => Variability::Discrete,
        };
        self
    }

    /// An output computed by the model: no start value, `initial="calculated"`.
    pub const fn output(mut self) -> Self {
        self.causality = Causality::Output;
        self.variability = match self.base_type {
            BaseType::Real => Variability::Continuous,
            _ => Variability::Discrete,
        };
        self.initial = Some(Initial::Calculated);
        self.start = None;
        self
    }

    /// A parameter fixed after initialization.
    pub const fn parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Exact);
        self
    }

    /// A parameter that the master may change between communication steps.
    pub const fn tunable(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Tunable;
        self.initial = Some(Initial::Exact);
        self
    }

    /// A parameter computed from others; readable from initialization mode on.
    pub const fn calculated_parameter(mut self) -> Self {
        self.causality = Causality::CalculatedParameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Calculated);
        self.start = None;
        self
    }

    /// Discrete-time (for instance a sampled output held between sample instants).
    pub const fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }

    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    pub const fn display_unit(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
        self
    }

    pub const fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    pub const fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }

    /// `min <= x <= max`.
    pub const fn range(self, min: f64, max: f64) -> Self {
        self.min(min).max(max)
    }

    /// >= 0.
    pub const fn non_negative(self) -> Self {
        self.min(0.0)
    }

    pub const fn nominal(mut self, nominal: f64) -> Self {
        self.nominal = Some(nominal);
        self
    }

    /// Whether `x` lies in the variable's range (NaN never does).
    #[inline]
    pub fn in_range(&self, x: f64) -> bool {
        let above_min = match self.min {
            Some(min) => x >= min,
            None => !x.is_nan(),
        };
        let below_max = match self.max {
            Some(max) => x <= max,
            None => !x.is_nan(),
        };
        above_min && below_max
    }

    /// The range in words, as the XML declares it: ">= 0", "<= 1", "in [a, b]".
    pub fn range_text(&self) -> String {
        use crate::text::Num;
        match (self.min, self.max) {
            (None, None) => "finite".to_string(),
            (Some(min), None) => format!(">= {}", Num(min)),
            (None, Some(max)) => format!("<= {}", Num(max)),
            (Some(min), Some(max)) => format!("in [{}, {}]", Num(min), Num(max)),
        }
    }

    /// The `initial` attribute, or the standard's default for this causality and variability.
    pub const fn effective_initial(&self) -> Option<Initial> {
        match self.initial {
            Some(initial) => Some(initial),
            None => match self.causality {
                Causality::Input => None,
                _ => Some(Initial::Calculated),
            },
        }
    }

    /// True where the model computes the value (outputs and calculated parameters).
    pub const fn is_calculated(&self) -> bool {
        matches!(self.effective_initial(), Some(Initial::Calculated))
    }
}

/// The smallest and largest item value, starting from `lo` and `hi`.
const fn item_bounds(items: &[EnumerationItem], lo: i32, hi: i32) -> (i32, i32) {
    match items {
        [first, rest @ ..] => item_bounds(
            rest,
            if first.value < lo { first.value } else { lo },
            if first.value > hi { first.value } else { hi },
        ),
        [] => (lo, hi),
    }
}

/// A unit in terms of the SI base units: value_in_SI = factor * value + offset.
#[derive(Clone, Copy, Debug, Default)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
    pub factor: f64,
    pub offset: f64,
}

impl BaseUnit {
    /// The unit "1" with factor 1: start from it and set the exponents that apply.
    pub const ONE: BaseUnit = BaseUnit {
        kg: 0,
        m: 0,
        s: 0,
        a: 0,
        k: 0,
        mol: 0,
        cd: 0,
        rad: 0,
        factor: 1.0,
        offset: 0.0,
    };

    /// A coherent SI unit (factor 1) with these exponents of kg, m, s, A and rad.
    pub const fn si(kg: i32, m: i32, s: i32, a: i32, rad: i32) -> BaseUnit {
        BaseUnit {
            kg,
            m,
            s,
            a,
            rad,
            ..BaseUnit::ONE
        }
    }
}

/// A display unit: value_in_display_unit = factor * value + offset.
#[derive(Clone, Copy, Debug)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

#[derive(Clone, Copy, Debug)]
pub struct Unit {
    pub name: &'static str,
    pub base_unit: BaseUnit,
    pub display_units: &'static [DisplayUnit],
}

impl Unit {
    /// A unit without display units.
    pub const fn new(name: &'static str, base_unit: BaseUnit) -> Unit {
        Unit {
            name,
            base_unit,
            display_units: &[],
        }
    }
}

/// degrees per radian, for `displayUnit="deg"`.
pub const DEG: DisplayUnit = DisplayUnit {
    name: "deg",
    factor: 180.0 / core::f64::consts::PI,
    offset: 0.0,
};

#[derive(Clone, Copy, Debug)]
pub struct EnumerationItem {
    pub name: &'static str,
    pub value: i32,
    pub description: &'static str,
}

#[derive(Clone, Copy, Debug)]
pub struct EnumerationType {
    pub name: &'static str,
    pub items: &'static [EnumerationItem],
}

impl EnumerationType {
    pub fn contains(&self, value: i32) -> bool {
        self.items.iter().any(|item| item.value == value)
    }
}

#[derive(Clone, Copy, Debug)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// How the outputs depend on the inputs at the same communication point: what
/// ModelStructure's `dependencies` say (masters such as OMSimulator schedule by it and see an
/// algebraic loop where every output depends on every input).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feedthrough {
    /// The outputs are functions of the FMU's state alone (an integrator, a plant): no output
    /// depends directly on an input, `dependencies=""`.
    None,
    /// Every output may depend directly on every input (a sampled controller, a gain).
    AllInputs,
    /// Every output is held from the last step (or initialization), computed from the inputs
    /// set before it: setting an input changes no output until the next step, so no output
    /// depends on an input directly (`dependencies=""`), while the initial outputs depend on
    /// the inputs' initial values.
    Held,
}

impl Feedthrough {
    /// Whether an output depends directly on the inputs at a communication point.
    pub fn at_communication_points(self) -> bool {
        self == Feedthrough::AllInputs
    }

    /// Whether an initial output depends on the inputs' initial values.
    pub fn at_initialization(self) -> bool {
        self != Feedthrough::None
    }
}

/// Everything `modelDescription.xml` says about one FMU, in one constant.
#[derive(Clone, Copy, Debug)]
pub struct ModelDescription {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub author: &'static str,
    /// The tool (or project) that generated the FMU; each standard's generator writes it into
    /// the `generationTool` attribute with the layer's name ("fmi2 layer", "fmi3 layer").
    pub generation_tool: &'static str,
    /// The first 8 bytes of a serialized FMU state of this FMU (see `crate::state`).
    pub state_magic: [u8; 8],
    pub units: &'static [Unit],
    pub enumerations: &'static [EnumerationType],
    pub default_experiment: DefaultExperiment,
    pub feedthrough: Feedthrough,
    pub variables: &'static [Variable],
}

impl ModelDescription {
    pub fn enumeration(&self, name: &str) -> Option<&EnumerationType> {
        self.enumerations.iter().find(|e| e.name == name)
    }

    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The values `v` may take, if they are a list: an Enumeration's items or a selector's.
    pub fn items_of(&self, v: &Variable) -> Option<&EnumerationType> {
        match v.base_type {
            BaseType::Enumeration(t) => self.enumeration(t),
            _ => v.items,
        }
    }

    /// The enumeration types that Enumeration variables declare, the `<TypeDefinitions>` of
    /// the XML (a selector's items are named in its description instead).
    pub fn declared_enumerations(&self) -> impl Iterator<Item = &EnumerationType> {
        self.enumerations.iter().filter(|e| {
            self.variables
                .iter()
                .any(|v| v.base_type == BaseType::Enumeration(e.name))
        })
    }

    /// Checks one value of `v` against the table: finite (Reals), in range, an item of its
    /// enumeration. The error names the variable, the value and what it must be.
    pub fn check_value(&self, v: &Variable, value: Value) -> Result<(), String> {
        use crate::text::Num;
        let x = match value {
            Value::Real(x) => x,
            Value::Integer(i) => f64::from(i),
            Value::Boolean(_) => return Ok(()),
        };
        if !x.is_finite() {
            return Err(format!(
                "{} = {} is not a finite number: it must be {}",
                v.name,
                Num(x),
                v.range_text()
            ));
        }
        if let Value::Integer(i) = value
            && let Some(e) = self.items_of(v)
            && !e.contains(i)
        {
            let named: Vec<String> = e
                .items
                .iter()
                .map(|item| format!("{} ({})", item.value, item.name))
                .collect();
            let what = match v.base_type {
                BaseType::Enumeration(t) => format!("an item of the enumeration {t}"),
                _ => "one of its values".to_string(),
            };
            return Err(format!(
                "{} = {i} is not {what}: it must be {}",
                v.name,
                named.join(", ")
            ));
        }
        if !v.in_range(x) {
            return Err(format!(
                "{} = {} is out of range: it must be {}",
                v.name,
                Num(x),
                v.range_text()
            ));
        }
        Ok(())
    }
}

/// The clock of an FMI 3.0 Scheduled Execution FMU (part of the model's description, beside
/// its variable table).
#[derive(Clone, Copy, Debug)]
pub struct ClockDescription {
    pub name: &'static str,
    /// Disjoint from the table's value references and from FMI 3.0 `time`'s.
    pub value_reference: u32,
    pub description: &'static str,
    /// The `priority` attribute, mandatory for input clocks in Scheduled Execution.
    pub priority: u32,
    /// The fixed parameter of the table whose value is the clock's interval, in s.
    pub interval_parameter: &'static str,
}

/// What the Scheduled Execution FMU of a model declares beyond its variable table.
#[derive(Clone, Copy, Debug)]
pub struct ScheduledExecutionDescription {
    /// The Scheduled Execution FMU's modelIdentifier (its binary's name in the archive).
    pub model_identifier: &'static str,
    pub clock: ClockDescription,
}

/// The log categories every FMU of this layer declares, in this order.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Sample instants, mode changes and other events",
    ),
    ("logStatusWarning", "Messages with status fmi2Warning"),
    ("logStatusDiscard", "Messages with status fmi2Discard"),
    ("logStatusError", "Messages with status fmi2Error"),
    ("logStatusFatal", "Messages with status fmi2Fatal"),
    ("logAll", "All messages"),
];

/// One capability attribute of a modelDescription.xml, as a layer declares it (its
/// `capabilities` module): the generator writes it into the XML, and the layer refuses a call
/// of a capability declared absent by naming it, so the two cannot disagree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Flag {
    pub attribute: &'static str,
    pub value: &'static str,
}

impl Flag {
    pub const fn new(attribute: &'static str, value: &'static str) -> Flag {
        Flag { attribute, value }
    }
}

/// `attribute="value"`, as the XML writes it.
impl core::fmt::Display for Flag {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}=\"{}\"", self.attribute, self.value)
    }
}

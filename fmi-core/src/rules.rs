//! The rules of getting and setting a variable of the table, the same in FMI 2.0 and FMI 3.0:
//! who may set what in which phase of the state machine, why a set is refused, and which values
//! a variable takes. Each layer maps its own states and statuses onto these.

use crate::description::{Causality, ModelDescription, Value, Variability, Variable};

/// Where the state machine is, as far as setting a variable goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetPhase {
    /// Instantiated or Initialization Mode: every variable that is not calculated or constant.
    Configuring,
    /// Between steps (Co-Simulation) or in Event Mode: inputs and tunable parameters.
    Stepping,
    /// Model Exchange between events: continuous inputs only.
    ContinuousTime,
    /// Any other state: nothing.
    Closed,
}

/// Whether the standard lets the importer set `v` in this phase.
#[inline]
pub fn settable(v: &Variable, phase: SetPhase) -> bool {
    if v.variability == Variability::Constant || v.is_calculated() {
        return false;
    }
    match phase {
        SetPhase::Configuring => true,
        SetPhase::Stepping => {
            v.causality == Causality::Input
                || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        SetPhase::ContinuousTime => {
            v.causality == Causality::Input && v.variability == Variability::Continuous
        }
        SetPhase::Closed => false,
    }
}

/// Why `v` cannot be set in `state` (named as the standard's messages name it).
#[cold]
pub fn refuse_set_message(v: &Variable, state: &str) -> String {
    let why = if v.variability == Variability::Constant {
        "it is a constant".to_string()
    } else if v.is_calculated() {
        format!("it is calculated by the FMU (causality {:?})", v.causality)
    } else {
        format!(
            "a {:?} {:?} variable cannot be set in state {state}",
            v.variability, v.causality
        )
    };
    format!(
        "cannot set {} (value reference {}): {why}",
        v.name, v.value_reference
    )
}

/// How a refused value is answered: a non-finite real is discarded (the importer may retry),
/// anything else is an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refusal {
    Discard,
    Error,
}

/// Checks a value against the table (finite, in range, an item of its enumeration) with the
/// table's own check, so both standards say the same.
#[inline]
pub fn check_value(
    description: &ModelDescription,
    v: &Variable,
    value: Value,
) -> Result<(), (Refusal, String)> {
    // Fast path of the importer's every-step set of a real input.
    if let Value::Real(x) = value
        && x.is_finite()
        && v.in_range(x)
    {
        return Ok(());
    }
    check_value_slowly(description, v, value)
}

#[cold]
fn check_value_slowly(
    description: &ModelDescription,
    v: &Variable,
    value: Value,
) -> Result<(), (Refusal, String)> {
    description.check_value(v, value).map_err(|message| {
        let refusal = match value {
            Value::Real(x) if !x.is_finite() => Refusal::Discard,
            _ => Refusal::Error,
        };
        (refusal, format!("{message}: the value is refused"))
    })
}

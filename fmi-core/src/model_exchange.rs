//! What a model adds to be run as Model Exchange, in FMI 2.0 and FMI 3.0: its continuous states (table
//! variables), their derivatives and nominal values, and its event indicators, described by a
//! constant table (for the XML) and computed by [`ContinuousModel`] (for the C API). The master's
//! solver integrates the states; the model evaluates the same right-hand side its own
//! Co-Simulation integrator uses.

use crate::model::{Model, ModelError};
use crate::text::Num;

/// One continuous state: the table variable that holds it, the value reference of the
/// generated derivative variable `der(<state>)`, and the state's nominal magnitude.
#[derive(Clone, Copy, Debug)]
pub struct ContinuousState {
    pub state: &'static str,
    pub derivative_value_reference: u32,
    pub nominal: f64,
}

/// One event indicator whose sign change is an event: in FMI 3.0 a generated local Float64
/// variable, in FMI 2.0 only counted (numberOfEventIndicators).
#[derive(Clone, Copy, Debug)]
pub struct EventIndicator {
    pub name: &'static str,
    pub value_reference: u32,
    pub description: &'static str,
}

/// The Model Exchange side of one FMU, in one constant beside its variable table.
#[derive(Clone, Copy, Debug)]
pub struct ModelExchangeDescription {
    pub states: &'static [ContinuousState],
    pub event_indicators: &'static [EventIndicator],
}

/// A model whose right-hand side an importer's solver integrates. The layer calls these in the
/// order the Model Exchange state machine of its standard allows; none may allocate.
pub trait ContinuousModel: Model {
    const MODEL_EXCHANGE: &'static ModelExchangeDescription;

    /// After `exit_initialization`: whether this configuration (parameters) can run as Model
    /// Exchange; the message says why not.
    fn check_model_exchange(&self) -> Result<(), ModelError>;

    /// The continuous states, in the order of `MODEL_EXCHANGE.states`.
    fn continuous_states(&self, x: &mut [f64]);
    fn set_continuous_states(&mut self, x: &[f64]);

    /// The derivatives at time `t`, the current states and the current inputs.
    fn derivatives(&self, t: f64, dx: &mut [f64]);

    /// The event indicators at time `t`, the current states and inputs.
    fn event_indicators(&self, t: f64, z: &mut [f64]);

    /// Brings the outputs (and the variables that hold the states) up to date with the states
    /// and inputs, before the importer reads values.
    fn update_outputs(&mut self, t: f64);

    /// At an event (fmi2NewDiscreteStates, fmi3UpdateDiscreteStates): applies what the model does there (a state
    /// reset, for instance); returns whether the continuous states changed.
    fn update_at_event(&mut self, t: f64) -> bool;
}

/// The arrays an importer's solver exchanges with a [`ContinuousModel`], with the checks and
/// messages both standards' layers give them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Array {
    Derivatives,
    EventIndicators,
    States,
    Nominals,
}

impl Array {
    /// The plural the messages use.
    pub fn what(self) -> &'static str {
        match self {
            Array::Derivatives => "derivatives",
            Array::EventIndicators => "event indicators",
            Array::States => "states",
            Array::Nominals => "nominals",
        }
    }

    /// How many elements the model has.
    pub fn count<M: ContinuousModel>(self) -> usize {
        match self {
            Array::EventIndicators => M::MODEL_EXCHANGE.event_indicators.len(),
            _ => M::MODEL_EXCHANGE.states.len(),
        }
    }

    /// The variable element `i` stands for, as messages name it.
    pub fn element_name<M: ContinuousModel>(self, i: usize) -> String {
        let state = || {
            M::MODEL_EXCHANGE
                .states
                .get(i)
                .map_or(String::new(), |s| s.state.to_string())
        };
        match self {
            Array::Derivatives => format!("der({})", state()),
            Array::EventIndicators => M::MODEL_EXCHANGE
                .event_indicators
                .get(i)
                .map_or(String::new(), |z| z.name.to_string()),
            Array::States | Array::Nominals => state(),
        }
    }

    /// Why an array of `n` elements (`null` if the pointer is null) is refused, if it is.
    pub fn length_error<M: ContinuousModel>(self, null: bool, n: usize) -> Option<String> {
        let expected = self.count::<M>();
        if n != expected {
            Some(format!(
                "{n} {} asked for, this FMU has {expected}",
                self.what()
            ))
        } else if null && n > 0 {
            Some("the array is NULL".to_string())
        } else {
            None
        }
    }

    /// Fills `out` from the model at time `t`; then names the first non-finite element, if
    /// any (never a silent NaN).
    pub fn fill<M: ContinuousModel>(self, model: &M, t: f64, out: &mut [f64]) -> Option<String> {
        match self {
            Array::Derivatives => model.derivatives(t, out),
            Array::EventIndicators => model.event_indicators(t, out),
            Array::States => model.continuous_states(out),
            Array::Nominals => {
                for (slot, s) in out.iter_mut().zip(M::MODEL_EXCHANGE.states) {
                    *slot = s.nominal;
                }
            }
        }
        let (i, v) = out.iter().enumerate().find(|(_, v)| !v.is_finite())?;
        Some(format!(
            "{} = {} at t = {}: the model is not finite there",
            self.element_name::<M>(i),
            Num(*v),
            Num(t)
        ))
    }
}

/// The most continuous states (and event indicators) a [`ContinuousModel`] may have: a get of
/// one derivative or event indicator by value reference evaluates the model into a buffer of
/// this size on the stack (no heap in a get); the generators refuse larger tables.
pub const MAX_STATES: usize = 64;

/// The value of the derivative `der(x)` or, with `event_indicators` (FMI 3.0 declares them as
/// local variables), the event indicator whose value reference is `vr`, at time `t` and the
/// model's current states and inputs; `None` if `vr` is neither. A non-finite value is an
/// `Err` naming the variable. The body of [`Model::declared_real`] for a `ContinuousModel`.
pub fn declared_real<M: ContinuousModel>(
    model: &M,
    t: f64,
    vr: u32,
    event_indicators: bool,
) -> Option<Result<f64, String>> {
    let me = M::MODEL_EXCHANGE;
    let (array, i) = match me
        .states
        .iter()
        .position(|s| s.derivative_value_reference == vr)
    {
        Some(i) => (Array::Derivatives, i),
        None if event_indicators => (
            Array::EventIndicators,
            me.event_indicators
                .iter()
                .position(|z| z.value_reference == vr)?,
        ),
        None => return None,
    };
    let mut buffer = [0.0; MAX_STATES];
    let out = buffer.get_mut(..array.count::<M>())?;
    match array {
        Array::EventIndicators => model.event_indicators(t, out),
        _ => model.derivatives(t, out),
    }
    let x = *out.get(i)?;
    Some(if x.is_finite() {
        Ok(x)
    } else {
        Err(format!(
            "{} = {} at t = {}: the model is not finite there",
            array.element_name::<M>(i),
            Num(x),
            Num(t)
        ))
    })
}

/// Why states from the importer are refused (a non-finite one), if they are.
pub fn refuse_states<M: ContinuousModel>(x: &[f64]) -> Option<String> {
    let (s, v) = M::MODEL_EXCHANGE
        .states
        .iter()
        .zip(x)
        .find(|(_, v)| !v.is_finite())?;
    Some(format!(
        "{} = {} is not a finite number: the states are refused",
        s.state,
        Num(*v)
    ))
}

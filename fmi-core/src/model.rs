//! What an FMU's model provides to the FMI layer. A model is plain Rust: no pointers, no C types,
//! testable without FFI. The layer owns the state machine, the checks and the logging.

use crate::description::ModelDescription;
use crate::state::{StateError, StateReader, StateWriter};

/// The values of all variables of one FMU, one field per variable. The build script generates
/// the struct and this impl from the variable table (`codegen::rust_values`).
pub trait VariableValues: Clone + Send + 'static {
    /// Position of the variable with this value reference in the table, if any.
    fn index_of(vr: u32) -> Option<usize>;
    fn real(&self, vr: u32) -> Option<f64>;
    fn real_mut(&mut self, vr: u32) -> Option<&mut f64>;
    fn integer(&self, vr: u32) -> Option<i32>;
    fn integer_mut(&mut self, vr: u32) -> Option<&mut i32>;
    fn boolean(&self, vr: u32) -> Option<bool>;
    fn boolean_mut(&mut self, vr: u32) -> Option<&mut bool>;
}

/// Why a model call failed. The layer logs the message with the status and moves the instance to
/// the state the standard prescribes. Building one allocates: only on the failure path.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError {
    pub kind: ErrorKind,
    pub message: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// Discard: this step (or value) was refused; the instance stays usable.
    Discard,
    /// Error: the instance cannot go on without a reset or a restored FMU state.
    Error,
}

impl ModelError {
    pub fn discard(message: impl Into<String>) -> Self {
        ModelError {
            kind: ErrorKind::Discard,
            message: message.into(),
        }
    }

    pub fn error(message: impl Into<String>) -> Self {
        ModelError {
            kind: ErrorKind::Error,
            message: message.into(),
        }
    }
}

/// A message channel from the model to the importer's logger, honouring SetDebugLogging.
pub trait Log {
    /// Whether `logEvents` messages reach the master; check before formatting one.
    fn events_enabled(&self) -> bool;
    fn event(&mut self, message: &str);
    fn warning(&mut self, message: &str);
}

/// A `Log` that drops everything: for tests of pure models and for benchmarks.
pub struct NoLog;

impl Log for NoLog {
    fn events_enabled(&self) -> bool {
        false
    }
    fn event(&mut self, _message: &str) {}
    fn warning(&mut self, _message: &str) {}
}

/// One FMU's model. `new()` gives every variable its start value; the layer calls the hooks in
/// the order the state machine of the standard allows.
pub trait Model: Clone + Send + 'static {
    type Values: VariableValues;

    /// The variable table and everything else that goes into modelDescription.xml.
    const DESCRIPTION: &'static ModelDescription;
    /// The hash of the generated modelDescription.xml (see `codegen::guid`).
    const GUID: &'static str;

    /// A model at its start values: the state right after instantiation and reset.
    fn new() -> Self;

    fn values(&self) -> &Self::Values;
    fn values_mut(&mut self) -> &mut Self::Values;

    /// Checks every parameter: the table's rows (finite, `min`/`max`, enumeration items,
    /// see [`check_table`]), then [`Model::check_relations`]. The message names the
    /// parameter, its value and the range. The layer calls it at ExitInitializationMode,
    /// after every set of a tunable parameter during stepping (the old values are restored if
    /// this fails) and on a deserialized FMU state.
    fn check_parameters(&self) -> Result<(), ModelError> {
        check_table(Self::DESCRIPTION, self.values(), false)?;
        self.check_relations()
    }

    /// What one row of the table cannot say: relations between parameters (d_rod < d_bore).
    fn check_relations(&self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Called while in initialization mode before a get, after values were set, so that
    /// outputs and calculated parameters are consistent with the inputs, the parameters and the
    /// start time (FMI 2.0 fmi2SetupExperiment, FMI 3.0 fmi3EnterInitializationMode, else 0).
    fn update_initial_values(&mut self, _start_time: f64) {}

    /// Called during stepping after a tunable parameter was set and passed `check_parameters`,
    /// so that values derived from it are refreshed once, not in every step.
    fn parameters_changed(&mut self) {}

    /// A Real variable the modelDescription declares beside the table, at time `t`: for a
    /// [`ContinuousModel`](crate::model_exchange::ContinuousModel) the derivatives `der(x)` and,
    /// where the standard declares them as variables (`event_indicators`: FMI 3.0), the event
    /// indicators; implement it with [`declared_real`](crate::model_exchange::declared_real).
    /// A master may read every declared variable through every interface (libcosim's observer
    /// does), so the Co-Simulation instance answers these too. `None`: `vr` is none of them;
    /// `Err`: the value is not finite (the message names it).
    fn declared_real(
        &self,
        _t: f64,
        _vr: u32,
        _event_indicators: bool,
    ) -> Option<Result<f64, String>> {
        None
    }

    /// ExitInitializationMode, after `check_parameters` passed: start time is `start_time`.
    fn exit_initialization(&mut self, start_time: f64, log: &mut dyn Log)
    -> Result<(), ModelError>;

    /// One Co-Simulation step (DoStep) over [t, t + h). Must not allocate on the success path.
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError>;

    /// The model's internal state beyond `values()` (observer states, integrator states, ...),
    /// written for SerializeFMUstate. `read_state` reads exactly what this wrote.
    fn write_state(&self, writer: &mut StateWriter);
    fn read_state(&mut self, reader: &mut StateReader) -> Result<(), StateError>;

    /// The invariants of the model's own state against the instance's `clock`, on a
    /// deserialized FMU state after `read_state`: a checksum proves the bytes undamaged, not
    /// that a run can reach them (a sample clock ahead of the time, a piston outside its
    /// cylinder). The message names the field and its value.
    fn check_state(&self, _clock: &Clock) -> Result<(), ModelError> {
        Ok(())
    }
}

/// Where an FMU state stands in time, for [`Model::check_state`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    /// Taken after ExitInitializationMode: the model's state is the one initialization made
    /// at `start_time` and the steps (or ticks) since brought to `time`.
    pub initialized: bool,
    pub start_time: f64,
    /// The end of the last successful step, or the time of the last tick run.
    pub time: f64,
    /// The instance runs the model's ticks (FMI 3.0 Scheduled Execution): a tick at `time`
    /// has run, where a step ending at `time` leaves it to the next step.
    pub scheduled: bool,
}

/// Formats a parameter range violation the same way everywhere.
pub fn out_of_range(name: &str, value: f64, range: &str) -> ModelError {
    ModelError::error(format!(
        "parameter {name} = {} is out of range: it must be {range}",
        crate::text::Num(value)
    ))
}

/// Every parameter against the table (finite, min/max, enumeration items): run by the layer
/// before the model's own `check_parameters` (which keeps what one row cannot say, such as
/// d_rod < d_bore), at ExitInitializationMode, after a tunable set and on a deserialized
/// state. With `all`, every other variable with a value too (a restored state).
pub fn check_table<V: VariableValues>(
    md: &ModelDescription,
    values: &V,
    all: bool,
) -> Result<(), ModelError> {
    use crate::description::{BaseType, Causality, Value};
    for v in md.variables {
        if !(all || v.causality == Causality::Parameter) {
            continue;
        }
        let vr = v.value_reference;
        let value = match v.base_type {
            BaseType::Real => values.real(vr).map(Value::Real),
            BaseType::Integer | BaseType::Enumeration(_) => values.integer(vr).map(Value::Integer),
            BaseType::Boolean => None,
        };
        if let Some(value) = value
            && let Err(message) = md.check_value(v, value)
        {
            let what = if v.causality == Causality::Parameter {
                "parameter "
            } else {
                ""
            };
            return Err(ModelError::error(format!("{what}{message}")));
        }
    }
    Ok(())
}

/// Shorthand for `check_parameters`: `require(name, value, ok, "> 0")`.
pub fn require(name: &str, value: f64, ok: bool, range: &str) -> Result<(), ModelError> {
    if ok && !value.is_nan() {
        Ok(())
    } else {
        Err(out_of_range(name, value, range))
    }
}

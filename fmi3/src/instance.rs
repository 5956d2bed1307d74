//! One FMU instance behind an `fmi3Instance`, and the generic body of every FMI 3.0 function.
//! The FMI 3.0 Co-Simulation state machine is enforced here, in one place: each function names
//! the states it is allowed in.
//!
//! Every function is `unsafe`: the caller (the `export_fmi3!` entry points) passes pointers from
//! the importer. Each null pointer is checked; each body runs under `catch_unwind`, so a panic
//! becomes fmi3Fatal with a log message instead of unwinding into C. The rules are those of the
//! `fmi2` layer: a refused call names the function, the variable and the value; a refused set
//! changes nothing; fmi3Error and fmi3Fatal move the instance to the error states.

use crate::ffi::*;
use crate::model_exchange::ContinuousModel;
use crate::{Fmi3Model, TIME_VALUE_REFERENCE};
use core::ffi::{CStr, c_char};
use fmi2::description::{BaseType, Causality, LOG_CATEGORIES, Value, Variability, Variable};
use fmi2::model::{ErrorKind, Log, ModelError, VariableValues};
use fmi2::state::{self, StateError, StateReader, StateWriter};
use std::ffi::CString;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

/// The states of the FMI 3.0 Co-Simulation state machine this synchronous layer can be in.
/// The Co-Simulation FMUs declare `hasEventMode="false"`, so Event Mode, Configuration Mode and
/// Clock Update Mode never occur; Clock Activation Mode is that of a Scheduled Execution instance
/// (`scheduled_execution`). `StepDiscarded` is Step Mode after a step returned fmi3Discard with
/// `terminateSimulation = true`: values can be read and the state rolled back, no step is taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Instantiated = 1,
    InitializationMode = 2,
    StepMode = 3,
    StepDiscarded = 4,
    Terminated = 5,
    Error = 6,
    Fatal = 7,
    /// Model Exchange: discrete changes happen here (after initialization and at events).
    EventMode = 8,
    /// Model Exchange: the importer's solver integrates the continuous states.
    ContinuousTimeMode = 9,
    /// Scheduled Execution: the importer activates model partitions (`scheduled_execution`).
    ClockActivationMode = 10,
}

/// The interface an instance was created for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
    ScheduledExecution,
}

impl State {
    pub(crate) const fn bit(self) -> u16 {
        1 << (self as u8)
    }
    fn from_u8(v: u8) -> Option<State> {
        Some(match v {
            1 => State::Instantiated,
            2 => State::InitializationMode,
            3 => State::StepMode,
            4 => State::StepDiscarded,
            5 => State::Terminated,
            6 => State::Error,
            7 => State::Fatal,
            8 => State::EventMode,
            9 => State::ContinuousTimeMode,
            10 => State::ClockActivationMode,
            _ => return None,
        })
    }
}

/// Sets of states in which a function may be called.
pub mod mask {
    use super::State::*;
    pub const INSTANTIATED: u16 = Instantiated.bit();
    pub const INITIALIZATION_MODE: u16 = InitializationMode.bit();
    pub const STEP_MODE: u16 = StepMode.bit();
    /// Everything but Fatal: logging, reset, the FMU-state functions.
    pub const ANY: u16 = Instantiated.bit()
        | InitializationMode.bit()
        | StepMode.bit()
        | StepDiscarded.bit()
        | Terminated.bit()
        | Error.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit()
        | ClockActivationMode.bit();
    pub const TERMINATE: u16 = StepMode.bit()
        | StepDiscarded.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit()
        | ClockActivationMode.bit();
    pub const GET: u16 = InitializationMode.bit()
        | StepMode.bit()
        | StepDiscarded.bit()
        | Terminated.bit()
        | Error.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit()
        | ClockActivationMode.bit();
    pub const SET: u16 = Instantiated.bit()
        | InitializationMode.bit()
        | StepMode.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit()
        | ClockActivationMode.bit();
    pub const EVENT_MODE: u16 = EventMode.bit();
    pub const CONTINUOUS_TIME_MODE: u16 = ContinuousTimeMode.bit();
    pub const SET_TIME: u16 = EventMode.bit() | ContinuousTimeMode.bit();
    /// States, derivatives, event indicators: readable once initialization has begun.
    pub const GET_CONTINUOUS: u16 = InitializationMode.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit()
        | Terminated.bit()
        | Error.bit();
    pub const GET_NOMINALS: u16 = Instantiated.bit() | GET_CONTINUOUS;
}

/// The variable types of the FMI 3.0 get/set functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
}

impl Access {
    /// The access a table variable takes: enumerations go through fmi3Get/SetInt64.
    fn of(t: BaseType) -> Access {
        match t {
            BaseType::Real => Access::Float64,
            BaseType::Integer => Access::Int32,
            BaseType::Enumeration(_) => Access::Int64,
            BaseType::Boolean => Access::Boolean,
        }
    }
}

/// The FMI 3.0 type of a table variable, as messages name it.
fn type_text(t: BaseType) -> &'static str {
    match t {
        BaseType::Real => "Float64",
        BaseType::Integer => "Int32",
        BaseType::Enumeration(_) => "Enumeration (read and written as Int64)",
        BaseType::Boolean => "Boolean",
    }
}

/// A Model Exchange model's check of its configuration (`ContinuousModel::check_model_exchange`).
type CheckFn<M> = fn(&M) -> Result<(), ModelError>;

/// The instance behind an `fmi3Instance`.
pub struct Instance<M: Fmi3Model> {
    name: CString,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    logging_on: bool,
    /// Enabled debug categories, in the order of `LOG_CATEGORIES`.
    categories: [bool; LOG_CATEGORIES.len()],
    pub(crate) state: State,
    pub(crate) model: M,
    start_time: f64,
    /// The independent variable: the start time, then the end of the last successful step.
    pub(crate) time: f64,
    resource_dir: Option<PathBuf>,
    /// Values were set in initialization mode since the model last updated its outputs.
    dirty: bool,
    pub(crate) interface: Interface,
    /// Model Exchange: time, states or inputs changed since the outputs were last updated.
    outputs_stale: bool,
    /// Model Exchange: brings the outputs up to date with time, states and inputs (the
    /// model's `ContinuousModel::update_outputs`; None for Co-Simulation instances).
    update_outputs: Option<fn(&mut M, f64)>,
    check_model_exchange: Option<CheckFn<M>>,
}

/// What fmi3GetFMUState hands out. `token` comes first so that a state of another FMU is
/// recognised before it is used.
#[repr(C)]
struct Snapshot<M: Fmi3Model> {
    token: &'static str,
    state: State,
    start_time: f64,
    time: f64,
    model: M,
}

fn category_name(status: Fmi3Status) -> &'static CStr {
    match status {
        Fmi3Status::Ok => c"logEvents",
        Fmi3Status::Warning => c"logStatusWarning",
        Fmi3Status::Discard => c"logStatusDiscard",
        Fmi3Status::Error => c"logStatusError",
        Fmi3Status::Fatal => c"logStatusFatal",
    }
}

/// Calls the importer's logger, if any. FMI 3.0 messages are plain text (no printf format);
/// interior NULs are dropped.
pub(crate) fn emit(
    log_message: Fmi3LogMessageCallback,
    environment: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    message: &str,
) {
    let Some(logger) = log_message else {
        return;
    };
    let Ok(text) = CString::new(message.replace('\0', "")) else {
        return;
    };
    // SAFETY: the importer gave us this callback with this environment; the strings are
    // NUL-terminated and live for the call.
    unsafe {
        logger(
            environment,
            status,
            category_name(status).as_ptr(),
            text.as_ptr(),
        );
    }
}

/// A `Log` over the importer's logger.
pub(crate) struct Logger {
    log_message: Fmi3LogMessageCallback,
    environment: Fmi3InstanceEnvironment,
    events: bool,
}

impl Log for Logger {
    fn events_enabled(&self) -> bool {
        self.events
    }
    fn event(&mut self, message: &str) {
        if self.events {
            emit(self.log_message, self.environment, Fmi3Status::Ok, message);
        }
    }
    fn warning(&mut self, message: &str) {
        emit(
            self.log_message,
            self.environment,
            Fmi3Status::Warning,
            message,
        );
    }
}

impl<M: Fmi3Model> Instance<M> {
    fn events_enabled(&self) -> bool {
        self.logging_on && (self.categories[0] || self.categories[LOG_CATEGORIES.len() - 1])
    }

    fn log(&self, status: Fmi3Status, message: &str) {
        if status == Fmi3Status::Ok && !self.events_enabled() {
            return;
        }
        emit(self.log_message, self.environment, status, message);
    }

    /// Logs `function: message` and returns `status`.
    pub(crate) fn fail(&self, function: &str, status: Fmi3Status, message: &str) -> Fmi3Status {
        self.log(status, &format!("{function}: {message}"));
        status
    }

    pub(crate) fn split(&mut self) -> (&mut M, Logger) {
        let logger = Logger {
            log_message: self.log_message,
            environment: self.environment,
            events: self.events_enabled(),
        };
        (&mut self.model, logger)
    }

    fn model_error(&self, function: &str, e: &ModelError) -> Fmi3Status {
        let status = match e.kind {
            ErrorKind::Discard => Fmi3Status::Discard,
            ErrorKind::Error => Fmi3Status::Error,
        };
        self.fail(function, status, &e.message)
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }

    /// The table variable behind `vr`, if it is of the type `access` reads and writes.
    fn variable(
        &self,
        function: &str,
        vr: u32,
        access: Access,
    ) -> Result<&'static Variable, Fmi3Status> {
        let Some(index) = M::Values::index_of(vr) else {
            return Err(self.fail(
                function,
                Fmi3Status::Error,
                &format!("unknown value reference {vr}"),
            ));
        };
        let variable = &M::DESCRIPTION.variables[index];
        let actual = Access::of(variable.base_type);
        if actual == access {
            Ok(variable)
        } else {
            Err(self.fail(
                function,
                Fmi3Status::Error,
                &format!(
                    "value reference {vr} ({}) is of type {}, not {access:?}",
                    variable.name,
                    type_text(variable.base_type)
                ),
            ))
        }
    }

    /// Whether the standard lets the importer set `v` in the current state.
    fn settable(&self, v: &Variable) -> bool {
        if v.variability == Variability::Constant || v.is_calculated() {
            return false;
        }
        match self.state {
            State::Instantiated | State::InitializationMode => true,
            State::StepMode | State::EventMode | State::ClockActivationMode => {
                v.causality == Causality::Input
                    || (v.causality == Causality::Parameter
                        && v.variability == Variability::Tunable)
            }
            State::ContinuousTimeMode => {
                v.causality == Causality::Input && v.variability == Variability::Continuous
            }
            _ => false,
        }
    }

    fn refuse_set(&self, function: &str, v: &Variable) -> Fmi3Status {
        let why = if v.variability == Variability::Constant {
            "it is a constant".to_string()
        } else if v.is_calculated() {
            format!("it is calculated by the FMU (causality {:?})", v.causality)
        } else {
            format!(
                "a {:?} {:?} variable cannot be set in state {:?}",
                v.variability, v.causality, self.state
            )
        };
        self.fail(
            function,
            Fmi3Status::Error,
            &format!(
                "cannot set {} (value reference {}): {why}",
                v.name, v.value_reference
            ),
        )
    }

    /// Checks a value against the table (finite, in range, an item of its enumeration) with
    /// the table's own check, so both standards say the same.
    fn check_range(&self, function: &str, v: &Variable, value: Value) -> Result<(), Fmi3Status> {
        // Fast path of the importer's every-step set of a Float64 input.
        if let Value::Real(x) = value
            && x.is_finite()
            && v.in_range(x)
        {
            return Ok(());
        }
        M::DESCRIPTION.check_value(v, value).map_err(|message| {
            let status = match value {
                Value::Real(x) if !x.is_finite() => Fmi3Status::Discard,
                _ => Fmi3Status::Error,
            };
            self.fail(
                function,
                status,
                &format!("{message}: the value is refused"),
            )
        })
    }

    /// In Step Mode a new tunable parameter must pass the model's check, else it is undone.
    fn after_set(
        &mut self,
        function: &str,
        v: &Variable,
        undo: impl FnOnce(&mut M),
    ) -> Result<(), Fmi3Status> {
        if self.state == State::InitializationMode {
            self.dirty = true;
        }
        self.outputs_stale = true;
        if matches!(
            self.state,
            State::StepMode | State::EventMode | State::ClockActivationMode
        ) && v.causality == Causality::Parameter
        {
            if let Err(e) = self.model.check_parameters() {
                undo(&mut self.model);
                return Err(self.model_error(function, &e));
            }
            self.model.parameters_changed();
        }
        Ok(())
    }

    fn refresh(&mut self) {
        if self.state == State::InitializationMode && self.dirty {
            self.model.update_initial_values(self.start_time);
            self.dirty = false;
        }
        if let Some(update) = self.update_outputs
            && self.outputs_stale
            && matches!(self.state, State::EventMode | State::ContinuousTimeMode)
        {
            update(&mut self.model, self.time);
            self.outputs_stale = false;
        }
    }

    /// The instantiation token of the FMU this instance is: a Scheduled Execution instance is
    /// a separate FMU of the same model, so neither accepts the other's FMU states.
    pub(crate) fn token(&self) -> &'static str {
        match (self.interface, M::SCHEDULED_EXECUTION_TOKEN) {
            (Interface::ScheduledExecution, Some(token)) => token,
            _ => M::INSTANTIATION_TOKEN,
        }
    }

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            token: self.token(),
            state: self.state,
            start_time: self.start_time,
            time: self.time,
            model: self.model.clone(),
        }
    }
}

/// Serializes a snapshot in the versioned format of `fmi2::state` (its envelope, with the
/// instantiation token where FMI 2.0 writes the GUID, so that neither standard's instance accepts
/// the other's state), with the FMI 3.0 state machine's state.
fn serialize<M: Fmi3Model>(s: &Snapshot<M>) -> Vec<u8> {
    let mut payload = StateWriter::new();
    payload.u8(s.state as u8);
    payload.f64(s.start_time);
    payload.f64(s.time);
    state::write_model(&s.model, &mut payload);
    state::seal(&M::DESCRIPTION.state_magic, s.token, payload.as_bytes())
}

fn deserialize<M: Fmi3Model>(bytes: &[u8], token: &'static str) -> Result<Snapshot<M>, StateError> {
    let mut p = StateReader::new(state::open(bytes, &M::DESCRIPTION.state_magic, token)?);
    let machine = State::from_u8(p.u8()?).ok_or(StateError::InvalidValue("the FMI state"))?;
    let start_time = p.f64()?;
    let time = p.f64()?;
    let model = state::read_model::<M>(&mut p)?;
    if p.remaining() != 0 {
        return Err(StateError::TrailingBytes(p.remaining()));
    }
    Ok(Snapshot {
        token,
        state: machine,
        start_time,
        time,
        model,
    })
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// The common frame of every instance function: null check, state check, panic guard, and the
/// transition to the error states that fmi3Error and fmi3Fatal prescribe.
///
/// # Safety
/// `c` is null or a pointer returned by `instantiate_co_simulation::<M>` and not yet freed.
pub(crate) unsafe fn with_instance<M: Fmi3Model>(
    c: Fmi3Instance,
    function: &str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<M>) -> Fmi3Status,
) -> Fmi3Status {
    if c.is_null() {
        return Fmi3Status::Error;
    }
    // SAFETY: by the contract above.
    let instance = unsafe { &mut *(c as *mut Instance<M>) };
    if instance.state.bit() & allowed == 0 {
        instance.log(
            Fmi3Status::Error,
            &format!(
                "{function}: illegal call sequence (the instance is in state {:?})",
                instance.state
            ),
        );
        if instance.state != State::Fatal {
            instance.state = State::Error;
        }
        return Fmi3Status::Error;
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(status) => {
            match status {
                Fmi3Status::Error => instance.state = State::Error,
                Fmi3Status::Fatal => instance.state = State::Fatal,
                _ => {}
            }
            status
        }
        Err(payload) => {
            instance.state = State::Fatal;
            let text = panic_text(payload.as_ref());
            instance.log(
                Fmi3Status::Fatal,
                &format!("{function}: internal error, the instance is unusable: {text}"),
            );
            Fmi3Status::Fatal
        }
    }
}

/// # Safety
/// `s` is null or a NUL-terminated string.
pub(crate) unsafe fn text(s: *const c_char) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: by the contract above.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
}

/// # Safety
/// Valid for `n` elements if `n > 0` and `p` is not null.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 || p.is_null() {
        &[]
    } else {
        // SAFETY: by the contract above.
        unsafe { core::slice::from_raw_parts(p, n) }
    }
}

/// # Safety
/// As `slice`, for writing.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if n == 0 || p.is_null() {
        &mut []
    } else {
        // SAFETY: by the contract above.
        unsafe { core::slice::from_raw_parts_mut(p, n) }
    }
}

// ---------------------------------------------------------------------------------------------
// Functions without an instance
// ---------------------------------------------------------------------------------------------

pub fn get_version() -> *const c_char {
    VERSION.as_ptr()
}

/// fmi3InstantiateCoSimulation.
///
/// # Safety
/// Pointers as the FMI 3.0 standard specifies them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Fmi3Model>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3BooleanIn,
    logging_on: Fmi3BooleanIn,
    event_mode_used: Fmi3BooleanIn,
    early_return_allowed: Fmi3BooleanIn,
    _required_intermediate_variables: *const Fmi3ValueReference,
    n_required_intermediate_variables: usize,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    _intermediate_update: Fmi3IntermediateUpdateCallback,
) -> Fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    let result = catch_unwind(AssertUnwindSafe(|| {
        let say = |message: &str| emit(log_message, environment, Fmi3Status::Error, message);
        // SAFETY: strings from the importer are NUL-terminated or null.
        let Some(name) = unsafe { text(instance_name) }.filter(|n| !n.is_empty()) else {
            say(&format!("{F}: instanceName is missing or empty"));
            return core::ptr::null_mut();
        };
        // SAFETY: as above.
        let token = unsafe { text(instantiation_token) }.unwrap_or_default();
        if let Some(message) = crate::scheduled_execution::token_of_other_interface::<M>(F, &token)
        {
            say(&message);
            return core::ptr::null_mut();
        }
        if token != M::INSTANTIATION_TOKEN {
            say(&format!(
                "{F}: instantiationToken {token} does not match this FMU's token {} ({}): the modelDescription.xml and the binary disagree",
                M::INSTANTIATION_TOKEN,
                M::DESCRIPTION.model_identifier
            ));
            return core::ptr::null_mut();
        }
        if event_mode_used != 0 {
            say(&format!(
                "{F}: eventModeUsed = true is not supported: {} declares hasEventMode=\"false\"",
                M::DESCRIPTION.model_identifier
            ));
            return core::ptr::null_mut();
        }
        if n_required_intermediate_variables > 0 {
            say(&format!(
                "{F}: {n_required_intermediate_variables} required intermediate variables: this FMU declares providesIntermediateUpdate=\"false\""
            ));
            return core::ptr::null_mut();
        }
        // earlyReturnAllowed is harmless: this FMU never returns early.
        let _ = early_return_allowed;
        // SAFETY: as above.
        let resource_dir = unsafe { text(resource_path) };
        new_instance::<M>(
            F,
            &name,
            resource_dir,
            logging_on,
            environment,
            log_message,
            Interface::CoSimulation,
            None,
            None,
        )
    }));
    result.unwrap_or(core::ptr::null_mut())
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn new_instance<M: Fmi3Model>(
    function: &str,
    name: &str,
    resource_dir: Option<String>,
    logging_on: Fmi3BooleanIn,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    interface: Interface,
    update_outputs: Option<fn(&mut M, f64)>,
    check_model_exchange: Option<CheckFn<M>>,
) -> Fmi3Instance {
    let instance = Instance::<M> {
        name: CString::new(name.replace('\0', "")).unwrap_or_default(),
        environment,
        log_message,
        logging_on: logging_on != 0,
        categories: [true; LOG_CATEGORIES.len()],
        state: State::Instantiated,
        model: M::new(),
        start_time: 0.0,
        time: 0.0,
        resource_dir: resource_dir.filter(|p| !p.is_empty()).map(PathBuf::from),
        dirty: true,
        interface,
        outputs_stale: true,
        update_outputs,
        check_model_exchange,
    };
    instance.log(
        Fmi3Status::Ok,
        &format!(
            "{function}: instantiated {}",
            instance.name.to_string_lossy()
        ),
    );
    Box::into_raw(Box::new(instance)) as Fmi3Instance
}

/// fmi3InstantiateModelExchange.
///
/// # Safety
/// Pointers as the FMI 3.0 standard specifies them.
pub unsafe fn instantiate_model_exchange<M: ContinuousModel + Fmi3Model>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3BooleanIn,
    logging_on: Fmi3BooleanIn,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    const F: &str = "fmi3InstantiateModelExchange";
    let result = catch_unwind(AssertUnwindSafe(|| {
        let say = |message: &str| emit(log_message, environment, Fmi3Status::Error, message);
        // SAFETY: strings from the importer are NUL-terminated or null.
        let Some(name) = unsafe { text(instance_name) }.filter(|n| !n.is_empty()) else {
            say(&format!("{F}: instanceName is missing or empty"));
            return core::ptr::null_mut();
        };
        // SAFETY: as above.
        let token = unsafe { text(instantiation_token) }.unwrap_or_default();
        if token != M::INSTANTIATION_TOKEN {
            say(&format!(
                "{F}: instantiationToken {token} does not match this FMU's token {} ({}): the modelDescription.xml and the binary disagree",
                M::INSTANTIATION_TOKEN,
                M::DESCRIPTION.model_identifier
            ));
            return core::ptr::null_mut();
        }
        // SAFETY: as above.
        let resource_dir = unsafe { text(resource_path) };
        new_instance::<M>(
            F,
            &name,
            resource_dir,
            logging_on,
            environment,
            log_message,
            Interface::ModelExchange,
            Some(M::update_outputs),
            Some(M::check_model_exchange),
        )
    }));
    result.unwrap_or(core::ptr::null_mut())
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution of a Co-Simulation-only
/// FMU: no instance, and a message that says why.
pub fn instantiate_refused<M: Fmi3Model>(
    function: &str,
    interface: &str,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        emit(
            log_message,
            environment,
            Fmi3Status::Error,
            &format!(
                "{function}: {} does not provide {interface} in FMI 3.0: instantiate it with fmi3InstantiateCoSimulation",
                M::DESCRIPTION.model_identifier
            ),
        )
    }));
    core::ptr::null_mut()
}

/// fmi3FreeInstance. Allowed in every state, Fatal included, so that memory is always released.
///
/// # Safety
/// `c` is null or from `instantiate_co_simulation::<M>`, not yet freed.
pub unsafe fn free_instance<M: Fmi3Model>(c: Fmi3Instance) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: by the contract above; ownership returns to Rust and is dropped.
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    }));
}

/// # Safety
/// Pointers as the standard specifies them.
pub unsafe fn set_debug_logging<M: Fmi3Model>(
    c: Fmi3Instance,
    logging_on: Fmi3BooleanIn,
    n_categories: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    const F: &str = "fmi3SetDebugLogging";
    unsafe {
        with_instance::<M>(c, F, mask::ANY, |inst| {
            if n_categories > 0 && categories.is_null() {
                return inst.fail(F, Fmi3Status::Error, "categories[] is NULL");
            }
            inst.logging_on = logging_on != 0;
            let names = slice(categories, n_categories);
            if names.is_empty() {
                inst.categories = [inst.logging_on; LOG_CATEGORIES.len()];
                return Fmi3Status::Ok;
            }
            let mut status = Fmi3Status::Ok;
            for &p in names {
                let name = text(p).unwrap_or_default();
                match LOG_CATEGORIES.iter().position(|(n, _)| *n == name) {
                    Some(i) => inst.categories[i] = inst.logging_on,
                    None => {
                        status = inst.fail(
                            F,
                            Fmi3Status::Warning,
                            &format!("unknown log category {name:?} is ignored"),
                        )
                    }
                }
            }
            status
        })
    }
}

/// fmi3EnterInitializationMode: the experiment's start time is set here in FMI 3.0.
///
/// # Safety
/// `c` as for `with_instance`.
pub unsafe fn enter_initialization_mode<M: Fmi3Model>(
    c: Fmi3Instance,
    _tolerance_defined: Fmi3BooleanIn,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: Fmi3BooleanIn,
    _stop_time: f64,
) -> Fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    unsafe {
        with_instance::<M>(c, F, mask::INSTANTIATED, |inst| {
            if !start_time.is_finite() {
                return inst.fail(
                    F,
                    Fmi3Status::Error,
                    &format!("startTime = {start_time} is not a finite number"),
                );
            }
            inst.start_time = start_time;
            inst.time = start_time;
            inst.state = State::InitializationMode;
            inst.dirty = true;
            Fmi3Status::Ok
        })
    }
}

/// fmi3ExitInitializationMode: straight to Step Mode (no event mode).
///
/// # Safety
/// `c` as for `with_instance`.
pub unsafe fn exit_initialization_mode<M: Fmi3Model>(c: Fmi3Instance) -> Fmi3Status {
    const F: &str = "fmi3ExitInitializationMode";
    unsafe {
        with_instance::<M>(c, F, mask::INITIALIZATION_MODE, |inst| {
            if let Err(e) = inst.model.check_parameters() {
                return inst.model_error(F, &e);
            }
            inst.refresh();
            let start_time = inst.start_time;
            let (model, mut log) = inst.split();
            if let Err(e) = model.exit_initialization(start_time, &mut log) {
                return inst.model_error(F, &e);
            }
            inst.time = start_time;
            inst.state = match inst.interface {
                Interface::CoSimulation => State::StepMode,
                Interface::ScheduledExecution => State::ClockActivationMode,
                Interface::ModelExchange => {
                    if let Some(check) = inst.check_model_exchange
                        && let Err(e) = check(&inst.model)
                    {
                        return inst.model_error(F, &e);
                    }
                    inst.outputs_stale = true;
                    State::EventMode
                }
            };
            Fmi3Status::Ok
        })
    }
}

/// # Safety
/// `c` as for `with_instance`.
pub unsafe fn terminate<M: Fmi3Model>(c: Fmi3Instance) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, "fmi3Terminate", mask::TERMINATE, |inst| {
            inst.state = State::Terminated;
            Fmi3Status::Ok
        })
    }
}

/// fmi3Reset: back to the state right after instantiation, every variable at its start value.
///
/// # Safety
/// `c` as for `with_instance`.
pub unsafe fn reset<M: Fmi3Model>(c: Fmi3Instance) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, "fmi3Reset", mask::ANY, |inst| {
            inst.model = M::new();
            inst.state = State::Instantiated;
            inst.start_time = 0.0;
            inst.time = 0.0;
            inst.dirty = true;
            inst.outputs_stale = true;
            Fmi3Status::Ok
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Getting and setting values
// ---------------------------------------------------------------------------------------------

/// The checks every get and set starts with: non-null arrays, and one value per value
/// reference (every variable of these FMUs is a scalar).
fn check_arrays<M: Fmi3Model>(
    inst: &Instance<M>,
    function: &str,
    vr_null: bool,
    value_null: bool,
    nvr: usize,
    n_values: usize,
) -> Result<(), Fmi3Status> {
    if nvr > 0 && (vr_null || value_null) {
        return Err(inst.fail(
            function,
            Fmi3Status::Error,
            "valueReferences[] or values[] is NULL",
        ));
    }
    if n_values != nvr {
        return Err(inst.fail(
            function,
            Fmi3Status::Error,
            &format!("nValues = {n_values} but nValueReferences = {nvr}: every variable of this FMU is a scalar"),
        ));
    }
    Ok(())
}

/// The body shared by fmi3GetFloat64/Int32/Int64/Boolean.
///
/// # Safety
/// `vr` and `value` valid for `nvr` elements (or `nvr == 0`).
#[allow(clippy::too_many_arguments)]
unsafe fn get_values<M: Fmi3Model, T: Copy>(
    c: Fmi3Instance,
    function: &'static str,
    access: Access,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut T,
    n_values: usize,
    read: impl Fn(&Instance<M>, u32) -> Option<T>,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, function, mask::GET, |inst| {
            if let Err(status) =
                check_arrays(inst, function, vr.is_null(), value.is_null(), nvr, n_values)
            {
                return status;
            }
            inst.refresh();
            let refs = slice(vr, nvr);
            let out = slice_mut(value, nvr);
            for (r, slot) in refs.iter().zip(out.iter_mut()) {
                if !(access == Access::Float64 && *r == TIME_VALUE_REFERENCE)
                    && let Err(status) = inst.variable(function, *r, access)
                {
                    return status;
                }
                match read(inst, *r) {
                    Some(x) => *slot = x,
                    None => {
                        return inst.fail(
                            function,
                            Fmi3Status::Error,
                            &format!("value reference {r} has no {access:?} value"),
                        );
                    }
                }
            }
            Fmi3Status::Ok
        })
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_float64<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut f64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get_values::<M, f64>(
            c,
            "fmi3GetFloat64",
            Access::Float64,
            vr,
            nvr,
            value,
            n_values,
            |inst, r| {
                if r == TIME_VALUE_REFERENCE {
                    Some(inst.time)
                } else {
                    inst.model.values().real(r)
                }
            },
        )
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_int32<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut i32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get_values::<M, i32>(
            c,
            "fmi3GetInt32",
            Access::Int32,
            vr,
            nvr,
            value,
            n_values,
            |inst, r| inst.model.values().integer(r),
        )
    }
}

/// Enumerations are read with fmi3GetInt64.
///
/// # Safety
/// As the standard specifies.
pub unsafe fn get_int64<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut i64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get_values::<M, i64>(
            c,
            "fmi3GetInt64",
            Access::Int64,
            vr,
            nvr,
            value,
            n_values,
            |inst, r| inst.model.values().integer(r).map(i64::from),
        )
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_boolean<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get_values::<M, Fmi3Boolean>(
            c,
            "fmi3GetBoolean",
            Access::Boolean,
            vr,
            nvr,
            value,
            n_values,
            |inst, r| inst.model.values().boolean(r),
        )
    }
}

/// The get and set functions of the types these FMUs have no variables of (Float32, the other
/// integer widths, String, Binary, Clock): an empty call succeeds, any value reference is
/// refused with its real type named.
///
/// # Safety
/// `vr` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn no_variables_of_type<M: Fmi3Model>(
    c: Fmi3Instance,
    function: &'static str,
    access: Access,
    setter: bool,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    let allowed = if setter { mask::SET } else { mask::GET };
    unsafe {
        with_instance::<M>(c, function, allowed, |inst| {
            if nvr > 0 && vr.is_null() {
                return inst.fail(function, Fmi3Status::Error, "valueReferences[] is NULL");
            }
            match slice(vr, nvr).first() {
                None => Fmi3Status::Ok,
                Some(&r) if r == TIME_VALUE_REFERENCE => inst.fail(
                    function,
                    Fmi3Status::Error,
                    &format!("value reference {r} (time) is of type Float64, not {access:?}"),
                ),
                Some(&r) => match inst.variable(function, r, access) {
                    Err(status) => status,
                    Ok(_) => Fmi3Status::Error,
                },
            }
        })
    }
}

/// The body shared by fmi3SetFloat64/Int32/Int64/Boolean: every value is checked (settable in
/// this state, finite, in range) before any is written, so a refused call changes nothing.
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<M: Fmi3Model, T: Copy + core::fmt::Display>(
    c: Fmi3Instance,
    function: &'static str,
    access: Access,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const T,
    n_values: usize,
    as_value: impl Fn(T) -> Option<Value>,
    write: impl Fn(&mut M::Values, u32, Value) -> Option<Value>,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, function, mask::SET, |inst| {
            if let Err(status) =
                check_arrays(inst, function, vr.is_null(), value.is_null(), nvr, n_values)
            {
                return status;
            }
            let refs = slice(vr, nvr);
            let values = slice(value, nvr);
            for (r, x) in refs.iter().zip(values) {
                if *r == TIME_VALUE_REFERENCE {
                    return inst.fail(
                        function,
                        Fmi3Status::Error,
                        &format!(
                            "cannot set time (value reference {r}): it is the independent variable"
                        ),
                    );
                }
                let v = match inst.variable(function, *r, access) {
                    Ok(v) => v,
                    Err(status) => return status,
                };
                if !inst.settable(v) {
                    return inst.refuse_set(function, v);
                }
                let Some(value) = as_value(*x) else {
                    return inst.fail(
                        function,
                        Fmi3Status::Error,
                        &format!("{} = {x} is out of the range of a 32-bit integer", v.name),
                    );
                };
                if let Err(status) = inst.check_range(function, v, value) {
                    return status;
                }
            }
            for (r, x) in refs.iter().zip(values) {
                let (Some(index), Some(value)) = (M::Values::index_of(*r), as_value(*x)) else {
                    continue;
                };
                let v = &M::DESCRIPTION.variables[index];
                let Some(old) = write(inst.model.values_mut(), *r, value) else {
                    return inst.fail(
                        function,
                        Fmi3Status::Error,
                        &format!("value reference {r} has no {access:?} slot"),
                    );
                };
                let r = *r;
                if let Err(status) = inst.after_set(function, v, |m| {
                    write(m.values_mut(), r, old);
                }) {
                    return status;
                }
            }
            Fmi3Status::Ok
        })
    }
}

fn write_real<V: VariableValues>(vals: &mut V, r: u32, x: Value) -> Option<Value> {
    let slot = vals.real_mut(r)?;
    let old = *slot;
    if let Value::Real(x) = x {
        *slot = x;
    }
    Some(Value::Real(old))
}

fn write_integer<V: VariableValues>(vals: &mut V, r: u32, x: Value) -> Option<Value> {
    let slot = vals.integer_mut(r)?;
    let old = *slot;
    if let Value::Integer(x) = x {
        *slot = x;
    }
    Some(Value::Integer(old))
}

fn write_boolean<V: VariableValues>(vals: &mut V, r: u32, x: Value) -> Option<Value> {
    let slot = vals.boolean_mut(r)?;
    let old = *slot;
    if let Value::Boolean(x) = x {
        *slot = x;
    }
    Some(Value::Boolean(old))
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_float64<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const f64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        set_values::<M, f64>(
            c,
            "fmi3SetFloat64",
            Access::Float64,
            vr,
            nvr,
            value,
            n_values,
            |x| Some(Value::Real(x)),
            write_real,
        )
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_int32<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const i32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        set_values::<M, i32>(
            c,
            "fmi3SetInt32",
            Access::Int32,
            vr,
            nvr,
            value,
            n_values,
            |x| Some(Value::Integer(x)),
            write_integer,
        )
    }
}

/// Enumerations are set with fmi3SetInt64; values beyond 32 bits are refused by name.
///
/// # Safety
/// As the standard specifies.
pub unsafe fn set_int64<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const i64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        set_values::<M, i64>(
            c,
            "fmi3SetInt64",
            Access::Int64,
            vr,
            nvr,
            value,
            n_values,
            |x| i32::try_from(x).ok().map(Value::Integer),
            write_integer,
        )
    }
}

/// # Safety
/// As the standard specifies; booleans are read as bytes (non-zero is true).
pub unsafe fn set_boolean<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const Fmi3BooleanIn,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        set_values::<M, Fmi3BooleanIn>(
            c,
            "fmi3SetBoolean",
            Access::Boolean,
            vr,
            nvr,
            value,
            n_values,
            |b| Some(Value::Boolean(b != 0)),
            write_boolean,
        )
    }
}

// ---------------------------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------------------------

/// # Safety
/// `state` is null or a pointer from `get_fmu_state::<M>`/`deserialize_fmu_state::<M>`.
unsafe fn snapshot_ref<'a, M: Fmi3Model>(
    state: Fmi3FmuState,
    token: &str,
) -> Option<&'a mut Snapshot<M>> {
    if state.is_null() {
        return None;
    }
    // SAFETY: by the contract above; the token is read first to refuse another FMU's state.
    let snapshot = unsafe { &mut *(state as *mut Snapshot<M>) };
    (snapshot.token == token).then_some(snapshot)
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_fmu_state<M: Fmi3Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, "fmi3GetFMUState", mask::ANY, |inst| {
            if state.is_null() {
                return inst.fail("fmi3GetFMUState", Fmi3Status::Error, "FMUState is NULL");
            }
            let snapshot = inst.snapshot();
            match snapshot_ref::<M>(*state, inst.token()) {
                Some(existing) => *existing = snapshot,
                None => *state = Box::into_raw(Box::new(snapshot)) as Fmi3FmuState,
            }
            Fmi3Status::Ok
        })
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_fmu_state<M: Fmi3Model>(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, "fmi3SetFMUState", mask::ANY, |inst| {
            let Some(s) = snapshot_ref::<M>(state, inst.token()) else {
                return inst.fail(
                    "fmi3SetFMUState",
                    Fmi3Status::Error,
                    "FMUState is NULL or not a state of this FMU",
                );
            };
            inst.state = s.state;
            inst.start_time = s.start_time;
            inst.time = s.time;
            inst.model = s.model.clone();
            inst.dirty = true;
            inst.outputs_stale = true;
            Fmi3Status::Ok
        })
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn free_fmu_state<M: Fmi3Model>(
    c: Fmi3Instance,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, "fmi3FreeFMUState", mask::ANY, |inst| {
            if state.is_null() || (*state).is_null() {
                return Fmi3Status::Ok;
            }
            if snapshot_ref::<M>(*state, inst.token()).is_none() {
                return inst.fail(
                    "fmi3FreeFMUState",
                    Fmi3Status::Error,
                    "FMUState is not a state of this FMU",
                );
            }
            drop(Box::from_raw(*state as *mut Snapshot<M>));
            *state = core::ptr::null_mut();
            Fmi3Status::Ok
        })
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn serialized_fmu_state_size<M: Fmi3Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3Status {
    const F: &str = "fmi3SerializedFMUStateSize";
    unsafe {
        with_instance::<M>(c, F, mask::ANY, |inst| {
            let Some(s) = snapshot_ref::<M>(state, inst.token()) else {
                return inst.fail(
                    F,
                    Fmi3Status::Error,
                    "FMUState is NULL or not a state of this FMU",
                );
            };
            if size.is_null() {
                return inst.fail(F, Fmi3Status::Error, "size is NULL");
            }
            *size = serialize(s).len();
            Fmi3Status::Ok
        })
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn serialize_fmu_state<M: Fmi3Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    buffer: *mut Fmi3Byte,
    size: usize,
) -> Fmi3Status {
    const F: &str = "fmi3SerializeFMUState";
    unsafe {
        with_instance::<M>(c, F, mask::ANY, |inst| {
            let Some(s) = snapshot_ref::<M>(state, inst.token()) else {
                return inst.fail(
                    F,
                    Fmi3Status::Error,
                    "FMUState is NULL or not a state of this FMU",
                );
            };
            let bytes = serialize(s);
            if buffer.is_null() || size < bytes.len() {
                return inst.fail(
                    F,
                    Fmi3Status::Error,
                    &format!(
                        "the buffer holds {size} bytes, the state needs {}",
                        bytes.len()
                    ),
                );
            }
            core::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer, bytes.len());
            Fmi3Status::Ok
        })
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn deserialize_fmu_state<M: Fmi3Model>(
    c: Fmi3Instance,
    buffer: *const Fmi3Byte,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    const F: &str = "fmi3DeserializeFMUState";
    unsafe {
        with_instance::<M>(c, F, mask::ANY, |inst| {
            if state.is_null() || (buffer.is_null() && size > 0) {
                return inst.fail(F, Fmi3Status::Error, "serializedState or FMUState is NULL");
            }
            match deserialize::<M>(slice(buffer, size), inst.token()) {
                Err(e) => inst.fail(
                    F,
                    Fmi3Status::Error,
                    &format!("the serialized state is refused: {e}"),
                ),
                Ok(snapshot) => {
                    match snapshot_ref::<M>(*state, inst.token()) {
                        Some(existing) => *existing = snapshot,
                        None => *state = Box::into_raw(Box::new(snapshot)) as Fmi3FmuState,
                    }
                    Fmi3Status::Ok
                }
            }
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Stepping
// ---------------------------------------------------------------------------------------------

/// fmi3DoStep. Allocation-free on the success path. A discarded step leaves the instance in
/// `StepDiscarded` and asks the importer to stop (`terminateSimulation`), as a failed step of
/// the FMI 2.0 layer does; fmi3SetFMUState or fmi3Reset take it back.
///
/// # Safety
/// `c` as for `with_instance`; the out pointers null or valid.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Fmi3Model>(
    c: Fmi3Instance,
    t: f64,
    h: f64,
    _no_set_prior: Fmi3BooleanIn,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    const F: &str = "fmi3DoStep";
    // The flags are defined even when the call is refused: no events, no early return.
    for flag in [event_handling_needed, terminate_simulation, early_return] {
        if !flag.is_null() {
            // SAFETY: non-null out pointers from the importer are valid for writing.
            unsafe { *flag = false };
        }
    }
    unsafe {
        with_instance::<M>(c, F, mask::STEP_MODE, |inst| {
            if event_handling_needed.is_null()
                || terminate_simulation.is_null()
                || early_return.is_null()
                || last_successful_time.is_null()
            {
                return inst.fail(
                    F,
                    Fmi3Status::Error,
                    "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime is NULL",
                );
            }
            *event_handling_needed = false;
            *early_return = false;
            *terminate_simulation = false;
            *last_successful_time = inst.time;
            if !(t.is_finite() && h.is_finite() && h > 0.0) {
                return inst.fail(
                    F,
                    Fmi3Status::Error,
                    &format!("currentCommunicationPoint = {t} and communicationStepSize = {h}: both must be finite and the step > 0"),
                );
            }
            let (model, mut log) = inst.split();
            match model.do_step(t, h, &mut log) {
                Ok(()) => {
                    inst.time = t + h;
                    *last_successful_time = inst.time;
                    Fmi3Status::Ok
                }
                Err(e) => {
                    let status = inst.model_error(F, &e);
                    if status == Fmi3Status::Discard {
                        inst.state = State::StepDiscarded;
                        *terminate_simulation = true;
                    }
                    status
                }
            }
        })
    }
}

/// Every function of a capability these FMUs declare absent: fmi3Error and a message naming
/// the attribute of modelDescription.xml that says so.
///
/// # Safety
/// `c` as for `with_instance`.
pub unsafe fn unsupported<M: Fmi3Model>(c: Fmi3Instance, function: &str, why: &str) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, function, mask::ANY, |inst| {
            inst.fail(
                function,
                Fmi3Status::Error,
                &format!("not supported: {why}"),
            )
        })
    }
}

/// For tests of the layer: the raw instance behind a handle.
///
/// # Safety
/// `c` from `instantiate_co_simulation::<M>`, not freed.
pub unsafe fn instance_ref<'a, M: Fmi3Model>(c: Fmi3Instance) -> Option<&'a Instance<M>> {
    if c.is_null() {
        None
    } else {
        // SAFETY: by the contract above.
        Some(unsafe { &*(c as *const Instance<M>) })
    }
}

// ---------------------------------------------------------------------------------------------
// Model Exchange
// ---------------------------------------------------------------------------------------------

/// The number of states or event indicators an array must hold, checked.
fn check_length<M: Fmi3Model>(
    inst: &Instance<M>,
    function: &str,
    null: bool,
    n: usize,
    expected: usize,
    what: &str,
) -> Result<(), Fmi3Status> {
    if n != expected {
        return Err(inst.fail(
            function,
            Fmi3Status::Error,
            &format!("{n} {what} asked for, this FMU has {expected}"),
        ));
    }
    if null && n > 0 {
        return Err(inst.fail(function, Fmi3Status::Error, "the array is NULL"));
    }
    Ok(())
}

/// fmi3EnterEventMode: from Continuous-Time Mode.
///
/// # Safety
/// `c` as for `with_instance`.
pub unsafe fn enter_event_mode<M: ContinuousModel + Fmi3Model>(c: Fmi3Instance) -> Fmi3Status {
    unsafe {
        with_instance::<M>(
            c,
            "fmi3EnterEventMode",
            mask::CONTINUOUS_TIME_MODE,
            |inst| {
                inst.state = State::EventMode;
                Fmi3Status::Ok
            },
        )
    }
}

/// fmi3UpdateDiscreteStates: the model's event action; no further event iteration, no time
/// events.
///
/// # Safety
/// `c` as for `with_instance`; out pointers null or valid.
pub unsafe fn update_discrete_states<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_changed: *mut Fmi3Boolean,
    values_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut f64,
) -> Fmi3Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    unsafe {
        with_instance::<M>(c, F, mask::EVENT_MODE, |inst| {
            let flags = [
                discrete_states_need_update,
                terminate_simulation,
                nominals_changed,
                values_changed,
                next_event_time_defined,
            ];
            if flags.iter().any(|p| p.is_null()) || next_event_time.is_null() {
                return inst.fail(F, Fmi3Status::Error, "an out argument is NULL");
            }
            let changed = inst.model.update_at_event(inst.time);
            inst.outputs_stale = true;
            *discrete_states_need_update = false;
            *terminate_simulation = false;
            *nominals_changed = false;
            *values_changed = changed;
            *next_event_time_defined = false;
            *next_event_time = 0.0;
            Fmi3Status::Ok
        })
    }
}

/// # Safety
/// `c` as for `with_instance`.
pub unsafe fn enter_continuous_time_mode<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, "fmi3EnterContinuousTimeMode", mask::EVENT_MODE, |inst| {
            inst.state = State::ContinuousTimeMode;
            Fmi3Status::Ok
        })
    }
}

/// fmi3CompletedIntegratorStep: nothing to do (needsCompletedIntegratorStep="false").
///
/// # Safety
/// `c` as for `with_instance`; out pointers null or valid.
pub unsafe fn completed_integrator_step<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    _no_set_prior: Fmi3BooleanIn,
    enter_event_mode: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3Status {
    const F: &str = "fmi3CompletedIntegratorStep";
    unsafe {
        with_instance::<M>(c, F, mask::CONTINUOUS_TIME_MODE, |inst| {
            if enter_event_mode.is_null() || terminate_simulation.is_null() {
                return inst.fail(
                    F,
                    Fmi3Status::Error,
                    "enterEventMode or terminateSimulation is NULL",
                );
            }
            *enter_event_mode = false;
            *terminate_simulation = false;
            Fmi3Status::Ok
        })
    }
}

/// # Safety
/// `c` as for `with_instance`.
pub unsafe fn set_time<M: ContinuousModel + Fmi3Model>(c: Fmi3Instance, time: f64) -> Fmi3Status {
    const F: &str = "fmi3SetTime";
    unsafe {
        with_instance::<M>(c, F, mask::SET_TIME, |inst| {
            if !time.is_finite() {
                return inst.fail(
                    F,
                    Fmi3Status::Error,
                    &format!("time = {time} is not a finite number"),
                );
            }
            inst.time = time;
            inst.outputs_stale = true;
            Fmi3Status::Ok
        })
    }
}

/// Non-finite states are refused (fmi3Discard: the solver may retry with a smaller step), and
/// the states are left as they were.
///
/// # Safety
/// `x` valid for `n` elements.
pub unsafe fn set_continuous_states<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    x: *const f64,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3SetContinuousStates";
    unsafe {
        with_instance::<M>(c, F, mask::CONTINUOUS_TIME_MODE, |inst| {
            let states = M::MODEL_EXCHANGE.states;
            if let Err(status) = check_length(inst, F, x.is_null(), n, states.len(), "states") {
                return status;
            }
            let values = slice(x, n);
            if let Some((s, v)) = states.iter().zip(values).find(|(_, v)| !v.is_finite()) {
                return inst.fail(
                    F,
                    Fmi3Status::Discard,
                    &format!(
                        "{} = {v} is not a finite number: the states are refused",
                        s.state
                    ),
                );
            }
            inst.model.set_continuous_states(values);
            inst.outputs_stale = true;
            Fmi3Status::Ok
        })
    }
}

/// The body of the functions that fill an array from the model: derivatives, event indicators,
/// states. A non-finite result is fmi3Error with the element named, never a silent NaN.
#[allow(clippy::too_many_arguments)]
unsafe fn fill<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    function: &'static str,
    out: *mut f64,
    n: usize,
    names: &dyn Fn(usize) -> String,
    expected: usize,
    what: &str,
    compute: impl Fn(&Instance<M>, &mut [f64]),
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, function, mask::GET_CONTINUOUS, |inst| {
            if let Err(status) = check_length(inst, function, out.is_null(), n, expected, what) {
                return status;
            }
            inst.refresh();
            let values = slice_mut(out, n);
            compute(inst, values);
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return inst.fail(
                    function,
                    Fmi3Status::Error,
                    &format!(
                        "{} = {} at t = {}: the model is not finite there",
                        names(i),
                        values[i],
                        inst.time
                    ),
                );
            }
            Fmi3Status::Ok
        })
    }
}

fn state_name<M: ContinuousModel + Fmi3Model>(i: usize) -> String {
    M::MODEL_EXCHANGE
        .states
        .get(i)
        .map_or(String::new(), |s| s.state.to_string())
}

fn derivative_name<M: ContinuousModel + Fmi3Model>(i: usize) -> String {
    format!("der({})", state_name::<M>(i))
}

fn indicator_name<M: ContinuousModel + Fmi3Model>(i: usize) -> String {
    M::MODEL_EXCHANGE
        .event_indicators
        .get(i)
        .map_or(String::new(), |z| z.name.to_string())
}

/// # Safety
/// `dx` valid for `n` elements.
pub unsafe fn get_continuous_state_derivatives<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    dx: *mut f64,
    n: usize,
) -> Fmi3Status {
    unsafe {
        fill::<M>(
            c,
            "fmi3GetContinuousStateDerivatives",
            dx,
            n,
            &derivative_name::<M>,
            M::MODEL_EXCHANGE.states.len(),
            "derivatives",
            |inst, out| inst.model.derivatives(inst.time, out),
        )
    }
}

/// # Safety
/// `z` valid for `n` elements.
pub unsafe fn get_event_indicators<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    z: *mut f64,
    n: usize,
) -> Fmi3Status {
    unsafe {
        fill::<M>(
            c,
            "fmi3GetEventIndicators",
            z,
            n,
            &indicator_name::<M>,
            M::MODEL_EXCHANGE.event_indicators.len(),
            "event indicators",
            |inst, out| inst.model.event_indicators(inst.time, out),
        )
    }
}

/// # Safety
/// `x` valid for `n` elements.
pub unsafe fn get_continuous_states<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    x: *mut f64,
    n: usize,
) -> Fmi3Status {
    unsafe {
        fill::<M>(
            c,
            "fmi3GetContinuousStates",
            x,
            n,
            &state_name::<M>,
            M::MODEL_EXCHANGE.states.len(),
            "states",
            |inst, out| inst.model.continuous_states(out),
        )
    }
}

/// # Safety
/// `nominals` valid for `n` elements.
pub unsafe fn get_nominals_of_continuous_states<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    nominals: *mut f64,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3GetNominalsOfContinuousStates";
    unsafe {
        with_instance::<M>(c, F, mask::GET_NOMINALS, |inst| {
            let states = M::MODEL_EXCHANGE.states;
            if let Err(status) =
                check_length(inst, F, nominals.is_null(), n, states.len(), "nominals")
            {
                return status;
            }
            for (slot, s) in slice_mut(nominals, n).iter_mut().zip(states) {
                *slot = s.nominal;
            }
            Fmi3Status::Ok
        })
    }
}

/// fmi3GetNumberOfContinuousStates / fmi3GetNumberOfEventIndicators.
///
/// # Safety
/// `n` null or valid.
pub unsafe fn get_number_of<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    function: &'static str,
    n: *mut usize,
    count: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, function, mask::ANY, |inst| {
            if n.is_null() {
                return inst.fail(function, Fmi3Status::Error, "the out argument is NULL");
            }
            *n = count;
            Fmi3Status::Ok
        })
    }
}

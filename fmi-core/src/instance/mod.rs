//! One FMU instance, generic over the standard ([`Standard`]) and the model ([`Model`]), and the
//! body of every function both standards have. A standard's layer keeps only its C signatures,
//! its table of the states each function is allowed in (a mask of [`State::bit`]s) and the
//! functions it alone has; it calls [`run`] with them, and the bodies here.
//!
//! The seams:
//! - the frame ([`run`]): a null instance is an error, a call outside the allowed states is an
//!   error that moves the instance to the error state, a panic is Fatal with a log message
//!   (never an unwind into C), and an Error or Fatal status moves the instance to its state;
//! - [`values`]: get and set against the variable table, a set atomic for the whole call;
//! - [`fmu_state`]: FMU state snapshots and their serialized form;
//! - [`model_exchange`]: the Model Exchange functions over a `ContinuousModel`.

pub mod fmu_state;
pub mod model_exchange;
pub mod values;

use crate::description::{BaseType, LOG_CATEGORIES};
use crate::log_filter::{LogFilter, Severity};
use crate::model::{Log, Model, ModelError};
use crate::panics;
use crate::step::refuse_step;
use crate::text::Num;
use core::ffi::{CStr, c_void};
use std::ffi::CString;
use std::path::{Path, PathBuf};

/// The statuses an instance function returns, with the values both standards' C enums give
/// them (FMI 2.0's fmi2Pending is never returned: every call is synchronous).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    /// The status of a model's error.
    pub fn of(kind: crate::model::ErrorKind) -> Status {
        match kind {
            crate::model::ErrorKind::Discard => Status::Discard,
            crate::model::ErrorKind::Error => Status::Error,
        }
    }

    /// The status of a refused value.
    pub fn refusing(refusal: crate::rules::Refusal) -> Status {
        match refusal {
            crate::rules::Refusal::Discard => Status::Discard,
            crate::rules::Refusal::Error => Status::Error,
        }
    }
}

/// The states of both standards' state machines that these synchronous layers can be in, with
/// the values the FMU-state format stores. Each standard names them in its messages
/// ([`Standard::state_name`]) and has the ones its machine has ([`Standard::STATES`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Instantiated = 1,
    InitializationMode = 2,
    /// Between Co-Simulation steps (FMI 2.0: stepComplete, FMI 3.0: Step Mode).
    StepMode = 3,
    /// After a step was discarded (FMI 2.0: stepFailed; FMI 3.0: Step Mode after fmi3Discard
    /// with `terminateSimulation`): values can be read and the state rolled back, no step taken.
    StepFailed = 4,
    Terminated = 5,
    Error = 6,
    Fatal = 7,
    /// Model Exchange: discrete changes happen here (after initialization and at events).
    EventMode = 8,
    /// Model Exchange: the importer's solver integrates the continuous states.
    ContinuousTimeMode = 9,
    /// FMI 3.0 Scheduled Execution: the importer activates model partitions.
    ClockActivationMode = 10,
}

impl State {
    /// The bit of this state in the masks of allowed states.
    pub const fn bit(self) -> u16 {
        1 << (self as u8)
    }

    pub fn from_u8(v: u8) -> Option<State> {
        Some(match v {
            1 => State::Instantiated,
            2 => State::InitializationMode,
            3 => State::StepMode,
            4 => State::StepFailed,
            5 => State::Terminated,
            6 => State::Error,
            7 => State::Fatal,
            8 => State::EventMode,
            9 => State::ContinuousTimeMode,
            10 => State::ClockActivationMode,
            _ => return None,
        })
    }

    /// The state's name in messages; each standard renames the Co-Simulation step states
    /// ([`Standard::state_name`]).
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepMode => "StepMode",
            State::StepFailed => "StepFailed",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
            State::ClockActivationMode => "ClockActivationMode",
        }
    }

    /// The interface whose instances alone reach this state, if only one does.
    fn interface(self) -> Option<Interface> {
        match self {
            State::StepMode | State::StepFailed => Some(Interface::CoSimulation),
            State::EventMode | State::ContinuousTimeMode => Some(Interface::ModelExchange),
            State::ClockActivationMode => Some(Interface::ScheduledExecution),
            _ => None,
        }
    }
}

/// The interface an instance was created for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
    ScheduledExecution,
}

/// What differs between the standards below their C signatures: how the importer's logger is
/// reached, which messages pass it, and how messages name states, types and arguments.
pub trait Standard: Sized + 'static {
    /// What the importer gave for logging (copied into the instance).
    type Callbacks: Copy;
    /// The states in which this standard's GetFMUstate hands out states (a mask of
    /// [`State::bit`]s; never Fatal): a restored FMU state must have been taken in one of them.
    const STATES: u16;
    /// How the standard spells an FMU state in its arguments ("FMUstate", "FMUState").
    const FMU_STATE: &'static str;
    /// The function that takes an instance back in time, for the step rule's message.
    const SET_FMU_STATE: &'static str;
    /// The message of a get or set whose arrays are NULL, in the standard's argument names.
    const NULL_ARRAYS: &'static str;
    /// The value reference of the independent variable, where the standard reads it.
    const TIME_VALUE_REFERENCE: Option<u32> = None;
    /// Whether the event indicators are variables with value references (FMI 3.0), beside the
    /// derivatives (`Model::declared_real`).
    const EVENT_INDICATOR_VARIABLES: bool = false;
    /// Why a Model Exchange function refuses an instance of another interface, where one
    /// instantiate function makes both (FMI 2.0); `None` where the states already refuse it.
    const NOT_MODEL_EXCHANGE: Option<&'static str> = None;

    /// The state as the standard's messages name it.
    fn state_name(state: State) -> &'static str;
    /// The variable type as the standard's get and set functions name it.
    fn type_name(t: BaseType) -> &'static str;
    /// The filter right after instantiation.
    fn initial_filter(logging_on: bool) -> LogFilter {
        LogFilter::at_instantiation(logging_on)
    }
    /// Whether a message with this status reaches the importer through `filter`.
    fn passes(filter: &LogFilter, status: Status) -> bool {
        filter.passes(Severity::of(status))
    }
    /// Calls the importer's logger, if any, without allocating.
    fn emit(callbacks: &Self::Callbacks, name: &CStr, status: Status, message: &str);
}

/// What the instance calls of a Model Exchange model (`ContinuousModel`), as plain function
/// pointers so that the Co-Simulation code stays generic over `Model` alone.
pub struct ModelExchangeHooks<M> {
    pub update_outputs: fn(&mut M, f64),
    pub check: fn(&M) -> Result<(), ModelError>,
}

/// What a new instance is made of.
pub struct Instantiation<'a, S: Standard, M: Model> {
    pub name: &'a str,
    pub callbacks: S::Callbacks,
    pub logging_on: bool,
    pub interface: Interface,
    /// The identity of the FMU (FMI 2.0 GUID, FMI 3.0 instantiation token) its FMU states carry.
    pub token: &'static str,
    pub model_exchange: Option<ModelExchangeHooks<M>>,
    pub resource_dir: Option<PathBuf>,
}

/// One FMU instance behind an `fmi2Component` or an `fmi3Instance`.
pub struct Instance<S: Standard, M: Model> {
    name: CString,
    callbacks: S::Callbacks,
    filter: LogFilter,
    state: State,
    model: M,
    start_time: f64,
    /// The independent variable: the start time, then the end of the last successful step (or,
    /// in Model Exchange, the time the importer set).
    time: f64,
    resource_dir: Option<PathBuf>,
    /// Values (or, in Model Exchange, time or states) were set in initialization mode or a
    /// Model Exchange mode since the model last updated its outputs.
    dirty: bool,
    interface: Interface,
    token: &'static str,
    /// Model Exchange: the model's hooks, None for the other interfaces.
    model_exchange: Option<ModelExchangeHooks<M>>,
    /// The FMU states this instance allocated and the importer has not freed: freeing the
    /// instance frees them, as the standards require of all memory the FMU allocated.
    states: Vec<*mut c_void>,
}

impl<S: Standard, M: Model> Drop for Instance<S, M> {
    fn drop(&mut self) {
        for state in self.states.drain(..) {
            // SAFETY: every pointer in `states` was made by `fmu_state::store` from a
            // Box<Snapshot<M>> and removed from the list when the importer freed it.
            drop(unsafe { fmu_state::reclaim::<M>(state) });
        }
    }
}

/// A `Log` over the importer's logger, borrowed from the instance's fields.
pub struct Logger<'a, S: Standard> {
    name: &'a CStr,
    callbacks: &'a S::Callbacks,
    filter: LogFilter,
    /// The model logged a warning through this logger, whether or not the filter let it pass.
    warned: bool,
}

impl<S: Standard> Logger<'_, S> {
    pub fn log(&self, status: Status, message: &str) {
        if S::passes(&self.filter, status) {
            S::emit(self.callbacks, self.name, status, message);
        }
    }

    /// The status of a call whose model hook succeeded: a function that has logged a warning
    /// returns Warning (FMI 2.0 §2.1.3, FMI 3.0 §2.2.3), also where logging is off, so that a
    /// master that reads only status codes sees it.
    pub fn status(&self) -> Status {
        if self.warned {
            Status::Warning
        } else {
            Status::Ok
        }
    }
}

impl<S: Standard> Log for Logger<'_, S> {
    fn events_enabled(&self) -> bool {
        S::passes(&self.filter, Status::Ok)
    }
    fn event(&mut self, message: &str) {
        self.log(Status::Ok, message);
    }
    fn warning(&mut self, message: &str) {
        self.warned = true;
        self.log(Status::Warning, message);
    }
}

impl<S: Standard, M: Model> Instance<S, M> {
    pub fn new(i: Instantiation<'_, S, M>) -> Self {
        Instance {
            name: CString::new(i.name.replace('\0', "")).unwrap_or_default(),
            callbacks: i.callbacks,
            filter: S::initial_filter(i.logging_on),
            state: State::Instantiated,
            model: M::new(),
            start_time: 0.0,
            time: 0.0,
            resource_dir: i.resource_dir,
            dirty: true,
            interface: i.interface,
            token: i.token,
            model_exchange: i.model_exchange,
            states: Vec::new(),
        }
    }

    /// The instance as the importer holds it; `free` takes it back.
    pub fn into_raw(self) -> *mut c_void {
        Box::into_raw(Box::new(self)).cast()
    }

    /// The model and a logger at the same time.
    pub fn split(&mut self) -> (&mut M, Logger<'_, S>) {
        let logger = Logger {
            name: &self.name,
            callbacks: &self.callbacks,
            filter: self.filter,
            warned: false,
        };
        (&mut self.model, logger)
    }

    pub fn log(&self, status: Status, message: &str) {
        if S::passes(&self.filter, status) {
            S::emit(&self.callbacks, &self.name, status, message);
        }
    }

    /// Logs `function: message` and returns `status`. Every refusal goes through here, so this
    /// is where FMI 3.0 Scheduled Execution's rule holds: Discard is treated as Error, and the
    /// frame then moves the instance to the error state. The other interfaces keep Discard.
    #[cold]
    pub fn fail(&self, function: &str, status: Status, message: &str) -> Status {
        let status = match (self.interface, status) {
            (Interface::ScheduledExecution, Status::Discard) => Status::Error,
            _ => status,
        };
        if S::passes(&self.filter, status) {
            self.log(status, &format!("{function}: {message}"));
        }
        status
    }

    pub fn model_error(&self, function: &str, e: &ModelError) -> Status {
        self.fail(function, Status::of(e.kind), &e.message)
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn set_state(&mut self, state: State) {
        self.state = state;
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    pub fn model_mut(&mut self) -> &mut M {
        &mut self.model
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn set_time(&mut self, time: f64) {
        self.time = time;
    }

    pub fn interface(&self) -> Interface {
        self.interface
    }

    pub fn resource_dir(&self) -> Option<&Path> {
        self.resource_dir.as_deref()
    }

    pub fn filter_mut(&mut self) -> &mut LogFilter {
        &mut self.filter
    }

    /// The name the instance was given, as its logger passes it.
    pub fn name(&self) -> &CStr {
        &self.name
    }

    /// In initialization mode, lets the model bring its outputs up to date before a get; in
    /// Model Exchange, with the time, states and inputs the importer set.
    #[inline]
    pub fn refresh(&mut self) {
        // Nothing was set since the last update: the every-step get of a stepping instance.
        if !self.dirty {
            return;
        }
        if self.state == State::InitializationMode {
            self.model.update_initial_values(self.start_time);
            self.dirty = false;
        }
        if let Some(hooks) = &self.model_exchange
            && self.dirty
            && matches!(self.state, State::EventMode | State::ContinuousTimeMode)
        {
            (hooks.update_outputs)(&mut self.model, self.time);
            self.dirty = false;
        }
    }

    /// Values set now change what the model computes (initialization or a Model Exchange
    /// mode): the outputs are brought up to date before the next get.
    pub fn mark_dirty(&mut self) {
        if matches!(
            self.state,
            State::InitializationMode | State::EventMode | State::ContinuousTimeMode
        ) {
            self.dirty = true;
        }
    }

    /// The experiment's start time (FMI 2.0 fmi2SetupExperiment, FMI 3.0
    /// fmi3EnterInitializationMode).
    pub fn set_start_time(&mut self, function: &str, start_time: f64) -> Result<(), Status> {
        if !start_time.is_finite() {
            return Err(self.fail(
                function,
                Status::Error,
                &format!("startTime = {} is not a finite number", Num(start_time)),
            ));
        }
        self.start_time = start_time;
        self.time = start_time;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.state = State::InitializationMode;
        self.dirty = true;
        Status::Ok
    }

    /// The parameters checked, the model initialized at the start time, and the state the
    /// interface goes on in: Step Mode, Event Mode or Clock Activation Mode.
    pub fn exit_initialization_mode(&mut self, function: &str) -> Status {
        if let Err(e) = self.model.check_parameters() {
            return self.model_error(function, &e);
        }
        self.refresh();
        let start_time = self.start_time;
        let (model, mut log) = self.split();
        let status = match model.exit_initialization(start_time, &mut log) {
            Ok(()) => log.status(),
            Err(e) => return self.model_error(function, &e),
        };
        self.time = start_time;
        self.state = match (self.interface, &self.model_exchange) {
            (Interface::CoSimulation, _) => State::StepMode,
            (Interface::ScheduledExecution, _) => State::ClockActivationMode,
            (Interface::ModelExchange, hooks) => {
                if let Some(hooks) = hooks
                    && let Err(e) = (hooks.check)(&self.model)
                {
                    return self.model_error(function, &e);
                }
                self.dirty = true;
                State::EventMode
            }
        };
        status
    }

    pub fn terminate(&mut self) -> Status {
        self.state = State::Terminated;
        Status::Ok
    }

    /// Back to the state right after instantiation, every variable at its start value.
    pub fn reset(&mut self) -> Status {
        self.model = M::new();
        self.state = State::Instantiated;
        self.start_time = 0.0;
        self.time = 0.0;
        self.dirty = true;
        Status::Ok
    }

    /// One Co-Simulation step over [t, t + h), which must start where the last one ended.
    /// Allocation-free on the success path. A discarded step leaves the instance in
    /// `StepFailed`.
    pub fn do_step(&mut self, function: &str, t: f64, h: f64) -> Status {
        if let Some(why) = refuse_step(t, h, self.time, S::SET_FMU_STATE) {
            return self.fail(function, Status::Error, &why);
        }
        let (model, mut log) = self.split();
        match model.do_step(t, h, &mut log) {
            Ok(()) => {
                let status = log.status();
                self.time = t + h;
                status
            }
            Err(e) => {
                let status = self.model_error(function, &e);
                if status == Status::Discard {
                    self.state = State::StepFailed;
                }
                status
            }
        }
    }

    /// SetDebugLogging: `on` for every category (`names` empty) or for each named one.
    /// Returns the names that are not declared categories (nothing changes then if `strict`).
    pub fn set_debug_logging<'n>(
        &mut self,
        on: bool,
        names: &'n [String],
        strict: bool,
    ) -> Vec<&'n str> {
        let unknown = LogFilter::unknown(names);
        if unknown.is_empty() || !strict {
            self.filter.set(on, names);
        }
        unknown
    }
}

/// The message about unknown log category names, with the declared ones.
pub fn unknown_categories_message(unknown: &[&str]) -> String {
    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
    format!(
        "unknown log categories {unknown:?}: this FMU declares {}",
        known.join(", ")
    )
}

/// The instance behind an importer's pointer, or `None` for null.
///
/// # Safety
/// `c` is null or a pointer from `Instance::<S, M>::into_raw`, not yet freed, and not used by
/// another call at the same time (the standards' rule for one instance).
pub unsafe fn instance_mut<'a, S: Standard, M: Model>(
    c: *mut c_void,
) -> Option<&'a mut Instance<S, M>> {
    // SAFETY: by the contract above; `as_mut` handles null.
    unsafe { c.cast::<Instance<S, M>>().as_mut() }
}

/// The instance behind `c`, for reading (tests and tools), or `None` for null.
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn instance_ref<'a, S: Standard, M: Model>(
    c: *mut c_void,
) -> Option<&'a Instance<S, M>> {
    // SAFETY: by the contract above; `as_ref` handles null.
    unsafe { c.cast::<Instance<S, M>>().as_ref() }
}

/// Frees an instance. Allowed in every state, Fatal included, so that memory is always
/// released.
///
/// # Safety
/// As for `instance_mut`; `c` is not used again.
pub unsafe fn free<S: Standard, M: Model>(c: *mut c_void) {
    if c.is_null() {
        return;
    }
    // SAFETY: by the contract above; ownership returns to Rust.
    let instance = unsafe { Box::from_raw(c.cast::<Instance<S, M>>()) };
    let _ = panics::guarded(move || drop(instance));
}

/// The frame of every instance function: a null instance (`None` from `instance_mut`) is an
/// error; `body` runs if the instance's state is in `allowed`, under the panic guard, and the
/// instance moves to the error states as the status says.
#[inline]
pub fn run<S: Standard, M: Model>(
    instance: Option<&mut Instance<S, M>>,
    function: &str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<S, M>) -> Status,
) -> Status {
    let Some(instance) = instance else {
        return Status::Error;
    };
    let state = instance.state;
    if state.bit() & allowed == 0 {
        return illegal_call(instance, function, state);
    }
    match panics::guarded(|| body(&mut *instance)) {
        Ok(status) => {
            match status {
                Status::Error => instance.state = State::Error,
                Status::Fatal => instance.state = State::Fatal,
                _ => {}
            }
            status
        }
        Err(text) => {
            instance.state = State::Fatal;
            instance.log(
                Status::Fatal,
                &format!("{function}: internal error, the instance is unusable: {text}"),
            );
            Status::Fatal
        }
    }
}

#[cold]
fn illegal_call<S: Standard, M: Model>(
    instance: &mut Instance<S, M>,
    function: &str,
    state: State,
) -> Status {
    instance.log(
        Status::Error,
        &format!(
            "{function}: illegal call sequence (the instance is in state {})",
            S::state_name(state)
        ),
    );
    if state != State::Fatal {
        instance.state = State::Error;
    }
    Status::Error
}

/// The frame of one entry point over the instance behind `c`: [`instance_mut`], then [`run`].
///
/// # Safety
/// As for `instance_mut`.
#[inline]
pub unsafe fn call<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<S, M>) -> Status,
) -> Status {
    // SAFETY: by the contract above.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, function, allowed, body)
}

/// EnterInitializationMode, where the start time was set before (FMI 2.0 SetupExperiment).
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn enter_initialization_mode<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
) -> Status {
    // SAFETY: by the contract above.
    unsafe { call::<S, M>(c, function, allowed, Instance::enter_initialization_mode) }
}

/// ExitInitializationMode: to Step Mode, Event Mode or Clock Activation Mode, as the interface
/// says.
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn exit_initialization_mode<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
) -> Status {
    // SAFETY: by the contract above.
    unsafe {
        call::<S, M>(c, function, allowed, |i| {
            i.exit_initialization_mode(function)
        })
    }
}

/// Terminate.
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn terminate<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
) -> Status {
    // SAFETY: by the contract above.
    unsafe { call::<S, M>(c, function, allowed, Instance::terminate) }
}

/// Reset: back to the state right after instantiation, every variable at its start value.
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn reset<S: Standard, M: Model>(c: *mut c_void, function: &str, allowed: u16) -> Status {
    // SAFETY: by the contract above.
    unsafe { call::<S, M>(c, function, allowed, Instance::reset) }
}

/// DoStep of a standard whose DoStep answers with its status alone (FMI 2.0). Allocation-free
/// on the success path. The promise not to go back before `t` (noSetFMUStatePriorToCurrentPoint)
/// needs nothing of the instance.
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn do_step<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    t: f64,
    h: f64,
    _no_set_prior: impl Copy,
) -> Status {
    // SAFETY: by the contract above.
    unsafe { call::<S, M>(c, function, allowed, |i| i.do_step(function, t, h)) }
}

/// Refuses a call of a capability the FMU declares absent, after the state check.
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn unsupported<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    why: &str,
) -> Status {
    // SAFETY: by the contract above.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, function, allowed, |inst| {
        inst.fail(function, Status::Error, why)
    })
}

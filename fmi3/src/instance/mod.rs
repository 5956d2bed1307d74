//! One FMU instance behind an `fmi3Instance`, and the generic body of every FMI 3.0 function.
//! The FMI 3.0 Co-Simulation state machine is enforced here, in one place: each function names
//! the states it is allowed in.
//!
//! Every function is `unsafe`: the caller (the `export_fmi3!` entry points) passes pointers from
//! the importer. Each null pointer is checked; each body runs under `fmi2::panics::guarded`, so a panic
//! becomes fmi3Fatal with a log message instead of unwinding into C. The rules are those of the
//! `fmi2` layer: a refused call names the function, the variable and the value; a refused set
//! changes nothing; fmi3Error and fmi3Fatal move the instance to the error states.

use crate::Fmi3Model;
use crate::ffi::*;
use crate::model_exchange::ContinuousModel;
use core::ffi::c_char;
use fmi2::frame::{self, Machine, MachineState, Status};
use fmi2::log_filter::LogFilter;
use fmi2::model::ModelError;
use fmi2::panics;
use fmi2::raw::{slice, slice_mut, text};
use fmi2::step::refuse_step;
use std::ffi::CString;
use std::path::PathBuf;

mod fmu_state;
mod log;
mod model_exchange;
mod unsupported;
mod values;

pub use fmu_state::*;
pub use model_exchange::*;
pub use unsupported::*;
pub use values::*;

pub(crate) use log::{Logger, emit, passes};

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

impl MachineState for State {
    const ERROR: State = State::Error;
    const FATAL: State = State::Fatal;
    fn bit(self) -> u16 {
        State::bit(self)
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

/// A Model Exchange model's check of its configuration (`ContinuousModel::check_model_exchange`).
type CheckFn<M> = fn(&M) -> Result<(), ModelError>;

/// What a Model Exchange instance calls of its `ContinuousModel`: `update_outputs` and
/// `check_model_exchange`.
type ModelExchangeHooks<M> = (fn(&mut M, f64), CheckFn<M>);

/// The instance behind an `fmi3Instance`.
pub struct Instance<M: Fmi3Model> {
    name: CString,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    /// The enabled log categories: all of them with `loggingOn`, none without (FMI 3.0: then
    /// only errors are logged), changed by fmi3SetDebugLogging.
    filter: LogFilter,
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

impl<M: Fmi3Model> Instance<M> {
    fn log(&self, status: Fmi3Status, message: &str) {
        if passes(&self.filter, status) {
            emit(self.log_message, self.environment, status, message);
        }
    }

    /// Logs `function: message` and returns `status`. Every refusal of the layer goes through
    /// here, so this is where Scheduled Execution's rule holds: fmi3Discard is treated as
    /// fmi3Error (FMI 3.0, the Scheduled Execution state machine), and the frame
    /// (`fmi2::frame::run`) then moves the instance to the error state, in which every call but
    /// the reads, the FMU-state functions, reset and free returns fmi3Error. Co-Simulation and
    /// Model Exchange keep their Discard.
    pub(crate) fn fail(&self, function: &str, status: Fmi3Status, message: &str) -> Fmi3Status {
        let status = match (self.interface, status) {
            (Interface::ScheduledExecution, Fmi3Status::Discard) => Fmi3Status::Error,
            _ => status,
        };
        self.log(status, &format!("{function}: {message}"));
        status
    }

    pub(crate) fn split(&mut self) -> (&mut M, Logger) {
        let logger = Logger {
            log_message: self.log_message,
            environment: self.environment,
            filter: self.filter,
        };
        (&mut self.model, logger)
    }

    fn model_error(&self, function: &str, e: &ModelError) -> Fmi3Status {
        self.fail(function, Status::of(e.kind), &e.message)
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

    /// The instantiation token of the FMU this instance is: a Scheduled Execution instance is
    /// a separate FMU of the same model, so neither accepts the other's FMU states.
    pub(crate) fn token(&self) -> &'static str {
        crate::scheduled_execution::token_of::<M>(self.interface)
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
}

/// The instance behind an `fmi3Instance`, or `None` for null.
///
/// # Safety
/// `c` is null or a pointer returned by one of the fmi3Instantiate functions of `M` (`instantiate`),
/// not yet freed, and not used by another call at the same time (the standard's rule for one
/// instance).
pub(crate) unsafe fn instance_mut<'a, M: Fmi3Model>(
    c: Fmi3Instance,
) -> Option<&'a mut Instance<M>> {
    // SAFETY: by the contract above; `as_mut` handles null.
    unsafe { c.cast::<Instance<M>>().as_mut() }
}

/// The common frame of every instance function: a null instance (`None` from `instance_mut`)
/// is an error, the rest is the frame both standards share (`fmi2::frame::run`).
#[inline]
pub(crate) fn with_instance<M: Fmi3Model>(
    instance: Option<&mut Instance<M>>,
    function: &str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<M>) -> Fmi3Status,
) -> Fmi3Status {
    match instance {
        Some(instance) => frame::run(instance, function, allowed, body),
        None => Fmi3Status::Error,
    }
}

impl<M: Fmi3Model> Machine for Instance<M> {
    type Status = Fmi3Status;
    type State = State;
    fn state_mut(&mut self) -> &mut State {
        &mut self.state
    }
    fn log(&self, status: Fmi3Status, message: &str) {
        Instance::log(self, status, message);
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
    let request = Request {
        function: "fmi3InstantiateCoSimulation",
        instance_name,
        instantiation_token,
        resource_path,
        logging_on,
        environment,
        log_message,
    };
    // earlyReturnAllowed is harmless: this FMU never returns early.
    let _ = early_return_allowed;
    let refusal = || {
        if event_mode_used != 0 {
            Some(format!(
                "eventModeUsed = true is not supported: {} declares hasEventMode=\"false\"",
                M::DESCRIPTION.model_identifier
            ))
        } else if n_required_intermediate_variables > 0 {
            Some(format!(
                "{n_required_intermediate_variables} required intermediate variables: this FMU declares providesIntermediateUpdate=\"false\""
            ))
        } else {
            None
        }
    };
    // SAFETY: the importer's pointers, as this function's contract says.
    unsafe { instantiate::<M>(&request, Interface::CoSimulation, None, refusal) }
}

/// The arguments every fmi3Instantiate function takes alike.
pub(crate) struct Request {
    pub(crate) function: &'static str,
    pub(crate) instance_name: Fmi3String,
    pub(crate) instantiation_token: Fmi3String,
    pub(crate) resource_path: Fmi3String,
    pub(crate) logging_on: Fmi3BooleanIn,
    pub(crate) environment: Fmi3InstanceEnvironment,
    pub(crate) log_message: Fmi3LogMessageCallback,
}

/// The body of every fmi3Instantiate function: the name and the interface's token checked, then
/// what the interface refuses (`refusal`), then a new instance, all under the panic guard.
///
/// # Safety
/// The strings of `request` are NUL-terminated or null.
pub(crate) unsafe fn instantiate<M: Fmi3Model>(
    request: &Request,
    interface: Interface,
    model_exchange: Option<ModelExchangeHooks<M>>,
    refusal: impl FnOnce() -> Option<String>,
) -> Fmi3Instance {
    let r = request;
    let f = r.function;
    panics::install();
    let result = panics::guarded(|| {
        let say = |message: &str| emit(r.log_message, r.environment, Fmi3Status::Error, message);
        // SAFETY: strings from the importer are NUL-terminated or null.
        let Some(name) = unsafe { text(r.instance_name) }.filter(|n| !n.is_empty()) else {
            say(&format!("{f}: instanceName is missing or empty"));
            return core::ptr::null_mut();
        };
        // SAFETY: as above.
        let token = unsafe { text(r.instantiation_token) }.unwrap_or_default();
        // The token of the model's other FMU (Co-Simulation or Scheduled Execution).
        if let Some(why) =
            crate::scheduled_execution::token_of_other_interface::<M>(interface, &token)
        {
            say(&format!("{f}: {why}"));
            return core::ptr::null_mut();
        }
        let own = crate::scheduled_execution::token_of::<M>(interface);
        if token != own {
            say(&format!(
                "{f}: instantiationToken {token} does not match this FMU's token {own} ({}, {interface:?}): the modelDescription.xml and the binary disagree",
                M::DESCRIPTION.model_identifier
            ));
            return core::ptr::null_mut();
        }
        if let Some(why) = refusal() {
            say(&format!("{f}: {why}"));
            return core::ptr::null_mut();
        }
        // SAFETY: as above.
        let resource_dir = unsafe { text(r.resource_path) };
        let instance = Instance::<M> {
            name: CString::new(name.replace('\0', "")).unwrap_or_default(),
            environment: r.environment,
            log_message: r.log_message,
            filter: LogFilter::uniform(r.logging_on != 0),
            state: State::Instantiated,
            model: M::new(),
            start_time: 0.0,
            time: 0.0,
            resource_dir: resource_dir.filter(|p| !p.is_empty()).map(PathBuf::from),
            dirty: true,
            interface,
            outputs_stale: true,
            update_outputs: model_exchange.map(|(update, _)| update),
            check_model_exchange: model_exchange.map(|(_, check)| check),
        };
        instance.log(
            Fmi3Status::Ok,
            &format!("{f}: instantiated {}", instance.name.to_string_lossy()),
        );
        Box::into_raw(Box::new(instance)) as Fmi3Instance
    });
    result.unwrap_or(core::ptr::null_mut())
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
    let request = Request {
        function: "fmi3InstantiateModelExchange",
        instance_name,
        instantiation_token,
        resource_path,
        logging_on,
        environment,
        log_message,
    };
    let hooks: ModelExchangeHooks<M> = (M::update_outputs, M::check_model_exchange);
    // SAFETY: the importer's pointers, as this function's contract says.
    unsafe { instantiate::<M>(&request, Interface::ModelExchange, Some(hooks), || None) }
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution of a Co-Simulation-only
/// FMU: no instance, and a message that says why.
pub fn instantiate_refused<M: Fmi3Model>(
    function: &str,
    interface: &str,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    let _ = panics::guarded(|| {
        emit(
            log_message,
            environment,
            Fmi3Status::Error,
            &format!(
                "{function}: {} does not provide {interface} in FMI 3.0: instantiate it with fmi3InstantiateCoSimulation",
                M::DESCRIPTION.model_identifier
            ),
        )
    });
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
    let _ = panics::guarded(|| {
        // SAFETY: by the contract above; ownership returns to Rust and is dropped.
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    });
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
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::ANY, |inst| {
        if n_categories > 0 && categories.is_null() {
            return inst.fail(F, Fmi3Status::Error, "categories[] is NULL");
        }
        let on = logging_on != 0;
        // SAFETY: the importer passes `n_categories` strings (checked non-null above if any).
        let pointers = unsafe { slice(categories, n_categories) };
        let names: Vec<String> = pointers
            .iter()
            // SAFETY: each category is null or a NUL-terminated string (the standard).
            .map(|&p| unsafe { text(p) }.unwrap_or_default())
            .collect();
        inst.filter.set(on, &names);
        let unknown = LogFilter::unknown(&names);
        if unknown.is_empty() {
            return Fmi3Status::Ok;
        }
        inst.fail(
            F,
            Fmi3Status::Warning,
            &format!("{}; they are ignored", LogFilter::unknown_message(&unknown)),
        )
    })
}

/// fmi3EnterInitializationMode: the experiment's start time is set here in FMI 3.0.
///
/// # Safety
/// `c` as for `instance_mut`.
pub unsafe fn enter_initialization_mode<M: Fmi3Model>(
    c: Fmi3Instance,
    _tolerance_defined: Fmi3BooleanIn,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: Fmi3BooleanIn,
    _stop_time: f64,
) -> Fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::INSTANTIATED, |inst| {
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

/// fmi3ExitInitializationMode: straight to Step Mode (no event mode).
///
/// # Safety
/// `c` as for `instance_mut`.
pub unsafe fn exit_initialization_mode<M: Fmi3Model>(c: Fmi3Instance) -> Fmi3Status {
    const F: &str = "fmi3ExitInitializationMode";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::INITIALIZATION_MODE, |inst| {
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

/// # Safety
/// `c` as for `instance_mut`.
pub unsafe fn terminate<M: Fmi3Model>(c: Fmi3Instance) -> Fmi3Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, "fmi3Terminate", mask::TERMINATE, |inst| {
        inst.state = State::Terminated;
        Fmi3Status::Ok
    })
}

/// fmi3Reset: back to the state right after instantiation, every variable at its start value.
///
/// # Safety
/// `c` as for `instance_mut`.
pub unsafe fn reset<M: Fmi3Model>(c: Fmi3Instance) -> Fmi3Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, "fmi3Reset", mask::ANY, |inst| {
        inst.model = M::new();
        inst.state = State::Instantiated;
        inst.start_time = 0.0;
        inst.time = 0.0;
        inst.dirty = true;
        inst.outputs_stale = true;
        Fmi3Status::Ok
    })
}

/// fmi3DoStep. Allocation-free on the success path. A discarded step leaves the instance in
/// `StepDiscarded` and asks the importer to stop (`terminateSimulation`), as a failed step of
/// the FMI 2.0 layer does; fmi3SetFMUState or fmi3Reset take it back.
///
/// # Safety
/// `c` as for `instance_mut`; the out pointers null or valid.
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
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::STEP_MODE, |inst| {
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
        // The three flags were set to false above.
        // SAFETY: checked non-null just above; the importer's out pointer is valid for writing.
        unsafe { *last_successful_time = inst.time };
        if let Some(why) = refuse_step(t, h, inst.time, "fmi3SetFMUState") {
            return inst.fail(F, Fmi3Status::Error, &why);
        }
        let (model, mut log) = inst.split();
        match model.do_step(t, h, &mut log) {
            Ok(()) => {
                inst.time = t + h;
                // SAFETY: as above.
                unsafe { *last_successful_time = inst.time };
                Fmi3Status::Ok
            }
            Err(e) => {
                let status = inst.model_error(F, &e);
                if status == Fmi3Status::Discard {
                    inst.state = State::StepDiscarded;
                    // SAFETY: checked non-null above; valid for writing.
                    unsafe { *terminate_simulation = true };
                }
                status
            }
        }
    })
}

/// The instance behind `c`, for reading (tests and tools), or `None` for null.
///
/// # Safety
/// `c` null or from `instantiate_co_simulation::<M>`, not freed.
pub unsafe fn instance_ref<'a, M: Fmi3Model>(c: Fmi3Instance) -> Option<&'a Instance<M>> {
    // SAFETY: by the contract above; `as_ref` handles null.
    unsafe { c.cast::<Instance<M>>().as_ref() }
}

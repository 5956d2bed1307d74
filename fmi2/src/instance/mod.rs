//! One FMU instance behind an `fmi2Component`, and the generic body of every FMI 2.0 CS
//! function. The state machine is enforced here, in one place: each function names the states
//! it is allowed in (the masks follow the standard's table, as the Reference FMUs encode it).
//!
//! The seams, each reusable without the FMI 2.0 state machine:
//! - [`log`]: the master's logger, categories and the `Log` a model writes to;
//! - [`values`]: get and set of Real, Integer and Boolean values against the variable table;
//! - [`fmu_state`]: FMU state snapshots and their serialized form;
//! - [`unsupported`](mod@unsupported): the functions whose capability flags say false.
//!
//! Every entry point is an `unsafe fn` because the master passes raw pointers; `unsafe` blocks
//! cover only the pointer operations. Each body runs under `catch_unwind`, so a panic becomes
//! fmi2Fatal with a log message instead of unwinding into C.

pub mod fmu_state;
pub mod log;
pub mod model_exchange;
pub mod unsupported;
pub mod values;

pub use fmu_state::*;
pub use unsupported::*;
pub use values::*;

use crate::ffi::*;
use crate::frame::{self, Machine, MachineState, Status};
use crate::model::{Model, ModelError};
use crate::panics;
use crate::raw::{slice, slice_mut, text};
use crate::resource::file_uri_to_path;
use crate::step::refuse_step;
use crate::text::Num;
use core::ffi::c_char;
use log::{LogFilter, Logger, emit, initial_filter, set_filter, severity};
use std::ffi::CString;
use std::path::PathBuf;

/// The states of the FMI 2.0 CS state machine that this synchronous layer can be in
/// (fmi2DoStep never returns fmi2Pending, so StepInProgress and StepCanceled never occur).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 3,
    StepFailed = 4,
    Terminated = 5,
    Error = 6,
    Fatal = 7,
    /// Model Exchange only.
    EventMode = 8,
    /// Model Exchange only.
    ContinuousTimeMode = 9,
}

impl State {
    const fn bit(self) -> u16 {
        1 << (self as u8)
    }
    pub fn from_u8(v: u8) -> Option<State> {
        Some(match v {
            1 => State::Instantiated,
            2 => State::InitializationMode,
            3 => State::StepComplete,
            4 => State::StepFailed,
            5 => State::Terminated,
            6 => State::Error,
            7 => State::Fatal,
            8 => State::EventMode,
            9 => State::ContinuousTimeMode,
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
    pub const STEP_COMPLETE: u16 = StepComplete.bit();
    /// Everything but Fatal.
    pub const SET_DEBUG_LOGGING: u16 = Instantiated.bit()
        | InitializationMode.bit()
        | StepComplete.bit()
        | StepFailed.bit()
        | Terminated.bit()
        | Error.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit();
    /// Reset and the FMU-state functions.
    pub const FREE_INSTANCE: u16 = SET_DEBUG_LOGGING;
    /// Every state: fmi2FreeFMUstate, so that a state can be freed after fmi2Fatal too.
    pub const ANY: u16 = SET_DEBUG_LOGGING | Fatal.bit();
    pub const TERMINATE: u16 =
        StepComplete.bit() | StepFailed.bit() | EventMode.bit() | ContinuousTimeMode.bit();
    pub const GET: u16 = InitializationMode.bit()
        | StepComplete.bit()
        | StepFailed.bit()
        | Terminated.bit()
        | Error.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit();
    pub const SET: u16 = Instantiated.bit()
        | InitializationMode.bit()
        | StepComplete.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit();
    pub const SET_REAL_INPUT_DERIVATIVES: u16 = SET;
    pub const GET_REAL_OUTPUT_DERIVATIVES: u16 =
        StepComplete.bit() | StepFailed.bit() | Terminated.bit() | Error.bit();
    pub const DO_STEP: u16 = StepComplete.bit();
    /// StepInProgress only, which this synchronous layer never enters.
    pub const CANCEL_STEP: u16 = 0;
    pub const GET_STATUS: u16 = StepComplete.bit() | StepFailed.bit() | Terminated.bit();
    // Model Exchange (the FMI 2.0 ME state machine).
    pub const EVENT_MODE: u16 = EventMode.bit();
    pub const CONTINUOUS_TIME_MODE: u16 = ContinuousTimeMode.bit();
    pub const SET_TIME: u16 = EventMode.bit() | ContinuousTimeMode.bit();
    pub const SET_CONTINUOUS_STATES: u16 = ContinuousTimeMode.bit();
    /// Derivatives, event indicators, states: once initialization has begun.
    pub const GET_CONTINUOUS: u16 = InitializationMode.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit()
        | Terminated.bit()
        | Error.bit();
    pub const GET_NOMINALS: u16 = Instantiated.bit() | GET_CONTINUOUS;
}

/// The instance behind an `fmi2Component`.
pub struct Instance<M: Model> {
    name: CString,
    callbacks: Fmi2CallbackFunctions,
    filter: LogFilter,
    state: State,
    model: M,
    start_time: f64,
    last_successful_time: f64,
    resource_dir: Option<PathBuf>,
    /// Values (or, in Model Exchange, time or states) were set in initialization mode or a
    /// Model Exchange mode since the model last updated its outputs.
    dirty: bool,
    /// Model Exchange: the model's hooks, None for a Co-Simulation instance. In Model Exchange
    /// `last_successful_time` holds the time the importer set (fmi2SetTime).
    model_exchange: Option<ModelExchangeHooks<M>>,
    /// The FMU states this instance allocated and the master has not freed: fmi2FreeInstance
    /// frees them, as the standard requires of all memory the FMU allocated.
    states: Vec<Fmi2FmuState>,
}

/// What the generic instance calls of a Model Exchange model (`ContinuousModel`), as plain
/// function pointers so that the Co-Simulation code stays generic over `Model` alone.
pub struct ModelExchangeHooks<M> {
    pub update_outputs: fn(&mut M, f64),
    pub check: fn(&M) -> Result<(), ModelError>,
}

impl<M: Model> Drop for Instance<M> {
    fn drop(&mut self) {
        for state in self.states.drain(..) {
            // SAFETY: every pointer in `states` was made by `fmu_state::store` from a
            // Box<Snapshot<M>> and removed from the list when the master freed it.
            drop(unsafe { Box::from_raw(state.cast::<Snapshot<M>>()) });
        }
    }
}

impl<M: Model> Instance<M> {
    fn logger(&self) -> Logger<'_> {
        Logger {
            name: &self.name,
            callbacks: &self.callbacks,
            filter: self.filter,
        }
    }

    fn log(&self, status: Fmi2Status, message: &str) {
        self.logger().log(status, message);
    }

    /// Logs `function: message` and returns `status` (only on failure paths).
    #[cold]
    fn fail(&self, function: &str, status: Fmi2Status, message: &str) -> Fmi2Status {
        if self.filter.passes(severity(status)) {
            self.log(status, &format!("{function}: {message}"));
        }
        status
    }

    /// The model and a logger at the same time.
    fn split(&mut self) -> (&mut M, Logger<'_>) {
        (
            &mut self.model,
            Logger {
                name: &self.name,
                callbacks: &self.callbacks,
                filter: self.filter,
            },
        )
    }

    fn model_error(&self, function: &str, e: &ModelError) -> Fmi2Status {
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

    /// In initialization mode, lets the model bring its outputs up to date before a get; in
    /// Model Exchange, with the time, states and inputs the importer set.
    fn refresh(&mut self) {
        if self.state == State::InitializationMode && self.dirty {
            self.model.update_initial_values(self.start_time);
            self.dirty = false;
        }
        if let Some(hooks) = &self.model_exchange
            && self.dirty
            && matches!(self.state, State::EventMode | State::ContinuousTimeMode)
        {
            (hooks.update_outputs)(&mut self.model, self.last_successful_time);
            self.dirty = false;
        }
    }

    /// Whether values set now change what the model computes (initialization or a Model
    /// Exchange mode).
    fn marks_dirty(&self) -> bool {
        matches!(
            self.state,
            State::InitializationMode | State::EventMode | State::ContinuousTimeMode
        )
    }
}

/// The instance behind a component, or `None` for null.
///
/// # Safety
/// `c` is null or a pointer returned by `instantiate::<M>`, not yet freed, and not used by
/// another call at the same time (the standard's rule for one instance).
unsafe fn component<'a, M: Model>(c: Fmi2Component) -> Option<&'a mut Instance<M>> {
    // SAFETY: by the contract above; `as_mut` handles null.
    unsafe { c.cast::<Instance<M>>().as_mut() }
}

/// The common frame of every instance function: a null component is an error, the rest is
/// the frame both standards share (`frame::run`).
#[inline]
fn run<M: Model>(
    instance: Option<&mut Instance<M>>,
    function: &str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<M>) -> Fmi2Status,
) -> Fmi2Status {
    match instance {
        Some(instance) => frame::run(instance, function, allowed, body),
        None => Fmi2Status::Error,
    }
}

impl<M: Model> Machine for Instance<M> {
    type Status = Fmi2Status;
    type State = State;
    fn state_mut(&mut self) -> &mut State {
        &mut self.state
    }
    fn log(&self, status: Fmi2Status, message: &str) {
        self.logger().log(status, message);
    }
}

// ---------------------------------------------------------------------------------------------
// Functions without an instance
// ---------------------------------------------------------------------------------------------

pub fn get_types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

pub fn get_version() -> *const c_char {
    VERSION.as_ptr()
}

/// fmi2Instantiate.
///
/// # Safety
/// Pointers as the FMI 2.0 standard specifies them.
pub unsafe fn instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    // SAFETY: this function's contract.
    unsafe {
        instantiate_with::<M>(
            instance_name,
            fmu_type,
            fmu_guid,
            fmu_resource_location,
            functions,
            visible,
            logging_on,
            None,
        )
    }
}

/// fmi2Instantiate of an FMU that provides Model Exchange too: fmi2ModelExchange instances
/// run the model through `ContinuousModel`.
///
/// # Safety
/// Pointers as the FMI 2.0 standard specifies them.
pub unsafe fn instantiate_model_exchange<M: crate::model_exchange::ContinuousModel>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let hooks = ModelExchangeHooks {
        update_outputs: M::update_outputs,
        check: M::check_model_exchange,
    };
    // SAFETY: this function's contract.
    unsafe {
        instantiate_with::<M>(
            instance_name,
            fmu_type,
            fmu_guid,
            fmu_resource_location,
            functions,
            visible,
            logging_on,
            Some(hooks),
        )
    }
}

/// # Safety
/// Pointers as the FMI 2.0 standard specifies them.
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate_with<M: Model>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
    hooks: Option<ModelExchangeHooks<M>>,
) -> Fmi2Component {
    // SAFETY: the master passes null or a callback struct it keeps alive during the call; it is
    // copied.
    let Some(callbacks) = (unsafe { functions.as_ref() }).copied() else {
        return core::ptr::null_mut();
    };
    // SAFETY: strings from the master are NUL-terminated or null.
    let (name, guid, location) = unsafe {
        (
            text(instance_name),
            text(fmu_guid).unwrap_or_default(),
            text(fmu_resource_location),
        )
    };
    panics::install();
    let result = panics::guarded(|| {
        let say = |message: &str| {
            let shown = CString::new(name.clone().unwrap_or_default()).unwrap_or_default();
            emit(&callbacks, &shown, Fmi2Status::Error, message);
        };
        let Some(name) = name.clone().filter(|n| !n.is_empty()) else {
            say("fmi2Instantiate: instanceName is missing or empty");
            return core::ptr::null_mut();
        };
        let model_exchange = match (fmu_type, hooks) {
            (FMI2_CO_SIMULATION, _) => None,
            (FMI2_MODEL_EXCHANGE, Some(hooks)) => Some(hooks),
            (FMI2_MODEL_EXCHANGE, None) => {
                say(&format!(
                    "fmi2Instantiate: fmuType 0 is not supported: {} is a Co-Simulation FMU only (fmi2ModelExchange = 0 is not provided, fmi2CoSimulation = 1 is)",
                    M::DESCRIPTION.model_identifier
                ));
                return core::ptr::null_mut();
            }
            _ => {
                say(&format!(
                    "fmi2Instantiate: fmuType {fmu_type} is not an fmi2Type (fmi2ModelExchange = 0, fmi2CoSimulation = 1)"
                ));
                return core::ptr::null_mut();
            }
        };
        if guid != M::GUID {
            say(&format!(
                "fmi2Instantiate: GUID {guid} does not match this FMU's GUID {} ({}): the modelDescription.xml and the binary disagree",
                M::GUID,
                M::DESCRIPTION.model_identifier
            ));
            return core::ptr::null_mut();
        }
        let resource_dir = location.as_deref().and_then(file_uri_to_path);
        let instance = Instance::<M> {
            name: CString::new(name.replace('\0', "")).unwrap_or_default(),
            callbacks,
            filter: initial_filter(logging_on != FMI2_FALSE),
            state: State::Instantiated,
            model: M::new(),
            start_time: 0.0,
            last_successful_time: 0.0,
            resource_dir,
            dirty: true,
            model_exchange,
            states: Vec::new(),
        };
        if let Some(location) = location.as_deref().filter(|l| !l.is_empty())
            && instance.resource_dir.is_none()
        {
            instance.log(
                Fmi2Status::Warning,
                &format!("fmi2Instantiate: fmuResourceLocation {location} is not a file URI; it is ignored (this FMU needs no resources)"),
            );
        }
        instance.log(Fmi2Status::Ok, "fmi2Instantiate: instantiated");
        Box::into_raw(Box::new(instance)).cast()
    });
    result.unwrap_or(core::ptr::null_mut())
}

/// fmi2FreeInstance. Allowed in every state, Fatal included, so that memory is always released.
///
/// # Safety
/// `c` is null or from `instantiate::<M>`, not yet freed.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: by the contract above; ownership returns to Rust.
    let instance = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
    let _ = panics::guarded(move || drop(instance));
}

/// # Safety
/// Pointers as the standard specifies them.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, F, mask::SET_DEBUG_LOGGING, |inst| {
        if n_categories > 0 && categories.is_null() {
            return inst.fail(F, Fmi2Status::Error, "categories[] is NULL");
        }
        // SAFETY: the master passes `n_categories` strings (checked non-null above if any).
        let pointers = unsafe { slice(categories, n_categories) };
        let mut names = Vec::with_capacity(pointers.len());
        for (i, &p) in pointers.iter().enumerate() {
            // SAFETY: each category is null or a NUL-terminated string.
            match unsafe { text(p) } {
                Some(name) => names.push(name),
                None => {
                    return inst.fail(F, Fmi2Status::Error, &format!("categories[{i}] is NULL"));
                }
            }
        }
        match set_filter(&mut inst.filter, logging_on != FMI2_FALSE, &names) {
            Ok(()) => Fmi2Status::Ok,
            Err(message) => inst.fail(F, Fmi2Status::Error, &message),
        }
    })
}

/// # Safety
/// `c` as the standard specifies.
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: Fmi2Boolean,
    _stop_time: f64,
) -> Fmi2Status {
    const F: &str = "fmi2SetupExperiment";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, F, mask::INSTANTIATED, |inst| {
        if !start_time.is_finite() {
            return inst.fail(
                F,
                Fmi2Status::Error,
                &format!("startTime = {} is not a finite number", Num(start_time)),
            );
        }
        inst.start_time = start_time;
        inst.last_successful_time = start_time;
        Fmi2Status::Ok
    })
}

/// # Safety
/// `c` as the standard specifies.
pub unsafe fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(
        instance,
        "fmi2EnterInitializationMode",
        mask::INSTANTIATED,
        |inst| {
            inst.state = State::InitializationMode;
            inst.dirty = true;
            Fmi2Status::Ok
        },
    )
}

/// # Safety
/// `c` as the standard specifies.
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, F, mask::INITIALIZATION_MODE, |inst| {
        if let Err(e) = inst.model.check_parameters() {
            return inst.model_error(F, &e);
        }
        inst.refresh();
        let start_time = inst.start_time;
        let (model, mut log) = inst.split();
        if let Err(e) = model.exit_initialization(start_time, &mut log) {
            return inst.model_error(F, &e);
        }
        inst.last_successful_time = start_time;
        inst.state = match &inst.model_exchange {
            None => State::StepComplete,
            Some(hooks) => {
                if let Err(e) = (hooks.check)(&inst.model) {
                    return inst.model_error(F, &e);
                }
                inst.dirty = true;
                State::EventMode
            }
        };
        Fmi2Status::Ok
    })
}

/// # Safety
/// `c` as the standard specifies.
pub unsafe fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, "fmi2Terminate", mask::TERMINATE, |inst| {
        inst.state = State::Terminated;
        Fmi2Status::Ok
    })
}

/// fmi2Reset: back to the state right after fmi2Instantiate, every variable at its start value.
///
/// # Safety
/// `c` as the standard specifies.
pub unsafe fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, "fmi2Reset", mask::FREE_INSTANCE, |inst| {
        inst.model = M::new();
        inst.state = State::Instantiated;
        inst.start_time = 0.0;
        inst.last_successful_time = 0.0;
        inst.dirty = true;
        Fmi2Status::Ok
    })
}

/// fmi2DoStep. Allocation-free on the success path.
///
/// # Safety
/// `c` as the standard specifies.
pub unsafe fn do_step<M: Model>(
    c: Fmi2Component,
    t: f64,
    h: f64,
    _no_set_prior: Fmi2Boolean,
) -> Fmi2Status {
    const F: &str = "fmi2DoStep";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, F, mask::DO_STEP, |inst| {
        if let Some(why) = refuse_step(t, h, inst.last_successful_time, "fmi2SetFMUstate") {
            return inst.fail(F, Fmi2Status::Error, &why);
        }
        let (model, mut log) = inst.split();
        match model.do_step(t, h, &mut log) {
            Ok(()) => {
                inst.last_successful_time = t + h;
                Fmi2Status::Ok
            }
            Err(e) => {
                let status = inst.model_error(F, &e);
                if status == Fmi2Status::Discard {
                    inst.state = State::StepFailed;
                }
                status
            }
        }
    })
}

/// The status inquiries: only the last successful time and the terminated flag are known;
/// other kinds answer fmi2Discard ("not available"), as the standard says. `write` stores the
/// answer and says whether there is one.
fn status_query<M: Model>(
    instance: Option<&mut Instance<M>>,
    kind: Fmi2StatusKind,
    function: &'static str,
    write: impl FnOnce(&Instance<M>, Fmi2StatusKind) -> bool,
) -> Fmi2Status {
    run(instance, function, mask::GET_STATUS, |inst| {
        if write(inst, kind) {
            Fmi2Status::Ok
        } else {
            inst.fail(
                function,
                Fmi2Status::Discard,
                &format!(
                    "status kind {kind} is not available: fmi2DoStep never returns fmi2Pending"
                ),
            )
        }
    })
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_real_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut f64,
) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    status_query(instance, kind, "fmi2GetRealStatus", |inst, kind| {
        // SAFETY: `value` is null or points to an fmi2Real the master owns.
        let slot = unsafe { value.as_mut() };
        match slot {
            Some(slot) if kind == FMI2_LAST_SUCCESSFUL_TIME => {
                *slot = inst.last_successful_time;
                true
            }
            _ => false,
        }
    })
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    status_query(instance, kind, "fmi2GetBooleanStatus", |_, kind| {
        // SAFETY: `value` is null or points to an fmi2Boolean the master owns.
        let slot = unsafe { value.as_mut() };
        match slot {
            Some(slot) if kind == FMI2_TERMINATED => {
                // The models never ask the master to end the simulation.
                *slot = FMI2_FALSE;
                true
            }
            _ => false,
        }
    })
}

/// fmi2GetStatus, fmi2GetIntegerStatus, fmi2GetStringStatus: no kind is available.
///
/// # Safety
/// As the standard specifies.
pub unsafe fn get_status_unavailable<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    function: &'static str,
) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    status_query(instance, kind, function, |_, _| false)
}

/// For tests of the layer: the raw instance behind a component.
///
/// # Safety
/// `c` from `instantiate::<M>`, not freed.
#[cfg(feature = "test-support")]
pub unsafe fn instance_ref<'a, M: Model>(c: Fmi2Component) -> Option<&'a Instance<M>> {
    // SAFETY: by the contract above; `as_ref` handles null.
    unsafe { c.cast::<Instance<M>>().as_ref() }
}

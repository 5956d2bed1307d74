//! The FMI 3.0 side of the one instance of `fmi_core::instance`: the standard's description
//! ([`Fmi3`]), its table of the states each function is allowed in ([`mask`]), and the body of
//! each FMI 3.0 function over the core's, with what FMI 3.0 alone has (one instantiate function
//! per interface, the start time at fmi3EnterInitializationMode, fmi3DoStep's out arguments).
//!
//! Every function is `unsafe`: the caller (the `export_fmi3!` entry points) passes pointers from
//! the importer. Each null pointer is checked; each body runs in the core's frame, so a panic
//! becomes fmi3Fatal with a log message instead of unwinding into C.

use crate::Fmi3Model;
use crate::capabilities;
use crate::ffi::*;
use crate::model_exchange::ContinuousModel;
use core::ffi::{CStr, c_char};
use fmi_core::description::BaseType;
use fmi_core::instance::{self as core_instance, Instantiation, ModelExchangeHooks, Standard};
use fmi_core::panics;
use fmi_core::raw::{slice, text};
use fmi_core::{Interface, Status};
use std::path::PathBuf;

mod log;
mod model_exchange;
mod unsupported;
mod values;

pub use model_exchange::*;
pub use unsupported::*;
pub use values::*;

pub use log::Callbacks;
pub(crate) use log::emit;

pub use fmi_core::State;

/// FMI 3.0, as the core's instance sees it.
pub enum Fmi3 {}

impl Standard for Fmi3 {
    type Callbacks = Callbacks;
    // Where fmi3GetFMUState is allowed: every state but Fatal.
    const STATES: u16 = mask::ANY;
    const FMU_STATE: &'static str = "FMUState";
    const SET_FMU_STATE: &'static str = "fmi3SetFMUState";
    const NULL_ARRAYS: &'static str = "valueReferences[] or values[] is NULL";
    const TIME_VALUE_REFERENCE: Option<u32> = Some(crate::TIME_VALUE_REFERENCE);
    const EVENT_INDICATOR_VARIABLES: bool = true;

    /// Step Mode after a discarded step.
    fn state_name(state: State) -> &'static str {
        match state {
            State::StepFailed => "StepDiscarded",
            other => other.name(),
        }
    }

    fn type_name(t: BaseType) -> &'static str {
        match t {
            BaseType::Real => "Float64",
            BaseType::Integer => "Int32",
            BaseType::Enumeration(_) => "Enumeration (read and written as Int64)",
            BaseType::Boolean => "Boolean",
        }
    }

    fn emit(callbacks: &Callbacks, _name: &CStr, status: Status, message: &str) {
        emit(
            callbacks.log_message,
            callbacks.environment,
            status,
            message,
        );
    }
}

/// The instance behind an `fmi3Instance`.
pub type Instance<M> = core_instance::Instance<Fmi3, M>;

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
        | StepFailed.bit()
        | Terminated.bit()
        | Error.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit()
        | ClockActivationMode.bit();
    pub const TERMINATE: u16 = StepMode.bit()
        | StepFailed.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit()
        | ClockActivationMode.bit();
    pub const GET: u16 = InitializationMode.bit()
        | StepMode.bit()
        | StepFailed.bit()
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
                "eventModeUsed = true is not supported: {} declares {}",
                M::DESCRIPTION.model_identifier,
                capabilities::HAS_EVENT_MODE
            ))
        } else if n_required_intermediate_variables > 0 {
            Some(format!(
                "{n_required_intermediate_variables} required intermediate variables: this FMU declares {}",
                capabilities::PROVIDES_INTERMEDIATE_UPDATE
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
        let instance = Instance::<M>::new(Instantiation {
            name: &name,
            callbacks: Callbacks {
                log_message: r.log_message,
                environment: r.environment,
            },
            logging_on: r.logging_on != 0,
            interface,
            token: own,
            model_exchange,
            resource_dir: resource_dir.filter(|p| !p.is_empty()).map(PathBuf::from),
        });
        instance.log(
            Status::Ok,
            &format!("{f}: instantiated {}", instance.name().to_string_lossy()),
        );
        instance.into_raw()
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
    let hooks = ModelExchangeHooks {
        update_outputs: M::update_outputs,
        check: M::check_model_exchange,
    };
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
/// `c` is null or from an fmi3Instantiate function of `M`, not yet freed.
pub unsafe fn free_instance<M: Fmi3Model>(c: Fmi3Instance) {
    // SAFETY: by the contract above.
    unsafe { core_instance::free::<Fmi3, M>(c) }
}

/// fmi3SetDebugLogging: unknown category names are ignored with a warning.
///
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
    let instance = unsafe { core_instance::instance_mut::<Fmi3, M>(c) };
    core_instance::run(instance, F, mask::ANY, |inst| {
        if n_categories > 0 && categories.is_null() {
            return inst.fail(F, Status::Error, "categories[] is NULL");
        }
        // SAFETY: the importer passes `n_categories` strings (checked non-null above if any).
        let pointers = unsafe { slice(categories, n_categories) };
        let names: Vec<String> = pointers
            .iter()
            // SAFETY: each category is null or a NUL-terminated string (the standard).
            .map(|&p| unsafe { text(p) }.unwrap_or_default())
            .collect();
        let unknown = inst.set_debug_logging(logging_on != 0, &names, false);
        if unknown.is_empty() {
            return Status::Ok;
        }
        let message = core_instance::unknown_categories_message(&unknown);
        inst.fail(F, Status::Warning, &format!("{message}; they are ignored"))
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
    let instance = unsafe { core_instance::instance_mut::<Fmi3, M>(c) };
    core_instance::run(instance, F, mask::INSTANTIATED, |inst| {
        match inst.set_start_time(F, start_time) {
            Ok(()) => inst.enter_initialization_mode(),
            Err(status) => status,
        }
    })
}

/// fmi3DoStep. Allocation-free on the success path. A discarded step leaves the instance in
/// Step Mode after a discard (the core's `StepFailed`) and asks the importer to stop
/// (`terminateSimulation`), as a failed step of the FMI 2.0 layer does; fmi3SetFMUState or
/// fmi3Reset take it back.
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
    let instance = unsafe { core_instance::instance_mut::<Fmi3, M>(c) };
    core_instance::run(instance, F, mask::STEP_MODE, |inst| {
        if event_handling_needed.is_null()
            || terminate_simulation.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return inst.fail(
                F,
                Status::Error,
                "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime is NULL",
            );
        }
        let status = inst.do_step(F, t, h);
        // SAFETY: both checked non-null above; the importer's out pointers are valid for
        // writing (this function's contract).
        unsafe {
            *last_successful_time = inst.time();
            *terminate_simulation = status == Status::Discard;
        }
        status
    })
}

/// The instance behind `c`, for reading (tests and tools), or `None` for null.
///
/// # Safety
/// `c` null or from an fmi3Instantiate function of `M`, not freed.
pub unsafe fn instance_ref<'a, M: Fmi3Model>(c: Fmi3Instance) -> Option<&'a Instance<M>> {
    // SAFETY: by the contract above.
    unsafe { core_instance::instance_ref::<Fmi3, M>(c) }
}

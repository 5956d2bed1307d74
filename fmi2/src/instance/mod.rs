//! The FMI 2.0 side of the one instance of `fmi_core::instance`: the standard's description
//! ([`Fmi2`]), its table of the states each function is allowed in ([`mask`]), and the body of
//! each FMI 2.0 function over the core's, with what FMI 2.0 alone has (fmi2Instantiate's one
//! entry for both interfaces, fmi2SetupExperiment, the status inquiries).
//!
//! Every entry point is an `unsafe fn` because the master passes raw pointers; `unsafe` blocks
//! cover only the pointer operations. Each body runs in the core's frame, so a panic becomes
//! fmi2Fatal with a log message instead of unwinding into C.

pub mod log;
pub mod model_exchange;
pub mod unsupported;
pub mod values;

pub use model_exchange::*;
pub use unsupported::*;
pub use values::*;

use crate::ffi::*;
use core::ffi::{CStr, c_char};
use fmi_core::description::BaseType;
use fmi_core::instance::{self as core_instance, Instantiation, ModelExchangeHooks, Standard};
use fmi_core::model::Model;
use fmi_core::panics;
use fmi_core::raw::{slice, text};
use fmi_core::resource::file_uri_to_path;
use fmi_core::{Interface, Status};
use log::emit;
use std::ffi::CString;

pub use fmi_core::State;

/// FMI 2.0, as the core's instance sees it.
pub enum Fmi2 {}

impl Standard for Fmi2 {
    type Callbacks = Fmi2CallbackFunctions;
    // Where fmi2GetFMUstate is allowed: every state but Fatal.
    const STATES: u16 = mask::FREE_INSTANCE;
    const FMU_STATE: &'static str = "FMUstate";
    const SET_FMU_STATE: &'static str = "fmi2SetFMUstate";
    const NULL_ARRAYS: &'static str = "vr[] or value[] is NULL";
    const NOT_MODEL_EXCHANGE: Option<&'static str> =
        Some("this instance was instantiated as fmi2CoSimulation, not fmi2ModelExchange");

    /// FMI 2.0 calls Step Mode stepComplete.
    fn state_name(state: State) -> &'static str {
        match state {
            State::StepMode => "StepComplete",
            other => other.name(),
        }
    }

    fn type_name(t: BaseType) -> &'static str {
        match t {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Enumeration(_) => "Enumeration (read and written as Integer)",
            BaseType::Boolean => "Boolean",
        }
    }

    fn emit(callbacks: &Fmi2CallbackFunctions, name: &CStr, status: Status, message: &str) {
        emit(callbacks, name, status.into(), message);
    }
}

/// The instance behind an `fmi2Component`.
pub type Instance<M> = core_instance::Instance<Fmi2, M>;

/// Sets of states in which a function may be called (the standard's table, as the Reference
/// FMUs encode it).
pub mod mask {
    use super::State::*;
    pub const INSTANTIATED: u16 = Instantiated.bit();
    pub const INITIALIZATION_MODE: u16 = InitializationMode.bit();
    pub const STEP_COMPLETE: u16 = StepMode.bit();
    /// Everything but Fatal.
    pub const SET_DEBUG_LOGGING: u16 = Instantiated.bit()
        | InitializationMode.bit()
        | StepMode.bit()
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
        StepMode.bit() | StepFailed.bit() | EventMode.bit() | ContinuousTimeMode.bit();
    pub const GET: u16 = InitializationMode.bit()
        | StepMode.bit()
        | StepFailed.bit()
        | Terminated.bit()
        | Error.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit();
    pub const SET: u16 = Instantiated.bit()
        | InitializationMode.bit()
        | StepMode.bit()
        | EventMode.bit()
        | ContinuousTimeMode.bit();
    pub const SET_REAL_INPUT_DERIVATIVES: u16 = SET;
    pub const GET_REAL_OUTPUT_DERIVATIVES: u16 =
        StepMode.bit() | StepFailed.bit() | Terminated.bit() | Error.bit();
    pub const DO_STEP: u16 = StepMode.bit();
    /// StepInProgress only, which this synchronous layer never enters.
    pub const CANCEL_STEP: u16 = 0;
    pub const GET_STATUS: u16 = StepMode.bit() | StepFailed.bit() | Terminated.bit();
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

/// The core's frame (`fmi_core::instance::run`), answering with the FMI 2.0 status.
#[inline]
fn run<M: Model>(
    instance: Option<&mut Instance<M>>,
    function: &str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Fmi2Status {
    core_instance::run(instance, function, allowed, body).into()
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
pub unsafe fn instantiate_model_exchange<M: fmi_core::model_exchange::ContinuousModel>(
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
        let (interface, model_exchange) = match (fmu_type, hooks) {
            (FMI2_CO_SIMULATION, _) => (Interface::CoSimulation, None),
            (FMI2_MODEL_EXCHANGE, Some(hooks)) => (Interface::ModelExchange, Some(hooks)),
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
        let ignored_location = location
            .as_deref()
            .filter(|l| !l.is_empty() && resource_dir.is_none());
        let instance = Instance::<M>::new(Instantiation {
            name: &name,
            callbacks,
            logging_on: logging_on != FMI2_FALSE,
            interface,
            token: M::GUID,
            model_exchange,
            resource_dir,
        });
        if let Some(location) = ignored_location {
            instance.log(
                Status::Warning,
                &format!("fmi2Instantiate: fmuResourceLocation {location} is not a file URI; it is ignored (this FMU needs no resources)"),
            );
        }
        instance.log(Status::Ok, "fmi2Instantiate: instantiated");
        instance.into_raw()
    });
    result.unwrap_or(core::ptr::null_mut())
}

/// fmi2FreeInstance. Allowed in every state, Fatal included, so that memory is always released.
///
/// # Safety
/// `c` is null or from `instantiate::<M>`, not yet freed.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    // SAFETY: by the contract above.
    unsafe { core_instance::free::<Fmi2, M>(c) }
}

/// fmi2SetDebugLogging: an unknown category name is refused with the list of the declared ones,
/// and nothing changes.
///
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
    let instance = unsafe { core_instance::instance_mut::<Fmi2, M>(c) };
    run(instance, F, mask::SET_DEBUG_LOGGING, |inst| {
        if n_categories > 0 && categories.is_null() {
            return inst.fail(F, Status::Error, "categories[] is NULL");
        }
        // SAFETY: the master passes `n_categories` strings (checked non-null above if any).
        let pointers = unsafe { slice(categories, n_categories) };
        let mut names = Vec::with_capacity(pointers.len());
        for (i, &p) in pointers.iter().enumerate() {
            // SAFETY: each category is null or a NUL-terminated string.
            match unsafe { text(p) } {
                Some(name) => names.push(name),
                None => {
                    return inst.fail(F, Status::Error, &format!("categories[{i}] is NULL"));
                }
            }
        }
        let unknown = inst.set_debug_logging(logging_on != FMI2_FALSE, &names, true);
        if unknown.is_empty() {
            Status::Ok
        } else {
            let message = core_instance::unknown_categories_message(&unknown);
            inst.fail(F, Status::Error, &message)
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
    let set = |inst: &mut Instance<M>| inst.set_start_time(F, start_time).err();
    // SAFETY: `c` as the standard specifies (this function's contract).
    let status =
        unsafe { core_instance::call(c, F, mask::INSTANTIATED, |i| set(i).unwrap_or(Status::Ok)) };
    status.into()
}

/// The status inquiries: only the last successful time and the terminated flag are known;
/// other kinds answer fmi2Discard ("not available"), as the standard says. `write` stores the
/// answer and says whether there is one.
///
/// # Safety
/// `c` as the standard specifies.
unsafe fn status_query<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    function: &'static str,
    write: impl FnOnce(&Instance<M>, Fmi2StatusKind) -> bool,
) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { core_instance::instance_mut::<Fmi2, M>(c) };
    run(instance, function, mask::GET_STATUS, |inst| {
        if write(inst, kind) {
            Status::Ok
        } else {
            inst.fail(
                function,
                Status::Discard,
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
    let write = |inst: &Instance<M>, kind| {
        // SAFETY: `value` is null or points to an fmi2Real the master owns.
        let slot = unsafe { value.as_mut() };
        match slot {
            Some(slot) if kind == FMI2_LAST_SUCCESSFUL_TIME => {
                *slot = inst.time();
                true
            }
            _ => false,
        }
    };
    // SAFETY: `c` as the standard specifies (this function's contract).
    unsafe { status_query(c, kind, "fmi2GetRealStatus", write) }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    let write = |_: &Instance<M>, kind| {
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
    };
    // SAFETY: `c` as the standard specifies (this function's contract).
    unsafe { status_query(c, kind, "fmi2GetBooleanStatus", write) }
}

/// A status inquiry whose kind is never available (fmi2GetStatus, fmi2GetIntegerStatus,
/// fmi2GetStringStatus), with the standard's signature.
macro_rules! unavailable {
    ($name:ident, $function:literal, $value:ty) => {
        /// # Safety
        /// As the standard specifies.
        pub unsafe fn $name<M: Model>(
            c: Fmi2Component,
            kind: Fmi2StatusKind,
            _value: $value,
        ) -> Fmi2Status {
            // SAFETY: `c` as the standard specifies (this function's contract).
            unsafe { status_query::<M>(c, kind, $function, |_, _| false) }
        }
    };
}

unavailable!(get_status, "fmi2GetStatus", *mut Fmi2Status);
unavailable!(get_integer_status, "fmi2GetIntegerStatus", *mut Fmi2Integer);
unavailable!(get_string_status, "fmi2GetStringStatus", *mut Fmi2String);

/// For tests of the layer: the raw instance behind a component.
///
/// # Safety
/// `c` from `instantiate::<M>`, not freed.
#[cfg(feature = "test-support")]
pub unsafe fn instance_ref<'a, M: Model>(c: Fmi2Component) -> Option<&'a Instance<M>> {
    // SAFETY: by the contract above.
    unsafe { core_instance::instance_ref::<Fmi2, M>(c) }
}

/// For tests of a model on the layer: an instance of `M` in StepComplete, through
/// fmi2Instantiate (Co-Simulation, with `M`'s GUID), fmi2EnterInitializationMode and
/// fmi2ExitInitializationMode; null if any of them fails.
///
/// # Safety
/// `callbacks` as fmi2Instantiate takes them.
#[cfg(feature = "test-support")]
pub unsafe fn in_step_mode<M: Model>(
    callbacks: &Fmi2CallbackFunctions,
    logging_on: bool,
) -> Fmi2Component {
    let Ok(guid) = CString::new(M::GUID) else {
        return core::ptr::null_mut();
    };
    let (on, name) = (Fmi2Boolean::from(logging_on), c"test".as_ptr());
    // SAFETY: every pointer is to a live string or to `callbacks` (this function's contract).
    let c = unsafe {
        instantiate::<M>(
            name,
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            core::ptr::null(),
            callbacks,
            0,
            on,
        )
    };
    let (enter, exit) = ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode");
    // SAFETY: `c` is null or the instance just made.
    let ready = unsafe {
        core_instance::enter_initialization_mode::<Fmi2, M>(c, enter, mask::INSTANTIATED)
            == Status::Ok
            && core_instance::exit_initialization_mode::<Fmi2, M>(
                c,
                exit,
                mask::INITIALIZATION_MODE,
            ) == Status::Ok
    };
    if !ready {
        // SAFETY: `c` is null or the instance just made, not used again.
        unsafe { free_instance::<M>(c) };
        return core::ptr::null_mut();
    }
    c
}

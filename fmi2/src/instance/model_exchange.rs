//! The FMI 2.0 Model Exchange functions, over a [`ContinuousModel`] and the core's bodies
//! (`fmi_core::instance::model_exchange`). The ME modes (Event Mode, Continuous-Time Mode) are
//! states of the one machine; each function names the states it is allowed in. fmi2Instantiate
//! is one entry for both interfaces, so each function here also refuses a Co-Simulation
//! instance.

use super::{Instance, State, component, mask, run};
use crate::ffi::*;
use fmi_core::model_exchange::{Array, ContinuousModel};
use fmi_core::{Interface, Status};

/// The core's frame for a Model Exchange function: a Co-Simulation instance is refused.
///
fn run_model_exchange<M: ContinuousModel>(
    instance: Option<&mut Instance<M>>,
    function: &str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Fmi2Status {
    run(instance, function, allowed, |inst| {
        if inst.interface() != Interface::ModelExchange {
            return inst.fail(
                function,
                Status::Error,
                "this instance was instantiated as fmi2CoSimulation, not fmi2ModelExchange",
            );
        }
        body(inst)
    })
}

/// fmi2EnterEventMode: from Continuous-Time Mode (or again in Event Mode, a no-op).
///
/// # Safety
/// `c` as the standard specifies.
pub unsafe fn enter_event_mode<M: ContinuousModel>(c: Fmi2Component) -> Fmi2Status {
    let (f, allowed) = (
        "fmi2EnterEventMode",
        mask::EVENT_MODE | mask::CONTINUOUS_TIME_MODE,
    );
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run_model_exchange(instance, f, allowed, |i| i.enter_mode(State::EventMode))
}

/// fmi2EnterContinuousTimeMode: from Event Mode.
///
/// # Safety
/// `c` as the standard specifies.
pub unsafe fn enter_continuous_time_mode<M: ContinuousModel>(c: Fmi2Component) -> Fmi2Status {
    let (f, allowed) = ("fmi2EnterContinuousTimeMode", mask::EVENT_MODE);
    let to = State::ContinuousTimeMode;
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run_model_exchange(instance, f, allowed, |i| i.enter_mode(to))
}

/// fmi2NewDiscreteStates: the model's event action; no further event iteration, no time
/// events.
///
/// # Safety
/// `c` as the standard specifies; `info` null or valid.
pub unsafe fn new_discrete_states<M: ContinuousModel>(
    c: Fmi2Component,
    info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    const F: &str = "fmi2NewDiscreteStates";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run_model_exchange(instance, F, mask::EVENT_MODE, |inst| {
        // SAFETY: `info` is null or points to an fmi2EventInfo the master owns.
        let Some(info) = (unsafe { info.as_mut() }) else {
            return inst.fail(F, Status::Error, "fmi2EventInfo* is NULL");
        };
        let changed = inst.update_at_event();
        *info = Fmi2EventInfo {
            values_of_continuous_states_changed: if changed { FMI2_TRUE } else { FMI2_FALSE },
            ..Fmi2EventInfo::default()
        };
        Status::Ok
    })
}

/// fmi2CompletedIntegratorStep: nothing to do; never asks for an event or the end.
///
/// # Safety
/// `c` as the standard specifies; out pointers null or valid.
pub unsafe fn completed_integrator_step<M: ContinuousModel>(
    c: Fmi2Component,
    _no_set_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    const F: &str = "fmi2CompletedIntegratorStep";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run_model_exchange(instance, F, mask::CONTINUOUS_TIME_MODE, |inst| {
        // SAFETY: non-null out pointers from the master are valid for writing.
        match unsafe { (enter_event_mode.as_mut(), terminate_simulation.as_mut()) } {
            (Some(event), Some(terminate)) => {
                *event = FMI2_FALSE;
                *terminate = FMI2_FALSE;
                Status::Ok
            }
            _ => inst.fail(
                F,
                Status::Error,
                "enterEventMode or terminateSimulation is NULL",
            ),
        }
    })
}

/// fmi2SetTime.
///
/// # Safety
/// `c` as the standard specifies.
pub unsafe fn set_time<M: ContinuousModel>(c: Fmi2Component, time: f64) -> Fmi2Status {
    const F: &str = "fmi2SetTime";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run_model_exchange(instance, F, mask::SET_TIME, |i| i.set_model_time(F, time))
}

/// fmi2SetContinuousStates. Non-finite states are refused with fmi2Discard (the solver may
/// retry with a smaller step) and the states are left as they were.
///
/// # Safety
/// `x` valid for `n` elements.
pub unsafe fn set_continuous_states<M: ContinuousModel>(
    c: Fmi2Component,
    x: *const f64,
    n: usize,
) -> Fmi2Status {
    const F: &str = "fmi2SetContinuousStates";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run_model_exchange(instance, F, mask::SET_CONTINUOUS_STATES, |i| {
        // SAFETY: `x` holds `n` elements (this function's contract).
        unsafe { i.set_continuous_states(F, x, n) }
    })
}

/// The body of the functions that fill an array from the model.
///
/// # Safety
/// `c` as the standard specifies; `out` valid for `n` elements.
unsafe fn fill<M: ContinuousModel>(
    c: Fmi2Component,
    function: &'static str,
    allowed: u16,
    array: Array,
    out: *mut f64,
    n: usize,
) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (the caller's contract).
    let instance = unsafe { component::<M>(c) };
    run_model_exchange(instance, function, allowed, |i| {
        // SAFETY: `out` holds `n` elements (the caller's contract).
        unsafe { i.fill(function, array, out, n) }
    })
}

/// fmi2GetDerivatives.
///
/// # Safety
/// `dx` valid for `n` elements.
pub unsafe fn get_derivatives<M: ContinuousModel>(
    c: Fmi2Component,
    dx: *mut f64,
    n: usize,
) -> Fmi2Status {
    let (f, allowed) = ("fmi2GetDerivatives", mask::GET_CONTINUOUS);
    // SAFETY: as this function's contract says.
    unsafe { fill::<M>(c, f, allowed, Array::Derivatives, dx, n) }
}

/// fmi2GetEventIndicators.
///
/// # Safety
/// `z` valid for `n` elements.
pub unsafe fn get_event_indicators<M: ContinuousModel>(
    c: Fmi2Component,
    z: *mut f64,
    n: usize,
) -> Fmi2Status {
    let (f, allowed) = ("fmi2GetEventIndicators", mask::GET_CONTINUOUS);
    // SAFETY: as this function's contract says.
    unsafe { fill::<M>(c, f, allowed, Array::EventIndicators, z, n) }
}

/// fmi2GetContinuousStates.
///
/// # Safety
/// `x` valid for `n` elements.
pub unsafe fn get_continuous_states<M: ContinuousModel>(
    c: Fmi2Component,
    x: *mut f64,
    n: usize,
) -> Fmi2Status {
    let (f, allowed) = ("fmi2GetContinuousStates", mask::GET_CONTINUOUS);
    // SAFETY: as this function's contract says.
    unsafe { fill::<M>(c, f, allowed, Array::States, x, n) }
}

/// fmi2GetNominalsOfContinuousStates.
///
/// # Safety
/// `x` valid for `n` elements.
pub unsafe fn get_nominals_of_continuous_states<M: ContinuousModel>(
    c: Fmi2Component,
    x: *mut f64,
    n: usize,
) -> Fmi2Status {
    let (f, allowed) = ("fmi2GetNominalsOfContinuousStates", mask::GET_NOMINALS);
    // SAFETY: as this function's contract says.
    unsafe { fill::<M>(c, f, allowed, Array::Nominals, x, n) }
}

//! The FMI 3.0 Model Exchange functions, over a `ContinuousModel` and the core's bodies
//! (`fmi_core::instance::model_exchange`): the importer's solver sets time and states and
//! reads derivatives and event indicators.

use super::{State, instance_mut, mask, with_instance};
use crate::Fmi3Model;
use crate::ffi::*;
use crate::model_exchange::{Array, ContinuousModel};
use fmi_core::Status;

/// fmi3EnterEventMode: from Continuous-Time Mode.
///
/// # Safety
/// `c` as for `instance_mut`.
pub unsafe fn enter_event_mode<M: ContinuousModel + Fmi3Model>(c: Fmi3Instance) -> Fmi3Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(
        instance,
        "fmi3EnterEventMode",
        mask::CONTINUOUS_TIME_MODE,
        |inst| inst.enter_mode(State::EventMode),
    )
}

/// fmi3UpdateDiscreteStates: the model's event action; no further event iteration, no time
/// events.
///
/// # Safety
/// `c` as for `instance_mut`; out pointers null or valid.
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
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::EVENT_MODE, |inst| {
        let flags = [
            discrete_states_need_update,
            terminate_simulation,
            nominals_changed,
            values_changed,
            next_event_time_defined,
        ];
        if flags.iter().any(|p| p.is_null()) || next_event_time.is_null() {
            return inst.fail(F, Status::Error, "an out argument is NULL");
        }
        let changed = inst.update_at_event();
        // SAFETY: all six checked non-null just above; the importer's out pointers are valid
        // for writing (this function's contract).
        unsafe {
            *discrete_states_need_update = false;
            *terminate_simulation = false;
            *nominals_changed = false;
            *values_changed = changed;
            *next_event_time_defined = false;
            *next_event_time = 0.0;
        }
        Status::Ok
    })
}

/// # Safety
/// `c` as for `instance_mut`.
pub unsafe fn enter_continuous_time_mode<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
) -> Fmi3Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(
        instance,
        "fmi3EnterContinuousTimeMode",
        mask::EVENT_MODE,
        |inst| inst.enter_mode(State::ContinuousTimeMode),
    )
}

/// fmi3CompletedIntegratorStep: nothing to do (needsCompletedIntegratorStep="false").
///
/// # Safety
/// `c` as for `instance_mut`; out pointers null or valid.
pub unsafe fn completed_integrator_step<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    _no_set_prior: Fmi3BooleanIn,
    enter_event_mode: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3Status {
    const F: &str = "fmi3CompletedIntegratorStep";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::CONTINUOUS_TIME_MODE, |inst| {
        if enter_event_mode.is_null() || terminate_simulation.is_null() {
            return inst.fail(
                F,
                Status::Error,
                "enterEventMode or terminateSimulation is NULL",
            );
        }
        // SAFETY: both checked non-null just above; the importer's out pointers are valid for
        // writing (this function's contract).
        unsafe {
            *enter_event_mode = false;
            *terminate_simulation = false;
        }
        Status::Ok
    })
}

/// # Safety
/// `c` as for `instance_mut`.
pub unsafe fn set_time<M: ContinuousModel + Fmi3Model>(c: Fmi3Instance, time: f64) -> Fmi3Status {
    const F: &str = "fmi3SetTime";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::SET_TIME, |i| i.set_model_time(F, time))
}

/// Non-finite states are refused (fmi3Discard: the solver may retry with a smaller step), and
/// the states are left as they were.
///
/// # Safety
/// `c` as for `instance_mut`; `x` valid for `n` elements.
pub unsafe fn set_continuous_states<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    x: *const f64,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3SetContinuousStates";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::CONTINUOUS_TIME_MODE, |inst| {
        // SAFETY: `x` holds `n` elements (this function's contract).
        unsafe { inst.set_continuous_states(F, x, n) }
    })
}

/// The body of the functions that fill an array from the model: derivatives, event indicators,
/// states, nominals. A non-finite result is fmi3Error with the element named, never a silent NaN.
///
/// # Safety
/// `c` as for `instance_mut`; `out` valid for `n` elements.
unsafe fn fill<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    function: &'static str,
    allowed: u16,
    array: Array,
    out: *mut f64,
    n: usize,
) -> Fmi3Status {
    // SAFETY: `c` as the standard specifies (the caller's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, function, allowed, |inst| {
        // SAFETY: `out` holds `n` elements (the caller's contract).
        unsafe { inst.fill(function, array, out, n) }
    })
}

/// # Safety
/// `dx` valid for `n` elements.
pub unsafe fn get_continuous_state_derivatives<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    dx: *mut f64,
    n: usize,
) -> Fmi3Status {
    let (f, allowed) = ("fmi3GetContinuousStateDerivatives", mask::GET_CONTINUOUS);
    // SAFETY: `c` and the array as this function's contract says.
    unsafe { fill::<M>(c, f, allowed, Array::Derivatives, dx, n) }
}

/// # Safety
/// `z` valid for `n` elements.
pub unsafe fn get_event_indicators<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    z: *mut f64,
    n: usize,
) -> Fmi3Status {
    let (f, allowed) = ("fmi3GetEventIndicators", mask::GET_CONTINUOUS);
    // SAFETY: `c` and the array as this function's contract says.
    unsafe { fill::<M>(c, f, allowed, Array::EventIndicators, z, n) }
}

/// # Safety
/// `x` valid for `n` elements.
pub unsafe fn get_continuous_states<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    x: *mut f64,
    n: usize,
) -> Fmi3Status {
    let (f, allowed) = ("fmi3GetContinuousStates", mask::GET_CONTINUOUS);
    // SAFETY: `c` and the array as this function's contract says.
    unsafe { fill::<M>(c, f, allowed, Array::States, x, n) }
}

/// # Safety
/// `nominals` valid for `n` elements.
pub unsafe fn get_nominals_of_continuous_states<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    nominals: *mut f64,
    n: usize,
) -> Fmi3Status {
    let (f, allowed) = ("fmi3GetNominalsOfContinuousStates", mask::GET_NOMINALS);
    // SAFETY: `c` and the array as this function's contract says.
    unsafe { fill::<M>(c, f, allowed, Array::Nominals, nominals, n) }
}

/// fmi3GetNumberOfContinuousStates / fmi3GetNumberOfEventIndicators.
///
/// # Safety
/// `c` as for `instance_mut`; `n` null or valid for writing.
pub unsafe fn get_number_of<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    function: &'static str,
    n: *mut usize,
    count: usize,
) -> Fmi3Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, function, mask::ANY, |inst| {
        if n.is_null() {
            return inst.fail(function, Status::Error, "the out argument is NULL");
        }
        // SAFETY: checked non-null just above; the importer's out pointer is valid for writing.
        unsafe { *n = count };
        Status::Ok
    })
}

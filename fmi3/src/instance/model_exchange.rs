//! The FMI 3.0 Model Exchange functions, over a `ContinuousModel`: the importer's solver sets
//! time and states and reads derivatives and event indicators.

use super::{Instance, State, mask, slice, slice_mut, with_instance};
use crate::Fmi3Model;
use crate::ffi::*;
use crate::model_exchange::{Array, ContinuousModel, refuse_states};

/// The number of states or event indicators an array must hold, checked.
fn check_length<M: ContinuousModel + Fmi3Model>(
    inst: &Instance<M>,
    function: &str,
    array: Array,
    null: bool,
    n: usize,
) -> Result<(), Fmi3Status> {
    match array.length_error::<M>(null, n) {
        Some(message) => Err(inst.fail(function, Fmi3Status::Error, &message)),
        None => Ok(()),
    }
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
            if let Err(status) = check_length(inst, F, Array::States, x.is_null(), n) {
                return status;
            }
            let values = slice(x, n);
            if let Some(message) = refuse_states::<M>(values) {
                return inst.fail(F, Fmi3Status::Discard, &message);
            }
            inst.model.set_continuous_states(values);
            inst.outputs_stale = true;
            Fmi3Status::Ok
        })
    }
}

/// The body of the functions that fill an array from the model: derivatives, event indicators,
/// states, nominals. A non-finite result is fmi3Error with the element named, never a silent NaN.
///
/// # Safety
/// `c` as for `with_instance`; `out` valid for `n` elements.
unsafe fn fill<M: ContinuousModel + Fmi3Model>(
    c: Fmi3Instance,
    function: &'static str,
    allowed: u16,
    array: Array,
    out: *mut f64,
    n: usize,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, function, allowed, |inst| {
            if let Err(status) = check_length(inst, function, array, out.is_null(), n) {
                return status;
            }
            inst.refresh();
            match array.fill(&inst.model, inst.time, slice_mut(out, n)) {
                Some(message) => inst.fail(function, Fmi3Status::Error, &message),
                None => Fmi3Status::Ok,
            }
        })
    }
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

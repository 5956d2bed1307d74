//! The FMI 2.0 Model Exchange functions, over a [`ContinuousModel`]: the importer's solver sets
//! time and states and reads derivatives and event indicators. The ME modes (Event Mode,
//! Continuous-Time Mode) are states of the one machine in `instance`; each function names the
//! states it is allowed in. The hot calls (SetTime, SetContinuousStates, GetDerivatives,
//! GetEventIndicators) do not allocate on their success path.

use super::{Instance, State, component, mask, run, slice, slice_mut};
use crate::ffi::*;
use crate::model_exchange::{Array, ContinuousModel, refuse_states};
use crate::text::Num;

/// Refuses a call on an instance that was not instantiated as fmi2ModelExchange.
fn require_model_exchange<M: ContinuousModel>(
    inst: &Instance<M>,
    function: &str,
) -> Result<(), Fmi2Status> {
    if inst.model_exchange.is_none() {
        return Err(inst.fail(
            function,
            Fmi2Status::Error,
            "this instance was instantiated as fmi2CoSimulation, not fmi2ModelExchange",
        ));
    }
    Ok(())
}

/// The number of states or event indicators an array must hold, checked.
fn check_length<M: ContinuousModel>(
    inst: &Instance<M>,
    function: &str,
    array: Array,
    null: bool,
    n: usize,
) -> Result<(), Fmi2Status> {
    require_model_exchange(inst, function)?;
    match array.length_error::<M>(null, n) {
        Some(message) => Err(inst.fail(function, Fmi2Status::Error, &message)),
        None => Ok(()),
    }
}

/// A transition between the ME modes.
fn transition<M: ContinuousModel>(
    c: Fmi2Component,
    function: &'static str,
    allowed: u16,
    to: State,
) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (the caller's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, function, allowed, |inst| {
        if let Err(status) = require_model_exchange(inst, function) {
            return status;
        }
        inst.state = to;
        Fmi2Status::Ok
    })
}

/// fmi2EnterEventMode: from Continuous-Time Mode (or again in Event Mode, a no-op).
///
/// # Safety
/// `c` as the standard specifies.
pub unsafe fn enter_event_mode<M: ContinuousModel>(c: Fmi2Component) -> Fmi2Status {
    transition::<M>(
        c,
        "fmi2EnterEventMode",
        mask::EVENT_MODE | mask::CONTINUOUS_TIME_MODE,
        State::EventMode,
    )
}

/// fmi2EnterContinuousTimeMode: from Event Mode.
///
/// # Safety
/// `c` as the standard specifies.
pub unsafe fn enter_continuous_time_mode<M: ContinuousModel>(c: Fmi2Component) -> Fmi2Status {
    transition::<M>(
        c,
        "fmi2EnterContinuousTimeMode",
        mask::EVENT_MODE,
        State::ContinuousTimeMode,
    )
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
    run(instance, F, mask::EVENT_MODE, |inst| {
        if let Err(status) = require_model_exchange(inst, F) {
            return status;
        }
        // SAFETY: `info` is null or points to an fmi2EventInfo the master owns.
        let Some(info) = (unsafe { info.as_mut() }) else {
            return inst.fail(F, Fmi2Status::Error, "fmi2EventInfo* is NULL");
        };
        let changed = inst.model.update_at_event(inst.last_successful_time);
        inst.dirty = true;
        *info = Fmi2EventInfo {
            values_of_continuous_states_changed: if changed { FMI2_TRUE } else { FMI2_FALSE },
            ..Fmi2EventInfo::default()
        };
        Fmi2Status::Ok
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
    run(instance, F, mask::CONTINUOUS_TIME_MODE, |inst| {
        if let Err(status) = require_model_exchange(inst, F) {
            return status;
        }
        // SAFETY: non-null out pointers from the master are valid for writing.
        match unsafe { (enter_event_mode.as_mut(), terminate_simulation.as_mut()) } {
            (Some(event), Some(terminate)) => {
                *event = FMI2_FALSE;
                *terminate = FMI2_FALSE;
                Fmi2Status::Ok
            }
            _ => inst.fail(
                F,
                Fmi2Status::Error,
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
    run(instance, F, mask::SET_TIME, |inst| {
        if let Err(status) = require_model_exchange(inst, F) {
            return status;
        }
        if !time.is_finite() {
            return inst.fail(
                F,
                Fmi2Status::Error,
                &format!("time = {} is not a finite number", Num(time)),
            );
        }
        inst.last_successful_time = time;
        inst.dirty = true;
        Fmi2Status::Ok
    })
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
    run(instance, F, mask::SET_CONTINUOUS_STATES, |inst| {
        if let Err(status) = check_length(inst, F, Array::States, x.is_null(), n) {
            return status;
        }
        // SAFETY: `x` holds `n` elements (this function's contract), checked non-null.
        let values = unsafe { slice(x, n) };
        if let Some(message) = refuse_states::<M>(values) {
            return inst.fail(F, Fmi2Status::Discard, &message);
        }
        inst.model.set_continuous_states(values);
        inst.dirty = true;
        Fmi2Status::Ok
    })
}

/// The body of the functions that fill an array from the model. A non-finite result is
/// fmi2Error with the element named, never a silent NaN.
fn fill<M: ContinuousModel>(
    c: Fmi2Component,
    function: &'static str,
    allowed: u16,
    array: Array,
    out: *mut f64,
    n: usize,
) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (the caller's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, function, allowed, |inst| {
        if let Err(status) = check_length(inst, function, array, out.is_null(), n) {
            return status;
        }
        inst.refresh();
        // SAFETY: `out` holds `n` elements (the caller's contract), checked non-null.
        let values = unsafe { slice_mut(out, n) };
        match array.fill(&inst.model, inst.last_successful_time, values) {
            Some(message) => inst.fail(function, Fmi2Status::Error, &message),
            None => Fmi2Status::Ok,
        }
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
    fill::<M>(c, f, allowed, Array::Derivatives, dx, n)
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
    fill::<M>(c, f, allowed, Array::EventIndicators, z, n)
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
    fill::<M>(c, f, allowed, Array::States, x, n)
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
    fill::<M>(c, f, allowed, Array::Nominals, x, n)
}

//! The FMI 3.0 Model Exchange functions of its own signatures, over a `ContinuousModel`; the
//! others are the core's bodies (`fmi_core::instance::model_exchange`), forwarded by
//! `export_fmi3!`.

use super::{Fmi3, mask};
use crate::Fmi3Model;
use crate::ffi::*;
use crate::model_exchange::ContinuousModel;
use fmi_core::Status;
use fmi_core::instance as core_instance;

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
    let instance = unsafe { core_instance::instance_mut::<Fmi3, M>(c) };
    core_instance::run(instance, F, mask::EVENT_MODE, |inst| {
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
    let instance = unsafe { core_instance::instance_mut::<Fmi3, M>(c) };
    core_instance::run(instance, F, mask::CONTINUOUS_TIME_MODE, |inst| {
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
    let instance = unsafe { core_instance::instance_mut::<Fmi3, M>(c) };
    core_instance::run(instance, function, mask::ANY, |inst| {
        if n.is_null() {
            return inst.fail(function, Status::Error, "the out argument is NULL");
        }
        // SAFETY: checked non-null just above; the importer's out pointer is valid for writing.
        unsafe { *n = count };
        Status::Ok
    })
}

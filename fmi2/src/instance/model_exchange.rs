//! The FMI 2.0 Model Exchange functions of its own signatures, over a [`ContinuousModel`]; the
//! others are the core's bodies (`fmi_core::instance::model_exchange`), forwarded by
//! `export_fmi2!`. fmi2Instantiate is one entry for both interfaces, so each function also
//! refuses a Co-Simulation instance (`Fmi2::NOT_MODEL_EXCHANGE`).

use super::{Fmi2, Instance, mask};
use crate::ffi::*;
use fmi_core::Status;
use fmi_core::instance::model_exchange::call_model_exchange;
use fmi_core::model_exchange::ContinuousModel;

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
    let body = |inst: &mut Instance<M>| {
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
    };
    // SAFETY: `c` as the standard specifies (this function's contract).
    unsafe { call_model_exchange::<Fmi2, M>(c, F, mask::EVENT_MODE, body) }.into()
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
    let body = |inst: &mut Instance<M>| {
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
    };
    // SAFETY: `c` as the standard specifies (this function's contract).
    unsafe { call_model_exchange::<Fmi2, M>(c, F, mask::CONTINUOUS_TIME_MODE, body) }.into()
}

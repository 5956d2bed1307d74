//! The functions whose capability the layer declares absent (`capabilities`, the declaration
//! the XML is written from): each call says why it is refused, with the attribute.

use super::{Fmi2, mask, run};
use crate::capabilities::{
    CAN_INTERPOLATE_INPUTS, MAX_OUTPUT_DERIVATIVE_ORDER, PROVIDES_DIRECTIONAL_DERIVATIVE,
};
use crate::ffi::*;
use fmi_core::Status;
use fmi_core::instance as core_instance;
use fmi_core::model::Model;

/// One refused capability: the call is checked against the state machine, then refused with
/// `why`.
///
/// # Safety
/// `c` as the standard specifies.
pub unsafe fn unsupported<M: Model>(
    c: Fmi2Component,
    function: &'static str,
    allowed: u16,
    why: &str,
) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    unsafe { core_instance::unsupported::<Fmi2, M>(c, function, allowed, why) }.into()
}

/// # Safety
/// `c` as the standard specifies.
pub unsafe fn get_directional_derivative<M: Model>(
    c: Fmi2Component,
    _unknown: *const Fmi2ValueReference,
    _n_unknown: usize,
    _known: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Fmi2Status {
    let why = format!("not supported ({PROVIDES_DIRECTIONAL_DERIVATIVE})");
    // SAFETY: `c` as the standard specifies (this function's contract).
    unsafe { unsupported::<M>(c, "fmi2GetDirectionalDerivative", mask::GET, &why) }
}

/// # Safety
/// `c` as the standard specifies.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *const f64,
) -> Fmi2Status {
    let (f, why) = (
        "fmi2SetRealInputDerivatives",
        format!("not supported ({CAN_INTERPOLATE_INPUTS})"),
    );
    // SAFETY: `c` as the standard specifies (this function's contract).
    unsafe { unsupported::<M>(c, f, mask::SET_REAL_INPUT_DERIVATIVES, &why) }
}

/// # Safety
/// `c` as the standard specifies.
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut f64,
) -> Fmi2Status {
    let (f, why) = (
        "fmi2GetRealOutputDerivatives",
        format!("not supported ({MAX_OUTPUT_DERIVATIVE_ORDER})"),
    );
    // SAFETY: `c` as the standard specifies (this function's contract).
    unsafe { unsupported::<M>(c, f, mask::GET_REAL_OUTPUT_DERIVATIVES, &why) }
}

/// fmi2CancelStep: only allowed while a step is in progress, which never happens here.
///
/// # Safety
/// `c` as the standard specifies.
pub unsafe fn cancel_step<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { core_instance::instance_mut::<Fmi2, M>(c) };
    run(instance, "fmi2CancelStep", mask::CANCEL_STEP, |_| {
        Status::Error
    })
}

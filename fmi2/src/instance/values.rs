//! fmi2Get/Set of Real, Integer and Boolean values: the FMI 2.0 types as the core's get and set
//! bodies read and write them (`fmi_core::instance::values`).

use super::{Fmi2, mask};
use crate::ffi::*;
use fmi_core::instance::values::{self as core_values, ValueType};
use fmi_core::model::Model;

fmi_core::type_names!("fmi2": RealNames = "Real", IntegerNames = "Integer", BooleanNames = "Boolean");

/// fmi2Real.
pub type Real = core_values::Float64<RealNames>;
/// fmi2Integer, also for enumerations.
pub type Integer = core_values::Int32<IntegerNames, true>;
/// fmi2Boolean.
pub type Boolean = core_values::Boolean<BooleanNames, Fmi2Boolean, Fmi2Boolean>;

/// fmi2GetReal, fmi2GetInteger, fmi2GetBoolean.
///
/// # Safety
/// `c` as the standard specifies; `vr` and `value` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn get<M: Model, T: ValueType>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T::Out,
) -> Fmi2Status {
    // SAFETY: as this function's contract says.
    unsafe { core_values::get::<Fmi2, M, T>(c, mask::GET, vr, nvr, value, nvr) }.into()
}

/// fmi2SetReal, fmi2SetInteger, fmi2SetBoolean: every value is checked (settable in this
/// state, finite, in range) before any is written, so a refused call changes nothing.
///
/// # Safety
/// `c` as the standard specifies; `vr` and `value` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn set<M: Model, T: ValueType>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T::In,
) -> Fmi2Status {
    // SAFETY: as this function's contract says.
    unsafe { core_values::set::<Fmi2, M, T>(c, mask::SET, vr, nvr, value, nvr) }.into()
}

/// fmi2GetString and fmi2SetString: these FMUs have no String variables, so every value
/// reference is refused.
///
/// # Safety
/// `c` as the standard specifies; `vr` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn no_strings<M: Model>(
    c: Fmi2Component,
    function: &'static str,
    allowed: u16,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value_null: bool,
) -> Fmi2Status {
    // SAFETY: as this function's contract says.
    unsafe {
        core_values::no_variables_of_type::<Fmi2, M>(
            c, function, "String", allowed, vr, nvr, value_null,
        )
    }
    .into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    let null = value.is_null();
    // SAFETY: as this function's contract says.
    unsafe { no_strings::<M>(c, "fmi2GetString", mask::GET, vr, nvr, null) }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    let null = value.is_null();
    // SAFETY: as this function's contract says.
    unsafe { no_strings::<M>(c, "fmi2SetString", mask::SET, vr, nvr, null) }
}

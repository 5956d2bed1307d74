//! fmi3Get/Set of Float64, Int32, Int64 (enumerations) and Boolean values: the FMI 3.0 types as
//! the core's get and set bodies read and write them (`fmi_core::instance::values`).

use super::{Fmi3, mask};
use crate::Fmi3Model;
use crate::ffi::*;
use fmi_core::instance::values as core_values;

/// The variable types of the FMI 3.0 get/set functions these FMUs have no variables of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Float32,
    Int8,
    UInt8,
    Int16,
    UInt16,
    UInt32,
    UInt64,
    String,
    Binary,
    Clock,
}

/// The get and set functions of the types these FMUs have no variables of (Float32, the other
/// integer widths, String, Binary, Clock): an empty call succeeds, any value reference is
/// refused with its real type named.
///
/// # Safety
/// `c` as for `instance_mut`; `vr` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn no_variables_of_type<M: Fmi3Model>(
    c: Fmi3Instance,
    function: &'static str,
    access: Access,
    setter: bool,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    let allowed = if setter { mask::SET } else { mask::GET };
    let name = format!("{access:?}");
    // SAFETY: as this function's contract says.
    unsafe {
        core_values::no_variables_of_type::<Fmi3, M>(c, function, &name, allowed, vr, nvr, false)
    }
}

fmi_core::type_names!("fmi3": Float64Names = "Float64", Int32Names = "Int32", Int64Names = "Int64", BooleanNames = "Boolean");

/// fmi3Float64, and `time`.
pub type Float64 = core_values::Float64<Float64Names>;
/// fmi3Int32.
pub type Int32 = core_values::Int32<Int32Names, false>;
/// fmi3Int64: the enumerations, whose values are 32-bit in the table.
pub type Int64 = core_values::Int64<Int64Names>;
/// fmi3Boolean: booleans are read as bytes (non-zero is true).
pub type Boolean = core_values::Boolean<BooleanNames, Fmi3Boolean, Fmi3BooleanIn>;

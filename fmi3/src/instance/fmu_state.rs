//! fmi3GetFMUState and its siblings, over the core's FMU states
//! (`fmi_core::instance::fmu_state`), under the instantiation token of the instance's FMU.

use super::{Fmi3, mask};
use crate::Fmi3Model;
use crate::ffi::*;
use fmi_core::instance::fmu_state as core_state;

/// # Safety
/// As the standard specifies.
pub unsafe fn get_fmu_state<M: Fmi3Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::get::<Fmi3, M>(c, "fmi3GetFMUState", mask::ANY, state) }.into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_fmu_state<M: Fmi3Model>(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::set::<Fmi3, M>(c, "fmi3SetFMUState", mask::ANY, state) }.into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn free_fmu_state<M: Fmi3Model>(
    c: Fmi3Instance,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::free::<Fmi3, M>(c, "fmi3FreeFMUState", mask::ANY, state) }.into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn serialized_fmu_state_size<M: Fmi3Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3Status {
    let f = "fmi3SerializedFMUStateSize";
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::serialized_size::<Fmi3, M>(c, f, mask::ANY, state, size) }.into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn serialize_fmu_state<M: Fmi3Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    buffer: *mut Fmi3Byte,
    size: usize,
) -> Fmi3Status {
    let f = "fmi3SerializeFMUState";
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::serialize::<Fmi3, M>(c, f, mask::ANY, state, buffer, size) }.into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn deserialize_fmu_state<M: Fmi3Model>(
    c: Fmi3Instance,
    buffer: *const Fmi3Byte,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    let f = "fmi3DeserializeFMUState";
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::deserialize::<Fmi3, M>(c, f, mask::ANY, buffer, size, state) }.into()
}

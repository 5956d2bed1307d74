//! fmi2Get/Set/FreeFMUstate and fmi2(De)SerializeFMUstate, over the core's FMU states
//! (`fmi_core::instance::fmu_state`).

use super::{Fmi2, mask};
use crate::ffi::*;
use fmi_core::instance::fmu_state as core_state;
use fmi_core::model::Model;

/// # Safety
/// As the standard specifies.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    let f = "fmi2GetFMUstate";
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::get::<Fmi2, M>(c, f, mask::FREE_INSTANCE, state) }.into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    let f = "fmi2SetFMUstate";
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::set::<Fmi2, M>(c, f, mask::FREE_INSTANCE, state) }.into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    let f = "fmi2FreeFMUstate";
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::free::<Fmi2, M>(c, f, mask::ANY, state) }.into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    let f = "fmi2SerializedFMUstateSize";
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::serialized_size::<Fmi2, M>(c, f, mask::FREE_INSTANCE, state, size) }.into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    buffer: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    let (f, buffer) = ("fmi2SerializeFMUstate", buffer.cast::<u8>());
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::serialize::<Fmi2, M>(c, f, mask::FREE_INSTANCE, state, buffer, size) }
        .into()
}

/// # Safety
/// As the standard specifies.
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    buffer: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    let (f, buffer) = ("fmi2DeSerializeFMUstate", buffer.cast::<u8>());
    // SAFETY: as the standard specifies (this function's contract).
    unsafe { core_state::deserialize::<Fmi2, M>(c, f, mask::FREE_INSTANCE, buffer, size, state) }
        .into()
}

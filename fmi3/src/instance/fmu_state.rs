//! FMU state snapshots (fmi3GetFMUState and its siblings) and their serialized form, in the
//! versioned envelope of `fmi2::state`.

use super::{Instance, State, instance_mut, mask, slice, with_instance};
use crate::Fmi3Model;
use crate::ffi::*;
use fmi2::state::{self, Saved, StateError};

/// What fmi3GetFMUState hands out. `token` comes first so that a state of another FMU is
/// recognised before it is used.
#[repr(C)]
pub(super) struct Snapshot<M: Fmi3Model> {
    token: &'static str,
    state: State,
    start_time: f64,
    time: f64,
    model: M,
}

impl<M: Fmi3Model> Instance<M> {
    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            token: self.token(),
            state: self.state,
            start_time: self.start_time,
            time: self.time,
            model: self.model.clone(),
        }
    }
}

/// Serializes a snapshot in the versioned format of `fmi2::state`, under the instantiation
/// token (where FMI 2.0 writes the GUID, so that neither standard's instance accepts the other's
/// state), with the FMI 3.0 state machine's state.
fn serialize<M: Fmi3Model>(s: &Snapshot<M>) -> Vec<u8> {
    let saved = Saved {
        machine: s.state as u8,
        start_time: s.start_time,
        time: s.time,
        model: &s.model,
    };
    state::serialize(s.token, &saved)
}

fn deserialize<M: Fmi3Model>(bytes: &[u8], token: &'static str) -> Result<Snapshot<M>, StateError> {
    let s = state::deserialize::<M>(token, bytes)?;
    let machine = State::from_u8(s.machine).ok_or(StateError::InvalidValue("the FMI state"))?;
    Ok(Snapshot {
        token,
        state: machine,
        start_time: s.start_time,
        time: s.time,
        model: s.model,
    })
}

/// # Safety
/// `state` is null or a pointer from `get_fmu_state::<M>`/`deserialize_fmu_state::<M>`, not yet
/// freed.
unsafe fn snapshot_ref<'a, M: Fmi3Model>(
    state: Fmi3FmuState,
    token: &str,
) -> Option<&'a mut Snapshot<M>> {
    if state.is_null() {
        return None;
    }
    // SAFETY: by the contract above; the token is read first to refuse another FMU's state.
    let snapshot = unsafe { &mut *(state as *mut Snapshot<M>) };
    (snapshot.token == token).then_some(snapshot)
}

/// Stores `snapshot` in `*slot`: over the existing one if `*slot` is a state of this FMU, else
/// in a new allocation that the importer frees with fmi3FreeFMUState.
///
/// # Safety
/// `*slot` as `state` for `snapshot_ref`.
unsafe fn store<M: Fmi3Model>(slot: &mut Fmi3FmuState, snapshot: Snapshot<M>) {
    // SAFETY: by the contract above.
    match unsafe { snapshot_ref::<M>(*slot, snapshot.token) } {
        Some(existing) => *existing = snapshot,
        None => *slot = Box::into_raw(Box::new(snapshot)).cast(),
    }
}

/// The frame of the functions that take an FMU state: the instance frame, and the state must
/// be one of this FMU's.
///
/// # Safety
/// `c` as for `instance_mut`; `state` as for `snapshot_ref`.
unsafe fn with_snapshot<M: Fmi3Model>(
    c: Fmi3Instance,
    function: &'static str,
    state: Fmi3FmuState,
    body: impl FnOnce(&mut Instance<M>, &Snapshot<M>) -> Fmi3Status,
) -> Fmi3Status {
    // SAFETY: `c` as the standard specifies (the caller's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, function, mask::ANY, |inst| {
        // SAFETY: `state` is null or a state this FMU handed out (the caller's contract).
        match unsafe { snapshot_ref::<M>(state, inst.token()) } {
            Some(s) => body(inst, s),
            None => inst.fail(
                function,
                Fmi3Status::Error,
                "FMUState is NULL or not a state of this FMU",
            ),
        }
    })
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_fmu_state<M: Fmi3Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    const F: &str = "fmi3GetFMUState";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::ANY, |inst| {
        // SAFETY: `state` is null or points to the importer's FMU state pointer (this
        // function's contract).
        let Some(slot) = (unsafe { state.as_mut() }) else {
            return inst.fail(F, Fmi3Status::Error, "FMUState is NULL");
        };
        // SAFETY: `*slot` is null or a state this FMU handed out (the contract).
        unsafe { store(slot, inst.snapshot()) };
        Fmi3Status::Ok
    })
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_fmu_state<M: Fmi3Model>(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
    let restore = |inst: &mut Instance<M>, s: &Snapshot<M>| {
        inst.state = s.state;
        inst.start_time = s.start_time;
        inst.time = s.time;
        inst.model = s.model.clone();
        inst.dirty = true;
        inst.outputs_stale = true;
        Fmi3Status::Ok
    };
    // SAFETY: `c` and `state` as the standard specifies (this function's contract).
    unsafe { with_snapshot::<M>(c, "fmi3SetFMUState", state, restore) }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn free_fmu_state<M: Fmi3Model>(
    c: Fmi3Instance,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    const F: &str = "fmi3FreeFMUState";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::ANY, |inst| {
        // SAFETY: `state` is null or points to the importer's FMU state pointer (this
        // function's contract).
        let Some(slot) = (unsafe { state.as_mut() }) else {
            return Fmi3Status::Ok;
        };
        if slot.is_null() {
            return Fmi3Status::Ok;
        }
        // SAFETY: `*slot` is a state this FMU handed out (the contract).
        if unsafe { snapshot_ref::<M>(*slot, inst.token()) }.is_none() {
            return inst.fail(F, Fmi3Status::Error, "FMUState is not a state of this FMU");
        }
        // SAFETY: `*slot` is a snapshot of this FMU (checked just above), allocated by `store`
        // with `Box::into_raw`; the importer gives it up with this call.
        drop(unsafe { Box::from_raw(slot.cast::<Snapshot<M>>()) });
        *slot = core::ptr::null_mut();
        Fmi3Status::Ok
    })
}

/// # Safety
/// As the standard specifies.
pub unsafe fn serialized_fmu_state_size<M: Fmi3Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3Status {
    const F: &str = "fmi3SerializedFMUStateSize";
    let measure = |inst: &mut Instance<M>, s: &Snapshot<M>| {
        // SAFETY: `size` is null or points to a size the importer owns (the contract).
        let Some(size) = (unsafe { size.as_mut() }) else {
            return inst.fail(F, Fmi3Status::Error, "size is NULL");
        };
        *size = serialize(s).len();
        Fmi3Status::Ok
    };
    // SAFETY: `c` and `state` as the standard specifies (this function's contract).
    unsafe { with_snapshot::<M>(c, F, state, measure) }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn serialize_fmu_state<M: Fmi3Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    buffer: *mut Fmi3Byte,
    size: usize,
) -> Fmi3Status {
    const F: &str = "fmi3SerializeFMUState";
    let write = |inst: &mut Instance<M>, s: &Snapshot<M>| {
        let bytes = serialize(s);
        if buffer.is_null() || size < bytes.len() {
            return inst.fail(
                F,
                Fmi3Status::Error,
                &format!(
                    "the buffer holds {size} bytes, the state needs {}",
                    bytes.len()
                ),
            );
        }
        // SAFETY: `buffer` is non-null and holds `size` >= `bytes.len()` bytes (checked just
        // above, the importer's buffer per the contract); `bytes` is a fresh Vec, so the two
        // cannot overlap.
        unsafe { core::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer, bytes.len()) };
        Fmi3Status::Ok
    };
    // SAFETY: `c` and `state` as the standard specifies (this function's contract).
    unsafe { with_snapshot::<M>(c, F, state, write) }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn deserialize_fmu_state<M: Fmi3Model>(
    c: Fmi3Instance,
    buffer: *const Fmi3Byte,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    const F: &str = "fmi3DeserializeFMUState";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, F, mask::ANY, |inst| {
        if state.is_null() || (buffer.is_null() && size > 0) {
            return inst.fail(F, Fmi3Status::Error, "serializedState or FMUState is NULL");
        }
        // SAFETY: `buffer` holds `size` bytes (the contract), checked non-null if `size > 0`.
        let bytes = unsafe { slice(buffer, size) };
        match deserialize::<M>(bytes, inst.token()) {
            Err(e) => inst.fail(
                F,
                Fmi3Status::Error,
                &format!("the serialized state is refused: {e}"),
            ),
            Ok(snapshot) => {
                // SAFETY: `state` is non-null (checked above) and points to the importer's FMU
                // state pointer, which is null or a state this FMU handed out (the contract).
                unsafe { store(&mut *state, snapshot) };
                Fmi3Status::Ok
            }
        }
    })
}

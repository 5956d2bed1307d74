//! FMU states: fmi2Get/Set/FreeFMUstate hand out snapshots of the instance, and
//! fmi2(De)SerializeFMUstate turn them into the byte format of `crate::state`. The byte format
//! (`serialize`, `deserialize`) knows nothing of the FMI 2.0 state machine beyond one byte.

use super::{Instance, State, component, mask, run, slice};
use crate::ffi::*;
use crate::model::{Model, check_table};
use crate::state::{self, Saved, StateError};

/// What fmi2GetFMUstate hands out: a copy of everything that makes up the instance's state.
/// `guid` comes first so that a state of another FMU is recognised before it is used.
#[repr(C)]
pub struct Snapshot<M: Model> {
    guid: &'static str,
    /// The state machine's state, as a byte of the layer that took the snapshot.
    pub machine: u8,
    pub start_time: f64,
    pub last_successful_time: f64,
    pub model: M,
}

impl<M: Model> Snapshot<M> {
    pub fn new(machine: u8, start_time: f64, last_successful_time: f64, model: M) -> Self {
        Snapshot {
            guid: M::GUID,
            machine,
            start_time,
            last_successful_time,
            model,
        }
    }
}

/// Serializes a snapshot in the format of `crate::state`, under this FMU's GUID.
pub fn serialize<M: Model>(s: &Snapshot<M>) -> Vec<u8> {
    let saved = Saved {
        machine: s.machine,
        start_time: s.start_time,
        time: s.last_successful_time,
        model: &s.model,
    };
    state::serialize(M::GUID, &saved)
}

/// Reads what `serialize` wrote, refusing truncated, foreign, corrupted and newer buffers.
pub fn deserialize<M: Model>(bytes: &[u8]) -> Result<Snapshot<M>, StateError> {
    let s = state::deserialize::<M>(M::GUID, bytes)?;
    Ok(Snapshot::new(s.machine, s.start_time, s.time, s.model))
}

impl<M: Model> Instance<M> {
    fn snapshot(&self) -> Snapshot<M> {
        Snapshot::new(
            self.state as u8,
            self.start_time,
            self.last_successful_time,
            self.model.clone(),
        )
    }
}

/// The snapshot behind an FMU state pointer, if it is one of this FMU.
///
/// # Safety
/// `state` is null or a pointer from `get_fmu_state::<M>`/`de_serialize_fmu_state::<M>` that
/// was not freed.
unsafe fn snapshot_ref<'a, M: Model>(state: Fmi2FmuState) -> Option<&'a mut Snapshot<M>> {
    // SAFETY: by the contract above; the guid is read first to refuse another FMU's state.
    let snapshot = unsafe { state.cast::<Snapshot<M>>().as_mut() }?;
    (snapshot.guid == M::GUID).then_some(snapshot)
}

/// The snapshot behind `state`, or the logged refusal of `function`.
///
/// # Safety
/// As for `snapshot_ref`.
unsafe fn own_snapshot<'a, M: Model>(
    inst: &Instance<M>,
    function: &str,
    state: Fmi2FmuState,
) -> Result<&'a mut Snapshot<M>, Fmi2Status> {
    // SAFETY: by the contract above.
    unsafe { snapshot_ref::<M>(state) }.ok_or_else(|| {
        inst.fail(
            function,
            Fmi2Status::Error,
            "FMUstate is NULL or not a state of this FMU",
        )
    })
}

/// Stores `snapshot` in `*state`: over the existing one if `*state` is a state of this FMU,
/// else in a new allocation that `inst` owns until the master frees it.
///
/// # Safety
/// `state` is non-null and writable; `*state` as for `snapshot_ref`.
unsafe fn store<M: Model>(inst: &mut Instance<M>, state: *mut Fmi2FmuState, snapshot: Snapshot<M>) {
    // SAFETY: by the contract above.
    let existing = unsafe { snapshot_ref::<M>(*state) };
    match existing {
        Some(existing) => *existing = snapshot,
        None => {
            let new: Fmi2FmuState = Box::into_raw(Box::new(snapshot)).cast();
            inst.states.push(new);
            // SAFETY: `state` is writable (contract above).
            unsafe { *state = new };
        }
    }
}

impl<M: Model> Instance<M> {
    /// A deserialized state passes the same checks as a parameter set at
    /// fmi2ExitInitializationMode, and every other value is finite and in range: nothing the
    /// master can restore leads to a panic or a NaN later.
    fn check_restored(&self, s: &Snapshot<M>) -> Result<(), String> {
        if State::from_u8(s.machine).is_none() {
            return Err(format!(
                "the FMI state {} is not one of this layer",
                s.machine
            ));
        }
        if !(s.start_time.is_finite() && s.last_successful_time.is_finite()) {
            return Err("its start time or last successful time is not finite".to_string());
        }
        check_table(M::DESCRIPTION, s.model.values(), true)
            .and_then(|()| s.model.check_parameters())
            .map_err(|e| e.message)
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, F, mask::FREE_INSTANCE, |inst| {
        if state.is_null() {
            return inst.fail(F, Fmi2Status::Error, "FMUstate is NULL");
        }
        // SAFETY: `state` is non-null; `*state` is null or a state of this FMU (the contract).
        unsafe { store(inst, state, inst.snapshot()) };
        Fmi2Status::Ok
    })
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, F, mask::FREE_INSTANCE, |inst| {
        // SAFETY: `state` is null or a state the master got from this FMU (the contract).
        let s = match unsafe { own_snapshot(inst, F, state) } {
            Ok(s) => s,
            Err(status) => return status,
        };
        let Some(machine) = State::from_u8(s.machine) else {
            return inst.fail(
                F,
                Fmi2Status::Error,
                "the FMUstate has an invalid FMI state",
            );
        };
        let model_exchange_state = matches!(machine, State::EventMode | State::ContinuousTimeMode);
        let co_simulation_state = matches!(machine, State::StepComplete | State::StepFailed);
        if (model_exchange_state && inst.model_exchange.is_none())
            || (co_simulation_state && inst.model_exchange.is_some())
        {
            return inst.fail(
                F,
                Fmi2Status::Error,
                &format!(
                    "the FMUstate was taken in state {machine:?}, which an instance of the other interface (Co-Simulation or Model Exchange) has"
                ),
            );
        }
        inst.state = machine;
        // The restored time is where the next fmi2DoStep must start.
        inst.start_time = s.start_time;
        inst.last_successful_time = s.last_successful_time;
        inst.model = s.model.clone();
        inst.dirty = true;
        Fmi2Status::Ok
    })
}

/// # Safety
/// As the standard specifies.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, F, mask::ANY, |inst| {
        // SAFETY: `state` is null or points to the master's FMU state pointer (the contract).
        let Some(slot) = (unsafe { state.as_mut() }) else {
            return Fmi2Status::Ok;
        };
        if slot.is_null() {
            return Fmi2Status::Ok;
        }
        let Some(position) = inst.states.iter().position(|p| p == slot) else {
            return inst.fail(
                F,
                Fmi2Status::Error,
                "FMUstate was not allocated by this instance (free it with the instance that made it)",
            );
        };
        let owned = inst.states.swap_remove(position);
        // SAFETY: a state this instance allocated in `store` as a Box and has not freed.
        drop(unsafe { Box::from_raw(owned.cast::<Snapshot<M>>()) });
        *slot = core::ptr::null_mut();
        Fmi2Status::Ok
    })
}

/// # Safety
/// As the standard specifies.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, F, mask::FREE_INSTANCE, |inst| {
        // SAFETY: `state` is null or a state the master got from this FMU (the contract).
        let s = match unsafe { own_snapshot(inst, F, state) } {
            Ok(s) => s,
            Err(status) => return status,
        };
        // SAFETY: `size` is null or points to a size_t the master owns.
        let Some(size) = (unsafe { size.as_mut() }) else {
            return inst.fail(F, Fmi2Status::Error, "size is NULL");
        };
        *size = serialize(s).len();
        Fmi2Status::Ok
    })
}

/// # Safety
/// As the standard specifies.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    buffer: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, F, mask::FREE_INSTANCE, |inst| {
        // SAFETY: `state` is null or a state the master got from this FMU (the contract).
        let s = match unsafe { own_snapshot(inst, F, state) } {
            Ok(s) => s,
            Err(status) => return status,
        };
        let bytes = serialize(s);
        if buffer.is_null() || size < bytes.len() {
            return inst.fail(
                F,
                Fmi2Status::Error,
                &format!(
                    "the buffer holds {size} bytes, the state needs {}",
                    bytes.len()
                ),
            );
        }
        // SAFETY: `buffer` is non-null and holds `size >= bytes.len()` bytes (the contract).
        unsafe { core::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer.cast::<u8>(), bytes.len()) };
        Fmi2Status::Ok
    })
}

/// # Safety
/// As the standard specifies.
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    buffer: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, F, mask::FREE_INSTANCE, |inst| {
        if state.is_null() || (buffer.is_null() && size > 0) {
            return inst.fail(F, Fmi2Status::Error, "serializedState or FMUstate is NULL");
        }
        // SAFETY: `buffer` holds `size` bytes (the contract), checked non-null if size > 0.
        let bytes = unsafe { slice(buffer.cast::<u8>(), size) };
        match deserialize::<M>(bytes) {
            Err(e) => inst.fail(
                F,
                Fmi2Status::Error,
                &format!("the serialized state is refused: {e}"),
            ),
            Ok(snapshot) => {
                if let Err(why) = inst.check_restored(&snapshot) {
                    return inst.fail(
                        F,
                        Fmi2Status::Error,
                        &format!("the serialized state is refused: {why}"),
                    );
                }
                // SAFETY: `state` is non-null; `*state` is null or a state of this FMU.
                unsafe { store(inst, state, snapshot) };
                Fmi2Status::Ok
            }
        }
    })
}

//! FMU states: Get/Set/FreeFMUstate hand out snapshots of the instance, and
//! (De)SerializeFMUstate turn them into the byte format of `crate::state`, under the FMU's
//! identity (FMI 2.0 GUID, FMI 3.0 instantiation token), so that no instance accepts the state
//! of another FMU or of the other standard.

use super::{Instance, Interface, Standard, State, Status, instance_mut, run};
use crate::model::{Clock, Model, check_table};
use crate::raw::slice;
use crate::state::{self, Saved, StateError};
use core::ffi::c_void;

/// What GetFMUstate hands out: a copy of everything that makes up the instance's state.
/// `token` comes first so that a state of another FMU is recognised before it is used.
#[repr(C)]
pub struct Snapshot<M: Model> {
    token: &'static str,
    state: State,
    start_time: f64,
    time: f64,
    model: M,
}

impl<M: Model> Snapshot<M> {
    fn serialize(&self) -> Vec<u8> {
        let saved = Saved {
            machine: self.state as u8,
            start_time: self.start_time,
            time: self.time,
            model: &self.model,
        };
        state::serialize(self.token, &saved)
    }
}

/// Takes back a snapshot that `store` handed out.
///
/// # Safety
/// `state` is a pointer `store` made and nobody freed.
pub(super) unsafe fn reclaim<M: Model>(state: *mut c_void) -> Box<Snapshot<M>> {
    // SAFETY: by the contract above, a Box<Snapshot<M>> turned into a raw pointer.
    unsafe { Box::from_raw(state.cast::<Snapshot<M>>()) }
}

/// The snapshot behind an FMU state pointer, if it is one of the FMU of `token`.
///
/// # Safety
/// `state` is null or a pointer this FMU handed out and the importer did not free.
unsafe fn snapshot_ref<'a, M: Model>(
    state: *mut c_void,
    token: &str,
) -> Option<&'a mut Snapshot<M>> {
    // SAFETY: by the contract above; the token is read first to refuse another FMU's state.
    let snapshot = unsafe { state.cast::<Snapshot<M>>().as_mut() }?;
    (snapshot.token == token).then_some(snapshot)
}

impl<S: Standard, M: Model> Instance<S, M> {
    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            token: self.token,
            state: self.state,
            start_time: self.start_time,
            time: self.time,
            model: self.model.clone(),
        }
    }

    /// The snapshot behind `state`, or the logged refusal of `function`.
    ///
    /// # Safety
    /// As for `snapshot_ref`.
    unsafe fn own_snapshot<'a>(
        &self,
        function: &str,
        state: *mut c_void,
    ) -> Result<&'a mut Snapshot<M>, Status> {
        // SAFETY: by the contract above.
        unsafe { snapshot_ref::<M>(state, self.token) }.ok_or_else(|| {
            self.fail(
                function,
                Status::Error,
                &format!("{} is NULL or not a state of this FMU", S::FMU_STATE),
            )
        })
    }

    /// Stores `snapshot` in `*slot`: over the existing one if `*slot` is a state of this FMU,
    /// else in a new allocation that this instance owns until the importer frees it.
    ///
    /// # Safety
    /// `*slot` as `state` for `snapshot_ref`.
    unsafe fn store(&mut self, slot: &mut *mut c_void, snapshot: Snapshot<M>) {
        // SAFETY: by the contract above.
        match unsafe { snapshot_ref::<M>(*slot, self.token) } {
            Some(existing) => *existing = snapshot,
            None => {
                let new: *mut c_void = Box::into_raw(Box::new(snapshot)).cast();
                self.states.push(new);
                *slot = new;
            }
        }
    }

    /// A restored state is one this instance could have handed out: a checksum proves only
    /// that the bytes were not damaged, not that this FMU wrote them. Taken in a state where
    /// GetFMUstate hands out states (never Fatal), finite times, every variable finite and in
    /// its declared range, the parameters' relations once initialized (before, the importer may
    /// set them in any order), and the model's own state passed its `read_state` (finite) and
    /// its invariants against the state's times (`Model::check_state`).
    fn check_restored(&self, s: &Snapshot<M>) -> Result<(), String> {
        if s.state.bit() & S::STATES == 0 {
            return Err(format!(
                "it was taken in state {}, in which this FMU hands out no states",
                S::state_name(s.state)
            ));
        }
        if !(s.start_time.is_finite() && s.time.is_finite()) {
            return Err("its start time or last successful time is not finite".to_string());
        }
        check_table(M::DESCRIPTION, s.model.values(), true).map_err(|e| e.message)?;
        let initialized = !matches!(s.state, State::Instantiated | State::InitializationMode);
        if initialized {
            s.model.check_relations().map_err(|e| e.message)?;
        }
        let clock = Clock {
            initialized,
            start_time: s.start_time,
            time: s.time,
            scheduled: self.interface == Interface::ScheduledExecution,
        };
        s.model.check_state(&clock).map_err(|e| e.message)?;
        Ok(())
    }
}

/// GetFMUstate into `*state`.
///
/// # Safety
/// `c` as for `instance_mut`; `state` null or the importer's FMU state pointer, which is null
/// or a state this FMU handed out.
pub unsafe fn get<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: `c` as the caller's contract says.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, function, allowed, |inst| {
        // SAFETY: `state` is null or the importer's FMU state pointer (the contract).
        let Some(slot) = (unsafe { state.as_mut() }) else {
            return inst.fail(
                function,
                Status::Error,
                &format!("{} is NULL", S::FMU_STATE),
            );
        };
        let snapshot = inst.snapshot();
        // SAFETY: `*slot` is null or a state this FMU handed out (the contract).
        unsafe { inst.store(slot, snapshot) };
        Status::Ok
    })
}

/// SetFMUstate: the instance as the snapshot `state` holds it.
///
/// # Safety
/// `c` as for `instance_mut`; `state` null or a state this FMU handed out, not freed.
pub unsafe fn set<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    state: *mut c_void,
) -> Status {
    // SAFETY: `c` as the caller's contract says.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, function, allowed, |inst| {
        // SAFETY: `state` is null or a state this FMU handed out (the contract).
        let s = match unsafe { inst.own_snapshot(function, state) } {
            Ok(s) => s,
            Err(status) => return status,
        };
        if let Some(interface) = s.state.interface()
            && interface != inst.interface
        {
            return inst.fail(
                function,
                Status::Error,
                &format!(
                    "the {} was taken in state {}, which an instance of the other interface (Co-Simulation or Model Exchange) has",
                    S::FMU_STATE,
                    S::state_name(s.state)
                ),
            );
        }
        inst.state = s.state;
        // The restored time is where the next step must start.
        inst.start_time = s.start_time;
        inst.time = s.time;
        inst.model = s.model.clone();
        inst.dirty = true;
        Status::Ok
    })
}

/// FreeFMUstate: allowed in every state, so that a state can be freed after Fatal too.
///
/// # Safety
/// `c` as for `instance_mut`; `state` null or the importer's FMU state pointer.
pub unsafe fn free<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: `c` as the caller's contract says.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, function, allowed, |inst| {
        // SAFETY: `state` is null or points to the importer's FMU state pointer.
        let Some(slot) = (unsafe { state.as_mut() }) else {
            return Status::Ok;
        };
        if slot.is_null() {
            return Status::Ok;
        }
        let Some(position) = inst.states.iter().position(|p| p == slot) else {
            return inst.fail(
                function,
                Status::Error,
                &format!(
                    "{} was not allocated by this instance (free it with the instance that made it)",
                    S::FMU_STATE
                ),
            );
        };
        let owned = inst.states.swap_remove(position);
        // SAFETY: a state this instance allocated in `store` and has not freed.
        drop(unsafe { reclaim::<M>(owned) });
        *slot = core::ptr::null_mut();
        Status::Ok
    })
}

/// SerializedFMUstateSize.
///
/// # Safety
/// `c` as for `instance_mut`; `state` as for `set`; `size` null or writable.
pub unsafe fn serialized_size<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    // SAFETY: `c` as the caller's contract says.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, function, allowed, |inst| {
        // SAFETY: `state` is null or a state this FMU handed out (the contract).
        let s = match unsafe { inst.own_snapshot(function, state) } {
            Ok(s) => s,
            Err(status) => return status,
        };
        // SAFETY: `size` is null or points to a size the importer owns.
        let Some(size) = (unsafe { size.as_mut() }) else {
            return inst.fail(function, Status::Error, "size is NULL");
        };
        *size = s.serialize().len();
        Status::Ok
    })
}

/// A standard's byte type in the serialized-state functions (fmi2Byte is C `char`, fmi3Byte
/// `uint8_t`): the bytes are read and written as `u8`.
pub trait Byte: Copy {}
impl Byte for u8 {}
impl Byte for i8 {}

/// SerializeFMUstate into the importer's buffer of `size` bytes.
///
/// # Safety
/// `c` as for `instance_mut`; `state` as for `set`; `buffer` null or valid for `size` bytes.
pub unsafe fn serialize<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    state: *mut c_void,
    buffer: *mut impl Byte,
    size: usize,
) -> Status {
    let buffer = buffer.cast::<u8>();
    // SAFETY: `c` as the caller's contract says.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, function, allowed, |inst| {
        // SAFETY: `state` is null or a state this FMU handed out (the contract).
        let s = match unsafe { inst.own_snapshot(function, state) } {
            Ok(s) => s,
            Err(status) => return status,
        };
        let bytes = s.serialize();
        if buffer.is_null() || size < bytes.len() {
            return inst.fail(
                function,
                Status::Error,
                &format!(
                    "the buffer holds {size} bytes, the state needs {}",
                    bytes.len()
                ),
            );
        }
        // SAFETY: `buffer` is non-null and holds `size >= bytes.len()` bytes (the
        // contract); `bytes` is a fresh Vec, so the two cannot overlap.
        unsafe { core::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer, bytes.len()) };
        Status::Ok
    })
}

/// DeSerializeFMUstate: a new state (or `*state` overwritten) from the importer's bytes,
/// refused if truncated, foreign, corrupted, newer, or not a state this FMU could hand out.
///
/// # Safety
/// `c` as for `instance_mut`; `buffer` null or valid for `size` bytes; `state` as for `get`.
pub unsafe fn deserialize<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    buffer: *const impl Byte,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: `c` as the caller's contract says.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, function, allowed, |inst| {
        // SAFETY: `state` is null or the importer's FMU state pointer (the contract).
        let slot = unsafe { state.as_mut() };
        let (Some(slot), false) = (slot, buffer.is_null() && size > 0) else {
            return inst.fail(
                function,
                Status::Error,
                &format!("serializedState or {} is NULL", S::FMU_STATE),
            );
        };
        // SAFETY: `buffer` holds `size` bytes (the contract), checked non-null if size > 0.
        let bytes = unsafe { slice(buffer.cast::<u8>(), size) };
        let snapshot = match read::<M>(bytes, inst.token) {
            Ok(snapshot) => snapshot,
            Err(e) => {
                return inst.fail(
                    function,
                    Status::Error,
                    &format!("the serialized state is refused: {e}"),
                );
            }
        };
        if let Err(why) = inst.check_restored(&snapshot) {
            return inst.fail(
                function,
                Status::Error,
                &format!("the serialized state is refused: {why}"),
            );
        }
        // SAFETY: `*slot` is null or a state this FMU handed out (the contract).
        unsafe { inst.store(slot, snapshot) };
        Status::Ok
    })
}

/// Reads what `Snapshot::serialize` wrote under `token`.
fn read<M: Model>(bytes: &[u8], token: &'static str) -> Result<Snapshot<M>, StateError> {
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

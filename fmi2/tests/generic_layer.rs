//! The layer with a hand-written model: a panic inside the model becomes fmi2Fatal (nothing
//! unwinds into C), fmi2Discard from a step moves to StepFailed, and a tunable parameter that
//! fails the model's check is refused and restored.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi_test_support::capture::{Captured, as_fmi2_callback, fmi2_logger};
use fmi2::ffi::*;
use fmi2::instance::{self, State};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Net bytes allocated by the current thread: the tests run in parallel threads.
struct PerThread;

thread_local! {
    static NET: Cell<isize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; the counter is a const thread-local Cell that
// never allocates.
unsafe impl GlobalAlloc for PerThread {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = NET.try_with(|n| n.set(n.get() + layout.size() as isize));
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        let _ = NET.try_with(|n| n.set(n.get() - layout.size() as isize));
        // SAFETY: the caller's contract, forwarded.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: PerThread = PerThread;

fmi_core::probe_model!(Probe);
fmi2::export_fmi2!(Probe);

fn instantiate() -> Fmi2Component {
    instantiate_with(&Fmi2CallbackFunctions::without_logger())
}

/// An instance in StepComplete.
fn instantiate_with(callbacks: &Fmi2CallbackFunctions) -> Fmi2Component {
    let c = unsafe { instance::in_step_mode::<Probe>(callbacks, false) };
    assert!(!c.is_null());
    c
}

fn state(c: Fmi2Component) -> State {
    unsafe { instance::instance_ref::<Probe>(c) }
        .unwrap()
        .state()
}

fn set(c: Fmi2Component, vr: u32, x: f64) -> Fmi2Status {
    unsafe { instance::set::<Probe, instance::Real>(c, &vr, 1, &x) }
}

#[test]
fn a_panic_in_the_model_is_fatal_not_an_unwind_and_is_logged_with_its_location() {
    let captured = Captured::default();
    let mut callbacks = Fmi2CallbackFunctions::without_logger();
    // SAFETY: the layer passes no variadic arguments to the logger.
    callbacks.logger = Some(unsafe { as_fmi2_callback(fmi2_logger) });
    callbacks.component_environment = captured.environment();
    let c = instantiate_with(&callbacks);
    let mut saved: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(c, &mut saved) }, Fmi2Status::Ok);
    assert_eq!(set(c, 0, 1.0), Fmi2Status::Ok);
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, 0.1, 1) }, Fmi2Status::Fatal);
    assert_eq!(state(c), State::Fatal);
    let logged = captured.take();
    assert!(
        logged.iter().any(|(s, _, m)| *s == Fmi2Status::Fatal as i32
            && m.contains("the probe was told to panic")
            && m.contains("generic_layer.rs:")),
        "{logged:?}"
    );
    // Nothing but freeing is allowed after fmi2Fatal: the instance and its FMU states.
    assert_eq!(unsafe { fmi2Reset(c) }, Fmi2Status::Error);
    assert_eq!(state(c), State::Fatal);
    assert_eq!(unsafe { fmi2FreeFMUstate(c, &mut saved) }, Fmi2Status::Ok);
    assert!(saved.is_null());
    unsafe { instance::free_instance::<Probe>(c) };
}

#[test]
fn free_instance_frees_the_states_the_master_never_freed() {
    let before = NET.with(Cell::get);
    let c = instantiate();
    let mut states = [std::ptr::null_mut(); 3];
    for s in &mut states {
        assert_eq!(unsafe { fmi2GetFMUstate(c, s) }, Fmi2Status::Ok);
    }
    // One freed by the master, two left for fmi2FreeInstance.
    assert_eq!(
        unsafe { fmi2FreeFMUstate(c, &mut states[0]) },
        Fmi2Status::Ok
    );
    assert!(NET.with(Cell::get) > before);
    unsafe { instance::free_instance::<Probe>(c) };
    assert_eq!(NET.with(Cell::get), before, "bytes still allocated");
}

#[test]
fn a_discarded_step_moves_to_step_failed() {
    let c = instantiate();
    set(c, 0, 2.0);
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, 0.1, 1) }, Fmi2Status::Discard);
    assert_eq!(state(c), State::StepFailed);
    let mut t = 0.0;
    assert_eq!(
        unsafe { instance::get_real_status::<Probe>(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) },
        Fmi2Status::Ok
    );
    assert_eq!(t, 0.0);
    assert_eq!(unsafe { fmi2Terminate(c) }, Fmi2Status::Ok);
    unsafe { instance::free_instance::<Probe>(c) };
}

#[test]
fn a_tunable_parameter_failing_the_check_is_restored() {
    let c = instantiate();
    assert_eq!(set(c, 1, 5.0), Fmi2Status::Ok);
    assert_eq!(set(c, 1, 50.0), Fmi2Status::Error);
    let mut g = 0.0;
    assert_eq!(
        unsafe { instance::get::<Probe, instance::Real>(c, &1, 1, &mut g) },
        Fmi2Status::Ok
    );
    assert_eq!(g, 5.0);
    unsafe { instance::free_instance::<Probe>(c) };
}

/// The Fatal row of the state table: every function but fmi2FreeFMUstate and fmi2FreeInstance
/// is an error, and the instance stays Fatal.
#[test]
fn after_fatal_every_function_but_freeing_is_an_error() {
    let c = instantiate();
    assert_eq!(set(c, 0, 1.0), Fmi2Status::Ok);
    assert_eq!(unsafe { fmi2DoStep(c, 0.0, 0.1, 1) }, Fmi2Status::Fatal);
    let vr = [1u32];
    let mut real = [0.0];
    let mut int = [0];
    let mut status = Fmi2Status::Ok;
    let mut saved: Fmi2FmuState = std::ptr::null_mut();
    let mut size = 0usize;
    let mut byte = [0 as Fmi2Byte; 8];
    let mut t = 0.0;
    let mut b = 0;
    let calls: Vec<(&str, Fmi2Status)> = unsafe {
        vec![
            (
                "SetDebugLogging",
                instance::set_debug_logging::<Probe>(c, 1, 0, std::ptr::null()),
            ),
            (
                "SetupExperiment",
                instance::setup_experiment::<Probe>(c, 0, 0.0, 0.0, 0, 0.0),
            ),
            ("EnterInitializationMode", fmi2EnterInitializationMode(c)),
            ("ExitInitializationMode", fmi2ExitInitializationMode(c)),
            ("Terminate", fmi2Terminate(c)),
            ("Reset", fmi2Reset(c)),
            (
                "GetReal",
                instance::get::<Probe, instance::Real>(c, vr.as_ptr(), 1, real.as_mut_ptr()),
            ),
            (
                "GetInteger",
                instance::get::<Probe, instance::Integer>(c, vr.as_ptr(), 1, int.as_mut_ptr()),
            ),
            (
                "SetReal",
                instance::set::<Probe, instance::Real>(c, vr.as_ptr(), 1, real.as_ptr()),
            ),
            (
                "SetBoolean",
                instance::set::<Probe, instance::Boolean>(c, vr.as_ptr(), 1, int.as_ptr()),
            ),
            ("GetFMUstate", fmi2GetFMUstate(c, &mut saved)),
            ("SetFMUstate", fmi2SetFMUstate(c, saved)),
            (
                "SerializedFMUstateSize",
                fmi2SerializedFMUstateSize(c, saved, &mut size),
            ),
            (
                "SerializeFMUstate",
                fmi2SerializeFMUstate(c, saved, byte.as_mut_ptr(), 8),
            ),
            (
                "DeSerializeFMUstate",
                fmi2DeSerializeFMUstate(c, byte.as_ptr(), 8, &mut saved),
            ),
            (
                "GetDirectionalDerivative",
                instance::get_directional_derivative::<Probe>(
                    c,
                    vr.as_ptr(),
                    0,
                    vr.as_ptr(),
                    0,
                    real.as_ptr(),
                    real.as_mut_ptr(),
                ),
            ),
            (
                "SetRealInputDerivatives",
                instance::set_real_input_derivatives::<Probe>(
                    c,
                    vr.as_ptr(),
                    0,
                    int.as_ptr(),
                    real.as_ptr(),
                ),
            ),
            (
                "GetRealOutputDerivatives",
                instance::get_real_output_derivatives::<Probe>(
                    c,
                    vr.as_ptr(),
                    0,
                    int.as_ptr(),
                    real.as_mut_ptr(),
                ),
            ),
            ("DoStep", fmi2DoStep(c, 0.1, 0.1, 1)),
            ("CancelStep", instance::cancel_step::<Probe>(c)),
            (
                "GetRealStatus",
                instance::get_real_status::<Probe>(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t),
            ),
            (
                "GetBooleanStatus",
                instance::get_boolean_status::<Probe>(c, FMI2_TERMINATED, &mut b),
            ),
            (
                "GetStatus",
                instance::get_status::<Probe>(c, FMI2_DO_STEP_STATUS, &mut status),
            ),
        ]
    };
    for (name, status) in &calls {
        assert_eq!(*status, Fmi2Status::Error, "fmi2{name} after fmi2Fatal");
        assert_eq!(state(c), State::Fatal, "fmi2{name} left Fatal");
    }
    assert_eq!(calls.len(), 23);
    // Freeing is allowed (a null state is a no-op), and the instance is freed.
    assert_eq!(unsafe { fmi2FreeFMUstate(c, &mut saved) }, Fmi2Status::Ok);
    unsafe { instance::free_instance::<Probe>(c) };
}

//! fmi2DoStep allocates nothing: a counting global allocator around calls into the controller's
//! exported C entry points (the same code the cdylib exports, linked here as an rlib).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
#[path = "support/saturation.rs"]
mod saturation;

use counting_alloc::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

use fmi2::ffi::{FMI2_CO_SIMULATION, Fmi2CallbackFunctions, Fmi2Status};
use std::ffi::CString;

/// The counter is per thread: the harness's other threads cannot disturb it.
#[test]
fn do_step_allocates_nothing_for_any_law_and_reference() {
    // The counter does see allocations.
    let (seen, ()) = count_allocations(|| drop(std::hint::black_box(vec![1u8; 16])));
    assert_eq!(seen, 1);

    let callbacks = Fmi2CallbackFunctions::without_logger();
    let guid = CString::new(tsmcspo::GUID).unwrap();
    for controller in 1..=4 {
        for reference in 0..=1 {
            unsafe {
                let c = tsmcspo::fmi2Instantiate(
                    c"a".as_ptr(),
                    FMI2_CO_SIMULATION,
                    guid.as_ptr(),
                    std::ptr::null(),
                    &callbacks,
                    0,
                    0,
                );
                assert!(!c.is_null());
                let vr = [tsmcspo::vr::controller, tsmcspo::vr::reference];
                let v = [controller, reference];
                assert_eq!(
                    tsmcspo::fmi2SetInteger(c, vr.as_ptr(), 2, v.as_ptr()),
                    Fmi2Status::Ok
                );
                assert_eq!(tsmcspo::fmi2EnterInitializationMode(c), Fmi2Status::Ok);
                assert_eq!(tsmcspo::fmi2ExitInitializationMode(c), Fmi2Status::Ok);
                let inputs = [
                    tsmcspo::vr::theta,
                    tsmcspo::vr::omega,
                    tsmcspo::vr::theta_ref,
                ];
                let (allocations, ()) = count_allocations(|| {
                    // The next communication point is where the last step ended.
                    let mut t = 0.0_f64;
                    for k in 0..5000 {
                        let x = [0.01 * t.sin(), 0.01 * t.cos(), 0.02 * t];
                        assert_eq!(
                            tsmcspo::fmi2SetReal(c, inputs.as_ptr(), 3, x.as_ptr()),
                            Fmi2Status::Ok
                        );
                        // Steps of 0.7 Ts, Ts and 2.5 Ts: zero, one or several samples per step.
                        let h = [0.0014, 0.002, 0.005][k % 3];
                        assert_eq!(tsmcspo::fmi2DoStep(c, t, h, 1), Fmi2Status::Ok);
                        t += h;
                    }
                });
                tsmcspo::fmi2FreeInstance(c);
                assert_eq!(
                    allocations, 0,
                    "controller {controller}, reference {reference}"
                );
            }
        }
    }
}

/// Counts the warnings of the instance whose environment is a `Warnings`; allocates nothing.
unsafe extern "C" fn counting_logger(
    environment: *mut std::ffi::c_void,
    _name: *const std::ffi::c_char,
    status: Fmi2Status,
    _category: *const std::ffi::c_char,
    _message: *const std::ffi::c_char,
) {
    // SAFETY: the test registers this logger with `Warnings::environment` of a live `Warnings`.
    unsafe { saturation::Warnings::note(environment, status == Fmi2Status::Warning) };
}

/// With a logger registered and logging on, the saturation warning (u at u_max for over a
/// second) reaches the master from inside fmi2DoStep, and still nothing is allocated.
#[test]
fn a_warning_logged_from_do_step_allocates_nothing() {
    type Variadic = unsafe extern "C" fn(
        *mut std::ffi::c_void,
        *const std::ffi::c_char,
        Fmi2Status,
        *const std::ffi::c_char,
        *const std::ffi::c_char,
        ...
    );
    type Fixed = unsafe extern "C" fn(
        *mut std::ffi::c_void,
        *const std::ffi::c_char,
        Fmi2Status,
        *const std::ffi::c_char,
        *const std::ffi::c_char,
    );
    let warnings = saturation::Warnings::default();
    let mut callbacks = Fmi2CallbackFunctions::without_logger();
    callbacks.component_environment = warnings.environment();
    // SAFETY (test): the FMU passes no variadic arguments (it escapes `%`), so a logger that
    // reads only the fixed ones is called soundly on the platforms we build for.
    callbacks.logger = Some(unsafe { std::mem::transmute::<Fixed, Variadic>(counting_logger) });
    let guid = CString::new(tsmcspo::GUID).unwrap();
    unsafe {
        let c = tsmcspo::fmi2Instantiate(
            c"a".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            1,
        );
        assert!(!c.is_null());
        let (vr, v) = (saturation::VALUE_REFERENCES, saturation::VALUES);
        assert_eq!(
            tsmcspo::fmi2SetReal(c, vr.as_ptr(), 2, v.as_ptr()),
            Fmi2Status::Ok
        );
        assert_eq!(tsmcspo::fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(tsmcspo::fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        let (allocations, ()) = count_allocations(|| {
            for k in 0..saturation::SAMPLES {
                let t = saturation::TS * k as f64;
                assert_eq!(tsmcspo::fmi2DoStep(c, t, saturation::TS, 1), Fmi2Status::Ok);
            }
        });
        tsmcspo::fmi2FreeInstance(c);
        assert_eq!(warnings.count(), 1);
        assert_eq!(allocations, 0);
    }
}

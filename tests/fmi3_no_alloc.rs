//! fmi3DoStep of the controller allocates nothing, for every law, through the exported C entry
//! points linked as an rlib (as tests/no_alloc.rs does for fmi2DoStep).
#![allow(clippy::unwrap_used)]

use fmi3::ffi::Fmi3Status;
#[path = "support/counting_alloc.rs"]
mod counting_alloc;
#[path = "support/saturation.rs"]
mod saturation;

use counting_alloc::{CountingAllocator, count_allocations};
use fmi3::ffi::{Fmi3Instance, Fmi3InstanceEnvironment, Fmi3LogMessageCallback};
use saturation::Warnings;
use std::ffi::{CString, c_char};
use std::ptr::{null, null_mut};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const CLOCK: u32 = tsmcspo::variables::SCHEDULED_EXECUTION
    .clock
    .value_reference;

/// An instance of the controller, Co-Simulation or Scheduled Execution (tsmcspo_clocked), with
/// `logger` and its `environment`; logging is on when there is a logger (loggingOn, every
/// category), as a master that wants the messages asks.
fn instance(
    scheduled: bool,
    environment: Fmi3InstanceEnvironment,
    logger: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    let logging_on = logger.is_some().into();
    let c = unsafe {
        if scheduled {
            let token =
                CString::new(tsmcspo::fmi3_scheduled_description::INSTANTIATION_TOKEN).unwrap();
            tsmcspo::fmi3InstantiateScheduledExecution(
                c"c".as_ptr(),
                token.as_ptr(),
                null(),
                0,
                logging_on,
                environment,
                logger,
                None,
                None,
                None,
            )
        } else {
            let token = CString::new(tsmcspo::fmi3_description::INSTANTIATION_TOKEN).unwrap();
            tsmcspo::fmi3InstantiateCoSimulation(
                c"c".as_ptr(),
                token.as_ptr(),
                null(),
                0,
                logging_on,
                0,
                0,
                null(),
                0,
                environment,
                logger,
                None,
            )
        }
    };
    assert!(!c.is_null());
    c
}

/// Through Initialization Mode, starting at 0.
fn initialize(c: Fmi3Instance) {
    unsafe {
        assert_eq!(
            tsmcspo::fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
            Fmi3Status::Ok
        );
        assert_eq!(tsmcspo::fmi3ExitInitializationMode(c), Fmi3Status::Ok);
    }
}

/// The counter is per thread: the harness's other threads cannot disturb it.
#[test]
fn fmi3_do_step_allocates_nothing_for_any_law() {
    let (seen, ()) = count_allocations(|| drop(std::hint::black_box(vec![1u8; 16])));
    assert_eq!(seen, 1, "the counter sees allocations");

    let inputs = [
        tsmcspo::vr::theta,
        tsmcspo::vr::omega,
        tsmcspo::vr::theta_ref,
    ];
    let laws = [tsmcspo::vr::controller, tsmcspo::vr::reference];
    for controller in 1..=4i32 {
        unsafe {
            let c = instance(false, null_mut(), None);
            let v = [controller, 1];
            assert_eq!(
                tsmcspo::fmi3SetInt32(c, laws.as_ptr(), 2, v.as_ptr(), 2),
                Fmi3Status::Ok
            );
            initialize(c);
            let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
            let mut u = [0.0];
            let mut time = 0.0f64;
            let (allocations, ()) = count_allocations(|| {
                for k in 0..5000 {
                    let x = [0.01 * time.sin(), 0.01 * time.cos(), 0.02 * time];
                    assert_eq!(
                        tsmcspo::fmi3SetFloat64(c, inputs.as_ptr(), 3, x.as_ptr(), 3),
                        Fmi3Status::Ok
                    );
                    let h = [0.0014, 0.002, 0.005][k % 3];
                    let status =
                        tsmcspo::fmi3DoStep(c, time, h, 1, &mut e, &mut t, &mut r, &mut last);
                    assert_eq!(status, Fmi3Status::Ok);
                    // Each step starts where the last one ended.
                    time = last;
                    let vr = [tsmcspo::vr::u];
                    assert_eq!(
                        tsmcspo::fmi3GetFloat64(c, vr.as_ptr(), 1, u.as_mut_ptr(), 1),
                        Fmi3Status::Ok
                    );
                }
            });
            tsmcspo::fmi3FreeInstance(c);
            assert_eq!(allocations, 0, "controller {controller}");
        }
    }
}

/// The same for the Scheduled Execution FMU tsmcspo_clocked of the same binary: setting the
/// inputs, fmi3ActivateModelPartition at every tick and reading u allocate nothing.
#[test]
fn fmi3_activate_model_partition_allocates_nothing_for_any_law() {
    let clock = CLOCK;
    let inputs = [
        tsmcspo::vr::theta,
        tsmcspo::vr::omega,
        tsmcspo::vr::theta_ref,
    ];
    let laws = [tsmcspo::vr::controller, tsmcspo::vr::reference];
    for controller in 1..=4i32 {
        unsafe {
            let c = instance(true, null_mut(), None);
            let v = [controller, 1];
            assert_eq!(
                tsmcspo::fmi3SetInt32(c, laws.as_ptr(), 2, v.as_ptr(), 2),
                Fmi3Status::Ok
            );
            initialize(c);
            let mut u = [0.0];
            let (allocations, ()) = count_allocations(|| {
                for k in 0..5000 {
                    let time = 0.002 * k as f64;
                    let x = [0.01 * time.sin(), 0.01 * time.cos(), 0.02 * time];
                    assert_eq!(
                        tsmcspo::fmi3SetFloat64(c, inputs.as_ptr(), 3, x.as_ptr(), 3),
                        Fmi3Status::Ok
                    );
                    assert_eq!(
                        tsmcspo::fmi3ActivateModelPartition(c, clock, time),
                        Fmi3Status::Ok
                    );
                    let vr = [tsmcspo::vr::u];
                    assert_eq!(
                        tsmcspo::fmi3GetFloat64(c, vr.as_ptr(), 1, u.as_mut_ptr(), 1),
                        Fmi3Status::Ok
                    );
                }
            });
            tsmcspo::fmi3FreeInstance(c);
            assert_eq!(allocations, 0, "controller {controller}");
            assert!(
                u[0].is_finite() && u[0] != 0.0,
                "the ticks ran: u = {}",
                u[0]
            );
        }
    }
}

/// Counts the warnings of the instance whose environment is a `Warnings`; allocates nothing.
unsafe extern "C" fn counting_logger(
    environment: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    _category: *const c_char,
    _message: *const c_char,
) {
    // SAFETY: the tests register this logger with `Warnings::environment` of a live `Warnings`.
    unsafe { Warnings::note(environment, status == Fmi3Status::Warning) };
}

/// With a logger registered, the saturation warning reaches the importer from inside
/// fmi3DoStep and from inside fmi3ActivateModelPartition, once, and still nothing is allocated.
#[test]
fn a_warning_logged_from_a_step_or_an_activation_allocates_nothing() {
    for scheduled in [false, true] {
        let warnings = Warnings::default();
        let logger: Fmi3LogMessageCallback = Some(counting_logger);
        let c = instance(scheduled, warnings.environment(), logger);
        unsafe {
            let vr = saturation::VALUE_REFERENCES;
            let v = saturation::VALUES;
            assert_eq!(
                tsmcspo::fmi3SetFloat64(c, vr.as_ptr(), 2, v.as_ptr(), 2),
                Fmi3Status::Ok
            );
            initialize(c);
            let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
            let (allocations, ()) = count_allocations(|| {
                for k in 0..saturation::SAMPLES {
                    let time = saturation::TS * k as f64;
                    let status = if scheduled {
                        tsmcspo::fmi3ActivateModelPartition(c, CLOCK, time)
                    } else {
                        let h = saturation::TS;
                        tsmcspo::fmi3DoStep(c, time, h, 1, &mut e, &mut t, &mut r, &mut last)
                    };
                    assert_eq!(status, Fmi3Status::Ok, "sample {k}");
                }
            });
            tsmcspo::fmi3FreeInstance(c);
            let what = if scheduled { "activation" } else { "step" };
            assert_eq!(warnings.count(), 1, "{what}");
            assert_eq!(allocations, 0, "{what}");
        }
    }
}

//! fmi3DoStep of the controller allocates nothing, for every law, through the exported C entry
//! points linked as an rlib (as tests/no_alloc.rs does for fmi2DoStep).
#![allow(clippy::unwrap_used)]

use fmi3::ffi::Fmi3Status;
#[path = "support/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::{CountingAllocator, count_allocations};
use std::ffi::CString;
use std::ptr::{null, null_mut};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// The counter is per thread: the harness's other threads cannot disturb it.
#[test]
fn fmi3_do_step_allocates_nothing_for_any_law() {
    let (seen, ()) = count_allocations(|| drop(std::hint::black_box(vec![1u8; 16])));
    assert_eq!(seen, 1, "the counter sees allocations");

    let token = CString::new(tsmcspo::fmi3_description::INSTANTIATION_TOKEN).unwrap();
    let inputs = [
        tsmcspo::vr::theta,
        tsmcspo::vr::omega,
        tsmcspo::vr::theta_ref,
    ];
    let laws = [tsmcspo::vr::controller, tsmcspo::vr::reference];
    for controller in 1..=4i64 {
        unsafe {
            let c = tsmcspo::fmi3InstantiateCoSimulation(
                c"c".as_ptr(),
                token.as_ptr(),
                null(),
                0,
                0,
                0,
                0,
                null(),
                0,
                null_mut(),
                None,
                None,
            );
            assert!(!c.is_null());
            let v = [controller, 1];
            assert_eq!(
                tsmcspo::fmi3SetInt64(c, laws.as_ptr(), 2, v.as_ptr(), 2),
                Fmi3Status::Ok
            );
            assert_eq!(
                tsmcspo::fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
                Fmi3Status::Ok
            );
            assert_eq!(tsmcspo::fmi3ExitInitializationMode(c), Fmi3Status::Ok);
            let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
            let mut u = [0.0];
            let (allocations, ()) = count_allocations(|| {
                for k in 0..5000 {
                    let time = 0.002 * k as f64;
                    let x = [0.01 * time.sin(), 0.01 * time.cos(), 0.02 * time];
                    assert_eq!(
                        tsmcspo::fmi3SetFloat64(c, inputs.as_ptr(), 3, x.as_ptr(), 3),
                        Fmi3Status::Ok
                    );
                    let h = [0.0014, 0.002, 0.005][k % 3];
                    let status =
                        tsmcspo::fmi3DoStep(c, time, h, 1, &mut e, &mut t, &mut r, &mut last);
                    assert_eq!(status, Fmi3Status::Ok);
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
    let token = CString::new(tsmcspo::fmi3_scheduled_description::INSTANTIATION_TOKEN).unwrap();
    let clock = tsmcspo::variables::SCHEDULED_EXECUTION
        .clock
        .value_reference;
    let inputs = [
        tsmcspo::vr::theta,
        tsmcspo::vr::omega,
        tsmcspo::vr::theta_ref,
    ];
    let laws = [tsmcspo::vr::controller, tsmcspo::vr::reference];
    for controller in 1..=4i64 {
        unsafe {
            let c = tsmcspo::fmi3InstantiateScheduledExecution(
                c"c".as_ptr(),
                token.as_ptr(),
                null(),
                0,
                0,
                null_mut(),
                None,
                None,
                None,
                None,
            );
            assert!(!c.is_null());
            let v = [controller, 1];
            assert_eq!(
                tsmcspo::fmi3SetInt64(c, laws.as_ptr(), 2, v.as_ptr(), 2),
                Fmi3Status::Ok
            );
            assert_eq!(
                tsmcspo::fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
                Fmi3Status::Ok
            );
            assert_eq!(tsmcspo::fmi3ExitInitializationMode(c), Fmi3Status::Ok);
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

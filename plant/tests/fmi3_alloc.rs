//! The FMI 3.0 hot paths of the plant allocate nothing: fmi3DoStep (Co-Simulation) and the
//! calls an ME solver makes at every right-hand-side evaluation (fmi3SetTime,
//! fmi3SetContinuousStates, fmi3GetContinuousStateDerivatives, fmi3GetEventIndicators, and
//! fmi3GetFloat64 of the outputs), through the exported C entry points linked as an rlib.
#![allow(clippy::unwrap_used)]

use fmi3::ffi::Fmi3Status;

use fmi_test_support::alloc::{CountingAllocator, count_allocations};
use std::ffi::CString;
use std::ptr::{null, null_mut};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

use hydraulic_servo as p;

/// The counter is per thread: the harness's other threads cannot disturb it.
#[test]
fn fmi3_step_and_model_exchange_calls_allocate_nothing() {
    let (seen, ()) = count_allocations(|| drop(std::hint::black_box(vec![1u8; 16])));
    assert_eq!(seen, 1, "the counter sees allocations");

    let token = CString::new(p::fmi3_description::INSTANTIATION_TOKEN).unwrap();
    let u = [p::vr::u];
    let outputs = [p::vr::theta, p::vr::omega, p::vr::p1];
    unsafe {
        // Co-Simulation.
        let c = p::fmi3InstantiateCoSimulation(
            c"cs".as_ptr(),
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
        assert_eq!(
            p::fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
            Fmi3Status::Ok
        );
        assert_eq!(p::fmi3ExitInitializationMode(c), Fmi3Status::Ok);
        let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
        let mut y = [0.0; 3];
        let (allocations, ()) = count_allocations(|| {
            for k in 0..2000 {
                let v = [if k % 10 < 5 { 5.0 } else { -5.0 }];
                assert_eq!(
                    p::fmi3SetFloat64(c, u.as_ptr(), 1, v.as_ptr(), 1),
                    Fmi3Status::Ok
                );
                let status = p::fmi3DoStep(
                    c,
                    0.002 * k as f64,
                    0.002,
                    1,
                    &mut e,
                    &mut t,
                    &mut r,
                    &mut last,
                );
                assert_eq!(status, Fmi3Status::Ok);
                assert_eq!(
                    p::fmi3GetFloat64(c, outputs.as_ptr(), 3, y.as_mut_ptr(), 3),
                    Fmi3Status::Ok
                );
            }
        });
        p::fmi3FreeInstance(c);
        assert_eq!(allocations, 0, "fmi3DoStep");

        // Model Exchange: what a solver calls per right-hand-side evaluation.
        let c = p::fmi3InstantiateModelExchange(
            c"me".as_ptr(),
            token.as_ptr(),
            null(),
            0,
            0,
            null_mut(),
            None,
        );
        assert!(!c.is_null());
        assert_eq!(
            p::fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
            Fmi3Status::Ok
        );
        assert_eq!(p::fmi3ExitInitializationMode(c), Fmi3Status::Ok);
        let mut flags = [false; 5];
        let mut next = 0.0;
        let [a, b, d, f, g] = &mut flags;
        assert_eq!(
            p::fmi3UpdateDiscreteStates(c, a, b, d, f, g, &mut next),
            Fmi3Status::Ok
        );
        assert_eq!(p::fmi3EnterContinuousTimeMode(c), Fmi3Status::Ok);
        let (mut x, mut dx, mut z) = ([0.0; 5], [0.0; 5], [0.0; 4]);
        assert_eq!(
            p::fmi3GetContinuousStates(c, x.as_mut_ptr(), 5),
            Fmi3Status::Ok
        );
        assert_eq!(
            p::fmi3SetFloat64(c, u.as_ptr(), 1, [2.0].as_ptr(), 1),
            Fmi3Status::Ok
        );
        let (allocations, ()) = count_allocations(|| {
            for k in 0..2000 {
                // Explicit Euler at 1 µs: a stand-in solver, enough to move the states.
                assert_eq!(p::fmi3SetTime(c, 1e-6 * k as f64), Fmi3Status::Ok);
                assert_eq!(p::fmi3SetContinuousStates(c, x.as_ptr(), 5), Fmi3Status::Ok);
                assert_eq!(
                    p::fmi3GetContinuousStateDerivatives(c, dx.as_mut_ptr(), 5),
                    Fmi3Status::Ok
                );
                assert_eq!(
                    p::fmi3GetEventIndicators(c, z.as_mut_ptr(), 4),
                    Fmi3Status::Ok
                );
                assert_eq!(
                    p::fmi3GetFloat64(c, outputs.as_ptr(), 3, y.as_mut_ptr(), 3),
                    Fmi3Status::Ok
                );
                for (xi, di) in x.iter_mut().zip(&dx) {
                    *xi += 1e-6 * di;
                }
            }
        });
        assert!(x[1] > 0.0, "u = 2 V moved the piston out");
        p::fmi3FreeInstance(c);
        assert_eq!(allocations, 0, "the Model Exchange calls");
    }
}

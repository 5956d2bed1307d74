//! The FMI 2.0 Model Exchange calls an importer's solver makes at every right-hand-side
//! evaluation (fmi2SetTime, fmi2SetContinuousStates, fmi2GetDerivatives,
//! fmi2GetEventIndicators, and fmi2GetReal of the outputs) allocate nothing, through the
//! exported C entry points linked as an rlib.
#![allow(clippy::unwrap_used)]

use fmi2::ffi::{FMI2_MODEL_EXCHANGE, Fmi2CallbackFunctions, Fmi2EventInfo, Fmi2Status};
use hydraulic_servo as p;
use std::ffi::CString;
use std::ptr::null;

use fmi_test_support::alloc::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn fmi2_model_exchange_calls_allocate_nothing() {
    let (seen, _) = count_allocations(|| drop(std::hint::black_box(vec![1u8; 16])));
    assert_eq!(seen, 1, "the counter sees allocations");

    let guid = CString::new(p::GUID).unwrap();
    let callbacks = Fmi2CallbackFunctions::without_logger();
    let u = [p::vr::u];
    let outputs = [p::vr::theta, p::vr::omega, p::vr::p1];
    unsafe {
        let c = p::fmi2Instantiate(
            c"me".as_ptr(),
            FMI2_MODEL_EXCHANGE,
            guid.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(
            p::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            Fmi2Status::Ok
        );
        assert_eq!(p::fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(p::fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        let mut info = Fmi2EventInfo::default();
        assert_eq!(p::fmi2NewDiscreteStates(c, &mut info), Fmi2Status::Ok);
        assert_eq!(p::fmi2EnterContinuousTimeMode(c), Fmi2Status::Ok);
        let (mut x, mut dx, mut z, mut y) = ([0.0; 5], [0.0; 5], [0.0; 4], [0.0; 3]);
        assert_eq!(
            p::fmi2GetContinuousStates(c, x.as_mut_ptr(), 5),
            Fmi2Status::Ok
        );
        assert_eq!(
            p::fmi2SetReal(c, u.as_ptr(), 1, [2.0].as_ptr()),
            Fmi2Status::Ok
        );
        let (allocations, ()) = count_allocations(|| {
            for k in 0..2000 {
                // Explicit Euler at 1 µs: a stand-in solver, enough to move the states.
                assert_eq!(p::fmi2SetTime(c, 1e-6 * k as f64), Fmi2Status::Ok);
                assert_eq!(p::fmi2SetContinuousStates(c, x.as_ptr(), 5), Fmi2Status::Ok);
                assert_eq!(p::fmi2GetDerivatives(c, dx.as_mut_ptr(), 5), Fmi2Status::Ok);
                assert_eq!(
                    p::fmi2GetEventIndicators(c, z.as_mut_ptr(), 4),
                    Fmi2Status::Ok
                );
                assert_eq!(
                    p::fmi2GetReal(c, outputs.as_ptr(), 3, y.as_mut_ptr()),
                    Fmi2Status::Ok
                );
                for (xi, di) in x.iter_mut().zip(&dx) {
                    *xi += 1e-6 * di;
                }
            }
        });
        assert!(x[1] > 0.0, "u = 2 V moved the piston out");
        p::fmi2FreeInstance(c);
        assert_eq!(allocations, 0, "the Model Exchange calls");
    }
}

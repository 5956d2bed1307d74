//! fmi2DoStep of the controller through its exported C entry points, one sample per call
//! (h = Ts), TSMCSPO with the built-in reference. Prints the median over repeated batches.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi2::ffi::{FMI2_CO_SIMULATION, Fmi2CallbackFunctions, Fmi2Status};
use std::ffi::CString;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let callbacks = Fmi2CallbackFunctions::without_logger();
    let guid = CString::new(tsmcspo::GUID).unwrap();
    const TS: f64 = 0.002;
    const BATCH: usize = 20_000; // 40 s of the paper's scenario
    let mut per_step = Vec::new();
    for controller in [4, 2] {
        unsafe {
            let c = tsmcspo::fmi2Instantiate(
                c"bench".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            );
            let vr = [tsmcspo::vr::controller, tsmcspo::vr::reference];
            let v = [controller, 1];
            assert_eq!(
                tsmcspo::fmi2SetInteger(c, vr.as_ptr(), 2, v.as_ptr()),
                Fmi2Status::Ok
            );
            assert_eq!(tsmcspo::fmi2EnterInitializationMode(c), Fmi2Status::Ok);
            assert_eq!(tsmcspo::fmi2ExitInitializationMode(c), Fmi2Status::Ok);
            let input = [tsmcspo::vr::theta];
            per_step.clear();
            for _round in 0..15 {
                assert_eq!(tsmcspo::fmi2Reset(c), Fmi2Status::Ok);
                tsmcspo::fmi2SetInteger(c, vr.as_ptr(), 2, v.as_ptr());
                tsmcspo::fmi2EnterInitializationMode(c);
                tsmcspo::fmi2ExitInitializationMode(c);
                let start = Instant::now();
                for k in 0..BATCH {
                    let t = k as f64 * TS;
                    // A plausible measured angle: the reference, slightly off.
                    let theta = [black_box(0.0399 * t)];
                    tsmcspo::fmi2SetReal(c, input.as_ptr(), 1, theta.as_ptr());
                    black_box(tsmcspo::fmi2DoStep(c, t, TS, 1));
                }
                per_step.push(start.elapsed().as_nanos() as f64 / BATCH as f64);
            }
            tsmcspo::fmi2FreeInstance(c);
        }
        per_step.sort_by(f64::total_cmp);
        let name = if controller == 4 { "TSMCSPO" } else { "SMCSPO" };
        println!(
            "fmi2SetReal + fmi2DoStep (one sample, {name}): median {:.1} ns, min {:.1} ns",
            per_step[per_step.len() / 2],
            per_step[0]
        );
    }
}

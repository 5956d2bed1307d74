//! fmi2DoStep of the controller through its exported C entry points, one sample per call
//! (h = Ts), with the built-in Figure 6 reference over the paper's 40 s: alone (the input held),
//! and together with the fmi2SetReal of the measured angle that a master makes every step.
//! Prints the median and the minimum over repeated 40 s batches.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi2::ffi::{FMI2_CO_SIMULATION, Fmi2CallbackFunctions, Fmi2Component, Fmi2Status};
use std::ffi::CString;
use std::hint::black_box;
use std::time::Instant;

const TS: f64 = 0.002;
const BATCH: usize = 20_000; // 40 s of the paper's scenario
const ROUNDS: usize = 15;

unsafe fn initialized(c: Fmi2Component, controller: i32) {
    let vr = [tsmcspo::vr::controller, tsmcspo::vr::reference];
    let v = [controller, 1];
    unsafe {
        assert_eq!(tsmcspo::fmi2Reset(c), Fmi2Status::Ok);
        assert_eq!(
            tsmcspo::fmi2SetInteger(c, vr.as_ptr(), 2, v.as_ptr()),
            Fmi2Status::Ok
        );
        assert_eq!(tsmcspo::fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(tsmcspo::fmi2ExitInitializationMode(c), Fmi2Status::Ok);
    }
}

/// ns per sample: (median, min) over ROUNDS batches.
unsafe fn measure(c: Fmi2Component, controller: i32, set_input: bool) -> (f64, f64) {
    let input = [tsmcspo::vr::theta];
    let mut per_step = Vec::with_capacity(ROUNDS);
    for _ in 0..ROUNDS {
        unsafe {
            initialized(c, controller);
            // A plausible measured angle: slightly off the reference's first ramp.
            let held = [0.01];
            tsmcspo::fmi2SetReal(c, input.as_ptr(), 1, held.as_ptr());
            let start = Instant::now();
            for k in 0..BATCH {
                let t = k as f64 * TS;
                if set_input {
                    let theta = [black_box(0.0399 * t)];
                    tsmcspo::fmi2SetReal(c, input.as_ptr(), 1, theta.as_ptr());
                }
                black_box(tsmcspo::fmi2DoStep(c, t, TS, 1));
            }
            per_step.push(start.elapsed().as_nanos() as f64 / BATCH as f64);
        }
    }
    per_step.sort_by(f64::total_cmp);
    (per_step[ROUNDS / 2], per_step[0])
}

fn main() {
    let callbacks = Fmi2CallbackFunctions::without_logger();
    let guid = CString::new(tsmcspo::GUID).unwrap();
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
        assert!(!c.is_null());
        for (name, controller) in [("SMC", 1), ("SMCSPO", 2), ("TSMC", 3), ("TSMCSPO", 4)] {
            let (alone, alone_min) = measure(c, controller, false);
            let (with_set, with_set_min) = measure(c, controller, true);
            println!(
                "{name:>8}: fmi2DoStep median {alone:.1} ns (min {alone_min:.1}); fmi2SetReal + fmi2DoStep median {with_set:.1} ns (min {with_set_min:.1}) per sample"
            );
        }
        tsmcspo::fmi2FreeInstance(c);
    }
}

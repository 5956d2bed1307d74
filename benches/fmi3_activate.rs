//! fmi3ActivateModelPartition of the Scheduled Execution controller tsmcspo_clocked beside
//! fmi3DoStep of the Co-Simulation one (h = Ts), through the exported C entry points, one sample
//! per call with the built-in Figure 6 reference over the paper's 40 s and the fmi3SetFloat64 of
//! the measured angle a master makes every sample. Prints the median and the minimum over
//! repeated 40 s batches.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi3::ffi::{Fmi3Instance, Fmi3Status};
use std::ffi::CString;
use std::hint::black_box;
use std::ptr::{null, null_mut};
use std::time::Instant;

const TS: f64 = 0.002;
const BATCH: usize = 20_000; // 40 s of the paper's scenario
const ROUNDS: usize = 15;

unsafe fn initialized(c: Fmi3Instance, controller: i32) {
    let vr = [tsmcspo::vr::controller, tsmcspo::vr::reference];
    let v = [controller, 1];
    unsafe {
        assert_eq!(tsmcspo::fmi3Reset(c), Fmi3Status::Ok);
        assert_eq!(
            tsmcspo::fmi3SetInt32(c, vr.as_ptr(), 2, v.as_ptr(), 2),
            Fmi3Status::Ok
        );
        assert_eq!(
            tsmcspo::fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
            Fmi3Status::Ok
        );
        assert_eq!(tsmcspo::fmi3ExitInitializationMode(c), Fmi3Status::Ok);
    }
}

/// ns per sample: (median, min) over ROUNDS batches of `sample(c, t)`.
unsafe fn measure(
    c: Fmi3Instance,
    controller: i32,
    sample: unsafe fn(Fmi3Instance, f64) -> Fmi3Status,
) -> (f64, f64) {
    let input = [tsmcspo::vr::theta];
    let mut per_step = Vec::with_capacity(ROUNDS);
    for _ in 0..ROUNDS {
        unsafe {
            initialized(c, controller);
            let start = Instant::now();
            for k in 0..BATCH {
                let t = k as f64 * TS;
                let theta = [black_box(0.0399 * t)];
                tsmcspo::fmi3SetFloat64(c, input.as_ptr(), 1, theta.as_ptr(), 1);
                // SMC on this ramp sits at u_max for more than a second: Warning says so.
                let status = black_box(sample(c, t));
                assert!(
                    matches!(status, Fmi3Status::Ok | Fmi3Status::Warning),
                    "{status:?}"
                );
            }
            per_step.push(start.elapsed().as_nanos() as f64 / BATCH as f64);
        }
    }
    per_step.sort_by(f64::total_cmp);
    (per_step[ROUNDS / 2], per_step[0])
}

unsafe fn do_step(c: Fmi3Instance, t: f64) -> Fmi3Status {
    let (mut e, mut term, mut r, mut last) = (false, false, false, 0.0);
    unsafe { tsmcspo::fmi3DoStep(c, t, TS, 1, &mut e, &mut term, &mut r, &mut last) }
}

unsafe fn activate(c: Fmi3Instance, t: f64) -> Fmi3Status {
    let clock = tsmcspo::variables::SCHEDULED_EXECUTION
        .clock
        .value_reference;
    unsafe { tsmcspo::fmi3ActivateModelPartition(c, clock, t) }
}

fn main() {
    let cs_token = CString::new(tsmcspo::fmi3_description::INSTANTIATION_TOKEN).unwrap();
    let se_token = CString::new(tsmcspo::fmi3_scheduled_description::INSTANTIATION_TOKEN).unwrap();
    unsafe {
        let cs = tsmcspo::fmi3InstantiateCoSimulation(
            c"cs".as_ptr(),
            cs_token.as_ptr(),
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
        let se = tsmcspo::fmi3InstantiateScheduledExecution(
            c"se".as_ptr(),
            se_token.as_ptr(),
            null(),
            0,
            0,
            null_mut(),
            None,
            None,
            None,
            None,
        );
        assert!(!cs.is_null() && !se.is_null());
        for (name, controller) in [("SMC", 1), ("SMCSPO", 2), ("TSMC", 3), ("TSMCSPO", 4)] {
            let (step, step_min) = measure(cs, controller, do_step);
            let (tick, tick_min) = measure(se, controller, activate);
            println!(
                "{name:>8}: fmi3SetFloat64 + fmi3DoStep median {step:.1} ns (min {step_min:.1}); fmi3SetFloat64 + fmi3ActivateModelPartition median {tick:.1} ns (min {tick_min:.1}) per sample"
            );
        }
        tsmcspo::fmi3FreeInstance(cs);
        tsmcspo::fmi3FreeInstance(se);
    }
}

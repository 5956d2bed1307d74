//! One 2 ms communication step of the nonlinear model at the default tolerance (the accuracy of
//! tests/accuracy.rs): median wall time per do_step, for the three input signals of the accuracy tests.
//!   cargo bench -p hydraulic_servo --bench step   (the plant crate's bench, kept in benches/)
#![allow(clippy::unwrap_used)]

use fmi_core::{Model, NoLog};
use hydraulic_servo::HydraulicServo;
use std::hint::black_box;
use std::time::Instant;

const H: f64 = 0.002;
const N: usize = 2500; // 5 s

type Input = fn(f64) -> f64;

fn fresh(model: i32) -> HydraulicServo {
    let mut m = HydraulicServo::new();
    m.values_mut().model = model;
    m.update_initial_values(0.0);
    m.check_parameters().unwrap();
    m.exit_initialization(0.0, &mut NoLog).unwrap();
    m
}

/// Median and mean ns per communication step over `reps` runs of 5 s.
fn bench(model: i32, input: Input, reps: usize) -> (f64, f64, f64) {
    let mut times = Vec::with_capacity(N * reps);
    let mut total = 0.0;
    let mut evals = 0u64;
    for _ in 0..reps {
        let mut m = fresh(model);
        for k in 0..N {
            let t = k as f64 * H;
            m.values_mut().u = input(t);
            let t0 = Instant::now();
            m.do_step(black_box(t), black_box(H), &mut NoLog).unwrap();
            let dt = t0.elapsed().as_nanos() as f64;
            black_box(m.values().theta);
            times.push(dt);
            total += dt;
        }
        evals += u64::from(m.stats().evaluations);
    }
    times.sort_by(f64::total_cmp);
    let n = times.len() as f64;
    (
        times[times.len() / 2],
        total / n,
        evals as f64 / (N * reps) as f64,
    )
}

fn main() {
    let cases: [(&str, Input); 4] = [
        ("sine 2 V 2 Hz", |t| {
            2.0 * (2.0 * std::f64::consts::PI * 2.0 * t).sin()
        }),
        ("step 1 V", |_| 1.0),
        ("ramp 1 V/s into the end stop", |t| t),
        ("bang-bang 10 V 50 Hz", |t| {
            if ((t / 0.01) + 1e-9).floor() as i64 % 2 == 0 {
                10.0
            } else {
                -10.0
            }
        }),
    ];
    // warm up
    let _ = bench(2, cases[0].1, 2);
    for (name, input) in cases {
        let (median, mean, evals) = bench(2, input, 20);
        println!(
            "nonlinear, {name}: median {median:.0} ns, mean {mean:.0} ns per 2 ms step ({evals:.1} rhs evaluations per step)"
        );
    }
    let (median, mean, _) = bench(1, cases[0].1, 20);
    println!("reduced, sine 2 V 2 Hz: median {median:.0} ns, mean {mean:.0} ns per 2 ms step");
}

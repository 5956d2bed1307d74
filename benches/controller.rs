//! The controller model's sample update without the C ABI: `Model::do_step` with h = Ts (one
//! sample instant per call), closed around a cheap exact-enough reduced plant
//! (J1·θ̈ = u − D1·θ̇ − θ, semi-implicit Euler) so that the law sees realistic inputs, the
//! built-in Figure 6 reference, every law. Prints the median over batches, in ns per sample
//! (the plant's few flops included; they are measured alone and subtracted too).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi_core::{Model, NoLog};
use std::hint::black_box;
use std::time::Instant;
use tsmcspo::Controller;

const TS: f64 = 0.002;
const BATCH: usize = 20_000; // the paper's 40 s scenario
const ROUNDS: usize = 21;

fn plant(x: &mut [f64; 2], u: f64) {
    let a = (u - 45.35 * x[1] - x[0]) / 3.47;
    x[1] += TS * a;
    x[0] += TS * x[1];
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

fn plant_only() -> f64 {
    let mut rounds = Vec::new();
    for _ in 0..ROUNDS {
        let mut x = [0.0f64; 2];
        let start = Instant::now();
        for k in 0..BATCH {
            plant(black_box(&mut x), black_box(k as f64 * 1e-6));
        }
        black_box(x);
        rounds.push(start.elapsed().as_nanos() as f64 / BATCH as f64);
    }
    median(rounds)
}

fn law(controller: i32, switching: i32) -> f64 {
    let mut rounds = Vec::new();
    for _ in 0..ROUNDS {
        let mut c = Controller::new();
        c.values_mut().controller = controller;
        c.values_mut().switching = switching;
        c.values_mut().reference = std::env::var("REF")
            .map(|s| s.parse().unwrap())
            .unwrap_or(1);
        c.update_initial_values(0.0);
        c.check_parameters().unwrap();
        c.exit_initialization(0.0, &mut NoLog).unwrap();
        let mut x = [0.0f64; 2];
        let start = Instant::now();
        for k in 0..BATCH {
            let t = k as f64 * TS;
            let v = c.values_mut();
            v.theta = x[0];
            v.omega = x[1];
            c.do_step(black_box(t), black_box(TS), &mut NoLog).unwrap();
            plant(&mut x, black_box(c.values().u));
        }
        black_box(&c);
        rounds.push(start.elapsed().as_nanos() as f64 / BATCH as f64);
    }
    median(rounds)
}

fn main() {
    let p = plant_only();
    println!("reduced plant alone: {p:.1} ns per step (subtracted below)");
    for (name, controller, switching) in [
        ("SMC", 1, 1),
        ("SMCSPO", 2, 1),
        ("TSMC", 3, 1),
        ("TSMCSPO sign", 4, 1),
        ("TSMCSPO sat", 4, 2),
    ] {
        let total = law(controller, switching);
        println!(
            "{name:>13}: {:.1} ns per sample (Model::do_step, h = Ts; {total:.1} ns with the plant)",
            total - p
        );
    }
}

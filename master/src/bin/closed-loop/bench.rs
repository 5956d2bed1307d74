//! `closed-loop bench`: the 40 s loop's speed in the native master.

use crate::shared::load;
use closed_loop::scenarios;
use closed_loop::{Result, run_loop};
use std::path::Path;
use std::time::Instant;

/// The 40 s loop's speed in the native master.
pub fn bench(dir: &Path, repeat: usize) -> Result {
    let controller = load(dir, "tsmcspo")?;
    let plant = load(dir, "hydraulic_servo")?;
    let theta_start = scenarios::start_value(&plant, "theta_start")?;
    for (label, cfg) in [
        ("reduced plant, TSMCSPO", scenarios::section4("TSMCSPO")?),
        (
            "nonlinear plant, TSMCSPO",
            scenarios::section5("TSMCSPO", 10.0, 2e-3, 8.0, theta_start)?,
        ),
    ] {
        let mut best = f64::INFINITY;
        for _ in 0..repeat {
            let start = Instant::now();
            let trace = run_loop(&controller, &plant, &cfg)?;
            best = best.min(start.elapsed().as_secs_f64());
            std::hint::black_box(trace);
        }
        println!(
            "native master, {label}: 40 s loop (20000 steps of 2 ms) best of {repeat}: {:.4} s = {:.0}x real time ({:.2} us per step)",
            best,
            cfg.t_end / best,
            best / 20000.0 * 1e6
        );
    }
    Ok(())
}

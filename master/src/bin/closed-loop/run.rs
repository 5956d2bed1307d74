//! `closed-loop run`: one loop of the paper's scenarios to CSV, for the tests (fmpy's
//! comparison) and for users.

use crate::ControllerInterface;
use crate::shared::{identify_plant, load, metrics_of, timed_run};
use closed_loop::coupling::Coupling;
use closed_loop::scenarios;
use closed_loop::{Result, Value};
use std::path::Path;

/// One loop to CSV, for the tests (fmpy's comparison) and for users.
#[allow(clippy::too_many_arguments)]
pub fn run_cmd(
    dir: &Path,
    law: &str,
    section: u8,
    lambda_d: Option<f64>,
    j1_d1: Option<(f64, f64)>,
    h: Option<f64>,
    t_end: Option<f64>,
    interface: ControllerInterface,
    coupling: Coupling,
    out: &Path,
) -> Result {
    let mut controller = load(dir, "tsmcspo")?;
    if interface == ControllerInterface::ScheduledExecution {
        let clocked = dir.join("fmi3").join("tsmcspo_clocked.fmu");
        if !clocked.exists() {
            return Err(format!(
                "{} is missing: run `cargo xtask fmu` first",
                clocked.display()
            )
            .into());
        }
        controller = controller.with_scheduled_execution(&clocked)?;
    }
    let plant = load(dir, "hydraulic_servo")?;
    let mut cfg = match section {
        4 => scenarios::section4(law)?,
        5 => {
            let lambda_d = lambda_d.unwrap_or(10.0);
            let (j1, d1) = match j1_d1 {
                Some(jd) => jd,
                None => {
                    let id = identify_plant(&plant, &[("model".to_string(), Value::Int(2))])?;
                    (id.j1, id.d1)
                }
            };
            let theta_start = scenarios::start_value(&plant, "theta_start")?;
            scenarios::section5(law, lambda_d, j1, d1, theta_start)?
        }
        s => return Err(format!("--section {s}: 4 or 5").into()),
    };
    if let Some(h) = h {
        cfg.h = h;
    }
    if let Some(t) = t_end {
        cfg.t_end = t;
    }
    cfg.coupling = coupling;
    let trace = timed_run(&controller, &plant, &cfg)?;
    trace.write_csv(out)?;
    let m = metrics_of(&trace);
    println!(
        "  max error {:.5} deg at {:.2} s, steady state {:.6} deg, undershoot {:.5} deg, settling {:.2} s",
        m.max_error, m.t_max_error, m.steady_state, m.undershoot, m.settling_time
    );
    Ok(())
}

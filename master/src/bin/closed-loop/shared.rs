//! What the commands share: loading the packed FMUs, a timed loop, the metrics, the plots.

use closed_loop::ident::{self, Excitation, Identified};
use closed_loop::metrics::{self, Metrics};
use closed_loop::plant::PlantModel;
use closed_loop::{Fmu, LoopConfig, Result, Trace, Value, run_loop};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub fn load(dir: &Path, name: &str) -> Result<Fmu> {
    let path = dir.join(format!("{name}.fmu"));
    if !path.exists() {
        return Err(format!(
            "{} is missing: run `cargo xtask fmu` (or `cargo xtask demo`) first",
            path.display()
        )
        .into());
    }
    Fmu::load(&path)
}

/// Runs one loop with a progress line.
pub fn timed_run(controller: &Fmu, plant: &dyn PlantModel, cfg: &LoopConfig) -> Result<Trace> {
    let start = Instant::now();
    let trace = run_loop(controller, plant, cfg)?;
    let dt = start.elapsed().as_secs_f64();
    println!(
        "  ran {:<18} {:>6} steps of {} ms, {:.0} s simulated in {:.3} s ({:.0}x real time)",
        cfg.label,
        trace.rows.len(),
        cfg.h * 1e3,
        cfg.t_end,
        dt,
        cfg.t_end / dt.max(1e-9)
    );
    Ok(trace)
}

pub fn metrics_of(trace: &Trace) -> Metrics {
    metrics::metrics(&trace.t(), &trace.error())
}

pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// The nonlinear plant's identification, as the demo and `identify` run it.
pub fn identify_plant(plant: &Fmu, params: &[(String, Value)]) -> Result<Identified> {
    ident::identify(plant, params, &Excitation::default())
}
/// Runs master/plot.py (or $TSMCSPO_PLOT_SCRIPT: the copy a Python wheel carries, where no
/// workspace is) with the project's venv Python (or $TSMCSPO_PYTHON, or python3).
pub fn plots(args: &[&std::ffi::OsStr]) -> Result {
    let root = closed_loop::workspace_root();
    let script = std::env::var_os("TSMCSPO_PLOT_SCRIPT")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("master").join("plot.py"));
    let python = std::env::var_os("TSMCSPO_PYTHON")
        .map(PathBuf::from)
        .or_else(|| {
            let venv = root.join(".venv").join("bin").join("python");
            venv.exists().then_some(venv)
        })
        .unwrap_or_else(|| PathBuf::from("python3"));
    let status = std::process::Command::new(&python)
        .arg(&script)
        .args(args)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if !status.success() {
        return Err(format!(
            "plotting failed ({status}); the CSVs are in {}. `cargo xtask demo` sets up the venv with matplotlib",
            Path::new(args.last().copied().unwrap_or_default()).display()
        )
        .into());
    }
    Ok(())
}

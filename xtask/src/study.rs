//! `cargo xtask study FILE --out DIR [--workers N] [--scheduler tcp://HOST:PORT]`: a robustness
//! study (README "Robustness studies"). Sets up libclang and the venv (with Dask), builds and
//! packs both FMUs and the native batch command `closed-loop-batch`, then hands the study to the
//! Python runner `studies/runner`, which runs chunks of runs on Dask and writes `DIR/results.csv`.

use crate::Result;
use crate::pack::{fmu_dir, target_dir, workspace_root};
use crate::setup::{VenvUse, ensure_libclang, ensure_venv};
use std::process::Command;

pub const USAGE: &str = "usage: cargo xtask study FILE.toml --out DIR [--workers N] [--scheduler tcp://HOST:PORT] [--chunk N] [--no-plots]";

pub fn study(args: &[String]) -> Result {
    if args.first().is_none_or(|a| a.starts_with('-')) || !args.iter().any(|a| a == "--out") {
        return Err(USAGE.into());
    }
    python_runner("runner", &["closed-loop-batch"], args)
}

/// Builds what the Python runner needs (libclang and the venv, the packed FMUs, the release
/// `bins` of closed-loop) and runs `python -m MODULE ARGS` with `studies/` on its path.
pub fn python_runner(module: &str, bins: &[&str], args: &[String]) -> Result {
    ensure_libclang()?;
    let python = ensure_venv(VenvUse::Everything)?;
    crate::ssp::pack_with_systems(crate::pack::Scope::AllPlatforms)?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut build = Command::new(cargo);
    build.current_dir(workspace_root()).args([
        "build",
        "--quiet",
        "--release",
        "-p",
        "closed-loop",
    ]);
    for bin in bins {
        build.args(["--bin", bin]);
    }
    let status = build.status()?;
    if !status.success() {
        return Err(format!("building {} failed with {status}", bins.join(", ")).into());
    }
    let root = workspace_root();
    let status = Command::new(&python)
        .args(["-m", module])
        .args(args)
        .env("PYTHONPATH", root.join("studies"))
        .env("TSMCSPO_FMU_DIR", fmu_dir())
        .env(
            "TSMCSPO_BATCH",
            target_dir().join("release").join("closed-loop-batch"),
        )
        .status()?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{module} {} failed with {status}", args.join(" ")).into())
    }
}

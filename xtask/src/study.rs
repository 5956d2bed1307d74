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
    ensure_libclang()?;
    let python = ensure_venv(VenvUse::Everything)?;
    crate::ssp::pack_with_systems(crate::pack::Scope::AllPlatforms)?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(workspace_root())
        .args(["build", "--quiet", "--release", "-p", "closed-loop"])
        .args(["--bin", "closed-loop-batch"])
        .status()?;
    if !status.success() {
        return Err(format!("building closed-loop-batch failed with {status}").into());
    }
    let root = workspace_root();
    let status = Command::new(&python)
        .args(["-m", "runner"])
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
        Err(format!("study {} failed with {status}", args.join(" ")).into())
    }
}

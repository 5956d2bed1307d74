//! `cargo xtask demo` and `cargo xtask identify --plant PATH.fmu`: make sure libclang (for the
//! `fmi` crate's bindgen) and the venv with matplotlib (for the plots) are there, build and pack
//! both FMUs, then run the native master `closed-loop` (master/), which loads the `.fmu` files
//! through the FMI C API. xtask itself does not depend on `fmi`: it is what installs libclang.
//!
//! The three build only what they run: this host's binary in the FMUs (`cargo xtask fmu --host`),
//! none of the cross toolchains. `cargo xtask fmu` and the tests pack every platform.

use crate::Result;
use crate::pack::{Scope, workspace_root};
use crate::setup::{VenvUse, ensure_libclang, ensure_venv};
use crate::ssp::pack_with_systems;
use std::process::Command;

fn run_master(args: &[String], python: Option<&std::path::Path>) -> Result {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut command = Command::new(cargo);
    // From the folder the user typed the command in, so that the paths given are theirs.
    command
        .args(["run", "--quiet", "--release", "--manifest-path"])
        .arg(workspace_root().join("Cargo.toml"))
        .args(["-p", "closed-loop", "--"])
        .args(args);
    if let Some(p) = python {
        command.env("TSMCSPO_PYTHON", p);
    }
    let status = command.status()?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("closed-loop {} failed with {status}", args.join(" ")).into())
    }
}

/// `cargo xtask demo [ARGS]`: Section 4's Table 2, Section 5's analogue, Figure 2, plots.
pub fn demo(args: &[String]) -> Result {
    ensure_libclang()?;
    let python = ensure_venv(VenvUse::Plots)?;
    pack_with_systems(Scope::HostOnly)?;
    let mut all = vec!["demo".to_string()];
    all.extend(args.iter().cloned());
    run_master(&all, Some(&python))
}

/// `cargo xtask identify (--ssd FILE.ssd | --plant PATH.fmu [--input ... --position ...]) [ARGS]`:
/// J1, D1, the dead band and the controller's recommended parameters for any plant FMU.
pub fn identify(args: &[String]) -> Result {
    if !args.iter().any(|a| a == "--plant" || a == "--ssd") {
        return Err(
            "usage: cargo xtask identify (--ssd FILE.ssd | --plant PATH.fmu [--input NAME[:GAIN[:OFFSET]] --position NAME[:GAIN] [--velocity NAME[:GAIN]]]) [--param NAME=VALUE] [--amplitude A] [--offset U0] [--out DIR]".into(),
        );
    }
    ensure_libclang()?;
    pack_with_systems(Scope::HostOnly)?;
    let mut all = vec!["identify".to_string()];
    all.extend(args.iter().cloned());
    run_master(&all, None)
}

/// `cargo xtask loop (--ssd FILE.ssd | --plant PATH.fmu ...) [ARGS]`: the closed loop on the
/// user's plant FMU, with the demo's metrics and plot.
pub fn plant_loop(args: &[String]) -> Result {
    ensure_libclang()?;
    let python = ensure_venv(VenvUse::Plots)?;
    pack_with_systems(Scope::HostOnly)?;
    let mut all = vec!["loop".to_string()];
    all.extend(args.iter().cloned());
    run_master(&all, Some(&python))
}

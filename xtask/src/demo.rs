//! `cargo xtask demo` and `cargo xtask identify --plant PATH.fmu`: make sure libclang (for the
//! `fmi` crate's bindgen) and the venv with matplotlib (for the plots) are there, build and pack
//! both FMUs, then run the native master `closed-loop` (master/), which loads the `.fmu` files
//! through the FMI C API. xtask itself does not depend on `fmi`: it is what installs libclang.
//!
//! The three build only what they run: this host's binary in the FMUs (`cargo xtask fmu --host`,
//! into target/fmu-host/, which the master is pointed at), none of the cross toolchains.
//! target/fmu/ keeps the portable FMUs of `cargo xtask fmu`.

use crate::Result;
use crate::pack::{Scope, host_fmu_dir, workspace_root};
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

/// Packs this host's FMUs while pip installs the plots' matplotlib beside the build: on a fresh
/// machine the first command then waits for the longer of the two, not for both. Called after
/// `ensure_libclang`, which sets the environment the build reads before this thread starts.
fn pack_while_matplotlib_installs() -> Result<std::path::PathBuf> {
    let plots = std::thread::spawn(|| ensure_venv(VenvUse::Plots).map_err(|e| e.to_string()));
    let packed = pack_with_systems(Scope::HostOnly);
    let python = plots
        .join()
        .map_err(|_| "the venv's set-up panicked")?
        .map_err(|e| format!("the venv for the plots: {e}"))?;
    packed?;
    Ok(python)
}

/// `command` with `args`, and the host-only FMUs' folder unless `args` names one: the master's
/// default, target/fmu/, holds the portable FMUs, which these tasks do not build.
fn with_host_fmus(command: &str, args: &[String]) -> Vec<String> {
    let mut all = vec![command.to_string()];
    all.extend(args.iter().cloned());
    if !args.iter().any(|a| a == "--fmu-dir") {
        all.push("--fmu-dir".into());
        all.push(host_fmu_dir().display().to_string());
    }
    all
}

/// `cargo xtask demo [ARGS]`: Section 4's Table 2, Section 5's analogue, Figure 2, plots.
pub fn demo(args: &[String]) -> Result {
    ensure_libclang()?;
    let python = pack_while_matplotlib_installs()?;
    run_master(&with_host_fmus("demo", args), Some(&python))
}

/// `cargo xtask identify (--ssd FILE.ssd | --plant PATH.fmu [--input ... --position ...]) [ARGS]`:
/// J1, D1, the dead band and the controller's recommended parameters for any plant FMU.
pub fn identify(args: &[String]) -> Result {
    if !args.iter().any(|a| a == "--plant" || a == "--ssd") {
        return Err(crate::help(Some("identify")).into());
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
    let python = pack_while_matplotlib_installs()?;
    run_master(&with_host_fmus("loop", args), Some(&python))
}

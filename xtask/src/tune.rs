//! `cargo xtask tune`: closed-loop tuning of the controller's parameters on the user's plant
//! (docs/tune.md), from a study TOML with a `[tune]` section or from the plant flags `identify`
//! and `loop` take. Builds what `study` builds and `closed-loop` (identify runs first when no
//! start point is given), then hands over to the Python tuner `studies/runner/tune_cli.py`,
//! which runs the trials on Dask and writes `DIR/trials.csv`, `DIR/controller.ssv` and a report.

use crate::Result;

pub const USAGE: &str = "usage: cargo xtask tune (FILE.toml | --plant PATH [--input .. --position .. --velocity .. --amplifier FMU --coils A,B] [--controller-params FILE.ssv] [--reference-csv FILE.csv] [--tune J1,D1,..] [--range NAME=LO:HI]) --out DIR [--workers N] [--scheduler tcp://HOST:PORT] [--budget N] [--seed N]";

pub fn tune(args: &[String]) -> Result {
    if !args.iter().any(|a| a == "--out") {
        return Err(USAGE.into());
    }
    crate::study::python_runner(
        "runner.tune_cli",
        &["closed-loop-batch", "closed-loop"],
        args,
    )
}

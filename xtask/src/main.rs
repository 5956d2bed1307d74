//! `cargo xtask <task>`: the project's developer tasks.
//!
//! - `fmu`      builds the FMUs in release mode for linux64 and win64, packs `target/fmu/*.fmu` (FMI 2.0)
//!   and `target/fmu/fmi3/*.fmu` (FMI 3.0)
//!   (`--host`: this host's platform only, a quicker build for development)
//! - `embedded` the controller core on a Cortex-M4F: builds its C library and the test firmware
//!   for thumbv7em-none-eabihf, replays the FMU's closed loop in QEMU (u bit for bit), measures it
//! - `setup`    installs what the builds and tests need on a fresh machine (see setup.rs)
//! - `test`     runs `setup`, then every test, the demo and every benchmark
//! - `bench`    every benchmark of `benches/README.md`, as its table shows it
//! - `demo`     the paper's closed loop end to end
//! - `identify` fits J1 and D1 of eq. 32 to any plant FMU through a mapping
//! - `loop`     the closed loop on the user's plant FMU
//! - `study`    a robustness study (parameter sweep, Monte Carlo) on Dask (studies/)
//! - `wheel`    the Python wheel `target/wheels/tsmcspo_fmu-*.whl`: FMUs, master, API (docs/python.md)

mod bench;
mod demo;
mod embedded;
mod fresh;
mod pack;
mod pack3;
mod setup;
mod ssp;
mod study;
mod wheel;

use std::process::ExitCode;

type Result<T = ()> = std::result::Result<T, Box<dyn std::error::Error>>;

fn usage() -> &'static str {
    "usage: cargo xtask <fmu [--host] | embedded | setup | test | bench | demo | identify --plant PATH.fmu | loop --plant PATH.fmu | study FILE --out DIR | wheel>\n  fmu also writes target/fmu/hydraulic_servo_tsmcspo.ssp (the loop) and hydraulic_servo_split.ssp (the plant as valve + cylinder); --host packs this host's binary only"
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => match args[1..].iter().map(String::as_str).collect::<Vec<_>>()[..] {
            [] => ssp::pack_with_systems(pack::Scope::AllPlatforms),
            ["--host"] => ssp::pack_with_systems(pack::Scope::HostOnly),
            _ => Err(usage().into()),
        },
        Some("setup") => setup::setup(),
        Some("embedded") => embedded::embedded(),
        Some("demo") => demo::demo(&args[1..]),
        Some("identify") => demo::identify(&args[1..]),
        Some("loop") => demo::plant_loop(&args[1..]),
        Some("test") => setup::run_all_tests(),
        Some("bench") => bench::bench(),
        Some("study") => study::study(&args[1..]),
        Some("wheel") if args.len() == 1 => wheel::wheel(),
        _ => Err(usage().into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

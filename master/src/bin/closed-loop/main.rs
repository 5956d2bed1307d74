//! `closed-loop`: the native master of the TSMCSPO loop.
//!
//! ```text
//! closed-loop demo [--fmu-dir DIR] [--out DIR] [--no-plots]
//! closed-loop identify (--ssd FILE.ssd | --plant PATH.fmu [--input NAME[:GAIN[:OFFSET]] --position NAME[:GAIN] [--velocity NAME[:GAIN]]])
//!                      [--param NAME=VALUE ...] [--model N] [--amplitude A] [--offset U0] [--out DIR]
//! closed-loop loop     (the same plant options) [--controller-params FILE.ssv] [--reference-csv FILE.csv] [--law LAW] [--out DIR]
//! closed-loop run --law LAW [--section 4|5] [--lambda-d X] [--j1 X --d1 X] [--h H] [--t-end T]
//!                  [--controller-interface co-simulation|scheduled-execution] --out FILE.csv
//! closed-loop bench [--repeat N]
//! ```
//!
//! This file is the command line; each command is a module beside it ([`demo`], [`identify`],
//! [`plant_loop`], [`run`], [`bench`]), with what they share in [`shared`] and the plant the
//! command line names in [`plant`].

mod bench;
mod demo;
mod identify;
mod plant;
mod plant_loop;
mod run;
mod shared;

use clap::{Args, Parser, Subcommand, ValueEnum};
use closed_loop::Result;
use closed_loop::ident::Excitation;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "closed-loop",
    about = "Native FMI 2.0 master of the TSMCSPO loop: the paper's demo, identification and the loop on any plant FMU"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Section 4's Table 2, Section 5's analogue, Figure 2 and the plots.
    Demo {
        #[arg(long)]
        fmu_dir: Option<PathBuf>,
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long)]
        no_plots: bool,
    },
    /// Identify J1, D1 (and D1_retract, the dead band) of any plant FMU through a mapping and
    /// recommend the controller's parameters.
    Identify {
        #[command(flatten)]
        plant: PlantArgs,
        #[command(flatten)]
        excitation: ExcitationArgs,
        /// Write identified.txt and controller.ssv (the recommended parameters) here.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The closed loop on any plant FMU through a mapping, with the demo's metrics and plot.
    Loop {
        #[command(flatten)]
        plant: PlantArgs,
        #[command(flatten)]
        excitation: ExcitationArgs,
        /// Controller parameters (an .ssv, e.g. identify's controller.ssv); identify runs first without it.
        #[arg(long)]
        controller_params: Option<PathBuf>,
        /// Reference from a CSV (columns t, theta_ref [, omega_ref, alpha_ref], controller units),
        /// else the built-in Figure 6 reference from the plant's start position.
        #[arg(long)]
        reference_csv: Option<PathBuf>,
        #[arg(long, default_value = "TSMCSPO")]
        law: String,
        #[arg(long, default_value_t = 40.0)]
        t_end: f64,
        #[arg(long)]
        fmu_dir: Option<PathBuf>,
        /// Where loop.csv, loop.png and metrics.txt go (default target/plant-loop).
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long)]
        no_plots: bool,
    },
    /// One loop of the paper's scenarios to CSV.
    Run {
        #[arg(long, default_value = "TSMCSPO")]
        law: String,
        #[arg(long, default_value_t = 4)]
        section: u8,
        #[arg(long)]
        lambda_d: Option<f64>,
        #[arg(long)]
        j1: Option<f64>,
        #[arg(long)]
        d1: Option<f64>,
        #[arg(long)]
        h: Option<f64>,
        #[arg(long)]
        t_end: Option<f64>,
        #[arg(long)]
        fmu_dir: Option<PathBuf>,
        /// The controller FMU: FMI 2.0 Co-Simulation `tsmcspo.fmu`, or the FMI 3.0 Scheduled
        /// Execution `fmi3/tsmcspo_clocked.fmu`, whose clock ticks once per step (h = Ts).
        #[arg(long, value_enum, default_value_t = ControllerInterface::CoSimulation)]
        controller_interface: ControllerInterface,
        /// The coupling order: gauss-seidel (controller, then plant with the new u), or jacobi
        /// (both step, then exchange, as OSP libcosim, Ecos and fmpy.ssp do: u one step late).
        #[arg(long, value_enum, default_value_t = CouplingArg::GaussSeidel)]
        coupling: CouplingArg,
        #[arg(long)]
        out: PathBuf,
    },
    /// The 40 s loop's speed.
    Bench {
        #[arg(long, default_value_t = 5)]
        repeat: usize,
        #[arg(long)]
        fmu_dir: Option<PathBuf>,
    },
}

/// Which of the controller's FMUs a loop runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ControllerInterface {
    CoSimulation,
    ScheduledExecution,
}

/// `closed_loop::coupling::Coupling` on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CouplingArg {
    GaussSeidel,
    Jacobi,
}

impl CouplingArg {
    pub fn coupling(self) -> closed_loop::coupling::Coupling {
        match self {
            CouplingArg::GaussSeidel => closed_loop::coupling::Coupling::GaussSeidel,
            CouplingArg::Jacobi => closed_loop::coupling::Coupling::Jacobi,
        }
    }
}

/// Which plant FMU and how it maps to the controller.
#[derive(Args)]
pub struct PlantArgs {
    /// An SSP .ssd with the connections (and their LinearTransformations) and parameter bindings.
    #[arg(long)]
    ssd: Option<PathBuf>,
    /// The plant: one FMU (.fmu), or an SSP system (.ssp, .ssd, or a folder with
    /// SystemStructure.ssd); overrides the .ssd's component source.
    #[arg(long)]
    plant: Option<PathBuf>,
    /// The plant input that receives u: NAME[:GAIN[:OFFSET]] (plant input = GAIN*u + OFFSET).
    /// In a system: a top input connector, or a connector inside (`axis.valve.i`), whose
    /// incoming connection (a stimulus) the command replaces.
    #[arg(long)]
    input: Option<String>,
    /// The plant output that is the position: NAME[:GAIN] (theta = GAIN*output); GAIN may be deg.
    /// In a system: a top output connector or a connector inside (`axis.cylinder.x`).
    #[arg(long)]
    position: Option<String>,
    /// The plant output that is the velocity: NAME[:GAIN]; GAIN may be deg or rpm.
    #[arg(long)]
    velocity: Option<String>,
    /// A two-coil valve's amplifier card (an FMU with input u in V and outputs i_a, i_b) put
    /// between the command and the coils of a system: the command goes to its u.
    #[arg(long)]
    amplifier: Option<PathBuf>,
    /// The connectors the amplifier's i_a and i_b drive: A,B (e.g. axis.coil_a,axis.coil_b);
    /// their incoming connections (a stimulus) are replaced, units converted.
    #[arg(long)]
    coils: Option<String>,
    /// A system's components step this many times per step (each h/N), the command held:
    /// a coupling finer than the controller's sample period (default 1).
    #[arg(long)]
    substeps: Option<usize>,
    /// The communication step in s (default 0.002, the controller's sample period).
    #[arg(long)]
    step: Option<f64>,
    /// A start value for a plant parameter, NAME=VALUE (repeatable).
    #[arg(long = "param")]
    params: Vec<String>,
    /// Shorthand for --param model=N (the project's plant).
    #[arg(long)]
    model: Option<i32>,
}

#[derive(Args)]
pub struct ExcitationArgs {
    /// PRBS amplitude in the controller's unit (V); steps are +-1 and +-2 times it.
    #[arg(long, default_value_t = 1.0)]
    amplitude: f64,
    /// PRBS mean and step center (V): a plant that needs a holding command.
    #[arg(long, default_value_t = 0.0)]
    offset: f64,
    /// Centering feedback (V per controller unit of position) that bounds a drifting plant.
    #[arg(long, default_value_t = 2.0)]
    kp: f64,
    #[arg(long, default_value_t = 20.0)]
    duration: f64,
}

impl ExcitationArgs {
    pub fn excitation(&self) -> Result<Excitation> {
        for (name, x) in [
            ("--amplitude", self.amplitude),
            ("--offset", self.offset),
            ("--kp", self.kp),
            ("--duration", self.duration),
        ] {
            if !x.is_finite() {
                return Err(format!("{name} {x}: not a finite number").into());
            }
        }
        if self.amplitude <= 0.0 || self.duration < 1.0 {
            return Err("--amplitude must be > 0 and --duration >= 1 s".into());
        }
        Ok(Excitation {
            amplitude: self.amplitude,
            offset: self.offset,
            kp: self.kp,
            duration: self.duration,
            ..Excitation::default()
        })
    }
}

fn fmu_dir(dir: &Option<PathBuf>) -> PathBuf {
    dir.clone().unwrap_or_else(closed_loop::fmu_dir)
}

fn main() -> ExitCode {
    closed_loop::fmu::init_logging();
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Demo {
            fmu_dir: dir,
            out,
            no_plots,
        } => demo::demo(&fmu_dir(dir), out.as_deref(), *no_plots),
        Command::Identify {
            plant,
            excitation,
            out,
        } => identify::identify_cmd(plant, excitation, out.as_deref()),
        Command::Loop {
            plant,
            excitation,
            controller_params,
            reference_csv,
            law,
            t_end,
            fmu_dir: dir,
            out,
            no_plots,
        } => plant_loop::loop_cmd(&plant_loop::LoopArgs {
            plant,
            excitation,
            controller_params: controller_params.as_deref(),
            reference_csv: reference_csv.as_deref(),
            law,
            t_end: *t_end,
            fmu_dir: fmu_dir(dir),
            out: out
                .clone()
                .unwrap_or_else(|| closed_loop::target_dir().join("plant-loop")),
            plots: !no_plots,
        }),
        Command::Run {
            law,
            section,
            lambda_d,
            j1,
            d1,
            h,
            t_end,
            fmu_dir: dir,
            controller_interface,
            coupling,
            out,
        } => run::run_cmd(
            &fmu_dir(dir),
            law,
            *section,
            *lambda_d,
            j1.zip(*d1),
            *h,
            *t_end,
            *controller_interface,
            coupling.coupling(),
            out,
        ),
        Command::Bench {
            repeat,
            fmu_dir: dir,
        } => bench::bench(&fmu_dir(dir), *repeat),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("closed-loop: {e}");
            let text = e.to_string();
            if text.contains("undefined symbol: _Py") || text.contains("undefined symbol: Py") {
                eprintln!(
                    "closed-loop: this FMU embeds a Python interpreter (e.g. exported by pythonfmu) and needs libpython in the process: run with LD_PRELOAD=<path of libpython3.x.so.1.0 of the Python it was built with>"
                );
            }
            ExitCode::FAILURE
        }
    }
}

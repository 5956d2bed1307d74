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

use clap::{Args, Parser, Subcommand, ValueEnum};
use closed_loop::bode;
use closed_loop::coupling::{self, Coupling, ReferenceSamples, transform};
use closed_loop::ident::{self, Excitation, Identified, Recommendation};
use closed_loop::mapping::{self, Mapping, VarInfo};
use closed_loop::metrics::{self, DEG, Metrics};
use closed_loop::scenarios::{self, LAWS, PAPER_RIG};
use closed_loop::{Fmu, LoopConfig, Result, Trace, Value, run_loop};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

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

/// `closed_loop::coupling::Coupling` on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum CouplingArg {
    GaussSeidel,
    Jacobi,
}

/// Which of the controller's FMUs a loop runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum ControllerInterface {
    CoSimulation,
    ScheduledExecution,
}

/// Which plant FMU and how it maps to the controller.
#[derive(Args)]
struct PlantArgs {
    /// An SSP .ssd with the connections (and their LinearTransformations) and parameter bindings.
    #[arg(long)]
    ssd: Option<PathBuf>,
    /// The plant FMU (overrides the .ssd's component source).
    #[arg(long)]
    plant: Option<PathBuf>,
    /// The plant input that receives u: NAME[:GAIN[:OFFSET]] (plant input = GAIN*u + OFFSET).
    #[arg(long)]
    input: Option<String>,
    /// The plant output that is the position: NAME[:GAIN] (theta = GAIN*output); GAIN may be deg.
    #[arg(long)]
    position: Option<String>,
    /// The plant output that is the velocity: NAME[:GAIN]; GAIN may be deg or rpm.
    #[arg(long)]
    velocity: Option<String>,
    /// A start value for a plant parameter, NAME=VALUE (repeatable).
    #[arg(long = "param")]
    params: Vec<String>,
    /// Shorthand for --param model=N (the project's plant).
    #[arg(long)]
    model: Option<i32>,
}

#[derive(Args)]
struct ExcitationArgs {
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
    fn excitation(&self) -> Result<Excitation> {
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

/// A plant resolved from the command line: the FMU, its variables, the mapping and the typed
/// parameters.
struct Plant {
    fmu: Fmu,
    vars: HashMap<String, VarInfo>,
    mapping: Mapping,
    params: Vec<(String, Value)>,
}

impl PlantArgs {
    fn resolve(&self) -> Result<Plant> {
        let mut params = self.params.clone();
        if let Some(m) = self.model {
            params.push(format!("model={m}"));
        }
        let mut mapping = match (&self.ssd, &self.input, &self.position) {
            (Some(ssd), None, None) => {
                let mut m = Mapping::from_ssd(ssd)?;
                m.plant_params.extend(mapping::parse_params(&params)?);
                m
            }
            (Some(_), _, _) => {
                return Err(
                    "give the mapping either as --ssd or as --input/--position, not both".into(),
                );
            }
            (None, Some(i), Some(p)) => Mapping::from_cli(i, p, self.velocity.as_deref(), &params)?,
            (None, None, None) => {
                // The project's own names: u in, theta and omega out.
                let mut m = Mapping::hydraulic_servo(false);
                m.plant_params = mapping::parse_params(&params)?;
                m.measured = None;
                m
            }
            _ => return Err("the command-line mapping needs both --input and --position".into()),
        };
        if let Some(p) = &self.plant {
            mapping.plant = Some(p.clone());
        }
        let path = mapping.plant.clone().ok_or(
            "no plant FMU: give --plant PATH.fmu (or an .ssd whose plant component has a source)",
        )?;
        let vars = mapping::model_variables(&path)?;
        if mapping
            .measured
            .as_ref()
            .is_some_and(|m| !vars.contains_key(&m.name))
        {
            mapping.measured = None;
        }
        mapping.check(&vars)?;
        let params = mapping.typed_plant_params(&vars)?;
        Ok(Plant {
            fmu: Fmu::load(&path)?,
            vars,
            mapping,
            params,
        })
    }
}

fn load(dir: &Path, name: &str) -> Result<Fmu> {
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
        } => demo(&fmu_dir(dir), out.as_deref(), *no_plots),
        Command::Identify {
            plant,
            excitation,
            out,
        } => identify_cmd(plant, excitation, out.as_deref()),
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
        } => loop_cmd(&LoopArgs {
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
        } => run_cmd(
            &fmu_dir(dir),
            law,
            *section,
            *lambda_d,
            j1.zip(*d1),
            *h,
            *t_end,
            *controller_interface,
            match coupling {
                CouplingArg::GaussSeidel => Coupling::GaussSeidel,
                CouplingArg::Jacobi => Coupling::Jacobi,
            },
            out,
        ),
        Command::Bench {
            repeat,
            fmu_dir: dir,
        } => bench(&fmu_dir(dir), *repeat),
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

/// Runs one loop with a progress line.
fn timed_run(controller: &Fmu, plant: &Fmu, cfg: &LoopConfig) -> Result<Trace> {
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

fn metrics_of(trace: &Trace) -> Metrics {
    metrics::metrics(&trace.t(), &trace.error())
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// The nonlinear plant's identification, as the demo and `identify` run it.
fn identify_plant(plant: &Fmu, params: &[(String, Value)]) -> Result<Identified> {
    ident::identify(plant, params, &Excitation::default())
}

fn demo(dir: &Path, out: Option<&Path>, no_plots: bool) -> Result {
    let out = out
        .map(Path::to_path_buf)
        .unwrap_or_else(closed_loop::demo_dir);
    std::fs::create_dir_all(&out)?;
    let controller = load(dir, "tsmcspo")?;
    let plant = load(dir, "hydraulic_servo")?;
    let total = Instant::now();

    println!("Section 4: reduced plant (model = 1), Figure 6 reference, 0-40 s, h = 2 ms");
    let mut table = Vec::new();
    for (law, _) in LAWS {
        let cfg = scenarios::section4(law)?;
        let trace = timed_run(&controller, &plant, &cfg)?;
        trace.write_csv(&out.join(format!("section4_{law}.csv")))?;
        table.push((law, metrics_of(&trace)));
    }
    let t2 = metrics::table2(&table);
    println!("\n{t2}");
    println!(
        "The TSMC row does not reproduce: with eta2 = 0.6 above the perturbation's bound TSMC tracks \
almost exactly in SI units (see docs/loop.md)."
    );
    std::fs::write(out.join("table2.txt"), &t2)?;

    println!("\nIdentification of J1, D1 on the nonlinear plant (model = 2), PRBS +-1 V, 20 s");
    let params = vec![("model".to_string(), Value::Int(2))];
    let id = identify_plant(&plant, &params)?;
    print!("{}", id.report());
    let theta_start = scenarios::start_value(&plant, "theta_start")?;

    println!(
        "\nSection 5 analogue: nonlinear plant, encoder, |u| <= 10 V, sat switching eps_c = 0.2, Gamma = 1, \
J1 = {:.4e}, D1 = {:.4}, reference from theta_start = {:.3} deg",
        id.j1,
        id.d1,
        theta_start * DEG
    );
    let mut rig = Vec::new();
    for (law, lambda_d, paper) in PAPER_RIG {
        let cfg = scenarios::section5(law, lambda_d, id.j1, id.d1, theta_start)?;
        let trace = timed_run(&controller, &plant, &cfg)?;
        trace.write_csv(&out.join(format!("section5_{law}_ld{lambda_d}.csv")))?;
        let m = metrics_of(&trace);
        let umax = max_abs(&trace.column("u"));
        rig.push((law, lambda_d, paper, m, umax));
    }
    // Beyond the paper: TSMCSPO with direction-dependent damping, D1 of each direction from
    // identify's step experiment (docs/controller.md, eq. 34a-34c).
    let steady = id
        .steady
        .ok_or("identify did not run its step experiment (no direction split)")?;
    let mut asym = Vec::new();
    for lambda_d in [10.0, 20.0] {
        let cfg = scenarios::section5_asymmetric(
            "TSMCSPO",
            lambda_d,
            id.j1,
            steady.d1_extend,
            steady.d1_retract,
            theta_start,
        )?;
        let trace = timed_run(&controller, &plant, &cfg)?;
        trace.write_csv(&out.join(format!("section5_TSMCSPO_asymmetry_ld{lambda_d}.csv")))?;
        let m = metrics_of(&trace);
        let umax = max_abs(&trace.column("u"));
        asym.push((lambda_d, m, umax));
    }
    let mut s5 = String::from(
        "Section 5 analogue (ours on the nonlinear plant FMU | paper's rig), degrees\n",
    );
    s5.push_str(&format!(
        "{:<22}{:>6}{:>26}{:>14}{:>12}{:>10}\n",
        "law", "ld", "max error 1-25 s | rig", "t of max", "ss error", "max |u|"
    ));
    for (law, lambda_d, paper, m, umax) in &rig {
        s5.push_str(&format!(
            "{:<22}{:>6}{:>26}{:>14.2}{:>12.5}{:>10.3}\n",
            law,
            lambda_d,
            format!("{:.4} | {:.4}", m.max_error, paper),
            m.t_max_error,
            m.steady_state,
            umax
        ));
    }
    s5.push_str(&format!(
        "Beyond the paper (asymmetry = direction, D1 = {:.4} extending, D1_retract = {:.4} retracting, from identify's steps):\n",
        steady.d1_extend, steady.d1_retract
    ));
    for (lambda_d, m, umax) in &asym {
        let base = rig
            .iter()
            .find(|(law, ld, ..)| *law == "TSMCSPO" && ld == lambda_d)
            .map(|(_, _, _, m, _)| m.max_error)
            .unwrap_or(f64::NAN);
        s5.push_str(&format!(
            "{:<22}{:>6}{:>26}{:>14.2}{:>12.5}{:>10.3}\n",
            "TSMCSPO + asymmetry",
            lambda_d,
            format!(
                "{:.4} ({:+.0} % vs {:.4})",
                m.max_error,
                100.0 * (m.max_error / base - 1.0),
                base
            ),
            m.t_max_error,
            m.steady_state,
            umax
        ));
    }
    println!("\n{s5}");
    std::fs::write(out.join("section5.txt"), &s5)?;

    println!("Figure 2: Psi_hat/Psi of the controller FMU's observer vs eq. 16");
    let mut csv =
        String::from("lambda_d,omega,gain_db,phase_deg,theory_gain_db,theory_phase_deg\n");
    for lambda_d in [10.0, 20.0] {
        let start = Instant::now();
        let points = bode::sweep(&controller, lambda_d)?;
        let worst =
            points
                .iter()
                .filter(|p| p.omega <= 10.0)
                .fold((0.0_f64, 0.0_f64), |(g, ph), p| {
                    (
                        g.max((p.gain_db - p.theory_gain_db).abs()),
                        ph.max((p.phase_deg - p.theory_phase_deg).abs()),
                    )
                });
        println!(
            "  ran bode lambda_d = {lambda_d:<4} {} frequencies in {:.3} s; up to 10 rad/s within {:.3} dB and {:.2} deg of eq. 16",
            points.len(),
            start.elapsed().as_secs_f64(),
            worst.0,
            worst.1
        );
        for p in points {
            csv.push_str(&format!(
                "{lambda_d},{:e},{:e},{:e},{:e},{:e}\n",
                p.omega, p.gain_db, p.phase_deg, p.theory_gain_db, p.theory_phase_deg
            ));
        }
    }
    std::fs::write(out.join("bode.csv"), csv)?;
    std::fs::write(out.join("identified.txt"), id.report())?;

    if !no_plots {
        plots(&[out.as_os_str()])?;
    }
    println!(
        "\ndemo done in {:.1} s; CSVs and plots in {}",
        total.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}

/// Runs master/plot.py with the project's venv Python (or $TSMCSPO_PYTHON, or python3).
fn plots(args: &[&std::ffi::OsStr]) -> Result {
    let root = closed_loop::workspace_root();
    let python = std::env::var_os("TSMCSPO_PYTHON")
        .map(PathBuf::from)
        .or_else(|| {
            let venv = root.join(".venv").join("bin").join("python");
            venv.exists().then_some(venv)
        })
        .unwrap_or_else(|| PathBuf::from("python3"));
    let status = std::process::Command::new(&python)
        .arg(root.join("master").join("plot.py"))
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

fn identify_cmd(plant: &PlantArgs, excitation: &ExcitationArgs, out: Option<&Path>) -> Result {
    let p = plant.resolve()?;
    let ex = excitation.excitation()?;
    let rec = identify_through(&p, &ex)?;
    // The summary lines scripts read (fmu-test/loop_helpers.py), as before the mapping.
    println!(
        "controller parameters: J1 = {:.6e}, D1 = {:.6}",
        rec.j1, rec.d1
    );
    if let Some(st) = &rec.id.steady {
        println!(
            "  with asymmetry = 1 (direction): D1 = {:.6}, D1_retract = {:.6}",
            st.d1_extend, st.d1_retract
        );
    }
    if let Some(dir) = out {
        std::fs::create_dir_all(dir)?;
        std::fs::write(dir.join("identified.txt"), rec.report())?;
        mapping::write_ssv(&dir.join("controller.ssv"), "identified", &rec.parameters())?;
        println!(
            "wrote {} and {}",
            dir.join("identified.txt").display(),
            dir.join("controller.ssv").display()
        );
    }
    match &rec.refusal {
        Some(r) => Err(format!("identification refused: {r}").into()),
        None => Ok(()),
    }
}

/// Identification as `identify` prints it.
fn identify_through(p: &Plant, ex: &Excitation) -> Result<Recommendation> {
    let m = &p.mapping;
    println!(
        "identify {}: input `{}` = {} * u + {}, position theta = {} * `{}`; velocity: {}",
        p.fmu.path().display(),
        m.input.name,
        m.input.gain,
        m.input.offset,
        m.position.gain,
        m.position.name,
        m.velocity_source()
    );
    println!(
        "  PRBS {} +- {} V with random holds of 1-100 steps, centering feedback {} V/rad, {} s at 2 ms; then steps of +-1, +-2 x {} V around {} V",
        ex.offset, ex.amplitude, ex.kp, ex.duration, ex.amplitude, ex.offset
    );
    let rec = ident::identify_mapped(&p.fmu, m, &p.params, ex, m.u_max(&p.vars))?;
    print!("{}", rec.report());
    Ok(rec)
}

struct LoopArgs<'a> {
    plant: &'a PlantArgs,
    excitation: &'a ExcitationArgs,
    controller_params: Option<&'a Path>,
    reference_csv: Option<&'a Path>,
    law: &'a str,
    t_end: f64,
    fmu_dir: PathBuf,
    out: PathBuf,
    plots: bool,
}

/// The plant's mapped position at its start (fresh instance, after initialization).
fn start_position(p: &Plant) -> Result<f64> {
    let mut s = p.fmu.instantiate("start_position")?;
    for (name, v) in &p.params {
        s.set(name, *v)?;
    }
    s.setup_experiment(0.0, 1.0)?;
    s.enter_initialization_mode()?;
    s.exit_initialization_mode()?;
    let y = s.get_real(&p.mapping.position.name)?;
    s.terminate()?;
    Ok(transform(&p.mapping.position, y))
}

fn loop_cmd(a: &LoopArgs) -> Result {
    let p = a.plant.resolve()?;
    let controller = load(&a.fmu_dir, "tsmcspo")?;
    let cvars = mapping::model_variables(controller.path())?;
    let mut cparams: Vec<(String, String)> = p.mapping.controller_params.clone();
    match a.controller_params {
        Some(ssv) => {
            println!("controller parameters from {}", ssv.display());
            cparams.extend(mapping::read_ssv(ssv)?);
        }
        None => {
            println!("no --controller-params: identifying the plant first");
            let rec = identify_through(&p, &a.excitation.excitation()?)?;
            if let Some(r) = &rec.refusal {
                return Err(format!("identification refused, so no loop: {r}").into());
            }
            cparams.extend(rec.parameters().into_iter().map(|(n, v)| {
                let text = match v {
                    Value::Real(x) => format!("{x:e}"),
                    Value::Int(i) => i.to_string(),
                };
                (n, text)
            }));
        }
    }
    let law = scenarios::law_value(a.law)?;
    let mut cfg = LoopConfig::new("plant_loop");
    cfg.t_end = a.t_end;
    cfg = cfg
        .controller("controller", Value::Int(law))
        .controller("switching", Value::Int(2))
        .controller("eps_c", Value::Real(0.2))
        .controller("gamma", Value::Real(1.0));
    let theta0 = start_position(&p)?;
    match a.reference_csv {
        Some(csv) => {
            cfg.reference = Some(ReferenceSamples::from_csv(csv)?);
            cfg = cfg.controller("reference", Value::Int(0));
            println!(
                "reference: {} (controller inputs theta_ref, omega_ref, alpha_ref)",
                csv.display()
            );
        }
        None => {
            cfg = cfg
                .controller("reference", Value::Int(1))
                .controller("theta_d0", Value::Real(theta0));
            println!(
                "reference: the built-in Figure 6 trajectory from the plant's start, theta_d0 = {theta0:.6} rad"
            );
        }
    }
    if !cparams.iter().any(|(n, _)| n == "u_max") {
        if let Some(u) = p.mapping.u_max(&p.vars) {
            cparams.push(("u_max".into(), format!("{u:e}")));
        }
    }
    for (n, v) in mapping::typed(&cparams, &cvars, "controller")? {
        cfg = cfg.controller(&n, v);
    }
    for (n, v) in &p.params {
        cfg = cfg.plant(n, *v);
    }
    println!("velocity: {}", p.mapping.velocity_source());
    let u_max = cfg
        .controller
        .iter()
        .find(|(n, _)| n == "u_max")
        .and_then(|(_, v)| match v {
            Value::Real(x) => Some(*x),
            Value::Int(_) => None,
        })
        .unwrap_or(1000.0);
    cfg.plant_mapping = Some(p.mapping.clone());
    let trace = timed_run(&controller, &p.fmu, &cfg)?;
    std::fs::create_dir_all(&a.out)?;
    let csv = a.out.join("loop.csv");
    trace.write_csv(&csv)?;
    let m = metrics_of(&trace);
    let text = format!(
        "{} on {}: max error 1-25 s {:.5} deg at {:.2} s (start-up {:.5} deg), steady state {:.6} deg, undershoot {:.5} deg, settling {:.2} s, max |u| {:.3} V of u_max {u_max}\n",
        a.law,
        p.fmu.path().display(),
        m.max_error,
        m.t_max_error,
        m.startup,
        m.steady_state,
        m.undershoot,
        m.settling_time,
        max_abs(&trace.column("u"))
    );
    print!("{text}");
    let warnings = coupling::diagnose(&trace, u_max);
    for w in &warnings {
        println!("WARNING: {w}");
    }
    let mut all = text;
    for w in &warnings {
        all.push_str(&format!("WARNING: {w}\n"));
    }
    std::fs::write(a.out.join("metrics.txt"), all)?;
    println!("wrote {}", csv.display());
    if a.plots {
        plots(&["--run".as_ref(), csv.as_os_str()])?;
    }
    Ok(())
}

/// One loop to CSV, for the tests (fmpy's comparison) and for users.
#[allow(clippy::too_many_arguments)]
fn run_cmd(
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

/// The 40 s loop's speed in the native master.
fn bench(dir: &Path, repeat: usize) -> Result {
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

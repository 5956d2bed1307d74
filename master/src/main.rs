//! `closed-loop`: the native master of the TSMCSPO loop.
//!
//! ```text
//! closed-loop demo [--fmu-dir DIR] [--out DIR] [--no-plots]
//! closed-loop identify --plant PATH.fmu [--model N] [--param NAME=VALUE ...]
//! closed-loop run --law LAW [--section 4|5] [--lambda-d X] [--j1 X --d1 X] [--h H] [--t-end T] --out FILE.csv
//! closed-loop bench [--repeat N]
//! ```

use closed_loop::bode;
use closed_loop::ident::{self, Excitation, Identified};
use closed_loop::metrics::{self, DEG, Metrics};
use closed_loop::scenarios::{self, LAWS, PAPER_RIG};
use closed_loop::{Fmu, LoopConfig, Result, Trace, Value, run_loop};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: closed-loop demo [--fmu-dir DIR] [--out DIR] [--no-plots]
       closed-loop identify --plant PATH.fmu [--model N] [--param NAME=VALUE ...]
       closed-loop run --law LAW [--section 4|5] [--lambda-d X] [--j1 X] [--d1 X] [--h H] [--t-end T] [--fmu-dir DIR] --out FILE.csv
       closed-loop bench [--repeat N] [--fmu-dir DIR]";

struct Args(Vec<String>);

impl Args {
    fn value(&self, flag: &str) -> Option<String> {
        self.0
            .iter()
            .position(|a| a == flag)
            .and_then(|i| self.0.get(i + 1).cloned())
    }
    fn values(&self, flag: &str) -> Vec<String> {
        self.0
            .iter()
            .enumerate()
            .filter(|(_, a)| *a == flag)
            .filter_map(|(i, _)| self.0.get(i + 1).cloned())
            .collect()
    }
    fn has(&self, flag: &str) -> bool {
        self.0.iter().any(|a| a == flag)
    }
    fn f64(&self, flag: &str) -> Result<Option<f64>> {
        self.value(flag)
            .map(|v| {
                v.parse::<f64>()
                    .map_err(|e| format!("{flag} {v}: {e}").into())
            })
            .transpose()
    }
    fn fmu_dir(&self) -> PathBuf {
        self.value("--fmu-dir")
            .map(PathBuf::from)
            .unwrap_or_else(closed_loop::fmu_dir)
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

fn main() -> ExitCode {
    closed_loop::fmu::init_logging();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let a = Args(args.clone());
    let result = match args.first().map(String::as_str) {
        Some("demo") => demo(&a),
        Some("identify") => identify_cmd(&a),
        Some("run") => run_cmd(&a),
        Some("bench") => bench(&a),
        _ => Err(USAGE.into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("closed-loop: {e}");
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

fn demo(a: &Args) -> Result {
    let dir = a.fmu_dir();
    let out = a
        .value("--out")
        .map(PathBuf::from)
        .unwrap_or_else(closed_loop::demo_dir);
    std::fs::create_dir_all(&out)?;
    let controller = load(&dir, "tsmcspo")?;
    let plant = load(&dir, "hydraulic_servo")?;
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

    if !a.has("--no-plots") {
        plots(&out)?;
    }
    println!(
        "\ndemo done in {:.1} s; CSVs and plots in {}",
        total.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}

/// Runs master/plot.py with the project's venv Python (or $TSMCSPO_PYTHON, or python3).
fn plots(out: &Path) -> Result {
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
        .arg(out)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if !status.success() {
        return Err(format!(
            "plotting failed ({status}); the CSVs are in {}. `cargo xtask demo` sets up the venv with matplotlib",
            out.display()
        )
        .into());
    }
    Ok(())
}

fn identify_cmd(a: &Args) -> Result {
    let path = a
        .value("--plant")
        .ok_or("identify needs --plant PATH.fmu")?;
    let plant = Fmu::load(Path::new(&path))?;
    let mut params = Vec::new();
    if let Some(m) = a.value("--model") {
        params.push(("model".to_string(), Value::Int(m.parse()?)));
    }
    for p in a.values("--param") {
        let (name, v) = p
            .split_once('=')
            .ok_or_else(|| format!("--param {p}: expected NAME=VALUE"))?;
        params.push((name.to_string(), Value::Real(v.parse()?)));
    }
    let ex = Excitation {
        duration: a.f64("--duration")?.unwrap_or(20.0),
        amplitude: a.f64("--amplitude")?.unwrap_or(1.0),
        kp: a.f64("--kp")?.unwrap_or(2.0),
        ..Excitation::default()
    };
    println!(
        "identify {path}: PRBS +-{} V with random holds of 1-100 steps, centering feedback {} V/rad, {} s at 2 ms",
        ex.amplitude, ex.kp, ex.duration
    );
    let id = ident::identify(&plant, &params, &ex)?;
    print!("{}", id.report());
    println!(
        "controller parameters: J1 = {:.6e}, D1 = {:.6}",
        id.j1, id.d1
    );
    if let Some(st) = &id.steady {
        println!(
            "  with asymmetry = 1 (direction): D1 = {:.6}, D1_retract = {:.6}",
            st.d1_extend, st.d1_retract
        );
    }
    Ok(())
}

/// One loop to CSV, for the tests (fmpy's comparison) and for users.
fn run_cmd(a: &Args) -> Result {
    let dir = a.fmu_dir();
    let controller = load(&dir, "tsmcspo")?;
    let plant = load(&dir, "hydraulic_servo")?;
    let law = a.value("--law").unwrap_or_else(|| "TSMCSPO".into());
    let out = a.value("--out").ok_or("run needs --out FILE.csv")?;
    let mut cfg = match a.value("--section").as_deref() {
        None | Some("4") => scenarios::section4(&law)?,
        Some("5") => {
            let lambda_d = a.f64("--lambda-d")?.unwrap_or(10.0);
            let (j1, d1) = match (a.f64("--j1")?, a.f64("--d1")?) {
                (Some(j), Some(d)) => (j, d),
                _ => {
                    let id = identify_plant(&plant, &[("model".to_string(), Value::Int(2))])?;
                    (id.j1, id.d1)
                }
            };
            let theta_start = scenarios::start_value(&plant, "theta_start")?;
            scenarios::section5(&law, lambda_d, j1, d1, theta_start)?
        }
        Some(s) => return Err(format!("--section {s}: 4 or 5").into()),
    };
    if let Some(h) = a.f64("--h")? {
        cfg.h = h;
    }
    if let Some(t) = a.f64("--t-end")? {
        cfg.t_end = t;
    }
    let trace = timed_run(&controller, &plant, &cfg)?;
    trace.write_csv(Path::new(&out))?;
    let m = metrics_of(&trace);
    println!(
        "  max error {:.5} deg at {:.2} s, steady state {:.6} deg, undershoot {:.5} deg, settling {:.2} s",
        m.max_error, m.t_max_error, m.steady_state, m.undershoot, m.settling_time
    );
    Ok(())
}

/// The 40 s loop's speed in the native master.
fn bench(a: &Args) -> Result {
    let dir = a.fmu_dir();
    let controller = load(&dir, "tsmcspo")?;
    let plant = load(&dir, "hydraulic_servo")?;
    let repeat: usize = a
        .value("--repeat")
        .map(|r| r.parse())
        .transpose()?
        .unwrap_or(5);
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

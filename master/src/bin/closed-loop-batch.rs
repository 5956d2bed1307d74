//! `closed-loop-batch`: a chunk of closed-loop runs in one process, for the study runner's workers
//! (`studies/runner`). Each run goes through the packed FMUs' C API exactly as `closed-loop run`
//! does (the same [`run_loop`]); the FMUs are unzipped once per chunk, not once per run.
//!
//! ```text
//! stdin:  {"controller_fmu": PATH, "plant_fmu": PATH, "plant_mapping": MAPPING | null,
//!          "runs": [RUN, ...]}
//!   PATH of the plant: one FMU, or an SSP system (.ssp, .ssd, a folder with SystemStructure.ssd)
//!   MAPPING = {"input": "NAME[:GAIN[:OFFSET]]", "position": "NAME[:GAIN]", "velocity": ...,
//!              "amplifier": PATH, "coils": "A,B", "substeps": N}   (the last three optional)
//!          (absent: the own plant's names u, theta / theta_meas, omega; for a wrapper, a
//!          system whose top holds a component `controller`: its connections, and MAPPING may
//!          only give "substeps")
//!   RUN = {"id": "...", "h": 0.002, "t_end": 40.0, "encoder": true,
//!          "controller": {"controller": 4, "lambda_d": 10.0, ...},
//!          "plant": {"model": 2, "beta_e": 1e9, ...},
//!          "window": [1.0, 25.0], "unstable_deg": 10.0, "trace": "PATH.csv" | null,
//!          "reference_csv": "PATH.csv" | null}   (columns t, theta_ref [, omega_ref, alpha_ref],
//!                                                as loop --reference-csv; absent: Figure 6)
//! stdout: one JSON line per run, in input order, as each run finishes:
//!   {"id": "...", "status": "ok" | "saturated" | "unstable" | "fmu_error", "message": "...",
//!    "max_error": deg, "t_max_error": s, "steady_state": deg, "max_u": V,
//!    "startup_error": deg (max |e| before the window; "unstable" is |e| > unstable_deg from the
//!    window's start on, or a value not finite), "settling_time": s,
//!    "rms_error": deg, "time_saturated": s, "sign_changes_per_s": 1/s, "variation_per_s": V/s
//!    (RMS error, time at ±u_max, sign changes and total variation of u, over the window),
//!    "seconds": wall time of the run (for benchmarks; not a result: it differs every time)}
//! ```
//!
//! `closed-loop-batch --serve` keeps the FMUs loaded for many chunks: stdin's first line is a
//! chunk without `runs`, and each line after it a JSON list of runs, answered as above.
//!
//! A run that fails (a parameter the FMU refuses, a failed step) is a line with status
//! `fmu_error` and the error together with the FMUs' log messages; only a broken chunk (bad JSON,
//! an FMU that cannot be loaded) fails the whole command. Numbers are printed in Rust's shortest
//! round-trip form, so the runner reads back exactly the doubles computed here.

use closed_loop::mapping::{Mapping, VarInfo, value_of, var_infos};
use closed_loop::metrics::{DEG, command_figures, metrics_window};
use closed_loop::plant::{
    AMPLIFIER, AMPLIFIER_INPUT, Amplifier, PlantModel, SystemPlant, Wiring, is_system, load_plant,
};
use closed_loop::system::Ports;
use closed_loop::{Fmu, LoopConfig, ReferenceSamples, Result, Trace, run_loop};
use serde_json::{Map, Value as Json, json};
use std::collections::HashMap;
use std::io::{BufRead, Read, Write};
use std::path::Path;
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::Instant;

/// The FMUs' log messages of the current run (the `fmi` crate hands them to the `log` facade).
static MESSAGES: Mutex<Vec<String>> = Mutex::new(Vec::new());

struct CollectingLogger;

impl log::Log for CollectingLogger {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata())
            && let Ok(mut m) = MESSAGES.lock()
            && m.len() < 20
        {
            m.push(record.args().to_string());
        }
    }
    fn flush(&self) {}
}

static LOGGER: CollectingLogger = CollectingLogger;

fn take_messages() -> Vec<String> {
    MESSAGES
        .lock()
        .map(|mut m| std::mem::take(&mut *m))
        .unwrap_or_default()
}

fn number(run: &Map<String, Json>, key: &str, default: f64) -> Result<f64> {
    match run.get(key) {
        None | Some(Json::Null) => Ok(default),
        Some(v) => v
            .as_f64()
            .ok_or_else(|| format!("`{key}` must be a number, not {v}").into()),
    }
}

/// The parameters of one side, typed by its variables.
fn parameters(
    vars: &HashMap<String, VarInfo>,
    run: &Map<String, Json>,
    key: &str,
) -> Result<Vec<(String, closed_loop::Value)>> {
    let mut out = Vec::new();
    if let Some(table) = run.get(key) {
        let table = table
            .as_object()
            .ok_or_else(|| format!("`{key}` must be an object of NAME: number"))?;
        for (name, v) in table {
            let x = v
                .as_f64()
                .ok_or_else(|| format!("{key}.{name} must be a number, not {v}"))?;
            out.push((name.clone(), value_of(vars, name, x, key)?));
        }
    }
    Ok(out)
}

/// The loaded FMUs of a chunk: the controller, the plant (one FMU or a system) with its
/// mapping, and the variables of both.
struct Loaded {
    controller: Fmu,
    controller_vars: HashMap<String, VarInfo>,
    plant: Box<dyn PlantModel>,
    plant_vars: HashMap<String, VarInfo>,
    mapping: Option<Mapping>,
}

fn config(loaded: &Loaded, run: &Map<String, Json>, id: &str) -> Result<LoopConfig> {
    let mut cfg = LoopConfig::new(id);
    cfg.h = number(run, "h", 0.002)?;
    cfg.t_end = number(run, "t_end", 40.0)?;
    if !(cfg.h > 0.0 && cfg.h.is_finite() && cfg.t_end > 0.0 && cfg.t_end.is_finite()) {
        return Err(format!("h = {} and t_end = {} must be > 0", cfg.h, cfg.t_end).into());
    }
    cfg.encoder = run.get("encoder").and_then(Json::as_bool).unwrap_or(false);
    cfg.controller = parameters(&loaded.controller_vars, run, "controller")?;
    match run.get("reference_csv").and_then(Json::as_str) {
        // As `loop --reference-csv`: the samples drive the controller's reference inputs.
        Some(csv) => {
            cfg.reference = Some(ReferenceSamples::from_csv(Path::new(csv))?);
            cfg.controller
                .push(("reference".into(), closed_loop::Value::Int(0)));
        }
        // As `loop` does: the built-in reference starts where the plant starts, unless the
        // run gives theta_d0 (the own plant starts at 0, the controller's default).
        None => {
            cfg.reference_from_plant_start = !cfg.controller.iter().any(|(n, _)| n == "theta_d0");
        }
    }
    cfg.plant = parameters(&loaded.plant_vars, run, "plant")?;
    cfg.plant_mapping = loaded.mapping.clone();
    Ok(cfg)
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// The command limit of the run: its `u_max` if it sets one, else the controller's start value.
fn u_max_of(cfg: &LoopConfig, default: f64) -> f64 {
    cfg.controller
        .iter()
        .find_map(|(n, v)| match (n.as_str(), v) {
            ("u_max", closed_loop::Value::Real(x)) => Some(*x),
            _ => None,
        })
        .unwrap_or(default)
}

fn summary(trace: &Trace, run: &Map<String, Json>, u_max: f64) -> Result<Json> {
    let window = match run.get("window").and_then(Json::as_array) {
        Some(w) if w.len() == 2 => (
            w[0].as_f64().ok_or("window[0] must be a number")?,
            w[1].as_f64().ok_or("window[1] must be a number")?,
        ),
        Some(_) => return Err("window must be [from, to] in s".into()),
        None => (1.0, 25.0),
    };
    let unstable_deg = number(run, "unstable_deg", 10.0)?;
    let t = trace.t();
    let e = trace.error();
    let u = trace.column("u");
    let m = metrics_window(&t, &e, window.0, window.1);
    let c = command_figures(&t, &e, &u, u_max, window.0, window.1);
    let max_u = max_abs(&u);
    // Unstable is judged from the window's start on: a start-up transient (a load acting from
    // t = 0 before the observer has estimated it) is the start-up's figure, not a divergence.
    let from = t.partition_point(|&ti| ti < window.0);
    let startup_error = max_abs(&e[..from]) * DEG;
    let worst_e = max_abs(&e[from..]) * DEG;
    let finite = e.iter().chain(&u).all(|x| x.is_finite());
    let (status, message) = if !finite {
        (
            "unstable",
            "the error or the command is not finite".to_string(),
        )
    } else if worst_e > unstable_deg {
        (
            "unstable",
            format!(
                "|e| reached {worst_e:.4} deg > unstable_deg = {unstable_deg} after t = {} s",
                window.0
            ),
        )
    } else if max_u >= u_max {
        ("saturated", format!("|u| reached u_max = {u_max} V"))
    } else {
        ("ok", String::new())
    };
    Ok(json!({
        "status": status,
        "message": message,
        "max_error": m.max_error,
        "t_max_error": m.t_max_error,
        "steady_state": m.steady_state,
        "max_u": max_u,
        "startup_error": startup_error,
        "settling_time": m.settling_time,
        "rms_error": c.rms_error,
        "time_saturated": c.time_saturated,
        "sign_changes_per_s": c.sign_changes_per_s,
        "variation_per_s": c.variation_per_s,
    }))
}

/// One run: its result line, or the error that made it fail.
fn one_run(loaded: &Loaded, run: &Map<String, Json>, u_max: f64) -> Result<Json> {
    let id = run.get("id").and_then(Json::as_str).unwrap_or("run");
    let cfg = config(loaded, run, id)?;
    let trace = run_loop(&loaded.controller, loaded.plant.as_ref(), &cfg)?;
    if let Some(path) = run.get("trace").and_then(Json::as_str) {
        trace.write_csv(Path::new(path))?;
    }
    summary(&trace, run, u_max_of(&cfg, u_max))
}

/// A chunk's `plant_mapping`: `{"input": "NAME[:GAIN[:OFFSET]]", "position": "NAME[:GAIN]",
/// "velocity": "NAME[:GAIN]"}` (velocity optional), the command line's form.
/// A system's plant_mapping may also put an amplifier card before the coils and step the
/// components finer: "amplifier": PATH, "coils": "A,B" (the command then goes to its `u`
/// unless "input" says otherwise), "substeps": N.
fn mapping_of(m: &Json) -> Result<(Mapping, Option<Amplifier>, usize)> {
    let text = |key: &str| -> Result<Option<&str>> {
        match m.get(key) {
            None | Some(Json::Null) => Ok(None),
            Some(Json::String(s)) => Ok(Some(s.as_str())),
            Some(v) => Err(format!("plant_mapping.{key} must be a string, not {v}").into()),
        }
    };
    let amplifier = match (text("amplifier")?, text("coils")?) {
        (Some(fmu), Some(coils)) => {
            let (a, b) = coils
                .split_once(',')
                .ok_or_else(|| format!("plant_mapping.coils = {coils:?}: expected \"A,B\""))?;
            Some(Amplifier {
                source: fmu.into(),
                coils: [a.trim().to_string(), b.trim().to_string()],
            })
        }
        (None, None) => None,
        _ => return Err("plant_mapping: amplifier and coils go together".into()),
    };
    let input = match (text("input")?, &amplifier) {
        (Some(i), _) => i,
        (None, Some(_)) => AMPLIFIER_INPUT,
        (None, None) => return Err("plant_mapping needs `input`".into()),
    };
    let position = text("position")?.ok_or("plant_mapping needs `position`")?;
    Ok((
        Mapping::from_cli(input, position, text("velocity")?, &[])?,
        amplifier,
        substeps_of(m)?,
    ))
}

/// A plant_mapping's "substeps" (1 when absent).
fn substeps_of(m: &Json) -> Result<usize> {
    Ok(match m.get("substeps") {
        None | Some(Json::Null) => 1,
        Some(n) => n
            .as_u64()
            .filter(|n| (1..=1000).contains(n))
            .ok_or_else(|| format!("plant_mapping.substeps = {n}: a whole number 1..=1000"))?
            as usize,
    })
}

/// `closed-loop-batch --variables PLANT [--amplifier FMU]`: the plant's variables with their
/// start values (a system's bindings applied, under qualified names), and those of the
/// amplifier card the mapping puts in as `amplifier.NAME` (as a run's `plant` table and
/// `--param` name them), as one JSON object, for the study runner's nominal values.
fn variables(path: &Path, amplifier: Option<&Path>) -> Result {
    let mut starts = Map::new();
    if let Some(card) = amplifier {
        for v in &Fmu::load(card)?.description().variables {
            let name = format!("{AMPLIFIER}.{}", v.name);
            starts.insert(name, start_json(v.start.as_deref()));
        }
    }
    if is_system(path) {
        let system = match closed_loop::wrapper::open(path)? {
            Some(w) => {
                let wiring = Wiring {
                    ports: w.ports(),
                    ..Wiring::default()
                };
                SystemPlant::of(path, w.plant, &wiring)?
            }
            None => SystemPlant::load(path, &Wiring::default())?,
        };
        for (c, fmu) in system.flat.components.iter().zip(system.component_fmus()) {
            for v in &fmu.description().variables {
                let bound = c.parameters.iter().rev().find(|(n, _)| *n == v.name);
                let start = bound.map(|(_, s)| s.as_str()).or(v.start.as_deref());
                starts.insert(format!("{}.{}", c.path, v.name), start_json(start));
            }
        }
    } else {
        let fmu = Fmu::load(path)?;
        for v in &fmu.description().variables {
            starts.insert(v.name.clone(), start_json(v.start.as_deref()));
        }
    }
    println!("{}", Json::Object(starts));
    Ok(())
}

/// A plant FMU or a plain system with the chunk's `plant_mapping` (the own plant's names
/// without one).
fn plain_plant(
    path: &Path,
    plant_mapping: Option<&Json>,
) -> Result<(Option<Mapping>, Box<dyn PlantModel>)> {
    let (mapping, amplifier, substeps) = match plant_mapping {
        None | Some(Json::Null) => (None, None, 1),
        Some(m) => {
            let (mapping, amplifier, substeps) = mapping_of(m)?;
            (Some(mapping), amplifier, substeps)
        }
    };
    let ports = match &mapping {
        Some(m) => Ports {
            drive: vec![m.input.name.clone()],
            read: std::iter::once(&m.position)
                .chain(&m.velocity)
                .map(|p| p.name.clone())
                .collect(),
            insert: Vec::new(),
        },
        // The own plant's names: the command u, theta_meas or theta and omega out.
        None => Ports {
            drive: vec!["u".into()],
            read: ["theta", "theta_meas", "omega"].map(String::from).to_vec(),
            insert: Vec::new(),
        },
    };
    let wiring = Wiring {
        ports,
        amplifier,
        substeps,
    };
    let (plant, _) = load_plant(path, &wiring)?;
    Ok((mapping, plant))
}

fn start_json(start: Option<&str>) -> Json {
    start
        .and_then(|s| s.trim().parse::<f64>().ok())
        .filter(|x| x.is_finite())
        .map_or(Json::Null, |x| json!(x))
}

/// The FMUs of a chunk, loaded: `chunk`'s `controller_fmu`, `plant_fmu` and `plant_mapping`.
fn load(chunk: &Json) -> Result<(Loaded, f64)> {
    let path = |key: &str| -> Result<String> {
        chunk
            .get(key)
            .and_then(Json::as_str)
            .map(str::to_string)
            .ok_or_else(|| format!("the chunk needs `{key}`: the path of a .fmu").into())
    };
    let controller = Fmu::load(Path::new(&path("controller_fmu")?))?;
    let plant_path = path("plant_fmu")?;
    let plant_path = Path::new(&plant_path);
    let (mapping, plant) = match closed_loop::wrapper::open(plant_path)? {
        Some(wrapper) => {
            let substeps = match chunk.get("plant_mapping") {
                None | Some(Json::Null) => 1,
                Some(m) => match m.as_object() {
                    Some(o) if o.keys().all(|k| k == "substeps") => substeps_of(m)?,
                    _ => {
                        return Err(format!(
                            "{}: a wrapper's connections say where the controller plugs in; plant_mapping may only give substeps",
                            plant_path.display()
                        )
                        .into());
                    }
                },
            };
            let wiring = Wiring {
                ports: wrapper.ports(),
                amplifier: None,
                substeps,
            };
            let mapping = wrapper.mapping.clone();
            let plant: Box<dyn PlantModel> =
                Box::new(SystemPlant::of(plant_path, wrapper.plant, &wiring)?);
            (Some(mapping), plant)
        }
        None => plain_plant(plant_path, chunk.get("plant_mapping"))?,
    };
    let loaded = Loaded {
        controller_vars: var_infos(controller.description()),
        plant_vars: plant.variables(),
        controller,
        plant,
        mapping,
    };
    let u_max = closed_loop::scenarios::start_value(&loaded.controller, "u_max")?;
    Ok((loaded, u_max))
}

/// Runs `runs` (a JSON list of RUN objects) on `loaded`, one result line each on `out`.
fn run_all(loaded: &Loaded, u_max: f64, runs: &Json, out: &mut impl Write) -> Result {
    let runs = runs.as_array().ok_or("`runs` must be a list of runs")?;
    for run in runs {
        let run = run.as_object().ok_or("each run must be an object")?;
        let id = run.get("id").cloned().unwrap_or(Json::Null);
        take_messages();
        let start = Instant::now();
        let result = one_run(loaded, run, u_max);
        let seconds = start.elapsed().as_secs_f64();
        let mut line = match result {
            Ok(line) => line,
            Err(e) => {
                let mut message = e.to_string();
                for m in take_messages() {
                    message.push_str("; ");
                    message.push_str(&m);
                }
                json!({"status": "fmu_error", "message": message})
            }
        };
        line["id"] = id;
        line["seconds"] = json!(seconds);
        writeln!(out, "{line}")?;
        out.flush()?;
    }
    Ok(())
}

/// One chunk on stdin, its result lines on stdout.
fn batch() -> Result {
    let mut input = String::new();
    std::io::stdin().read_to_string(&mut input)?;
    let chunk: Json =
        serde_json::from_str(&input).map_err(|e| format!("stdin is not a JSON chunk: {e}"))?;
    let (loaded, u_max) = load(&chunk)?;
    let runs = chunk
        .get("runs")
        .ok_or("the chunk needs `runs`: a list of runs")?;
    run_all(&loaded, u_max, runs, &mut std::io::stdout().lock())
}

/// `--serve`: the FMUs stay loaded for many chunks. The first line of stdin is a chunk without
/// `runs` (its FMUs and mapping); every further line is a JSON list of runs, answered by one
/// result line per run, as `batch` writes them. It ends at the end of stdin. A worker that keeps
/// one such process saves a process start and the FMUs' unpacking per chunk, so that a chunk
/// can be one trial and the scheduler can balance trials of unequal cost.
fn serve() -> Result {
    let stdin = std::io::stdin();
    let mut lines = stdin.lock().lines();
    let header = lines
        .next()
        .ok_or("--serve: stdin ended before the chunk's FMUs (its first line)")??;
    let chunk: Json = serde_json::from_str(&header)
        .map_err(|e| format!("--serve: the first line is not a JSON chunk: {e}"))?;
    if chunk.get("runs").is_some() {
        return Err(
            "--serve: the first line names the FMUs alone; runs come on the lines after it".into(),
        );
    }
    let (loaded, u_max) = load(&chunk)?;
    let stdout = std::io::stdout();
    for (n, line) in lines.enumerate() {
        let line = line?;
        let runs: Json = serde_json::from_str(&line)
            .map_err(|e| format!("--serve: line {} is not a JSON list of runs: {e}", n + 2))?;
        if !runs.is_array() {
            return Err(format!("--serve: line {} is not a JSON list of runs", n + 2).into());
        }
        run_all(&loaded, u_max, &runs, &mut stdout.lock())?;
    }
    Ok(())
}

fn main() -> ExitCode {
    if log::set_logger(&LOGGER).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.as_slice() {
        [] => batch(),
        [flag] if flag == "--serve" => serve(),
        [flag, path] if flag == "--variables" => variables(Path::new(path), None),
        [flag, path, card, fmu] if flag == "--variables" && card == "--amplifier" => {
            variables(Path::new(path), Some(Path::new(fmu)))
        }
        _ => Err(
            "usage: closed-loop-batch < CHUNK.json, closed-loop-batch --serve, or closed-loop-batch --variables PLANT [--amplifier FMU]".into(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("closed-loop-batch: {e}");
            ExitCode::FAILURE
        }
    }
}

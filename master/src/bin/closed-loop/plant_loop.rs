//! `closed-loop loop`: the closed loop on any plant FMU through a mapping, with the demo's
//! metrics and plot.

use crate::identify::identify_through;
use crate::plant::Plant;
use crate::shared::{load, max_abs, metrics_of, plots, timed_run};
use crate::{ExcitationArgs, PlantArgs};
use closed_loop::cosim::transform;
use closed_loop::coupling::{self, ReferenceSamples};
use closed_loop::mapping;
use closed_loop::scenarios;
use closed_loop::{LoopConfig, Result, Value};
use std::path::{Path, PathBuf};

pub struct LoopArgs<'a> {
    pub plant: &'a PlantArgs,
    pub excitation: &'a ExcitationArgs,
    pub controller_params: Option<&'a Path>,
    pub reference_csv: Option<&'a Path>,
    pub law: &'a str,
    pub t_end: f64,
    pub fmu_dir: PathBuf,
    pub out: PathBuf,
    pub plots: bool,
}

/// The plant's mapped position at its start (fresh instance, after initialization).
fn start_position(p: &Plant) -> Result<f64> {
    let mut s = p.model.new_instance("start_position")?;
    for (name, v) in &p.params {
        s.set(name, *v)?;
    }
    let position = s.output(&p.mapping.position.name)?;
    s.initialize(0.0, 1.0)?;
    let mut y = [0.0];
    s.get_outputs(&[position], &mut y)?;
    s.terminate()?;
    Ok(transform(&p.mapping.position, y[0]))
}

pub fn loop_cmd(a: &LoopArgs) -> Result {
    if !(a.t_end > 1.0 && a.t_end.is_finite()) {
        return Err(format!(
            "--t-end {}: the max error is taken from t = 1 s on; give more than 1 s",
            a.t_end
        )
        .into());
    }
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
    cfg.h = p.h;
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
    // The controller's own default, which never binds (its modelDescription's start value).
    let default_u_max = controller
        .description()
        .variable("u_max")
        .and_then(|v| v.start.as_deref()?.trim().parse::<f64>().ok())
        .unwrap_or(f64::INFINITY);
    if !cparams.iter().any(|(n, _)| n == "u_max") {
        match p.mapping.u_max(&p.vars) {
            Some(u) => cparams.push(("u_max".into(), format!("{u:e}"))),
            None => println!(
                "u_max: the plant's input declares no range and the controller's parameters give none, so the controller's default ({default_u_max} V) applies and never binds; give u_max in controller.ssv for a real valve"
            ),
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
        .unwrap_or(default_u_max);
    cfg.plant_mapping = Some(p.mapping.clone());
    let trace = timed_run(&controller, p.model.as_ref(), &cfg)?;
    std::fs::create_dir_all(&a.out)?;
    let csv = a.out.join("loop.csv");
    trace.write_csv(&csv)?;
    let m = metrics_of(&trace);
    // The max error is taken over 1 s <= t < 25 s (the demo's window), cut at the run's end.
    let window_end = a.t_end.min(25.0);
    let text = format!(
        "{} on {}: max error 1-{window_end} s {:.5} deg at {:.2} s (start-up {:.5} deg), steady state {:.6} deg, undershoot {:.5} deg, settling {:.2} s, max |u| {:.3} V of u_max {u_max}\n",
        a.law,
        p.model.path().display(),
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

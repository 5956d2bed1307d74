//! The closed loop of INTERFACE.md, coupled through the FMI 2.0 C API of the two packed FMUs.
//!
//! ```text
//!   at each communication point t_k = k·h:
//!     plant outputs  theta_meas (or theta), omega  ──► controller inputs theta, omega
//!     fmi2DoStep(controller, t_k, h)       (samples its inputs at k·Ts, holds u)
//!     controller output u                  ──► plant input u
//!     fmi2DoStep(plant, t_k, h)            (integrates with the new u over [t_k, t_k + h))
//! ```
//!
//! Time is `k as f64 * h`, never a running sum. One row of the trace per communication point,
//! holding the plant's state at t_k and the controller's output computed at t_k.

use crate::Result;
use crate::fmu::{Fmu, Slave, Value};
use std::io::Write;
use std::path::Path;

/// What one closed-loop run is: the two FMUs' parameters, the step and the horizon.
#[derive(Clone, Debug)]
pub struct LoopConfig {
    pub label: String,
    pub h: f64,
    pub t_end: f64,
    /// Parameters of the controller FMU, set before initialization.
    pub controller: Vec<(String, Value)>,
    /// Parameters of the plant FMU, set before initialization.
    pub plant: Vec<(String, Value)>,
    /// Feed the plant's `theta_meas` (encoder) to the controller, else its exact `theta`.
    pub encoder: bool,
}

impl LoopConfig {
    pub fn new(label: &str) -> LoopConfig {
        LoopConfig {
            label: label.to_string(),
            h: 0.002,
            t_end: 40.0,
            controller: Vec::new(),
            plant: Vec::new(),
            encoder: false,
        }
    }
    pub fn controller(mut self, name: &str, v: Value) -> Self {
        self.controller.retain(|(n, _)| n != name);
        self.controller.push((name.to_string(), v));
        self
    }
    pub fn plant(mut self, name: &str, v: Value) -> Self {
        self.plant.retain(|(n, _)| n != name);
        self.plant.push((name.to_string(), v));
        self
    }
}

/// Columns of a trace, in CSV order. SI units (rad, rad/s, V).
pub const COLUMNS: [&str; 12] = [
    "t",
    "theta_d",
    "omega_d",
    "theta",
    "theta_meas",
    "omega",
    "u",
    "theta_hat",
    "omega_hat",
    "psi_hat",
    "s_hat",
    "e",
];

/// The recorded run: one row per communication point.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    pub label: String,
    pub rows: Vec<[f64; 12]>,
}

impl Trace {
    pub fn column(&self, name: &str) -> Vec<f64> {
        match COLUMNS.iter().position(|c| *c == name) {
            Some(i) => self.rows.iter().map(|r| r[i]).collect(),
            None => Vec::new(),
        }
    }
    pub fn t(&self) -> Vec<f64> {
        self.column("t")
    }
    /// Tracking error θ − θd of the plant's exact angle, in rad.
    pub fn error(&self) -> Vec<f64> {
        self.column("e")
    }

    /// Writes the trace as CSV with round-trip exact numbers (Rust's shortest representation).
    pub fn write_csv(&self, path: &Path) -> Result {
        let file = std::fs::File::create(path)
            .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        let mut w = std::io::BufWriter::new(file);
        writeln!(w, "{}", COLUMNS.join(","))?;
        for row in &self.rows {
            let mut line = String::with_capacity(256);
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    line.push(',');
                }
                line.push_str(&format!("{v:e}"));
            }
            writeln!(w, "{line}")?;
        }
        w.flush()?;
        Ok(())
    }
}

/// The two slaves of one loop, with the value references resolved once.
struct Coupled {
    controller: Slave,
    plant: Slave,
    /// plant: theta, theta_meas, omega
    plant_out: [u32; 3],
    /// controller: theta, omega
    ctrl_in: [u32; 2],
    /// controller: u, theta_d, omega_d, theta_hat, omega_hat, psi_hat, s_hat (missing ones
    /// are read as the first, u, and overwritten by NaN)
    ctrl_out: [u32; 7],
    ctrl_missing: [bool; 7],
    plant_u: u32,
}

fn setup(slave: &mut Slave, params: &[(String, Value)], t_end: f64) -> Result {
    for (name, v) in params {
        slave.set(name, *v)?;
    }
    slave.setup_experiment(0.0, t_end)
}

impl Coupled {
    fn new(controller_fmu: &Fmu, plant_fmu: &Fmu, cfg: &LoopConfig) -> Result<Coupled> {
        let mut controller = controller_fmu.instantiate(&format!("controller_{}", cfg.label))?;
        let mut plant = plant_fmu.instantiate(&format!("plant_{}", cfg.label))?;
        setup(&mut controller, &cfg.controller, cfg.t_end)?;
        setup(&mut plant, &cfg.plant, cfg.t_end)?;
        let plant_out = [
            plant_fmu.vr("theta")?,
            plant_fmu.vr("theta_meas")?,
            plant_fmu.vr("omega")?,
        ];
        let ctrl_in = [controller_fmu.vr("theta")?, controller_fmu.vr("omega")?];
        let u = controller_fmu.vr("u")?;
        let names = [
            "u",
            "theta_d",
            "omega_d",
            "theta_hat",
            "omega_hat",
            "psi_hat",
            "s_hat",
        ];
        let mut ctrl_out = [u; 7];
        let mut ctrl_missing = [false; 7];
        for (i, n) in names.iter().enumerate() {
            match controller_fmu.vr(n) {
                Ok(vr) => ctrl_out[i] = vr,
                Err(_) => ctrl_missing[i] = true,
            }
        }
        let plant_u = plant_fmu.vr("u")?;
        Ok(Coupled {
            controller,
            plant,
            plant_out,
            ctrl_in,
            ctrl_out,
            ctrl_missing,
            plant_u,
        })
    }
}

/// Runs one closed loop from t = 0 to `t_end` and returns its trace.
pub fn run_loop(controller_fmu: &Fmu, plant_fmu: &Fmu, cfg: &LoopConfig) -> Result<Trace> {
    let mut c = Coupled::new(controller_fmu, plant_fmu, cfg)?;
    let n = (cfg.t_end / cfg.h).round() as usize;
    let mut trace = Trace {
        label: cfg.label.clone(),
        rows: Vec::with_capacity(n),
    };
    // Initialization: the plant first (its outputs at t = 0 are the controller's first inputs).
    c.plant.enter_initialization_mode()?;
    c.plant.exit_initialization_mode()?;
    let mut y = [0.0; 3];
    c.plant.get_reals(&c.plant_out, &mut y)?;
    c.controller.enter_initialization_mode()?;
    let measured = |y: &[f64; 3]| [if cfg.encoder { y[1] } else { y[0] }, y[2]];
    c.controller.set_reals(&c.ctrl_in, &measured(&y))?;
    c.controller.exit_initialization_mode()?;
    let mut out = [0.0; 7];
    for k in 0..n {
        let t = k as f64 * cfg.h;
        c.plant.get_reals(&c.plant_out, &mut y)?;
        c.controller.set_reals(&c.ctrl_in, &measured(&y))?;
        c.controller.do_step(t, cfg.h)?;
        c.controller.get_reals(&c.ctrl_out, &mut out)?;
        for (o, missing) in out.iter_mut().zip(c.ctrl_missing) {
            if missing {
                *o = f64::NAN;
            }
        }
        c.plant.set_reals(&[c.plant_u], &out[..1])?;
        c.plant.do_step(t, cfg.h)?;
        trace.rows.push([
            t,
            out[1],
            out[2],
            y[0],
            y[1],
            y[2],
            out[0],
            out[3],
            out[4],
            out[5],
            out[6],
            y[0] - out[1],
        ]);
    }
    c.controller.terminate()?;
    c.plant.terminate()?;
    Ok(trace)
}

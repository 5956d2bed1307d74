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
//! That is the sequential (Gauss-Seidel) order, the default. [`Coupling::Jacobi`] is the order
//! of SSP masters such as OSP libcosim, Ecos and fmpy.ssp, which step every component and then
//! exchange: the plant integrates [t_k, t_k + h) with the u the controller computed at t_(k-1)
//! (at k = 0, its output after initialization), one step late.
//!
//! Time is `k as f64 * h`, never a running sum. One row of the trace per communication point,
//! holding the plant's state at t_k and the controller's output computed at t_k.

use crate::Result;
use crate::cosim::transform;
use crate::import::fmu::{Fmu, Slave, Value};
use crate::plant::mapping::{Mapping, VELOCITY_FILTER};
use crate::plant::{PlantInstance, PlantModel};
use std::io::Write;
use std::path::Path;

/// The order in which the two FMUs step and exchange values.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Coupling {
    /// Controller first, its new u to the plant, then the plant: no delay in the loop.
    #[default]
    GaussSeidel,
    /// Both step with the values of the previous communication point, then exchange: u reaches
    /// the plant one step late.
    Jacobi,
}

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
    /// For the project's own plant: feed its `theta_meas` (encoder) to the controller, else
    /// its exact `theta`. Ignored when `plant_mapping` is set.
    pub encoder: bool,
    /// Any other plant: how it connects to the controller.
    pub plant_mapping: Option<Mapping>,
    /// A reference from samples (the controller's `reference` = 0), else the controller's own.
    pub reference: Option<ReferenceSamples>,
    /// Without samples: start the controller's built-in reference where the plant starts
    /// (its `theta_d0` = the fed-back θ at t = 0, set in the controller's initialization).
    pub reference_from_plant_start: bool,
    pub coupling: Coupling,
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
            plant_mapping: None,
            reference: None,
            reference_from_plant_start: false,
            coupling: Coupling::GaussSeidel,
        }
    }
    /// The mapping the loop uses: the given one, or the own plant's.
    pub fn mapping(&self) -> Mapping {
        self.plant_mapping
            .clone()
            .unwrap_or_else(|| Mapping::hydraulic_servo(self.encoder))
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
    /// Why the run ended before t_end (a plant output went non-finite).
    pub stopped: Option<String>,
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

/// A reference trajectory sampled from a CSV file (t, θd, ω̇d, θ̈d), fed to the controller's
/// inputs `theta_ref`, `omega_ref`, `alpha_ref` (with `reference` = 0), linearly interpolated.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReferenceSamples {
    pub rows: Vec<[f64; 4]>,
}

impl ReferenceSamples {
    /// Reads a CSV with a header naming `t` and `theta_ref` (rad) and optionally `omega_ref`,
    /// `alpha_ref`; missing derivatives are central differences of the samples.
    pub fn from_csv(path: &Path) -> Result<ReferenceSamples> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header: Vec<&str> = lines
            .next()
            .ok_or("the reference CSV is empty")?
            .split(',')
            .map(str::trim)
            .collect();
        let col = |name: &str| header.iter().position(|h| *h == name);
        let (it, ith) = match (col("t"), col("theta_ref")) {
            (Some(a), Some(b)) => (a, b),
            _ => return Err("the reference CSV needs the columns t and theta_ref".into()),
        };
        let (iom, ial) = (col("omega_ref"), col("alpha_ref"));
        let mut rows: Vec<[f64; 4]> = Vec::new();
        for (n, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let num = |i: Option<usize>| -> Result<f64> {
                match i {
                    None => Ok(f64::NAN),
                    Some(i) => cells
                        .get(i)
                        .and_then(|c| c.parse::<f64>().ok())
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| {
                            format!(
                                "reference CSV line {}: column {} is not a finite number",
                                n + 2,
                                i + 1
                            )
                            .into()
                        }),
                }
            };
            let row = [num(Some(it))?, num(Some(ith))?, num(iom)?, num(ial)?];
            if rows.last().is_some_and(|r| row[0] <= r[0]) {
                return Err(format!("reference CSV line {}: t does not increase", n + 2).into());
            }
            rows.push(row);
        }
        if rows.len() < 2 {
            return Err("the reference CSV needs at least two rows".into());
        }
        for col in [2, 3] {
            if rows[0][col].is_nan() {
                let d: Vec<f64> = (0..rows.len())
                    .map(|i| {
                        let (a, b) = (i.saturating_sub(1), (i + 1).min(rows.len() - 1));
                        (rows[b][col - 1] - rows[a][col - 1]) / (rows[b][0] - rows[a][0])
                    })
                    .collect();
                for (r, v) in rows.iter_mut().zip(d) {
                    r[col] = v;
                }
            }
        }
        Ok(ReferenceSamples { rows })
    }

    /// (θd, ω̇d, θ̈d) at t, held constant outside the samples.
    pub fn at(&self, t: f64) -> [f64; 3] {
        let r = &self.rows;
        let i = r.partition_point(|row| row[0] <= t);
        match (i.checked_sub(1).and_then(|j| r.get(j)), r.get(i)) {
            (Some(a), Some(b)) => {
                let w = (t - a[0]) / (b[0] - a[0]);
                [
                    a[1] + w * (b[1] - a[1]),
                    a[2] + w * (b[2] - a[2]),
                    a[3] + w * (b[3] - a[3]),
                ]
            }
            (Some(a), None) => [a[1], 0.0, 0.0],
            (None, Some(b)) => [b[1], 0.0, 0.0],
            (None, None) => [0.0; 3],
        }
    }
}

/// The two slaves of one loop, with the value references resolved once.
struct Coupled<'a> {
    controller: Slave,
    plant: Box<dyn PlantInstance + 'a>,
    mapping: Mapping,
    /// plant: truth (exact position), position, velocity (the position again when missing),
    /// the measured position recorded in the trace
    plant_out: [u32; 4],
    /// controller: theta, omega
    ctrl_in: [u32; 2],
    /// controller: theta_ref, omega_ref, alpha_ref
    ctrl_ref: [u32; 3],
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

impl<'a> Coupled<'a> {
    fn new(
        controller_fmu: &Fmu,
        plant_model: &'a dyn PlantModel,
        cfg: &LoopConfig,
    ) -> Result<Coupled<'a>> {
        let mut controller = controller_fmu.instantiate(&format!("controller_{}", cfg.label))?;
        let mut plant = plant_model.new_instance(&format!("plant_{}", cfg.label))?;
        setup(&mut controller, &cfg.controller, cfg.t_end)?;
        for (name, v) in &cfg.plant {
            plant.set(name, *v)?;
        }
        let mapping = cfg.mapping();
        let position = plant.output(&mapping.position.name)?;
        let plant_out = [
            plant.output(&mapping.truth().name)?,
            position,
            match &mapping.velocity {
                Some(v) => plant.output(&v.name)?,
                None => position,
            },
            plant.output(&mapping.measured().name)?,
        ];
        let ctrl_in = [controller_fmu.vr("theta")?, controller_fmu.vr("omega")?];
        let ctrl_ref = [
            controller_fmu.vr("theta_ref")?,
            controller_fmu.vr("omega_ref")?,
            controller_fmu.vr("alpha_ref")?,
        ];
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
        let plant_u = plant.input(&mapping.input.name)?;
        Ok(Coupled {
            controller,
            plant,
            mapping,
            plant_out,
            ctrl_in,
            ctrl_ref,
            ctrl_out,
            ctrl_missing,
            plant_u,
        })
    }
}

/// What the controller measures: (exact θ, fed-back θ, ω, recorded θ_meas) in its units. Without a velocity
/// output ω is a first-order filtered difference of the fed-back θ (`mapping::VELOCITY_FILTER`).
struct Measure {
    alpha: f64,
    h: f64,
    prev: Option<f64>,
    omega: f64,
}

impl Measure {
    fn new(h: f64) -> Measure {
        Measure {
            alpha: 1.0 - (-VELOCITY_FILTER * h).exp(),
            h,
            prev: None,
            omega: 0.0,
        }
    }

    fn of(&mut self, m: &Mapping, y: &[f64; 4]) -> [f64; 4] {
        let theta = transform(&m.position, y[1]);
        let omega = match &m.velocity {
            Some(v) => transform(v, y[2]),
            None => {
                if let Some(p) = self.prev {
                    self.omega += self.alpha * ((theta - p) / self.h - self.omega);
                }
                self.prev = Some(theta);
                self.omega
            }
        };
        [
            transform(m.truth(), y[0]),
            theta,
            omega,
            transform(m.measured(), y[3]),
        ]
    }
}

/// Runs one closed loop from t = 0 to `t_end` and returns its trace. A plant output that is
/// not finite ends the run there (the trace keeps the rows before it and says so in `stopped`).
pub fn run_loop(
    controller_fmu: &Fmu,
    plant_model: &dyn PlantModel,
    cfg: &LoopConfig,
) -> Result<Trace> {
    let mut c = Coupled::new(controller_fmu, plant_model, cfg)?;
    let n = (cfg.t_end / cfg.h).round() as usize;
    let mut trace = Trace {
        label: cfg.label.clone(),
        rows: Vec::with_capacity(n),
        stopped: None,
    };
    let mut measure = Measure::new(cfg.h);
    // Initialization: the plant first (its outputs at t = 0 are the controller's first inputs).
    c.plant.initialize(0.0, cfg.t_end)?;
    let mut y = [0.0; 4];
    c.plant.get_outputs(&c.plant_out, &mut y)?;
    c.controller.enter_initialization_mode()?;
    let mut meas = measure.of(&c.mapping, &y);
    c.controller.set_reals(&c.ctrl_in, &meas[1..3])?;
    if let Some(r) = &cfg.reference {
        c.controller.set_reals(&c.ctrl_ref, &r.at(0.0))?;
    } else if cfg.reference_from_plant_start {
        c.controller.set("theta_d0", Value::Real(meas[1]))?;
    }
    c.controller.exit_initialization_mode()?;
    let mut out = [0.0; 7];
    // Jacobi: the u the plant integrates with, the controller's output one step earlier.
    let mut u_late = [0.0];
    if cfg.coupling == Coupling::Jacobi {
        c.controller.get_reals(&c.ctrl_out[..1], &mut u_late)?;
    }
    for k in 0..n {
        let t = k as f64 * cfg.h;
        c.plant.get_outputs(&c.plant_out, &mut y)?;
        if k > 0 {
            meas = measure.of(&c.mapping, &y);
        }
        if let Some(bad) = y.iter().find(|x| !x.is_finite()) {
            trace.stopped = Some(format!(
                "at t = {t} s a plant output is {bad}: the run stopped there"
            ));
            break;
        }
        c.controller.set_reals(&c.ctrl_in, &meas[1..3])?;
        if let Some(r) = &cfg.reference {
            c.controller.set_reals(&c.ctrl_ref, &r.at(t))?;
        }
        c.controller.do_step(t, cfg.h)?;
        c.controller.get_reals(&c.ctrl_out, &mut out)?;
        for (o, missing) in out.iter_mut().zip(c.ctrl_missing) {
            if missing {
                *o = f64::NAN;
            }
        }
        let u = match cfg.coupling {
            Coupling::GaussSeidel => out[0],
            Coupling::Jacobi => core::mem::replace(&mut u_late[0], out[0]),
        };
        c.plant
            .set_inputs(&[c.plant_u], &[transform(&c.mapping.input, u)])?;
        c.plant.do_step(t, cfg.h)?;
        trace.rows.push([
            t,
            out[1],
            out[2],
            meas[0],
            meas[3],
            meas[2],
            out[0],
            out[3],
            out[4],
            out[5],
            out[6],
            meas[0] - out[1],
        ]);
    }
    c.controller.terminate()?;
    c.plant.terminate()?;
    Ok(trace)
}

/// What a user should hear about a run on their own plant: the command stuck at its limit,
/// an error that grows without bound, non-finite outputs; each with what to check.
pub fn diagnose(trace: &Trace, u_max: f64) -> Vec<String> {
    let mut w = Vec::new();
    if let Some(s) = &trace.stopped {
        w.push(format!(
            "{s}. Check the mapping's gains and signs, J1/D1 (run identify first) and u_max"
        ));
    }
    let n = trace.rows.len();
    if n == 0 {
        return w;
    }
    let h = if n > 1 {
        trace.rows[1][0] - trace.rows[0][0]
    } else {
        1.0
    };
    let (mut run, mut longest, mut t_at) = (0usize, 0usize, 0.0);
    for r in &trace.rows {
        if r[6].abs() >= u_max * (1.0 - 1e-9) {
            run += 1;
            if run > longest {
                longest = run;
                t_at = r[0];
            }
        } else {
            run = 0;
        }
    }
    if longest as f64 * h > 1.0 {
        w.push(format!(
            "the command u sat at +-u_max = {u_max} for {:.2} s (until t = {t_at:.2} s): check J1/D1 (identify), u_max against the plant's input range, and the mapping's signs",
            longest as f64 * h
        ));
    }
    let e: Vec<f64> = trace.rows.iter().map(|r| r[11].abs()).collect();
    let half = n / 2;
    let first = e[..half.max(1)].iter().fold(0.0_f64, |m, x| m.max(*x));
    let tail = e[n - (n / 10).max(1)..]
        .iter()
        .fold(0.0_f64, |m, x| m.max(*x));
    let span = trace
        .rows
        .iter()
        .map(|r| r[1])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let range = (span.1 - span.0).abs().max(1e-9);
    if e.iter().any(|x| !x.is_finite())
        || (tail > 2.0 * first.max(1e-3 * range) && tail > 0.1 * range)
    {
        w.push(format!(
            "the error grows without bound (|e| up to {tail:.4} rad at the end, {first:.4} rad in the first half): check the mapping's signs (u up must move theta up), J1/D1 and u_max"
        ));
    }
    w
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn trace(n: usize, f: impl Fn(f64) -> (f64, f64)) -> Trace {
        let rows = (0..n)
            .map(|k| {
                let t = k as f64 * 0.002;
                let (u, e) = f(t);
                let mut r = [0.0; 12];
                r[0] = t;
                r[1] = (3.0 * t).sin();
                r[6] = u;
                r[11] = e;
                r
            })
            .collect();
        Trace {
            label: "t".into(),
            rows,
            stopped: None,
        }
    }

    #[test]
    fn diagnose_names_saturation_divergence_and_non_finite_outputs() {
        let calm = trace(5000, |t| (0.5 * t.sin(), 1e-4 * t.cos()));
        assert!(diagnose(&calm, 10.0).is_empty());
        let stuck = trace(5000, |t| {
            (if t > 2.0 && t < 3.5 { -10.0 } else { 0.0 }, 0.0)
        });
        let w = diagnose(&stuck, 10.0);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains("sat at +-u_max") && w[0].contains("1.50 s"),
            "{w:?}"
        );
        let growing = trace(5000, |t| (1.0, 1e-2 * t * t));
        let w = diagnose(&growing, 10.0);
        assert!(w.iter().any(|m| m.contains("grows without bound")), "{w:?}");
        let mut stopped = calm.clone();
        stopped.stopped = Some("at t = 3 s a plant output is NaN: the run stopped there".into());
        assert!(diagnose(&stopped, 10.0)[0].contains("mapping's gains and signs"));
    }

    #[test]
    fn reference_csv_interpolates_and_differentiates() {
        let path = std::env::temp_dir().join(format!("reference_{}.csv", std::process::id()));
        std::fs::write(&path, "t,theta_ref\n0,0\n1,2\n2,4\n").unwrap();
        let r = ReferenceSamples::from_csv(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(r.at(0.5), [1.0, 2.0, 0.0]);
        assert_eq!(r.at(5.0), [4.0, 0.0, 0.0]);
        let bad = std::env::temp_dir().join(format!("reference_bad_{}.csv", std::process::id()));
        std::fs::write(&bad, "t,theta_ref\n0,0\n0,1\n").unwrap();
        let e = ReferenceSamples::from_csv(&bad).unwrap_err().to_string();
        std::fs::remove_file(&bad).unwrap();
        assert!(e.contains("t does not increase"), "{e}");
    }
}

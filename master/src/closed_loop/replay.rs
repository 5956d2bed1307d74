//! A closed loop's controller side as a replayable trace: the parameters the controller FMU ran
//! with, its inputs at every sample and the u it answered. Firmware replays the inputs through
//! the controller core and must answer the same u bit for bit (`cargo xtask embedded`).

use crate::Result;
use crate::closed_loop::coupling::{LoopConfig, run_loop};
use crate::import::fmu::{Fmu, Value};
use std::path::Path;

/// The controller inputs theta, omega, theta_ref, omega_ref, alpha_ref, in the core's order.
pub const INPUTS: [&str; 5] = ["theta", "omega", "theta_ref", "omega_ref", "alpha_ref"];

#[derive(Clone, Debug)]
pub struct Replay {
    pub label: String,
    /// (value reference, value) of every parameter the loop set
    pub parameters: Vec<(u32, Value)>,
    /// the inputs at each sample, in [`INPUTS`] order
    pub inputs: Vec<[f64; 5]>,
    /// the FMU's u at each sample
    pub u: Vec<f64>,
}

/// Runs the loop `cfg` (h = Ts: one sample per step), then the controller FMU alone on the
/// inputs the loop gave it, and checks that the FMU answers the loop's u bit for bit: the
/// trace holds exactly what the FMU saw.
pub fn record(controller: &Fmu, plant: &Fmu, cfg: &LoopConfig) -> Result<Replay> {
    let trace = run_loop(controller, plant, cfg)?;
    if let Some(stopped) = &trace.stopped {
        return Err(format!("{}: {stopped}", cfg.label).into());
    }
    let (theta, omega) = if cfg.encoder {
        (trace.column("theta_meas"), trace.column("omega"))
    } else {
        (trace.column("theta"), trace.column("omega"))
    };
    let loop_u = trace.column("u");
    let reference = cfg.reference.as_ref();
    let inputs: Vec<[f64; 5]> = (0..loop_u.len())
        .map(|k| {
            let r = reference.map_or([0.0; 3], |r| r.at(k as f64 * cfg.h));
            [theta[k], omega[k], r[0], r[1], r[2]]
        })
        .collect();
    let mut parameters = Vec::new();
    for (name, value) in &cfg.controller {
        parameters.push((controller.vr(name)?, *value));
    }
    let u = replay(controller, cfg, &inputs)?;
    if let Some(k) = (0..u.len()).find(|&k| u[k].to_bits() != loop_u[k].to_bits()) {
        return Err(format!(
            "{}: the FMU alone answers u = {:e} at sample {k}, the loop had {:e}: the trace misses an input",
            cfg.label, u[k], loop_u[k]
        )
        .into());
    }
    Ok(Replay {
        label: cfg.label.clone(),
        parameters,
        inputs,
        u,
    })
}

/// The controller FMU's u for `inputs`, one fmi2DoStep of h per sample.
fn replay(controller: &Fmu, cfg: &LoopConfig, inputs: &[[f64; 5]]) -> Result<Vec<f64>> {
    let mut c = controller.instantiate("replay")?;
    for (name, value) in &cfg.controller {
        c.set(name, *value)?;
    }
    c.setup_experiment(0.0, cfg.t_end)?;
    let vrs: Vec<u32> = INPUTS
        .iter()
        .map(|n| controller.vr(n))
        .collect::<Result<_>>()?;
    let u_vr = [controller.vr("u")?];
    c.enter_initialization_mode()?;
    if let Some(first) = inputs.first() {
        c.set_reals(&vrs, first)?;
    }
    c.exit_initialization_mode()?;
    let mut u = Vec::with_capacity(inputs.len());
    for (k, x) in inputs.iter().enumerate() {
        c.set_reals(&vrs, x)?;
        c.do_step(k as f64 * cfg.h, cfg.h)?;
        let mut y = [0.0];
        c.get_reals(&u_vr, &mut y)?;
        u.push(y[0]);
    }
    c.terminate()?;
    Ok(u)
}

impl Replay {
    /// The trace file the firmware reads (format: firmware/src/main.rs).
    pub fn write_trace(&self, path: &Path) -> Result {
        let mut bytes =
            Vec::with_capacity(16 + 16 * self.parameters.len() + 40 * self.inputs.len());
        bytes.extend_from_slice(b"TSTRACE1");
        bytes.extend_from_slice(&(self.parameters.len() as u32).to_le_bytes());
        bytes.extend_from_slice(&(self.inputs.len() as u32).to_le_bytes());
        for (vr, value) in &self.parameters {
            bytes.extend_from_slice(&vr.to_le_bytes());
            let (kind, bits) = match value {
                Value::Real(x) => (0u32, x.to_bits()),
                Value::Int(i) => (1u32, i64::from(*i) as u64),
            };
            bytes.extend_from_slice(&kind.to_le_bytes());
            bytes.extend_from_slice(&bits.to_le_bytes());
        }
        for x in &self.inputs {
            for v in x {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        std::fs::write(path, bytes).map_err(|e| format!("writing {}: {e}", path.display()).into())
    }
}

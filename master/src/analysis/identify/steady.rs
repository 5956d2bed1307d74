//! The step experiment at steady velocity: the direction split of D1 and the dead band.

use super::excitation::Excitation;
use crate::Result;
use crate::analysis::linalg::least_squares;
use crate::cosim::transform;
use crate::import::fmu::Value;
use crate::plant::PlantModel;
use crate::plant::mapping::Mapping;

/// The velocity gains of the two directions at steady velocity: the D1 of each direction that
/// the controller's `asymmetry` = direction option takes (docs/controller.md, eq. 34a; the experiment and fit are eq. 34c).
///
/// **Experiment.** The plant alone, open loop, u held at +A, −A, −A, +A, then the same with 2A
/// (A = `Excitation::amplitude`), each for `STEP_HOLD` s; in the last `STEP_WINDOW` s of each
/// hold the velocity has settled (the pressures have swung to the direction's load-holding
/// levels) and its mean is ω_i = Δθ/Δt over the window. **Fit.** Least squares over the eight
/// windows of u_i − γ·(θ̄_i − θ0) = D_ext·max(ω_i, 0) + D_ret·min(ω_i, 0) + c, with γ the
/// stiffness of the PRBS fit: D_ext, D_ret are incremental gains (the constant load c is the
/// observer's business). Why not the PRBS split of fit A±/L: the PRBS reverses every 2-200 ms,
/// faster than the chamber pressures settle after a reversal, so splitting its samples by the
/// sign of u mixes the two directions (8.19 vs 8.37 on the nonlinear plant, where the steady
/// gains are 7.6 and 8.6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steady {
    pub d1_extend: f64,
    pub d1_retract: f64,
    /// The constant load c \[V\] and the fit's rms residual \[V\].
    pub offset: f64,
    pub rms_residual: f64,
    /// How long each step was held, in s.
    pub hold: f64,
}

/// Hold time of each step and the settled window at its end \[s\].
pub const STEP_HOLD: f64 = 0.6;
pub const STEP_WINDOW: f64 = 0.25;

/// One settled window of the step experiment: the command, the mean velocity and the mean
/// angle relative to the start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    pub u: f64,
    pub omega: f64,
    pub dtheta: f64,
}

/// The step experiment and fit of [`Steady`] (the plant's parameters `params` set first;
/// `stiffness` [V/rad] from the PRBS fit).
pub fn steady_gains(
    plant: &dyn PlantModel,
    params: &[(String, Value)],
    ex: &Excitation,
    stiffness: f64,
) -> Result<Steady> {
    let w = step_windows(
        plant,
        &Mapping::hydraulic_servo(false),
        params,
        ex,
        STEP_HOLD,
    )?;
    fit_steady(&w, stiffness, 0.0, STEP_HOLD)
}

/// The step experiment's settled windows, through a mapping, each step held `hold_s` seconds
/// and its last `hold_s`·STEP_WINDOW/STEP_HOLD seconds averaged.
pub fn step_windows(
    plant: &dyn PlantModel,
    mapping: &Mapping,
    params: &[(String, Value)],
    ex: &Excitation,
    hold_s: f64,
) -> Result<Vec<Window>> {
    let levels = [1.0, -1.0, -1.0, 1.0, 2.0, -2.0, -2.0, 2.0].map(|l| ex.offset + l * ex.amplitude);
    let hold = (hold_s / ex.h).round() as usize;
    let window = (hold_s * STEP_WINDOW / STEP_HOLD / ex.h).round() as usize;
    let duration = levels.len() as f64 * hold_s;
    let mut p = plant.new_instance("identify_steps")?;
    for (name, v) in params {
        p.set(name, *v)?;
    }
    let vr_theta = p.output(&mapping.position.name)?;
    let vr_u = p.input(&mapping.input.name)?;
    p.initialize(0.0, duration)?;
    let mut y = [0.0];
    p.get_outputs(&[vr_theta], &mut y)?;
    let mut th = transform(&mapping.position, y[0]);
    let theta0 = th;
    let mut out = Vec::new();
    let mut k = 0usize;
    for &u in &levels {
        let (mut theta_w0, mut sum, mut count) = (0.0, 0.0, 0usize);
        for j in 0..hold {
            if j == hold - window {
                theta_w0 = th;
            }
            if j >= hold - window {
                sum += th;
                count += 1;
            }
            p.set_inputs(&[vr_u], &[transform(&mapping.input, u)])?;
            p.do_step(k as f64 * ex.h, ex.h)?;
            p.get_outputs(&[vr_theta], &mut y)?;
            th = transform(&mapping.position, y[0]);
            k += 1;
        }
        let omega = (th - theta_w0) / (window as f64 * ex.h);
        if !omega.is_finite() {
            return Err("identification: the step experiment's position is not finite".into());
        }
        out.push(Window {
            u,
            omega,
            dtheta: sum / count.max(1) as f64 - theta0,
        });
    }
    p.terminate()?;
    Ok(out)
}

/// Least squares over the windows of u_i − db·sgn(ω_i) − γ·(θ̄_i − θ0) = D_ext·max(ω_i, 0) +
/// D_ret·min(ω_i, 0) + c ([`Steady`]); `deadband` = 0 is the fit without a dead band.
pub fn fit_steady(windows: &[Window], stiffness: f64, deadband: f64, hold: f64) -> Result<Steady> {
    let rows: Vec<Vec<f64>> = windows
        .iter()
        .map(|w| vec![w.omega.max(0.0), w.omega.min(0.0), 1.0])
        .collect();
    let target: Vec<f64> = windows
        .iter()
        .map(|w| w.u - deadband * w.omega.signum() - stiffness * w.dtheta)
        .collect();
    let f = least_squares(&rows, &target)?;
    let st = Steady {
        d1_extend: f.x[0],
        d1_retract: f.x[1],
        offset: f.x[2],
        rms_residual: f.rms_residual,
        hold,
    };
    if !(st.d1_extend > 0.0
        && st.d1_retract > 0.0
        && st.d1_extend.is_finite()
        && st.d1_retract.is_finite())
    {
        return Err(format!(
            "identification: the step experiment gave non-physical D1 extending = {}, retracting = {}",
            st.d1_extend, st.d1_retract
        )
        .into());
    }
    Ok(st)
}

/// The dead band seen in the step windows: u_i = D·ω_i + db·sgn(ω_i) + γ·(θ̄_i − θ0) + c
/// (an overlapped spool shifts each direction's line by ±db), with its standard error. γ is
/// fitted here too: the PRBS fit's γ is biased when a dead band distorts the PRBS.
pub fn fit_deadband(windows: &[Window]) -> Result<(f64, f64)> {
    let rows: Vec<Vec<f64>> = windows
        .iter()
        .map(|w| vec![w.omega, w.omega.signum(), w.dtheta, 1.0])
        .collect();
    let target: Vec<f64> = windows.iter().map(|w| w.u).collect();
    let f = least_squares(&rows, &target)?;
    Ok((f.x[1], f.std_err[1]))
}

/// The inverse of a dead band of half-width `db`: what the plant's valve passes of u.
pub fn through_deadband(u: f64, db: f64) -> f64 {
    if u.abs() <= db {
        0.0
    } else {
        u - db * u.signum()
    }
}

//! Figure 2 measured from the controller FMU: the frequency response Ψ̂/Ψ of its sliding
//! perturbation observer, against eq. 16, λd³/(p + λd)³.
//!
//! The controller FMU runs alone (TSMCSPO, reference inputs held at 0) against a synthetic plant
//! in the master that is exactly the observer's model: θ̈ = α3·ū + Ψ(t), with ū the
//! FMU's output `u_bar` held over the step and Ψ(t) = A·sin(ω·t). The plant is integrated in
//! closed form over each step. After the observer's transient, psi_hat is fitted by least
//! squares to p·sin(ωt) + q·cos(ωt) + r over whole periods: gain √(p² + q²)/A, phase atan2(q, p).

use crate::Result;
use crate::analysis::linalg::least_squares;
use crate::import::fmu::{Fmu, Value};

/// One frequency point: measured and eq. 16.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodePoint {
    pub omega: f64,
    pub gain_db: f64,
    pub phase_deg: f64,
    pub theory_gain_db: f64,
    pub theory_phase_deg: f64,
}

/// λd³/(jω + λd)³ in dB and degrees.
pub fn theory(lambda_d: f64, omega: f64) -> (f64, f64) {
    let mag = (lambda_d / (lambda_d * lambda_d + omega * omega).sqrt()).powi(3);
    let phase = -3.0 * (omega / lambda_d).atan();
    (20.0 * mag.log10(), phase.to_degrees())
}

/// Measures Ψ̂/Ψ at one frequency.
pub fn measure(controller: &Fmu, lambda_d: f64, omega: f64, amplitude: f64) -> Result<BodePoint> {
    let h = 0.002;
    let period = 2.0 * std::f64::consts::PI / omega;
    let settle = 3.0 + 30.0 / lambda_d;
    let periods = (4.0 / period).ceil().max(1.0);
    let t_end = settle + periods * period;
    let n = (t_end / h).round() as usize;
    let alpha3 = (lambda_d / 3.0).sqrt();

    // No command limit in the way: the largest u_max the FMU declares it accepts.
    let u_max = controller
        .description()
        .variable("u_max")
        .and_then(|v| v.max)
        .unwrap_or(1e9);
    let mut c = controller.instantiate("bode")?;
    c.set("controller", Value::Int(4))?;
    c.set("reference", Value::Int(0))?;
    c.set("lambda_d", Value::Real(lambda_d))?;
    c.set("u_max", Value::Real(u_max))?;
    c.setup_experiment(0.0, t_end)?;
    c.enter_initialization_mode()?;
    c.exit_initialization_mode()?;
    let ins = [controller.vr("theta")?, controller.vr("omega")?];
    let outs = [controller.vr("u_bar")?, controller.vr("psi_hat")?];
    let (mut x1, mut x2) = (0.0_f64, 0.0_f64);
    let mut rows = Vec::new();
    let mut target = Vec::new();
    let mut y = [0.0; 2];
    for k in 0..n {
        let t = k as f64 * h;
        c.set_reals(&ins, &[x1, x2])?;
        c.do_step(t, h)?;
        c.get_reals(&outs, &mut y)?;
        let (ubar, psi_hat) = (y[0], y[1]);
        if t >= settle {
            rows.push(vec![(omega * t).sin(), (omega * t).cos(), 1.0]);
            target.push(psi_hat);
        }
        // Exact integration of θ̈ = α3·ū + A·sin(ωt) over [t, t + h).
        let acc = alpha3 * ubar;
        let (c0, c1) = ((omega * t).cos(), (omega * (t + h)).cos());
        let (s0, s1) = ((omega * t).sin(), (omega * (t + h)).sin());
        x1 += x2 * h + 0.5 * acc * h * h + amplitude / omega * (h * c0 - (s1 - s0) / omega);
        x2 += acc * h + amplitude / omega * (c0 - c1);
    }
    c.terminate()?;
    let ls = least_squares(&rows, &target)?;
    let (p, q) = (ls.x[0], ls.x[1]);
    let gain = (p * p + q * q).sqrt() / amplitude;
    let (tg, tp) = theory(lambda_d, omega);
    // Unwrap to the branch nearest eq. 16's phase.
    let mut phase = q.atan2(p).to_degrees();
    while phase - tp > 180.0 {
        phase -= 360.0;
    }
    while phase - tp < -180.0 {
        phase += 360.0;
    }
    Ok(BodePoint {
        omega,
        gain_db: 20.0 * gain.log10(),
        phase_deg: phase,
        theory_gain_db: tg,
        theory_phase_deg: tp,
    })
}

/// The frequencies of Figure 2: 0.3 to 300 rad/s, log spaced.
pub fn frequencies() -> Vec<f64> {
    let n = 25;
    (0..n)
        .map(|i| 0.3 * 1000f64.powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// Ψ̂/Ψ over [`frequencies`] for one λd.
pub fn sweep(controller: &Fmu, lambda_d: f64) -> Result<Vec<BodePoint>> {
    frequencies()
        .into_iter()
        .map(|w| measure(controller, lambda_d, w, 1.0))
        .collect()
}

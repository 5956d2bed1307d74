//! Identification of J1 and D1 of eq. 32 (J1·θ̈ = u − D1·θ̇ − Ψ) from any plant FMU, through a
//! [`Mapping`] of its variables (the interface's `u` and `theta` by default), and the controller
//! parameters it recommends ([`identify_mapped`], [`Recommendation`]: also u_max, λd, the dead
//! band, and a verdict).
//!
//! **Experiment.** The plant alone, stepped at h = 2 ms; u = PRBS + Kp·(θ0 − θ): a pseudo-random
//! binary sequence of ±`amplitude` volts with random hold times of 1 to 100 steps (a flat
//! spectrum from about 0.05 Hz up to the Nyquist frequency) plus a weak proportional feedback that
//! only keeps the link near its start angle θ0 (its pole, Kp/D1, lies below 1 rad/s). The
//! regression uses the u actually applied, so the feedback biases nothing on noise-free data.
//!
//! **Model.** With v_k = (θ_{k+1} − θ_k)/h the mean velocity over step k and u held over the
//! step (zero-order hold), eq. 32 is exactly
//!
//! ```text
//! v_k = a·v_{k−1} + β0·u_k + β1·u_{k−1} + γ·(θ_k − θ0) + c,   a = exp(−h·D1/J1),
//! D1 = (1 − a)/(β0 + β1),   J1 = −D1·h / ln a
//! ```
//!
//! (γ absorbs a load that grows with the angle, such as the reduced plant's h·θ or gravity's
//! change with the angle; c a constant load such as an unbalanced weight). Fit A solves it by
//! least squares; fit A± splits β0, β1 by the sign of u − offset (the excitation's centre, the
//! holding command of a loaded plant) and gives D1 extending (u > 0) and
//! retracting (u < 0), which differ for a single-rod cylinder.
//!
//! **When J1 cannot be identified.** On a valve-controlled cylinder J1/D1 is a fraction of a
//! millisecond (≈ 0.3 ms for the nonlinear plant FMU): a = exp(−h·D1/J1) ≈ 1e-3, and what the
//! 2 ms samples show of the fast dynamics is the lightly damped hydraulic mode (≈ 400 rad/s),
//! which a second-order model cannot fit (fit A's R² falls well below 1 and its a is that
//! ringing, not a lag). Fit A is used only when it explains the data (R² ≥ 0.999) and its lag
//! is resolvable (a three standard errors above 0, J1/D1 ≥ h/2). Otherwise `identify` uses
//! fit L, a low-frequency fit: u, v and θ pass through the same low-pass filter F (two first-
//! order stages at ω_f = 20 rad/s, far below the hydraulic mode), which leaves the linear
//! relation v = G(z)·u intact and removes the ringing; at low frequency
//! G ≈ (1/D1)·(1 − T_eq·p), so
//!
//! ```text
//! F v = (1/D1)·F u − (T_eq/D1)·d/dt(F u) + γ·F(θ − θ0) + c,   J1 = D1·T_eq
//! ```
//!
//! T_eq is the velocity response's total low-frequency lag: for eq. 32 it is J1/D1, for the
//! cylinder the hydraulic mode's 2·ζ_h/ω_h plus any valve lag and the lag of the pressures'
//! swing between the load-holding levels of the two directions. J1 = D1·T_eq is thus the
//! hydraulic-mode equivalent in the wide sense: the second-order model with the same
//! low-frequency phase. Fit B, a third-order velocity model (v_k on v_{k−1}, v_{k−2}, u_k,
//! u_{k−1}, u_{k−2}, θ_k − θ0 and 1), is reported beside it: its pole pair is the hydraulic mode
//! (ω_h, ζ_h), which lies below the 250 Hz Nyquist frequency, and 2·ζ_h·D1/ω_h is the narrow
//! hydraulic-mode equivalent. The report says which J1 was used. The SPO treats what the model
//! misses as perturbation, so J1 is not critical: D1 matters more.

use crate::Result;
use crate::analysis::linalg::{LeastSquares, least_squares};
use crate::cosim::transform;
use crate::import::fmu::Value;
use crate::plant::PlantModel;
use crate::plant::mapping::Mapping;

/// The excitation experiment's settings.
#[derive(Clone, Debug)]
pub struct Excitation {
    pub h: f64,
    pub duration: f64,
    /// PRBS amplitude \[V\].
    pub amplitude: f64,
    /// Mean of the PRBS and of the step levels, in V (a plant that needs a holding command).
    pub offset: f64,
    /// Proportional centering feedback [V/rad].
    pub kp: f64,
    /// PRBS hold times are 1..=max_hold steps.
    pub max_hold: usize,
    pub seed: u64,
}

impl Default for Excitation {
    fn default() -> Self {
        Excitation {
            h: 0.002,
            duration: 20.0,
            amplitude: 1.0,
            offset: 0.0,
            kp: 2.0,
            max_hold: 100,
            seed: 0x5eed_1234_abcd_0001,
        }
    }
}

/// How J1 was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum J1Source {
    /// From the first-order velocity lag of fit A.
    VelocityLag,
    /// The low-frequency equivalent D1·T_eq of fit L (the hydraulic-mode equivalent).
    LowFrequency,
    /// Neither fit gave one: J1 = D1·h/10 (a lag well below one sample), flagged.
    Floor,
}

/// The identified model and the quality of the fit.
#[derive(Clone, Debug)]
pub struct Identified {
    pub j1: f64,
    pub d1: f64,
    pub d1_extending: f64,
    pub d1_retracting: f64,
    /// Load stiffness γ expressed in V/rad (the reduced plant's h) and constant load \[V\].
    pub stiffness: f64,
    pub offset: f64,
    pub j1_source: J1Source,
    /// J1/D1 from fit A (may be meaningless when not identifiable), with its relative
    /// standard error.
    pub j1_fit_a: f64,
    pub a: f64,
    pub a_std_err: f64,
    /// Hydraulic mode of fit B, when it has one.
    pub omega_h: Option<f64>,
    pub zeta_h: Option<f64>,
    /// 2·ζ_h·D1/ω_h of fit B, when it has a pole pair.
    pub j1_mode: Option<f64>,
    /// Fit L: D1, T_eq and R².
    pub d1_fit_l: f64,
    pub t_eq: f64,
    pub r2_fit_l: f64,
    /// Which fit gave D1 (and the direction split).
    pub d1_from: &'static str,
    /// R² of fit A (one-step velocity prediction) and the free-run fit (NRMSE %) of fit A's and
    /// fit B's velocity simulation with the recorded u and θ.
    pub r2: f64,
    pub sim_fit_a: f64,
    pub sim_fit_b: f64,
    pub samples: usize,
    /// The direction split at steady velocity (`identify` runs its step experiment; `fit` alone
    /// leaves it `None`).
    pub steady: Option<Steady>,
}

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

impl Identified {
    pub fn report(&self) -> String {
        let mut s = String::new();
        s.push_str(&format!(
            "J1 = {:.6} V.s2/rad ({}), D1 = {:.4} V.s/rad\n",
            self.j1,
            match self.j1_source {
                J1Source::VelocityLag => "from the velocity lag, fit A",
                J1Source::LowFrequency =>
                    "low-frequency (hydraulic-mode) equivalent D1*T_eq, fit L",
                J1Source::Floor => "NOT identifiable: floor D1*h/10",
            },
            self.d1
        ));
        s.push_str(&format!(
            "D1 extending (u > 0) = {:.4}, retracting (u < 0) = {:.4} V.s/rad (D1 from {})\n",
            self.d1_extending, self.d1_retracting, self.d1_from
        ));
        s.push_str(&format!(
            "load: stiffness {:.4} V/rad, offset {:.4} V\n",
            self.stiffness, self.offset
        ));
        s.push_str(&format!(
            "fit A: a = exp(-h*D1/J1) = {:.5} +- {:.5} (J1 from it: {:.6}); R2 = {:.6}; velocity simulation fit {:.2} %\n",
            self.a, self.a_std_err, self.j1_fit_a, self.r2, self.sim_fit_a
        ));
        s.push_str(&format!(
            "fit L (low-pass 20 rad/s): D1 = {:.4}, T_eq = {:.3e} s (J1 = D1*T_eq = {:.4e}); R2 = {:.6}\n",
            self.d1_fit_l,
            self.t_eq,
            self.d1_fit_l * self.t_eq,
            self.r2_fit_l
        ));
        match (self.omega_h, self.zeta_h) {
            (Some(w), Some(z)) => s.push_str(&format!(
                "fit B: hydraulic mode omega_h = {:.1} rad/s ({:.1} Hz), zeta_h = {:.4}, 2*zeta_h*D1/omega_h = {:.4e}; velocity simulation fit {:.2} %\n",
                w,
                w / (2.0 * std::f64::consts::PI),
                z,
                self.j1_mode.unwrap_or(f64::NAN),
                self.sim_fit_b
            )),
            _ => s.push_str(&format!(
                "fit B: no oscillatory pole pair; velocity simulation fit {:.2} %\n",
                self.sim_fit_b
            )),
        }
        s.push_str(&format!("{} samples\n", self.samples));
        if let Some(st) = &self.steady {
            s.push_str(&format!(
                "steady velocity (steps +-1, +-2 x amplitude, {} s): D1 extending = {:.4}, retracting = {:.4} V.s/rad; offset {:.4} V, rms residual {:.2e} V\n",
                (st.hold * 1e3).round() / 1e3,
                st.d1_extend,
                st.d1_retract,
                st.offset,
                st.rms_residual
            ));
        }
        s
    }
}

/// Deterministic 64-bit generator (SplitMix64) for the PRBS.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The recorded experiment: u_k held over [t_k, t_k+1), θ_k at t_k (one more θ than u).
pub struct Record {
    pub h: f64,
    pub u: Vec<f64>,
    pub theta: Vec<f64>,
    /// The excitation's centre \[V\] (its offset): fit A± splits u about it.
    pub centre: f64,
}

/// Runs the excitation on the plant FMU (its parameters `params` set first).
pub fn excite(
    plant: &dyn PlantModel,
    params: &[(String, Value)],
    ex: &Excitation,
) -> Result<Record> {
    excite_mapped(plant, &Mapping::hydraulic_servo(false), params, ex)
}

/// The excitation through a mapping: u in the controller's unit, θ its mapped position.
pub fn excite_mapped(
    plant: &dyn PlantModel,
    mapping: &Mapping,
    params: &[(String, Value)],
    ex: &Excitation,
) -> Result<Record> {
    let mut p = plant.new_instance("identify")?;
    for (name, v) in params {
        p.set(name, *v)?;
    }
    let vr_theta = p.output(&mapping.position.name)?;
    let vr_u = p.input(&mapping.input.name)?;
    p.initialize(0.0, ex.duration)?;
    let n = (ex.duration / ex.h).round() as usize;
    let mut rng = SplitMix(ex.seed);
    let mut theta = Vec::with_capacity(n + 1);
    let mut u = Vec::with_capacity(n);
    let mut y = [0.0];
    p.get_outputs(&[vr_theta], &mut y)?;
    let theta0 = transform(&mapping.position, y[0]);
    let mut level = ex.amplitude;
    let mut hold = 0usize;
    for k in 0..n {
        let t = k as f64 * ex.h;
        p.get_outputs(&[vr_theta], &mut y)?;
        let th = transform(&mapping.position, y[0]);
        if !th.is_finite() {
            return Err(format!(
                "identification: at t = {t} s the plant's `{}` is {}",
                mapping.position.name, y[0]
            )
            .into());
        }
        theta.push(th);
        if hold == 0 {
            level = if rng.next_u64() & 1 == 0 {
                ex.amplitude
            } else {
                -ex.amplitude
            };
            hold = 1 + (rng.next_u64() % ex.max_hold as u64) as usize;
        }
        hold -= 1;
        let uk = ex.offset + level + ex.kp * (theta0 - th);
        u.push(uk);
        p.set_inputs(&[vr_u], &[transform(&mapping.input, uk)])?;
        p.do_step(t, ex.h)?;
    }
    p.get_outputs(&[vr_theta], &mut y)?;
    theta.push(transform(&mapping.position, y[0]));
    p.terminate()?;
    Ok(Record {
        h: ex.h,
        u,
        theta,
        centre: ex.offset,
    })
}

fn nrmse_fit(y: &[f64], yhat: &[f64]) -> f64 {
    let n = y.len().min(yhat.len());
    if n == 0 {
        return 0.0;
    }
    let mean = y.iter().take(n).sum::<f64>() / n as f64;
    let num: f64 = y.iter().zip(yhat).map(|(a, b)| (a - b).powi(2)).sum();
    let den: f64 = y.iter().take(n).map(|a| (a - mean).powi(2)).sum();
    if den <= 0.0 {
        return 0.0;
    }
    100.0 * (1.0 - (num / den).sqrt())
}

/// Fits J1 and D1 to a recorded experiment.
pub fn fit(rec: &Record) -> Result<Identified> {
    let h = rec.h;
    let n = rec.u.len();
    if rec.theta.len() != n + 1 || n < 100 {
        return Err("identification needs at least 100 samples".into());
    }
    let theta0 = rec.theta[0];
    let v: Vec<f64> = (0..n)
        .map(|k| (rec.theta[k + 1] - rec.theta[k]) / h)
        .collect();
    let pos = |x: f64| x.max(0.0);
    let neg = |x: f64| x.min(0.0);
    let skip = 2;

    // Fit A: v_k = a v_{k-1} + b0 u_k + b1 u_{k-1} + g (θ_k − θ0) + c.
    let mut rows_a = Vec::new();
    let mut rows_split = Vec::new();
    let mut rows_b = Vec::new();
    let mut target = Vec::new();
    for k in skip..n {
        let dth = rec.theta[k] - theta0;
        rows_a.push(vec![v[k - 1], rec.u[k], rec.u[k - 1], dth, 1.0]);
        let (du, du_prev) = (rec.u[k] - rec.centre, rec.u[k - 1] - rec.centre);
        rows_split.push(vec![
            v[k - 1],
            pos(du),
            neg(du),
            pos(du_prev),
            neg(du_prev),
            dth,
            1.0,
        ]);
        rows_b.push(vec![
            v[k - 1],
            v[k - 2],
            rec.u[k],
            rec.u[k - 1],
            rec.u[k - 2],
            dth,
            1.0,
        ]);
        target.push(v[k]);
    }
    let fa: LeastSquares = least_squares(&rows_a, &target)?;
    let (a, b0, b1, g, c) = (fa.x[0], fa.x[1], fa.x[2], fa.x[3], fa.x[4]);
    let bsum = b0 + b1;
    if bsum.abs() < 1e-300 {
        return Err("identification: the plant does not respond to u".into());
    }
    let d1 = (1.0 - a) / bsum;
    let stiffness = -g / bsum;
    let offset = -c / bsum;
    let fs = least_squares(&rows_split, &target)?;
    let d1_extending = (1.0 - fs.x[0]) / (fs.x[1] + fs.x[3]);
    let d1_retracting = (1.0 - fs.x[0]) / (fs.x[2] + fs.x[4]);

    let j1_fit_a = if a > 0.0 && a < 1.0 {
        -d1 * h / a.ln()
    } else {
        f64::NAN
    };
    let a_ok = a > 0.0 && a < 1.0 && a > 3.0 * fa.std_err[0] && j1_fit_a / d1 >= 0.5 * h;

    // Free-run velocity simulations (the recorded θ enters only through the load term).
    let mut va = vec![0.0; n];
    let mut vb = vec![0.0; n];
    va[0] = v[0];
    va[1] = v[1];
    vb[0] = v[0];
    vb[1] = v[1];
    let fb = least_squares(&rows_b, &target)?;
    for k in skip..n {
        let dth = rec.theta[k] - theta0;
        va[k] = a * va[k - 1] + b0 * rec.u[k] + b1 * rec.u[k - 1] + g * dth + c;
        let x = &fb.x;
        vb[k] = x[0] * vb[k - 1]
            + x[1] * vb[k - 2]
            + x[2] * rec.u[k]
            + x[3] * rec.u[k - 1]
            + x[4] * rec.u[k - 2]
            + x[5] * dth
            + x[6];
    }
    let sim_fit_a = nrmse_fit(&v[skip..], &va[skip..]);
    let sim_fit_b = nrmse_fit(&v[skip..], &vb[skip..]);

    // Fit B's poles: z² − a1 z − a2 = 0.
    let (a1, a2) = (fb.x[0], fb.x[1]);
    let disc = a1 * a1 + 4.0 * a2;
    let (mut omega_h, mut zeta_h, mut j1_mode) = (None, None, None);
    if disc < 0.0 {
        let r = (-a2).sqrt();
        let phi = (-disc).sqrt().atan2(a1);
        if r > 0.0 && r < 1.0 {
            // s = ln(r e^{iφ})/h
            let sr = r.ln() / h;
            let si = phi / h;
            let w = (sr * sr + si * si).sqrt();
            let z = -sr / w;
            omega_h = Some(w);
            zeta_h = Some(z);
            j1_mode = Some(2.0 * z * d1 / w);
        }
    } else {
        // Two real poles: J1 = D1·(τ1 + τ2) for those in (0, 1).
        let z1 = 0.5 * (a1 + disc.sqrt());
        let z2 = 0.5 * (a1 - disc.sqrt());
        let tau = |z: f64| {
            if z > 0.0 && z < 1.0 { -h / z.ln() } else { 0.0 }
        };
        let sum = tau(z1) + tau(z2);
        if sum > 0.0 {
            j1_mode = Some(d1 * sum);
        }
    }

    // Fit L: the same low-pass filter on every signal; the first second (filter start) is left out.
    let wf = 20.0;
    let alpha = 1.0 - (-wf * h).exp();
    let lowpass = |x: &[f64]| -> Vec<f64> {
        let mut y1 = x.first().copied().unwrap_or(0.0);
        let mut y2 = y1;
        x.iter()
            .map(|&xi| {
                y1 += alpha * (xi - y1);
                y2 += alpha * (y1 - y2);
                y2
            })
            .collect()
    };
    let dth: Vec<f64> = rec.theta[..n].iter().map(|x| x - theta0).collect();
    let uf = lowpass(&rec.u);
    let about_centre = |side: fn(f64) -> f64| -> Vec<f64> {
        rec.u.iter().map(|&x| side(x - rec.centre)).collect()
    };
    let upf = lowpass(&about_centre(pos));
    let unf = lowpass(&about_centre(neg));
    let vf = lowpass(&v);
    let thf = lowpass(&dth);
    let start = ((1.0 / h) as usize).min(n / 2).max(1);
    let mut rows_l = Vec::new();
    let mut rows_ls = Vec::new();
    let mut target_l = Vec::new();
    for k in start..n {
        let du = (uf[k] - uf[k - 1]) / h;
        rows_l.push(vec![uf[k], du, thf[k], 1.0]);
        rows_ls.push(vec![upf[k], unf[k], du, thf[k], 1.0]);
        target_l.push(vf[k]);
    }
    let fl = least_squares(&rows_l, &target_l)?;
    let d1_fit_l = 1.0 / fl.x[0];
    let t_eq = -fl.x[1] / fl.x[0];
    let fls = least_squares(&rows_ls, &target_l)?;

    let use_a = a_ok && fa.r2 >= 0.999;
    let (d1, d1_extending, d1_retracting, stiffness, offset, d1_from) = if use_a {
        (d1, d1_extending, d1_retracting, stiffness, offset, "fit A")
    } else {
        (
            d1_fit_l,
            1.0 / fls.x[0],
            1.0 / fls.x[1],
            -fl.x[2] / fl.x[0],
            -fl.x[3] / fl.x[0],
            "fit L",
        )
    };
    let (j1, j1_source) = if use_a {
        (j1_fit_a, J1Source::VelocityLag)
    } else if t_eq > 0.0 && t_eq.is_finite() {
        (d1 * t_eq, J1Source::LowFrequency)
    } else {
        (d1 * h / 10.0, J1Source::Floor)
    };
    if !(d1.is_finite() && d1 > 0.0) {
        return Err(format!("identification gave a non-physical D1 = {d1}").into());
    }
    Ok(Identified {
        j1,
        d1,
        d1_extending,
        d1_retracting,
        stiffness,
        offset,
        j1_source,
        j1_fit_a,
        a,
        a_std_err: fa.std_err[0],
        omega_h,
        zeta_h,
        j1_mode,
        d1_fit_l,
        t_eq,
        r2_fit_l: fl.r2,
        d1_from,
        r2: fa.r2,
        sim_fit_a,
        sim_fit_b,
        samples: n,
        steady: None,
    })
}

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

/// Excites the plant FMU and fits J1, D1.
/// Also runs the step experiment for the direction split at steady velocity ([`Steady`]).
pub fn identify(
    plant: &dyn PlantModel,
    params: &[(String, Value)],
    ex: &Excitation,
) -> Result<Identified> {
    let mut id = fit(&excite(plant, params, ex)?)?;
    id.steady = Some(steady_gains(plant, params, ex, id.stiffness)?);
    Ok(id)
}

/// The controller's default sample period `Ts` in s, the start value of its variable table (the
/// recommendation takes the step identify ran at, `Recommendation::ts`).
pub fn controller_sample_period() -> f64 {
    tsmcspo_control::Parameters::default().Ts
}

/// What `identify` recommends for the controller, and whether to trust it.
#[derive(Clone, Debug)]
pub struct Recommendation {
    pub id: Identified,
    pub j1: f64,
    pub d1: f64,
    pub d1_retract: f64,
    /// From the input's range through the mapping; `None` when it declares none.
    pub u_max: Option<f64>,
    /// Where that range comes from, for the report.
    pub u_max_from: String,
    pub lambda_d: f64,
    pub r_max: f64,
    /// The controller's sample period: the step the experiment ran at (the loop's step).
    pub ts: f64,
    /// The command that holds the plant at rest \[V\] (the fit's constant load) and whether it
    /// was found because the given offset did not hold it ([`find_hold`]).
    pub hold: f64,
    pub hold_found: bool,
    /// The perturbation bound measured \[V\] and the Γ it gives ([`gamma_for`]).
    pub perturbation: f64,
    pub gamma: f64,
    /// Half-width of the dead band found in V, 0 when none is significant, and its std. error.
    pub deadband: f64,
    pub deadband_found: f64,
    pub deadband_std_err: f64,
    /// The fit's quality in words, and why it is refused (if it is).
    pub quality: String,
    pub refusal: Option<String>,
}

/// Γ for a perturbation bound `perturbation` [V] on a plant of inertia `j1` [V·s²/rad], at least
/// the default 1. Assumption 1 (eq. 3) asks Γ > |Ψ|, and the sliding condition of eq. 23,
/// Γ·R_max·(k1/ε0) > (k1/ε0)·|x̃2|, holds with |x̃2| ≤ R_max·|Ψ| (eq. 12, 18) for exactly that
/// Γ. Ψ is in the observer model's unit (eq. 4: θ̈ = α3·ū + Ψ, rad/s²), and a command of
/// `perturbation` volts is an acceleration of perturbation/J1 there (u = J1·α3·ū + D1·x̂2, eq. 34).
pub fn gamma_for(perturbation: f64, j1: f64) -> f64 {
    let gamma = perturbation.abs() / j1;
    if gamma.is_finite() {
        gamma.max(1.0)
    } else {
        1.0
    }
}

/// The perturbation bound identify measures \[V\]: the holding command (the controller's eq. 32
/// has no constant load, so all of it is Ψ for the observer) plus three rms residuals of the
/// step experiment's fit (what the model leaves unexplained at steady velocity).
pub fn perturbation_bound(hold: f64, steady: &Steady) -> f64 {
    hold.abs() + 3.0 * steady.rms_residual
}

/// λd for Ts: 20 1/s (the paper's faster pole) unless eq. 17's λd·Ts ≤ 1/15 asks for less.
pub fn lambda_d_for(ts: f64) -> f64 {
    20.0_f64.min(1.0 / (15.0 * ts))
}

/// Passes of the PRBS at most: the first around the given offset, each further one around the
/// holding command the previous fit found.
const HOLD_PASSES: usize = 3;

/// The PRBS experiment and its fit around a command that holds the plant. A constant load
/// (a weight, a load torque) turns the plant backwards under steps around a command that does not
/// hold it, and the step experiment then sees one direction only. The PRBS's centering feedback
/// keeps the plant near its start even so, and its fit's constant load is the holding command
/// (v = 0 at θ0 in eq. 32 with the load: u = offset): when it lies more than half the amplitude
/// away from the excitation's centre, the experiment runs again around it. Refused, naming the
/// command, when it does not settle or when the steps around it (±2 × amplitude) would leave the
/// input's range. Returns the record, its fit and the excitation it ran with.
pub fn find_hold(
    plant: &dyn PlantModel,
    mapping: &Mapping,
    params: &[(String, Value)],
    ex: &Excitation,
    u_max: Option<f64>,
) -> Result<(Record, Identified, Excitation)> {
    let mut ex = ex.clone();
    let mut hold = ex.offset;
    for pass in 1..=HOLD_PASSES {
        let rec = excite_mapped(plant, mapping, params, &ex)?;
        let span = rec
            .theta
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        let moved = span.1 - span.0;
        if moved.is_nan() || moved <= 1e-9 {
            return Err(format!(
                "identification refused: the position `{}` did not move under the excitation (+-{} around {}); check the mapping (input `{}`, gain {}) and raise --amplitude",
                mapping.position.name, ex.amplitude, ex.offset, mapping.input.name, mapping.input.gain
            )
            .into());
        }
        let id = fit(&rec)?;
        hold = id.offset;
        if (hold - ex.offset).abs() <= 0.5 * ex.amplitude {
            return Ok((rec, id, ex));
        }
        let reach = hold.abs() + 2.0 * ex.amplitude;
        if let Some(limit) = u_max.filter(|&limit| reach > limit) {
            return Err(format!(
                "identification refused: the plant needs about {hold:.3} V to hold, and the steps of +-2 x {} V around it reach {reach:.3} V, beyond the input's range +-{limit}: run with --offset {hold:.3} and a smaller --amplitude",
                ex.amplitude
            )
            .into());
        }
        if pass == HOLD_PASSES {
            break;
        }
        ex.offset = hold;
    }
    Err(format!(
        "identification refused: the holding command did not settle in {HOLD_PASSES} passes: the plant needs about {hold:.3} V to hold (the last pass ran around {:.3} V); run with --offset {hold:.3}",
        ex.offset
    )
    .into())
}

/// Identification through a mapping: the PRBS fit (again around the holding command when the
/// given offset does not hold the plant, [`find_hold`]), the step experiment, a dead band if the
/// steps show one (then the PRBS fit again with the command the valve passes), the
/// recommendation and its verdict.
pub fn identify_mapped(
    plant: &dyn PlantModel,
    mapping: &Mapping,
    params: &[(String, Value)],
    ex: &Excitation,
    u_max: Option<(f64, String)>,
) -> Result<Recommendation> {
    let (rec, id, held) = find_hold(plant, mapping, params, ex, u_max.as_ref().map(|u| u.0))?;
    let hold_found = held.offset != ex.offset;
    let ex = &held;
    let mut id = id;
    // The steps must outlast the velocity lag J1/D1 (10 lags, at least the own plant's 0.6 s).
    let hold_s = STEP_HOLD.max(10.0 * id.j1 / id.d1).min(10.0);
    let windows = step_windows(plant, mapping, params, ex, hold_s)?;
    let (db, db_se) = fit_deadband(&windows)?;
    // Significant: well above its standard error and 2 % of the excitation.
    let found = db > 3.0 * db_se && db > 0.02 * ex.amplitude;
    let deadband = if found { db } else { 0.0 };
    if found {
        let passed = Record {
            h: rec.h,
            u: rec.u.iter().map(|&u| through_deadband(u, db)).collect(),
            theta: rec.theta.clone(),
            centre: through_deadband(rec.centre, db),
        };
        id = fit(&passed)?;
    }
    let steady = fit_steady(&windows, id.stiffness, deadband, hold_s)?;
    id.steady = Some(steady);
    let mut refusal = None;
    let quality = match id.j1_source {
        J1Source::VelocityLag => format!(
            "good: fit A explains the velocity (R2 = {:.6} >= 0.999, free-run fit {:.1} %)",
            id.r2, id.sim_fit_a
        ),
        J1Source::LowFrequency => {
            if id.r2_fit_l < 0.98 {
                refusal = Some(format!(
                    "the low-frequency fit explains too little (R2 = {:.4} < 0.98): the plant is not close to eq. 32 over this excitation; try a smaller --amplitude, a longer --duration or an --offset that holds the plant in its working range",
                    id.r2_fit_l
                ));
            }
            format!(
                "fair: J1 is the low-frequency equivalent (fit L R2 = {:.6}; fit A R2 = {:.4} < 0.999)",
                id.r2_fit_l, id.r2
            )
        }
        J1Source::Floor => {
            refusal = Some("J1 is not identifiable from this response (no resolvable lag, no low-frequency lag)".into());
            "poor".into()
        }
    };
    if windows.iter().any(|w| w.omega.abs() < 1e-12) {
        refusal.get_or_insert_with(|| {
            format!(
                "the plant did not move in some step of +-{} around {} (a dead band or a limit stop?): raise --amplitude",
                ex.amplitude, ex.offset
            )
        });
    }
    // The PRBS and the steps see the same plant only if their D1 agree.
    let d1_steps = 0.5 * (steady.d1_extend + steady.d1_retract);
    if !(0.67..=1.5).contains(&(id.d1 / d1_steps)) {
        refusal.get_or_insert_with(|| {
            format!(
                "the PRBS fit (D1 = {:.4}) and the steps (D1 = {d1_steps:.4}) disagree: a dead band, a limit or a nonlinearity that this excitation cannot separate; try a larger --amplitude",
                id.d1
            )
        });
    }
    if found && db > 0.8 * ex.amplitude {
        refusal.get_or_insert_with(|| {
            format!(
                "the dead band found ({db:.4}) is close to the excitation's amplitude {}: raise --amplitude to at least {:.3}",
                ex.amplitude,
                2.0 * db
            )
        });
    }
    // The controller samples at the loop's step, the step identify ran at.
    let ts = ex.h;
    let lambda_d = lambda_d_for(ts);
    let perturbation = perturbation_bound(id.offset, &steady);
    Ok(Recommendation {
        j1: id.j1,
        d1: id.d1,
        d1_retract: steady.d1_retract,
        u_max: u_max.as_ref().map(|u| u.0),
        u_max_from: u_max.map(|u| u.1).unwrap_or_default(),
        lambda_d,
        r_max: tsmcspo_control::spo::r_max(lambda_d),
        ts,
        hold: id.offset,
        hold_found,
        perturbation,
        gamma: gamma_for(perturbation, id.j1),
        deadband,
        deadband_found: db,
        deadband_std_err: db_se,
        quality,
        refusal,
        id,
    })
}

impl Recommendation {
    /// The controller parameters to set, as (name, value).
    pub fn parameters(&self) -> Vec<(String, Value)> {
        let mut p = vec![
            ("J1".to_string(), Value::Real(self.j1)),
            ("D1".to_string(), Value::Real(self.d1)),
            ("D1_retract".to_string(), Value::Real(self.d1_retract)),
            ("lambda_d".to_string(), Value::Real(self.lambda_d)),
            ("Ts".to_string(), Value::Real(self.ts)),
            ("gamma".to_string(), Value::Real(self.gamma)),
        ];
        if let Some(u) = self.u_max {
            p.push(("u_max".to_string(), Value::Real(u)));
        }
        if self.deadband > 0.0 {
            p.push(("u_db".to_string(), Value::Real(self.deadband)));
        }
        p
    }

    pub fn report(&self) -> String {
        let mut s = self.id.report();
        s.push_str(&format!(
            "dead band: {:.4} +- {:.4} V in the controller's unit ({})\n",
            self.deadband_found,
            self.deadband_std_err,
            if self.deadband > 0.0 {
                "significant: compensated in the fit, recommended as u_db"
            } else {
                "not significant"
            }
        ));
        s.push_str(&format!("fit quality: {}\n", self.quality));
        if self.hold_found {
            s.push_str(&format!(
                "holding command: the plant needs about {:.4} V to hold; identified around it (as --offset {:.4})\n",
                self.hold, self.hold
            ));
        }
        s.push_str("recommended controller parameters:\n");
        s.push_str(&format!("  J1         = {:.6e} V.s2/rad\n", self.j1));
        s.push_str(&format!("  D1         = {:.6} V.s/rad\n", self.d1));
        s.push_str(&format!(
            "  D1_retract = {:.6} V.s/rad (with asymmetry = 1; D1 extending at steady velocity {:.6})\n",
            self.d1_retract,
            self.id.steady.map_or(f64::NAN, |s| s.d1_extend)
        ));
        match self.u_max {
            Some(u) => s.push_str(&format!(
                "  u_max      = {u:.6} V ({})\n",
                self.u_max_from
            )),
            None => s.push_str(
                "  u_max      : the plant's input declares no range; set it to your actuator's limit\n",
            ),
        }
        s.push_str(&format!(
            "  lambda_d   = {:.1} 1/s for Ts = {} s (eq. 17: lambda_d*Ts = {:.3} <= 1/15; eq. 18: R_max = {:.5} s)\n",
            self.lambda_d,
            self.ts,
            self.lambda_d * self.ts,
            self.r_max
        ));
        s.push_str(&format!(
            "  gamma      = {:.6} rad/s2 (perturbation bound {:.4} V = |holding command| + 3 x rms residual, over J1: Assumption 1, eq. 3, 23)\n",
            self.gamma, self.perturbation
        ));
        if self.deadband > 0.0 {
            s.push_str(&format!(
                "  u_db       = {:.6} V (dead-band compensation)\n",
                self.deadband
            ));
        }
        match &self.refusal {
            Some(r) => s.push_str(&format!("REFUSED: {r}\n")),
            None => s.push_str("accepted: set these on the controller (switching = 2, eps_c = 0.2 for a real plant)\n"),
        }
        s
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// A ZOH-exact simulation of J·θ̈ = u − D·θ̇ − kθ, substepped.
    fn simulate(j: f64, d: f64, k: f64) -> Record {
        let h = 0.002;
        let n = 10000;
        let mut rng = SplitMix(7);
        let (mut th, mut om) = (0.0, 0.0);
        let mut theta = vec![0.0];
        let mut u = Vec::new();
        let mut level = 1.0;
        let mut hold = 0;
        for _ in 0..n {
            if hold == 0 {
                level = if rng.next_u64() & 1 == 0 { 1.0 } else { -1.0 };
                hold = 1 + (rng.next_u64() % 25) as usize;
            }
            hold -= 1;
            let uk = level - 2.0 * th;
            u.push(uk);
            let m = 200;
            let dt = h / m as f64;
            for _ in 0..m {
                // RK4
                let f = |th: f64, om: f64| (om, (uk - d * om - k * th) / j);
                let (k1a, k1b) = f(th, om);
                let (k2a, k2b) = f(th + 0.5 * dt * k1a, om + 0.5 * dt * k1b);
                let (k3a, k3b) = f(th + 0.5 * dt * k2a, om + 0.5 * dt * k2b);
                let (k4a, k4b) = f(th + dt * k3a, om + dt * k3b);
                th += dt / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
                om += dt / 6.0 * (k1b + 2.0 * k2b + 2.0 * k3b + k4b);
            }
            theta.push(th);
        }
        Record {
            h,
            u,
            theta,
            centre: 0.0,
        }
    }

    #[test]
    fn recovers_the_reduced_plant() {
        let id = fit(&simulate(3.47, 45.35, 0.0)).unwrap();
        assert_eq!(id.j1_source, J1Source::VelocityLag);
        assert!((id.d1 / 45.35 - 1.0).abs() < 1e-4, "{}", id.report());
        assert!((id.j1 / 3.47 - 1.0).abs() < 1e-3, "{}", id.report());
    }

    #[test]
    fn flags_an_unidentifiable_lag() {
        let id = fit(&simulate(8.0 * 0.0003, 8.0, 0.0)).unwrap();
        assert!((id.d1 / 8.0 - 1.0).abs() < 1e-3, "{}", id.report());
        assert_ne!(id.j1_source, J1Source::VelocityLag, "{}", id.report());
    }
}

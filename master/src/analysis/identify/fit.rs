//! The fits of a recorded excitation (A, A±, L and B) and the J1, D1 they give.

use super::excitation::Record;
use super::steady::Steady;
use crate::Result;
use crate::analysis::linalg::{LeastSquares, least_squares};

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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::analysis::identify::excitation::SplitMix;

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

//! The model's parameters in the form the right-hand sides use (derived quantities computed once),
//! and the parameter checks of fmi2ExitInitializationMode.

use super::Values;
use fmi_core::{ModelError, Num, require};

/// The shortest spool time constant the explicit integrator resolves: it needs steps of about
/// 3·tau_v, so 1 µs costs some 700 internal steps per 2 ms. A faster spool is instantaneous at
/// the hydraulics' time scale (1/omega_h, milliseconds) and is run as tau_v = 0.
pub const TAU_V_INSTANT: f64 = 1e-6;

/// Plain copy of everything the right-hand sides read, with A1, A2, kv, m_eq precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    // geometry
    pub a1: f64,
    pub a2: f64,
    pub stroke: f64,
    pub v01: f64,
    pub v02: f64,
    pub r: f64,
    pub inv_r: f64,
    pub x_p0: f64,
    // hydraulics
    pub ps: f64,
    pub pt: f64,
    pub beta_e: f64,
    pub ct: f64,
    // valve
    pub kv: f64,
    pub u_sat: f64,
    pub tau_v: f64,
    pub dp_reg2: f64,
    // mechanics
    pub b: f64,
    pub m_eq: f64,
    pub inv_m_eq: f64,
    /// m_load·g·r_load / R: gravity force at the piston at θ = 0 (times cos θ).
    pub f_grav0: f64,
    // end stops
    pub k_stop: f64,
    pub d_stop: f64,
    pub delta_stop: f64,
    // cavitation
    pub p_vap: f64,
    pub p_cav: f64,
    pub inv_p_cav: f64,
    // reduced model
    pub j1: f64,
    pub d1: f64,
    pub h: f64,
    pub f_gain: f64,
    // integrator
    pub rtol: f64,
    pub h_max: f64,
}

impl Params {
    pub fn from_values(v: &Values) -> Self {
        let quarter_pi = core::f64::consts::FRAC_PI_4;
        let a1 = quarter_pi * v.d_bore * v.d_bore;
        let a2 = quarter_pi * (v.d_bore * v.d_bore - v.d_rod * v.d_rod);
        let m_eq = v.m_piston + v.J_link / (v.R * v.R);
        Params {
            a1,
            a2,
            stroke: v.stroke,
            v01: v.V01,
            v02: v.V02,
            r: v.R,
            inv_r: 1.0 / v.R,
            x_p0: v.x_p0,
            ps: v.Ps,
            pt: v.Pt,
            beta_e: v.beta_e,
            ct: v.Ct,
            kv: v.Q_nom / (v.u_nom * v.dp_nom.sqrt()),
            u_sat: v.u_sat,
            tau_v: if v.tau_v < TAU_V_INSTANT {
                0.0
            } else {
                v.tau_v
            },
            dp_reg2: v.dp_reg * v.dp_reg,
            b: v.b,
            m_eq,
            inv_m_eq: 1.0 / m_eq,
            f_grav0: v.m_load * v.g * v.r_load / v.R,
            k_stop: v.k_stop,
            d_stop: v.d_stop,
            delta_stop: v.delta_stop,
            p_vap: v.p_vap,
            p_cav: v.p_cav,
            inv_p_cav: 1.0 / v.p_cav,
            j1: v.J1,
            d1: v.D1,
            h: v.h,
            f_gain: v.F_gain,
            rtol: v.rtol,
            h_max: v.h_max,
        }
    }

    /// Piston position of a link angle (eq. 25).
    pub fn x_of_theta(&self, theta: f64) -> f64 {
        self.x_p0 + self.r * theta
    }

    /// Link angle of a piston position (eq. 25).
    pub fn theta_of_x(&self, x: f64) -> f64 {
        (x - self.x_p0) * self.inv_r
    }

    /// ω_h = √(βe·(A1²/V1 + A2²/V2)/m_eq) at piston position x.
    pub fn omega_h(&self, x: f64) -> f64 {
        let v1 = self.v01 + self.a1 * x;
        let v2 = self.v02 + self.a2 * (self.stroke - x);
        (self.beta_e * (self.a1 * self.a1 / v1 + self.a2 * self.a2 / v2) / self.m_eq).sqrt()
    }
}

/// What the table's ranges cannot say: relations between parameters. The layer has checked
/// every row (finite, `min`/`max`, the `model` selector's values) before this runs.
pub fn check(v: &Values) -> Result<(), ModelError> {
    // geometry: areas come from the diameters, so this is the "non-positive area" check.
    require(
        "d_rod",
        v.d_rod,
        v.d_rod < v.d_bore,
        &format!("< d_bore = {}", Num(v.d_bore)),
    )?;
    require(
        "x_p0",
        v.x_p0,
        v.x_p0 <= v.stroke,
        &format!("within the stroke [0, {}]", Num(v.stroke)),
    )?;
    let x_start = v.x_p0 + v.R * v.theta_start;
    require(
        "theta_start",
        v.theta_start,
        x_start >= 0.0 && x_start <= v.stroke,
        &format!(
            "within [{}, {}] so that x_p0 + R·theta_start lies in the stroke",
            Num(-v.x_p0 / v.R),
            Num((v.stroke - v.x_p0) / v.R)
        ),
    )?;
    // hydraulics
    require("Ps", v.Ps, v.Ps > v.Pt, &format!("> Pt = {}", Num(v.Pt)))?;
    // cavitation
    require(
        "p_vap",
        v.p_vap,
        v.p_vap + v.p_cav < v.Pt,
        &format!("p_vap + p_cav < Pt = {}", Num(v.Pt)),
    )?;
    Ok(())
}

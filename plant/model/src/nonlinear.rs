//! Model 2: the nonlinear valve-controlled single-rod cylinder driving the link (eq. 25-28).
//!
//! State y = [x_p, v_p, P1, P2, x_v] (eq. 26 plus the pressures and the spool):
//!   ẋ_p = v_p                                                             (eq. 27)
//!   m_eq·v̇_p = A1·P1 − A2·P2 − b·v_p − F_grav(θ) − F_ext + F_stop          (eq. 27)
//!   Ṗ1 = β(P1)/V1·( Q1 − A1·v_p − Ct·(P1 − P2))                           (eq. 28)
//!   Ṗ2 = β(P2)/V2·( Q2 + A2·v_p + Ct·(P1 − P2))                           (eq. 28, signs fixed)
//!   ẋ_v = (sat(u) − x_v)/τv   (τv > 0; else x_v = sat(u), held)
//! with V1 = V01 + A1·x_p, V2 = V02 + A2·(L − x_p), θ = (x_p − x_p0)/R (eq. 25),
//! m_eq = m_piston + J_link/R², F_grav = m_load·g·r_load·cos θ / R, Q1, Q2 from `valve`.

use super::params::Params;
use super::valve;

pub const N: usize = 5;
pub const X: usize = 0;
pub const V: usize = 1;
pub const P1: usize = 2;
pub const P2: usize = 3;
pub const XV: usize = 4;

/// Inputs held over a communication step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    pub u: f64,
    pub f_ext: f64,
}

/// Smallest s of `bulk_fraction`: keeps a little compliance at the vapour bound so that a chamber
/// held there by `project` recovers as soon as fluid flows in.
pub const S_MIN: f64 = 1e-3;

/// Fraction of βe left at pressure p (cavitation / vapour bound): with
/// s = clamp((p − p_vap)/p_cav, S_MIN, 1), g = s·(2 − s). The bulk modulus falls to 0.2 % of βe
/// at the vapour bound, so Ṗ almost stops there (the chamber fills with vapour instead of pulling
/// a vacuum); g is C¹ at s = 1. `project` then keeps P ≥ p_vap.
#[inline(always)]
pub fn bulk_fraction(p: &Params, pressure: f64) -> f64 {
    let s = ((pressure - p.p_vap) * p.inv_p_cav).clamp(S_MIN, 1.0);
    s * (2.0 - s)
}

/// Chamber volumes; floored at 1 % of the dead volume so that a deep end-stop penetration can
/// never make a volume vanish (with the default k_stop the floor is never reached).
#[inline(always)]
pub fn volumes(p: &Params, x: f64) -> (f64, f64) {
    let v1 = (p.v01 + p.a1 * x).max(0.01 * p.v01);
    let v2 = (p.v02 + p.a2 * (p.stroke - x)).max(0.01 * p.v02);
    (v1, v2)
}

/// End stops at x_p = 0 and x_p = L: spring k_stop with a damping that ramps up linearly over
/// the first delta_stop of penetration (so the force is continuous at contact); a stop only
/// pushes, never pulls.
#[inline(always)]
pub fn stop_force(p: &Params, x: f64, v: f64) -> f64 {
    if x < 0.0 {
        let d = -x;
        let f = p.k_stop * d - p.d_stop * (d / p.delta_stop).min(1.0) * v;
        f.max(0.0)
    } else if x > p.stroke {
        let d = x - p.stroke;
        let f = -p.k_stop * d - p.d_stop * (d / p.delta_stop).min(1.0) * v;
        f.min(0.0)
    } else {
        0.0
    }
}

/// Gravity of link and load, as a force at the piston against extension (positive θ lifts it).
#[inline(always)]
pub fn gravity_force(p: &Params, x: f64) -> f64 {
    p.f_grav0 * libm::cos(p.theta_of_x(x))
}

/// The cylinder and link part of eq. 27-28: d/dt of (x_p, v_p, P1, P2) for the flows q1, q2
/// into the chambers. `rhs` feeds it the valve's flows; the split cylinder FMU (plant/cylinder)
/// takes them as inputs.
#[inline(always)]
pub fn cylinder_rhs(
    p: &Params,
    f_ext: f64,
    (x, v, p1, p2): (f64, f64, f64, f64),
    (q1, q2): (f64, f64),
) -> [f64; 4] {
    let (v1, v2) = volumes(p, x);
    let q_leak = p.ct * (p1 - p2);
    let f = p.a1 * p1 - p.a2 * p2 - p.b * v - gravity_force(p, x) - f_ext + stop_force(p, x, v);
    [
        v,                                                               // eq. 27
        f * p.inv_m_eq,                                                  // eq. 27
        p.beta_e * bulk_fraction(p, p1) / v1 * (q1 - p.a1 * v - q_leak), // eq. 28
        p.beta_e * bulk_fraction(p, p2) / v2 * (q2 + p.a2 * v + q_leak), // eq. 28 (fixed)
    ]
}

/// The right-hand side of eq. 27-28 (with the spool lag).
#[inline(always)]
pub fn rhs(p: &Params, inp: &Inputs, y: &[f64; N], dy: &mut [f64; N]) {
    let xv = valve::saturate(y[XV], p.u_sat);
    let flows = valve::flows(p, xv, y[P1], y[P2]);
    let d = cylinder_rhs(p, inp.f_ext, (y[X], y[V], y[P1], y[P2]), flows);
    dy[X] = d[X];
    dy[V] = d[V];
    dy[P1] = d[P1];
    dy[P2] = d[P2];
    dy[XV] = if p.tau_v > 0.0 {
        (valve::saturate(inp.u, p.u_sat) - y[XV]) / p.tau_v
    } else {
        0.0
    };
}

/// Pressure of both chambers at the static equilibrium at θ with u = 0: the spool is closed, so
/// the only flow is the leakage Ct·(P1 − P2), which vanishes only for P1 = P2 = P; the force
/// balance (A1 − A2)·P = F_grav + F_ext then gives P. Raised to p_vap + p_cav when the load would
/// pull the chambers below that (then it is not an equilibrium: the load starts to move).
pub fn equilibrium_pressure(p: &Params, theta: f64, f_ext: f64) -> f64 {
    let x = p.x_of_theta(theta);
    let pe = (gravity_force(p, x) + f_ext) / (p.a1 - p.a2);
    if pe.is_finite() {
        pe.max(p.p_vap + p.p_cav)
    } else {
        p.p_vap + p.p_cav
    }
}

/// The initial state: at rest at θ, pressures at the static equilibrium, spool at sat(u).
pub fn initial_state(p: &Params, theta: f64, inp: &Inputs) -> [f64; N] {
    let pe = equilibrium_pressure(p, theta, inp.f_ext);
    [
        p.x_of_theta(theta),
        0.0,
        pe,
        pe,
        valve::saturate(inp.u, p.u_sat),
    ]
}

/// The physical range of a state y = (x_p, v_p, P1, P2[, x_v]) (the plant's, or the split
/// cylinder's first four), an invariant of every state a run reaches:
/// - x_p leaves both chambers more than the 1 % of their dead volume that `volumes` floors them
///   at (the stroke [0, L] and the end stops' penetration);
/// - P1, P2 lie above the vapour bound less p_cav (`project` holds them at p_vap; a Model
///   Exchange solver crosses it a little before the event projects);
/// - the spool, if part of y, within its saturation (`valve::check_spool`).
pub fn check_state(p: &Params, y: &[f64]) -> Result<(), String> {
    use fmi_core::Num;
    let (Some(&x), Some(&p1), Some(&p2)) = (y.get(X), y.get(P1), y.get(P2)) else {
        return Err(format!("the state has {} components, not {N}", y.len()));
    };
    let (x_min, x_max) = (-0.99 * p.v01 / p.a1, p.stroke + 0.99 * p.v02 / p.a2);
    if !(x > x_min && x < x_max) {
        return Err(format!(
            "the piston position x_p = {} m lies outside ({}, {}) m, where both chambers keep fluid (the stroke [0, {}] m and the end stops)",
            Num(x),
            Num(x_min),
            Num(x_max),
            Num(p.stroke)
        ));
    }
    let p_min = p.p_vap - p.p_cav;
    for (name, pressure) in [("p1", p1), ("p2", p2)] {
        if pressure < p_min {
            return Err(format!(
                "the chamber pressure {name} = {} Pa lies below p_vap - p_cav = {} Pa (pressures stay above the vapour bound p_vap = {} Pa)",
                Num(pressure),
                Num(p_min),
                Num(p.p_vap)
            ));
        }
    }
    match y.get(XV) {
        Some(&x_v) => valve::check_spool(p, x_v),
        None => Ok(()),
    }
}

/// Absolute tolerance scales of the components (multiplied by rtol): 10 mm, 10 mm/s, 1 MPa, 1 V.
pub const SCALE: [f64; N] = [1e-2, 1e-2, 1e6, 1e6, 1.0];

/// Keeps the pressures at or above the vapour bound after every accepted step (see
/// `bulk_fraction`): the chamber pressure cannot fall below p_vap, the missing volume is vapour.
/// `y` starts with (x_p, v_p, P1, P2): the plant's state or the split cylinder's.
#[inline(always)]
pub fn project(p: &Params, y: &mut [f64]) {
    if y[P1] < p.p_vap {
        y[P1] = p.p_vap;
    }
    if y[P2] < p.p_vap {
        y[P2] = p.p_vap;
    }
}

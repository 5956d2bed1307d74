//! Model 1: the paper's identified second-order model (eq. 32) with the load of eq. 35 read in
//! volts, and F_ext entering through the force-per-volt gain F_gain (Section 5: 1 V ≈ 2500 N):
//!   J1·θ̈ = u − D1·θ̇ − h·θ − F_ext/F_gain                               (eq. 32, 35)
//! State y = [θ, θ̇]. u is not saturated here (eq. 32 is linear).

use crate::nonlinear::Inputs;
use crate::params::Params;

pub const N: usize = 2;
pub const THETA: usize = 0;
pub const OMEGA: usize = 1;

#[inline(always)]
pub fn rhs(p: &Params, inp: &Inputs, y: &[f64; N], dy: &mut [f64; N]) {
    let psi = p.h * y[THETA] + inp.f_ext / p.f_gain; // eq. 35 (+ F_ext) as a load in volts
    dy[THETA] = y[OMEGA];
    dy[OMEGA] = (inp.u - p.d1 * y[OMEGA] - psi) / p.j1; // eq. 32
}

/// Absolute tolerance scales (multiplied by rtol): 0.05 rad, 0.05 rad/s.
pub const SCALE: [f64; N] = [5e-2, 5e-2];

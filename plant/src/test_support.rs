//! What the plant's tests and examples share (feature `test-support`, never in the FMU):
//! building an initialized model, running it at communication points, and the independent
//! reference solution (classical fixed-step RK4 at a tiny step on the same right-hand side, with
//! the same vapour-bound projection). A model that fails its checks fails the test, so the
//! helpers unwrap.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::nonlinear::{self, Inputs};
use crate::params::Params;
use crate::{HydraulicServo, Values};
use fmi_core::{Model, NoLog};

pub const H_COMM: f64 = 0.002;

/// A model with the default values changed by `setup`, through initialization.
pub fn plant(setup: impl FnOnce(&mut Values)) -> HydraulicServo {
    let mut m = HydraulicServo::new();
    setup(m.values_mut());
    m.update_initial_values(0.0);
    m.check_parameters().unwrap();
    m.exit_initialization(0.0, &mut NoLog).unwrap();
    m
}

#[derive(Clone, Copy, Debug)]
pub struct Sample {
    pub t: f64,
    pub theta: f64,
    pub x: f64,
    pub v: f64,
    pub p1: f64,
    pub p2: f64,
}

fn sample(t: f64, m: &HydraulicServo) -> Sample {
    let v = m.values();
    Sample {
        t,
        theta: v.theta,
        x: v.x_p,
        v: v.v_p,
        p1: v.p1,
        p2: v.p2,
    }
}

/// Runs `m` over n communication steps; `input(t)` gives (u, F_ext) held over [t, t + h).
/// Returns the samples at t = 0, h, ..., n·h.
pub fn run(m: &mut HydraulicServo, input: impl Fn(f64) -> (f64, f64), n: usize) -> Vec<Sample> {
    let mut out = Vec::with_capacity(n + 1);
    out.push(sample(0.0, m));
    for k in 0..n {
        let t = k as f64 * H_COMM;
        let (u, f) = input(t);
        m.values_mut().u = u;
        m.values_mut().F_ext = f;
        m.do_step(t, H_COMM, &mut NoLog).unwrap();
        out.push(sample(t + H_COMM, m));
    }
    out
}

/// The reference: classical RK4 with `substeps` fixed steps per communication step, from the
/// model's initial state, same inputs (zero-order hold), same right-hand side.
pub fn reference(
    p: &Params,
    y0: [f64; nonlinear::N],
    input: impl Fn(f64) -> (f64, f64),
    n: usize,
    substeps: usize,
) -> Vec<Sample> {
    let mut y = y0;
    let mut out = Vec::with_capacity(n + 1);
    let s = |t: f64, y: &[f64; 5]| Sample {
        t,
        theta: p.theta_of_x(y[0]),
        x: y[0],
        v: y[1],
        p1: y[2],
        p2: y[3],
    };
    out.push(s(0.0, &y));
    let dt = H_COMM / substeps as f64;
    let f = |inp: &Inputs, y: &[f64; 5]| {
        let mut d = [0.0; 5];
        nonlinear::rhs(p, inp, y, &mut d);
        d
    };
    for k in 0..n {
        let t = k as f64 * H_COMM;
        let (u, f_ext) = input(t);
        let inp = Inputs { u, f_ext };
        if p.tau_v <= 0.0 {
            y[nonlinear::XV] = u.clamp(-p.u_sat, p.u_sat);
        }
        for _ in 0..substeps {
            let k1 = f(&inp, &y);
            let mut yt = [0.0; 5];
            for i in 0..5 {
                yt[i] = y[i] + 0.5 * dt * k1[i];
            }
            let k2 = f(&inp, &yt);
            for i in 0..5 {
                yt[i] = y[i] + 0.5 * dt * k2[i];
            }
            let k3 = f(&inp, &yt);
            for i in 0..5 {
                yt[i] = y[i] + dt * k3[i];
            }
            let k4 = f(&inp, &yt);
            for i in 0..5 {
                y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            nonlinear::project(p, &mut y);
        }
        out.push(s(t + H_COMM, &y));
    }
    out
}

/// An input signal: (u, F_ext) at time t.
pub type Input = fn(f64) -> (f64, f64);

/// The three accuracy scenarios (5 s each).
pub fn sine_2v_2hz(t: f64) -> (f64, f64) {
    (2.0 * (2.0 * std::f64::consts::PI * 2.0 * t).sin(), 0.0)
}
pub fn step_1v(_t: f64) -> (f64, f64) {
    (1.0, 0.0)
}
/// 1 V/s ramp: reaches the upper end stop near t = 4 s.
pub fn ramp_1v_per_s(t: f64) -> (f64, f64) {
    (t, 0.0)
}

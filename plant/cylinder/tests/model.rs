//! The split cylinder is the plant's cylinder: at rest at the plant's equilibrium, and fed
//! with the plant's valve flows at a fine coupling step it follows the plant's own 5-state
//! model (its source's `nonlinear::rhs` and integrator) to within the coupling error, which
//! shrinks with the step. A non-finite input is refused naming it.
#![allow(clippy::unwrap_used)]

use fmi_core::{ErrorKind, Model, NoLog};
use hydraulic_servo_cylinder::plant::integrator::{self, Stats, StepControl, Tolerance};
use hydraulic_servo_cylinder::plant::{nonlinear, valve};
use hydraulic_servo_cylinder::{Cylinder, plant};

fn cylinder() -> Cylinder {
    let mut m = Cylinder::new();
    m.check_parameters().unwrap();
    m.update_initial_values(0.0);
    m.exit_initialization(0.0, &mut NoLog).unwrap();
    m
}

fn command(t: f64) -> f64 {
    3.0 * (2.0 * std::f64::consts::PI * 1.5 * t).sin()
}

/// theta of the plant's own model (valve and cylinder integrated together) at every k·h.
fn one_model(h: f64, steps: usize) -> Vec<f64> {
    let c = cylinder();
    let p = *c.params();
    let mut y = nonlinear::initial_state(&p, 0.0, &nonlinear::Inputs { u: 0.0, f_ext: 0.0 });
    let (mut ctl, mut stats) = (StepControl::default(), Stats::default());
    let mut atol = nonlinear::SCALE;
    for a in &mut atol {
        *a *= p.rtol;
    }
    let tol = Tolerance {
        rtol: p.rtol,
        atol,
        h_max: p.h_max,
    };
    (0..steps)
        .map(|k| {
            let t = k as f64 * h;
            let inp = nonlinear::Inputs {
                u: command(t),
                f_ext: 0.0,
            };
            y[nonlinear::XV] = valve::saturate(inp.u, p.u_sat); // tau_v = 0: the spool follows u
            integrator::integrate(
                |y, dy| nonlinear::rhs(&p, &inp, y, dy),
                |y| nonlinear::project(&p, y),
                &mut y,
                t,
                t + h,
                &tol,
                &mut ctl,
                &mut stats,
            )
            .unwrap();
            p.theta_of_x(y[nonlinear::X])
        })
        .collect()
}

/// theta of the cylinder fed with the valve's flows, held over each step of h.
fn coupled(h: f64, steps: usize) -> Vec<f64> {
    let mut c = cylinder();
    let p = *c.params();
    (0..steps)
        .map(|k| {
            let t = k as f64 * h;
            let xv = valve::saturate(command(t), p.u_sat);
            let (q1, q2) = valve::flows(&p, xv, c.values().p1, c.values().p2);
            let v = c.values_mut();
            (v.Q1, v.Q2) = (q1, q2);
            c.do_step(t, h, &mut NoLog).unwrap();
            c.values().theta
        })
        .collect()
}

#[test]
fn starts_at_the_plant_s_equilibrium_and_stays_there_without_flow() {
    let mut c = cylinder();
    let (p1, theta) = (c.values().p1, c.values().theta);
    assert!(p1 > 1e5 && p1 == c.values().p2 && p1 == c.values().p_start);
    for k in 0..100 {
        c.do_step(k as f64 * 0.002, 0.002, &mut NoLog).unwrap();
    }
    assert!(
        (c.values().theta - theta).abs() < 1e-9,
        "{}",
        c.values().theta
    );
}

#[test]
fn fed_with_the_valve_s_flows_it_follows_the_plant_s_model_within_the_coupling_error() {
    let mut errors = Vec::new();
    for h in [0.002f64, 0.001, 0.0005] {
        let steps = (0.5 / h).round() as usize;
        let (one, two) = (one_model(h, steps), coupled(h, steps));
        let travel = one.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(travel > 0.05, "the link moves: {travel} rad");
        let max = one
            .iter()
            .zip(&two)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        errors.push(max);
    }
    println!("max |theta| difference at 2, 1, 0.5 ms: {errors:?} rad");
    // Within a few per cent of the travel at 2 ms, and smaller at every finer step.
    // A few µrad at 2 ms over a travel of tenths of a radian, first order in the step.
    assert!(errors[0] < 2e-5, "{errors:?}");
    assert!(
        errors[1] < 0.7 * errors[0] && errors[2] < 0.7 * errors[1],
        "{errors:?}"
    );
}

#[test]
fn a_non_finite_input_is_discarded_naming_it() {
    let mut c = cylinder();
    c.values_mut().Q2 = f64::NAN;
    let e = c.do_step(0.0, 0.002, &mut NoLog).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Discard);
    assert!(e.message.contains("Q2 = NaN"), "{}", e.message);
    let _ = plant::Values::default();
}

#[test]
fn at_the_declared_flow_limits_it_computes() {
    let q = hydraulic_servo_cylinder::variables::DESCRIPTION
        .variables
        .iter()
        .find(|v| v.name == "Q1")
        .and_then(|v| v.max)
        .unwrap();
    for (q1, q2) in [(q, -q), (-q, q), (q, q), (-q, -q)] {
        let mut c = cylinder();
        for k in 0..100 {
            let v = c.values_mut();
            (v.Q1, v.Q2) = (q1, q2);
            c.do_step(k as f64 * 0.002, 0.002, &mut NoLog).unwrap();
            assert!(c.state().iter().all(|y| y.is_finite()));
        }
    }
}

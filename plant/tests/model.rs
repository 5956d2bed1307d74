//! Parameter checks, initialization at rest, encoder quantization, the reduced model, FMU-state
//! symmetry.
#![allow(clippy::unwrap_used)]

use fmi_core::{Model, NoLog, StateReader, StateWriter};
use hydraulic_servo::test_support::*;
use hydraulic_servo::{HydraulicServo, Values, quantize};

fn check_error(setup: impl FnOnce(&mut Values), name: &str, value: &str) {
    let mut m = HydraulicServo::new();
    setup(m.values_mut());
    m.update_initial_values(0.0);
    let e = m.check_parameters().unwrap_err();
    assert_eq!(e.kind, fmi_core::ErrorKind::Error);
    let msg = e.message;
    assert!(
        msg.contains(&format!("parameter {name} = {value}")) && msg.contains("must be"),
        "{msg}"
    );
    println!("{msg}");
}

#[test]
fn defaults_pass_the_checks() {
    HydraulicServo::new().check_parameters().unwrap();
}

#[test]
fn bad_parameters_are_named_with_value_and_range() {
    check_error(|v| v.d_bore = 0.0, "d_bore", "0");
    check_error(|v| v.d_bore = -0.04, "d_bore", "-0.04");
    check_error(|v| v.d_rod = -0.01, "d_rod", "-0.01");
    check_error(|v| v.d_rod = 0.04, "d_rod", "0.04");
    check_error(|v| v.d_rod = 0.05, "d_rod", "0.05");
    check_error(|v| v.V01 = 0.0, "V01", "0");
    check_error(|v| v.V02 = -1e-5, "V02", "-1e-5");
    check_error(|v| v.beta_e = 0.0, "beta_e", "0");
    check_error(|v| v.beta_e = -1e9, "beta_e", "-1000000000");
    check_error(|v| v.R = 0.0, "R", "0");
    check_error(|v| v.m_piston = 0.0, "m_piston", "0");
    check_error(|v| v.J_link = -6.0, "J_link", "-6");
    check_error(|v| v.stroke = 0.0, "stroke", "0");
    check_error(|v| v.x_p0 = 0.25, "x_p0", "0.25");
    check_error(|v| v.x_p0 = -0.01, "x_p0", "-0.01");
    check_error(|v| v.theta_start = 1.0, "theta_start", "1");
    check_error(|v| v.Ps = -1.0, "Ps", "-1");
    check_error(|v| v.beta_e = f64::NAN, "beta_e", "NaN");
    check_error(|v| v.model = 3, "model", "3");
    check_error(
        |v| v.encoder_resolution = -1e-3,
        "encoder_resolution",
        "-0.001",
    );
}

#[test]
fn zero_input_gives_no_motion() {
    for theta in [-0.05, 0.0, 0.4, 0.8] {
        let mut m = plant(|v| v.theta_start = theta);
        assert!((m.values().theta - theta).abs() < 1e-15);
        let p0 = m.values().p1;
        assert_eq!(p0, m.values().p2);
        let s = run(&mut m, |_| (0.0, 0.0), 500);
        for x in &s {
            assert!((x.theta - theta).abs() < 1e-12, "{} vs {theta}", x.theta);
        }
        // the pressure holds the load: (A1 − A2)·P = m_load·g·r_load·cos θ / R
        let p = m.params();
        assert!(((p.a1 - p.a2) * p0 - p.f_grav0 * theta.cos()).abs() < 1e-9);
    }
}

#[test]
fn outputs_are_consistent_with_theta_start_in_initialization() {
    let mut m = HydraulicServo::new();
    m.values_mut().theta_start = 0.3;
    m.update_initial_values(0.0);
    let v = m.values();
    assert!((v.theta - 0.3).abs() < 1e-15);
    assert!((v.x_p - (0.02 + 0.2 * 0.3)).abs() < 1e-15);
    assert!(v.p1 > 0.0 && v.p1 == v.p2 && v.p_start == v.p1);
    assert!(v.A1 > v.A2 && v.A2 > 0.0 && v.omega_h > 0.0);
}

#[test]
fn encoder_quantization() {
    let r = 0.018f64.to_radians();
    assert_eq!(quantize(0.0, r), 0.0);
    assert_eq!(quantize(0.4 * r, r), 0.0);
    assert_eq!(quantize(0.6 * r, r), r);
    assert_eq!(quantize(-0.6 * r, r), -r);
    assert_eq!(quantize(0.123, 0.0), 0.123);
    let mut m = plant(|v| v.theta_start = 0.1);
    let s = run(&mut m, step_1v, 100);
    let v = m.values();
    assert!((v.theta_meas - v.theta).abs() <= 0.5 * r + 1e-15);
    assert!(((v.theta_meas / r).round() * r - v.theta_meas).abs() < 1e-15);
    assert!(s[100].theta > 0.1);
    let mut m = plant(|v| v.encoder_resolution = 0.0);
    run(&mut m, step_1v, 10);
    assert_eq!(m.values().theta_meas, m.values().theta);
}

/// Model 1 against the closed-form solution of J1·θ̈ + D1·θ̇ + h·θ = u − F/F_gain.
#[test]
fn reduced_model_matches_closed_form() {
    let mut m = plant(|v| {
        v.model = 1;
        v.theta_start = 0.1;
    });
    let (j, d, h, fg) = (3.47, 45.35, 1.0, 2500.0);
    let (u, f) = (2.0, 1000.0);
    let s = run(&mut m, |_| (u, f), 2500);
    let th_ss = (u - f / fg) / h;
    let disc = (d * d - 4.0 * j * h).sqrt();
    let (r1, r2) = ((-d + disc) / (2.0 * j), (-d - disc) / (2.0 * j));
    // θ = θss + c1 e^{r1 t} + c2 e^{r2 t}, θ(0) = 0.1, θ'(0) = 0
    let a = 0.1 - th_ss;
    let c1 = -a * r2 / (r1 - r2);
    let c2 = a - c1;
    let mut e = 0.0f64;
    for x in &s {
        let exact = th_ss + c1 * (r1 * x.t).exp() + c2 * (r2 * x.t).exp();
        e = e.max((x.theta - exact).abs());
    }
    println!("reduced model: max |dtheta| = {e:.3e} rad");
    assert!(e < 1e-7);
    let v = m.values();
    assert!((v.x_p - (0.02 + 0.2 * v.theta)).abs() < 1e-15);
}

#[test]
fn state_round_trip_is_exact() {
    let mut a = plant(|v| v.tau_v = 0.003);
    run(&mut a, sine_2v_2hz, 300);
    let mut w = StateWriter::new();
    a.write_state(&mut w);
    let mut b = HydraulicServo::new();
    *b.values_mut() = a.values().clone();
    let bytes = w.into_bytes();
    let mut r = StateReader::new(&bytes);
    b.read_state(&mut r).unwrap();
    assert_eq!(r.remaining(), 0);
    for k in 300..600 {
        let t = k as f64 * H_COMM;
        let (u, _) = sine_2v_2hz(t);
        for m in [&mut a, &mut b] {
            m.values_mut().u = u;
            m.do_step(t, H_COMM, &mut NoLog).unwrap();
        }
        assert_eq!(a.values(), b.values());
    }
}

#[test]
fn variable_communication_steps() {
    // a 10 ms step equals five 2 ms steps closely (inputs held)
    let mut a = plant(|_| {});
    let mut b = plant(|_| {});
    a.values_mut().u = 1.0;
    b.values_mut().u = 1.0;
    a.do_step(0.0, 0.01, &mut NoLog).unwrap();
    for k in 0..5 {
        b.do_step(k as f64 * 0.002, 0.002, &mut NoLog).unwrap();
    }
    assert!((a.values().theta - b.values().theta).abs() < 1e-8);
}

/// Every integrator counter stops at u32::MAX alike: a long run never wraps one back to 0.
#[test]
fn the_integrator_s_counters_saturate_alike() {
    use hydraulic_servo::integrator::{Stats, StepControl, Tolerance, integrate};
    let mut stats = Stats {
        accepted: u32::MAX - 1,
        rejected: u32::MAX,
        evaluations: u32::MAX - 3,
    };
    let tol = Tolerance {
        rtol: 1e-6,
        atol: [1e-9],
        h_max: 0.01,
    };
    let mut y = [1.0];
    let decay = |y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = -y[0];
    let mut ctl = StepControl::default();
    integrate(decay, |_| {}, &mut y, 0.0, 1.0, &tol, &mut ctl, &mut stats).unwrap();
    let all_at_max = Stats {
        accepted: u32::MAX,
        rejected: u32::MAX,
        evaluations: u32::MAX,
    };
    assert_eq!(stats, all_at_max);
}

//! Model-level tests of the controller (no FFI): parameter checks, sampling, state round trip
//! and a closed-loop sanity check against the reduced plant of the paper's simulation.

use super::*;
use fmi_core::NoLog;

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

/// A controller through initialization, with `set` applied to its values first.
fn ready(set: impl FnOnce(&mut Values)) -> Controller {
    let mut c = Controller::new();
    set(c.values_mut());
    c.update_initial_values(0.0);
    c.check_parameters().unwrap();
    c.exit_initialization(0.0, &mut NoLog).unwrap();
    c
}

#[test]
fn derived_parameters() {
    let c = ready(|_| {});
    let v = c.values();
    assert_eq!(v.k1, 30.0);
    assert_eq!(v.k2, 300.0);
    assert!((v.alpha3 - 1.8257).abs() < 1e-4);
    assert!((v.R_max - 0.11877).abs() < 5e-6);
    let c = ready(|v| v.lambda_d = 20.0);
    assert_eq!(c.values().k1, 60.0);
    assert_eq!(c.values().k2, 1200.0);
    assert!((c.values().R_max - 0.11877 / 2.0).abs() < 3e-6);
}

#[test]
fn parameter_checks_name_parameter_value_and_range() {
    type Setter = Box<dyn Fn(&mut Values)>;
    let cases: Vec<(&str, Setter)> = vec![
        ("lambda_d", Box::new(|v| v.lambda_d = 0.0)),
        ("lambda_d", Box::new(|v| v.lambda_d = 600.0)),
        ("r", Box::new(|v| v.r = 1.01)),
        ("r", Box::new(|v| v.r = 0.0)),
        ("delta", Box::new(|v| v.delta = 0.0)),
        ("eps_c", Box::new(|v| v.eps_c = -1.0)),
        ("eps_0", Box::new(|v| v.eps_0 = 0.0)),
        ("J1", Box::new(|v| v.J1 = 0.0)),
        ("D1", Box::new(|v| v.D1 = -0.1)),
        ("Ts", Box::new(|v| v.Ts = 0.0)),
        ("u_max", Box::new(|v| v.u_max = 0.0)),
        ("beta", Box::new(|v| v.beta = 0.0)),
        ("c", Box::new(|v| v.c = -2.0)),
        ("eta", Box::new(|v| v.eta = -1.0)),
        ("gamma", Box::new(|v| v.gamma = -1.0)),
        ("K1", Box::new(|v| v.K1 = -1.0)),
        ("eta2", Box::new(|v| v.eta2 = -1.0)),
        ("eta3", Box::new(|v| v.eta3 = -1.0)),
        ("controller", Box::new(|v| v.controller = 5)),
        ("reference", Box::new(|v| v.reference = 2)),
        ("switching", Box::new(|v| v.switching = 0)),
        ("r", Box::new(|v| v.r = f64::NAN)),
        ("D1_retract", Box::new(|v| v.D1_retract = -0.1)),
        ("D1_retract", Box::new(|v| v.D1_retract = f64::INFINITY)),
        ("asymmetry", Box::new(|v| v.asymmetry = 2)),
        ("asymmetry", Box::new(|v| v.asymmetry = -1)),
    ];
    for (name, set) in cases {
        let mut c = Controller::new();
        set(c.values_mut());
        let e = c.check_parameters().unwrap_err();
        assert_eq!(e.kind, fmi_core::ErrorKind::Error);
        assert!(
            e.message.starts_with(&format!("parameter {name} = ")),
            "{name}: {}",
            e.message
        );
        assert!(e.message.contains("must be"), "{}", e.message);
    }
    // the defaults pass
    Controller::new().check_parameters().unwrap();
    // D1 = 0 is allowed
    ready(|v| v.D1 = 0.0);
}

#[test]
fn non_finite_input_is_refused_and_outputs_kept() {
    let mut c = ready(|v| v.reference = 1);
    c.values_mut().theta = 0.001;
    c.do_step(0.0, 0.002, &mut NoLog).unwrap();
    let before = c.values().clone();
    let state = c.state;
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        c.values_mut().theta = bad;
        let e = c.do_step(0.002, 0.002, &mut NoLog).unwrap_err();
        assert_eq!(e.kind, fmi_core::ErrorKind::Discard);
        assert!(e.message.contains("theta"), "{}", e.message);
        assert_eq!(c.values().u, before.u);
        assert_eq!(c.state, state);
    }
}

#[test]
fn outputs_before_the_first_step_preview_sample_zero() {
    let mut c = Controller::new();
    c.values_mut().reference = 1;
    c.values_mut().theta = 0.01;
    c.update_initial_values(0.0);
    assert_eq!(c.values().theta_hat, 0.01);
    assert_eq!(c.values().theta_d, 0.0);
    assert!((c.values().omega_d - tsmcspo_control::reference::Figure6::new().v).abs() < 1e-15);
    c.exit_initialization(0.0, &mut NoLog).unwrap();
    let u0 = c.values().u;
    c.do_step(0.0, 0.002, &mut NoLog).unwrap();
    assert_eq!(c.values().u, u0);
    assert_eq!(c.state.core.sampler.next, 1);
}

#[test]
fn u_is_limited_and_the_observer_sees_the_limited_u() {
    let mut c = ready(|v| {
        v.u_max = 0.5;
        v.theta_ref = 1.0;
    });
    c.do_step(0.0, 0.002, &mut NoLog).unwrap();
    let v = c.values();
    assert_eq!(v.u, 0.5);
    assert!((v.u_bar - (0.5 - v.D1 * v.omega_hat) / (v.J1 * v.alpha3)).abs() < 1e-15);
}

/// Runs `controller` for 2 s on a fixed input history (θ swinging both ways) and returns the
/// outputs after every step.
fn outputs_history(controller: i32, set: impl FnOnce(&mut Values)) -> Vec<Values> {
    let mut c = ready(|v| {
        v.controller = controller;
        v.reference = 1;
        set(v);
    });
    (0..1000)
        .map(|k| {
            let t = k as f64 * 0.002;
            c.values_mut().theta = 0.05 * (3.0 * t).sin();
            c.values_mut().omega = 0.15 * (3.0 * t).cos();
            c.do_step(t, 0.002, &mut NoLog).unwrap();
            c.values().clone()
        })
        .collect()
}

fn bits(v: &Values) -> [u64; 5] {
    [v.u, v.u_bar, v.theta_hat, v.omega_hat, v.psi_hat].map(f64::to_bits)
}

#[test]
fn asymmetry_off_is_bit_identical_to_the_paper_law() {
    for controller in [SMC, SMCSPO, TSMC, TSMCSPO] {
        let paper = outputs_history(controller, |_| {});
        // off: D1_retract is ignored
        let off = outputs_history(controller, |v| v.D1_retract = 1.0);
        // on with D1_retract = D1: the same products, bit for bit
        let same = outputs_history(controller, |v| v.asymmetry = 1);
        for ((a, b), c) in paper.iter().zip(&off).zip(&same) {
            assert_eq!(bits(a), bits(b), "controller {controller}");
            assert_eq!(bits(a), bits(c), "controller {controller}");
        }
    }
}

#[test]
fn asymmetry_direction_uses_d1_retract_while_retracting_in_law_and_observer() {
    let paper = outputs_history(TSMCSPO, |_| {});
    let on = outputs_history(TSMCSPO, |v| {
        v.asymmetry = 1;
        v.D1_retract = 30.0;
    });
    let (mut ext, mut ret) = (0, 0);
    for (k, (a, b)) in paper.iter().zip(&on).enumerate() {
        // the observer's ū inverts the law's own velocity term (eq. 34b)
        let d = if b.omega_hat < 0.0 { 30.0 } else { b.D1 };
        let u_bar = (b.u - d * b.omega_hat) / (b.J1 * b.alpha3);
        assert!(
            (b.u_bar - u_bar).abs() <= 1e-12 * (1.0 + u_bar.abs()),
            "sample {k}"
        );
        // the first sample (x̂2 = 0) is the same on both runs
        if b.omega_hat < 0.0 {
            ret += 1;
        } else {
            ext += 1;
        }
        if k == 0 {
            assert_eq!(bits(a), bits(b));
        }
    }
    assert!(ext > 100 && ret > 100, "{ext} {ret}");
    assert!(
        paper.iter().zip(&on).any(|(a, b)| a.u != b.u),
        "D1_retract had no effect"
    );
}

// ------------------------------------------------------------------------------------------
// Sampling: bit-identical outputs at the sample instants for any communication step
// ------------------------------------------------------------------------------------------

/// The input history: piecewise constant, changing every 0.07 s (a communication point of all
/// the step sequences below: 0.07 = 100·0.0007 = 35·0.002 = 14·0.005 = 7·0.01).
const CHANGE: f64 = 0.07;

fn input_at(t: f64) -> (f64, f64) {
    let j = ((t + 1e-9) / CHANGE).floor();
    (
        0.2 * (0.37 * j).sin() + 0.01 * j.cos(),
        0.3 * (0.23 * j).cos(),
    )
}

/// Runs `steps` (each clipped at the next input change) and returns, for every step that ran
/// at least one sample, (index of its last sample, the outputs after it).
fn run_steps(controller: i32, mut next_h: impl FnMut() -> f64, t_end: f64) -> Vec<(u64, Values)> {
    let mut c = ready(|v| {
        v.controller = controller;
        v.reference = 1;
    });
    let mut out = Vec::new();
    let mut t = 0.0f64;
    while t < t_end - 1e-12 {
        let mut h = next_h();
        let next_change = (((t + 1e-9) / CHANGE).floor() + 1.0) * CHANGE;
        if t + h > next_change - 1e-12 {
            h = next_change - t;
        }
        if t + h > t_end {
            h = t_end - t;
        }
        let (theta, omega) = input_at(t);
        c.values_mut().theta = theta;
        c.values_mut().omega = omega;
        let before = c.state.core.sampler.next;
        c.do_step(t, h, &mut NoLog).unwrap();
        if c.state.core.sampler.next > before {
            out.push((c.state.core.sampler.next - 1, c.values().clone()));
        }
        t += h; // the master's running sum, rounding included
    }
    out
}

#[test]
fn outputs_at_sample_instants_do_not_depend_on_the_step_size() {
    let t_end = 3.0;
    for controller in [SMC, SMCSPO, TSMC, TSMCSPO] {
        let base = run_steps(controller, || 0.002, t_end);
        assert_eq!(base.len(), 1500);
        for (i, (k, _)) in base.iter().enumerate() {
            assert_eq!(*k, i as u64);
        }
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let random = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            1e-4 + (seed % 10_000) as f64 * 1.3e-6 // 0.1 ms … 13 ms
        };
        let runs: Vec<(&str, Vec<(u64, Values)>)> = vec![
            ("h = 0.0007", run_steps(controller, || 0.0007, t_end)),
            ("h = 0.005", run_steps(controller, || 0.005, t_end)),
            ("h = 0.01", run_steps(controller, || 0.01, t_end)),
            ("random h", run_steps(controller, random, t_end)),
        ];
        for (name, run) in runs {
            assert!(run.len() > 200, "{name}");
            for (k, values) in run.iter().filter(|(k, _)| *k < 1500) {
                let want = &base[*k as usize].1;
                for (a, b, what) in [
                    (values.u, want.u, "u"),
                    (values.theta_hat, want.theta_hat, "theta_hat"),
                    (values.omega_hat, want.omega_hat, "omega_hat"),
                    (values.psi_hat, want.psi_hat, "psi_hat"),
                    (values.s_hat, want.s_hat, "s_hat"),
                    (values.theta_d, want.theta_d, "theta_d"),
                    (values.alpha_d, want.alpha_d, "alpha_d"),
                ] {
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "controller {controller}, {name}: {what} at sample {k}: {a} vs {b}"
                    );
                }
            }
        }
    }
}

#[test]
fn state_round_trip() {
    let mut a = ready(|v| v.reference = 1);
    for n in 0..777 {
        let t = n as f64 * 0.0007;
        a.values_mut().theta = 0.001 * (n as f64).sin();
        a.do_step(t, 0.0007, &mut NoLog).unwrap();
    }
    let mut w = StateWriter::new();
    a.write_state(&mut w);
    let bytes = w.into_bytes();
    let mut b = Controller::new();
    *b.values_mut() = a.values().clone();
    let mut r = StateReader::new(&bytes);
    b.read_state(&mut r).unwrap();
    assert_eq!(r.remaining(), 0);
    assert_eq!(a.state, b.state);
    for n in 777..2000 {
        let t = n as f64 * 0.0007;
        for c in [&mut a, &mut b] {
            c.values_mut().theta = 0.001 * (n as f64).sin();
            c.do_step(t, 0.0007, &mut NoLog).unwrap();
        }
        assert_eq!(a.values(), b.values());
    }
    // truncated buffers are refused
    let mut b = Controller::new();
    assert!(
        b.read_state(&mut StateReader::new(&bytes[..bytes.len() - 1]))
            .is_err()
    );
}

// ------------------------------------------------------------------------------------------
// Closed loop against the reduced plant J1·θ̈ = u − D1·θ̇ − h·θ (h = 1), Section 4
// ------------------------------------------------------------------------------------------

struct Run {
    max_err: f64,
    /// |mean of e| over 35 s ≤ t < 40 s: the steady-state offset
    steady_err: f64,
    /// max |e − mean| over 35 s ≤ t < 40 s: the chattering left by sampled switching
    ripple: f64,
    max_u: f64,
    undershoot: f64,
}

/// The paper's simulation: the reduced plant with Ψ of eq. 35 as a load h·θ in volts, the
/// built-in Figure 6 reference, Ts = h = 2 ms, 40 s. The plant is integrated with RK4 and 20
/// substeps per step under the held u (error far below 1e-9 rad).
/// `a.max(b)`, but NaN wins: f64::max drops a NaN, which would hide a diverged run.
fn max_keeping_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

fn closed_loop(controller: i32, set: impl FnOnce(&mut Values)) -> Run {
    let mut c = ready(|v| {
        v.controller = controller;
        v.reference = 1;
        set(v);
    });
    let (j1, d1, hl) = (3.47, 45.35, 1.0);
    let f = |x: [f64; 2], u: f64| [x[1], (u - d1 * x[1] - hl * x[0]) / j1];
    let mut x = [0.0f64, 0.0];
    let ts = 0.002;
    let n_sub = 20;
    let mut run = Run {
        max_err: 0.0,
        steady_err: 0.0,
        ripple: 0.0,
        max_u: 0.0,
        undershoot: 0.0,
    };
    let mut tail = Vec::new();
    for n in 0..20_000u64 {
        let t = n as f64 * ts;
        c.values_mut().theta = x[0];
        c.values_mut().omega = x[1];
        c.do_step(t, ts, &mut NoLog).unwrap();
        let v = c.values();
        let e = deg(v.e);
        if (1.0..25.0).contains(&t) {
            run.max_err = max_keeping_nan(run.max_err, e.abs());
        }
        if t >= 25.0 {
            run.undershoot = max_keeping_nan(run.undershoot, e.abs());
        }
        if t >= 35.0 {
            tail.push(e);
        }
        if t >= 0.1 {
            run.max_u = max_keeping_nan(run.max_u, v.u.abs());
        }
        let u = v.u;
        let dt = ts / n_sub as f64;
        for _ in 0..n_sub {
            let k1 = f(x, u);
            let k2 = f([x[0] + 0.5 * dt * k1[0], x[1] + 0.5 * dt * k1[1]], u);
            let k3 = f([x[0] + 0.5 * dt * k2[0], x[1] + 0.5 * dt * k2[1]], u);
            let k4 = f([x[0] + dt * k3[0], x[1] + dt * k3[1]], u);
            for i in 0..2 {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    run.steady_err = mean.abs();
    run.ripple = tail.iter().fold(0.0f64, |m, e| m.max((e - mean).abs()));
    run
}

fn report(name: &str, r: &Run, paper_max: f64) {
    println!(
        "{name}: max error (1 s ≤ t < 25 s) {:.5}° (paper {paper_max}°), error after 25 s {:.5}°, \
         steady-state error (mean, t ≥ 35 s) {:.2e}°, ripple ±{:.2e}°, max |u| (t ≥ 0.1 s) {:.2} V",
        r.max_err, r.undershoot, r.steady_err, r.ripple, r.max_u
    );
}

#[test]
fn closed_loop_tsmcspo() {
    let r = closed_loop(TSMCSPO, |_| {});
    report("TSMCSPO", &r, 0.0042);
    assert!(r.steady_err < 1e-4, "steady-state error {}°", r.steady_err);
    assert!(
        r.max_err < 2.0 * 0.0042 && r.max_err > 0.0042 / 2.0,
        "max error {}°",
        r.max_err
    );
    assert!(r.max_u < 1000.0);
    // sign(ŝ) sampled at 2 ms leaves a period-4 limit cycle of ±4.4e-4° around zero
    assert!(r.ripple < 1e-3, "ripple {}°", r.ripple);
}

#[test]
fn closed_loop_smc() {
    let r = closed_loop(SMC, |_| {});
    report("SMC", &r, 0.134);
    assert!(r.max_err < 2.0 * 0.134 && r.max_err > 0.134 / 2.0);
    // eq.: steady state s = −h·θ/(J1·K1/εc), e = s/c: 15°/347 = 0.0432° (Table 2)
    assert!((r.steady_err - 0.0432).abs() < 1e-3, "{}", r.steady_err);
}

#[test]
fn closed_loop_smcspo() {
    let r = closed_loop(SMCSPO, |_| {});
    report("SMCSPO", &r, 0.0372);
    assert!(r.max_err < 2.0 * 0.0372 && r.max_err > 0.0372 / 2.0);
    assert!(r.steady_err < 1e-4, "{}", r.steady_err);
}

#[test]
fn closed_loop_tsmc() {
    let r = closed_loop(TSMC, |_| {});
    report("TSMC", &r, 0.133);
    // Full state feedback with the exact ω of the model: tracking at least as close as the
    // paper's 0.133° (which had a measured velocity), converging, the limit never binding.
    assert!(r.max_err < 0.133, "max error {}°", r.max_err);
    assert!(
        r.steady_err.abs() < 1e-4,
        "steady-state error {}°",
        r.steady_err
    );
    assert!(r.ripple < 1e-3, "ripple {}°", r.ripple);
    assert!(r.max_u < 1000.0, "max |u| {} V", r.max_u);
}

#[test]
fn closed_loop_tsmcspo_sat() {
    let r = closed_loop(TSMCSPO, |v| {
        v.switching = 2;
        v.eps_c = 0.2;
    });
    report("TSMCSPO sat(ŝ/0.2)", &r, 0.0042);
    assert!(
        r.max_err < 2.0 * 0.0042 && r.max_err > 0.0042 / 2.0,
        "max error {}°",
        r.max_err
    );
    assert!(
        r.steady_err.abs() < 1e-4,
        "steady-state error {}°",
        r.steady_err
    );
    // The boundary layer removes the ±4.4e-4° limit cycle that sign(ŝ) leaves at 2 ms.
    assert!(r.ripple < 1e-4, "ripple {}°", r.ripple);
    assert!(r.max_u < 1000.0, "max |u| {} V", r.max_u);
}

#[test]
fn dead_band_compensation_is_off_by_default_and_offsets_u_outside_the_band() {
    let step = |set: &dyn Fn(&mut Values)| {
        let mut c = ready(|v| {
            v.theta_ref = 0.01;
            set(v);
        });
        c.do_step(0.0, 0.002, &mut NoLog).unwrap();
        c.values().clone()
    };
    let off = step(&|_| {});
    let zero = step(&|v| v.u_db = 0.0);
    assert_eq!(off.u.to_bits(), zero.u.to_bits(), "u_db = 0 is the law's u");
    let on = step(&|v| v.u_db = 1.5);
    assert!(
        off.u.abs() > 0.05,
        "the test needs u outside the band: {}",
        off.u
    );
    assert_eq!(on.u, off.u + 1.5 * off.u.signum());
    // The observer sees what the valve passes: the law's u, not the offset one.
    assert_eq!(on.u_bar.to_bits(), off.u_bar.to_bits());
}

#[test]
fn dead_band_compensation_is_continuous_through_zero() {
    use laws::deadband_inverse as inv;
    assert_eq!(inv(0.0, 1.5, 0.05), 0.0);
    assert_eq!(inv(0.025, 1.5, 0.05), 0.025 * 1.55 / 0.05);
    assert!((inv(0.05 - 1e-12, 1.5, 0.05) - inv(0.05, 1.5, 0.05)).abs() < 1e-9);
    assert_eq!(inv(-2.0, 1.5, 0.05), -3.5);
    assert_eq!(inv(-2.0, 0.0, 0.05), -2.0);
}

/// Collects the warnings a model logs.
struct Warnings(Vec<String>);

impl fmi_core::Log for Warnings {
    fn events_enabled(&self) -> bool {
        false
    }
    fn event(&mut self, _message: &str) {}
    fn warning(&mut self, message: &str) {
        self.0.push(message.to_string());
    }
}

#[test]
fn a_warning_once_u_sat_at_u_max_for_more_than_a_second_of_samples() {
    let mut c = ready(|v| {
        v.u_max = 0.5;
        v.theta_ref = 1.0;
    });
    let mut log = Warnings(Vec::new());
    // 500 samples of 2 ms are one second: no warning yet.
    for k in 0..500 {
        c.do_step(k as f64 * 0.002, 0.002, &mut log).unwrap();
    }
    assert!(log.0.is_empty(), "{:?}", log.0);
    for k in 500..1500 {
        c.do_step(k as f64 * 0.002, 0.002, &mut log).unwrap();
    }
    assert_eq!(c.values().u, 0.5);
    assert_eq!(log.0.len(), 1, "once per saturated stretch: {:?}", log.0);
    assert!(
        log.0[0].contains("u_max") && log.0[0].contains("J1"),
        "{}",
        log.0[0]
    );
}

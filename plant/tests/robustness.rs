//! Robustness: ±10 V bang-bang at 50 Hz, end stops at full speed, F_ext steps of ±50 kN, βe from
//! 2e8 to 2e9 Pa. No non-finite value, no failed step, pressures never below the vapour bound.
#![allow(clippy::unwrap_used, clippy::panic)]

use fmi_core::{Model, NoLog};
use hydraulic_servo::HydraulicServo;
use hydraulic_servo::test_support::*;

const BETAS: [f64; 4] = [2e8, 5e8, 1e9, 2e9];

struct Summary {
    p_min: f64,
    p_max: f64,
    x_min: f64,
    x_max: f64,
    evals_per_step: f64,
    rejected: u32,
}

/// Runs n steps, checking every output after every step.
fn run_checked(m: &mut HydraulicServo, input: impl Fn(f64) -> (f64, f64), n: usize) -> Summary {
    let p_vap = m.params().p_vap;
    let mut s = Summary {
        p_min: f64::INFINITY,
        p_max: f64::NEG_INFINITY,
        x_min: f64::INFINITY,
        x_max: f64::NEG_INFINITY,
        evals_per_step: 0.0,
        rejected: 0,
    };
    for k in 0..n {
        let t = k as f64 * H_COMM;
        let (u, f) = input(t);
        m.values_mut().u = u;
        m.values_mut().F_ext = f;
        if let Err(e) = m.do_step(t, H_COMM, &mut NoLog) {
            panic!("step at t = {t} failed: {}", e.message);
        }
        let v = m.values();
        for (name, x) in [
            ("theta", v.theta),
            ("omega", v.omega),
            ("theta_meas", v.theta_meas),
            ("x_p", v.x_p),
            ("v_p", v.v_p),
            ("p1", v.p1),
            ("p2", v.p2),
            ("F_hyd", v.F_hyd),
            ("F_stop", v.F_stop),
        ] {
            assert!(x.is_finite(), "{name} = {x} at t = {t}");
        }
        assert!(
            v.p1 >= p_vap && v.p2 >= p_vap,
            "p1 {} p2 {} at t = {t}",
            v.p1,
            v.p2
        );
        s.p_min = s.p_min.min(v.p1.min(v.p2));
        s.p_max = s.p_max.max(v.p1.max(v.p2));
        s.x_min = s.x_min.min(v.x_p);
        s.x_max = s.x_max.max(v.x_p);
    }
    let st = m.stats();
    s.evals_per_step = st.evaluations as f64 / n as f64;
    s.rejected = st.rejected;
    s
}

fn print(name: &str, beta: f64, s: &Summary) {
    println!(
        "{name}, beta_e {beta:e}: p in [{:.4e}, {:.4e}] Pa, x_p in [{:.5}, {:.5}] m, {:.1} evaluations per 2 ms, {} rejected",
        s.p_min, s.p_max, s.x_min, s.x_max, s.evals_per_step, s.rejected
    );
}

#[test]
fn bang_bang_10v_50hz() {
    for beta in BETAS {
        // start at mid stroke so the piston oscillates freely
        let mut m = plant(|v| {
            v.beta_e = beta;
            v.theta_start = 0.4;
        });
        let s = run_checked(
            &mut m,
            |t| {
                let half = ((t / 0.01) + 1e-9).floor() as i64;
                (if half % 2 == 0 { 10.0 } else { -10.0 }, 0.0)
            },
            2500,
        );
        print("bang-bang 50 Hz", beta, &s);
    }
}

#[test]
fn end_stops_at_full_speed() {
    for beta in BETAS {
        for tau_v in [0.0, 0.005] {
            let mut m = plant(|v| {
                v.beta_e = beta;
                v.tau_v = tau_v;
            });
            // ±10 V, 2.5 s period: full-speed runs into both stops, then held against them
            let s = run_checked(
                &mut m,
                |t| {
                    (
                        if (t / 1.25) as i64 % 2 == 0 {
                            10.0
                        } else {
                            -10.0
                        },
                        0.0,
                    )
                },
                2500,
            );
            print(&format!("end stops, tau_v {tau_v}"), beta, &s);
            let l = m.params().stroke;
            assert!(s.x_max > l && s.x_min < 0.0, "both stops reached");
            assert!(s.x_max < l + 1e-3 && s.x_min > -1e-3, "stops hold");
        }
    }
}

/// F_ext = ±50 kN steps with the valve closed: the load back-drives the piston until the
/// compressed chamber carries it, at about F/A of that chamber.
#[test]
fn force_steps_50kn() {
    for beta in BETAS {
        for u in [0.0, 1.0, -1.0] {
            let mut m = plant(|v| {
                v.beta_e = beta;
                v.theta_start = 0.4;
            });
            let f_of_t = |t: f64| {
                if t < 0.5 {
                    0.0
                } else if t < 2.0 {
                    50e3
                } else if t < 3.5 {
                    -50e3
                } else {
                    0.0
                }
            };
            let mut min_p = f64::INFINITY;
            let mut max_p = f64::NEG_INFINITY;
            for (seg, (t_end, f)) in [(0.5, 0.0), (2.0, 50e3), (3.5, -50e3), (5.0, 0.0)]
                .into_iter()
                .enumerate()
            {
                let k0 = [0, 250, 1000, 1750][seg];
                let k1 = (t_end / H_COMM + 0.5) as usize;
                for k in k0..k1 {
                    let t = k as f64 * H_COMM;
                    m.values_mut().u = u;
                    m.values_mut().F_ext = f_of_t(t);
                    m.do_step(t, H_COMM, &mut NoLog).unwrap();
                    let v = m.values();
                    assert!(v.p1.is_finite() && v.p2.is_finite() && v.x_p.is_finite());
                    assert!(v.p1 >= m.params().p_vap && v.p2 >= m.params().p_vap);
                    min_p = min_p.min(v.p1.min(v.p2));
                    max_p = max_p.max(v.p1.max(v.p2));
                }
                let v = m.values();
                let p = m.params();
                let in_contact = v.x_p <= 0.0 || v.x_p >= p.stroke;
                // at the end of each segment the motion has settled (or the piston sits on a
                // stop): the hydraulic force carries load + gravity
                let f_grav = p.f_grav0 * v.theta.cos();
                let load = f + f_grav + p.b * v.v_p;
                if !in_contact {
                    assert!(
                        (v.F_hyd - load).abs() < 0.02 * load.abs().max(1e3),
                        "u {u}, F {f}: F_hyd {} vs load {load}",
                        v.F_hyd
                    );
                }
                if f == 50e3 && !in_contact {
                    // pushed in: chamber 1 carries it, P1 ≥ F/A1 (P2 ≥ its floor adds to it)
                    let pa = f / p.a1;
                    println!(
                        "u {u} beta {beta:e} +50 kN: p1 = {:.3e} Pa, F/A1 = {pa:.3e} Pa, p2 = {:.3e}, v_p = {:.3e}",
                        v.p1, v.p2, v.v_p
                    );
                    assert!(v.p1 > 0.95 * pa);
                }
                if f == -50e3 && !in_contact {
                    let pa = -f / p.a2;
                    println!(
                        "u {u} beta {beta:e} -50 kN: p2 = {:.3e} Pa, F/A2 = {pa:.3e} Pa, p1 = {:.3e}, v_p = {:.3e}",
                        v.p2, v.p1, v.v_p
                    );
                    assert!(v.p2 > 0.95 * pa);
                }
            }
            println!("  pressures in [{min_p:.3e}, {max_p:.3e}] Pa");
        }
    }
}

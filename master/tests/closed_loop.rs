//! The closed loop through the native master (`closed-loop`, master/), which couples
//! the packed FMUs through the FMI 2.0 C API: the paper's result targets, determinism, and the
//! controller's step-size invariance through the C ABI.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use closed_loop::ident::{Excitation, SplitMix, identify};
use closed_loop::metrics::{DEG, metrics, metrics_window};
use closed_loop::scenarios::{section4, section5, section5_asymmetric, start_value};
use closed_loop::{Fmu, Trace, Value, run_loop};
use std::sync::OnceLock;

/// The packed FMUs (packed once per test binary by `common::fmu_path`), loaded by the master.
fn fmus() -> &'static (Fmu, Fmu) {
    static FMUS: OnceLock<(Fmu, Fmu)> = OnceLock::new();
    FMUS.get_or_init(|| {
        (
            Fmu::load(&devtools::paths::packed_fmu("tsmcspo")).unwrap(),
            Fmu::load(&devtools::paths::packed_fmu("hydraulic_servo")).unwrap(),
        )
    })
}

fn run4(law: &str) -> Trace {
    let (c, p) = fmus();
    run_loop(c, p, &section4(law).unwrap()).unwrap()
}

fn within_factor(x: f64, target: f64, factor: f64) -> bool {
    x <= target * factor && x >= target / factor
}

#[test]
fn section4_reproduces_table2_targets() {
    let m: Vec<_> = ["SMC", "SMCSPO", "TSMC", "TSMCSPO"]
        .iter()
        .map(|law| {
            let t = run4(law);
            (*law, metrics(&t.t(), &t.error()))
        })
        .collect();
    let get = |law: &str| m.iter().find(|(l, _)| *l == law).unwrap().1;
    let (smc, smcspo, tsmcspo) = (get("SMC"), get("SMCSPO"), get("TSMCSPO"));
    let report = format!("{m:#?}");
    assert!(tsmcspo.steady_state < 1e-4, "{report}");
    assert!(smcspo.steady_state < 1e-4, "{report}");
    assert!(
        tsmcspo.max_error * 4.0 <= smcspo.max_error,
        "TSMCSPO max error not 4x below SMCSPO's: {report}"
    );
    assert!(
        (smc.steady_state / 0.0432 - 1.0).abs() <= 0.10,
        "SMC steady state: {report}"
    );
    assert!(within_factor(smc.max_error, 0.134, 2.0), "{report}");
    assert!(within_factor(smcspo.max_error, 0.0372, 2.0), "{report}");
    assert!(within_factor(tsmcspo.max_error, 0.0042, 2.0), "{report}");
}

#[test]
fn nonlinear_plant_targets() {
    let (c, p) = fmus();
    let id = identify(
        p,
        &[("model".to_string(), Value::Int(2))],
        &Excitation::default(),
    )
    .unwrap();
    let theta_start = start_value(p, "theta_start").unwrap();
    let mut max = Vec::new();
    for lambda_d in [10.0, 20.0] {
        for law in ["TSMCSPO", "SMCSPO"] {
            let cfg = section5(law, lambda_d, id.j1, id.d1, theta_start).unwrap();
            let t = run_loop(c, p, &cfg).unwrap();
            let u_max = t.column("u").iter().fold(0.0_f64, |m, u| m.max(u.abs()));
            assert!(u_max < 10.0, "{law} at {lambda_d}: |u| reached {u_max}");
            let whole = metrics_window(&t.t(), &t.error(), 0.0, 25.0);
            if law == "TSMCSPO" && lambda_d == 10.0 {
                assert!(
                    whole.max_error <= 0.1,
                    "TSMCSPO λd = 10: max error {} deg for t < 25 s",
                    whole.max_error
                );
                assert!(
                    whole.steady_state <= 0.018,
                    "TSMCSPO λd = 10: steady-state error {} deg",
                    whole.steady_state
                );
            }
            max.push((law, lambda_d, metrics(&t.t(), &t.error()).max_error));
        }
    }
    for lambda_d in [10.0, 20.0] {
        let of = |law: &str| {
            max.iter()
                .find(|(l, ld, _)| *l == law && *ld == lambda_d)
                .unwrap()
                .2
        };
        assert!(
            of("TSMCSPO") < of("SMCSPO"),
            "TSMCSPO does not beat SMCSPO at λd = {lambda_d}: {max:?}"
        );
    }
}

/// Beyond the paper: direction-dependent damping (`asymmetry` = direction) with identify's
/// steady-velocity split lowers the nonlinear plant's TSMCSPO max error at λd = 10. Measured:
/// 0.0504° → 0.0189° (−62 %); asserted with headroom: at least 40 % lower. At λd = 20
/// (0.0315° → 0.0132°, −58 %) at least 25 % lower. It keeps the other targets.
#[test]
fn asymmetry_option_lowers_the_nonlinear_plant_error() {
    let (c, p) = fmus();
    let id = identify(
        p,
        &[("model".to_string(), Value::Int(2))],
        &Excitation::default(),
    )
    .unwrap();
    let st = id.steady.unwrap();
    assert!(
        st.d1_retract > 1.05 * st.d1_extend,
        "the single-rod cylinder retracts with the larger D1: {}",
        id.report()
    );
    let theta_start = start_value(p, "theta_start").unwrap();
    for (lambda_d, at_most) in [(10.0, 0.6), (20.0, 0.75)] {
        let paper = run_loop(
            c,
            p,
            &section5("TSMCSPO", lambda_d, id.j1, id.d1, theta_start).unwrap(),
        )
        .unwrap();
        let cfg = section5_asymmetric(
            "TSMCSPO",
            lambda_d,
            id.j1,
            st.d1_extend,
            st.d1_retract,
            theta_start,
        )
        .unwrap();
        let asym = run_loop(c, p, &cfg).unwrap();
        let before = metrics(&paper.t(), &paper.error());
        let after = metrics(&asym.t(), &asym.error());
        assert!(
            after.max_error <= at_most * before.max_error,
            "λd = {lambda_d}: asymmetry gives {} deg vs {} deg without",
            after.max_error,
            before.max_error
        );
        let u_max = asym.column("u").iter().fold(0.0_f64, |m, u| m.max(u.abs()));
        assert!(u_max < 10.0, "|u| reached {u_max}");
        assert!(after.steady_state <= 0.018, "{after:?}");
    }
}

#[test]
fn the_loop_is_deterministic_across_runs_and_threads() {
    let (c, p) = fmus();
    let cfg = section4("TSMCSPO").unwrap();
    let first = run_loop(c, p, &cfg).unwrap();
    let second = run_loop(c, p, &cfg).unwrap();
    assert!(first.rows == second.rows, "two runs differ");
    let nonlinear = section5("TSMCSPO", 10.0, 2e-3, 8.0, 0.0).unwrap();
    let nl_serial = run_loop(c, p, &nonlinear).unwrap();
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|i| {
                let cfg = if i % 2 == 0 {
                    cfg.clone()
                } else {
                    nonlinear.clone()
                };
                s.spawn(move || run_loop(c, p, &cfg).unwrap())
            })
            .collect();
        for (i, h) in handles.into_iter().enumerate() {
            let t = h.join().unwrap();
            let want = if i % 2 == 0 { &first } else { &nl_serial };
            // Bit for bit: compare the f64 bit patterns (NaN-safe).
            let same = t.rows.len() == want.rows.len()
                && t.rows.iter().zip(&want.rows).all(|(a, b)| {
                    a.iter()
                        .zip(b.iter())
                        .all(|(x, y)| x.to_bits() == y.to_bits())
                });
            assert!(same, "thread {i} differs from the serial run");
        }
    });
}

/// The controller alone through the C ABI with a fixed input history: at every sample instant
/// that a master can observe, the outputs are bit for bit those of h = Ts.
#[test]
fn controller_outputs_do_not_depend_on_the_communication_step() {
    let (c, _) = fmus();
    // Time in ticks of 0.1 ms; Ts = 20 ticks.
    const TICK: f64 = 1e-4;
    const TS: u64 = 20;
    const SAMPLES: u64 = 1000;
    let horizon = SAMPLES * TS;
    let g = |j: u64| {
        let x = j as f64;
        [
            0.2 * (0.0123 * x).sin() + 1e-3 * (1.7 * x).sin(),
            0.5 * (0.0123 * x).cos(),
        ]
    };
    let outputs = ["u", "theta_d", "theta_hat", "omega_hat", "psi_hat", "s_hat"];
    let vr_out: Vec<u32> = outputs.iter().map(|n| c.vr(n).unwrap()).collect();
    let vr_in = [c.vr("theta").unwrap(), c.vr("omega").unwrap()];

    // Runs the controller over the given steps (in ticks) with inputs `input(step index, start
    // tick)`; returns, per step, the outputs after it.
    let run = |steps: &[u64], input: &dyn Fn(usize, u64) -> [f64; 2]| -> Vec<Vec<f64>> {
        let mut s = c.instantiate("invariance").unwrap();
        s.set("controller", Value::Int(4)).unwrap();
        s.set("reference", Value::Int(1)).unwrap();
        s.setup_experiment(0.0, horizon as f64 * TICK).unwrap();
        s.enter_initialization_mode().unwrap();
        s.set_reals(&vr_in, &input(0, 0)).unwrap();
        s.exit_initialization_mode().unwrap();
        let mut t = 0u64;
        let mut out = Vec::new();
        for (i, &h) in steps.iter().enumerate() {
            s.set_reals(&vr_in, &input(i, t)).unwrap();
            s.do_step(t as f64 * TICK, h as f64 * TICK).unwrap();
            let mut y = vec![0.0; vr_out.len()];
            s.get_reals(&vr_out, &mut y).unwrap();
            out.push(y);
            t += h;
        }
        out
    };

    let mut rng = SplitMix(42);
    let random: Vec<u64> = {
        let mut v = Vec::new();
        let mut t = 0;
        while t < horizon {
            let h = (1 + rng.next_u64() % 150).min(horizon - t);
            v.push(h);
            t += h;
        }
        v
    };
    let uniform = |h: u64| -> Vec<u64> {
        let mut v = Vec::new();
        let mut t = 0;
        while t < horizon {
            v.push(h.min(horizon - t));
            t += h;
        }
        v
    };
    for (label, steps) in [
        ("h = 0.0007", uniform(7)),
        ("h = 0.002", uniform(20)),
        ("h = 0.005", uniform(50)),
        ("h = 0.01", uniform(100)),
        ("random steps", random),
    ] {
        // Step i covers ticks [T_i, T_i + h_i); its samples are the multiples of TS in there.
        let mut starts = Vec::new();
        let mut t = 0;
        for &h in &steps {
            starts.push(t);
            t += h;
        }
        let first_sample = |t: u64| t.div_ceil(TS);
        // The input in force at each sample j: the one set at the start of its step.
        let mut in_force = vec![[0.0; 2]; SAMPLES as usize];
        let mut observed = Vec::new(); // (step index, last sample in it)
        for (i, (&t0, &h)) in starts.iter().zip(&steps).enumerate() {
            let (a, b) = (first_sample(t0), first_sample(t0 + h));
            for j in a..b.min(SAMPLES) {
                in_force[j as usize] = g(a);
            }
            if b > a {
                observed.push((i, b - 1));
            }
        }
        let variant = run(&steps, &|_, t0| g(first_sample(t0)));
        let reference = run(&uniform(TS), &|i, _| in_force[i]);
        assert!(!observed.is_empty());
        for (i, j) in observed {
            let (a, b) = (&variant[i], &reference[j as usize]);
            let same = a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
            assert!(
                same,
                "{label}: outputs after step {i} (sample {j}, t = {} s) differ from h = Ts: {a:?} vs {b:?}",
                j as f64 * TS as f64 * TICK
            );
        }
    }
}

#[test]
fn identify_recovers_the_reduced_plant() {
    let (_, p) = fmus();
    let id = identify(
        p,
        &[("model".to_string(), Value::Int(1))],
        &Excitation::default(),
    )
    .unwrap();
    assert!((id.d1 / 45.35 - 1.0).abs() < 1e-3, "{}", id.report());
    assert!((id.j1 / 3.47 - 1.0).abs() < 1e-3, "{}", id.report());
    let _ = DEG;
}

//! Accuracy of the nonlinear model at 2 ms communication points against an independent reference:
//! classical fixed-step RK4 at 2 µs (1000 substeps per communication step) on the same right-hand
//! side. The reference converged: halving its step changes θ by < 1e-12 rad (see README).
#![allow(clippy::unwrap_used)]

use hydraulic_servo::test_support::*;

/// Largest |Δθ| before the first end-stop contact of either solution, and overall.
fn compare(input: Input) -> (f64, f64) {
    let n = 2500; // 5 s
    let mut m = plant(|_| {});
    let r = reference(m.params(), *m.state(), input, n, 1000);
    let s = run(&mut m, input, n);
    let l = m.params().stroke;
    let mut contact = false;
    let (mut e_free, mut e_all) = (0.0f64, 0.0f64);
    for (a, b) in s.iter().zip(&r) {
        assert!(a.theta.is_finite());
        let e = (a.theta - b.theta).abs();
        e_all = e_all.max(e);
        contact |= a.x <= 0.0 || a.x >= l || b.x <= 0.0 || b.x >= l;
        if !contact {
            e_free = e_free.max(e);
        }
    }
    let st = m.stats();
    println!(
        "max |dtheta| before contact {e_free:.3e} rad, overall {e_all:.3e} rad; {:.2} steps and {:.1} evaluations per 2 ms, {} rejected",
        st.accepted as f64 / n as f64,
        st.evaluations as f64 / n as f64,
        st.rejected
    );
    (e_free, e_all)
}

#[test]
fn sine_2v_2hz_matches_reference() {
    let (free, all) = compare(sine_2v_2hz);
    assert!(free <= 1e-6 && all <= 1e-6, "{free} {all}");
}

#[test]
fn step_1v_matches_reference() {
    let (free, all) = compare(step_1v);
    assert!(free <= 1e-6 && all <= 1e-6, "{free} {all}");
}

#[test]
fn ramp_into_end_stop_matches_reference() {
    let (free, all) = compare(ramp_1v_per_s);
    assert!(free <= 1e-6, "{free}");
    // in contact the piston sits on the stop; still close
    assert!(all <= 1e-5, "{all}");
    // and it really reached the stop
    let mut m = plant(|_| {});
    let s = run(&mut m, ramp_1v_per_s, 2500);
    assert!(s[2500].x >= m.params().stroke);
}

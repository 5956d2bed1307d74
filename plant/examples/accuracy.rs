//! Measures accuracy (against the RK4 reference) and cost of the nonlinear model for a range of
//! tolerances: `cargo run --release -p hydraulic_servo --example accuracy [substeps]`.
#![allow(clippy::unwrap_used)]

use hydraulic_servo::test_support::*;

fn main() {
    min_pressures();
    let substeps: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(2000);
    let h_max: f64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1e-3);
    let n = 2500;
    let cases: [(&str, Input); 3] = [
        ("sine 2 V 2 Hz", sine_2v_2hz),
        ("step 1 V", step_1v),
        ("ramp 1 V/s", ramp_1v_per_s),
    ];
    for (name, input) in cases {
        let m = plant(|_| {});
        let t0 = std::time::Instant::now();
        let r = reference(m.params(), *m.state(), input, n, substeps);
        let tref = t0.elapsed();
        println!("{name}: reference {substeps} RK4 steps per 2 ms in {tref:?}");
        for rtol in [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10] {
            let mut m = plant(|v| {
                v.rtol = rtol;
                v.h_max = h_max;
            });
            let t0 = std::time::Instant::now();
            let s = run(&mut m, input, n);
            let el = t0.elapsed();
            let mut e_free = 0.0f64;
            let mut e_all = 0.0f64;
            let mut contact = false;
            let l = m.params().stroke;
            for (a, b) in s.iter().zip(&r) {
                let e = (a.theta - b.theta).abs();
                e_all = e_all.max(e);
                if a.x <= 0.0 || a.x >= l || b.x <= 0.0 || b.x >= l {
                    contact = true;
                }
                if !contact {
                    e_free = e_free.max(e);
                }
            }
            let st = m.stats();
            println!(
                "  rtol {rtol:e}: max |dtheta| before contact {e_free:.2e}, overall {e_all:.2e}; steps/2ms {:.2}, rejected {}, evals/2ms {:.1}, {:.0} ns per 2 ms step; x_end {:.5}",
                st.accepted as f64 / n as f64,
                st.rejected,
                st.evaluations as f64 / n as f64,
                el.as_nanos() as f64 / n as f64,
                s[n].x
            );
        }
    }
}

/// Lowest chamber pressure in each scenario (does it reach the cavitation band?).
#[allow(dead_code)]
pub fn min_pressures() {
    let cases: [(&str, Input); 3] = [
        ("sine 2 V 2 Hz", sine_2v_2hz),
        ("step 1 V", step_1v),
        ("ramp 1 V/s", ramp_1v_per_s),
    ];
    for (name, input) in cases {
        let mut m = plant(|_| {});
        let s = run(&mut m, input, 2500);
        let p = s
            .iter()
            .map(|x| x.p1.min(x.p2))
            .fold(f64::INFINITY, f64::min);
        println!("{name}: lowest chamber pressure {p:.4e} Pa");
    }
}

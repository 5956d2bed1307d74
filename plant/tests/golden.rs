//! Golden files: the model driven by plant/golden/step_1v_input.csv (a 1 V step, 2 s, 10 ms
//! communication steps) must reproduce plant/golden/step_1v_output.csv: θ and x_p within 1e-9
//! (absolute, rad and m), p1 and p2 within 1e-9 relative.
//!
//! Regenerate (after an intended change of the model, review the diff):
//!   UPDATE_GOLDEN=1 cargo test -p hydraulic_servo --test golden
#![allow(clippy::unwrap_used)]

use fmi_core::{Model, NoLog};
use hydraulic_servo::HydraulicServo;
use std::fmt::Write as _;
use std::path::PathBuf;

const H: f64 = 0.01;
const N: usize = 200;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("golden")
}

fn parse(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|x| x.trim().parse().unwrap()).collect())
        .collect()
}

fn simulate(inputs: &[Vec<f64>]) -> Vec<[f64; 5]> {
    let mut m = HydraulicServo::new();
    m.update_initial_values(0.0);
    m.check_parameters().unwrap();
    m.exit_initialization(0.0, &mut NoLog).unwrap();
    let out = |t: f64, m: &HydraulicServo| {
        let v = m.values();
        [t, v.theta, v.x_p, v.p1, v.p2]
    };
    let mut rows = vec![out(0.0, &m)];
    for row in inputs.iter().take(N) {
        let t = row[0];
        m.values_mut().u = row[1];
        m.values_mut().F_ext = row[2];
        m.do_step(t, H, &mut NoLog).unwrap();
        rows.push(out(t + H, &m));
    }
    rows
}

#[test]
fn step_1v_matches_golden() {
    let input_path = dir().join("step_1v_input.csv");
    let output_path = dir().join("step_1v_output.csv");
    let input_csv = {
        let mut s = String::from("time,u,F_ext\n");
        for k in 0..N {
            let _ = writeln!(s, "{:.3},1.0,0.0", k as f64 * H);
        }
        s
    };
    // The input file is the input this test writes.
    assert_eq!(
        devtools::golden::check_exact(&input_path, &input_csv),
        Ok(())
    );
    let inputs = parse(&input_csv);
    let golden = parse(
        &devtools::golden::read(&output_path, || {
            let mut s = String::from("time,theta,x_p,p1,p2\n");
            for r in simulate(&inputs) {
                let _ = writeln!(
                    s,
                    "{:.3},{:.17e},{:.17e},{:.17e},{:.17e}",
                    r[0], r[1], r[2], r[3], r[4]
                );
            }
            s
        })
        .unwrap(),
    );
    let hint = devtools::golden::hint(&output_path);
    assert_eq!(inputs.len(), N);
    let got = simulate(&inputs);
    assert_eq!(got.len(), golden.len());
    for (g, r) in got.iter().zip(&golden) {
        assert!((g[0] - r[0]).abs() < 1e-9);
        for i in 1..3 {
            assert!(
                (g[i] - r[i]).abs() <= 1e-9,
                "t {} col {i}: {} vs {}; {hint}",
                g[0],
                g[i],
                r[i]
            );
        }
        for i in 3..5 {
            assert!(
                (g[i] - r[i]).abs() <= 1e-9 * r[i].abs().max(1.0),
                "t {} col {i}: {} vs {}; {hint}",
                g[0],
                g[i],
                r[i]
            );
        }
    }
}

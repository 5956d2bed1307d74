//! The controller FMU against its golden files: `golden/input.csv` (a measured angle and
//! velocity history, 2 s at 2 ms) drives the packed FMU with the built-in Figure 6 reference for
//! each of the four laws; `golden/output.csv` holds the expected outputs. Regenerate after an
//! intended change with `UPDATE_GOLDEN=1 cargo test --test golden` and review the diff.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;
use std::fmt::Write as _;
use std::path::PathBuf;

const H: f64 = 0.002;
const STEPS: usize = 1000;
/// The laws from the variable table's `Controller` enumeration, in table order.
const LAWS: [(&str, i32); 4] = {
    use tsmcspo::enums::Controller;
    let all = Controller::ALL;
    [
        (all[0].name(), all[0].value()),
        (all[1].name(), all[1].value()),
        (all[2].name(), all[2].value()),
        (all[3].name(), all[3].value()),
    ]
};
const OUTPUTS: [&str; 4] = ["u", "theta_hat", "psi_hat", "s_hat"];

fn golden(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("golden")
        .join(name)
}

/// A measured angle that lags the Figure 6 ramp a little and carries a small ripple.
fn input(k: usize) -> (f64, f64) {
    let t = k as f64 * H;
    let v = 2.286f64.to_radians();
    let theta = 0.98 * v * t + 1e-4 * (7.0 * t).sin();
    let omega = 0.98 * v + 7e-4 * (7.0 * t).cos();
    (theta, omega)
}

fn run(law: i32) -> Vec<[f64; 4]> {
    let import = fmi_test_support::fmi2::import(&devtools::paths::packed_fmu("tsmcspo"));
    let md = import.model_description();
    let vr = |n: &str| {
        md.model_variables
            .variables
            .iter()
            .find(|v| v.name == n)
            .unwrap()
            .value_reference
    };
    let mut inst = import.instantiate_cs("golden", false, false).unwrap();
    inst.set_integer(&[vr("controller"), vr("reference")], &[law, 1])
        .unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    let outputs: Vec<u32> = OUTPUTS.iter().map(|n| vr(n)).collect();
    (0..STEPS)
        .map(|k| {
            let (theta, omega) = input(k);
            inst.set_real(&[vr("theta"), vr("omega")], &[theta, omega])
                .unwrap();
            inst.do_step(k as f64 * H, H, true).unwrap();
            let mut y = [0.0; 4];
            inst.get_real(&outputs, &mut y).unwrap();
            y
        })
        .collect()
}

fn parse(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.trim().parse().unwrap()).collect())
        .collect()
}

fn input_csv() -> String {
    let mut csv = String::from("time,theta,omega\n");
    for k in 0..STEPS {
        let (theta, omega) = input(k);
        writeln!(csv, "{:e},{theta:e},{omega:e}", k as f64 * H).unwrap();
    }
    csv
}

fn output_csv(runs: &[Vec<[f64; 4]>]) -> String {
    let mut csv = String::from("time");
    for (name, _) in LAWS {
        for o in OUTPUTS {
            write!(csv, ",{o}_{name}").unwrap();
        }
    }
    csv.push('\n');
    for k in 0..STEPS {
        write!(csv, "{:e}", k as f64 * H).unwrap();
        for run in runs {
            for y in run[k] {
                write!(csv, ",{y:e}").unwrap();
            }
        }
        csv.push('\n');
    }
    csv
}

#[test]
fn controller_reproduces_its_golden_outputs() {
    let runs: Vec<Vec<[f64; 4]>> = LAWS.iter().map(|(_, law)| run(*law)).collect();
    // The input file is the input this test applies.
    assert_eq!(
        devtools::golden::check_exact(&golden("input.csv"), &input_csv()),
        Ok(())
    );
    let output_path = golden("output.csv");
    let expected = parse(&devtools::golden::read(&output_path, || output_csv(&runs)).unwrap());
    assert_eq!(expected.len(), STEPS);
    let mut worst = 0.0f64;
    for k in 0..STEPS {
        for (l, run) in runs.iter().enumerate() {
            for (o, y) in run[k].iter().enumerate() {
                let want = expected[k][1 + 4 * l + o];
                let tolerance = 1e-12 * want.abs().max(1.0);
                worst = worst.max((y - want).abs());
                assert!(
                    (y - want).abs() <= tolerance,
                    "t = {}: {}_{} = {y}, golden {want}; {}",
                    k as f64 * H,
                    OUTPUTS[o],
                    LAWS[l].0,
                    devtools::golden::hint(&output_path)
                );
            }
        }
    }
    println!("worst deviation from golden/output.csv: {worst:e}");
}

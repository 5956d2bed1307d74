//! The plant split at the valve/cylinder seam, as `cargo xtask fmu` ships it
//! (`target/fmu/hydraulic_servo_split.ssp`: the valve and the cylinder FMU wired as an SSP
//! system), against the one-FMU plant `hydraulic_servo` in this master: the co-simulation
//! coupling error is first order in the coupling step, in the open loop, in what `identify`
//! recommends and in the Figure 6 loop.
//!
//! The FMUs and the archive are the packed ones (`cargo xtask fmu`; `cargo xtask test` packs
//! first).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use closed_loop::Value;
use closed_loop::plant::{Wiring, load_plant};
use closed_loop::system::Ports;
use std::path::{Path, PathBuf};

mod common;
use common::{closed_loop, number_after};

fn packed(name: &str) -> PathBuf {
    let path = closed_loop::fmu_dir().join(name);
    assert!(path.exists(), "{} (run `cargo xtask fmu`)", path.display());
    path
}

fn split_system() -> PathBuf {
    packed("hydraulic_servo_split.ssp")
}

fn one_fmu() -> PathBuf {
    packed("hydraulic_servo.fmu")
}

/// 3 V at 1.5 Hz, then a reversal from +6 V to −6 V: the valve fully open through the
/// pressures (the command of fmu-test/test_split_plant.py).
fn command(t: f64) -> f64 {
    if t < 1.0 {
        3.0 * (2.0 * std::f64::consts::PI * 1.5 * t).sin()
    } else if t < 1.5 {
        6.0
    } else {
        -6.0
    }
}

/// The master drives `u` and reads `theta`, the components stepped `substeps` times a step.
fn command_to_theta(substeps: usize) -> Wiring {
    Wiring {
        ports: Ports {
            drive: vec!["u".into()],
            read: vec!["theta".into()],
            insert: Vec::new(),
        },
        amplifier: None,
        substeps,
    }
}

/// θ after every step of `h` over 2 s of [`command`], with the plant's defaults.
fn open_loop(plant: &Path, h: f64, substeps: usize) -> Vec<f64> {
    let (model, _) = load_plant(plant, &command_to_theta(substeps)).unwrap();
    let mut p = model.new_instance("open_loop").unwrap();
    let (u, theta) = (p.input("u").unwrap(), p.output("theta").unwrap());
    let steps = (2.0 / h).round() as usize;
    p.initialize(0.0, steps as f64 * h).unwrap();
    let mut y = [0.0];
    let out = (0..steps)
        .map(|k| {
            let t = k as f64 * h;
            p.set_inputs(&[u], &[command(t)]).unwrap();
            p.do_step(t, h).unwrap();
            p.get_outputs(&[theta], &mut y).unwrap();
            y[0]
        })
        .collect();
    p.terminate().unwrap();
    out
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

/// Halving the coupling step halves the error: `errors` for h, h/2, h/4 fall by a factor in
/// [0.35, 0.65] each (first order, neither stuck nor vanishing).
fn assert_first_order(errors: &[f64], what: &str) {
    for pair in errors.windows(2) {
        let ratio = pair[1] / pair[0];
        assert!(
            (0.35..=0.65).contains(&ratio),
            "{what}: {errors:?} (ratio {ratio})"
        );
    }
}

/// The open loop at 2, 1 and 0.5 ms: the master steps the valve first (its flows are held,
/// no output depends on an input directly) and the cylinder on its flows, Gauss-Seidel as
/// fmu-test/test_split_plant.py couples them in fmpy, so the numbers are that test's
/// (4.48e-4, 2.31e-4, 1.15e-4 rad). A coupling step of h/N by `--substeps N` under a step of h
/// is the same coupling as a step of h/N.
#[test]
fn the_open_loop_coupling_error_is_first_order_in_the_step() {
    let (one, split) = (one_fmu(), split_system());
    let mut errors = Vec::new();
    for h in [0.002, 0.001, 0.0005] {
        let alone = open_loop(&one, h, 1);
        let travel = alone.iter().cloned().fold(f64::MIN, f64::max)
            - alone.iter().cloned().fold(f64::MAX, f64::min);
        assert!(travel > 0.3, "the link travels only {travel} rad");
        errors.push(max_difference(&open_loop(&split, h, 1), &alone));
    }
    println!("split plant, open loop, max |theta difference| at 2, 1, 0.5 ms: {errors:?} rad");
    assert!(errors[0] < 1e-3, "{errors:?}");
    assert_first_order(&errors, "open loop");
    // Four substeps of 0.5 ms under 2 ms steps, the command held as the master holds it: the
    // 2 ms run's error, compared at its own communication points.
    let alone = open_loop(&one, 0.002, 1);
    let substepped = max_difference(&open_loop(&split, 0.002, 4), &alone);
    assert!(
        substepped < 0.65 * 0.65 * errors[0],
        "substeps 4: {substepped} rad, 2 ms: {} rad",
        errors[0]
    );
}

/// `identify` (the recommended J1, D1) and `loop` with the one-FMU plant's recommendation (the
/// max error 1-25 s in degrees, read from loop.csv to all its digits) on `plant` with
/// `--substeps N`.
fn identify_and_loop(plant: &Path, substeps: usize, controller: &Path, out: &Path) -> [f64; 3] {
    let (plant, n) = (plant.to_str().unwrap(), substeps.to_string());
    let id = closed_loop(&[
        "identify",
        "--plant",
        plant,
        "--substeps",
        &n,
        "--out",
        out.to_str().unwrap(),
    ]);
    let run = out.join("loop");
    closed_loop(&[
        "loop",
        "--plant",
        plant,
        "--substeps",
        &n,
        "--controller-params",
        controller.to_str().unwrap(),
        "--no-plots",
        "--out",
        run.to_str().unwrap(),
    ]);
    [
        number_after(&id, "  J1         ="),
        number_after(&id, "  D1         ="),
        max_error_deg(&run.join("loop.csv")),
    ]
}

/// max |e| over 1-25 s of a loop.csv (columns t, ..., e), in degrees.
fn max_error_deg(csv: &Path) -> f64 {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let (t, e) = (column("t"), column("e"));
    lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap())
                .collect::<Vec<f64>>()
        })
        .filter(|row| (1.0..=25.0).contains(&row[t]))
        .fold(0.0_f64, |m, row| m.max(row[e].abs()))
        .to_degrees()
}

/// The commands a user runs, on the shipped system without a mapping (its connectors carry
/// the plant's names), the components stepped at 2, 1 and 0.5 ms under the controller's 2 ms
/// (`--substeps 1, 2, 4`): identify's J1 is the one-FMU plant's within 1 % at 2 ms, the
/// difference first order in the coupling step, D1 within 0.02 %; the Figure 6 loop with the
/// same controller tracks with the one-FMU plant's max error to 0.1 %.
#[test]
fn identify_and_the_figure_6_loop_on_the_split_system_match_the_one_fmu_plant() {
    let dir = closed_loop::target_dir().join("split-plant");
    let _ = std::fs::remove_dir_all(&dir);
    let one = dir.join("one");
    let id = closed_loop(&[
        "identify",
        "--plant",
        one_fmu().to_str().unwrap(),
        "--out",
        one.to_str().unwrap(),
    ]);
    let controller = one.join("controller.ssv");
    let reference = identify_and_loop(&one_fmu(), 1, &controller, &one);
    assert_eq!(reference[0], number_after(&id, "  J1         ="));
    let text = closed_loop(&["identify", "--plant", split_system().to_str().unwrap()]);
    for said in [
        "2 component(s), stepped Gauss-Seidel in the order valve, cylinder",
        "valve steps before the component(s) its input(s) p1, p2 come from",
        "so this is no algebraic loop",
    ] {
        assert!(text.contains(said), "`{said}` not in:\n{text}");
    }
    let mut j1_errors = Vec::new();
    for n in [1, 2, 4] {
        let [j1, d1, max_error] =
            identify_and_loop(&split_system(), n, &controller, &dir.join(format!("n{n}")));
        let [j1_one, d1_one, max_one] = reference;
        println!(
            "split plant, coupling step {} ms: J1 {j1:e} (one FMU {j1_one:e}), D1 {d1} ({d1_one}), max error 1-25 s {max_error:.7} deg ({max_one:.7})",
            2.0 / n as f64
        );
        j1_errors.push(j1 / j1_one - 1.0);
        assert!(
            (d1 / d1_one - 1.0).abs() < 2e-4,
            "D1 {d1}, one FMU {d1_one}"
        );
        assert!(
            (max_error / max_one - 1.0).abs() < 1e-3,
            "max error {max_error} deg, one FMU {max_one} deg"
        );
    }
    assert!(j1_errors[0] > 0.0 && j1_errors[0] < 0.01, "{j1_errors:?}");
    assert_first_order(&j1_errors, "identified J1");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A parameter inside the system is named by its path (`cylinder.beta_e`), as a study varies
/// it, and reaches the component.
#[test]
fn the_split_system_takes_a_parameter_by_its_component_path() {
    let (model, _) = load_plant(&split_system(), &command_to_theta(1)).unwrap();
    let vars = model.variables();
    for name in ["valve.tau_v", "cylinder.beta_e", "cylinder.m_load"] {
        assert!(vars.contains_key(name), "{name}");
    }
    let theta_after = |beta: f64| {
        let mut p = model.new_instance("param").unwrap();
        p.set("cylinder.beta_e", Value::Real(beta)).unwrap();
        let (u, theta) = (p.input("u").unwrap(), p.output("theta").unwrap());
        p.initialize(0.0, 0.2).unwrap();
        let mut y = [0.0];
        for k in 0..100 {
            p.set_inputs(&[u], &[2.0]).unwrap();
            p.do_step(k as f64 * 0.002, 0.002).unwrap();
        }
        p.get_outputs(&[theta], &mut y).unwrap();
        y[0]
    };
    assert_ne!(theta_after(2e8).to_bits(), theta_after(1e9).to_bits());
}

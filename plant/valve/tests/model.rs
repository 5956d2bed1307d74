//! The split valve is the plant's valve: its flows are `valve::flows` of the plant's source for
//! the spool and pressures given, its spool lag is exact for a held command, and a non-finite
//! input is refused naming it.
#![allow(clippy::unwrap_used)]

use fmi_core::{ErrorKind, Model, NoLog};
use hydraulic_servo_valve::{ServoValve, plant};

fn valve(setup: impl FnOnce(&mut hydraulic_servo_valve::Values)) -> ServoValve {
    let mut m = ServoValve::new();
    setup(m.values_mut());
    m.check_parameters().unwrap();
    m.update_initial_values(0.0);
    m.exit_initialization(0.0, &mut NoLog).unwrap();
    m
}

#[test]
fn flows_are_the_plant_valve_s_and_follow_the_pressures_of_the_step() {
    let mut m = valve(|_| {});
    let p = *m.params();
    for (u, p1, p2) in [
        (4.0, 6e6, 9e6),
        (-2.5, 1.2e7, 3e6),
        (15.0, 2e5, 1.9e7),
        (0.0, 5e6, 5e6),
    ] {
        let v = m.values_mut();
        (v.u, v.p1, v.p2) = (u, p1, p2);
        m.do_step(0.0, 0.002, &mut NoLog).unwrap();
        let xv = plant::valve::saturate(u, p.u_sat);
        let (q1, q2) = plant::valve::flows(&p, xv, p1, p2);
        assert_eq!((m.values().Q1, m.values().Q2, m.values().x_v), (q1, q2, xv));
    }
    // Rated: 10 l/min per edge at 35 bar and 10 V (the plant's defaults).
    let v = m.values_mut();
    (v.u, v.p1, v.p2) = (10.0, 20e6 - 35e5, 35e5);
    m.do_step(0.002, 0.002, &mut NoLog).unwrap();
    // (The regularisation over dp_reg = 1 bar takes 0.02 % at 35 bar.)
    assert!(
        (m.values().Q1 * 60000.0 - 10.0).abs() < 5e-3,
        "{}",
        m.values().Q1
    );
    assert!(
        (m.values().Q2 * 60000.0 + 10.0).abs() < 5e-3,
        "{}",
        m.values().Q2
    );
}

#[test]
fn spool_lag_is_exact_for_a_held_command() {
    let mut m = valve(|v| v.tau_v = 0.004);
    m.values_mut().u = 5.0;
    m.do_step(0.0, 0.004, &mut NoLog).unwrap();
    let expected = 5.0 * (1.0 - (-1.0f64).exp());
    assert!(
        (m.values().x_v - expected).abs() < 1e-12,
        "{}",
        m.values().x_v
    );
    // Two half steps give the same spool as one step (up to rounding).
    let mut half = valve(|v| v.tau_v = 0.004);
    half.values_mut().u = 5.0;
    half.do_step(0.0, 0.002, &mut NoLog).unwrap();
    half.do_step(0.002, 0.002, &mut NoLog).unwrap();
    assert!((half.values().x_v - m.values().x_v).abs() < 1e-14);
}

#[test]
fn a_non_finite_input_is_discarded_naming_it() {
    for (name, value) in [("u", f64::NAN), ("p1", f64::INFINITY), ("p2", f64::NAN)] {
        let mut m = valve(|_| {});
        let v = m.values_mut();
        match name {
            "u" => v.u = value,
            "p1" => v.p1 = value,
            _ => v.p2 = value,
        }
        let e = m.do_step(0.0, 0.002, &mut NoLog).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Discard);
        assert!(
            e.message.contains(&format!("{name} = {value}")),
            "{}",
            e.message
        );
    }
}

#[test]
fn the_plant_s_parameter_checks_name_the_parameter() {
    let mut m = ServoValve::new();
    m.values_mut().Pt = 30e6;
    let e = m.check_parameters().unwrap_err();
    assert!(
        e.message.contains("Ps") && e.message.contains("Pt = 30000000"),
        "{}",
        e.message
    );
}

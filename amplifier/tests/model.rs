//! The card's behaviour without FFI: the command path (gain, dead-band jump, saturation, split
//! onto the coils), the ramp bit for bit across step sizes, the dither's charge across step
//! sizes, and the refusals naming variable and value.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use fmi_core::{ErrorKind, Model, NoLog};
use valve_amplifier::ValveAmplifier;

/// A card with `setup` applied, initialized at t = 0.
fn card(setup: impl FnOnce(&mut valve_amplifier::Values)) -> ValveAmplifier {
    let mut m = ValveAmplifier::new();
    setup(m.values_mut());
    m.check_parameters().unwrap();
    m.update_initial_values(0.0);
    m.exit_initialization(0.0, &mut NoLog).unwrap();
    m
}

/// (i_a, i_b) after one step of 2 ms at t with command u.
fn step(m: &mut ValveAmplifier, t: f64, u: f64) -> (f64, f64) {
    m.values_mut().u = u;
    m.do_step(t, 0.002, &mut NoLog).unwrap();
    (m.values().i_a, m.values().i_b)
}

#[test]
fn default_card_is_linear_80_ma_per_volt_split_by_sign_and_saturated_at_800_ma() {
    let mut m = card(|_| {});
    assert_eq!(step(&mut m, 0.0, 2.5), (0.08 * 2.5, 0.0));
    assert_eq!(step(&mut m, 0.002, -2.5), (0.0, 0.08 * 2.5));
    assert_eq!(step(&mut m, 0.004, 0.0), (0.0, 0.0));
    assert_eq!(step(&mut m, 0.006, 10.0), (0.8, 0.0));
    assert_eq!(step(&mut m, 0.008, 25.0), (0.8, 0.0));
    assert_eq!(step(&mut m, 0.010, -1e6), (0.0, 0.8));
    assert_eq!(m.values().i_signed, -0.8);
    assert_eq!(m.values().u_ramped, -1e6);
}

#[test]
fn outputs_follow_the_command_of_the_same_step() {
    // No delay through the card: DoStep(t, h) answers the u set at t.
    let mut m = card(|_| {});
    for (k, u) in [0.3, -4.0, 7.5, 0.0].into_iter().enumerate() {
        let (a, b) = step(&mut m, k as f64 * 0.002, u);
        assert_eq!(a - b, 0.08 * u, "u = {u}");
    }
}

#[test]
fn dead_band_jump_adds_the_offset_beyond_the_threshold() {
    let mut m = card(|v| {
        v.u_threshold = 0.1;
        v.i_jump = 0.05;
    });
    assert_eq!(step(&mut m, 0.0, 0.1), (0.0, 0.0));
    assert_eq!(step(&mut m, 0.002, -0.1), (0.0, 0.0));
    let just = 0.1 + 1e-9;
    assert_eq!(step(&mut m, 0.004, just), (0.05 + 0.08 * just, 0.0));
    assert_eq!(step(&mut m, 0.006, -0.2), (0.0, 0.05 + 0.08 * 0.2));
    // The jump counts into the saturation: 0.05 + 0.08·9.4 = 0.802 > 0.8.
    assert_eq!(step(&mut m, 0.008, 9.4), (0.8, 0.0));
}

/// u_ramped at every communication point of a run at step h with the commands `plan` (time,
/// command), times computed as k·h. The steps are binary fractions of a second, so a time
/// reached by both runs is the same number in both (with 2 ms and 1 ms, k·h may differ in the
/// last bit at a common instant, and the ramp with it).
fn ramp_run(h: f64, stop: f64, plan: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut m = card(|v| v.slew_rate = 10.0);
    let n = (stop / h).round() as usize;
    let mut out = Vec::new();
    for k in 0..n {
        let t = k as f64 * h;
        let u = plan
            .iter()
            .rev()
            .find(|(t0, _)| *t0 <= t)
            .map_or(0.0, |p| p.1);
        m.values_mut().u = u;
        m.do_step(t, h, &mut NoLog).unwrap();
        out.push((t + h, m.values().u_ramped));
    }
    out
}

#[test]
fn ramp_limits_the_slew_rate_and_is_bit_identical_across_step_sizes() {
    // 0 -> 5 V at 0 (a ramp of 0.5 s at 10 V/s), reversed to -2 V at 0.3125 s (mid-ramp, at
    // 3.125 V); steps of 1/512, 1/1024 and 1/2048 s.
    let h = 1.0 / 512.0;
    let plan = [(0.0, 5.0), (0.3125, -2.0)];
    let coarse = ramp_run(h, 1.0, &plan);
    let (t, u) = coarse[63]; // t = 0.125
    assert_eq!((t, u), (0.125, 1.25));
    let top = coarse.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    assert_eq!(top, 3.125, "the reversal");
    assert_eq!(coarse.last().unwrap().1, -2.0);
    let steps: Vec<f64> = coarse.windows(2).map(|w| (w[1].1 - w[0].1).abs()).collect();
    assert!(steps.iter().all(|&d| d <= 10.0 * h * (1.0 + 1e-12)));
    assert!(steps.contains(&(10.0 * h)));
    for (h, factor) in [(h / 2.0, 2), (h / 4.0, 4)] {
        let fine = ramp_run(h, 1.0, &plan);
        for (k, &(t, u)) in coarse.iter().enumerate() {
            let (tf, uf) = fine[(k + 1) * factor - 1];
            assert_eq!(t.to_bits(), tf.to_bits());
            assert_eq!(u.to_bits(), uf.to_bits(), "h = {h}, t = {t}: {u} vs {uf}");
        }
    }
}

/// The charge of i_signed over [0, T] at step h (dither alone), and T, the last point.
fn dither_charge(h: f64, stop: f64) -> (f64, f64) {
    let mut m = card(|v| {
        v.dither_amplitude = 0.05;
        v.dither_frequency = 130.0;
    });
    let n = (stop / h).round() as usize;
    let q = (0..n)
        .map(|k| {
            m.do_step(k as f64 * h, h, &mut NoLog).unwrap();
            m.values().i_signed * h
        })
        .sum();
    (q, (n as f64 - 1.0) * h + h)
}

#[test]
fn dither_carries_the_continuous_charge_at_every_step_size() {
    let (a, w) = (0.05, 2.0 * std::f64::consts::PI * 130.0);
    for h in [0.002, 0.001, 0.0005, 0.0001234] {
        let (q, end) = dither_charge(h, 0.104);
        let exact = a * (1.0 - (w * end).cos()) / w;
        assert!(exact > 1e-4, "{exact}"); // 13.5 periods: near the largest charge 2A/ω
        assert!((q - exact).abs() < 1e-12, "h = {h}: {q} vs {exact}");
    }
}

#[test]
fn dither_is_the_step_mean_it_fades_at_a_whole_period_and_splits_onto_both_coils() {
    let mut m = card(|v| {
        v.dither_amplitude = 0.05;
        v.dither_frequency = 100.0;
    });
    // The mean over the step; for h = 0.1 ms << 10 ms nearly the sine at mid-step.
    let (t, h, w) = (0.0123, 1e-4, 2.0 * std::f64::consts::PI * 100.0);
    m.do_step(t, h, &mut NoLog).unwrap();
    let mean = 0.05 * ((w * t).cos() - (w * (t + h)).cos()) / (w * h);
    assert!((m.values().i_signed - mean).abs() < 1e-12);
    let mid = 0.05 * (w * (t + 0.5 * h)).sin();
    assert!((m.values().i_signed - mid).abs() < 1e-5 && mean.abs() > 0.01);
    // A step of one period carries no dither.
    m.do_step(0.02, 0.01, &mut NoLog).unwrap();
    assert!(m.values().i_signed.abs() < 1e-15, "{}", m.values().i_signed);
    // With no command the dither alternates between the coils.
    let mut seen = (false, false);
    for k in 0..10 {
        m.do_step(k as f64 * 0.001, 0.001, &mut NoLog).unwrap();
        let v = m.values();
        assert!(v.i_a == 0.0 || v.i_b == 0.0);
        seen = (seen.0 || v.i_a > 0.0, seen.1 || v.i_b > 0.0);
    }
    assert_eq!(seen, (true, true));
    // The dither counts into the saturation.
    let mut m = card(|v| {
        v.dither_amplitude = 0.05;
        v.dither_frequency = 100.0;
    });
    m.values_mut().u = 50.0;
    for k in 0..10 {
        m.do_step(k as f64 * 0.001, 0.001, &mut NoLog).unwrap();
        assert!(m.values().i_a <= 0.8);
    }
}

#[test]
fn bad_parameters_are_refused_naming_the_parameter_and_its_value() {
    type Setup = fn(&mut valve_amplifier::Values);
    let cases: [(Setup, &str, &str); 6] = [
        (|v| v.i_max = 0.0, "i_max", "0"),
        (|v| v.gain = f64::NAN, "gain", "NaN"),
        (|v| v.gain = -0.1, "gain", "-0.1"),
        (|v| v.i_jump = 0.9, "i_jump", "0.9"),
        (|v| v.dither_amplitude = 1.5, "dither_amplitude", "1.5"),
        (|v| v.dither_frequency = 0.0, "dither_frequency", "0"),
    ];
    for (setup, name, value) in cases {
        let mut m = ValveAmplifier::new();
        setup(m.values_mut());
        let e = m.check_parameters().unwrap_err();
        assert_eq!(e.kind, ErrorKind::Error);
        assert!(
            e.message.contains(name) && e.message.contains(value),
            "{name} = {value}: {}",
            e.message
        );
    }
}

#[test]
fn a_non_finite_command_is_discarded_naming_it_and_changes_nothing() {
    let mut m = card(|v| v.slew_rate = 5.0);
    step(&mut m, 0.0, 3.0);
    let before = (*m.values()).clone();
    let ramp = *m.ramp();
    for u in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        m.values_mut().u = u;
        let e = m.do_step(0.002, 0.002, &mut NoLog).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Discard);
        assert!(
            e.message.contains("u = ") && e.message.contains(&format!("{u}")),
            "{}",
            e.message
        );
        assert_eq!(*m.ramp(), ramp);
        assert_eq!(m.values().i_a, before.i_a);
    }
    // And the card goes on from where it was.
    assert_eq!(step(&mut m, 0.002, 3.0).0, before.i_a + 0.08 * 5.0 * 0.002);
}

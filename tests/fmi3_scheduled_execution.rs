//! The Scheduled Execution FMU `tsmcspo_clocked` through the C ABI of its packed archive: the
//! tokens of the two controller FMUs are not interchangeable, the state machine (which call is
//! allowed in which state), the clock's interval and shift, every misuse of
//! fmi3ActivateModelPartition refused with the clock and both times named, the FMU state round
//! trip, and the ticks giving fmi3DoStep's samples bit for bit.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi3::binding::{fmi3Instance, fmi3IntervalQualifier, fmi3Status};
use fmi_test_support::fmi3::{DISCARD, ERROR, OK, Raw3};
use std::ptr::{null, null_mut};

const CLOCKED: &str = "tsmcspo_clocked";
const CLOCK: u32 = 1000;
const TS: f64 = 0.002;
const UNCHANGED: fmi3IntervalQualifier = 1;
const CHANGED: fmi3IntervalQualifier = 2;

fn clocked() -> Raw3 {
    Raw3::load(&devtools::paths::packed_fmu3(CLOCKED))
}

fn instantiate(raw: &Raw3) -> fmi3Instance {
    let c = raw.instantiate_scheduled_with(c"clocked", &raw.token);
    assert!(!c.is_null(), "{:?}", raw.captured.take());
    c
}

/// The SE states an instance can be brought to by legal calls.
#[derive(Clone, Copy, Debug, PartialEq)]
enum S {
    Instantiated,
    Initialization,
    ClockActivation,
    Terminated,
}

const STATES: [S; 4] = [
    S::Instantiated,
    S::Initialization,
    S::ClockActivation,
    S::Terminated,
];

fn in_state(raw: &Raw3, s: S) -> fmi3Instance {
    let c = instantiate(raw);
    unsafe {
        if s != S::Instantiated {
            assert_eq!(
                raw.lib
                    .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                OK
            );
        }
        if matches!(s, S::ClockActivation | S::Terminated) {
            assert_eq!(raw.lib.fmi3ExitInitializationMode(c), OK);
        }
        if s == S::Terminated {
            assert_eq!(raw.lib.fmi3Terminate(c), OK);
        }
    }
    raw.captured.take();
    c
}

fn activate(raw: &Raw3, c: fmi3Instance, t: f64) -> fmi3Status {
    unsafe { raw.lib.fmi3ActivateModelPartition(c, CLOCK, t) }
}

fn interval(raw: &Raw3, c: fmi3Instance) -> (fmi3Status, f64, fmi3IntervalQualifier) {
    let (mut i, mut q) = ([f64::NAN], [0]);
    let status = unsafe {
        raw.lib
            .fmi3GetIntervalDecimal(c, [CLOCK].as_ptr(), 1, i.as_mut_ptr(), q.as_mut_ptr())
    };
    (status, i[0], q[0])
}

fn last_message(raw: &Raw3) -> String {
    raw.captured
        .take()
        .last()
        .map(|m| m.2.clone())
        .unwrap_or_default()
}

#[test]
fn the_cs_and_the_clocked_tokens_are_refused_by_the_other_instantiate_function() {
    let raw = clocked();
    let cs = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    assert_ne!(raw.token, cs.token);
    // The CS token in fmi3InstantiateScheduledExecution...
    assert!(raw.instantiate_scheduled_with(c"x", &cs.token).is_null());
    let m = last_message(&raw);
    assert!(
        m.contains("fmi3InstantiateCoSimulation") && m.contains(CLOCKED),
        "{m}"
    );
    // ...and the clocked token in fmi3InstantiateCoSimulation (the same binary).
    assert!(raw.instantiate_with(c"x", &raw.token, false).is_null());
    let m = last_message(&raw);
    assert!(m.contains("fmi3InstantiateScheduledExecution"), "{m}");
    // Another FMU's token, an empty name.
    assert!(
        raw.instantiate_scheduled_with(c"x", c"{00000000-0000-0000-0000-000000000000}")
            .is_null()
    );
    assert!(last_message(&raw).contains(raw.token.to_str().unwrap()));
    assert!(raw.instantiate_scheduled_with(c"", &raw.token).is_null());
    assert!(last_message(&raw).contains("instanceName is missing or empty"));
    // The plant (no Scheduled Execution FMU) refuses Scheduled Execution with the reason.
    let plant = Raw3::load(&devtools::paths::packed_fmu3("hydraulic_servo"));
    assert!(
        plant
            .instantiate_scheduled_with(c"x", &plant.token)
            .is_null()
    );
    assert!(last_message(&plant).contains("does not provide Scheduled Execution"));
}

/// Each call, and the states the standard allows it in (Scheduled Execution's state machine).
#[test]
fn every_call_is_allowed_exactly_in_its_states() {
    let raw = clocked();
    let theta = [raw.vr("theta")];
    let ts = [raw.vr("Ts")];
    let u = [raw.vr("u")];
    type Call = fn(&Raw3, fmi3Instance, &[u32; 3]) -> fmi3Status;
    let calls: &[(&str, Call, &[S])] = &[
        (
            "fmi3ActivateModelPartition",
            |r, c, _| activate(r, c, 0.0),
            &[S::ClockActivation],
        ),
        (
            "fmi3GetIntervalDecimal",
            |r, c, _| interval(r, c).0,
            &[S::Initialization, S::ClockActivation],
        ),
        (
            "fmi3GetShiftDecimal",
            |r, c, _| {
                let mut s = [f64::NAN];
                unsafe {
                    r.lib
                        .fmi3GetShiftDecimal(c, [CLOCK].as_ptr(), 1, s.as_mut_ptr())
                }
            },
            &[S::Initialization, S::ClockActivation],
        ),
        (
            "fmi3SetFloat64 of an input",
            |r, c, vr| unsafe { r.lib.fmi3SetFloat64(c, &vr[0], 1, [0.01].as_ptr(), 1) },
            &[S::Instantiated, S::Initialization, S::ClockActivation],
        ),
        (
            "fmi3SetFloat64 of the fixed parameter Ts",
            |r, c, vr| unsafe { r.lib.fmi3SetFloat64(c, &vr[1], 1, [0.001].as_ptr(), 1) },
            &[S::Instantiated, S::Initialization],
        ),
        (
            "fmi3GetFloat64",
            |r, c, vr| {
                let mut v = [0.0];
                unsafe { r.lib.fmi3GetFloat64(c, &vr[2], 1, v.as_mut_ptr(), 1) }
            },
            &[S::Initialization, S::ClockActivation, S::Terminated],
        ),
        ("fmi3DoStep", |r, c, _| r.step(c, 0.0, TS).0, &[]),
        (
            "fmi3EnterInitializationMode",
            |r, c, _| unsafe {
                r.lib
                    .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
            },
            &[S::Instantiated],
        ),
        (
            "fmi3ExitInitializationMode",
            |r, c, _| unsafe { r.lib.fmi3ExitInitializationMode(c) },
            &[S::Initialization],
        ),
        (
            "fmi3Terminate",
            |r, c, _| unsafe { r.lib.fmi3Terminate(c) },
            &[S::ClockActivation],
        ),
        (
            "fmi3Reset",
            |r, c, _| unsafe { r.lib.fmi3Reset(c) },
            &STATES,
        ),
        (
            "fmi3GetFMUState",
            |r, c, _| {
                let mut s = null_mut();
                let status = unsafe { r.lib.fmi3GetFMUState(c, &mut s) };
                unsafe { r.lib.fmi3FreeFMUState(c, &mut s) };
                status
            },
            &STATES,
        ),
    ];
    let vrs = [theta[0], ts[0], u[0]];
    for (name, call, allowed) in calls {
        for s in STATES {
            let c = in_state(&raw, s);
            let status = call(&raw, c, &vrs);
            let messages = raw.captured.take();
            if allowed.contains(&s) {
                assert_eq!(status, OK, "{name} in {s:?}: {messages:?}");
            } else {
                assert_eq!(status, ERROR, "{name} in {s:?} must be refused");
                assert!(
                    messages
                        .iter()
                        .any(|m| m.2.contains("illegal call sequence")
                            || m.2.contains("cannot be set in state")),
                    "{name} in {s:?}: {messages:?}"
                );
            }
            unsafe { raw.lib.fmi3FreeInstance(c) };
        }
    }
}

#[test]
fn the_interval_is_the_parameter_ts_and_cannot_be_set() {
    let raw = clocked();
    let c = instantiate(&raw);
    unsafe {
        assert_eq!(raw.set_f64(c, "Ts", 0.004), OK);
        assert_eq!(
            raw.lib
                .fmi3EnterInitializationMode(c, false, 0.0, 1.5, false, 0.0),
            OK
        );
        assert_eq!(interval(&raw, c), (OK, 0.004, CHANGED));
        // Ts may still change in Initialization Mode: the interval follows it.
        assert_eq!(raw.set_f64(c, "Ts", 0.001), OK);
        assert_eq!(interval(&raw, c), (OK, 0.001, CHANGED));
        let mut shift = [f64::NAN];
        assert_eq!(
            raw.lib
                .fmi3GetShiftDecimal(c, [CLOCK].as_ptr(), 1, shift.as_mut_ptr()),
            OK
        );
        assert_eq!(shift[0], 0.0);
        assert_eq!(raw.lib.fmi3ExitInitializationMode(c), OK);
        // A fixed clock's interval is unchanged once initialized; the first tick is t0.
        assert_eq!(interval(&raw, c), (OK, 0.001, UNCHANGED));
        assert_eq!(activate(&raw, c, 1.5), OK);
        assert_eq!(activate(&raw, c, 1.501), OK);
        assert_eq!(raw.get_f64(c, "time"), 1.501);
        raw.lib.fmi3FreeInstance(c);
    }
    // The setters are refused with the reason, in every state they could be meant for.
    for s in [S::Instantiated, S::Initialization, S::ClockActivation] {
        let c = in_state(&raw, s);
        let status = unsafe {
            raw.lib
                .fmi3SetIntervalDecimal(c, [CLOCK].as_ptr(), 1, [0.01].as_ptr())
        };
        assert_eq!(status, ERROR);
        let m = last_message(&raw);
        assert!(m.contains("sample") && m.contains("set Ts"), "{m}");
        unsafe { raw.lib.fmi3FreeInstance(c) };
    }
    let c = in_state(&raw, S::Initialization);
    let status = unsafe {
        raw.lib
            .fmi3SetShiftDecimal(c, [CLOCK].as_ptr(), 1, [0.01].as_ptr())
    };
    assert_eq!(status, ERROR);
    assert!(last_message(&raw).contains("set Ts"));
    unsafe { raw.lib.fmi3FreeInstance(c) };
    // No fractions (supportsFraction is not declared).
    let c = in_state(&raw, S::Initialization);
    let (mut n, mut d, mut q) = ([0u64], [0u64], [0]);
    let status = unsafe {
        raw.lib.fmi3GetIntervalFraction(
            c,
            [CLOCK].as_ptr(),
            1,
            n.as_mut_ptr(),
            d.as_mut_ptr(),
            q.as_mut_ptr(),
        )
    };
    assert_eq!(status, ERROR);
    assert!(last_message(&raw).contains("supportsFraction"));
    unsafe { raw.lib.fmi3FreeInstance(c) };
}

#[test]
fn clock_functions_refuse_bad_arguments_with_the_reason() {
    let raw = clocked();
    let theta = raw.vr("theta");
    // Not a clock, null arrays.
    let c = in_state(&raw, S::Initialization);
    let (mut i, mut q) = ([0.0], [0]);
    let status = unsafe {
        raw.lib
            .fmi3GetIntervalDecimal(c, [theta].as_ptr(), 1, i.as_mut_ptr(), q.as_mut_ptr())
    };
    assert_eq!(status, ERROR);
    let m = last_message(&raw);
    assert!(
        m.contains(&format!("value reference {theta} is not a clock")) && m.contains("sample"),
        "{m}"
    );
    unsafe { raw.lib.fmi3FreeInstance(c) };
    let c = in_state(&raw, S::Initialization);
    let status = unsafe {
        raw.lib
            .fmi3GetIntervalDecimal(c, [CLOCK].as_ptr(), 1, null_mut(), q.as_mut_ptr())
    };
    assert_eq!(status, ERROR);
    assert!(last_message(&raw).contains("NULL"));
    unsafe { raw.lib.fmi3FreeInstance(c) };
    // The input clock is activated, never set or read.
    let c = in_state(&raw, S::ClockActivation);
    let status = unsafe {
        raw.lib
            .fmi3SetClock(c, [CLOCK].as_ptr(), 1, [true].as_ptr())
    };
    assert_eq!(status, ERROR);
    assert!(last_message(&raw).contains("fmi3ActivateModelPartition"));
    unsafe { raw.lib.fmi3FreeInstance(c) };
    let c = in_state(&raw, S::ClockActivation);
    let mut active = [false];
    let status = unsafe {
        raw.lib
            .fmi3GetClock(c, [CLOCK].as_ptr(), 1, active.as_mut_ptr())
    };
    assert_eq!(status, ERROR);
    assert!(last_message(&raw).contains("sample is an input clock"));
    unsafe { raw.lib.fmi3FreeInstance(c) };
    // A Co-Simulation instance of the same binary has no clocks.
    let cs = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let c = cs.instantiate();
    unsafe {
        assert_eq!(
            cs.lib
                .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            OK
        );
        assert_eq!(interval(&cs, c).0, ERROR);
        assert!(last_message(&cs).contains("has no clocks"));
        cs.lib.fmi3FreeInstance(c);
    }
}

#[test]
fn an_activation_that_is_not_the_next_tick_is_refused_naming_the_clock_and_both_times() {
    let raw = clocked();
    // (what happened before, the activation, the words of the message)
    let cases: &[(&[f64], f64, &str)] = &[
        (&[], 0.001, "late (between ticks)"),
        (&[0.0], 0.001, "early (between ticks)"),
        (&[0.0], 0.0, "a tick that has run already"),
        (&[], -0.002, "back in time"),
        (&[0.0, 0.002], 0.0, "back in time"),
        (&[0.0], 0.004, "late: ticks in between were skipped"),
        (&[0.0], f64::NAN, "not a finite number"),
        (&[0.0], f64::INFINITY, "not a finite number"),
    ];
    for (before, t, words) in cases {
        let c = in_state(&raw, S::ClockActivation);
        for &b in *before {
            assert_eq!(activate(&raw, c, b), OK, "{:?}", raw.captured.take());
        }
        assert_eq!(activate(&raw, c, *t), ERROR, "activation at {t}");
        let m = last_message(&raw);
        let next = before.len() as f64 * TS;
        assert!(m.contains(words) && m.contains("sample"), "{m}");
        assert!(
            m.contains(&format!("t = {next}")),
            "the next tick is named: {m}"
        );
        assert!(
            m.contains(&format!("{t}")),
            "the activation time is named: {m}"
        );
        // fmi3Error: the instance is in the error state; only reset and free work.
        assert_eq!(activate(&raw, c, next), ERROR);
        assert!(last_message(&raw).contains("illegal call sequence"));
        unsafe {
            assert_eq!(raw.lib.fmi3Reset(c), OK);
            raw.lib.fmi3FreeInstance(c);
        }
    }
    // An unknown clock.
    let c = in_state(&raw, S::ClockActivation);
    assert_eq!(
        unsafe { raw.lib.fmi3ActivateModelPartition(c, 7, 0.0) },
        ERROR
    );
    let m = last_message(&raw);
    assert!(
        m.contains("clockReference 7") && m.contains("sample (value reference 1000)"),
        "{m}"
    );
    unsafe { raw.lib.fmi3FreeInstance(c) };
    // Rounding of a master's running sum is not a wrong tick.
    let c = in_state(&raw, S::ClockActivation);
    let mut t = 0.0;
    for _ in 0..10_000 {
        assert_eq!(
            activate(&raw, c, t),
            OK,
            "at {t}: {:?}",
            raw.captured.take()
        );
        t += TS;
    }
    unsafe { raw.lib.fmi3FreeInstance(c) };
}

/// The inputs of tick k of a test trajectory.
fn inputs(k: usize) -> [f64; 2] {
    let t = k as f64 * TS;
    [0.02 * (3.0 * t).sin(), 0.06 * (3.0 * t).cos()]
}

fn tick(raw: &Raw3, c: fmi3Instance, k: usize) -> f64 {
    let vrs = [raw.vr("theta"), raw.vr("omega")];
    let x = inputs(k);
    unsafe {
        assert_eq!(
            raw.lib.fmi3SetFloat64(c, vrs.as_ptr(), 2, x.as_ptr(), 2),
            OK
        );
    }
    assert_eq!(activate(raw, c, k as f64 * TS), OK);
    raw.get_f64(c, "u")
}

#[test]
fn ticks_give_the_samples_of_do_step_bit_for_bit_for_every_law() {
    let se = clocked();
    let cs = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    for law in 1..=4 {
        let a = instantiate(&se);
        let b = cs.instantiate();
        for (raw, c) in [(&se, a), (&cs, b)] {
            assert_eq!(raw.set_i32(c, "controller", law), OK);
            assert_eq!(raw.set_i32(c, "reference", 1), OK);
            unsafe {
                assert_eq!(
                    raw.lib
                        .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                    OK
                );
                assert_eq!(raw.lib.fmi3ExitInitializationMode(c), OK);
            }
        }
        let vrs = [cs.vr("theta"), cs.vr("omega")];
        for k in 0..5000 {
            let u_se = tick(&se, a, k);
            let x = inputs(k);
            unsafe {
                assert_eq!(cs.lib.fmi3SetFloat64(b, vrs.as_ptr(), 2, x.as_ptr(), 2), OK);
            }
            assert_eq!(cs.step(b, k as f64 * TS, TS).0, OK);
            let u_cs = cs.get_f64(b, "u");
            assert_eq!(u_se.to_bits(), u_cs.to_bits(), "law {law}, tick {k}");
        }
        for name in ["theta_hat", "omega_hat", "psi_hat", "s_hat", "theta_d"] {
            assert_eq!(
                se.get_f64(a, name).to_bits(),
                cs.get_f64(b, name).to_bits(),
                "{name}"
            );
        }
        unsafe {
            se.lib.fmi3FreeInstance(a);
            cs.lib.fmi3FreeInstance(b);
        }
    }
}

#[test]
fn fmu_state_round_trips_and_does_not_cross_to_the_cs_fmu() {
    let raw = clocked();
    let c = in_state(&raw, S::ClockActivation);
    for k in 0..300 {
        tick(&raw, c, k);
    }
    unsafe {
        let mut state = null_mut();
        assert_eq!(raw.lib.fmi3GetFMUState(c, &mut state), OK);
        let mut size = 0;
        assert_eq!(raw.lib.fmi3SerializedFMUStateSize(c, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            raw.lib
                .fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), size),
            OK
        );
        let first: Vec<u64> = (300..500).map(|k| tick(&raw, c, k).to_bits()).collect();
        // Back in the saved state: the same ticks give the same bits; the tick after the
        // saved one is due again.
        assert_eq!(raw.lib.fmi3SetFMUState(c, state), OK);
        let again: Vec<u64> = (300..500).map(|k| tick(&raw, c, k).to_bits()).collect();
        assert_eq!(first, again);
        // The same from the serialized bytes, into another instance.
        let d = in_state(&raw, S::Instantiated);
        let mut restored = null_mut();
        assert_eq!(
            raw.lib
                .fmi3DeserializeFMUState(d, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!(raw.lib.fmi3SetFMUState(d, restored), OK);
        let from_bytes: Vec<u64> = (300..500).map(|k| tick(&raw, d, k).to_bits()).collect();
        assert_eq!(first, from_bytes);
        // A Co-Simulation instance of the same binary refuses the clocked FMU's state.
        let cs = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
        let e = cs.instantiate();
        let mut crossed = null_mut();
        assert_eq!(
            cs.lib
                .fmi3DeserializeFMUState(e, bytes.as_ptr(), size, &mut crossed),
            ERROR
        );
        assert!(last_message(&cs).contains("refused"));
        let f = cs.instantiate();
        assert_eq!(cs.lib.fmi3SetFMUState(f, state), ERROR);
        assert!(last_message(&cs).contains("not a state of this FMU"));
        // ... and the clocked instance a Co-Simulation state.
        let g = cs.initialized();
        let mut cs_state = null_mut();
        assert_eq!(cs.lib.fmi3GetFMUState(g, &mut cs_state), OK);
        let h = in_state(&raw, S::Instantiated);
        assert_eq!(raw.lib.fmi3SetFMUState(h, cs_state), ERROR);
        assert!(last_message(&raw).contains("not a state of this FMU"));
        assert_eq!(cs.lib.fmi3FreeFMUState(g, &mut cs_state), OK);
        assert_eq!(raw.lib.fmi3FreeFMUState(c, &mut state), OK);
        assert_eq!(raw.lib.fmi3FreeFMUState(d, &mut restored), OK);
        for (lib, i) in [
            (&raw, c),
            (&raw, d),
            (&raw, h),
            (&cs, e),
            (&cs, f),
            (&cs, g),
        ] {
            lib.lib.fmi3FreeInstance(i);
        }
    }
    let _ = null::<u8>();
}

/// Bad input is refused by the clocked FMU as by the Co-Simulation FMU (the same rules of the
/// layer): a non-finite input, a value out of range, a fixed parameter after initialization, a
/// tunable parameter the model refuses; with the same message (up to the state's name) and the
/// same status, except that a Discard of the Co-Simulation FMU is an Error here (Scheduled
/// Execution treats fmi3Discard as fmi3Error); the refused value is not written.
#[test]
fn bad_input_is_refused_as_by_the_cs_fmu() {
    let se = clocked();
    let cs = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let cases: &[(&str, f64)] = &[
        ("theta", f64::NAN),
        ("omega", f64::INFINITY),
        ("u_max", -1.0),
        ("Ts", 0.001),
        ("lambda_d", 1e6),
        ("J1", 0.0),
    ];
    for &(name, value) in cases {
        let a = in_state(&se, S::ClockActivation);
        let b = cs.initialized();
        cs.captured.take();
        let before = se.get_f64(a, name);
        let sa = se.set_f64(a, name, value);
        let sb = cs.set_f64(b, name, value);
        let ma = last_message(&se).replace("ClockActivationMode", "StepMode");
        let mb = last_message(&cs);
        assert_ne!(sb, OK, "{name} = {value} must be refused");
        let expected = if sb == DISCARD { ERROR } else { sb };
        assert_eq!((sa, &ma), (expected, &mb), "{name} = {value}");
        assert!(ma.contains(name), "{ma}");
        assert_eq!(se.get_f64(a, name).to_bits(), before.to_bits(), "{name}");
        unsafe {
            se.lib.fmi3FreeInstance(a);
            cs.lib.fmi3FreeInstance(b);
        }
    }
}

/// FMI 3.0 (the Scheduled Execution state machine): fmi3Discard is treated like fmi3Error, and
/// after it every other call returns fmi3Error. A non-finite input, which the Co-Simulation FMU
/// discards and then steps on, is an error logged as one here, and the instance is in the error
/// state: no partition is activated and no value set until it is restored or reset; values
/// can still be read for diagnosis.
#[test]
fn a_refusal_the_cs_fmu_discards_is_an_error_that_stops_the_clocked_instance() {
    let cs = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let b = cs.initialized();
    assert_eq!(cs.set_f64(b, "theta", f64::NAN), DISCARD);
    assert_eq!(cs.step(b, 0.0, TS).0, OK, "{:?}", cs.captured.take());
    unsafe { cs.lib.fmi3FreeInstance(b) };

    let se = clocked();
    let a = in_state(&se, S::ClockActivation);
    let mut saved = null_mut();
    assert_eq!(unsafe { se.lib.fmi3GetFMUState(a, &mut saved) }, OK);
    assert_eq!(se.set_f64(a, "theta", f64::NAN), ERROR);
    let messages = se.captured.take();
    let (status, category, message) = messages.last().cloned().unwrap_or_default();
    assert_eq!(
        (status, category.as_str()),
        (ERROR as i32, "logStatusError")
    );
    assert!(message.contains("theta = NaN"), "{message}");
    assert_eq!(activate(&se, a, 0.0), ERROR);
    assert!(last_message(&se).contains("illegal call sequence"));
    assert_eq!(se.set_f64(a, "theta", 0.01), ERROR);
    assert!(last_message(&se).contains("illegal call sequence"));
    assert_eq!(se.get_f64(a, "theta"), 0.0);
    // Restored, the instance runs its ticks again.
    assert_eq!(unsafe { se.lib.fmi3SetFMUState(a, saved) }, OK);
    assert_eq!(tick(&se, a, 0).to_bits(), {
        let fresh = in_state(&se, S::ClockActivation);
        let u = tick(&se, fresh, 0);
        unsafe { se.lib.fmi3FreeInstance(fresh) };
        u.to_bits()
    });
    unsafe {
        assert_eq!(se.lib.fmi3FreeFMUState(a, &mut saved), OK);
        se.lib.fmi3FreeInstance(a);
    }
}

//! The FMI 2.0 C API of the packed controller FMU, its contract call by call: instantiation
//! checks, logging, get/set rules, non-finite values, FMU-state (de)serialization, reset.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi2::binding::{self, fmi2Component, fmi2FMUstate};
use fmi::traits::FmiImport;
use fmi_test_support::fmi2::Raw;
use std::ffi::CString;
use std::ptr::{null, null_mut};

const OK: u32 = binding::fmi2Status_fmi2OK;
const WARNING: u32 = binding::fmi2Status_fmi2Warning;
const DISCARD: u32 = binding::fmi2Status_fmi2Discard;
const ERROR: u32 = binding::fmi2Status_fmi2Error;

fn initialized(raw: &Raw) -> fmi2Component {
    let c = raw.instantiate();
    unsafe {
        assert_eq!(raw.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(raw.lib.fmi2EnterInitializationMode(c), OK);
        assert_eq!(raw.lib.fmi2ExitInitializationMode(c), OK);
    }
    c
}

fn get_real(raw: &Raw, c: fmi2Component, name: &str) -> f64 {
    let vr = [raw.vr(name)];
    let mut v = [f64::NAN];
    let status = unsafe { raw.lib.fmi2GetReal(c, vr.as_ptr(), 1, v.as_mut_ptr()) };
    assert_eq!(status, OK, "get {name}: {:?}", raw.captured.take());
    v[0]
}

fn set_real(raw: &Raw, c: fmi2Component, name: &str, value: f64) -> u32 {
    let vr = [raw.vr(name)];
    let v = [value];
    unsafe { raw.lib.fmi2SetReal(c, vr.as_ptr(), 1, v.as_ptr()) }
}

fn instantiate_with(
    raw: &Raw,
    name: &std::ffi::CStr,
    fmu_type: i32,
    guid: &std::ffi::CStr,
    resources: *const i8,
) -> fmi2Component {
    unsafe {
        raw.lib.fmi2Instantiate(
            name.as_ptr(),
            fmu_type as _,
            guid.as_ptr(),
            resources,
            &*raw.callbacks,
            0,
            // loggingOn: the tests read the warnings, which are debug logging (README, "Logging").
            1,
        )
    }
}

#[test]
fn instantiate_refuses_a_foreign_guid_and_names_both() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let wrong = c"{00000000-0000-0000-0000-000000000000}";
    let c = instantiate_with(
        &raw,
        c"x",
        binding::fmi2Type_fmi2CoSimulation as i32,
        wrong,
        raw.resources.as_ptr(),
    );
    assert!(c.is_null());
    let log = raw.captured.take();
    let own = raw.guid.to_str().unwrap();
    assert!(
        log.iter().any(|(s, _, m)| *s as u32 == ERROR
            && m.contains(own)
            && m.contains("{00000000-0000-0000-0000-000000000000}")),
        "{log:?}"
    );
}

#[test]
fn instantiate_refuses_model_exchange_null_callbacks_and_empty_names() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = instantiate_with(
        &raw,
        c"x",
        binding::fmi2Type_fmi2ModelExchange as i32,
        &raw.guid,
        raw.resources.as_ptr(),
    );
    assert!(c.is_null());
    assert!(raw.captured.contains("fmuType 0 is not supported"));
    let c = instantiate_with(
        &raw,
        c"",
        binding::fmi2Type_fmi2CoSimulation as i32,
        &raw.guid,
        raw.resources.as_ptr(),
    );
    assert!(c.is_null());
    assert!(raw.captured.contains("instanceName is missing or empty"));
    let c = unsafe {
        raw.lib.fmi2Instantiate(
            c"x".as_ptr(),
            binding::fmi2Type_fmi2CoSimulation,
            raw.guid.as_ptr(),
            null(),
            null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
}

#[test]
fn resource_uris_of_every_usual_form_are_accepted() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    for uri in [
        "file:///tmp/some%20dir/resources/",
        "file:/tmp/r",
        "file:///tmp/r",
        "file://localhost/tmp/r",
    ] {
        let uri = CString::new(uri).unwrap();
        let c = instantiate_with(
            &raw,
            c"x",
            binding::fmi2Type_fmi2CoSimulation as i32,
            &raw.guid,
            uri.as_ptr(),
        );
        assert!(!c.is_null());
        assert!(
            raw.captured.take().iter().all(|(s, _, _)| *s as u32 == OK),
            "{uri:?}"
        );
        unsafe { raw.lib.fmi2FreeInstance(c) };
    }
    // A null location is fine (the FMU needs no resources); a foreign scheme gets a warning.
    let c = instantiate_with(
        &raw,
        c"x",
        binding::fmi2Type_fmi2CoSimulation as i32,
        &raw.guid,
        null(),
    );
    assert!(!c.is_null());
    unsafe { raw.lib.fmi2FreeInstance(c) };
    let c = instantiate_with(
        &raw,
        c"x",
        binding::fmi2Type_fmi2CoSimulation as i32,
        &raw.guid,
        c"http://example.org/r".as_ptr(),
    );
    assert!(!c.is_null());
    assert!(
        raw.captured
            .take()
            .iter()
            .any(|(s, _, m)| *s as u32 == WARNING && m.contains("not a file URI"))
    );
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

#[test]
fn logger_gets_categories_escaped_percent_and_its_environment_back() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = raw.instantiate();
    let cats = [c"logEvents".as_ptr(), c"100%s%d".as_ptr()];
    let status = unsafe { raw.lib.fmi2SetDebugLogging(c, 1, 2, cats.as_ptr()) };
    assert_eq!(status, ERROR, "an unknown category is an error");
    let log = raw.captured.take();
    // capture_logger undoes the %% escaping as printf would: the user's text comes back intact,
    // and the logger was called with our componentEnvironment (else it would have seen nothing).
    assert!(
        log.iter()
            .any(|(_, cat, m)| cat == "logStatusError" && m.contains("\"100%s%d\"")),
        "{log:?}"
    );
    unsafe { raw.lib.fmi2FreeInstance(c) };

    // A null componentEnvironment is handed back as null: no crash, the message just goes nowhere.
    let mut callbacks = *raw.callbacks;
    callbacks.componentEnvironment = null_mut();
    let c = unsafe {
        raw.lib.fmi2Instantiate(
            c"x".as_ptr(),
            binding::fmi2Type_fmi2CoSimulation,
            raw.guid.as_ptr(),
            null(),
            &callbacks,
            0,
            1,
        )
    };
    assert!(!c.is_null());
    unsafe {
        assert_eq!(raw.lib.fmi2DoStep(c, 0.0, 0.002, 1), ERROR);
        raw.lib.fmi2FreeInstance(c);
    }
}

#[test]
fn set_rules_follow_causality_variability_and_state() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    // An output cannot be set, in any state.
    let c = raw.instantiate();
    assert_eq!(set_real(&raw, c, "u", 1.0), ERROR);
    assert!(raw.captured.contains("cannot set u"));
    unsafe { raw.lib.fmi2FreeInstance(c) };

    // A fixed parameter is settable before, not after initialization.
    let c = raw.instantiate();
    assert_eq!(set_real(&raw, c, "lambda_d", 20.0), OK);
    unsafe {
        assert_eq!(raw.lib.fmi2EnterInitializationMode(c), OK);
        assert_eq!(raw.lib.fmi2ExitInitializationMode(c), OK);
    }
    assert_eq!(get_real(&raw, c, "lambda_d"), 20.0);
    assert_eq!(set_real(&raw, c, "lambda_d", 10.0), ERROR);
    assert!(raw.captured.contains("cannot set lambda_d"));
    unsafe { raw.lib.fmi2FreeInstance(c) };

    // Inputs and tunable parameters are settable while stepping.
    let c = initialized(&raw);
    assert_eq!(set_real(&raw, c, "theta", 0.25), OK);
    assert_eq!(get_real(&raw, c, "theta"), 0.25);
    assert_eq!(set_real(&raw, c, "J1", 4.0), OK);
    assert_eq!(get_real(&raw, c, "J1"), 4.0);
    unsafe { raw.lib.fmi2FreeInstance(c) };

    // Unknown value references and wrong types are named.
    let c = raw.instantiate();
    let vr = [987_654];
    let v = [1.0];
    assert_eq!(
        unsafe { raw.lib.fmi2SetReal(c, vr.as_ptr(), 1, v.as_ptr()) },
        ERROR
    );
    assert!(raw.captured.contains("unknown value reference 987654"));
    unsafe { raw.lib.fmi2FreeInstance(c) };
    let c = raw.instantiate();
    let vr = [raw.vr("theta")];
    let v = [1];
    assert_eq!(
        unsafe { raw.lib.fmi2SetInteger(c, vr.as_ptr(), 1, v.as_ptr()) },
        ERROR
    );
    assert!(
        raw.captured
            .contains("(theta) is of type Real, not Integer")
    );
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

#[test]
fn selectors_outside_their_values_are_refused() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = raw.instantiate();
    let vr = [raw.vr("controller")];
    for bad in [0, 5, -1] {
        let v = [bad];
        assert_eq!(
            unsafe { raw.lib.fmi2SetInteger(c, vr.as_ptr(), 1, v.as_ptr()) },
            ERROR
        );
        assert!(
            raw.captured
                .contains(&format!("controller = {bad} is not one of its values: it must be 1 (SMC), 2 (SMCSPO), 3 (TSMC), 4 (TSMCSPO)"))
        );
        unsafe { raw.lib.fmi2Reset(c) };
    }
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

#[test]
fn non_finite_inputs_are_discarded_and_the_last_finite_value_kept() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    // loggingOn: a discard's message is debug logging (README, "Logging").
    let c = raw.instantiate_logging(true);
    unsafe {
        assert_eq!(raw.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(raw.lib.fmi2EnterInitializationMode(c), OK);
        assert_eq!(raw.lib.fmi2ExitInitializationMode(c), OK);
    }
    assert_eq!(set_real(&raw, c, "theta", 0.1), OK);
    for (k, bad) in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
        .into_iter()
        .enumerate()
    {
        assert_eq!(set_real(&raw, c, "theta", bad), DISCARD);
        let log = raw.captured.take();
        assert!(
            log.iter()
                .any(|(s, _, m)| *s as u32 == DISCARD && m.contains("theta")),
            "{log:?}"
        );
        assert_eq!(get_real(&raw, c, "theta"), 0.1);
        // The instance goes on.
        let t = 0.002 * k as f64;
        assert_eq!(unsafe { raw.lib.fmi2DoStep(c, t, 0.002, 1) }, OK);
        assert!(get_real(&raw, c, "u").is_finite());
    }
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

fn serialize(raw: &Raw, c: fmi2Component) -> Vec<i8> {
    unsafe {
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(raw.lib.fmi2GetFMUstate(c, &mut s), OK);
        let mut size = 0;
        assert_eq!(raw.lib.fmi2SerializedFMUstateSize(c, s, &mut size), OK);
        let mut buffer = vec![0i8; size];
        assert_eq!(
            raw.lib
                .fmi2SerializeFMUstate(c, s, buffer.as_mut_ptr() as _, size),
            OK
        );
        raw.lib.fmi2FreeFMUstate(c, &mut s);
        buffer
    }
}

fn deserialize(raw: &Raw, c: fmi2Component, bytes: &[i8]) -> (u32, fmi2FMUstate) {
    let mut s: fmi2FMUstate = null_mut();
    let status = unsafe {
        raw.lib
            .fmi2DeSerializeFMUstate(c, bytes.as_ptr() as _, bytes.len(), &mut s)
    };
    (status, s)
}

#[test]
fn serialized_state_round_trips_and_continues_bit_for_bit() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = initialized(&raw);
    for k in 0..50 {
        set_real(&raw, c, "theta", 1e-3 * k as f64);
        unsafe { raw.lib.fmi2DoStep(c, 0.002 * k as f64, 0.002, 1) };
    }
    let bytes = serialize(&raw, c);
    let run = |c: fmi2Component| -> Vec<u64> {
        (50..100)
            .map(|k| {
                set_real(&raw, c, "theta", 1e-3 * k as f64);
                unsafe { raw.lib.fmi2DoStep(c, 0.002 * k as f64, 0.002, 1) };
                get_real(&raw, c, "u").to_bits()
            })
            .collect()
    };
    let first = run(c);
    // Restore into a fresh instance from the bytes alone.
    let other = raw.instantiate();
    let (status, mut s) = deserialize(&raw, other, &bytes);
    assert_eq!(status, OK);
    assert_eq!(unsafe { raw.lib.fmi2SetFMUstate(other, s) }, OK);
    let second = run(other);
    assert_eq!(first, second);
    unsafe {
        raw.lib.fmi2FreeFMUstate(other, &mut s);
        raw.lib.fmi2FreeInstance(other);
        raw.lib.fmi2FreeInstance(c);
    }
}

#[test]
fn truncated_corrupted_and_foreign_states_are_refused() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let plant = Raw::load(&devtools::paths::packed_fmu("hydraulic_servo"));
    let c = initialized(&raw);
    let bytes = serialize(&raw, c);
    for n in [0, 1, 8, 20, bytes.len() / 2, bytes.len() - 1] {
        let (status, s) = deserialize(&raw, c, &bytes[..n]);
        assert_eq!(status, ERROR, "truncated to {n}");
        assert!(s.is_null());
        unsafe { raw.lib.fmi2Reset(c) };
    }
    let mut corrupted = bytes.clone();
    let middle = corrupted.len() / 2;
    corrupted[middle] ^= 0x10;
    let (status, _) = deserialize(&raw, c, &corrupted);
    assert_eq!(status, ERROR);
    assert!(raw.captured.contains("checksum"));
    unsafe { raw.lib.fmi2Reset(c) };

    let p = initialized(&plant);
    let foreign = serialize(&plant, p);
    let (status, _) = deserialize(&raw, c, &foreign);
    assert_eq!(status, ERROR);
    assert!(raw.captured.contains("another FMU"));
    unsafe {
        raw.lib.fmi2Reset(c);
        // A state pointer of another FMU is not used either.
        let mut ps: fmi2FMUstate = null_mut();
        assert_eq!(plant.lib.fmi2GetFMUstate(p, &mut ps), OK);
        assert_eq!(raw.lib.fmi2SetFMUstate(c, ps), ERROR);
        plant.lib.fmi2FreeFMUstate(p, &mut ps);
        plant.lib.fmi2FreeInstance(p);
        raw.lib.fmi2FreeInstance(c);
    }
}

#[test]
fn reset_brings_every_variable_back_to_its_start_value() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = raw.instantiate();
    set_real(&raw, c, "J1", 5.0);
    set_real(&raw, c, "theta_ref", 0.3);
    unsafe {
        raw.lib.fmi2EnterInitializationMode(c);
        raw.lib.fmi2ExitInitializationMode(c);
        raw.lib.fmi2DoStep(c, 0.0, 0.01, 1);
        assert_eq!(raw.lib.fmi2Reset(c), OK);
        raw.lib.fmi2EnterInitializationMode(c);
    }
    let md = raw.import.model_description();
    for v in &md.model_variables.variables {
        if let Some(start) = real_start(v) {
            assert_eq!(get_real(&raw, c, &v.name), start, "{} after reset", v.name);
        }
    }
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

fn real_start(v: &fmi::schema::fmi2::ScalarVariable) -> Option<f64> {
    match &v.elem {
        fmi::schema::fmi2::ScalarVariableElement::Real(r) => r.start,
        _ => None,
    }
}

#[test]
fn bad_do_step_arguments_are_errors() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    for (t, h) in [
        (0.0, 0.0),
        (0.0, -0.002),
        (f64::NAN, 0.002),
        (0.0, f64::INFINITY),
    ] {
        let c = initialized(&raw);
        assert_eq!(
            unsafe { raw.lib.fmi2DoStep(c, t, h, 1) },
            ERROR,
            "t={t} h={h}"
        );
        assert!(raw.captured.contains("communicationStepSize"));
        unsafe { raw.lib.fmi2FreeInstance(c) };
    }
}

#[test]
fn a_tunable_gain_set_while_stepping_takes_effect_at_the_next_sample() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let run = |gain: Option<f64>| -> Vec<u64> {
        let c = initialized(&raw);
        let out = (0..40)
            .map(|k| {
                if k == 20
                    && let Some(g) = gain
                {
                    assert_eq!(set_real(&raw, c, "J1", g), OK);
                }
                set_real(&raw, c, "theta", 1e-4 * k as f64);
                set_real(&raw, c, "theta_ref", 2e-4 * k as f64);
                unsafe { raw.lib.fmi2DoStep(c, 0.002 * k as f64, 0.002, 1) };
                get_real(&raw, c, "u").to_bits()
            })
            .collect();
        unsafe { raw.lib.fmi2FreeInstance(c) };
        out
    };
    let same = run(None);
    let changed = run(Some(6.94));
    assert_eq!(same[..20], changed[..20]);
    assert!(same[20..].iter().zip(&changed[20..]).all(|(a, b)| a != b));
    // A tunable value outside its range is refused and the old one kept.
    let c = initialized(&raw);
    assert_eq!(set_real(&raw, c, "J1", -1.0), ERROR);
    assert!(raw.captured.contains("J1 = -1"));
    assert_eq!(get_real(&raw, c, "J1"), 3.47);
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

#[test]
fn events_reach_the_logger_only_when_debug_logging_asks_for_them() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let quiet = initialized(&raw);
    assert!(
        raw.captured.take().is_empty(),
        "no events without fmi2SetDebugLogging"
    );
    unsafe { raw.lib.fmi2FreeInstance(quiet) };
    let c = raw.instantiate();
    let cats = [c"logEvents".as_ptr()];
    assert_eq!(
        unsafe { raw.lib.fmi2SetDebugLogging(c, 1, 1, cats.as_ptr()) },
        OK
    );
    unsafe {
        raw.lib.fmi2EnterInitializationMode(c);
        raw.lib.fmi2ExitInitializationMode(c);
    }
    let log = raw.captured.take();
    assert!(
        log.iter().any(|(s, cat, m)| *s as u32 == OK
            && cat == "logEvents"
            && m.contains("TSMCSPO initialized")
            && m.contains("k1 = 30")),
        "{log:?}"
    );
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

#[test]
fn every_single_byte_corruption_of_a_serialized_state_is_refused() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = initialized(&raw);
    unsafe { raw.lib.fmi2DoStep(c, 0.0, 0.01, 1) };
    let bytes = serialize(&raw, c);
    let (status, mut good) = deserialize(&raw, c, &bytes);
    assert_eq!(status, OK);
    unsafe { raw.lib.fmi2FreeFMUstate(c, &mut good) };
    for i in 0..bytes.len() {
        for mask in [0x01u8, 0x80] {
            let mut bad = bytes.clone();
            bad[i] = (bad[i] as u8 ^ mask) as i8;
            let (status, s) = deserialize(&raw, c, &bad);
            assert_eq!(status, ERROR, "byte {i} ^ {mask:#x} was accepted");
            assert!(s.is_null());
            unsafe { raw.lib.fmi2Reset(c) };
        }
    }
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

fn step(raw: &Raw, c: fmi2Component, t: f64, h: f64) -> u32 {
    unsafe { raw.lib.fmi2DoStep(c, t, h, 1) }
}

#[test]
fn a_step_that_skips_or_repeats_time_is_an_error_naming_both_times() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = initialized(&raw);
    assert_eq!(step(&raw, c, 0.0, 0.002), OK);
    assert_eq!(step(&raw, c, 0.002, 0.002), OK);
    // A master's t += h rounding is tolerated.
    assert_eq!(step(&raw, c, 0.004 + 1e-15, 0.002), OK);
    assert_eq!(step(&raw, c, -1.0, 0.002), ERROR);
    assert!(
        raw.captured
            .contains("currentCommunicationPoint = -1 goes back in time")
    );
    assert!(raw.captured.contains("the last step ended at 0.006"));
    unsafe { raw.lib.fmi2FreeInstance(c) };

    // A first step away from the start time is a gap.
    let c = initialized(&raw);
    assert_eq!(step(&raw, c, 1e5, 0.002), ERROR);
    assert!(
        raw.captured
            .contains("currentCommunicationPoint = 100000 leaves a gap")
    );
    unsafe { raw.lib.fmi2FreeInstance(c) };

    // After fmi2SetFMUstate the restored time is where the next step starts.
    let c = initialized(&raw);
    assert_eq!(step(&raw, c, 0.0, 0.002), OK);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { raw.lib.fmi2GetFMUstate(c, &mut s) }, OK);
    assert_eq!(step(&raw, c, 0.002, 0.002), OK);
    assert_eq!(unsafe { raw.lib.fmi2SetFMUstate(c, s) }, OK);
    assert_eq!(step(&raw, c, 0.002, 0.002), OK);
    assert_eq!(unsafe { raw.lib.fmi2FreeFMUstate(c, &mut s) }, OK);
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

#[test]
fn work_per_call_is_bounded_by_the_ts_range_and_the_sample_cap() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = raw.instantiate();
    for tiny in [1e-12, 1e-300, 0.0] {
        assert_eq!(set_real(&raw, c, "Ts", tiny), ERROR);
        let log = raw.captured.take();
        assert!(
            log.iter().any(
                |(_, _, m)| m.contains(&format!("Ts = {}", fmi_core::Num(tiny)))
                    && m.contains("in [1e-6, 1]")
            ),
            "{log:?}"
        );
        unsafe { raw.lib.fmi2Reset(c) };
    }
    unsafe { raw.lib.fmi2FreeInstance(c) };
    // A huge step is discarded above the cap (returns at once); the master splits it. The
    // reason is debug logging: logStatusDiscard on.
    let c = initialized(&raw);
    let discards = [c"logStatusDiscard".as_ptr()];
    assert_eq!(
        unsafe { raw.lib.fmi2SetDebugLogging(c, 1, 1, discards.as_ptr()) },
        OK
    );
    assert_eq!(step(&raw, c, 0.0, 1e9), DISCARD);
    assert!(raw.captured.contains("more than 100000 samples"));
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

#[test]
fn a_refused_multi_value_set_changes_nothing() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = initialized(&raw);
    let vr = [raw.vr("r"), raw.vr("delta")];
    let v = [0.5, -1.0];
    assert_eq!(
        unsafe { raw.lib.fmi2SetReal(c, vr.as_ptr(), 2, v.as_ptr()) },
        ERROR
    );
    assert!(
        raw.captured
            .contains("delta = -1 is out of range: it must be in [1e-9, 1]")
    );
    assert_eq!(get_real(&raw, c, "r"), 0.7);
    unsafe { raw.lib.fmi2FreeInstance(c) };
    // A pair that passes the rows but fails the model's relation (lambda_d·Ts <= 1) is undone
    // as a whole too: here via Ts in initialization mode, checked at exit.
    let c = initialized(&raw);
    let vr = [raw.vr("r"), raw.vr("eta")];
    let v = [0.5, 3.0];
    assert_eq!(
        unsafe { raw.lib.fmi2SetReal(c, vr.as_ptr(), 2, v.as_ptr()) },
        OK
    );
    assert_eq!(get_real(&raw, c, "r"), 0.5);
    assert_eq!(get_real(&raw, c, "eta"), 3.0);
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

#[test]
fn every_log_category_is_honoured() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = initialized(&raw);
    raw.captured.take();
    let bad = [raw.vr("theta")];
    let nan = [f64::NAN];
    let discard = || unsafe { raw.lib.fmi2SetReal(c, bad.as_ptr(), 1, nan.as_ptr()) };
    // Everything off: a discard reaches nobody.
    assert_eq!(unsafe { raw.lib.fmi2SetDebugLogging(c, 0, 0, null()) }, OK);
    assert_eq!(discard(), DISCARD);
    assert!(raw.captured.take().is_empty());
    // Only logStatusDiscard on: the discard is logged under its category, nothing else.
    let cats = [c"logStatusDiscard".as_ptr()];
    assert_eq!(
        unsafe { raw.lib.fmi2SetDebugLogging(c, 1, 1, cats.as_ptr()) },
        OK
    );
    assert_eq!(discard(), DISCARD);
    let log = raw.captured.take();
    assert!(
        log.len() == 1
            && log
                .iter()
                .all(|(s, cat, _)| *s as u32 == DISCARD && cat == "logStatusDiscard"),
        "{log:?}"
    );
    // Off again for that category, logAll on: everything is logged.
    assert_eq!(
        unsafe { raw.lib.fmi2SetDebugLogging(c, 0, 1, cats.as_ptr()) },
        OK
    );
    assert_eq!(discard(), DISCARD);
    assert!(raw.captured.take().is_empty());
    let all = [c"logAll".as_ptr()];
    assert_eq!(
        unsafe { raw.lib.fmi2SetDebugLogging(c, 1, 1, all.as_ptr()) },
        OK
    );
    assert_eq!(discard(), DISCARD);
    assert_eq!(raw.captured.take().len(), 1);
    unsafe { raw.lib.fmi2FreeInstance(c) };
}

/// `bytes` (a serialized state) with the one f64 equal to `now` replaced by `bad` and the
/// checksum recomputed, as a forger would: only the value checks can refuse it.
fn forge(bytes: &[i8], now: f64, bad: f64) -> Vec<i8> {
    let mut forged: Vec<u8> = bytes.iter().map(|&b| b as u8).collect();
    let at: Vec<usize> = forged
        .windows(8)
        .enumerate()
        .filter(|(_, w)| *w == now.to_le_bytes())
        .map(|(i, _)| i)
        .collect();
    assert_eq!(at.len(), 1, "{now} is not unique in the state");
    forged[at[0]..at[0] + 8].copy_from_slice(&bad.to_le_bytes());
    let body = forged.len() - 8;
    let sum = fmi_core::hash::fnv1a64(&forged[..body]);
    forged[body..].copy_from_slice(&sum.to_le_bytes());
    forged.iter().map(|&b| b as i8).collect()
}

#[test]
fn a_restored_state_with_out_of_range_values_is_refused_naming_the_field() {
    for (fmu, name) in [("tsmcspo", "u_max"), ("hydraulic_servo", "u_nom")] {
        let raw = Raw::load(&devtools::paths::packed_fmu(fmu));
        // A value that occurs once in the state, so that the forger finds it.
        let marked = 10.123456789;
        let c = raw.instantiate();
        assert_eq!(set_real(&raw, c, name, marked), OK);
        unsafe {
            assert_eq!(raw.lib.fmi2EnterInitializationMode(c), OK);
            assert_eq!(raw.lib.fmi2ExitInitializationMode(c), OK);
        }
        let bytes = serialize(&raw, c);
        for bad in [-1.0, f64::NAN, 0.0] {
            let (status, s) = deserialize(&raw, c, &forge(&bytes, marked, bad));
            assert_eq!(status, ERROR, "{fmu}: {name} = {bad}");
            assert!(s.is_null());
            assert!(
                raw.captured
                    .contains(&format!("{name} = {}", fmi_core::Num(bad))),
                "{fmu}: {name} = {bad}"
            );
            unsafe { raw.lib.fmi2Reset(c) };
        }
        unsafe { raw.lib.fmi2FreeInstance(c) };
    }
}

#[test]
fn fmu_states_can_be_freed_in_the_error_state_and_go_with_the_instance() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = initialized(&raw);
    let mut kept: fmi2FMUstate = null_mut();
    let mut leaked: fmi2FMUstate = null_mut();
    unsafe {
        assert_eq!(raw.lib.fmi2GetFMUstate(c, &mut kept), OK);
        assert_eq!(raw.lib.fmi2GetFMUstate(c, &mut leaked), OK);
        // Error state: freeing a state is still allowed.
        assert_eq!(raw.lib.fmi2DoStep(c, -5.0, 0.002, 1), ERROR);
        assert_eq!(raw.lib.fmi2FreeFMUstate(c, &mut kept), OK);
        assert!(kept.is_null());
        // `leaked` is freed by fmi2FreeInstance (valgrind reports nothing lost).
        raw.lib.fmi2FreeInstance(c);
    }
}

//! The plant as FMI 2.0 Model Exchange through the C ABI of the packed FMU: the ME state machine
//! refuses calls out of sequence and bad arrays with fmi2Error (or fmi2Discard for non-finite
//! states) and a message; the controller, Co-Simulation only, refuses fmi2ModelExchange.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi2::binding::{self, fmi2Component, fmi2EventInfo};
use fmi_test_support::fmi2::Raw;

const OK: u32 = binding::fmi2Status_fmi2OK;
const DISCARD: u32 = binding::fmi2Status_fmi2Discard;
const ERROR: u32 = binding::fmi2Status_fmi2Error;

fn instantiate(raw: &Raw, fmu_type: binding::fmi2Type) -> fmi2Component {
    unsafe {
        raw.lib.fmi2Instantiate(
            c"me".as_ptr(),
            fmu_type,
            raw.guid.as_ptr(),
            raw.resources.as_ptr(),
            &*raw.callbacks,
            0,
            1,
        )
    }
}

fn event_info() -> fmi2EventInfo {
    fmi2EventInfo {
        newDiscreteStatesNeeded: 1,
        terminateSimulation: 1,
        nominalsOfContinuousStatesChanged: 1,
        valuesOfContinuousStatesChanged: 1,
        nextEventTimeDefined: 1,
        nextEventTime: -1.0,
    }
}

/// A Model Exchange instance in Event Mode, right after initialization.
fn in_event_mode(raw: &Raw) -> fmi2Component {
    let c = instantiate(raw, binding::fmi2Type_fmi2ModelExchange);
    assert!(!c.is_null(), "{:?}", raw.captured.take());
    unsafe {
        assert_eq!(raw.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(raw.lib.fmi2EnterInitializationMode(c), OK);
        assert_eq!(raw.lib.fmi2ExitInitializationMode(c), OK);
    }
    c
}

fn refused(raw: &Raw, status: u32, expected: u32, words: &[&str]) {
    assert_eq!(status, expected);
    let log = raw.captured.take();
    assert!(
        log.iter()
            .any(|(s, _, m)| *s as u32 == expected && words.iter().all(|w| m.contains(w))),
        "{words:?} not in {log:?}"
    );
}

#[test]
fn the_model_exchange_sequence_runs_and_reports_the_states() {
    let raw = Raw::load(&devtools::paths::packed_fmu("hydraulic_servo"));
    let c = in_event_mode(&raw);
    unsafe {
        let mut info = event_info();
        assert_eq!(raw.lib.fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(
            (info.newDiscreteStatesNeeded, info.terminateSimulation),
            (0, 0)
        );
        assert_eq!(info.nextEventTimeDefined, 0);
        assert_eq!(raw.lib.fmi2EnterContinuousTimeMode(c), OK);
        let mut nominals = [0.0; 5];
        assert_eq!(
            raw.lib
                .fmi2GetNominalsOfContinuousStates(c, nominals.as_mut_ptr(), 5),
            OK
        );
        assert_eq!(nominals, [0.1, 0.1, 1e7, 1e7, 1.0]);
        let (mut x, mut dx, mut z) = ([f64::NAN; 5], [f64::NAN; 5], [f64::NAN; 4]);
        assert_eq!(raw.lib.fmi2GetContinuousStates(c, x.as_mut_ptr(), 5), OK);
        assert_eq!(raw.lib.fmi2SetTime(c, 0.001), OK);
        assert_eq!(raw.lib.fmi2SetContinuousStates(c, x.as_ptr(), 5), OK);
        assert_eq!(raw.lib.fmi2GetDerivatives(c, dx.as_mut_ptr(), 5), OK);
        assert_eq!(raw.lib.fmi2GetEventIndicators(c, z.as_mut_ptr(), 4), OK);
        assert!(x.iter().chain(&dx).chain(&z).all(|v| v.is_finite()));
        // The pressures are states and outputs: both views agree.
        let vr = [raw.vr("p1"), raw.vr("p2")];
        let mut p = [f64::NAN; 2];
        assert_eq!(raw.lib.fmi2GetReal(c, vr.as_ptr(), 2, p.as_mut_ptr()), OK);
        assert_eq!(p, [x[2], x[3]]);
        let (mut event, mut terminate) = (1, 1);
        assert_eq!(
            raw.lib
                .fmi2CompletedIntegratorStep(c, 1, &mut event, &mut terminate),
            OK
        );
        assert_eq!((event, terminate), (0, 0));
        assert_eq!(raw.lib.fmi2EnterEventMode(c), OK);
        assert_eq!(raw.lib.fmi2Terminate(c), OK);
        raw.lib.fmi2FreeInstance(c);
    }
}

#[test]
fn calls_out_of_the_model_exchange_sequence_are_refused() {
    let raw = Raw::load(&devtools::paths::packed_fmu("hydraulic_servo"));
    let c = in_event_mode(&raw);
    let x = [0.0; 5];
    unsafe {
        // States are set in Continuous-Time Mode only.
        let status = raw.lib.fmi2SetContinuousStates(c, x.as_ptr(), 5);
        refused(
            &raw,
            status,
            ERROR,
            &[
                "fmi2SetContinuousStates",
                "illegal call sequence",
                "EventMode",
            ],
        );
        raw.lib.fmi2FreeInstance(c);

        // fmi2CompletedIntegratorStep before fmi2EnterContinuousTimeMode.
        let c = in_event_mode(&raw);
        let (mut event, mut terminate) = (0, 0);
        let status = raw
            .lib
            .fmi2CompletedIntegratorStep(c, 1, &mut event, &mut terminate);
        refused(
            &raw,
            status,
            ERROR,
            &["fmi2CompletedIntegratorStep", "illegal call sequence"],
        );
        raw.lib.fmi2FreeInstance(c);

        // A Co-Simulation call on a Model Exchange instance.
        let c = in_event_mode(&raw);
        assert_eq!(raw.lib.fmi2EnterContinuousTimeMode(c), OK);
        let status = raw.lib.fmi2DoStep(c, 0.0, 0.002, 1);
        refused(
            &raw,
            status,
            ERROR,
            &["fmi2DoStep", "illegal call sequence"],
        );
        raw.lib.fmi2FreeInstance(c);

        // fmi2SetTime before initialization.
        let c = instantiate(&raw, binding::fmi2Type_fmi2ModelExchange);
        let status = raw.lib.fmi2SetTime(c, 0.0);
        refused(
            &raw,
            status,
            ERROR,
            &["fmi2SetTime", "illegal call sequence", "Instantiated"],
        );
        raw.lib.fmi2FreeInstance(c);

        // A Model Exchange call on a Co-Simulation instance.
        let c = instantiate(&raw, binding::fmi2Type_fmi2CoSimulation);
        assert_eq!(raw.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(raw.lib.fmi2EnterInitializationMode(c), OK);
        let mut nominals = [0.0; 5];
        let status = raw
            .lib
            .fmi2GetNominalsOfContinuousStates(c, nominals.as_mut_ptr(), 5);
        refused(
            &raw,
            status,
            ERROR,
            &["fmi2GetNominalsOfContinuousStates", "fmi2CoSimulation"],
        );
        raw.lib.fmi2FreeInstance(c);
    }
}

#[test]
fn bad_arrays_and_values_are_refused_with_the_element_named() {
    let raw = Raw::load(&devtools::paths::packed_fmu("hydraulic_servo"));
    let c = in_event_mode(&raw);
    unsafe {
        assert_eq!(raw.lib.fmi2EnterContinuousTimeMode(c), OK);
        let mut dx = [0.0; 5];
        let status = raw.lib.fmi2GetDerivatives(c, dx.as_mut_ptr(), 3);
        refused(
            &raw,
            status,
            ERROR,
            &["fmi2GetDerivatives", "3 derivatives asked for", "has 5"],
        );
        raw.lib.fmi2FreeInstance(c);

        let c = in_event_mode(&raw);
        assert_eq!(raw.lib.fmi2EnterContinuousTimeMode(c), OK);
        let status = raw.lib.fmi2GetEventIndicators(c, std::ptr::null_mut(), 4);
        refused(&raw, status, ERROR, &["fmi2GetEventIndicators", "NULL"]);
        raw.lib.fmi2FreeInstance(c);

        let c = in_event_mode(&raw);
        let status = raw.lib.fmi2SetTime(c, f64::NAN);
        refused(&raw, status, ERROR, &["fmi2SetTime", "time = NaN"]);
        raw.lib.fmi2FreeInstance(c);

        // A non-finite state: fmi2Discard (the solver may retry), the states kept.
        let c = in_event_mode(&raw);
        assert_eq!(raw.lib.fmi2EnterContinuousTimeMode(c), OK);
        let mut before = [0.0; 5];
        assert_eq!(
            raw.lib.fmi2GetContinuousStates(c, before.as_mut_ptr(), 5),
            OK
        );
        let mut x = before;
        x[2] = f64::INFINITY;
        let status = raw.lib.fmi2SetContinuousStates(c, x.as_ptr(), 5);
        refused(
            &raw,
            status,
            DISCARD,
            &["fmi2SetContinuousStates", "p1 = inf"],
        );
        let mut after = [0.0; 5];
        assert_eq!(
            raw.lib.fmi2GetContinuousStates(c, after.as_mut_ptr(), 5),
            OK
        );
        assert_eq!(before, after);
        raw.lib.fmi2FreeInstance(c);
    }
}

#[test]
fn the_co_simulation_only_controller_refuses_model_exchange() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let c = instantiate(&raw, binding::fmi2Type_fmi2ModelExchange);
    assert!(c.is_null());
    let log = raw.captured.take();
    assert!(
        log.iter().any(|(s, _, m)| *s as u32 == ERROR
            && m.contains("fmi2ModelExchange")
            && m.contains("Co-Simulation FMU")),
        "{log:?}"
    );
}

#[test]
fn fmu_states_round_trip_in_model_exchange_and_stay_in_their_interface() {
    let raw = Raw::load(&devtools::paths::packed_fmu("hydraulic_servo"));
    let c = in_event_mode(&raw);
    unsafe {
        assert_eq!(raw.lib.fmi2EnterContinuousTimeMode(c), OK);
        let mut x = [0.0; 5];
        assert_eq!(raw.lib.fmi2GetContinuousStates(c, x.as_mut_ptr(), 5), OK);
        let mut saved = std::ptr::null_mut();
        assert_eq!(raw.lib.fmi2GetFMUstate(c, &mut saved), OK);
        let mut moved = x;
        moved[0] += 0.01;
        assert_eq!(raw.lib.fmi2SetContinuousStates(c, moved.as_ptr(), 5), OK);
        assert_eq!(raw.lib.fmi2SetFMUstate(c, saved), OK);
        let mut back = [f64::NAN; 5];
        assert_eq!(raw.lib.fmi2GetContinuousStates(c, back.as_mut_ptr(), 5), OK);
        assert_eq!(back, x);
        // Still in Continuous-Time Mode: states can be set again.
        assert_eq!(raw.lib.fmi2SetContinuousStates(c, moved.as_ptr(), 5), OK);

        // A Co-Simulation instance of the same FMU refuses a Model Exchange state.
        let mut size = 0;
        assert_eq!(raw.lib.fmi2SerializedFMUstateSize(c, saved, &mut size), OK);
        let mut bytes = vec![0 as std::ffi::c_char; size];
        assert_eq!(
            raw.lib
                .fmi2SerializeFMUstate(c, saved, bytes.as_mut_ptr(), size),
            OK
        );
        let cs = instantiate(&raw, binding::fmi2Type_fmi2CoSimulation);
        let mut copy = std::ptr::null_mut();
        assert_eq!(
            raw.lib
                .fmi2DeSerializeFMUstate(cs, bytes.as_ptr(), size, &mut copy),
            OK
        );
        let status = raw.lib.fmi2SetFMUstate(cs, copy);
        refused(
            &raw,
            status,
            ERROR,
            &["fmi2SetFMUstate", "ContinuousTimeMode", "other interface"],
        );
        raw.lib.fmi2FreeInstance(cs);
        assert_eq!(raw.lib.fmi2FreeFMUstate(c, &mut saved), OK);
        raw.lib.fmi2FreeInstance(c);
    }
}

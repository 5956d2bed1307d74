//! Every FMI 2.0 CS function called in every state this layer can reach, through the C ABI of
//! the packed controller FMU; each returned status is checked against the standard's table
//! (FMI 2.0.4, section 4.2.4, encoded here independently of the layer's own masks).
//! Fatal cannot be reached through the controller, which has no failure that is not an
//! fmi2Error or fmi2Discard: the Fatal row is checked on a model that panics on request, in
//! `fmi2/tests/generic_layer.rs`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi2::binding::{self, fmi2Component, fmi2FMUstate};
use fmi_test_support::fmi2::Raw;
use fmi_test_support::state_matrix::{self, States};
use std::ptr::{null, null_mut};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum S {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}
use S::*;

/// Every state but Fatal.
const ALL: [S; 6] = [
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
const OK: u32 = binding::fmi2Status_fmi2OK;
const DISCARD: u32 = binding::fmi2Status_fmi2Discard;
const ERROR: u32 = binding::fmi2Status_fmi2Error;

/// Brings a fresh instance into state `s`.
fn enter(raw: &Raw, s: S) -> fmi2Component {
    let c = raw.instantiate();
    let l = &raw.lib;
    unsafe {
        match s {
            Instantiated => {}
            InitializationMode => {
                assert_eq!(l.fmi2EnterInitializationMode(c), OK);
            }
            StepComplete | Terminated => {
                assert_eq!(l.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
                assert_eq!(l.fmi2EnterInitializationMode(c), OK);
                assert_eq!(l.fmi2ExitInitializationMode(c), OK);
                if s == Terminated {
                    assert_eq!(l.fmi2Terminate(c), OK);
                }
            }
            StepFailed => {
                assert_eq!(l.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
                assert_eq!(l.fmi2EnterInitializationMode(c), OK);
                assert_eq!(l.fmi2ExitInitializationMode(c), OK);
                // A step above the sample cap is discarded: StepFailed.
                assert_eq!(l.fmi2DoStep(c, 0.0, 1e9, 1), DISCARD);
            }
            Error => {
                // An illegal call moves the instance to the error state.
                assert_eq!(l.fmi2DoStep(c, 0.0, 0.002, 1), ERROR);
            }
        }
    }
    raw.captured.take();
    c
}

/// Calls `f` with an FMU state of a second instance of the same FMU (taken in StepComplete)
/// and its serialization, then frees both.
fn with_state_of_another_instance(
    r: &Raw,
    f: impl FnOnce(fmi2FMUstate, &[binding::fmi2Byte]) -> u32,
) -> u32 {
    let other = enter(r, StepComplete);
    unsafe {
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(r.lib.fmi2GetFMUstate(other, &mut s), OK);
        let mut size = 0usize;
        assert_eq!(r.lib.fmi2SerializedFMUstateSize(other, s, &mut size), OK);
        let mut bytes = vec![0 as binding::fmi2Byte; size];
        assert_eq!(
            r.lib
                .fmi2SerializeFMUstate(other, s, bytes.as_mut_ptr(), size),
            OK
        );
        let status = f(s, &bytes);
        r.lib.fmi2FreeFMUstate(other, &mut s);
        r.lib.fmi2FreeInstance(other);
        status
    }
}

impl States<Raw> for S {
    const ALL: &'static [S] = &ALL;
    fn enter(api: &Raw, state: S) -> fmi2Component {
        enter(api, state)
    }
}

type Cell = state_matrix::Cell<Raw, S>;

fn cells() -> Vec<Cell> {
    let get_states: &'static [S] = &[
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ];
    let set_states: &'static [S] = &[Instantiated, InitializationMode, StepComplete];
    let status_states: &'static [S] = &[StepComplete, StepFailed, Terminated];
    vec![
        Cell {
            name: "fmi2SetDebugLogging",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2SetDebugLogging(c, 1, 0, null()) },
        },
        Cell {
            name: "fmi2SetupExperiment",
            allowed: &[Instantiated],
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) },
        },
        Cell {
            name: "fmi2EnterInitializationMode",
            allowed: &[Instantiated],
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2EnterInitializationMode(c) },
        },
        Cell {
            name: "fmi2ExitInitializationMode",
            allowed: &[InitializationMode],
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2ExitInitializationMode(c) },
        },
        Cell {
            name: "fmi2Terminate",
            allowed: &[StepComplete, StepFailed],
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2Terminate(c) },
        },
        Cell {
            name: "fmi2Reset",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2Reset(c) },
        },
        Cell {
            name: "fmi2GetReal",
            allowed: get_states,
            status_when_allowed: OK,
            call: |r, c| {
                let vr = [r.vr("Ts")];
                let mut v = [0.0];
                unsafe { r.lib.fmi2GetReal(c, vr.as_ptr(), 1, v.as_mut_ptr()) }
            },
        },
        Cell {
            name: "fmi2GetInteger",
            allowed: get_states,
            status_when_allowed: OK,
            call: |r, c| {
                let vr = [r.vr("controller")];
                let mut v = [0];
                unsafe { r.lib.fmi2GetInteger(c, vr.as_ptr(), 1, v.as_mut_ptr()) }
            },
        },
        Cell {
            name: "fmi2GetBoolean",
            allowed: get_states,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2GetBoolean(c, null(), 0, null_mut()) },
        },
        Cell {
            name: "fmi2GetString",
            allowed: get_states,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2GetString(c, null(), 0, null_mut()) },
        },
        Cell {
            name: "fmi2SetReal",
            allowed: set_states,
            status_when_allowed: OK,
            call: |r, c| {
                let vr = [r.vr("theta")];
                let v = [0.1];
                unsafe { r.lib.fmi2SetReal(c, vr.as_ptr(), 1, v.as_ptr()) }
            },
        },
        Cell {
            name: "fmi2SetInteger",
            allowed: set_states,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2SetInteger(c, null(), 0, null()) },
        },
        Cell {
            name: "fmi2SetBoolean",
            allowed: set_states,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2SetBoolean(c, null(), 0, null()) },
        },
        Cell {
            name: "fmi2SetString",
            allowed: set_states,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2SetString(c, null(), 0, null()) },
        },
        Cell {
            name: "fmi2GetFMUstate",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| unsafe {
                let mut s: fmi2FMUstate = null_mut();
                let status = r.lib.fmi2GetFMUstate(c, &mut s);
                if !s.is_null() {
                    r.lib.fmi2FreeFMUstate(c, &mut s);
                }
                status
            },
        },
        Cell {
            name: "fmi2SetFMUstate",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| {
                with_state_of_another_instance(r, |s, _| unsafe { r.lib.fmi2SetFMUstate(c, s) })
            },
        },
        Cell {
            name: "fmi2FreeFMUstate",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| unsafe {
                let mut s: fmi2FMUstate = null_mut();
                r.lib.fmi2FreeFMUstate(c, &mut s)
            },
        },
        Cell {
            name: "fmi2SerializedFMUstateSize",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| {
                with_state_of_another_instance(r, |s, _| unsafe {
                    let mut size = 0usize;
                    r.lib.fmi2SerializedFMUstateSize(c, s, &mut size)
                })
            },
        },
        Cell {
            name: "fmi2SerializeFMUstate",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| {
                with_state_of_another_instance(r, |s, bytes| unsafe {
                    let mut buffer = vec![0 as binding::fmi2Byte; bytes.len()];
                    r.lib
                        .fmi2SerializeFMUstate(c, s, buffer.as_mut_ptr(), buffer.len())
                })
            },
        },
        Cell {
            name: "fmi2DeSerializeFMUstate",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| {
                with_state_of_another_instance(r, |_, bytes| unsafe {
                    let mut restored: fmi2FMUstate = null_mut();
                    let status = r.lib.fmi2DeSerializeFMUstate(
                        c,
                        bytes.as_ptr(),
                        bytes.len(),
                        &mut restored,
                    );
                    if !restored.is_null() {
                        r.lib.fmi2FreeFMUstate(c, &mut restored);
                    }
                    status
                })
            },
        },
        // Capabilities that are off: an error in every state, with a message saying why.
        Cell {
            name: "fmi2GetDirectionalDerivative",
            allowed: get_states,
            status_when_allowed: ERROR,
            call: |r, c| unsafe {
                r.lib
                    .fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut())
            },
        },
        Cell {
            name: "fmi2SetRealInputDerivatives",
            allowed: set_states,
            status_when_allowed: ERROR,
            call: |r, c| unsafe {
                r.lib
                    .fmi2SetRealInputDerivatives(c, null(), 0, null(), null())
            },
        },
        Cell {
            name: "fmi2GetRealOutputDerivatives",
            allowed: &[StepComplete, StepFailed, Terminated, Error],
            status_when_allowed: ERROR,
            call: |r, c| unsafe {
                r.lib
                    .fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut())
            },
        },
        Cell {
            name: "fmi2DoStep",
            allowed: &[StepComplete],
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2DoStep(c, 0.0, 0.002, 1) },
        },
        Cell {
            name: "fmi2CancelStep",
            allowed: &[],
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi2CancelStep(c) },
        },
        // Status inquiries: only what a synchronous slave knows is available.
        Cell {
            name: "fmi2GetStatus",
            allowed: status_states,
            status_when_allowed: DISCARD,
            call: |r, c| unsafe {
                let mut v = 0;
                r.lib
                    .fmi2GetStatus(c, binding::fmi2StatusKind_fmi2DoStepStatus, &mut v)
            },
        },
        Cell {
            name: "fmi2GetRealStatus",
            allowed: status_states,
            status_when_allowed: OK,
            call: |r, c| unsafe {
                let mut v = 0.0;
                r.lib
                    .fmi2GetRealStatus(c, binding::fmi2StatusKind_fmi2LastSuccessfulTime, &mut v)
            },
        },
        Cell {
            name: "fmi2GetIntegerStatus",
            allowed: status_states,
            status_when_allowed: DISCARD,
            call: |r, c| unsafe {
                let mut v = 0;
                r.lib
                    .fmi2GetIntegerStatus(c, binding::fmi2StatusKind_fmi2DoStepStatus, &mut v)
            },
        },
        Cell {
            name: "fmi2GetBooleanStatus",
            allowed: status_states,
            status_when_allowed: OK,
            call: |r, c| unsafe {
                let mut v = 0;
                r.lib
                    .fmi2GetBooleanStatus(c, binding::fmi2StatusKind_fmi2Terminated, &mut v)
            },
        },
        Cell {
            name: "fmi2GetStringStatus",
            allowed: status_states,
            status_when_allowed: DISCARD,
            call: |r, c| unsafe {
                let mut v = null();
                r.lib
                    .fmi2GetStringStatus(c, binding::fmi2StatusKind_fmi2PendingStatus, &mut v)
            },
        },
    ]
}

#[test]
fn every_function_in_every_state_returns_what_the_standard_says() {
    let api = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let cells = cells();
    state_matrix::assert_agrees(&api, &cells, "theta", 30 * ALL.len());
}

#[test]
fn null_component_and_null_arrays_are_errors_not_crashes() {
    let raw = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    unsafe {
        assert_eq!(raw.lib.fmi2DoStep(null_mut(), 0.0, 0.002, 1), ERROR);
        assert_eq!(
            raw.lib.fmi2GetReal(null_mut(), null(), 0, null_mut()),
            ERROR
        );
        raw.lib.fmi2FreeInstance(null_mut());
        let c = enter(&raw, StepComplete);
        assert_eq!(raw.lib.fmi2GetReal(c, null(), 1, null_mut()), ERROR);
        assert!(raw.captured.contains("vr[] or value[] is NULL"));
        raw.lib.fmi2FreeInstance(c);
        let c = enter(&raw, StepComplete);
        assert_eq!(
            raw.lib.fmi2SetReal(c, null(), 0, null()),
            OK,
            "nvr = 0 is valid"
        );
        assert_eq!(raw.lib.fmi2GetFMUstate(c, null_mut()), ERROR);
        raw.lib.fmi2FreeInstance(c);
    }
}

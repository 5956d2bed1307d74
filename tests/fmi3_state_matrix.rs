//! Every FMI 3.0 function of a Co-Simulation instance called in every state the instance can
//! reach, through the C ABI of the packed controller FMU; each returned status is checked
//! against the standard's table (FMI 3.0, the Co-Simulation state machine without Event Mode,
//! encoded here independently of the layer's own masks), as `state_matrix.rs` does for FMI 2.0.
//! Fatal cannot be reached through the controller: the Fatal row is checked on a model that
//! panics on request, in `fmi2/tests/generic_layer.rs`, through the core both layers share.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi3::binding::{fmi3FMUState, fmi3Instance, fmi3Status};
use fmi_test_support::fmi3::{DISCARD, ERROR, OK, Raw3};
use fmi_test_support::state_matrix::{self, States};
use std::ptr::{null, null_mut};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum S {
    Instantiated,
    InitializationMode,
    StepMode,
    /// Step Mode after a step returned fmi3Discard with terminateSimulation.
    StepDiscarded,
    Terminated,
    Error,
}
use S::*;

/// Every state but Fatal.
const ALL: [S; 6] = [
    Instantiated,
    InitializationMode,
    StepMode,
    StepDiscarded,
    Terminated,
    Error,
];
const GET: &[S] = &[
    InitializationMode,
    StepMode,
    StepDiscarded,
    Terminated,
    Error,
];
const SET: &[S] = &[Instantiated, InitializationMode, StepMode];

/// Brings a fresh instance into state `s`.
fn enter(raw: &Raw3, s: S) -> fmi3Instance {
    let c = raw.instantiate();
    let l = &raw.lib;
    unsafe {
        match s {
            Instantiated => {}
            InitializationMode => {
                assert_eq!(
                    l.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                    OK
                );
            }
            StepMode | Terminated | StepDiscarded => {
                assert_eq!(
                    l.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                    OK
                );
                assert_eq!(l.fmi3ExitInitializationMode(c), OK);
                if s == Terminated {
                    assert_eq!(l.fmi3Terminate(c), OK);
                }
                if s == StepDiscarded {
                    // A step above the sample cap is discarded, and the importer asked to stop.
                    assert_eq!(raw.step(c, 0.0, 1e9).0, DISCARD);
                }
            }
            Error => {
                // An illegal call moves the instance to the error state.
                assert_eq!(raw.step(c, 0.0, 0.002).0, ERROR);
            }
        }
    }
    raw.captured.take();
    c
}

/// Calls `f` with an FMU state of a second instance of the same FMU (taken in Step Mode) and
/// its serialization, then frees both.
fn with_state_of_another_instance(
    r: &Raw3,
    f: impl FnOnce(fmi3FMUState, &[u8]) -> fmi3Status,
) -> fmi3Status {
    let other = enter(r, StepMode);
    unsafe {
        let mut s: fmi3FMUState = null_mut();
        assert_eq!(r.lib.fmi3GetFMUState(other, &mut s), OK);
        let mut size = 0usize;
        assert_eq!(r.lib.fmi3SerializedFMUStateSize(other, s, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            r.lib
                .fmi3SerializeFMUState(other, s, bytes.as_mut_ptr(), size),
            OK
        );
        let status = f(s, &bytes);
        r.lib.fmi3FreeFMUState(other, &mut s);
        r.lib.fmi3FreeInstance(other);
        status
    }
}

impl States<Raw3> for S {
    const ALL: &'static [S] = &ALL;
    fn enter(api: &Raw3, state: S) -> fmi3Instance {
        enter(api, state)
    }
}

type Cell = state_matrix::Cell<Raw3, S>;

fn cells() -> Vec<Cell> {
    vec![
        Cell {
            name: "fmi3SetDebugLogging",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3SetDebugLogging(c, true, 0, null()) },
        },
        Cell {
            name: "fmi3EnterInitializationMode",
            allowed: &[Instantiated],
            status_when_allowed: OK,
            call: |r, c| unsafe {
                r.lib
                    .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
            },
        },
        Cell {
            name: "fmi3ExitInitializationMode",
            allowed: &[InitializationMode],
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3ExitInitializationMode(c) },
        },
        Cell {
            name: "fmi3Terminate",
            allowed: &[StepMode, StepDiscarded],
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3Terminate(c) },
        },
        Cell {
            name: "fmi3Reset",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3Reset(c) },
        },
        Cell {
            name: "fmi3GetFloat64",
            allowed: GET,
            status_when_allowed: OK,
            call: |r, c| {
                let vr = [r.vr("Ts")];
                let mut v = [0.0];
                unsafe { r.lib.fmi3GetFloat64(c, vr.as_ptr(), 1, v.as_mut_ptr(), 1) }
            },
        },
        Cell {
            name: "fmi3GetInt64",
            allowed: GET,
            status_when_allowed: OK,
            call: |r, c| {
                let vr = [r.vr("controller")];
                let mut v = [0];
                unsafe { r.lib.fmi3GetInt64(c, vr.as_ptr(), 1, v.as_mut_ptr(), 1) }
            },
        },
        Cell {
            name: "fmi3GetInt32",
            allowed: GET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3GetInt32(c, null(), 0, null_mut(), 0) },
        },
        Cell {
            name: "fmi3GetBoolean",
            allowed: GET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3GetBoolean(c, null(), 0, null_mut(), 0) },
        },
        Cell {
            name: "fmi3GetFloat32",
            allowed: GET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3GetFloat32(c, null(), 0, null_mut(), 0) },
        },
        Cell {
            name: "fmi3GetString",
            allowed: GET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3GetString(c, null(), 0, null_mut(), 0) },
        },
        Cell {
            name: "fmi3GetBinary",
            allowed: GET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3GetBinary(c, null(), 0, null_mut(), null_mut(), 0) },
        },
        Cell {
            name: "fmi3SetFloat64",
            allowed: SET,
            status_when_allowed: OK,
            call: |r, c| {
                let vr = [r.vr("theta")];
                let v = [0.1];
                unsafe { r.lib.fmi3SetFloat64(c, vr.as_ptr(), 1, v.as_ptr(), 1) }
            },
        },
        Cell {
            name: "fmi3SetInt64",
            allowed: SET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3SetInt64(c, null(), 0, null(), 0) },
        },
        Cell {
            name: "fmi3SetInt32",
            allowed: SET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3SetInt32(c, null(), 0, null(), 0) },
        },
        Cell {
            name: "fmi3SetBoolean",
            allowed: SET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3SetBoolean(c, null(), 0, null(), 0) },
        },
        Cell {
            name: "fmi3SetFloat32",
            allowed: SET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3SetFloat32(c, null(), 0, null(), 0) },
        },
        Cell {
            name: "fmi3SetString",
            allowed: SET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3SetString(c, null(), 0, null(), 0) },
        },
        Cell {
            name: "fmi3SetBinary",
            allowed: SET,
            status_when_allowed: OK,
            call: |r, c| unsafe { r.lib.fmi3SetBinary(c, null(), 0, null(), null(), 0) },
        },
        Cell {
            name: "fmi3GetFMUState",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| unsafe {
                let mut s: fmi3FMUState = null_mut();
                let status = r.lib.fmi3GetFMUState(c, &mut s);
                if !s.is_null() {
                    r.lib.fmi3FreeFMUState(c, &mut s);
                }
                status
            },
        },
        Cell {
            name: "fmi3SetFMUState",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| {
                with_state_of_another_instance(r, |s, _| unsafe { r.lib.fmi3SetFMUState(c, s) })
            },
        },
        Cell {
            name: "fmi3FreeFMUState",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| unsafe {
                let mut s: fmi3FMUState = null_mut();
                r.lib.fmi3FreeFMUState(c, &mut s)
            },
        },
        Cell {
            name: "fmi3SerializedFMUStateSize",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| {
                with_state_of_another_instance(r, |s, _| unsafe {
                    let mut size = 0usize;
                    r.lib.fmi3SerializedFMUStateSize(c, s, &mut size)
                })
            },
        },
        Cell {
            name: "fmi3SerializeFMUState",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| {
                with_state_of_another_instance(r, |s, bytes| unsafe {
                    let mut buffer = vec![0u8; bytes.len()];
                    r.lib
                        .fmi3SerializeFMUState(c, s, buffer.as_mut_ptr(), buffer.len())
                })
            },
        },
        Cell {
            name: "fmi3DeserializeFMUState",
            allowed: &ALL,
            status_when_allowed: OK,
            call: |r, c| {
                with_state_of_another_instance(r, |_, bytes| unsafe {
                    let mut restored: fmi3FMUState = null_mut();
                    let status = r.lib.fmi3DeserializeFMUState(
                        c,
                        bytes.as_ptr(),
                        bytes.len(),
                        &mut restored,
                    );
                    if !restored.is_null() {
                        r.lib.fmi3FreeFMUState(c, &mut restored);
                    }
                    status
                })
            },
        },
        Cell {
            name: "fmi3DoStep",
            allowed: &[StepMode],
            status_when_allowed: OK,
            call: |r, c| r.step(c, 0.0, 0.002).0,
        },
        // Capabilities and modes the FMU declares absent: an error in every state, with a
        // message saying why.
        Cell {
            name: "fmi3GetDirectionalDerivative",
            allowed: &ALL,
            status_when_allowed: ERROR,
            call: |r, c| unsafe {
                r.lib.fmi3GetDirectionalDerivative(
                    c,
                    null(),
                    0,
                    null(),
                    0,
                    null(),
                    0,
                    null_mut(),
                    0,
                )
            },
        },
        Cell {
            name: "fmi3GetOutputDerivatives",
            allowed: &ALL,
            status_when_allowed: ERROR,
            call: |r, c| unsafe {
                r.lib
                    .fmi3GetOutputDerivatives(c, null(), 0, null(), null_mut(), 0)
            },
        },
        Cell {
            name: "fmi3EnterConfigurationMode",
            allowed: &ALL,
            status_when_allowed: ERROR,
            call: |r, c| unsafe { r.lib.fmi3EnterConfigurationMode(c) },
        },
        Cell {
            name: "fmi3EnterStepMode",
            allowed: &ALL,
            status_when_allowed: ERROR,
            call: |r, c| unsafe { r.lib.fmi3EnterStepMode(c) },
        },
        Cell {
            name: "fmi3EnterEventMode",
            allowed: &ALL,
            status_when_allowed: ERROR,
            call: |r, c| unsafe { r.lib.fmi3EnterEventMode(c) },
        },
        Cell {
            name: "fmi3SetTime",
            allowed: &ALL,
            status_when_allowed: ERROR,
            call: |r, c| unsafe { r.lib.fmi3SetTime(c, 0.0) },
        },
    ]
}

#[test]
fn every_function_in_every_state_returns_what_the_standard_says() {
    let api = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let cells = cells();
    state_matrix::assert_agrees(&api, &cells, "theta", cells.len() * ALL.len());
}

#[test]
fn null_instance_and_null_arrays_are_errors_not_crashes() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    unsafe {
        assert_eq!(raw.step(null_mut(), 0.0, 0.002).0, ERROR);
        assert_eq!(
            raw.lib.fmi3GetFloat64(null_mut(), null(), 0, null_mut(), 0),
            ERROR
        );
        raw.lib.fmi3FreeInstance(null_mut());
        let c = enter(&raw, StepMode);
        assert_eq!(raw.lib.fmi3GetFloat64(c, null(), 1, null_mut(), 1), ERROR);
        assert!(
            raw.captured
                .contains("valueReferences[] or values[] is NULL")
        );
        raw.lib.fmi3FreeInstance(c);
        let c = enter(&raw, StepMode);
        assert_eq!(
            raw.lib.fmi3SetFloat64(c, null(), 0, null(), 0),
            OK,
            "nValueReferences = 0 is valid"
        );
        assert_eq!(raw.lib.fmi3GetFMUState(c, null_mut()), ERROR);
        raw.lib.fmi3FreeInstance(c);
    }
}

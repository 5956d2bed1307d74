//! The rules both FMI layers share, written once: each script of calls (misuse, bad input,
//! state round trips, reset) runs through the FMI 2.0 and the FMI 3.0 C API of the same packed
//! FMU, and every call must give the same status, the same value and the same message (up to
//! the standard's function names), bit for bit.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi2::binding::{fmi2Component, fmi2FMUstate};
use fmi::fmi3::binding::{fmi3FMUState, fmi3Instance};
use fmi_test_support::fmi2::Raw;
use fmi_test_support::fmi3::Raw3;
use std::ptr::null_mut;

/// One call of a script, in terms both standards have.
#[derive(Clone, Copy, Debug)]
enum Op {
    Instantiate,
    EnterInitialization,
    ExitInitialization,
    SetReal(&'static str, f64),
    /// An Integer: fmi2SetInteger / fmi3SetInt32.
    SetInteger(&'static str, i32),
    GetReal(&'static str),
    Step(f64, f64),
    Terminate,
    Reset,
    /// Saves the state with Get/SetFMUState round trip through serialization, into slot 0.
    SaveSerialized,
    /// Restores slot 0 (deserialized from bytes) into the instance.
    RestoreSerialized,
    /// Deserializes the saved bytes cut to this many bytes (must be refused).
    RestoreTruncated(usize),
    /// Deserializes the saved bytes with one byte flipped (must be refused).
    RestoreCorrupted(usize),
}

/// What one call gave: status, value (bits) for gets, and the normalized messages.
type Outcome = (u32, Option<u64>, Vec<String>);

/// FMI 3.0 names to the FMI 2.0 ones, so that the messages compare.
fn normalize(message: &str) -> String {
    message
        .replace("fmi3InstantiateCoSimulation", "fmi2Instantiate")
        .replace("fmi3GetFloat64", "fmi2GetReal")
        .replace("fmi3SetFloat64", "fmi2SetReal")
        .replace("fmi3SetInt64", "fmi2SetInteger")
        .replace("fmi3SetInt32", "fmi2SetInteger")
        .replace("fmi3DeserializeFMUState", "fmi2DeSerializeFMUstate")
        .replace("FMUState", "FMUstate")
        .replace("fmi3", "fmi2")
        .replace("StepMode", "StepComplete")
        .replace("StepDiscarded", "StepFailed")
        // FMI 3.0's logger has no instance-name argument, so the message names the instance.
        .replace("instantiated test", "instantiated")
}

trait Layer {
    fn call(&mut self, op: Op) -> Outcome;
}

struct Two {
    raw: Raw,
    c: fmi2Component,
    saved: Vec<i8>,
}

impl Two {
    fn messages(&self) -> Vec<String> {
        self.raw
            .captured
            .take()
            .into_iter()
            .map(|(_, _, m)| normalize(&m))
            .collect()
    }
    fn deserialize(&self, bytes: &[i8]) -> u32 {
        unsafe {
            let mut s: fmi2FMUstate = null_mut();
            let status =
                self.raw
                    .lib
                    .fmi2DeSerializeFMUstate(self.c, bytes.as_ptr(), bytes.len(), &mut s);
            if status == 0 {
                assert_eq!(self.raw.lib.fmi2SetFMUstate(self.c, s), 0);
                self.raw.lib.fmi2FreeFMUstate(self.c, &mut s);
            }
            status
        }
    }
}

impl Layer for Two {
    fn call(&mut self, op: Op) -> Outcome {
        let lib = &self.raw.lib;
        let c = self.c;
        let mut value = None;
        let status = unsafe {
            match op {
                Op::Instantiate => {
                    // loggingOn, as the FMI 3.0 side: both then log every category.
                    self.c = self.raw.instantiate_logging(true);
                    0
                }
                Op::EnterInitialization => {
                    assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
                    lib.fmi2EnterInitializationMode(c)
                }
                Op::ExitInitialization => lib.fmi2ExitInitializationMode(c),
                Op::SetReal(name, x) => lib.fmi2SetReal(c, &self.raw.vr(name), 1, &x),
                Op::SetInteger(name, x) => lib.fmi2SetInteger(c, &self.raw.vr(name), 1, &x),
                Op::GetReal(name) => {
                    let mut x = f64::NAN;
                    let status = lib.fmi2GetReal(c, &self.raw.vr(name), 1, &mut x);
                    value = Some(x.to_bits());
                    status
                }
                Op::Step(t, h) => lib.fmi2DoStep(c, t, h, 1),
                Op::Terminate => lib.fmi2Terminate(c),
                Op::Reset => lib.fmi2Reset(c),
                Op::SaveSerialized => {
                    let mut s: fmi2FMUstate = null_mut();
                    assert_eq!(lib.fmi2GetFMUstate(c, &mut s), 0);
                    let mut size = 0;
                    assert_eq!(lib.fmi2SerializedFMUstateSize(c, s, &mut size), 0);
                    self.saved = vec![0; size];
                    let status = lib.fmi2SerializeFMUstate(c, s, self.saved.as_mut_ptr(), size);
                    lib.fmi2FreeFMUstate(c, &mut s);
                    status
                }
                Op::RestoreSerialized => self.deserialize(&self.saved.clone()),
                Op::RestoreTruncated(n) => self.deserialize(&self.saved[..n]),
                Op::RestoreCorrupted(i) => {
                    let mut bytes = self.saved.clone();
                    bytes[i] ^= 0x10;
                    self.deserialize(&bytes)
                }
            }
        };
        (status as u32, value, self.messages())
    }
}

struct Three {
    raw: Raw3,
    c: fmi3Instance,
    saved: Vec<u8>,
}

impl Three {
    fn messages(&self) -> Vec<String> {
        self.raw
            .captured
            .take()
            .into_iter()
            .map(|(_, _, m)| normalize(&m))
            .collect()
    }
    fn deserialize(&self, bytes: &[u8]) -> u32 {
        unsafe {
            let mut s: fmi3FMUState = null_mut();
            let status =
                self.raw
                    .lib
                    .fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut s);
            if status == 0 {
                assert_eq!(self.raw.lib.fmi3SetFMUState(self.c, s), 0);
                self.raw.lib.fmi3FreeFMUState(self.c, &mut s);
            }
            status
        }
    }
}

impl Layer for Three {
    fn call(&mut self, op: Op) -> Outcome {
        let lib = &self.raw.lib;
        let c = self.c;
        let mut value = None;
        let status = unsafe {
            match op {
                Op::Instantiate => {
                    self.c = self.raw.instantiate();
                    0
                }
                Op::EnterInitialization => {
                    lib.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
                }
                Op::ExitInitialization => lib.fmi3ExitInitializationMode(c),
                Op::SetReal(name, x) => self.raw.set_f64(c, name, x),
                Op::SetInteger(name, x) => lib.fmi3SetInt32(c, &self.raw.vr(name), 1, &x, 1),
                Op::GetReal(name) => {
                    let mut x = f64::NAN;
                    let status = lib.fmi3GetFloat64(c, &self.raw.vr(name), 1, &mut x, 1);
                    value = Some(x.to_bits());
                    status
                }
                Op::Step(t, h) => self.raw.step(c, t, h).0,
                Op::Terminate => lib.fmi3Terminate(c),
                Op::Reset => lib.fmi3Reset(c),
                Op::SaveSerialized => {
                    let mut s: fmi3FMUState = null_mut();
                    assert_eq!(lib.fmi3GetFMUState(c, &mut s), 0);
                    let mut size = 0;
                    assert_eq!(lib.fmi3SerializedFMUStateSize(c, s, &mut size), 0);
                    self.saved = vec![0; size];
                    let status = lib.fmi3SerializeFMUState(c, s, self.saved.as_mut_ptr(), size);
                    lib.fmi3FreeFMUState(c, &mut s);
                    status
                }
                Op::RestoreSerialized => self.deserialize(&self.saved.clone()),
                Op::RestoreTruncated(n) => self.deserialize(&self.saved[..n]),
                Op::RestoreCorrupted(i) => {
                    let mut bytes = self.saved.clone();
                    bytes[i] ^= 0x10;
                    self.deserialize(&bytes)
                }
            }
        };
        (status as u32, value, self.messages())
    }
}

/// Runs `script` through both layers of FMU `name` and requires identical outcomes; returns
/// them for the script's own expectations.
fn both(name: &str, script: &[Op]) -> Vec<Outcome> {
    let mut two = Two {
        raw: Raw::load(&devtools::paths::packed_fmu(name)),
        c: null_mut(),
        saved: Vec::new(),
    };
    let mut three = Three {
        raw: Raw3::load(&devtools::paths::packed_fmu3(name)),
        c: null_mut(),
        saved: Vec::new(),
    };
    let mut outcomes = Vec::new();
    for (i, op) in script.iter().enumerate() {
        let a = two.call(*op);
        let b = three.call(*op);
        assert_eq!(
            a, b,
            "{name}: call {i} {op:?}: FMI 2.0 gave {a:?}, FMI 3.0 gave {b:?}"
        );
        outcomes.push(a);
    }
    unsafe {
        two.raw.lib.fmi2FreeInstance(two.c);
        three.raw.lib.fmi3FreeInstance(three.c);
    }
    outcomes
}

const OK: u32 = 0;
const DISCARD: u32 = 2;
const ERROR: u32 = 3;

fn status_of(outcomes: &[Outcome]) -> Vec<u32> {
    outcomes.iter().map(|o| o.0).collect()
}

fn said(outcome: &Outcome, text: &str) -> bool {
    outcome.2.iter().any(|m| m.contains(text))
}

#[test]
fn set_rules_are_the_same_in_both_standards() {
    use Op::*;
    let o = both(
        "tsmcspo",
        &[
            Instantiate,
            SetReal("u", 1.0),
            Reset,
            SetReal("lambda_d", 20.0),
            EnterInitialization,
            ExitInitialization,
            GetReal("lambda_d"),
            SetReal("lambda_d", 10.0),
            Reset,
            EnterInitialization,
            ExitInitialization,
            SetReal("theta", 0.25),
            GetReal("theta"),
            SetReal("J1", 4.0),
            GetReal("J1"),
        ],
    );
    assert_eq!(o[1].0, ERROR);
    assert!(said(&o[1], "cannot set u"), "{:?}", o[1]);
    assert_eq!(o[6].1, Some(20f64.to_bits()));
    assert_eq!(o[7].0, ERROR);
    assert!(said(&o[7], "cannot set lambda_d"));
    assert_eq!(o[12].1, Some(0.25f64.to_bits()));
    assert_eq!(o[14].1, Some(4f64.to_bits()));
}

#[test]
fn bad_values_are_refused_alike_with_the_variable_and_the_value_named() {
    use Op::*;
    let o = both(
        "tsmcspo",
        &[
            Instantiate,
            SetInteger("controller", 0),
            Reset,
            SetInteger("controller", 5),
            Reset,
            EnterInitialization,
            ExitInitialization,
            SetReal("theta", 0.1),
            SetReal("theta", f64::NAN),
            SetReal("theta", f64::INFINITY),
            GetReal("theta"),
            Step(0.0, 0.002),
            GetReal("u"),
            Step(0.002, 0.0),
        ],
    );
    assert!(said(&o[1], "controller = 0 is not one of its values"));
    assert!(said(&o[3], "controller = 5 is not one of its values"));
    assert_eq!(o[8].0, DISCARD);
    assert!(said(&o[8], "theta = NaN"));
    assert!(said(&o[9], "theta = inf"));
    assert_eq!(o[10].1, Some(0.1f64.to_bits()));
    assert_eq!(o[11].0, OK);
    assert!(f64::from_bits(o[12].1.unwrap()).is_finite());
    assert_eq!(o[13].0, ERROR);
    assert!(said(&o[13], "communicationStepSize = 0"));
}

#[test]
fn plant_parameters_are_checked_alike() {
    use Op::*;
    let o = both(
        "hydraulic_servo",
        &[
            Instantiate,
            SetReal("beta_e", -1.0),
            Reset,
            Reset,
            SetInteger("n_steps", 1),
            Reset,
            EnterInitialization,
            ExitInitialization,
            SetReal("u", 2.0),
            Step(0.0, 0.01),
            GetReal("theta"),
            GetReal("p1"),
        ],
    );
    // The table's range refuses the value at once, in both standards.
    assert_eq!(o[1].0, ERROR);
    assert!(said(&o[1], "beta_e = -1"), "{:?}", o[1]);
    assert_eq!(o[4].0, ERROR);
    assert!(said(&o[4], "cannot set n_steps"), "{:?}", o[4]);
    assert_eq!(status_of(&o)[5..], [OK; 7]);
}

#[test]
fn illegal_call_sequences_are_refused_alike() {
    use Op::*;
    let o = both(
        "tsmcspo",
        &[
            Instantiate,
            Step(0.0, 0.002),
            Reset,
            ExitInitialization,
            Reset,
            EnterInitialization,
            Terminate,
            Reset,
            EnterInitialization,
            ExitInitialization,
            Terminate,
            Step(0.0, 0.002),
            Reset,
        ],
    );
    for i in [1, 3, 6, 11] {
        assert_eq!(o[i].0, ERROR, "call {i}");
        assert!(said(&o[i], "illegal call sequence"), "call {i}: {:?}", o[i]);
    }
    assert_eq!(o[10].0, OK);
    assert_eq!(o[12].0, OK);
}

/// A step must start where the last one ended: a gap, a step back in time and a non-finite or
/// empty step are refused alike, with both times named.
#[test]
fn steps_start_where_the_last_one_ended_in_both_standards() {
    use Op::*;
    for fmu in devtools::paths::PACKED_FMUS {
        let o = both(
            fmu,
            &[
                Instantiate,
                EnterInitialization,
                ExitInitialization,
                Step(0.002, 0.002),
                Step(0.0, 0.002),
                Step(0.0, 0.0),
                Step(0.0, f64::NAN),
                Reset,
                EnterInitialization,
                ExitInitialization,
                Step(0.0, 0.002),
                Step(0.003, 0.002),
                Step(0.0, 0.002),
            ],
        );
        assert_eq!(
            o[3].0, ERROR,
            "{fmu}: a first step away from the start time"
        );
        assert!(
            said(&o[3], "leaves a gap: the last step ended at 0"),
            "{:?}",
            o[3]
        );
        for i in [4, 5, 6] {
            assert_eq!(o[i].0, ERROR, "{fmu}: call {i} after an error");
        }
        assert_eq!(o[10].0, OK, "{fmu}");
        assert_eq!(o[11].0, ERROR, "{fmu}");
        assert!(
            said(
                &o[11],
                "currentCommunicationPoint = 0.003 leaves a gap: the last step ended at 0.002"
            ),
            "{:?}",
            o[11]
        );
    }
    let o = both(
        "tsmcspo",
        &[
            Instantiate,
            EnterInitialization,
            ExitInitialization,
            Step(0.0, 0.002),
            Step(0.002, 0.002),
            SaveSerialized,
            Step(0.004, 0.002),
            RestoreSerialized,
            Step(0.006, 0.002),
            Reset,
            EnterInitialization,
            ExitInitialization,
            Step(0.0, 0.002),
            Step(0.0, 0.002),
        ],
    );
    assert_eq!(
        o[8].0, ERROR,
        "after restoring the state of t = 0.004, t = 0.006 leaves a gap"
    );
    assert!(said(&o[8], "the last step ended at 0.004"), "{:?}", o[8]);
    assert_eq!(o[12].0, OK);
    assert_eq!(o[13].0, ERROR, "a repeated step goes back in time");
    assert!(said(&o[13], "goes back in time"), "{:?}", o[13]);
}

#[test]
fn serialized_states_continue_bit_for_bit_and_bad_buffers_are_refused_alike() {
    use Op::*;
    let mut script = vec![Instantiate, EnterInitialization, ExitInitialization];
    for k in 0..20 {
        script.push(SetReal("theta", 1e-3 * k as f64));
        script.push(Step(0.002 * k as f64, 0.002));
    }
    script.push(SaveSerialized);
    let continue_from = |script: &mut Vec<Op>| {
        for k in 20..40 {
            script.push(SetReal("theta", 1e-3 * k as f64));
            script.push(Step(0.002 * k as f64, 0.002));
            script.push(GetReal("u"));
        }
    };
    continue_from(&mut script);
    let first_run = script.len();
    script.push(Reset);
    script.push(RestoreSerialized);
    continue_from(&mut script);
    let after_restore = script.len();
    for n in [0, 1, 8, 20, 100] {
        script.push(RestoreTruncated(n));
        script.push(Reset);
    }
    script.push(RestoreCorrupted(60));
    let o = both("tsmcspo", &script);
    let values = |range: std::ops::Range<usize>| -> Vec<u64> {
        o[range].iter().filter_map(|x| x.1).collect()
    };
    let before = values(0..first_run);
    let after = values(first_run..after_restore);
    assert_eq!(before.len(), 20);
    assert_eq!(
        before, after,
        "the restored instance repeats the future bit for bit"
    );
    for (i, outcome) in o[after_restore..].iter().enumerate() {
        if i % 2 == 0 {
            assert_eq!(outcome.0, ERROR, "{outcome:?}");
            assert!(said(outcome, "the serialized state is refused"));
        }
    }
    assert!(said(o.last().unwrap(), "checksum"));
}

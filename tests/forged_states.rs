//! A restored FMU state is a state the FMU could have handed out. Forged serialized states (the
//! checksum recomputed, as a forger would) of every FMU, through the FMI 2.0 and FMI 3.0 C APIs:
//! - a state whose machine state is one no state is ever taken in (Fatal, or no state at all)
//!   is refused by DeSerialize, so that SetFMUstate never gets it, and the instance goes on;
//! - a NaN over any f64 of the variables or the model's own state is refused; a NaN written over
//!   any other 8 bytes (straddling two fields, or over a counter) is refused, or the state it
//!   makes restores and steps: OK with finite outputs, or a step refused with a message;
//! - a finite value that no run reaches, in one field of the model's own state (a sample clock
//!   ahead of or behind the time, a piston outside its cylinder), is refused by DeSerialize with
//!   a message that names the field.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use devtools::paths::PACKED_FMUS as FMUS;
use fmi::fmi2::binding;
use fmi::fmi3::binding::{fmi3FMUState, fmi3Instance};
use fmi::traits::FmiImport;
use fmi_test_support::fmi2::Raw;
use fmi_test_support::fmi3::Raw3;
use std::ffi::c_void;
use std::ptr::null_mut;

const H: f64 = 0.002;
/// Steps taken before the state is serialized.
const STEPS: usize = 20;
const FATAL: u8 = 7;
/// Machine-state bytes no state is taken in: never Fatal, nor a number that is no state.
const IMPOSSIBLE: [u8; 5] = [FATAL, 0, 11, 100, 255];

/// What a call returned, in either standard.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Returned {
    Ok,
    Discard,
    Error,
    Other(i32),
}

/// The calls these tests make, through one standard's C API. Instances and FMU states are the
/// standard's opaque pointers.
trait Api {
    fn identity(&self) -> String;
    fn stepped(&self) -> *mut c_void;
    fn serialize(&self, c: *mut c_void) -> Vec<u8>;
    /// DeserializeFMUstate; the state pointer is null unless it returned OK.
    fn deserialize(&self, c: *mut c_void, bytes: &[u8]) -> (Returned, *mut c_void);
    fn set_state(&self, c: *mut c_void, s: *mut c_void) -> Returned;
    fn free_state(&self, c: *mut c_void, s: *mut c_void);
    fn reset(&self, c: *mut c_void) -> Returned;
    fn step(&self, c: *mut c_void, t: f64) -> Returned;
    fn real_outputs(&self, c: *mut c_void) -> Vec<f64>;
    fn free(&self, c: *mut c_void);
    fn take_log(&self) -> Vec<(i32, String, String)>;
}

fn fmi2_returned(status: u32) -> Returned {
    match status {
        binding::fmi2Status_fmi2OK => Returned::Ok,
        binding::fmi2Status_fmi2Discard => Returned::Discard,
        binding::fmi2Status_fmi2Error => Returned::Error,
        other => Returned::Other(other as i32),
    }
}

impl Api for Raw {
    fn identity(&self) -> String {
        self.guid.to_str().unwrap().to_string()
    }
    fn stepped(&self) -> *mut c_void {
        let c = self.instantiate_logging(true);
        unsafe {
            assert_eq!(self.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(self.lib.fmi2EnterInitializationMode(c), 0);
            assert_eq!(self.lib.fmi2ExitInitializationMode(c), 0);
        }
        for k in 0..STEPS {
            assert_eq!(self.step(c, k as f64 * H), Returned::Ok);
        }
        c
    }
    fn serialize(&self, c: *mut c_void) -> Vec<u8> {
        unsafe {
            let mut s = null_mut();
            assert_eq!(self.lib.fmi2GetFMUstate(c, &mut s), 0);
            let mut size = 0;
            assert_eq!(self.lib.fmi2SerializedFMUstateSize(c, s, &mut size), 0);
            let mut buffer = vec![0u8; size];
            let status = self
                .lib
                .fmi2SerializeFMUstate(c, s, buffer.as_mut_ptr().cast(), size);
            assert_eq!(status, 0);
            self.lib.fmi2FreeFMUstate(c, &mut s);
            buffer
        }
    }
    fn deserialize(&self, c: *mut c_void, bytes: &[u8]) -> (Returned, *mut c_void) {
        let mut s = null_mut();
        let status = unsafe {
            self.lib
                .fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        (fmi2_returned(status), s)
    }
    fn set_state(&self, c: *mut c_void, s: *mut c_void) -> Returned {
        fmi2_returned(unsafe { self.lib.fmi2SetFMUstate(c, s) })
    }
    fn free_state(&self, c: *mut c_void, mut s: *mut c_void) {
        unsafe { self.lib.fmi2FreeFMUstate(c, &mut s) };
    }
    fn reset(&self, c: *mut c_void) -> Returned {
        fmi2_returned(unsafe { self.lib.fmi2Reset(c) })
    }
    fn step(&self, c: *mut c_void, t: f64) -> Returned {
        fmi2_returned(unsafe { self.lib.fmi2DoStep(c, t, H, 1) })
    }
    fn real_outputs(&self, c: *mut c_void) -> Vec<f64> {
        use fmi::fmi2::schema::{Causality, ScalarVariableElement};
        let vrs: Vec<u32> = self
            .import
            .model_description()
            .model_variables
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .filter(|v| matches!(v.elem, ScalarVariableElement::Real(_)))
            .map(|v| v.value_reference)
            .collect();
        let mut y = vec![f64::NAN; vrs.len()];
        let status = unsafe {
            self.lib
                .fmi2GetReal(c, vrs.as_ptr(), vrs.len(), y.as_mut_ptr())
        };
        assert_eq!(status, 0);
        y
    }
    fn free(&self, c: *mut c_void) {
        unsafe { self.lib.fmi2FreeInstance(c) };
    }
    fn take_log(&self) -> Vec<(i32, String, String)> {
        self.captured.take()
    }
}

fn fmi3_returned(status: i32) -> Returned {
    match status {
        s if s == fmi_test_support::fmi3::OK as i32 => Returned::Ok,
        s if s == fmi_test_support::fmi3::DISCARD as i32 => Returned::Discard,
        s if s == fmi_test_support::fmi3::ERROR as i32 => Returned::Error,
        other => Returned::Other(other),
    }
}

impl Api for Raw3 {
    fn identity(&self) -> String {
        self.token.to_str().unwrap().to_string()
    }
    fn stepped(&self) -> *mut c_void {
        let c = self.initialized();
        for k in 0..STEPS {
            assert_eq!(Api::step(self, c, k as f64 * H), Returned::Ok);
        }
        c
    }
    fn serialize(&self, c: *mut c_void) -> Vec<u8> {
        let c: fmi3Instance = c;
        unsafe {
            let mut s: fmi3FMUState = null_mut();
            assert_eq!(
                self.lib.fmi3GetFMUState(c, &mut s),
                fmi_test_support::fmi3::OK
            );
            let mut size = 0;
            let status = self.lib.fmi3SerializedFMUStateSize(c, s, &mut size);
            assert_eq!(status, fmi_test_support::fmi3::OK);
            let mut buffer = vec![0u8; size];
            let status = self
                .lib
                .fmi3SerializeFMUState(c, s, buffer.as_mut_ptr(), size);
            assert_eq!(status, fmi_test_support::fmi3::OK);
            self.lib.fmi3FreeFMUState(c, &mut s);
            buffer
        }
    }
    fn deserialize(&self, c: *mut c_void, bytes: &[u8]) -> (Returned, *mut c_void) {
        let mut s: fmi3FMUState = null_mut();
        let status = unsafe {
            self.lib
                .fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut s)
        };
        (fmi3_returned(status as i32), s)
    }
    fn set_state(&self, c: *mut c_void, s: *mut c_void) -> Returned {
        fmi3_returned(unsafe { self.lib.fmi3SetFMUState(c, s) } as i32)
    }
    fn free_state(&self, c: *mut c_void, mut s: *mut c_void) {
        unsafe { self.lib.fmi3FreeFMUState(c, &mut s) };
    }
    fn reset(&self, c: *mut c_void) -> Returned {
        fmi3_returned(unsafe { self.lib.fmi3Reset(c) } as i32)
    }
    fn step(&self, c: *mut c_void, t: f64) -> Returned {
        fmi3_returned(Raw3::step(self, c, t, H).0 as i32)
    }
    fn real_outputs(&self, c: *mut c_void) -> Vec<f64> {
        self.xml
            .split("<Float64 ")
            .skip(1)
            .map(|tag| tag.split("/>").next().unwrap())
            .filter(|tag| tag.contains(" causality=\"output\""))
            .map(|tag| {
                fmi_test_support::fmi3::attribute(&format!("<Float64 {tag}"), "Float64", "name")
            })
            .map(|name| self.get_f64(c, &name))
            .collect()
    }
    fn free(&self, c: *mut c_void) {
        unsafe { self.lib.fmi3FreeInstance(c) };
    }
    fn take_log(&self) -> Vec<(i32, String, String)> {
        self.captured.take()
    }
}

/// Where the payload of a serialized state starts: magic (8), version (4), identity length (4),
/// identity, payload length (4); see `fmi_core::state`.
fn payload_start(identity: &str) -> usize {
    8 + 4 + 4 + identity.len() + 4
}

/// `bytes` with `patch` at `at` and the checksum (FNV-1a 64 over all before it) recomputed.
fn forge(bytes: &[u8], at: usize, patch: &[u8]) -> Vec<u8> {
    let mut forged = bytes.to_vec();
    forged[at..at + patch.len()].copy_from_slice(patch);
    let body = forged.len() - 8;
    let sum = fmi_core::hash::fnv1a64(&forged[..body]);
    forged[body..].copy_from_slice(&sum.to_le_bytes());
    forged
}

/// Where the model's own state (after the variables) holds its f64 values, as its `write_state`
/// writes them: the controller's sampler start and period (then a u64 sample count), observer
/// state, last angle and held u_bar; the plant's nonlinear and reduced states and step control
/// (then three u32 counters); the amplifier's command ramp (from, since, target, value); the
/// split valve's spool; the split cylinder's state and step control (then three u32 counters).
fn internal_f64_offsets(fmu: &str) -> Vec<usize> {
    match fmu {
        "tsmcspo" => vec![0, 8, 24, 32, 40, 48, 56],
        "valve_amplifier" => (0..4).map(|i| 8 * i).collect(),
        "hydraulic_servo_valve" => vec![0],
        "hydraulic_servo_cylinder" => (0..6).map(|i| 8 * i).collect(),
        _ => (0..9).map(|i| 8 * i).collect(),
    }
}

/// The payload offsets (from the first variable) of every f64 of a state that a restore must
/// check: each Real variable in table order (Integer and Enumeration take 4 bytes, Boolean 1),
/// then the model's own. The controller's calculated parameters (k1, k2, alpha3, R_max) are not
/// among them: its `read_state` computes them again from lambda_d and eps_0, whatever the state
/// holds, as initialization does.
fn f64_offsets(fmu: &str) -> Vec<usize> {
    let (mut offsets, at) = variables_layout(fmu);
    offsets.extend(internal_f64_offsets(fmu).into_iter().map(|o| at + o));
    offsets
}

/// The payload offsets (from the first variable) of the variables' f64 that a restore checks,
/// and where the model's own state starts.
fn variables_layout(fmu: &str) -> (Vec<usize>, usize) {
    use fmi::fmi2::schema::{Causality, ScalarVariableElement as E};
    let raw = Raw::load(&devtools::paths::packed_fmu(fmu));
    let recomputed = |c: &Causality| fmu == "tsmcspo" && *c == Causality::CalculatedParameter;
    let mut offsets = Vec::new();
    let mut at = 0;
    // The derivatives of a Model Exchange FMU (locals) are computed, not stored.
    let md = raw.import.model_description();
    for v in md.model_variables.variables.iter() {
        if v.causality == Causality::Local {
            continue;
        }
        match v.elem {
            E::Real(_) => {
                if !recomputed(&v.causality) {
                    offsets.push(at);
                }
                at += 8;
            }
            E::Integer(_) | E::Enumeration => at += 4,
            E::Boolean(_) => at += 1,
            E::String => panic!("no String variables"),
        }
    }
    (offsets, at)
}

fn a_state_in_a_machine_state_no_state_is_taken_in_is_refused(api: &dyn Api, fmu: &str) {
    let c = api.stepped();
    let bytes = api.serialize(c);
    let at = payload_start(&api.identity());
    for tag in IMPOSSIBLE {
        api.take_log();
        let (status, s) = api.deserialize(c, &forge(&bytes, at, &[tag]));
        assert_eq!(
            status,
            Returned::Error,
            "{fmu}: machine state {tag} accepted"
        );
        assert!(s.is_null());
        let log = api.take_log();
        let why = if tag == FATAL {
            "taken in state Fatal, in which this FMU hands out no states"
        } else {
            "invalid value for the FMI state"
        };
        assert!(
            log.iter().any(|(_, _, m)| m.contains(why)),
            "{fmu}: {log:?}"
        );
        // The refusal is an error, from which Reset brings the instance back.
        assert_eq!(api.reset(c), Returned::Ok, "{fmu}: {:?}", api.take_log());
    }
    // The genuine state restores and steps on.
    let (status, s) = api.deserialize(c, &bytes);
    assert_eq!(status, Returned::Ok);
    assert_eq!(api.set_state(c, s), Returned::Ok);
    assert_eq!(api.step(c, STEPS as f64 * H), Returned::Ok);
    api.free_state(c, s);
    api.free(c);
}

fn a_nan_anywhere_in_the_model_state_is_refused_or_computes(api: &dyn Api, fmu: &str) {
    let c = api.stepped();
    let bytes = api.serialize(c);
    // After the machine state and the two times: the variables and the model's own state.
    let first = payload_start(&api.identity()) + 1 + 16;
    let last = bytes.len() - 8 - 8;
    let values = f64_offsets(fmu);
    // The layout ends where the payload does: after the last f64, the 3 u32 of the plant's and
    // the cylinder's integrator.
    let tail = if matches!(fmu, "hydraulic_servo" | "hydraulic_servo_cylinder") {
        12
    } else {
        0
    };
    assert_eq!(first + values.last().unwrap() + 8 + tail, last + 8);
    for at in first..=last {
        api.take_log();
        let (status, s) = api.deserialize(c, &forge(&bytes, at, &f64::NAN.to_le_bytes()));
        if status != Returned::Ok {
            assert_eq!(status, Returned::Error, "{fmu}: NaN at {at}");
            assert!(s.is_null());
            assert_eq!(api.reset(c), Returned::Ok);
            // Back to where the state was taken, for the next forgery.
            let (status, genuine) = api.deserialize(c, &bytes);
            assert_eq!(status, Returned::Ok);
            assert_eq!(api.set_state(c, genuine), Returned::Ok);
            api.free_state(c, genuine);
            continue;
        }
        assert!(
            !values.contains(&(at - first)),
            "{fmu}: a NaN over the f64 at {at} was accepted"
        );
        assert_eq!(api.set_state(c, s), Returned::Ok, "{fmu}: NaN at {at}");
        let step = api.step(c, STEPS as f64 * H);
        let log = api.take_log();
        api.free_state(c, s);
        // Finite but absurd (a partial overwrite can put the piston 1e270 m away): the step may
        // be refused, with a message, as for any state the integrator cannot follow; never an
        // error.
        if step == Returned::Discard {
            assert!(!log.is_empty(), "{fmu}: NaN at {at}: a silent discard");
            continue;
        }
        assert_eq!(
            step,
            Returned::Ok,
            "{fmu}: NaN at {at} accepted, then: {log:?}"
        );
        let y = api.real_outputs(c);
        assert!(
            y.iter().all(|v| v.is_finite()),
            "{fmu}: NaN at {at} accepted, then outputs {y:?}"
        );
    }
    api.free(c);
}

#[test]
fn fmi2_a_state_in_a_machine_state_no_state_is_taken_in_is_refused() {
    for fmu in FMUS {
        a_state_in_a_machine_state_no_state_is_taken_in_is_refused(
            &Raw::load(&devtools::paths::packed_fmu(fmu)),
            fmu,
        );
    }
}

#[test]
fn fmi3_a_state_in_a_machine_state_no_state_is_taken_in_is_refused() {
    for fmu in FMUS {
        a_state_in_a_machine_state_no_state_is_taken_in_is_refused(
            &Raw3::load(&devtools::paths::packed_fmu3(fmu)),
            fmu,
        );
    }
}

#[test]
fn fmi2_a_nan_anywhere_in_the_model_state_is_refused_or_computes() {
    for fmu in FMUS {
        a_nan_anywhere_in_the_model_state_is_refused_or_computes(
            &Raw::load(&devtools::paths::packed_fmu(fmu)),
            fmu,
        );
    }
}

#[test]
fn fmi3_a_nan_anywhere_in_the_model_state_is_refused_or_computes() {
    for fmu in FMUS {
        a_nan_anywhere_in_the_model_state_is_refused_or_computes(
            &Raw3::load(&devtools::paths::packed_fmu3(fmu)),
            fmu,
        );
    }
}

/// One forged field of a model's own state: its offset there, the bytes written over it (from
/// the genuine ones), and what the refusal must name.
struct Forgery {
    at: usize,
    patch: fn(&[u8]) -> Vec<u8>,
    names: &'static str,
}

fn f64_bytes(x: f64) -> Vec<u8> {
    x.to_le_bytes().to_vec()
}

fn next_sample(genuine: &[u8], change: i64) -> Vec<u8> {
    let next = u64::from_le_bytes(genuine[..8].try_into().unwrap());
    next.checked_add_signed(change)
        .unwrap()
        .to_le_bytes()
        .to_vec()
}

/// The states no run reaches, per FMU, at the offsets of `internal_f64_offsets`: the
/// controller's sample clock (t0, then the next sample index at 16); the plant's x_p, p1, p2 and
/// x_v (0, 16, 24, 32); the cylinder's x_p and p1; the valve's spool; the amplifier's ramp
/// (from, since, target, value at 0, 8, 16, 24).
fn forgeries(fmu: &str) -> Vec<Forgery> {
    let f = |at, patch, names| Forgery { at, patch, names };
    match fmu {
        "tsmcspo" => vec![
            f(
                16,
                |_| 1_000_000u64.to_le_bytes().to_vec(),
                "next sample index 1000000",
            ),
            f(16, |b| next_sample(b, 1), "the sampler's next sample index"),
            f(
                16,
                |b| next_sample(b, -1),
                "the sampler's next sample index",
            ),
            f(0, |_| f64_bytes(1e300), "the sampler's start time"),
            f(0, |_| f64_bytes(-0.002), "the sampler's start time"),
            f(8, |_| f64_bytes(0.001), "the sampler's period"),
        ],
        "hydraulic_servo" => vec![
            f(0, |_| f64_bytes(-1.0), "x_p = -1 m"),
            f(0, |_| f64_bytes(5.0), "x_p = 5 m"),
            f(16, |_| f64_bytes(-1e7), "p1 = -10000000 Pa"),
            f(24, |_| f64_bytes(-1e7), "p2 = -10000000 Pa"),
            f(32, |_| f64_bytes(20.0), "x_v = 20 V"),
        ],
        "hydraulic_servo_cylinder" => vec![
            f(0, |_| f64_bytes(-1.0), "x_p = -1 m"),
            f(16, |_| f64_bytes(-1e7), "p1 = -10000000 Pa"),
        ],
        "hydraulic_servo_valve" => vec![f(0, |_| f64_bytes(-20.0), "x_v = -20 V")],
        "valve_amplifier" => vec![
            f(8, |_| f64_bytes(1e300), "the ramp's start since = "),
            f(8, |_| f64_bytes(-1.0), "since = -1 s"),
            f(24, |_| f64_bytes(5.0), "u_ramped = 5 V"),
        ],
        other => panic!("no forgeries for {other}"),
    }
}

/// Each forgery of `fmu`, the checksum recomputed, is refused by DeSerialize (so SetFMUstate
/// never gets it) with a message naming the field; Reset brings the instance back. Returns how
/// many were refused.
fn a_state_no_run_reaches_is_refused_naming_the_field(api: &dyn Api, fmu: &str) -> usize {
    let c = api.stepped();
    let bytes = api.serialize(c);
    let internal = payload_start(&api.identity()) + 1 + 16 + variables_layout(fmu).1;
    let mut refused = 0;
    for forgery in forgeries(fmu) {
        let at = internal + forgery.at;
        let patch = (forgery.patch)(&bytes[at..at + 8]);
        api.take_log();
        let (status, s) = api.deserialize(c, &forge(&bytes, at, &patch));
        let log = api.take_log();
        assert_eq!(status, Returned::Error, "{fmu}: {}: {log:?}", forgery.names);
        assert!(s.is_null());
        assert!(
            log.iter().any(|(_, _, m)| m.contains(forgery.names)),
            "{fmu}: the refusal does not name {:?}: {log:?}",
            forgery.names
        );
        refused += 1;
        assert_eq!(api.reset(c), Returned::Ok, "{fmu}: {:?}", api.take_log());
    }
    api.free(c);
    refused
}

#[test]
fn fmi2_a_state_no_run_reaches_is_refused_naming_the_field() {
    for fmu in FMUS {
        let api = Raw::load(&devtools::paths::packed_fmu(fmu));
        let refused = a_state_no_run_reaches_is_refused_naming_the_field(&api, fmu);
        println!("FMI 2.0 {fmu}: {refused} forged states refused");
    }
}

#[test]
fn fmi3_a_state_no_run_reaches_is_refused_naming_the_field() {
    for fmu in FMUS {
        let api = Raw3::load(&devtools::paths::packed_fmu3(fmu));
        let refused = a_state_no_run_reaches_is_refused_naming_the_field(&api, fmu);
        println!("FMI 3.0 {fmu}: {refused} forged states refused");
    }
}

//! One logging rule for both standards (README, "Logging"): an error is always reported; an
//! event, a warning or a discard only while its category or `logAll` is enabled; `loggingOn`
//! enables every category or none. Per category, through the FMI 2.0 and FMI 3.0 C APIs: each
//! configuration provokes one message of every kind and checks which reach the logger, and
//! under which category.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi_test_support::fmi2::Raw;
use fmi_test_support::fmi3::Raw3;
use std::collections::BTreeSet;
use std::ffi::{CString, c_char, c_void};

const CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

/// The category of a message of each status (0 OK .. 4 Fatal).
fn category_of(status: i32) -> &'static str {
    CATEGORIES[status as usize]
}

/// How logging is set up: `loggingOn` at instantiation, then one fmi2SetDebugLogging call.
#[derive(Clone, Debug)]
struct Setup {
    logging_on: bool,
    debug_logging: Option<(bool, Vec<&'static str>)>,
}

fn setups() -> Vec<Setup> {
    let mut all = vec![
        Setup {
            logging_on: false,
            debug_logging: None,
        },
        Setup {
            logging_on: true,
            debug_logging: None,
        },
        Setup {
            logging_on: true,
            debug_logging: Some((false, vec![])),
        },
    ];
    for category in CATEGORIES {
        all.push(Setup {
            logging_on: false,
            debug_logging: Some((true, vec![category])),
        });
        all.push(Setup {
            logging_on: true,
            debug_logging: Some((false, vec![category])),
        });
    }
    all
}

/// The statuses whose messages must reach the logger under `setup`.
fn expected(setup: &Setup) -> BTreeSet<i32> {
    let mut enabled: BTreeSet<&str> = if setup.logging_on {
        CATEGORIES.into_iter().collect()
    } else {
        BTreeSet::new()
    };
    if let Some((on, names)) = &setup.debug_logging {
        let names: Vec<&str> = if names.is_empty() {
            CATEGORIES.to_vec()
        } else {
            names.clone()
        };
        for n in names {
            if *on {
                enabled.insert(n);
            } else {
                enabled.remove(n);
            }
        }
    }
    // Provoked: an event (0), a warning (1), a discard (2), an error (3).
    (0..=3)
        .filter(|&s| s == 3 || enabled.contains(category_of(s)) || enabled.contains("logAll"))
        .collect()
}

/// What was logged: the statuses, each checked to come under its own category.
fn logged(messages: Vec<(i32, String, String)>, what: &str) -> BTreeSet<i32> {
    for (status, category, message) in &messages {
        assert_eq!(
            category,
            category_of(*status),
            "{what}: {message} logged under {category}"
        );
    }
    messages.into_iter().map(|(s, _, _)| s).collect()
}

const H: f64 = 0.002;
/// Steps after which u has been at ±u_max for more than 1 s of samples (the controller's
/// warning): 1 s of 2 ms samples and a few more.
const SATURATED_STEPS: usize = 510;

/// The calls the scenario makes, through one standard's C API: `set`, `initialize` and `step`
/// return the status, OK, Warning, Discard or Error (0, 1, 2, 3).
trait Api {
    fn instantiate(&self, logging_on: bool) -> *mut c_void;
    fn set_debug_logging(&self, c: *mut c_void, on: bool, names: &[*const c_char]) -> i32;
    fn set(&self, c: *mut c_void, name: &str, x: f64) -> i32;
    /// Initialization at t = 0; the status of ExitInitializationMode.
    fn initialize(&self, c: *mut c_void) -> i32;
    fn step(&self, c: *mut c_void, t: f64) -> i32;
    fn free(&self, c: *mut c_void);
    fn take_log(&self) -> Vec<(i32, String, String)>;
}

impl Api for Raw {
    fn instantiate(&self, logging_on: bool) -> *mut c_void {
        self.instantiate_logging(logging_on)
    }
    fn set_debug_logging(&self, c: *mut c_void, on: bool, names: &[*const c_char]) -> i32 {
        let names_ptr = if names.is_empty() {
            std::ptr::null()
        } else {
            names.as_ptr()
        };
        unsafe {
            self.lib
                .fmi2SetDebugLogging(c, on.into(), names.len(), names_ptr) as i32
        }
    }
    fn set(&self, c: *mut c_void, name: &str, x: f64) -> i32 {
        unsafe { self.lib.fmi2SetReal(c, &self.vr(name), 1, &x) as i32 }
    }
    fn initialize(&self, c: *mut c_void) -> i32 {
        unsafe {
            assert_eq!(self.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(self.lib.fmi2EnterInitializationMode(c), 0);
            self.lib.fmi2ExitInitializationMode(c) as i32
        }
    }
    fn step(&self, c: *mut c_void, t: f64) -> i32 {
        unsafe { self.lib.fmi2DoStep(c, t, H, 1) as i32 }
    }
    fn free(&self, c: *mut c_void) {
        unsafe { self.lib.fmi2FreeInstance(c) };
    }
    fn take_log(&self) -> Vec<(i32, String, String)> {
        self.captured.take()
    }
}

impl Api for Raw3 {
    fn instantiate(&self, logging_on: bool) -> *mut c_void {
        if logging_on {
            Raw3::instantiate(self)
        } else {
            self.instantiate_quiet()
        }
    }
    fn set_debug_logging(&self, c: *mut c_void, on: bool, names: &[*const c_char]) -> i32 {
        let names_ptr = if names.is_empty() {
            std::ptr::null()
        } else {
            names.as_ptr()
        };
        unsafe { self.lib.fmi3SetDebugLogging(c, on, names.len(), names_ptr) as i32 }
    }
    fn set(&self, c: *mut c_void, name: &str, x: f64) -> i32 {
        self.set_f64(c, name, x) as i32
    }
    fn initialize(&self, c: *mut c_void) -> i32 {
        unsafe {
            let status = self
                .lib
                .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0);
            assert_eq!(status, fmi_test_support::fmi3::OK);
            self.lib.fmi3ExitInitializationMode(c) as i32
        }
    }
    fn step(&self, c: *mut c_void, t: f64) -> i32 {
        Raw3::step(self, c, t, H).0 as i32
    }
    fn free(&self, c: *mut c_void) {
        unsafe { self.lib.fmi3FreeInstance(c) };
    }
    fn take_log(&self) -> Vec<(i32, String, String)> {
        self.captured.take()
    }
}

/// Every setup, with one message of each kind provoked, on the controller through `api`.
fn each_category_lets_through_its_own_messages_and_errors_always_pass(api: &dyn Api, what: &str) {
    for setup in setups() {
        let c = api.instantiate(setup.logging_on);
        if let Some((on, names)) = &setup.debug_logging {
            let names: Vec<CString> = names.iter().map(|n| CString::new(*n).unwrap()).collect();
            let pointers: Vec<*const c_char> = names.iter().map(|n| n.as_ptr()).collect();
            assert_eq!(api.set_debug_logging(c, *on, &pointers), 0, "{setup:?}");
        }
        api.take_log();
        // u saturates at once: its limit is tiny and the reference is 1 rad away.
        assert_eq!(api.set(c, "u_max", 1e-3), 0);
        assert_eq!(api.set(c, "theta_ref", 1.0), 0);
        // The event: the law's initialization message.
        assert_eq!(api.initialize(c), 0);
        // The warning: u at its limit for more than 1 s. The step that logs it returns
        // Warning (1) whether or not its category lets the message through; the others OK.
        let statuses: Vec<i32> = (0..SATURATED_STEPS)
            .map(|k| api.step(c, k as f64 * H))
            .collect();
        let warnings = statuses.iter().filter(|&&s| s == 1).count();
        assert!(statuses.iter().all(|&s| s <= 1), "{what} {setup:?}");
        assert_eq!(warnings, 1, "{what} {setup:?}");
        // The discard: a non-finite input.
        assert_eq!(api.set(c, "theta", f64::NAN), 2);
        // The error: a parameter out of its range.
        assert_eq!(api.set(c, "J1", -1.0), 3);
        api.free(c);
        let got = logged(api.take_log(), &format!("{what} {setup:?}"));
        assert_eq!(got, expected(&setup), "{what}, {setup:?}");
    }
}

#[test]
fn fmi2_each_category_lets_through_its_own_messages_and_errors_always_pass() {
    each_category_lets_through_its_own_messages_and_errors_always_pass(
        &Raw::load(&devtools::paths::packed_fmu("tsmcspo")),
        "FMI 2.0",
    );
}

#[test]
fn fmi3_each_category_lets_through_its_own_messages_and_errors_always_pass() {
    each_category_lets_through_its_own_messages_and_errors_always_pass(
        &Raw3::load(&devtools::paths::packed_fmu3("tsmcspo")),
        "FMI 3.0",
    );
}

/// A call that logs a warning returns Warning (FMI 2.0 §2.1.3), whether or not the warning's
/// category lets the message through: the call itself, and no other.
const WARNING: i32 = 1;

/// One call on an instance, returning its status.
type Call = Box<dyn Fn(&dyn Api, *mut c_void) -> i32>;

fn call(f: impl Fn(&dyn Api, *mut c_void) -> i32 + 'static) -> Call {
    Box::new(f)
}

fn set(name: &'static str, x: f64) -> Call {
    call(move |api, c| api.set(c, name, x))
}

fn initialize() -> Call {
    call(|api, c| api.initialize(c))
}

/// Steps k = 0, 1, ... of 2 ms.
fn steps(n: usize) -> impl Iterator<Item = Call> {
    (0..n).map(|k| call(move |api, c| api.step(c, k as f64 * H)))
}

/// The status of each of `calls` in a fresh instance of `api` with `loggingOn`, and the
/// statuses of the messages each logged.
fn statuses_and_messages(api: &dyn Api, logging_on: bool, calls: &[Call]) -> Vec<(i32, Vec<i32>)> {
    let c = api.instantiate(logging_on);
    api.take_log();
    let out = calls
        .iter()
        .map(|call| {
            let status = call(api, c);
            let logged = api.take_log().into_iter().map(|(s, _, _)| s).collect();
            (status, logged)
        })
        .collect();
    api.free(c);
    out
}

/// The one call of `calls` that returns Warning; every other returns OK, and the warning reaches
/// the logger from that call exactly, where logging is on. Checked with logging on and off.
fn the_call_that_warns(api: &dyn Api, calls: &[Call], what: &str) -> usize {
    let mut warned_at = Vec::new();
    for logging_on in [true, false] {
        let results = statuses_and_messages(api, logging_on, calls);
        let warned: Vec<usize> = (0..results.len())
            .filter(|&i| results[i].0 == WARNING)
            .collect();
        assert_eq!(
            warned.len(),
            1,
            "{what}, loggingOn {logging_on}: {results:?}"
        );
        for (i, (status, logged)) in results.iter().enumerate() {
            let expected = if i == warned[0] { WARNING } else { 0 };
            assert_eq!(*status, expected, "{what}: call {i}: {logged:?}");
            let warnings = logged.iter().filter(|&&s| s == WARNING).count();
            let logged_one = usize::from(logging_on && i == warned[0]);
            assert_eq!(warnings, logged_one, "{what}: call {i} logged {logged:?}");
        }
        warned_at.push(warned[0]);
    }
    assert_eq!(warned_at[0], warned_at[1], "{what}");
    warned_at[0]
}

fn every_call_returns_ok(api: &dyn Api, calls: &[Call], what: &str) {
    let results = statuses_and_messages(api, true, calls);
    assert!(results.iter().all(|(s, _)| *s == 0), "{what}: {results:?}");
}

/// The controller: u saturates at u_max = 1 mV against theta = 0.5 rad; after more than 1 s of
/// 2 ms samples, step 500 (the 501st) logs that u has been at its limit and returns Warning.
fn the_controller_s_saturation_warning_returns_warning(api: &dyn Api, what: &str) {
    let mut calls = vec![initialize(), set("theta", 0.5), set("u_max", 1e-3)];
    calls.extend(steps(SATURATED_STEPS));
    assert_eq!(the_call_that_warns(api, &calls, what), 3 + 500, "{what}");
}

/// The plant: a spool time constant below 1 µs is run as instantaneous, which
/// ExitInitializationMode says with a warning; tau_v = 0 says nothing.
fn the_plant_s_instantaneous_spool_warning_returns_warning(api: &dyn Api, what: &str) {
    let mut calls = vec![set("tau_v", 5e-7), initialize()];
    calls.extend(steps(2));
    assert_eq!(the_call_that_warns(api, &calls, what), 1);
    every_call_returns_ok(api, &[initialize(), call(|api, c| api.step(c, 0.0))], what);
}

/// The amplifier: a 400 Hz dither with 2 ms steps lies above half the step rate; the first step
/// says so with a warning, the later ones do not repeat it; a 100 Hz dither says nothing.
fn the_amplifier_s_dither_warning_returns_warning(api: &dyn Api, what: &str) {
    let dithered = |frequency| {
        let mut calls = vec![
            set("dither_amplitude", 0.1),
            set("dither_frequency", frequency),
            initialize(),
        ];
        calls.extend(steps(3));
        calls
    };
    assert_eq!(the_call_that_warns(api, &dithered(400.0), what), 3);
    every_call_returns_ok(api, &dithered(100.0), what);
}

/// Each FMU's warning through one standard: `load` gives the FMU of that name.
fn every_fmu_s_warning_returns_warning(load: impl Fn(&str) -> Box<dyn Api>, standard: &str) {
    let what = |fmu| format!("{standard} {fmu}");
    the_controller_s_saturation_warning_returns_warning(&*load("tsmcspo"), &what("tsmcspo"));
    let plant = "hydraulic_servo";
    the_plant_s_instantaneous_spool_warning_returns_warning(&*load(plant), &what(plant));
    let amplifier = "valve_amplifier";
    the_amplifier_s_dither_warning_returns_warning(&*load(amplifier), &what(amplifier));
}

#[test]
fn fmi2_a_call_that_logs_a_warning_returns_warning_in_every_fmu() {
    every_fmu_s_warning_returns_warning(
        |fmu| Box::new(Raw::load(&devtools::paths::packed_fmu(fmu))),
        "FMI 2.0",
    );
}

#[test]
fn fmi3_a_call_that_logs_a_warning_returns_warning_in_every_fmu() {
    every_fmu_s_warning_returns_warning(
        |fmu| Box::new(Raw3::load(&devtools::paths::packed_fmu3(fmu))),
        "FMI 3.0",
    );
}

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

/// The calls the scenario makes, through one standard's C API: `set` and `step` return whether
/// the status was OK, Discard or Error (0, 2, 3).
trait Api {
    fn instantiate(&self, logging_on: bool) -> *mut c_void;
    fn set_debug_logging(&self, c: *mut c_void, on: bool, names: &[*const c_char]) -> i32;
    fn set(&self, c: *mut c_void, name: &str, x: f64) -> i32;
    fn initialize(&self, c: *mut c_void);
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
    fn initialize(&self, c: *mut c_void) {
        unsafe {
            assert_eq!(self.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(self.lib.fmi2EnterInitializationMode(c), 0);
            assert_eq!(self.lib.fmi2ExitInitializationMode(c), 0);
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
    fn initialize(&self, c: *mut c_void) {
        unsafe {
            let status = self
                .lib
                .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0);
            assert_eq!(status, fmi_test_support::fmi3::OK);
            assert_eq!(
                self.lib.fmi3ExitInitializationMode(c),
                fmi_test_support::fmi3::OK
            );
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
        api.initialize(c);
        // The warning: u at its limit for more than 1 s.
        for k in 0..SATURATED_STEPS {
            assert_eq!(api.step(c, k as f64 * H), 0);
        }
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

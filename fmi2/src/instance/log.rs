//! Logging through the master's `fmi2CallbackLogger`: categories, `%` escaping, and the `Log`
//! a model writes to. Nothing here depends on the state machine.

use crate::description::LOG_CATEGORIES;
use crate::ffi::{Fmi2CallbackFunctions, Fmi2Status};
use crate::message::{Format, MESSAGE_CAPACITY, c_message};
use crate::model::Log;
use core::ffi::CStr;

/// The category a message of this status is logged under.
pub fn category_name(status: Fmi2Status) -> &'static CStr {
    match status {
        Fmi2Status::Ok | Fmi2Status::Pending => c"logEvents",
        Fmi2Status::Warning => c"logStatusWarning",
        Fmi2Status::Discard => c"logStatusDiscard",
        Fmi2Status::Error => c"logStatusError",
        Fmi2Status::Fatal => c"logStatusFatal",
    }
}

/// Which categories reach the master, in the order of `LOG_CATEGORIES`: a message passes if
/// its own category (`logEvents` for events, `logStatusX` for status X) or `logAll` is on.
#[derive(Clone, Copy, Debug)]
pub struct LogFilter {
    pub categories: [bool; LOG_CATEGORIES.len()],
}

const EVENTS: usize = 0;
const ALL: usize = LOG_CATEGORIES.len() - 1;

fn category_index(status: Fmi2Status) -> usize {
    match status {
        Fmi2Status::Ok | Fmi2Status::Pending => EVENTS,
        Fmi2Status::Warning => 1,
        Fmi2Status::Discard => 2,
        Fmi2Status::Error => 3,
        Fmi2Status::Fatal => 4,
    }
}

impl LogFilter {
    /// At fmi2Instantiate: events (and `logAll`) as `loggingOn` says; warnings, discards,
    /// errors and fatal errors on, as in the Reference FMUs, so that a failure is never silent
    /// before the master chose its categories.
    pub const fn new(logging_on: bool) -> Self {
        let mut categories = [true; LOG_CATEGORIES.len()];
        categories[EVENTS] = logging_on;
        categories[ALL] = logging_on;
        LogFilter { categories }
    }

    pub fn events_enabled(&self) -> bool {
        self.passes(Fmi2Status::Ok)
    }

    /// Whether a message with this status is passed to the master.
    pub fn passes(&self, status: Fmi2Status) -> bool {
        let on = |i: usize| self.categories.get(i).copied().unwrap_or(false);
        on(category_index(status)) || on(ALL)
    }

    /// fmi2SetDebugLogging: `on` for every category (`names` empty) or for the named ones.
    /// An unknown name is refused with the list of them, and nothing changes.
    pub fn set(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        if names.is_empty() {
            self.categories = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        let unknown: Vec<&str> = names
            .iter()
            .filter(|n| !LOG_CATEGORIES.iter().any(|(c, _)| c == n))
            .map(String::as_str)
            .collect();
        if !unknown.is_empty() {
            let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
            return Err(format!(
                "unknown log categories {unknown:?}: this FMU declares {}",
                known.join(", ")
            ));
        }
        for (category, (name, _)) in self.categories.iter_mut().zip(LOG_CATEGORIES) {
            if names.iter().any(|n| n == name) {
                *category = on;
            }
        }
        Ok(())
    }
}

/// Calls the master's logger, if any. `%` is doubled because masters format the message with
/// printf; interior NULs are dropped. Allocates nothing.
pub fn emit(callbacks: &Fmi2CallbackFunctions, name: &CStr, status: Fmi2Status, message: &str) {
    let Some(logger) = callbacks.logger else {
        return;
    };
    let mut buffer = [0u8; MESSAGE_CAPACITY];
    let text = c_message(message, Format::Printf, &mut buffer);
    // SAFETY: the master gave us this logger for this component environment; all strings are
    // NUL-terminated and live for the call, and the message has no `%` left to format.
    unsafe {
        logger(
            callbacks.component_environment,
            name.as_ptr(),
            status,
            category_name(status).as_ptr(),
            text.as_ptr(),
        );
    }
}

/// A `Log` over the master's logger, borrowed from the instance's fields.
pub struct Logger<'a> {
    pub name: &'a CStr,
    pub callbacks: &'a Fmi2CallbackFunctions,
    pub filter: LogFilter,
}

impl Logger<'_> {
    pub fn log(&self, status: Fmi2Status, message: &str) {
        if self.filter.passes(status) {
            emit(self.callbacks, self.name, status, message);
        }
    }
}

impl Log for Logger<'_> {
    fn events_enabled(&self) -> bool {
        self.filter.events_enabled()
    }
    fn event(&mut self, message: &str) {
        self.log(Fmi2Status::Ok, message);
    }
    fn warning(&mut self, message: &str) {
        self.log(Fmi2Status::Warning, message);
    }
}

//! Logging through the master's `fmi2CallbackLogger`: categories, `%` escaping, and the `Log`
//! a model writes to. Nothing here depends on the state machine.

use crate::ffi::{Fmi2CallbackFunctions, Fmi2Status};
use crate::log_filter::Severity;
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

pub use crate::log_filter::LogFilter;

/// The severity, and so the log category, of a message with this status.
pub fn severity(status: Fmi2Status) -> Severity {
    match status {
        Fmi2Status::Ok | Fmi2Status::Pending => Severity::Event,
        Fmi2Status::Warning => Severity::Warning,
        Fmi2Status::Discard => Severity::Discard,
        Fmi2Status::Error => Severity::Error,
        Fmi2Status::Fatal => Severity::Fatal,
    }
}

/// At fmi2Instantiate: events (and `logAll`) as `loggingOn` says; warnings, discards, errors
/// and fatal errors on, as in the Reference FMUs, so that a failure is never silent before the
/// master chose its categories.
pub const fn initial_filter(logging_on: bool) -> LogFilter {
    LogFilter::statuses_on(logging_on)
}

/// fmi2SetDebugLogging: an unknown name is refused with the list of the declared ones, and
/// nothing changes.
pub fn set_filter(filter: &mut LogFilter, on: bool, names: &[String]) -> Result<(), String> {
    let unknown = LogFilter::unknown(names);
    if !unknown.is_empty() {
        return Err(LogFilter::unknown_message(&unknown));
    }
    filter.set(on, names);
    Ok(())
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
        if self.filter.passes(severity(status)) {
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

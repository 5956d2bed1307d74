//! The importer's logger and the `Log` a model writes to.

use crate::ffi::*;
use core::ffi::CStr;
use fmi2::log_filter::{LogFilter, Severity};
use fmi2::message::{Format, MESSAGE_CAPACITY, c_message};
use fmi2::model::Log;

pub(super) fn category_name(status: Fmi3Status) -> &'static CStr {
    match status {
        Fmi3Status::Ok => c"logEvents",
        Fmi3Status::Warning => c"logStatusWarning",
        Fmi3Status::Discard => c"logStatusDiscard",
        Fmi3Status::Error => c"logStatusError",
        Fmi3Status::Fatal => c"logStatusFatal",
    }
}

/// Calls the importer's logger, if any. FMI 3.0 messages are plain text (no printf format);
/// interior NULs are dropped. Allocates nothing (the shared stack-buffer message of `fmi2`).
pub(crate) fn emit(
    log_message: Fmi3LogMessageCallback,
    environment: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    message: &str,
) {
    let Some(logger) = log_message else {
        return;
    };
    let mut buffer = [0u8; MESSAGE_CAPACITY];
    let text = c_message(message, Format::Plain, &mut buffer);
    let category = category_name(status);
    // SAFETY: the importer gave us this callback with this environment; the strings are
    // NUL-terminated and live for the call.
    unsafe { logger(environment, status, category.as_ptr(), text.as_ptr()) };
}

/// Whether a message with this status reaches the importer. FMI 3.0: the logger is called
/// only for enabled categories, except for errors, which are always logged.
pub(crate) fn passes(filter: &LogFilter, status: Fmi3Status) -> bool {
    let severity = match status {
        Fmi3Status::Ok => Severity::Event,
        Fmi3Status::Warning => Severity::Warning,
        Fmi3Status::Discard => Severity::Discard,
        Fmi3Status::Error | Fmi3Status::Fatal => return true,
    };
    filter.passes(severity)
}

/// A `Log` over the importer's logger.
pub(crate) struct Logger {
    pub(super) log_message: Fmi3LogMessageCallback,
    pub(super) environment: Fmi3InstanceEnvironment,
    pub(super) filter: LogFilter,
}

impl Logger {
    fn log(&self, status: Fmi3Status, message: &str) {
        if passes(&self.filter, status) {
            emit(self.log_message, self.environment, status, message);
        }
    }
}

impl Log for Logger {
    fn events_enabled(&self) -> bool {
        self.filter.events_enabled()
    }
    fn event(&mut self, message: &str) {
        self.log(Fmi3Status::Ok, message);
    }
    fn warning(&mut self, message: &str) {
        self.log(Fmi3Status::Warning, message);
    }
}

//! The importer's logger: the category of each status, and which messages pass.

use crate::ffi::*;
use core::ffi::CStr;
use fmi_core::message::{Format, MESSAGE_CAPACITY, c_message};

/// What the importer gave for logging.
#[derive(Clone, Copy)]
pub struct Callbacks {
    pub log_message: Fmi3LogMessageCallback,
    pub environment: Fmi3InstanceEnvironment,
}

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
/// interior NULs are dropped. Allocates nothing (the core's stack-buffer message).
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

//! Logging through the master's `fmi2CallbackLogger`: the category of each status and `%`
//! escaping. Which messages pass is the filter's (`fmi_core::log_filter`).

use crate::ffi::{Fmi2CallbackFunctions, Fmi2Status};
use core::ffi::CStr;
use fmi_core::message::{Format, MESSAGE_CAPACITY, c_message};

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

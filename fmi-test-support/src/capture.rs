//! A logger that keeps every message an FMU logs, for either standard: register
//! [`fmi2_logger`] (through [`as_fmi2_callback`]) or [`fmi3_logger`] with a [`Captured`] as the
//! environment.

use std::ffi::{CStr, c_char, c_void};
use std::sync::Mutex;

/// What the FMU logged: (status, category, message), in order.
#[derive(Default)]
pub struct Captured {
    pub messages: Mutex<Vec<(i32, String, String)>>,
}

impl Captured {
    /// The environment pointer to register with the logger.
    pub fn environment(&self) -> *mut c_void {
        self as *const Captured as *mut c_void
    }

    /// The messages so far, which are forgotten.
    pub fn take(&self) -> Vec<(i32, String, String)> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }

    /// Whether a message so far contains `text`.
    pub fn contains(&self, text: &str) -> bool {
        self.messages
            .lock()
            .unwrap()
            .iter()
            .any(|(_, _, m)| m.contains(text))
    }

    /// Keeps a message.
    ///
    /// # Safety
    /// `environment` is null or from [`Captured::environment`] of a live `Captured`; the strings
    /// are null or NUL-terminated.
    unsafe fn note(
        environment: *mut c_void,
        status: i32,
        category: *const c_char,
        message: String,
    ) {
        // SAFETY: by the contract above.
        let Some(captured) = (unsafe { (environment as *const Captured).as_ref() }) else {
            return;
        };
        // SAFETY: by the contract above.
        let category = unsafe { text(category) };
        captured
            .messages
            .lock()
            .unwrap()
            .push((status, category, message));
    }
}

/// The text of a C string, empty for null.
///
/// # Safety
/// `p` is null or NUL-terminated.
pub unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        return String::new();
    }
    // SAFETY: by the contract above.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// An FMI 2.0 logger without the variadic tail: `fmi2CallbackLogger` is variadic, which Rust
/// cannot define, and an FMU that passes no variadic arguments (it escapes `%`) is called the
/// same way on the x86-64 and AArch64 C ABIs.
pub type Fmi2Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, i32, *const c_char, *const c_char);

/// `logger` as the variadic logger type `V` of an FMI 2.0 binding's callback struct.
///
/// # Safety
/// `V` is `unsafe extern "C" fn(environment, instanceName, status, category, message, ...)`
/// with a 32-bit status, and the FMU passes no variadic arguments.
pub unsafe fn as_fmi2_callback<V: Copy>(logger: Fmi2Logger) -> V {
    assert_eq!(
        size_of::<V>(),
        size_of::<Fmi2Logger>(),
        "not a function pointer"
    );
    // SAFETY: both are function pointers of the same leading parameters (the contract).
    unsafe { std::mem::transmute_copy(&logger) }
}

/// The FMI 2.0 logger of a [`Captured`] environment. Masters format the message with printf, so
/// the FMU's `%%` escaping is undone as they would.
///
/// # Safety
/// As the FMI 2.0 standard calls a logger, with a [`Captured`] environment.
pub unsafe extern "C" fn fmi2_logger(
    environment: *mut c_void,
    _instance_name: *const c_char,
    status: i32,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: as the standard calls a logger (this function's contract).
    let message = unsafe { text(message) }.replace("%%", "%");
    // SAFETY: as above.
    unsafe { Captured::note(environment, status, category, message) }
}

/// The FMI 3.0 logger of a [`Captured`] environment (FMI 3.0 messages are plain text), with
/// the status as the C enum `fmi3Status` of the bindings.
///
/// # Safety
/// As the FMI 3.0 standard calls a logger, with a [`Captured`] environment.
pub unsafe extern "C" fn fmi3_logger(
    environment: *mut c_void,
    status: u32,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: as the standard calls a logger (this function's contract).
    let message = unsafe { text(message) };
    let status = i32::try_from(status).unwrap_or(i32::MAX);
    // SAFETY: as above.
    unsafe { Captured::note(environment, status, category, message) }
}

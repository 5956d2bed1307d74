//! The raw pointer operations every FMI call of either standard starts from: an importer's
//! string, and its arrays as slices. `unsafe` stays here, narrowed to the operation.

use core::ffi::{CStr, c_char};

/// The importer's string as text, or `None` for null.
///
/// # Safety
/// `s` is null or a NUL-terminated string.
pub unsafe fn text(s: *const c_char) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: by the contract above.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
}

/// The importer's array as a slice; empty for `n == 0` or null.
///
/// # Safety
/// Valid for `n` elements if `n > 0` and `p` is not null.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 || p.is_null() {
        &[]
    } else {
        // SAFETY: by the contract above.
        unsafe { core::slice::from_raw_parts(p, n) }
    }
}

/// # Safety
/// As `slice`, for writing, and not aliased by any other slice.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> &'a mut [T] {
    if n == 0 || p.is_null() {
        &mut []
    } else {
        // SAFETY: by the contract above.
        unsafe { core::slice::from_raw_parts_mut(p, n) }
    }
}

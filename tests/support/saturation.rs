//! The controller set up to log its saturation warning, for the no-allocation tests of both
//! standards: a command limit of 1 mV against a 1 rad reference puts `u` at `u_max` from the first
//! sample, so the warning ("u has been at +-u_max ...") comes once, after more than 1 s of samples.
//! Each test registers its standard's logger with a [`Warnings`] as the environment.
//!
//! Shared by `tests/no_alloc.rs` and `tests/fmi3_no_alloc.rs` (`#[path]`).

use std::ffi::c_void;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `u_max` and `theta_ref`, set to [`VALUES`] before initialization.
pub const VALUE_REFERENCES: [u32; 2] = [tsmcspo::vr::u_max, tsmcspo::vr::theta_ref];
pub const VALUES: [f64; 2] = [1e-3, 1.0];
/// The default sample period `Ts`, and the samples run: 2 s, the warning's sample well inside.
pub const TS: f64 = 0.002;
pub const SAMPLES: usize = 1000;

/// The warnings an instance's logger received, counted without allocating.
#[derive(Default)]
pub struct Warnings(AtomicUsize);

impl Warnings {
    /// The instance environment to register with the logger.
    pub fn environment(&self) -> *mut c_void {
        self as *const Warnings as *mut c_void
    }

    /// For a logger: counts the message if it is a warning.
    ///
    /// # Safety
    /// `environment` is null or from [`Warnings::environment`] of a live `Warnings`.
    pub unsafe fn note(environment: *mut c_void, is_warning: bool) {
        // SAFETY: by the contract above.
        if let Some(w) = unsafe { (environment as *const Warnings).as_ref() }
            && is_warning
        {
            w.0.fetch_add(1, Ordering::SeqCst);
        }
    }

    pub fn count(&self) -> usize {
        self.0.load(Ordering::SeqCst)
    }
}

//! What tests of FMUs share, for any FMU, in one place:
//! - [`capture`]: a logger that keeps every message an FMU logs (FMI 2.0 and FMI 3.0);
//! - [`alloc`]: a global allocator that counts the allocations of one thread;
//! - `fmi2`, `fmi3` (feature `loaders`): the raw C API of a packed FMU, its shared library loaded
//!   from the archive, with the capturing logger registered;
//! - `state_matrix` (feature `loaders`): every function of a C API called in every state,
//!   against the standard.
//!
//! A dev-dependency only: it is never part of an FMU. A failed load or call fails the test that
//! made it, so the helpers panic with the reason. The helpers that take an instance pass it to
//! the FMU as the test got it from the FMU, so they are not `unsafe` to call.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(clippy::not_unsafe_ptr_arg_deref)]

pub mod alloc;
pub mod capture;
#[cfg(feature = "loaders")]
pub mod fmi2;
#[cfg(feature = "loaders")]
pub mod fmi3;
#[cfg(feature = "loaders")]
pub mod state_matrix;

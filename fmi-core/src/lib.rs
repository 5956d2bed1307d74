//! The FMI machinery written once, under both standards' layers (`fmi2`, `fmi3`).
//!
//! An FMU is a small, pure Rust [`Model`] plus one variable table ([`ModelDescription`]); a
//! layer turns it into a standard's C API over the one [`instance::Instance`] of this crate,
//! generic over the standard ([`instance::Standard`]) and the model. What is here names no
//! standard's C types:
//! - [`description`]: the table types, the single source of truth of the interface;
//! - `codegen` (feature `codegen`, build time only): the table's checks, the value struct, the
//!   XML writer and the documentation page every standard's generator shares, and the one
//!   entry of a build script (`codegen::Fmu::generate`);
//! - [`model`]: the trait a model implements, with no FFI in sight;
//! - [`model_exchange`]: what a model adds for Model Exchange (its states, derivatives, event
//!   indicators);
//! - [`instance`]: the instance and the body of every function both standards have: the frame
//!   of each call (state check, panic guard, error transitions), get/set, FMU states, the Model
//!   Exchange functions, logging;
//! - [`rules`] (who may set what, refusals, range checks), [`step`] (where a Co-Simulation step
//!   may start), [`state`] (the FMU-state format), [`log_filter`] (which log categories pass),
//!   [`message`] (logger messages on a stack buffer), [`panics`], [`raw`] (the pointer
//!   operations), [`text`], [`hash`], [`resource`], [`units`].
//!
//! Every `unsafe` block says why it is sound, and no slice is indexed (a panic there would be
//! a Fatal status): the crate denies both beyond the workspace's lint wall.
#![deny(clippy::undocumented_unsafe_blocks, clippy::indexing_slicing)]

#[cfg(feature = "codegen")]
pub mod codegen;
pub mod description;
mod export;
#[cfg(any(test, feature = "test-support"))]
#[doc(hidden)]
pub mod fixture;
pub mod hash;
pub mod instance;
pub mod log_filter;
pub mod message;
pub mod model;
pub mod model_exchange;
pub mod panics;
pub mod raw;
pub mod resource;
pub mod rules;
pub mod state;
pub mod step;
pub mod text;
pub mod units;

pub use description::ModelDescription;
pub use instance::{Interface, State, Status};
pub use model::{Clock, ErrorKind, Log, Model, ModelError, NoLog, VariableValues, require};
pub use state::{StateError, StateReader, StateWriter};
pub use text::Num;

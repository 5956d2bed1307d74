//! The FMI 2.0 layer (Co-Simulation, and Model Exchange for a [`model_exchange::ContinuousModel`]),
//! written once for every FMU over it.
//!
//! An FMU is a small, pure Rust [`Model`] plus one variable table ([`ModelDescription`]). This
//! crate turns it into the complete FMI 2.0 CS C API:
//! - [`description`]: the table types, the single source of truth of the interface;
//! - [`codegen`] (feature `codegen`, build time only): `modelDescription.xml`, the GUID and the
//!   Rust value struct, all generated from the table;
//! - [`model`]: the trait a model implements, with no FFI in sight;
//! - [`model_exchange`]: what a model adds for Model Exchange (its states, derivatives, event
//!   indicators), shared with the `fmi3` layer;
//! - [`instance`]: the state machine, with its seams `log`, `values` (get/set), `fmu_state`
//!   (snapshots and their serialization), `model_exchange` (the ME functions) and `unsupported`;
//! - [`export_fmi2!`]: the `extern "C"` entry points of one FMU, each catching panics.
//!
//! What the `fmi3` layer uses of this crate names nothing of FMI 2.0: [`frame`] (the state
//! check, panic guard and error transitions of every call), [`panics`], [`raw`] (the pointer
//! operations), [`message`] (logger messages on a stack buffer), [`log_filter`] (which log
//! categories pass), [`rules`] (who may set what,
//! refusals, range checks), [`step`] (where a Co-Simulation step may start), [`model_exchange`], [`state`] (the FMU-state format) and, at build
//! time, `codegen::xml`. One copy of each, so both standards behave alike.
//!
//! Every `unsafe` block says why it is sound, and no slice is indexed (a panic there would be
//! an fmi2Fatal): the layer denies both beyond the workspace's lint wall.
#![deny(clippy::undocumented_unsafe_blocks, clippy::indexing_slicing)]

#[cfg(feature = "codegen")]
pub mod codegen;
pub mod description;
pub mod ffi;
#[cfg(any(test, feature = "test-support"))]
#[doc(hidden)]
pub mod fixture;
pub mod frame;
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

mod export;

pub use description::ModelDescription;
pub use model::{ErrorKind, Log, Model, ModelError, NoLog, VariableValues, require};
pub use state::{StateError, StateReader, StateWriter};
pub use text::Num;

//! The FMI 2.0 layer (Co-Simulation, and Model Exchange for a
//! [`ContinuousModel`](fmi_core::model_exchange::ContinuousModel)), over the one instance of
//! `fmi_core`.
//!
//! An FMU is a small, pure Rust [`fmi_core::Model`] plus one variable table
//! ([`fmi_core::ModelDescription`]). This crate turns it into the complete FMI 2.0 C API:
//! - [`capabilities`]: what the layer provides, declared once for the XML and the refusals;
//! - [`codegen`] (feature `codegen`, build time only): the FMI 2.0 generator of
//!   `modelDescription.xml`, its GUID and documentation page, one `fmi_core::codegen::Generator`;
//! - [`instance`]: FMI 2.0 as the core's instance sees it ([`instance::Fmi2`]), its table of
//!   the states each function is allowed in, and each function over the core's bodies;
//! - [`export_fmi2!`]: the `extern "C"` entry points of one FMU.
//!
//! Every `unsafe` block says why it is sound, and no slice is indexed (a panic there would be
//! an fmi2Fatal): the layer denies both beyond the workspace's lint wall.
#![deny(clippy::undocumented_unsafe_blocks, clippy::indexing_slicing)]

pub mod capabilities;
#[cfg(feature = "codegen")]
pub mod codegen;
pub mod ffi;
pub mod instance;

mod export;

/// The core, for the entry points `export_fmi2!` and `export_fmi3!` expand to.
#[doc(hidden)]
pub use fmi_core as __core;

//! The Model Exchange side of a model, the same for both standards: one trait and one state
//! table in `fmi_core`.

pub use fmi_core::model_exchange::*;

//! The native FMI 2.0 master of the TSMCSPO closed loop.
//!
//! It loads the packed controller FMU `tsmcspo.fmu` and plant FMU `hydraulic_servo.fmu`
//! ([`archive`]: unpacked, the description read by `fmi_description` as the FMI XSDs read it)
//! through the FMI 2.0 C API (the `fmi` crate's raw bindings), couples them every 2 ms as INTERFACE.md says
//! ([`coupling`]), computes the paper's Table 2 ([`metrics`](mod@metrics)), identifies J1 and D1 of eq. 32
//! from any plant FMU ([`ident`]) and measures the observer's Figure 2 ([`bode`]). Any other
//! plant FMU couples through a [`mapping`] of its variables, and a plant may be an SSP system of
//! FMI 2.0 and 3.0 Co-Simulation FMUs ([`plant`], [`system`], [`gauss_seidel`]). Nothing here runs the
//! Rust models: the FMUs are the only way in (the controller crate is linked for its design
//! rules only, which [`ident`] applies to its recommendation).

pub mod archive;
pub mod bode;
pub mod clocked;
pub mod coupling;
pub mod fmu;
pub mod gauss_seidel;
pub mod ident;
pub mod linalg;
pub mod mapping;
pub mod metrics;
pub mod plant;
pub mod replay;
pub mod scenarios;
pub mod system;
pub mod wrapper;

pub type Result<T = ()> = std::result::Result<T, Box<dyn std::error::Error + Send + Sync>>;

pub use coupling::{LoopConfig, ReferenceSamples, Trace, run_loop};
pub use fmu::{Fmu, Slave, Value};
pub use mapping::Mapping;
pub use metrics::{Metrics, metrics};

pub use devtools::paths::{fmu_dir, target_dir, workspace_root};
use std::path::PathBuf;

/// Where the demo writes its CSVs and plots.
pub fn demo_dir() -> PathBuf {
    target_dir().join("demo")
}

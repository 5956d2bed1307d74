//! The native FMI 2.0 and 3.0 master of the TSMCSPO closed loop.
//!
//! It loads the packed controller FMU `tsmcspo.fmu` and any plant: one FMU, or an SSP system of
//! FMI 2.0 and 3.0 Co-Simulation FMUs. It couples them every 2 ms as INTERFACE.md says, computes
//! the paper's Table 2 ([`metrics`](mod@metrics)), identifies J1 and D1 of eq. 32 from any plant
//! ([`ident`]) and measures the observer's Figure 2 ([`bode`]). Nothing here runs the Rust
//! models: the FMUs are the only way in (the controller crate is linked for its design rules
//! only, which [`ident`] applies to its recommendation).
//!
//! In layers, each using only the ones before it:
//! - [`import`]: FMI 2.0/3.0 archives unpacked, descriptions read by `fmi_description`,
//!   binaries called through the raw C API;
//! - [`ssp`]: SSP systems read by `ssp_description`, resolved for a master ([`system::Flat`]);
//! - [`plant`]: what the loops drive (the traits, the FMU plant, the system plant, the
//!   amplifier's insertion), the [`mapping`] of a plant to the controller and the [`wrapper`];
//! - [`cosim`]: the Gauss-Seidel master of a system and the transformations between FMUs;
//! - [`closed_loop`]: the loop, its replay, the demo's scenarios and the Table 2
//!   [`metrics`](mod@metrics);
//! - [`analysis`], beside the loop: the identification ([`ident`]) and the Bode check;
//! - the command line (`src/bin`), one module per command.

// The layers, each using only those above it in this list.
pub mod analysis;
pub mod closed_loop;
pub mod cosim;
pub mod import;
pub mod plant;
pub mod ssp;

// The modules under their names before the layers, for the command line, tests and benches.
pub use analysis::{bode, identify as ident, linalg};
pub use closed_loop::{coupling, metrics, replay, scenarios};
pub use cosim::gauss_seidel;
pub use import::{archive, clocked, fmu};
pub use plant::{mapping, wrapper};
pub use ssp::system;

pub type Result<T = ()> = std::result::Result<T, Box<dyn std::error::Error + Send + Sync>>;

pub use coupling::{LoopConfig, ReferenceSamples, Trace, run_loop};
pub use fmu::{Fmu, Slave, Value};
pub use mapping::Mapping;
pub use metrics::{Metrics, metrics};

pub use import::locate::{fmu_dir, target_dir, workspace_root};
use std::path::PathBuf;

/// Where the demo writes its CSVs and plots.
pub fn demo_dir() -> PathBuf {
    target_dir().join("demo")
}

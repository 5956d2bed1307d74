//! The model of the paper's hydraulic servo (Wang et al. 2019, Section 3.1), without FMI: the
//! plant FMU `hydraulic_servo` (plant/) and the two halves of the plant split at the
//! valve/cylinder seam (plant/valve, plant/cylinder) run these equations and read this table.
//!
//! - [`variables`]: the variable table (interface, parameters, units), the one source of truth
//!   of every FMU of the plant; [`state_table`]: its Model Exchange states and event indicators;
//! - [`Values`]: the value of every variable, generated from the table (a reviewed copy,
//!   `src/values.rs`, which tests/values.rs keeps equal to the generator's output);
//! - [`params`]: parameters as the equations use them, and their checks;
//! - [`valve`]: the critically lapped 4/3 servo valve (flow terms of eq. 28);
//! - [`nonlinear`]: model 2, cylinder + link (eq. 25-28);
//! - [`reduced`]: model 1, the identified 2nd-order model (eq. 32, 35);
//! - [`integrator`]: the DOPRI5 embedded pair with step control;
//! - [`encoder`]: the encoder's quantization of theta.

pub mod encoder;
pub mod integrator;
pub mod nonlinear;
pub mod params;
pub mod reduced;
pub mod state_table;
mod values;
pub mod valve;
pub mod variables;

pub use values::{Values, enums, vr};

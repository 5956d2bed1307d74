//! The seam of the plant `hydraulic_servo` split into a valve FMU (plant/valve) and a cylinder
//! FMU (plant/cylinder): what the two halves share, written once.
//!
//! - [`valve`], [`cylinder`]: each half's variable table, whose parameters and outputs are the
//!   plant's rows (`hydraulic_servo_model::variables`);
//! - the macros `split_plant_fmu!` and `split_plant_model_items!`: what either half declares
//!   around its model (its generated code, its FMI 2.0 and FMI 3.0 exports, the items of its
//!   `fmi_core::Model` both have alike);
//! - `build` (feature `codegen`): either half's build script.
//!
//! The equations are the plant's own (`hydraulic_servo_model`), so the two halves coupled by a
//! master are the plant's model with a coupling error, which is what they are for.

#[cfg(feature = "codegen")]
pub mod build;
pub mod cylinder;
mod fmu;
pub mod valve;

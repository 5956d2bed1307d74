//! The plant's equations and parameter struct, from the plant's own source files.
//! The files are the plant's (plant/src); they name their siblings through `super`.

include!(concat!(env!("OUT_DIR"), "/plant_values.rs"));

#[path = "../../src/params.rs"]
pub mod params;

#[path = "../../src/valve.rs"]
pub mod valve;

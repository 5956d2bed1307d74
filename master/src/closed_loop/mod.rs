//! The closed loop: the controller FMU and a plant coupled every communication step
//! ([`coupling`]), its replay, and the scenarios the demo runs.

pub mod coupling;
pub mod replay;
pub mod scenarios;

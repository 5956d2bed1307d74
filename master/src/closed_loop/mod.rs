//! The closed loop: the controller FMU and a plant coupled every communication step
//! ([`coupling`]), its replay, the scenarios the demo runs, and the Table 2 figures of a trace
//! ([`metrics`](mod@metrics)).

pub mod coupling;
pub mod metrics;
pub mod replay;
pub mod scenarios;

//! SSP systems: read by `ssp_description`, resolved here for a master ([`system::Flat`]).

pub mod system;

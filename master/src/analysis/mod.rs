//! What the master measures of a plant and of the controller: the least squares the
//! identification fits with, and the observer's Bode check.

pub mod bode;
pub mod linalg;

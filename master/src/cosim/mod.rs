//! Co-simulation: the Gauss-Seidel stepping of a system's components, and the linear
//! transformations on the way between two FMUs.

pub mod gauss_seidel;

use crate::plant::mapping::Port;

/// `gain·x + offset`, exactly `x` for the identity (so the own plant's loop is bit for bit
/// the same through a mapping: −0.0 stays −0.0).
pub fn transform(port: &Port, x: f64) -> f64 {
    if port.gain == 1.0 && port.offset == 0.0 {
        x
    } else {
        port.gain * x + port.offset
    }
}

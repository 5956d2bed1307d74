//! What the master measures of a plant and of the controller: the identification of J1 and D1
//! and the parameters it recommends, the least squares it fits with, and the observer's Bode
//! check. It sits beside the closed loop: it may use the loop, the loop never uses it.

pub mod bode;
pub mod identify;
pub mod linalg;

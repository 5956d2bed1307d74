//! The rule of a Co-Simulation step, the same in FMI 2.0 and FMI 3.0: a finite step of positive
//! size that starts where the last one ended (or at the start time, or at the time of a
//! restored FMU state). Each layer logs the message with its own status.

use crate::text::Num;

/// `None` if a step over [t, t + h) may start after a last step that ended at `expected`, else
/// why not. `set_state` names the layer's function that goes back in time.
pub fn refuse_step(t: f64, h: f64, expected: f64, set_state: &str) -> Option<String> {
    if !(t.is_finite() && h.is_finite() && h > 0.0) {
        return Some(format!(
            "currentCommunicationPoint = {} and communicationStepSize = {}: both must be finite and the step > 0",
            Num(t),
            Num(h)
        ));
    }
    // Within the rounding of a master's t += h.
    let tolerance = 1e-9 * expected.abs().max(h).max(1.0);
    if (t - expected).abs() <= tolerance {
        return None;
    }
    let what = if t < expected {
        "goes back in time"
    } else {
        "leaves a gap"
    };
    Some(format!(
        "currentCommunicationPoint = {} {what}: the last step ended at {} (the FMU cannot skip or repeat time; use {set_state} to go back)",
        Num(t),
        Num(expected)
    ))
}

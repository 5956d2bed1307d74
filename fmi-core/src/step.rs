//! The rule of a Co-Simulation step, the same in FMI 2.0 and FMI 3.0: a finite step of positive
//! size that starts where the last one ended (or at the start time, or at the time of a
//! restored FMU state). Each layer logs the message with its own status.

use crate::text::Num;

/// `None` if a step over [t, t + h) may start after a last step that ended at `expected`, else
/// why not. `set_state` names the layer's function that goes back in time. Inlined: the
/// every-step answer is three comparisons, the rule in full and its message are out of line.
#[inline(always)]
pub fn refuse_step(t: f64, h: f64, expected: f64, set_state: &str) -> Option<String> {
    // Enough for the rule: a finite tolerance makes `expected` and `h` finite, and `t` within
    // it of `expected` is finite too. Whatever this does not accept, `why_not` decides.
    let tolerance = tolerance(h, expected);
    if h > 0.0 && tolerance < f64::INFINITY && (t - expected).abs() <= tolerance {
        return None;
    }
    why_not(t, h, expected, set_state)
}

/// How far from `expected` a step may start: the rounding of a master's t += h,
/// 1e-9·max(|expected|, h, 1).
#[inline(always)]
fn tolerance(h: f64, expected: f64) -> f64 {
    // Plain comparisons (one instruction each): where `expected` is NaN, so is `t - expected`,
    // and no tolerance accepts it, as with `f64::max`.
    let scale = expected.abs();
    let scale = if scale > h { scale } else { h };
    1e-9 * if scale > 1.0 { scale } else { 1.0 }
}

/// The rule in full, and why a step breaks it.
#[cold]
#[inline(never)]
fn why_not(t: f64, h: f64, expected: f64, set_state: &str) -> Option<String> {
    if !(t.is_finite() && h.is_finite() && h > 0.0) {
        return Some(format!(
            "currentCommunicationPoint = {} and communicationStepSize = {}: both must be finite and the step > 0",
            Num(t),
            Num(h)
        ));
    }
    if (t - expected).abs() <= tolerance(h, expected) {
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

//! The amplifier card as plain Rust: no FMI, no allocation.
//!
//! Over a communication step [t, t + h) with the command u held:
//!
//! ```text
//! u_r  = the ramp toward u at t + h, |du_r/dt| <= slew_rate   (u_r = u when slew_rate = 0)
//! i_c  = 0                                          for |u_r| <= u_threshold
//!        sign(u_r)·min(i_jump + gain·|u_r|, i_max)  otherwise
//! i_s  = clamp(i_c + d̄, −i_max, i_max)              d̄ = mean of A·sin(2π·f·τ) over [t, t + h]
//! i_a  = max(i_s, 0),   i_b = max(−i_s, 0)
//! ```
//!
//! **Ramp.** Closed form in time: when the command changes at t0 the ramp restarts from its
//! value there, and at every later time T it is `from + clamp(u − from, ±slew_rate·(T − t0))`.
//! So with the command held, the ramp at a communication point does not depend on how the time
//! since t0 was cut into steps: bit for bit the same for any step sizes at their common points,
//! wherever those points are the same numbers in both runs (binary-fraction steps are; with
//! 2 ms and 1 ms a master's k·h may differ in the last bit at a common instant, and the ramp by
//! as much).
//!
//! **Dither with a communication step.** A master holds each output over the step, so a
//! current that changes within the step cannot reach the valve. The card gives the valve the
//! dither's mean over the step, A·sin(ω(t + h/2))·sinc(ωh/2): the charge ∫ d dt it delivers up
//! to any communication point is exactly that of the continuous dither, whatever the step sizes
//! (the sum over any partition telescopes to A·(cos ωt0 − cos ωT)/ω). For h well below the
//! period this is the sine sampled at mid-step; as h approaches the period the dither fades, and
//! at h a multiple of it, it is 0. That is the truth of a zero-order-hold coupling: a dither at
//! or above 1/(2h) cannot be carried by it, and the mean never aliases it into a slow beat (a
//! sampled sine would). The dither's phase is 0 at t = 0, so it is deterministic in time.
//! Being a mean, it depends on the step by definition; the command path above does not.

/// The card's settings (the FMU's parameters), SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// A/V
    pub gain: f64,
    /// V
    pub u_threshold: f64,
    /// A
    pub i_jump: f64,
    /// A
    pub i_max: f64,
    /// V/s; 0: no ramp
    pub slew_rate: f64,
    /// A; 0: no dither
    pub dither_amplitude: f64,
    /// Hz
    pub dither_frequency: f64,
}

/// The signed current of the command path for a (ramped) command u: dead band, jump, gain,
/// saturation. Odd in u.
#[inline]
pub fn command_current(s: &Settings, u: f64) -> f64 {
    let magnitude = u.abs();
    if magnitude <= s.u_threshold || magnitude == 0.0 {
        return 0.0;
    }
    (s.i_jump + s.gain * magnitude).min(s.i_max).copysign(u)
}

/// The mean over [t, t + h] of the dither A·sin(2π·f·τ) (A·sin(2π·f·t) for h = 0).
#[inline]
pub fn dither_mean(s: &Settings, t: f64, h: f64) -> f64 {
    if s.dither_amplitude == 0.0 {
        return 0.0;
    }
    let w = 2.0 * core::f64::consts::PI * s.dither_frequency;
    let half = 0.5 * w * h;
    // sin(x)/x, its series where the quotient would lose digits.
    let sinc = if half.abs() < 1e-4 {
        1.0 - half * half / 6.0
    } else {
        libm::sin(half) / half
    };
    s.dither_amplitude * libm::sin(w * (t + 0.5 * h)) * sinc
}

/// The command ramp (slew-rate limit) in closed form; see the module documentation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ramp {
    /// The ramp's value when the command last changed.
    pub from: f64,
    /// When the command last changed.
    pub since: f64,
    /// The command the ramp runs toward.
    pub target: f64,
    /// The ramp's value at the last communication point.
    pub value: f64,
}

impl Ramp {
    /// At rest on command u at time t.
    pub fn settled(u: f64, t: f64) -> Ramp {
        Ramp {
            from: u,
            since: t,
            target: u,
            value: u,
        }
    }

    /// The ramp at t_end, with the command `target` set at t and held.
    pub fn advance(&mut self, target: f64, t: f64, t_end: f64, slew_rate: f64) {
        if slew_rate == 0.0 {
            *self = Ramp::settled(target, t_end);
            return;
        }
        if target != self.target {
            *self = Ramp {
                from: self.value,
                since: t,
                target,
                value: self.value,
            };
        }
        let reach = slew_rate * (t_end - self.since);
        let distance = self.target - self.from;
        self.value = if distance.abs() <= reach {
            self.target
        } else {
            self.from + reach.copysign(distance)
        };
    }
}

impl Ramp {
    /// The ramp's invariants at `time`, the end of the last step, for a run started at
    /// `start_time`, which a restored state must keep: the command last changed within the
    /// run, and the ramp lies on its way from `from` to `target` (up to rounding).
    pub fn check(&self, start_time: f64, time: f64) -> Result<(), String> {
        use fmi_core::Num;
        if !(self.since >= start_time && self.since <= time) {
            return Err(format!(
                "the ramp's start since = {} s lies outside the run [{}, {}] s",
                Num(self.since),
                Num(start_time),
                Num(time)
            ));
        }
        let (low, high) = (self.from.min(self.target), self.from.max(self.target));
        let rounding = 4.0 * f64::EPSILON * high.abs().max(low.abs());
        if !(self.value >= low - rounding && self.value <= high + rounding) {
            return Err(format!(
                "the ramp's value u_ramped = {} V lies outside its way from {} V to the command {} V",
                Num(self.value),
                Num(self.from),
                Num(self.target)
            ));
        }
        Ok(())
    }
}

/// The card's outputs after a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Currents {
    pub i_a: f64,
    pub i_b: f64,
    pub i_signed: f64,
    pub u_ramped: f64,
}

/// The outputs for the ramped command u_r over the step [t, t + h].
#[inline]
pub fn currents(s: &Settings, u_ramped: f64, t: f64, h: f64) -> Currents {
    let i_signed = (command_current(s, u_ramped) + dither_mean(s, t, h)).clamp(-s.i_max, s.i_max);
    Currents {
        i_a: i_signed.max(0.0),
        i_b: (-i_signed).max(0.0),
        i_signed,
        u_ramped,
    }
}

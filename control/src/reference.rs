//! The built-in reference: the paper's Figure 6, which its text gives only in words (Section 4):
//! a ramp up to 5 s, then ramp plus a 3 rad/s sinusoid up to 45° at 19.7 s, down to 15° at 25 s,
//! 15° from then on. The reading implemented here (`docs/errata.md`):
//!
//! ```text
//! t < 0          θd = 0                                  (before the trajectory starts)
//! 0 ≤ t < 5      θd = v·t
//! 5 ≤ t < 19.7   θd = v·t − A·(1 − cos 3(t − 5))
//! 19.7 ≤ t < 25  θd = cubic Hermite from (45°, θ̇d(19.7⁻)) to (15°, 0)
//! 25 ≤ t         θd = 15°
//! ```
//! with A = 5° and v = [45° + A·(1 − cos(3·14.7))]/19.7 = 2.2860°/s, so that θd(19.7) = 45°
//! exactly. θd and θ̇d are continuous (C¹) from t = 0 on; θ̈d steps at 5, 19.7 and 25 s (by
//! −9A, and at the ends of the cubic), which the laws feed forward without error at the sample
//! instants. All derivatives are analytic. `theta_d0` is added to θd.

/// The constants of the Figure 6 trajectory, computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Figure6 {
    /// ramp slope v [rad/s]
    pub v: f64,
    /// sinusoid amplitude A \[rad\]
    pub a: f64,
    /// cubic on [19.7, 25): θd = c0 + c1 τ + c2 τ² + c3 τ³, τ = t − 19.7
    c: [f64; 4],
}

/// Breakpoints of the trajectory \[s\].
pub const T_SINE: f64 = 5.0;
pub const T_PEAK: f64 = 19.7;
pub const T_STEP: f64 = 25.0;
/// Angular frequency of the sinusoid [rad/s] (Section 4: 3 rad/s, 0.477 Hz).
pub const W: f64 = 3.0;

impl Default for Figure6 {
    fn default() -> Self {
        Self::new()
    }
}

impl Figure6 {
    pub fn new() -> Self {
        let deg = core::f64::consts::PI / 180.0;
        let peak = 45.0 * deg;
        let low = 15.0 * deg;
        let a = 5.0 * deg;
        let tp = T_PEAK - T_SINE;
        let v = (peak + a * (1.0 - libm::cos(W * tp))) / T_PEAK;
        // Hermite cubic from (peak, m0) at 19.7 s to (low, 0) at 25 s.
        let m0 = v - W * a * libm::sin(W * tp);
        let m1 = 0.0;
        let t = T_STEP - T_PEAK;
        let c2 = (3.0 * (low - peak) - (2.0 * m0 + m1) * t) / (t * t);
        let c3 = (2.0 * (peak - low) + (m0 + m1) * t) / (t * t * t);
        Figure6 {
            v,
            a,
            c: [peak, m0, c2, c3],
        }
    }

    /// (θd, θ̇d, θ̈d) at time t, without the offset.
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        if t < 0.0 {
            (0.0, 0.0, 0.0)
        } else if t < T_SINE {
            (self.v * t, self.v, 0.0)
        } else if t < T_PEAK {
            let (s, c) = libm::sincos(W * (t - T_SINE));
            (
                self.v * t - self.a * (1.0 - c),
                self.v - W * self.a * s,
                -W * W * self.a * c,
            )
        } else if t < T_STEP {
            let tau = t - T_PEAK;
            let [c0, c1, c2, c3] = self.c;
            (
                c0 + tau * (c1 + tau * (c2 + tau * c3)),
                c1 + tau * (2.0 * c2 + 3.0 * tau * c3),
                2.0 * c2 + 6.0 * tau * c3,
            )
        } else {
            (self.c[0] + self.cubic_drop(), 0.0, 0.0)
        }
    }

    /// θd(25) − θd(19.7) of the cubic, i.e. −30°, computed from the coefficients.
    fn cubic_drop(&self) -> f64 {
        let t = T_STEP - T_PEAK;
        let [_, c1, c2, c3] = self.c;
        t * (c1 + t * (c2 + t * c3))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn deg(x: f64) -> f64 {
        x.to_degrees()
    }

    #[test]
    fn magnitudes_of_figure_6() {
        let f = Figure6::new();
        assert!((deg(f.v) - 2.286).abs() < 5e-4, "v = {}°/s", deg(f.v));
        assert!((deg(f.at(T_PEAK).0) - 45.0).abs() < 1e-12);
        assert!((deg(f.at(T_STEP).0) - 15.0).abs() < 1e-12);
        assert!((deg(f.at(40.0).0) - 15.0).abs() < 1e-12);
        assert_eq!(f.at(0.0).0, 0.0);
        // θ̇d(19.7⁻) = 0.525°/s > 0, so the C¹ cubic rises 0.02° above 45° before it drops
        let mut t = 0.0;
        let mut peak: f64 = 0.0;
        while t < 40.0 {
            peak = peak.max(deg(f.at(t).0));
            t += 0.001;
        }
        assert!(peak > 45.0 && peak < 45.025, "peak {peak}°");
        assert!(
            (deg(f.at(T_PEAK).1) - 0.5254).abs() < 1e-3,
            "{}",
            deg(f.at(T_PEAK).1)
        );
    }

    #[test]
    fn continuous_to_first_order() {
        let f = Figure6::new();
        for tb in [T_SINE, T_PEAK, T_STEP] {
            let (a, b) = (f.at(tb - 1e-9), f.at(tb));
            assert!((a.0 - b.0).abs() < 1e-9, "θd jumps at {tb}");
            assert!(
                (a.1 - b.1).abs() < 1e-8,
                "θ̇d jumps at {tb}: {} {}",
                a.1,
                b.1
            );
        }
    }

    #[test]
    fn derivatives_are_consistent() {
        let f = Figure6::new();
        let hstep = 1e-6;
        let mut t = 0.01;
        while t < 30.0 {
            let near = [T_SINE, T_PEAK, T_STEP]
                .iter()
                .any(|&b| (t - b).abs() < 2.0 * hstep);
            if !near {
                let (p, v, a) = f.at(t);
                let (pp, vp, _) = f.at(t + hstep);
                let (pm, vm, _) = f.at(t - hstep);
                assert!((v - (pp - pm) / (2.0 * hstep)).abs() < 1e-7, "θ̇d at {t}");
                assert!((a - (vp - vm) / (2.0 * hstep)).abs() < 1e-6, "θ̈d at {t}");
                let _ = p;
            }
            t += 0.0137;
        }
    }
}

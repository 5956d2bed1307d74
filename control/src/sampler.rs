//! Sampled-data scheduling: the law runs at the sample instants t_k = t0 + k·Ts, k = 0, 1, ...,
//! counted by an integer from the start time t0, so that the instants do not depend on the
//! communication steps at all (never a running sum of steps).
//!
//! A step [t, t + h) runs every sample instant that is not yet done and lies before t + h.
//! Communication points are floating-point sums in the master (0.0007·20 may come out as
//! 0.013999999999999999 or 0.014000000000000002), so an instant within a tolerance
//! `tol = 1e-6·Ts + 4ε·|t + h|` of the end of the step counts as the end of the step and
//! belongs to the next one: its input is the one the master sets at that point.

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampler {
    /// start time t0 \[s\]
    pub t0: f64,
    /// sample period Ts \[s\]
    pub ts: f64,
    /// index of the next sample instant not yet run
    pub next: u64,
}

impl Sampler {
    pub fn new(t0: f64, ts: f64) -> Self {
        Sampler { t0, ts, next: 0 }
    }

    /// t_k = t0 + k·Ts.
    #[inline]
    pub fn instant(&self, k: u64) -> f64 {
        self.t0 + k as f64 * self.ts
    }

    /// The next instant to run in a step that ends at `t_end`, if it lies before `t_end`
    /// (minus the rounding tolerance). Call `done` after running it.
    #[inline]
    pub fn due(&self, t_end: f64) -> Option<f64> {
        let tk = self.instant(self.next);
        let tol = 1e-6 * self.ts + 4.0 * f64::EPSILON * t_end.abs();
        (tk < t_end - tol).then_some(tk)
    }

    #[inline]
    pub fn done(&mut self) {
        self.next += 1;
    }

    /// Whether a run can leave the sampler here at time `t`: every instant before `t` has
    /// run (`due` has none), and none after it. `t` is the end of a step, whose instant at `t`
    /// (within the tolerance of `due`) belongs to the next step, or with `ticked` the time of a
    /// tick just run, whose instant has run.
    pub fn stands_at(&self, t: f64, ticked: bool) -> bool {
        let tol = 1e-6 * self.ts + 4.0 * f64::EPSILON * t.abs();
        let none_after_t = match self.next.checked_sub(1) {
            None => true,
            Some(last) if ticked => self.instant(last) <= t + tol,
            Some(last) => self.instant(last) < t - tol,
        };
        self.due(t).is_none() && none_after_t
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// Runs steps of the given sizes from t0 and records, after each step, which sample
    /// indices it ran.
    fn schedule(t0: f64, ts: f64, steps: &[f64]) -> Vec<(f64, Vec<u64>)> {
        let mut s = Sampler::new(t0, ts);
        let mut t = t0;
        let mut out = Vec::new();
        for &h in steps {
            let mut ran = Vec::new();
            while s.due(t + h).is_some() {
                ran.push(s.next);
                s.done();
            }
            out.push((t, ran));
            t += h; // the master's running sum, with its rounding
        }
        out
    }

    #[test]
    fn h_equal_ts_runs_one_sample_per_step() {
        let r = schedule(0.0, 0.002, &[0.002; 20_000]);
        for (i, (_, ran)) in r.iter().enumerate() {
            assert_eq!(ran, &vec![i as u64]);
        }
    }

    #[test]
    fn h_smaller_than_ts_runs_each_sample_once_at_its_instant() {
        let h = 0.0007;
        let r = schedule(0.0, 0.002, &[h; 30_000]);
        let mut next = 0u64;
        for (t, ran) in &r {
            for &k in ran {
                assert_eq!(k, next);
                next += 1;
                let tk = k as f64 * 0.002;
                // the instant lies in [t, t + h) up to rounding
                assert!(
                    tk >= t - 1e-9 && tk < t + h + 1e-9,
                    "k = {k} in step at {t}"
                );
            }
        }
        assert_eq!(next, (30_000.0 * h / 0.002_f64).ceil() as u64);
    }

    #[test]
    fn multiples_and_odd_steps() {
        for h in [0.004, 0.01, 0.005, 0.0031] {
            let n = (20.0 / h) as usize;
            let r = schedule(1.5, 0.002, &vec![h; n]);
            let mut next = 0u64;
            for (t, ran) in &r {
                for &k in ran {
                    assert_eq!(k, next);
                    next += 1;
                    let tk = 1.5 + k as f64 * 0.002;
                    assert!(tk >= t - 1e-9 && tk < t + h + 1e-9);
                }
                // every instant before the step's end has run
                let end = t + h;
                let expected_done = ((end - 1.5) / 0.002 - 1e-6).ceil() as u64;
                assert_eq!(next, expected_done, "after step at {t}");
            }
        }
    }

    #[test]
    fn a_run_leaves_the_sampler_standing_at_its_time_and_nothing_else_does() {
        let mut s = Sampler::new(0.5, 0.002);
        let mut t = 0.5;
        for h in [0.0007, 0.002, 0.005, 0.0031].repeat(50) {
            while s.due(t + h).is_some() {
                s.done();
            }
            t += h;
            assert!(s.stands_at(t, false), "after the step to {t}");
            let ahead = Sampler {
                next: s.next + 1,
                ..s
            };
            assert!(!ahead.stands_at(t, false), "one sample ahead at {t}");
            if s.next > 0 {
                let behind = Sampler {
                    next: s.next - 1,
                    ..s
                };
                assert!(!behind.stands_at(t, false), "one sample behind at {t}");
            }
        }
        // Ticks: before the first and after each, at its instant.
        let mut tick = Sampler::new(0.0, 0.002);
        assert!(tick.stands_at(0.0, true));
        for k in 0..100 {
            let tk = tick.instant(k);
            tick.done();
            assert!(tick.stands_at(tk, true), "after the tick at {tk}");
            assert!(
                !Sampler {
                    next: k + 2,
                    ..tick
                }
                .stands_at(tk, true)
            );
            assert!(!Sampler { next: k, ..tick }.stands_at(tk + 0.002, true));
        }
        assert!(
            !Sampler {
                next: 1_000_000,
                ..tick
            }
            .stands_at(0.04, false)
        );
        assert!(!Sampler { t0: 1e300, ..tick }.stands_at(0.04, false));
    }

    #[test]
    fn sample_exactly_at_step_end_goes_to_next_step() {
        let mut s = Sampler::new(0.0, 0.002);
        assert_eq!(s.due(0.002), Some(0.0));
        s.done();
        assert_eq!(s.due(0.002), None); // t_1 = 0.002 belongs to [0.002, ...)
        assert_eq!(s.due(0.002 + 1e-12), None); // rounding above the end
        assert_eq!(s.due(0.0021), Some(0.002));
    }
}

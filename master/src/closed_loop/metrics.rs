//! The performance figures of the paper's Table 2. The paper does not define them; these are the
//! the project's definitions, all on the error e = θ − θd of the plant's exact angle, in degrees:
//!
//! - **max error**: max |e| for 1 s ≤ t < 25 s (the first second is the start-up transient:
//!   the plant starts at rest while the Figure 6 reference leaves t = 0 at 2.286°/s; it is
//!   reported separately as `startup`);
//! - **steady-state error**: |mean e| over the last 5 s;
//! - **undershoot**: the largest error after 1 s of the sign opposite to the max error's
//!   (reported as a magnitude; 0 when there is none);
//! - **settling time**: the last time the 0.1 s-averaged error (trailing mean over 0.1 s) is
//!   outside e_ss ± max(2 % of max error, 1e-4°), e_ss the signed mean over the last 5 s. It is
//!   the time of the last sample outside that band; the paper's step starts at 25 s.

/// Table 2's figures for one run, in degrees and seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    pub max_error: f64,
    pub t_max_error: f64,
    pub steady_state: f64,
    pub undershoot: f64,
    pub t_undershoot: f64,
    pub settling_time: f64,
    /// max |e| for t < 1 s, and when.
    pub startup: f64,
    pub t_startup: f64,
}

pub const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The figures of one trace (`t` in s, `e` in rad, equally spaced samples).
pub fn metrics(t: &[f64], e_rad: &[f64]) -> Metrics {
    metrics_window(t, e_rad, 1.0, 25.0)
}

/// As [`metrics`], with the max-error window [t_from, t_to).
pub fn metrics_window(t: &[f64], e_rad: &[f64], t_from: f64, t_to: f64) -> Metrics {
    let e: Vec<f64> = e_rad.iter().map(|x| x * DEG).collect();
    let n = t.len().min(e.len());
    let t_end = t.last().copied().unwrap_or(0.0);
    let h = if n > 1 { t[1] - t[0] } else { 1.0 };

    let mut max_error = 0.0_f64;
    let mut t_max_error = 0.0;
    let mut signed_max = 0.0;
    let mut startup = 0.0_f64;
    let mut t_startup = 0.0;
    for i in 0..n {
        let a = e[i].abs();
        if t[i] >= t_from && t[i] < t_to && a > max_error {
            max_error = a;
            t_max_error = t[i];
            signed_max = e[i];
        }
        if t[i] < t_from && a > startup {
            startup = a;
            t_startup = t[i];
        }
    }

    let ss: Vec<f64> = (0..n)
        .filter(|&i| t[i] >= t_end - 5.0 + 0.5 * h)
        .map(|i| e[i])
        .collect();
    let e_ss = if ss.is_empty() {
        0.0
    } else {
        ss.iter().sum::<f64>() / ss.len() as f64
    };

    let mut undershoot = 0.0_f64;
    let mut t_undershoot = 0.0;
    let sign = signed_max.signum();
    for i in 0..n {
        if t[i] >= t_from {
            let opposite = -sign * e[i];
            if opposite > undershoot {
                undershoot = opposite;
                t_undershoot = t[i];
            }
        }
    }

    // Trailing 0.1 s mean.
    let w = ((0.1 / h).round() as usize).max(1);
    let band = (0.02 * max_error).max(1e-4);
    let mut settling_time = t_from;
    let mut sum = 0.0;
    for i in 0..n {
        sum += e[i];
        if i >= w {
            sum -= e[i - w];
        }
        let count = (i + 1).min(w) as f64;
        let mean = sum / count;
        if t[i] >= t_from && (mean - e_ss).abs() > band {
            settling_time = t[i];
        }
    }

    Metrics {
        max_error,
        t_max_error,
        steady_state: e_ss.abs(),
        undershoot,
        t_undershoot,
        settling_time,
        startup,
        t_startup,
    }
}

/// What the tuner's objective and a real valve's constraints read, over the window
/// [t_from, t_to): the RMS error, how long the command sits at its limit, and how much it chatters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandFigures {
    /// sqrt(mean e²) over the window, in degrees.
    pub rms_error: f64,
    /// Time |u| ≥ u_max over the window, in s (samples at the limit × the step).
    pub time_saturated: f64,
    /// Sign changes of u per second of window (a zero sample keeps the previous sign).
    pub sign_changes_per_s: f64,
    /// Total variation Σ|u\[k\] − u\[k−1\]| per second of window, in V/s.
    pub variation_per_s: f64,
}

/// [`CommandFigures`] of a trace (`t` in s, `e` in rad, `u` in V, equally spaced samples).
pub fn command_figures(
    t: &[f64],
    e_rad: &[f64],
    u: &[f64],
    u_max: f64,
    t_from: f64,
    t_to: f64,
) -> CommandFigures {
    let n = t.len().min(e_rad.len()).min(u.len());
    let h = if n > 1 { t[1] - t[0] } else { 0.0 };
    let inside: Vec<usize> = (0..n).filter(|&i| t[i] >= t_from && t[i] < t_to).collect();
    let count = inside.len();
    // The window's duration as its samples cover it, so figures per second do not depend on
    // whether the last sample falls on t_to.
    let duration = count as f64 * h;
    let per_second = |x: f64| if duration > 0.0 { x / duration } else { 0.0 };
    let squares: f64 = inside.iter().map(|&i| (e_rad[i] * DEG).powi(2)).sum();
    let rms_error = if count > 0 {
        (squares / count as f64).sqrt()
    } else {
        0.0
    };
    let at_limit = inside.iter().filter(|&&i| u[i].abs() >= u_max).count();
    let mut sign_changes = 0usize;
    let mut last_sign = 0.0_f64;
    let mut variation = 0.0;
    for (k, &i) in inside.iter().enumerate() {
        let sign = if u[i] > 0.0 {
            1.0
        } else if u[i] < 0.0 {
            -1.0
        } else {
            0.0
        };
        if sign != 0.0 {
            if last_sign != 0.0 && sign != last_sign {
                sign_changes += 1;
            }
            last_sign = sign;
        }
        if k > 0 {
            variation += (u[i] - u[inside[k - 1]]).abs();
        }
    }
    CommandFigures {
        rms_error,
        time_saturated: at_limit as f64 * h,
        sign_changes_per_s: per_second(sign_changes as f64),
        variation_per_s: per_second(variation),
    }
}

/// The paper's Table 2, per law: max error, steady-state error, undershoot (None for "-"),
/// settling time.
pub const PAPER_TABLE2: [(&str, f64, f64, Option<f64>, f64); 4] = [
    ("SMC", 0.134, 0.0432, None, 25.28),
    ("SMCSPO", 0.0372, 0.0, Some(0.0466), 33.59),
    ("TSMC", 0.133, 0.0021, None, 24.18),
    ("TSMCSPO", 0.0042, 0.0, Some(0.0053), 29.75),
];

/// Table 2 as text: ours beside the paper's, one law per column pair.
pub fn table2(rows: &[(&str, Metrics)]) -> String {
    let mut s = String::new();
    s.push_str("Table 2 (ours | paper), degrees and seconds; e = theta - theta_d\n");
    s.push_str(&format!("{:<28}", "law"));
    for (name, _) in rows {
        s.push_str(&format!("{:>22}", name));
    }
    s.push('\n');
    let paper = |name: &str| PAPER_TABLE2.iter().find(|p| p.0 == name);
    let line = |label: &str, ours: &dyn Fn(&Metrics) -> String, theirs: &dyn Fn(&str) -> String| {
        let mut l = format!("{label:<28}");
        for (name, m) in rows {
            l.push_str(&format!(
                "{:>22}",
                format!("{} | {}", ours(m), theirs(name))
            ));
        }
        l.push('\n');
        l
    };
    s.push_str(&line(
        "max error, 1 s <= t < 25 s",
        &|m| format!("{:.4}", m.max_error),
        &|n| paper(n).map(|p| format!("{:.4}", p.1)).unwrap_or_default(),
    ));
    s.push_str(&line(
        "steady-state error",
        &|m| format!("{:.5}", m.steady_state),
        &|n| paper(n).map(|p| format!("{:.4}", p.2)).unwrap_or_default(),
    ));
    s.push_str(&line(
        "undershoot",
        &|m| format!("{:.4}", m.undershoot),
        &|n| {
            paper(n)
                .map(|p| p.3.map(|u| format!("{u:.4}")).unwrap_or_else(|| "-".into()))
                .unwrap_or_default()
        },
    ));
    s.push_str(&line(
        "settling time",
        &|m| format!("{:.2}", m.settling_time),
        &|n| paper(n).map(|p| format!("{:.2}", p.4)).unwrap_or_default(),
    ));
    s.push_str(&line(
        "(at t of max error)",
        &|m| format!("{:.2}", m.t_max_error),
        &|_| "".into(),
    ));
    s.push_str(&line(
        "start-up, t < 1 s (not in T2)",
        &|m| format!("{:.4}", m.startup),
        &|_| "".into(),
    ));
    s
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// 0..10 s at h = 0.01: the window [1, 9) holds 800 samples, 8 s.
    fn window_samples() -> Vec<f64> {
        (0..1000).map(|k| k as f64 * 0.01).collect()
    }

    #[test]
    fn rms_error_of_a_constant_and_of_a_square_wave() {
        let t = window_samples();
        let e: Vec<f64> = t.iter().map(|_| 0.5 / DEG).collect();
        let u = vec![1.0; t.len()];
        let f = command_figures(&t, &e, &u, 10.0, 1.0, 9.0);
        assert!((f.rms_error - 0.5).abs() < 1e-12, "{}", f.rms_error);
        // ±2° alternating: RMS 2°, whatever the sign; outside the window it is ignored.
        let e: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let d = if t < 1.0 {
                    100.0
                } else if k % 2 == 0 {
                    2.0
                } else {
                    -2.0
                };
                d / DEG
            })
            .collect();
        let f = command_figures(&t, &e, &u, 10.0, 1.0, 9.0);
        assert!((f.rms_error - 2.0).abs() < 1e-12, "{}", f.rms_error);
    }

    #[test]
    fn time_at_the_limit_counts_the_samples_at_either_bound() {
        let t = window_samples();
        let e = vec![0.0; t.len()];
        // +u_max for 2 <= t < 3, -u_max for 5 <= t < 5.5, at the limit before the window too.
        let u: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t < 1.0 || (2.0..3.0).contains(&(t + 1e-9)) {
                    5.0
                } else if (5.0..5.5).contains(&(t + 1e-9)) {
                    -5.0
                } else {
                    1.0
                }
            })
            .collect();
        let f = command_figures(&t, &e, &u, 5.0, 1.0, 9.0);
        assert!(
            (f.time_saturated - 1.5).abs() < 1e-9,
            "{}",
            f.time_saturated
        );
        let none = command_figures(&t, &e, &u, 6.0, 1.0, 9.0);
        assert_eq!(none.time_saturated, 0.0);
    }

    #[test]
    fn chattering_of_a_square_wave_and_of_a_smooth_command() {
        let t = window_samples();
        let e = vec![0.0; t.len()];
        // ±1 V flipping every sample in the window: 799 sign changes in 8 s, variation 2 V each.
        let u: Vec<f64> = (0..t.len())
            .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let f = command_figures(&t, &e, &u, 10.0, 1.0, 9.0);
        assert!(
            (f.sign_changes_per_s - 799.0 / 8.0).abs() < 1e-9,
            "{}",
            f.sign_changes_per_s
        );
        assert!(
            (f.variation_per_s - 2.0 * 799.0 / 8.0).abs() < 1e-9,
            "{}",
            f.variation_per_s
        );
        // A ramp from -1 to 1 V over the window with zeros held: one sign change, 2 V of
        // variation in 8 s.
        let u: Vec<f64> = t
            .iter()
            .map(|&t| ((t - 4.5) / 3.5).clamp(-1.0, 1.0))
            .collect();
        let f = command_figures(&t, &e, &u, 10.0, 1.0, 9.0);
        assert!(
            (f.sign_changes_per_s - 1.0 / 8.0).abs() < 1e-9,
            "{}",
            f.sign_changes_per_s
        );
        assert!(
            (f.variation_per_s - 2.0 / 8.0).abs() < 1e-6,
            "{}",
            f.variation_per_s
        );
        // Zeros between two positive samples are no change of sign.
        let u: Vec<f64> = (0..t.len())
            .map(|k| if k % 3 == 0 { 0.0 } else { 1.0 })
            .collect();
        let f = command_figures(&t, &e, &u, 10.0, 1.0, 9.0);
        assert_eq!(f.sign_changes_per_s, 0.0);
    }

    #[test]
    fn an_empty_window_gives_zeros_not_nan() {
        let t = window_samples();
        let e = vec![1.0; t.len()];
        let f = command_figures(&t, &e, &e, 0.5, 20.0, 30.0);
        assert_eq!(
            f,
            CommandFigures {
                rms_error: 0.0,
                time_saturated: 0.0,
                sign_changes_per_s: 0.0,
                variation_per_s: 0.0
            }
        );
    }

    #[test]
    fn figures_of_a_synthetic_error() {
        let h = 0.002;
        let t: Vec<f64> = (0..20000).map(|k| k as f64 * h).collect();
        // 0.5° start-up, 0.1° bump at 10 s, -0.02° undershoot at 26 s, 0.001° offset afterwards.
        let e: Vec<f64> = t
            .iter()
            .map(|&t| {
                let d = if t < 0.5 {
                    0.5
                } else if (10.0..10.1).contains(&t) {
                    0.1
                } else if (26.0..26.2).contains(&t) {
                    -0.02
                } else if t >= 26.2 {
                    0.001
                } else {
                    0.0
                };
                d / DEG
            })
            .collect();
        let m = metrics(&t, &e);
        assert!((m.max_error - 0.1).abs() < 1e-12);
        assert!((m.startup - 0.5).abs() < 1e-12);
        assert!((m.undershoot - 0.02).abs() < 1e-12);
        assert!((m.steady_state - 0.001).abs() < 1e-12);
        assert!(
            m.settling_time > 26.2 && m.settling_time < 26.3,
            "{}",
            m.settling_time
        );
    }
}

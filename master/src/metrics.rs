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

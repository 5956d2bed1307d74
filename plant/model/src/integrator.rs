//! Dormand-Prince 5(4) embedded Runge-Kutta pair (DOPRI5: Dormand & Prince 1980; Hairer, Nørsett &
//! Wanner, Solving ODEs I, II.5) with a PI step-size controller, for fixed-size states on the
//! stack. No allocation, no global state: everything lives in the caller's `StepControl`.
//!
//! Why an explicit pair here: the plant is only mildly stiff. Its dominant mode is the lightly
//! damped hydraulic oscillation near 320 rad/s, which an explicit 5th-order method resolves with
//! steps far below its stability limit at the accuracy asked for (1e-6 rad); the large real
//! eigenvalues (up to ~1e4 1/s near the end stops or where a metering edge's Δp goes through
//! zero) occur only locally, and the step controller then simply limits the step to the
//! stability boundary (|hλ| ≲ 3.3) for the few steps concerned. See plant/README.md for the
//! measurements that back this choice.

/// Step-size state carried from one call to the next (part of the FMU state).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepControl {
    /// Proposed size of the next step.
    pub h: f64,
    /// Error norm of the last accepted step (for the PI controller).
    pub err_old: f64,
}

impl Default for StepControl {
    fn default() -> Self {
        StepControl {
            h: 1e-5,
            err_old: 1e-4,
        }
    }
}

/// Tolerances: a component's error is measured against `atol[i] + rtol·|y_i|`.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance<const N: usize> {
    pub rtol: f64,
    pub atol: [f64; N],
    pub h_max: f64,
}

/// Counters since initialization; each stops at u32::MAX (a long run never wraps them to 0).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    pub accepted: u32,
    pub rejected: u32,
    pub evaluations: u32,
}

/// Why an integration over an interval failed; the state is left at `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Failure {
    StepTooSmall { t: f64, h: f64 },
    TooManySteps { t: f64 },
    NonFinite { t: f64 },
}

impl Failure {
    /// What failed over the communication step [t, t + h], for the master's log.
    pub fn message(self, t: f64, h: f64) -> String {
        use fmi_core::Num;
        let span = format!("integration over [{}, {}] failed", Num(t), Num(t + h));
        match self {
            Failure::StepTooSmall { t: tf, h: hs } => format!(
                "{span} at t = {}: step size {} s below the minimum",
                Num(tf),
                Num(hs)
            ),
            Failure::TooManySteps { t: tf } => format!(
                "{span} at t = {}: more than {MAX_STEPS} internal steps (split the step)",
                Num(tf)
            ),
            Failure::NonFinite { t: tf } => format!(
                "{span} at t = {}: the right-hand side is not finite",
                Num(tf)
            ),
        }
    }
}

/// Writes the step control and the counters into an FMU state, as `read_state` reads them.
pub fn write_state(ctl: &StepControl, stats: &Stats, w: &mut fmi_core::StateWriter) {
    w.f64(ctl.h);
    w.f64(ctl.err_old);
    w.u32(stats.accepted);
    w.u32(stats.rejected);
    w.u32(stats.evaluations);
}

/// Reads what `write_state` wrote; a non-finite or negative step size or error norm is refused.
pub fn read_state(
    r: &mut fmi_core::StateReader,
) -> Result<(StepControl, Stats), fmi_core::StateError> {
    let ctl = StepControl {
        h: r.finite("the integrator's step size")?,
        err_old: r.finite("the integrator's last error")?,
    };
    let stats = Stats {
        accepted: r.u32()?,
        rejected: r.u32()?,
        evaluations: r.u32()?,
    };
    // A step size and an error norm are never negative.
    if !(ctl.h >= 0.0 && ctl.err_old >= 0.0) {
        return Err(fmi_core::StateError::InvalidValue(
            "the integrator's step control",
        ));
    }
    Ok((ctl, stats))
}

/// At most this many steps (accepted + rejected) per call.
pub const MAX_STEPS: u32 = 200_000;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 5.0;
/// PI controller exponents (Gustafsson; Hairer's DOPRI5 uses beta = 0.04).
const BETA: f64 = 0.04;
const ALPHA: f64 = 0.2 - 0.75 * BETA;

#[inline(always)]
fn all_finite<const N: usize>(v: &[f64; N]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Integrates y' = f(t, y) from t0 to t1 (inputs are held, so f does not see t). `project` is
/// applied to every accepted state. Counts are added to `stats`. The stage nodes c_i are not
/// needed: with the inputs held, f is autonomous over the interval.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn integrate<const N: usize, F, P>(
    mut f: F,
    mut project: P,
    y: &mut [f64; N],
    t0: f64,
    t1: f64,
    tol: &Tolerance<N>,
    ctl: &mut StepControl,
    stats: &mut Stats,
) -> Result<(), Failure>
where
    F: FnMut(&[f64; N], &mut [f64; N]),
    P: FnMut(&mut [f64; N]),
{
    let mut t = t0;
    let h_min = 1e-14 * t1.abs().max(1.0);
    let mut k1 = [0.0; N];
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut k5 = [0.0; N];
    let mut k6 = [0.0; N];
    let mut k7 = [0.0; N];
    let mut yt = [0.0; N];
    let mut y_new = [0.0; N];
    f(y, &mut k1);
    stats.evaluations = stats.evaluations.saturating_add(1);
    if !all_finite(&k1) {
        return Err(Failure::NonFinite { t });
    }
    let mut h = ctl.h.min(tol.h_max);
    if !(h > 0.0 && h.is_finite()) {
        h = tol.h_max.min(1e-5);
    }
    let mut reject_last = false;
    let mut steps = 0u32;
    while t < t1 {
        steps += 1;
        if steps > MAX_STEPS {
            return Err(Failure::TooManySteps { t });
        }
        // Do not leave a sliver: stretch a step that would end just short of t1.
        let remaining = t1 - t;
        let last = h >= remaining * (1.0 - 1e-12) || remaining - h < 1e-3 * h;
        let h_step = if last { remaining } else { h };

        for i in 0..N {
            yt[i] = y[i] + h_step * A21 * k1[i];
        }
        f(&yt, &mut k2);
        for i in 0..N {
            yt[i] = y[i] + h_step * (A31 * k1[i] + A32 * k2[i]);
        }
        f(&yt, &mut k3);
        for i in 0..N {
            yt[i] = y[i] + h_step * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        f(&yt, &mut k4);
        for i in 0..N {
            yt[i] = y[i] + h_step * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        f(&yt, &mut k5);
        for i in 0..N {
            yt[i] = y[i]
                + h_step * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        f(&yt, &mut k6);
        for i in 0..N {
            y_new[i] = y[i]
                + h_step * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        f(&y_new, &mut k7);
        stats.evaluations = stats.evaluations.saturating_add(6);

        // error estimate, RMS norm
        let mut sum = 0.0;
        for i in 0..N {
            let e = h_step
                * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sc = tol.atol[i] + tol.rtol * y[i].abs().max(y_new[i].abs());
            let r = e / sc;
            sum += r * r;
        }
        let err = (sum / N as f64).sqrt();

        if !err.is_finite() || !all_finite(&y_new) || !all_finite(&k7) {
            stats.rejected = stats.rejected.saturating_add(1);
            h = 0.25 * h_step;
            reject_last = true;
            if h < h_min {
                return Err(Failure::NonFinite { t });
            }
            continue;
        }

        if err <= 1.0 {
            // accept
            stats.accepted = stats.accepted.saturating_add(1);
            t = if last { t1 } else { t + h_step };
            *y = y_new;
            project(y);
            // the projection may change y: re-evaluate then (rare), else FSAL
            if *y == y_new {
                k1 = k7;
            } else {
                f(y, &mut k1);
                stats.evaluations = stats.evaluations.saturating_add(1);
            }
            let e = err.max(1e-10);
            let mut fac = SAFETY * libm::pow(e, -ALPHA) * libm::pow(ctl.err_old, BETA);
            fac = fac.clamp(FAC_MIN, FAC_MAX);
            if reject_last {
                fac = fac.min(1.0);
            }
            ctl.err_old = err.max(1e-4);
            // A stretched last step says nothing new about the step size: keep the proposal.
            let h_next = (h_step * fac).min(tol.h_max);
            h = if last { h.max(h_next) } else { h_next }.min(tol.h_max);
            reject_last = false;
        } else {
            stats.rejected = stats.rejected.saturating_add(1);
            let fac = (SAFETY * libm::pow(err, -0.2)).max(FAC_MIN);
            h = h_step * fac;
            reject_last = true;
            if h < h_min {
                return Err(Failure::StepTooSmall { t, h });
            }
        }
    }
    ctl.h = h;
    Ok(())
}

//! The sliding perturbation observer (SPO), Section 2.2 of the paper, as re-derived in
//! `docs/errata.md`:
//!
//! - observer model (eq. 4, missing in the paper): x1' = x2, x2' = α3·ū + Ψ;
//! - new state (eq. 5): x3 = α3·x2 − Ψ/α3;
//! - observer (eq. 6, corrected: Ψ̂ is algebraic, eq. A2):
//!   x̂1' = x̂2 − k1·sat(x̃1)
//!   x̂2' = α3·ū − k2·sat(x̃1) + Ψ̂
//!   x̂3' = α3²·(ū + α3·x̂2 − x̂3)
//!   Ψ̂  = α3·(α3·x̂2 − x̂3)
//!   with x̃1 = x̂1 − x1 and sat(x̃1) = clamp(x̃1/ε0, −1, 1);
//! - pole placement (eq. 14, 15): all three poles at −λd, k1/ε0 = 3λd, k2/ε0 = 3λd², α3 = √(λd/3),
//!   so that Ψ̂/Ψ = λd³/(p + λd)³ (eq. 16);
//! - R_max (eq. 18) in closed form.
//!
//! Sampled data: the observer is integrated from one sample instant to the next with ū held
//! (it is held in the plant too) and the measurement interpolated linearly between the two
//! samples: exactly inside the boundary layer, where it is linear (`Discrete`), by one classical
//! Runge-Kutta step outside it, where sat(·) makes it nonlinear (`Spo::advance`); see
//! `Spo::advance_with` for the measurements that keep both.

/// The design values of the SPO, all derived from λd and ε0 (eq. 15).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpoGains {
    /// k1 = 3·λd·ε0 (eq. 15: k1/ε0 = 3λd).
    pub k1: f64,
    /// k2 = 3·λd²·ε0 (eq. 15: k2/ε0 = 3λd²).
    pub k2: f64,
    /// α3 = √(λd/3) (eq. 15).
    pub alpha3: f64,
    /// ε0, the observer's boundary layer (eq. 6).
    pub eps0: f64,
}

impl SpoGains {
    /// Pole placement of eq. 15: the characteristic polynomial of eq. 14,
    /// λ³ + (k1/ε0)λ² + (k2/ε0)λ + α3²(k2/ε0), equals (λ + λd)³.
    pub fn from_pole(lambda_d: f64, eps0: f64) -> Self {
        SpoGains {
            k1: 3.0 * lambda_d * eps0,
            k2: 3.0 * lambda_d * lambda_d * eps0,
            alpha3: libm::sqrt(lambda_d / 3.0),
            eps0,
        }
    }
}

/// The observer's saturation (eq. 6): x̃1/ε0 inside the boundary layer, sign(x̃1) outside.
#[inline]
pub fn sat(x: f64, boundary: f64) -> f64 {
    (x / boundary).clamp(-1.0, 1.0)
}

/// Slope of `sat(x, boundary)` in x: 1/boundary inside the layer, 0 outside.
#[inline]
fn sat_slope(x: f64, boundary: f64) -> f64 {
    if x.abs() < boundary {
        1.0 / boundary
    } else {
        0.0
    }
}

/// R_max of eq. 18: the peak over ω of |p(p + 3λd)/(p³ + 3λd p² + 3λd² p + 3λd²α3²)| at p = jω,
/// the gain from Ψ to x̃2 (eq. 12). With α3² = λd/3 the denominator is (p + λd)³ and, with
/// y = (ω/λd)², |·|²·λd² = y(y + 9)/(y + 1)³, whose maximum is at y² + 16y − 9 = 0,
/// y* = √73 − 8. So R_max = √(y*(y* + 9)/(y* + 1)³)/λd = 1.18766/λd (0.11877 s for λd = 10).
pub fn r_max(lambda_d: f64) -> f64 {
    let y = libm::sqrt(73.0) - 8.0;
    libm::sqrt(y * (y + 9.0) / ((y + 1.0) * (y + 1.0) * (y + 1.0))) / lambda_d
}

/// The observer's state x̂ = (x̂1, x̂2, x̂3).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spo {
    pub x: [f64; 3],
}

/// What the laws need from the observer at a sample instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// x̂1
    pub x1: f64,
    /// x̂2
    pub x2: f64,
    /// Ψ̂ = α3(α3·x̂2 − x̂3) (eq. A2)
    pub psi: f64,
    /// x̂1' = x̂2 − k1·sat(x̃1): the estimated velocity the laws differentiate (eq. 21's ê̇).
    pub x1_dot: f64,
    /// The known part of x̂1'' beyond α3·ū + Ψ̂, with its sign reversed:
    /// k2·sat(x̃1) − k1·sat'(x̃1)·k1·sat(x̃1), which inside the boundary layer is
    /// [k2/ε0 − (k1/ε0)²]·x̃1, the x̃1 term of eq. 20/21. (The remaining part of x̂1'' is
    /// −k1·sat'(x̃1)·x̃2 = −(k1/ε0)·x̃2, unknown: it is what R_max bounds.)
    pub compensation: f64,
}

impl Spo {
    /// Starts the observer at the measured angle, at rest, with Ψ̂ = 0.
    pub fn start(theta: f64) -> Self {
        Spo {
            x: [theta, 0.0, 0.0],
        }
    }

    /// Ψ̂ = α3(α3·x̂2 − x̂3) (eq. 6, A2).
    #[inline]
    pub fn psi_hat(&self, g: &SpoGains) -> f64 {
        g.alpha3 * (g.alpha3 * self.x[1] - self.x[2])
    }

    /// The observer's right-hand side (eq. 6) for measurement `theta` and input `u_bar`.
    #[inline]
    fn derivative(x: &[f64; 3], theta: f64, u_bar: f64, g: &SpoGains) -> [f64; 3] {
        let s = sat(x[0] - theta, g.eps0);
        let a = g.alpha3;
        let psi = a * (a * x[1] - x[2]);
        [
            x[1] - g.k1 * s,
            a * u_bar - g.k2 * s + psi,
            a * a * (u_bar + a * x[1] - x[2]),
        ]
    }

    /// Integrates the observer over one sample period `ts`, from the instant where the
    /// measurement was `theta0` to the next one where it is `theta1`, with `u_bar` held.
    ///
    /// One classical RK4 step, the measurement linearly interpolated between the samples
    /// (θ0 at the start, the mean in the middle stages, θ1 at the end). The interpolated
    /// measurement avoids the half sample of phase lag that a held θ0 would add (0.6° of Ψ̂
    /// phase at 10 rad/s, Ts = 2 ms). `advance_with` uses it only outside the boundary layer,
    /// where sat(·) makes the observer nonlinear and the exact `Discrete` does not apply.
    pub fn advance(&mut self, theta0: f64, theta1: f64, u_bar: f64, ts: f64, g: &SpoGains) {
        let x = self.x;
        let theta_mid = 0.5 * (theta0 + theta1);
        let k1 = Self::derivative(&x, theta0, u_bar, g);
        let xa = add(&x, &k1, 0.5 * ts);
        let k2 = Self::derivative(&xa, theta_mid, u_bar, g);
        let xb = add(&x, &k2, 0.5 * ts);
        let k3 = Self::derivative(&xb, theta_mid, u_bar, g);
        let xc = add(&x, &k3, ts);
        let k4 = Self::derivative(&xc, theta1, u_bar, g);
        for i in 0..3 {
            self.x[i] = x[i] + ts / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }

    /// Integrates the observer over one sample period like `advance`, exactly when it stays
    /// inside its boundary layer (|x̃1| < ε0 at both ends: the linear observer of eq. 10/13),
    /// by `advance`'s RK4 step otherwise (sat(·) active: the observer is nonlinear), and by RK4
    /// when there is no exact discretization (`Discrete::new` refused the design).
    ///
    /// Why two integrators, measured (`cargo bench --bench controller`; `spo` unit tests):
    /// - cost: the exact step inside the layer, where the observer spends the tracking phase,
    ///   is one 3×6 product; RK4 is four right-hand sides. Per controller sample the exact
    ///   step takes 40 ns (SMC), 48 ns (SMCSPO), 89 ns (TSMCSPO) against 81, 93 and 131 ns
    ///   with RK4 alone: RK4 everywhere would double the cost of the SPO laws' samples.
    /// - accuracy: at the paper's λd = 10 and 20 both match eq. 16 alike (gain within 0.0034 %
    ///   up to 10 rad/s); RK4 loses accuracy as λd·Ts grows toward the limit 1 that the
    ///   parameter check allows (λd = 500, Ts = 2 ms: 9.5 % gain error against 0.39 % exact,
    ///   test `exact_step_keeps_eq_16_where_rk4_does_not`).
    #[inline]
    pub fn advance_with(
        &mut self,
        d: Option<&Discrete>,
        theta0: f64,
        theta1: f64,
        u_bar: f64,
        ts: f64,
        g: &SpoGains,
    ) {
        if let Some(d) = d
            && (self.x[0] - theta0).abs() < g.eps0
        {
            let x = d.apply(&self.x, theta0, theta1, u_bar);
            if (x[0] - theta1).abs() < g.eps0 {
                self.x = x;
                return;
            }
        }
        self.advance(theta0, theta1, u_bar, ts, g);
    }

    /// The observer's view at a sample instant with measurement `theta`.
    pub fn estimate(&self, theta: f64, g: &SpoGains) -> Estimate {
        // x̃1 = x̂1 − x1, the observer's error in the measured angle
        let estimation_error = self.x[0] - theta;
        let s = sat(estimation_error, g.eps0);
        Estimate {
            x1: self.x[0],
            x2: self.x[1],
            psi: self.psi_hat(g),
            x1_dot: self.x[1] - g.k1 * s,
            compensation: g.k2 * s - g.k1 * sat_slope(estimation_error, g.eps0) * g.k1 * s,
        }
    }
}

/// The exact discretization of the observer inside its boundary layer over one sample period,
/// for ū held and the measurement linear between the samples (first-order hold):
/// x̂(t_k+1) = Φ·x̂(t_k) + g_u·ū + g0·θ_k + g1·θ_k+1, stored as one 3×6 matrix
/// [Φ | g_u | g0 | g1].
///
/// Inside the layer (|x̃1| < ε0) eq. 6 is linear, x̂' = A·x̂ + b_u·ū + b_θ·θ, with
/// A = [[−k1/ε0, 1, 0], [−k2/ε0, α3², −α3], [0, α3³, −α3²]] (the matrix of eq. 13),
/// b_u = (0, α3, α3²), b_θ = (k1/ε0, k2/ε0, 0). Φ and the g's come from the exponential of the
/// augmented matrix of (x̂, ū, θ, θ') over Ts ([`exp6`]), computed when λd, ε0 or Ts take
/// their values, that is at initialization or when a state is restored: they are fixed
/// parameters, not tunable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discrete {
    /// rows of [Φ | g_u | g0 | g1]
    step: [[f64; 6]; 3],
}

type Matrix6 = [[f64; 6]; 6];

fn identity6() -> Matrix6 {
    let mut m = [[0.0; 6]; 6];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

fn mul6(a: &Matrix6, b: &Matrix6) -> Matrix6 {
    let mut c = [[0.0; 6]; 6];
    for (ci, ai) in c.iter_mut().zip(a) {
        for (j, cij) in ci.iter_mut().enumerate() {
            let mut sum = 0.0;
            for (aik, bk) in ai.iter().zip(b) {
                sum += aik * bk[j];
            }
            *cij = sum;
        }
    }
    c
}

/// The largest ‖X‖∞ the Taylor series of e^X is summed for. Large enough to keep the
/// squarings few (each one multiplies the rounding errors), small enough that no term exceeds
/// 4⁴/4! ≈ 11 (little cancellation).
const TAYLOR_NORM: f64 = 4.0;

/// D⁻¹·M·D for D = diag(2^k) chosen so that each state's off-diagonal row and column sums
/// agree within a factor 2 (balancing: powers of two, so exact), and D's diagonal. The
/// observer's states differ in scale by λd^(3/2); balanced, its matrix needs far fewer
/// squarings.
fn balance(m: &Matrix6) -> (Matrix6, [f64; 6]) {
    let mut b = *m;
    let mut d = [1.0; 6];
    for _ in 0..20 {
        let mut changed = false;
        for i in 0..6 {
            let column: f64 = (0..6).filter(|&j| j != i).map(|j| b[j][i].abs()).sum();
            let row: f64 = (0..6).filter(|&j| j != i).map(|j| b[i][j].abs()).sum();
            if !(column > 0.0 && row > 0.0 && (column * row).is_finite()) {
                continue;
            }
            let (mut c, mut r, mut f) = (column, row, 1.0);
            // At most ~90 halvings or doublings for entries within 10⁻¹⁴..10¹².
            while c < r / 2.0 && f < 1e30 {
                c *= 2.0;
                r /= 2.0;
                f *= 2.0;
            }
            while c > r * 2.0 && f > 1e-30 {
                c /= 2.0;
                r *= 2.0;
                f /= 2.0;
            }
            if f != 1.0 {
                changed = true;
                d[i] *= f;
                for row in b.iter_mut() {
                    row[i] *= f;
                }
                for v in b[i].iter_mut() {
                    *v /= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    (b, d)
}

/// e^M = D·e^(D⁻¹MD)·D⁻¹ (`balance`), the balanced exponential by scaling and squaring:
/// X = B/2^s with ‖X‖∞ ≤ `TAYLOR_NORM` (a power of two, so exact), the Taylor series of e^X
/// by Horner's rule with as many terms as make the remainder ‖X‖^(K+1)/(K+1)! ≤ 10⁻²⁰ (at most
/// 60), then s squarings. Against a 60-digit reference (mpmath) it is within 1 ulp at λd = 10,
/// 20 and 100 (Ts = 2 ms) and 3 ulp at λd·Ts = 1 (nalgebra's Padé: 3, 1639, 6852 and 20 ulp).
/// Bounded work, no heap, only + · /: the same bits on every platform. Initialization only.
pub fn exp6(m: &Matrix6) -> Matrix6 {
    let (m, d) = balance(m);
    let e = exp6_balanced(&m);
    let mut out = e;
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = e[i][j] * d[i] / d[j];
        }
    }
    out
}

fn exp6_balanced(m: &Matrix6) -> Matrix6 {
    let norm = m
        .iter()
        .map(|row| row.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut scale = 1.0;
    let mut squarings = 0;
    while norm * scale > TAYLOR_NORM && squarings < 64 {
        scale *= 0.5;
        squarings += 1;
    }
    let mut terms = 0u32;
    let mut remainder = 1.0;
    while remainder > 1e-20 && terms < 60 {
        terms += 1;
        remainder *= norm * scale / f64::from(terms + 1);
    }
    let mut x = *m;
    for row in x.iter_mut() {
        for v in row.iter_mut() {
            *v *= scale;
        }
    }
    // e^X = I + X(I + X/2(I + X/3(... (I + X/K))))
    let mut e = identity6();
    for k in (1..=terms).rev() {
        let mut xe = mul6(&x, &e);
        let inv_k = 1.0 / f64::from(k);
        for (i, row) in xe.iter_mut().enumerate() {
            for v in row.iter_mut() {
                *v *= inv_k;
            }
            row[i] += 1.0;
        }
        e = xe;
    }
    for _ in 0..squarings {
        e = mul6(&e, &e);
    }
    e
}

impl Discrete {
    /// The discretization for the gains `g` and the sample period `ts`, or `None` for a design
    /// that is not finite or far outside what the parameter check allows (λd·Ts <= 1): the
    /// exponential then gets only inputs it handles in bounded work, and the observer falls
    /// back to RK4 (a design refused by the check never steps anyway).
    pub fn new(g: &SpoGains, ts: f64) -> Option<Self> {
        let a = g.k1 / g.eps0;
        let b = g.k2 / g.eps0;
        let al = g.alpha3;
        // z = (x̂1, x̂2, x̂3, ū, θ, θ'), z' = M·z
        #[rustfmt::skip]
        let mut m: Matrix6 = [
            [-a,  1.0,           0.0,      0.0,     a,   0.0],
            [-b,  al * al,       -al,      al,      b,   0.0],
            [0.0, al * al * al,  -al * al, al * al, 0.0, 0.0],
            [0.0, 0.0,           0.0,      0.0,     0.0, 0.0],
            [0.0, 0.0,           0.0,      0.0,     0.0, 1.0],
            [0.0, 0.0,           0.0,      0.0,     0.0, 0.0],
        ];
        for row in m.iter_mut() {
            for v in row.iter_mut() {
                *v *= ts;
            }
        }
        // Valid designs (λd·Ts <= 1) have entries up to 3·λd²·Ts <= 3/Ts; the bound keeps the
        // scaling and squaring short and free of overflow.
        let bounded = m.iter().flatten().all(|x| x.is_finite() && x.abs() <= 1e12);
        if !(ts > 0.0 && bounded) {
            return None;
        }
        let e = exp6(&m);
        // θ(0) = θ_k, θ' = (θ_k+1 − θ_k)/Ts: the θ' column splits between θ_k and θ_k+1.
        let mut step = [[0.0; 6]; 3];
        for (row, ei) in step.iter_mut().zip(&e) {
            let slope = ei[5] / ts;
            row[..4].copy_from_slice(&ei[..4]);
            row[4] = ei[4] - slope;
            row[5] = slope;
        }
        Some(Discrete { step })
    }

    #[inline]
    fn apply(&self, x: &[f64; 3], theta0: f64, theta1: f64, u_bar: f64) -> [f64; 3] {
        let z = [x[0], x[1], x[2], u_bar, theta0, theta1];
        self.step.map(|row| {
            let mut sum = 0.0;
            for (r, zj) in row.iter().zip(&z) {
                sum += r * zj;
            }
            sum
        })
    }
}

#[inline]
fn add(x: &[f64; 3], k: &[f64; 3], h: f64) -> [f64; 3] {
    [x[0] + h * k[0], x[1] + h * k[1], x[2] + h * k[2]]
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn gains_of_eq_15() {
        let g = SpoGains::from_pole(10.0, 1.0);
        assert_eq!(g.k1, 30.0);
        assert_eq!(g.k2, 300.0);
        assert!((g.alpha3 - 1.825_741_858_350_553_7).abs() < 1e-15);
        // eq. 14 equals (λ + λd)³: compare coefficients.
        let (a, b, c) = (
            g.k1 / g.eps0,
            g.k2 / g.eps0,
            g.alpha3 * g.alpha3 * g.k2 / g.eps0,
        );
        assert!((a - 30.0).abs() < 1e-12 && (b - 300.0).abs() < 1e-12);
        assert!((c - 1000.0).abs() < 1e-9);
    }

    /// |x̃2/Ψ|(jω) of eq. 12/18 for any k1/ε0, k2/ε0, α3 (to check `r_max` by a sweep).
    fn x2_error_gain(omega: f64, g: &SpoGains) -> f64 {
        let a = g.k1 / g.eps0;
        let b = g.k2 / g.eps0;
        // numerator p(p + a) at p = jω: −ω² + j·aω
        let (nr, ni) = (-omega * omega, a * omega);
        // denominator p³ + a p² + b p + α3² b: (α3²b − aω²) + j(bω − ω³)
        let (dr, di) = (
            g.alpha3 * g.alpha3 * b - a * omega * omega,
            b * omega - omega * omega * omega,
        );
        ((nr * nr + ni * ni) / (dr * dr + di * di)).sqrt()
    }

    #[test]
    fn r_max_of_eq_18() {
        assert!((r_max(10.0) - 0.11877).abs() < 5e-6, "{}", r_max(10.0));
        // The closed form against a fine frequency sweep of eq. 18, for several λd and ε0.
        for (lambda_d, eps0) in [(10.0, 1.0), (20.0, 0.5), (3.0, 2.0)] {
            let g = SpoGains::from_pole(lambda_d, eps0);
            let mut peak: f64 = 0.0;
            let mut w = 1e-3 * lambda_d;
            while w < 1e3 * lambda_d {
                peak = peak.max(x2_error_gain(w, &g));
                w *= 1.0 + 1e-5;
            }
            let r = r_max(lambda_d);
            assert!((peak - r).abs() < 1e-8 * r, "{lambda_d}: {peak} vs {r}");
        }
    }

    #[test]
    fn sat_of_eq_6() {
        assert_eq!(sat(0.5, 1.0), 0.5);
        assert_eq!(sat(2.0, 1.0), 1.0);
        assert_eq!(sat(-3.0, 1.0), -1.0);
        assert_eq!(sat(0.1, 0.2), 0.5);
    }

    /// Ψ̂/Ψ against eq. 16: a plant that is exactly the observer's model, x1' = x2,
    /// x2' = α3·ū + Ψ with ū = 0 and Ψ = sin ωt (solved analytically: x1 = −sin(ωt)/ω² with
    /// x2(0) = −1/ω), sampled every 2 ms; after the transients, Ψ̂ is fitted by least squares
    /// to a·sin ωt + b·cos ωt + c and compared with λd³/(jω + λd)³. `exact`: the observer's
    /// own integration (`advance_with`); otherwise RK4 alone (`advance`), for comparison.
    fn psi_response(lambda_d: f64, omega: f64, exact: bool) -> (f64, f64) {
        let g = SpoGains::from_pole(lambda_d, 1.0);
        let ts: f64 = 0.002;
        let x1 = |t: f64| -(omega * t).sin() / (omega * omega);
        let mut spo = Spo::start(x1(0.0));
        let d = Discrete::new(&g, ts);
        let settle: f64 = 3.0;
        let periods = (2.0 * omega * 10.0 / (2.0 * core::f64::consts::PI))
            .ceil()
            .max(2.0);
        let span = periods * 2.0 * core::f64::consts::PI / omega;
        let n_settle = (settle / ts).round() as u64;
        let n_total = n_settle + (span / ts).round() as u64;
        // normal equations for [sin, cos, 1]
        let mut m = [[0.0f64; 3]; 3];
        let mut rhs = [0.0f64; 3];
        for k in 0..n_total {
            let t = k as f64 * ts;
            if k > 0 {
                if exact {
                    spo.advance_with(d.as_ref(), x1(t - ts), x1(t), 0.0, ts, &g);
                } else {
                    spo.advance(x1(t - ts), x1(t), 0.0, ts, &g);
                }
            }
            if k >= n_settle {
                let phi = [(omega * t).sin(), (omega * t).cos(), 1.0];
                let y = spo.psi_hat(&g);
                for (i, row) in m.iter_mut().enumerate() {
                    rhs[i] += phi[i] * y;
                    for (mij, pj) in row.iter_mut().zip(phi) {
                        *mij += phi[i] * pj;
                    }
                }
            }
        }
        let [a, b, _] = solve3(m, rhs);
        ((a * a + b * b).sqrt(), b.atan2(a))
    }

    #[allow(clippy::needless_range_loop)]
    fn solve3(mut m: [[f64; 3]; 3], mut r: [f64; 3]) -> [f64; 3] {
        for i in 0..3 {
            let p = m[i][i];
            for j in 0..3 {
                m[i][j] /= p;
            }
            r[i] /= p;
            for k in 0..3 {
                if k != i {
                    let f = m[k][i];
                    for j in 0..3 {
                        m[k][j] -= f * m[i][j];
                    }
                    r[k] -= f * r[i];
                }
            }
        }
        r
    }

    /// Relative gain error of Ψ̂/Ψ against eq. 16 at ω.
    fn eq_16_gain_error(lambda_d: f64, omega: f64, exact: bool) -> f64 {
        let x = omega / lambda_d;
        let want = (1.0 / (1.0 + x * x)).powf(1.5);
        psi_response(lambda_d, omega, exact).0 / want - 1.0
    }

    /// The measurement `advance_with` cites: at the paper's λd the two integrators agree with
    /// eq. 16 alike; at λd·Ts = 1, the limit the parameter check allows, RK4 alone is off.
    #[test]
    fn exact_step_keeps_eq_16_where_rk4_does_not() {
        for (lambda_d, omega) in [(10.0, 10.0), (500.0, 10.0)] {
            let exact = eq_16_gain_error(lambda_d, omega, true);
            let rk4 = eq_16_gain_error(lambda_d, omega, false);
            println!(
                "λd = {lambda_d}, ω = {omega}: gain error {:.4} % exact step, {:.4} % RK4 alone",
                exact * 100.0,
                rk4 * 100.0
            );
            if lambda_d == 10.0 {
                assert!(exact.abs() < 5e-5 && rk4.abs() < 5e-5, "{exact} {rk4}");
            } else {
                assert!(exact.abs() < 0.01, "{exact}");
                assert!(rk4.abs() > 0.05, "{rk4}");
            }
        }
    }

    #[test]
    fn psi_hat_matches_eq_16() {
        for lambda_d in [10.0, 20.0] {
            for omega in [0.3, 1.0, 3.0, 10.0] {
                let (gain, phase) = psi_response(lambda_d, omega, true);
                let x: f64 = omega / lambda_d;
                let want_gain = (1.0 / (1.0 + x * x)).powf(1.5);
                let want_phase = -3.0 * x.atan();
                let gain_err = (gain / want_gain - 1.0).abs();
                let phase_err = (phase - want_phase).to_degrees().abs();
                println!(
                    "λd = {lambda_d}, ω = {omega}: gain {gain:.6} (eq. 16: {want_gain:.6}, error {:.4} %), \
                     phase {:.4}° (eq. 16: {:.4}°, error {phase_err:.4}°)",
                    gain_err * 100.0,
                    phase.to_degrees(),
                    want_phase.to_degrees()
                );
                assert!(gain_err < 0.01, "gain error {gain_err}");
                assert!(phase_err < 1.0, "phase error {phase_err}°");
            }
        }
    }

    #[test]
    fn advance_matches_exact_linear_solution() {
        // Inside the boundary layer with a constant measurement and ū, the observer is linear;
        // compare one RK4 step with many small ones.
        let g = SpoGains::from_pole(10.0, 1.0);
        let mut a = Spo {
            x: [0.1, -0.2, 0.3],
        };
        let mut b = a;
        a.advance(0.05, 0.07, 0.4, 0.002, &g);
        for i in 0..1000 {
            let th0 = 0.05 + 0.02 * i as f64 / 1000.0;
            let th1 = 0.05 + 0.02 * (i + 1) as f64 / 1000.0;
            b.advance(th0, th1, 0.4, 0.002 / 1000.0, &g);
        }
        for i in 0..3 {
            assert!((a.x[i] - b.x[i]).abs() < 2e-8, "{:?} vs {:?}", a.x, b.x);
        }
    }

    #[test]
    fn exact_discretization_matches_fine_integration() {
        for (lambda_d, eps0) in [(10.0, 1.0), (20.0, 0.3), (100.0, 1.0), (500.0, 1.0)] {
            let g = SpoGains::from_pole(lambda_d, eps0);
            let d = Discrete::new(&g, 0.002);
            let x0 = [0.1, -0.2, 0.3];
            let mut a = Spo { x: x0 };
            a.advance_with(d.as_ref(), 0.099, 0.1005, 0.4, 0.002, &g);
            assert_ne!(a.x, x0);
            let mut b = Spo { x: x0 };
            let n = 20_000;
            for i in 0..n {
                let th0 = 0.099 + 0.0015 * i as f64 / n as f64;
                let th1 = 0.099 + 0.0015 * (i + 1) as f64 / n as f64;
                b.advance(th0, th1, 0.4, 0.002 / n as f64, &g);
            }
            for i in 0..3 {
                assert!(
                    (a.x[i] - b.x[i]).abs() < 1e-12,
                    "{lambda_d}: {:?} vs {:?}",
                    a.x,
                    b.x
                );
            }
        }
        // outside the boundary layer it falls back to RK4
        let g = SpoGains::from_pole(10.0, 0.01);
        let d = Discrete::new(&g, 0.002);
        let mut a = Spo { x: [0.5, 0.0, 0.0] };
        let mut b = a;
        a.advance_with(d.as_ref(), 0.0, 0.0, 0.0, 0.002, &g);
        b.advance(0.0, 0.0, 0.0, 0.002, &g);
        assert_eq!(a, b);
        // non-finite design values give no discretization (RK4 then), never a hang or a panic
        assert_eq!(
            Discrete::new(&SpoGains::from_pole(f64::INFINITY, 1.0), 0.002),
            None
        );
        assert_eq!(
            Discrete::new(&SpoGains::from_pole(10.0, 1.0), f64::NAN),
            None
        );
    }

    #[test]
    fn compensation_inside_and_outside_the_layer() {
        let g = SpoGains::from_pole(10.0, 1.0);
        let spo = Spo { x: [0.3, 0.5, 0.1] };
        let e = spo.estimate(0.1, &g);
        // inside: [k2/ε0 − (k1/ε0)²]·x̃1 = (300 − 900)·0.2
        assert!((e.compensation - (-120.0)).abs() < 1e-12);
        assert!((e.x1_dot - (0.5 - 30.0 * 0.2)).abs() < 1e-12);
        let e = spo.estimate(-1.7, &g);
        // outside: sat = 1, its slope 0: k2·1
        assert!((e.compensation - 300.0).abs() < 1e-12);
        assert!((e.psi - g.alpha3 * (g.alpha3 * 0.5 - 0.1)).abs() < 1e-15);
    }
}

//! The four control laws: SMC and TSMC with full state feedback (Section 4 (a), (c)), SMCSPO
//! and TSMCSPO with the SPO (eq. 19-22, 34; SMCSPO derived in `docs/controller.md`).
//!
//! Each law returns the servo-valve command u (before the ±u_max limit) and its sliding
//! variable. Signs: e = θ − θd, as in the paper.

use crate::spo::{Estimate, SpoGains};
use crate::{Parameters, enums};

/// What the laws use beyond the parameters themselves: the values derived from them, once at
/// initialization and again whenever a tunable parameter changes (not in every step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// r·Δ^(r−1), the cap of the singularity rule (`terminal_cap`).
    pub cap: f64,
    /// Γ·R_max·(k1/ε0), the switching gain of TSMCSPO (eq. 21).
    pub switching_gain: f64,
}

impl Gains {
    /// The gains for the parameters `p`, the SPO's gains and R_max (eq. 21).
    pub fn new(p: &Parameters, spo: &SpoGains, r_max: f64) -> Self {
        Gains {
            cap: terminal_cap(p.r, p.delta),
            switching_gain: switching_gain(p.gamma, spo, r_max),
        }
    }
}

/// Γ·R_max·(k1/ε0), the switching gain of TSMCSPO (eq. 21) \[rad/s²\].
pub fn switching_gain(gamma: f64, spo: &SpoGains, r_max: f64) -> f64 {
    gamma * r_max * (spo.k1 / spo.eps0)
}

/// The reference at a sample instant: θd, θ̇d, θ̈d.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Desired {
    pub theta: f64,
    pub omega: f64,
    pub alpha: f64,
}

/// A law's result: the command u (V, before the limit) and the sliding variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    pub u: f64,
    pub s: f64,
}

/// sign(x) with sign(0) = 0 (f64::signum gives ±1 at ±0).
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// sat(x/ε) = clamp(x/ε, −1, 1) (Section 5).
#[inline]
pub fn sat(x: f64, eps: f64) -> f64 {
    (x / eps).clamp(-1.0, 1.0)
}

/// a^p for a > 0 as exp(p·ln a): within a few ulp of `powf`, and cheaper, since it skips
/// `powf`'s special cases (negative bases, integer exponents) that cannot occur here.
/// `libm` (pure Rust) rather than the platform's C math library: the same bits on every platform.
#[inline]
fn pow_positive(a: f64, p: f64) -> f64 {
    libm::exp(p * libm::log(a))
}

/// |x|^r·sign(x).
#[inline]
pub fn sig_pow(x: f64, r: f64) -> f64 {
    let a = x.abs();
    if a == 0.0 {
        0.0
    } else {
        pow_positive(a, r) * sign(x)
    }
}

/// r·Δ^(r−1): the largest gain r·|e|^(r−1) the singularity rule of eq. 22 lets through.
pub fn terminal_cap(r: f64, delta: f64) -> f64 {
    r * libm::pow(delta, r - 1.0)
}

/// The terminal term and its time derivative with the singularity rule of eq. 22:
/// returns (|e|^r·sign(e), d/dt(|e|^r·sign(e))), where the derivative is r·|e|^(r−1)·ė for
/// |e| ≥ Δ and r·Δ^(r−1)·ė for |e| < Δ. (The paper's exact test e = 0 never fires in floating
/// point; |e| < Δ counts as e = 0, which caps the gain r·|e|^(r−1) at r·Δ^(r−1).) With ė = 0 the
/// derivative is 0, the third case of eq. 22. `cap` = `terminal_cap(r, delta)`.
#[inline]
pub fn terminal(e: f64, e_dot: f64, r: f64, delta: f64, cap: f64) -> (f64, f64) {
    let a = e.abs();
    if a < delta {
        (sig_pow(e, r), cap * e_dot)
    } else {
        let p = pow_positive(a, r - 1.0); // |e|^(r−1)
        (p * e, r * p * e_dot) // |e|^r·sign(e) = |e|^(r−1)·e
    }
}

/// Dead-band compensation, the usual inverse of an overlapped spool: u + u_db·sign(u) outside
/// ±band, a straight line through 0 inside it (continuous at ±band); `u_db` = 0 is the identity.
pub fn deadband_inverse(u: f64, u_db: f64, band: f64) -> f64 {
    if u_db <= 0.0 {
        u
    } else if u.abs() >= band {
        u + u_db * sign(u)
    } else {
        u * (band + u_db) / band
    }
}

/// The velocity term of the laws, D(x2)·x2 (eq. 34's D1·x̂2; eq. 34a of docs/controller.md):
/// D1·x2 with `asymmetry` = off (bit for bit the paper's product), and with
/// `asymmetry` = direction D1·x2 for x2 ≥ 0, D1_retract·x2 for x2 < 0. The function is
/// continuous (both branches are 0 at x2 = 0), so the switch adds no discontinuity to u and no
/// chattering; only its slope changes at rest.
#[inline]
pub fn damping(p: &Parameters, x2: f64) -> f64 {
    if x2 < 0.0 && p.asymmetry == enums::Asymmetry::direction.value() {
        p.D1_retract * x2
    } else {
        p.D1 * x2
    }
}

/// SMC (Section 4 (a)), full state feedback: s = ė + c·e,
/// u = −J1·K1·sat(s/εc) + D1·θ̇ + J1·θ̈d − J1·c·ė.
pub fn smc(p: &Parameters, theta: f64, omega: f64, d: &Desired) -> Command {
    let e = theta - d.theta;
    let e_dot = omega - d.omega;
    let s = e_dot + p.c * e;
    let u =
        -p.J1 * p.K1 * sat(s, p.eps_c) + damping(p, omega) + p.J1 * d.alpha - p.J1 * p.c * e_dot;
    Command { u, s }
}

/// TSMC (Section 4 (c)), full state feedback: s = ė + β|e|^r·sign(e),
/// u = −η2·J1·sign(s) − η3·J1·|s|^r·sign(s) + D1·θ̇ + J1·θ̈d − J1·β·r|e|^(r−1)·ė,
/// the last term with the singularity rule of eq. 22.
pub fn tsmc(p: &Parameters, g: &Gains, theta: f64, omega: f64, d: &Desired) -> Command {
    let e = theta - d.theta;
    let e_dot = omega - d.omega;
    let (term, term_dot) = terminal(e, e_dot, p.r, p.delta, g.cap);
    let s = e_dot + p.beta * term;
    let u = -p.eta2 * p.J1 * sign(s) - p.eta3 * p.J1 * sig_pow(s, p.r)
        + damping(p, omega)
        + p.J1 * d.alpha
        - p.J1 * p.beta * term_dot;
    Command { u, s }
}

/// SMCSPO (derived in docs/controller.md): ŝ = ê̇ + c·ê with ê = x̂1 − θd,
/// ê̇ = x̂2 − k1·sat(x̃1) − θ̇d, and
/// α3·ū = −K1·sat(ŝ/εc) + [k2/ε0 − (k1/ε0)²]·x̃1 + θ̈d − Ψ̂ − c·ê̇,
/// u = J1·α3·ū + D1·x̂2 (as eq. 34), so that ŝ̇ = −K1·sat(ŝ/εc) − (k1/ε0)·x̃2.
pub fn smcspo(p: &Parameters, est: &Estimate, d: &Desired) -> Command {
    let e = est.x1 - d.theta;
    let e_dot = est.x1_dot - d.omega;
    let s = e_dot + p.c * e;
    let v = -p.K1 * sat(s, p.eps_c) + est.compensation + d.alpha - est.psi - p.c * e_dot;
    Command {
        u: p.J1 * v + damping(p, est.x2),
        s,
    }
}

/// TSMCSPO (eq. 19 corrected, 21, 22, 34): ŝ = ê̇ + β|ê|^r·sign(ê), and
/// α3·ū = −Γ·R_max·(k1/ε0)·sw(ŝ) − η|ŝ|^r·sign(ŝ) + [k2/ε0 − (k1/ε0)²]·x̃1 + θ̈d − Ψ̂
///        − β·d/dt(|ê|^r·sign(ê)),
/// u = J1·α3·ū + D1·x̂2 (eq. 34), sw = sign or sat(·/εc); so that eq. 23 holds:
/// ŝ̇ = −Γ·R_max·(k1/ε0)·sw(ŝ) − η|ŝ|^r·sign(ŝ) − (k1/ε0)·x̃2.
pub fn tsmcspo(p: &Parameters, g: &Gains, est: &Estimate, d: &Desired) -> Command {
    let e = est.x1 - d.theta;
    let e_dot = est.x1_dot - d.omega;
    let (term, term_dot) = terminal(e, e_dot, p.r, p.delta, g.cap);
    let s = e_dot + p.beta * term;
    let sw = if p.switching == enums::Switching::sat.value() {
        sat(s, p.eps_c)
    } else {
        sign(s)
    };
    let v = -g.switching_gain * sw - p.eta * sig_pow(s, p.r) + est.compensation + d.alpha
        - est.psi
        - p.beta * term_dot;
    Command {
        u: p.J1 * v + damping(p, est.x2),
        s,
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::spo::{Spo, r_max};

    /// The table's defaults (Table 1 and Section 4), which the numbers below assume.
    fn table1() -> Parameters {
        Parameters::default()
    }

    fn gains(p: &Parameters) -> Gains {
        Gains::new(
            p,
            &SpoGains::from_pole(p.lambda_d, p.eps_0),
            r_max(p.lambda_d),
        )
    }

    fn close(a: f64, b: f64, tol: f64) {
        assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{a} vs {b}");
    }

    const CAP: f64 = 2.786_750_193_874_480_5; // 0.7·0.01^(−0.3)

    #[test]
    fn singularity_rule_of_eq_22() {
        assert!((terminal_cap(0.7, 0.01) - CAP).abs() < 1e-14);
        // |e| ≥ Δ: r·|e|^(r−1)·ė
        let (t, td) = terminal(0.04, 2.0, 0.7, 0.01, CAP);
        close(t, 0.04f64.powf(0.7), 1e-15);
        close(td, 0.7 * 0.04f64.powf(-0.3) * 2.0, 1e-15);
        // |e| < Δ (and e = 0 exactly): gain capped at r·Δ^(r−1)
        let cap = 0.7 * 0.01f64.powf(-0.3); // 2.7867...
        close(cap, 2.786_8, 1e-4);
        for e in [0.0, 1e-12, -1e-5, 0.009_999] {
            let (t, td) = terminal(e, 2.0, 0.7, 0.01, CAP);
            close(td, cap * 2.0, 1e-15);
            close(t, sign(e) * e.abs().powf(0.7), 1e-15);
        }
        // ė = 0, e = 0: 0
        assert_eq!(terminal(0.0, 0.0, 0.7, 0.01, CAP), (0.0, 0.0));
        // negative e beyond Δ: odd in e
        let (t, td) = terminal(-0.04, 2.0, 0.7, 0.01, CAP);
        close(t, -(0.04f64.powf(0.7)), 1e-15);
        close(td, 0.7 * 0.04f64.powf(-0.3) * 2.0, 1e-15);
        // the gain never exceeds the cap
        let mut e = 1e-9;
        while e < 1.0 {
            let (_, td) = terminal(e, 1.0, 0.7, 0.01, CAP);
            assert!(td <= cap * (1.0 + 1e-15));
            e *= 1.1;
        }
    }

    #[test]
    fn sign_sat_sig_pow() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(-2.0), -1.0);
        assert_eq!(sat(0.1, 0.2), 0.5);
        assert_eq!(sat(-0.3, 0.2), -1.0);
        assert_eq!(sig_pow(0.0, 0.7), 0.0);
        close(sig_pow(-0.25, 0.5), -0.5, 1e-15);
    }

    #[test]
    fn smc_by_hand() {
        // θ = 0.1, θ̇ = 0.2, θd = 0.09, θ̇d = 0.25, θ̈d = −0.3
        // e = 0.01, ė = −0.05, s = −0.05 + 0.1 = 0.05, sat(s/1) = 0.05
        // u = −3.47·10·0.05 + 45.35·0.2 + 3.47·(−0.3) − 3.47·10·(−0.05)
        //   = −1.735 + 9.07 − 1.041 + 1.735 = 8.029
        let d = Desired {
            theta: 0.09,
            omega: 0.25,
            alpha: -0.3,
        };
        let c = smc(&table1(), 0.1, 0.2, &d);
        close(c.s, 0.05, 1e-14);
        close(c.u, 8.029, 1e-13);
        // saturated: s = 2.05 with e = 0.21: sat = 1
        let c = smc(&table1(), 0.3, 0.2, &d);
        close(c.s, -0.05 + 2.1, 1e-14);
        close(c.u, -34.7 + 9.07 - 1.041 + 1.735, 1e-13);
    }

    #[test]
    fn tsmc_by_hand() {
        // e = 0.04, ė = −0.05: |e|^0.7 = 0.1050611, s = −0.05 + 10·0.1050611 = 1.000611
        // u = −0.6·3.47·1 − 10·3.47·s^0.7 + 45.35·0.2 + 3.47·(−0.3)
        //     − 3.47·10·0.7·0.04^(−0.3)·(−0.05)
        let d = Desired {
            theta: 0.06,
            omega: 0.25,
            alpha: -0.3,
        };
        let c = tsmc(&table1(), &gains(&table1()), 0.1, 0.2, &d);
        let p = 0.04f64.powf(0.7);
        close(p, 0.105_061_1, 1e-6);
        let s = -0.05 + 10.0 * p;
        close(c.s, s, 1e-14);
        let u = -0.6 * 3.47 - 34.7 * s.powf(0.7) + 9.07 - 1.041
            + 3.47 * 10.0 * 0.7 * 0.04f64.powf(-0.3) * 0.05;
        close(c.u, u, 1e-13);
        // numbers: s^0.7 = 1.000428, 0.04^−0.3 = 2.626528: u = −25.57792
        close(
            u,
            -2.082 - 34.7 * 1.000_428 + 9.07 - 1.041 + 34.7 * 0.7 * 2.626_528 * 0.05,
            1e-6,
        );
        close(c.u, -25.577_92, 1e-6);
        // inside |e| < Δ: e = 0.002, gain r·Δ^(r−1) = 2.78679
        let d = Desired {
            theta: 0.098,
            omega: 0.25,
            alpha: -0.3,
        };
        let c = tsmc(&table1(), &gains(&table1()), 0.1, 0.2, &d);
        let s = -0.05 + 10.0 * 0.002f64.powf(0.7);
        close(c.s, s, 1e-14);
        let u = -0.6 * 3.47 * sign(s) - 34.7 * sig_pow(s, 0.7) + 9.07 - 1.041
            + 34.7 * 0.7 * 0.01f64.powf(-0.3) * 0.05;
        close(c.u, u, 1e-13);
    }

    fn estimate() -> Estimate {
        // x̂ = (0.1, 0.2, 0.05), θ = 0.099: x̃1 = 0.001 (inside ε0 = 1)
        Spo {
            x: [0.1, 0.2, 0.05],
        }
        .estimate(0.099, &SpoGains::from_pole(10.0, 1.0))
    }

    #[test]
    fn smcspo_by_hand() {
        let est = estimate();
        // α3 = 1.8257418583505538, Ψ̂ = α3(α3·0.2 − 0.05) = 0.6666667 − 0.0912871 = 0.5753796
        close(
            est.psi,
            0.2 * 10.0 / 3.0 - 0.05 * (10.0f64 / 3.0).sqrt(),
            1e-14,
        );
        // ê̇ = 0.2 − 30·0.001 − 0.25 = −0.08, ê = 0.1 − 0.09 = 0.01, ŝ = −0.08 + 0.1 = 0.02
        // comp = (300 − 900)·0.001 = −0.6
        // α3ū = −10·0.02 − 0.6 + (−0.3) − Ψ̂ − 10·(−0.08) = −0.3 − Ψ̂
        // u = 3.47·(−0.3 − Ψ̂) + 45.35·0.2
        let d = Desired {
            theta: 0.09,
            omega: 0.25,
            alpha: -0.3,
        };
        let c = smcspo(&table1(), &est, &d);
        close(c.s, 0.02, 1e-13);
        close(c.u, 3.47 * (-0.3 - est.psi) + 9.07, 1e-13);
        close(c.u, 3.47 * (-0.3 - 0.575_379_6) + 9.07, 1e-7);
    }

    #[test]
    fn tsmcspo_by_hand() {
        let est = estimate();
        let d = Desired {
            theta: 0.05,
            omega: 0.25,
            alpha: -0.3,
        };
        // ê = 0.05, ê̇ = −0.08, |ê|^0.7 = 0.1228228, ŝ = −0.08 + 1.228228 = 1.148228 > 0
        // d/dt = 0.7·0.05^(−0.3)·(−0.08) = 0.7·2.45646·(−0.08) = −0.137562
        // α3ū = −3.563·1 − 10·ŝ^0.7 + (−0.6) + (−0.3) − Ψ̂ − 10·(−0.137562)
        let p = table1();
        let g = gains(&p);
        let c = tsmcspo(&p, &g, &est, &d);
        let pe = 0.05f64.powf(0.7);
        close(pe, 0.122_822_8, 1e-6);
        let s = -0.08 + 10.0 * pe;
        close(c.s, s, 1e-13);
        let dd = 0.7 * 0.05f64.powf(-0.3) * (-0.08);
        close(dd, -0.137_562, 1e-5);
        let v = -g.switching_gain - 10.0 * s.powf(0.7) - 0.6 - 0.3 - est.psi - 10.0 * dd;
        close(c.u, 3.47 * v + 45.35 * 0.2, 1e-13);
        close(g.switching_gain, 3.562_993, 1e-6);
        // numbers: ŝ^0.7 = 1.101589, Γ·R_max·k1/ε0 = 3.562993: u = −41.86492
        close(
            c.u,
            3.47 * (-3.562_993 - 11.015_89 - 0.9 - 0.575_380 + 1.375_615) + 9.07,
            1e-6,
        );
        close(c.u, -41.864_92, 1e-6);
        // with sat(ŝ/εc), εc = 2: switching term −3.563·ŝ/2
        let p2 = Parameters {
            switching: enums::Switching::sat.value(),
            eps_c: 2.0,
            ..p
        };
        let c2 = tsmcspo(&p2, &gains(&p2), &est, &d);
        close(
            c2.u - c.u,
            3.47 * (g.switching_gain - g.switching_gain * s / 2.0),
            1e-12,
        );
    }

    #[test]
    fn direction_dependent_damping_by_hand() {
        let off = table1();
        let g = gains(&off);
        let on = Parameters {
            D1: 7.6,
            D1_retract: 8.6,
            asymmetry: enums::Asymmetry::direction.value(),
            ..off
        };
        // off: D1·x2 for both signs, even with a different D1_retract set
        let off2 = Parameters {
            D1_retract: 1.0,
            ..off
        };
        for x2 in [0.3, -0.3, 0.0, -0.0, 1e-300] {
            assert_eq!(damping(&off2, x2).to_bits(), (45.35 * x2).to_bits());
        }
        // on: D1 extending, D1_retract retracting, continuous (0) at rest
        assert_eq!(damping(&on, 0.3), 7.6 * 0.3);
        assert_eq!(damping(&on, -0.3), 8.6 * -0.3);
        assert_eq!(damping(&on, 0.0), 0.0);
        assert!(damping(&on, -1e-12).abs() < 1e-11 && damping(&on, 1e-12).abs() < 1e-11);
        // the laws: only the velocity term changes. TSMCSPO with x̂2 = 0.2 ≥ 0 uses D1 = 7.6;
        // with x̂2 < 0 it uses D1_retract = 8.6.
        let d = Desired {
            theta: 0.05,
            omega: 0.25,
            alpha: -0.3,
        };
        let est = estimate();
        let base = tsmcspo(&off, &g, &est, &d);
        let c = tsmcspo(&on, &g, &est, &d);
        assert_eq!(c.s, base.s);
        close(c.u - base.u, (7.6 - 45.35) * 0.2, 1e-12);
        let neg = Estimate { x2: -0.2, ..est };
        let base = tsmcspo(&off, &g, &neg, &d);
        let c = tsmcspo(&on, &g, &neg, &d);
        close(c.u - base.u, (8.6 - 45.35) * -0.2, 1e-12);
        // SMCSPO, SMC, TSMC take the same term (SMC/TSMC on the measured θ̇)
        let c = smcspo(&on, &neg, &d);
        close(c.u - smcspo(&off, &neg, &d).u, (8.6 - 45.35) * -0.2, 1e-12);
        let c = smc(&on, 0.1, -0.2, &d);
        close(
            c.u - smc(&off, 0.1, -0.2, &d).u,
            (8.6 - 45.35) * -0.2,
            1e-12,
        );
        let c = tsmc(&on, &g, 0.1, 0.2, &d);
        close(
            c.u - tsmc(&off, &g, 0.1, 0.2, &d).u,
            (7.6 - 45.35) * 0.2,
            1e-12,
        );
    }
}

//! The linearised hydraulic natural frequency of the model against
//! ω_h = √(βe·(A1²/V1 + A2²/V2)/m_eq): eigenvalues of the finite-difference Jacobian of the
//! right-hand side at the static equilibrium (u = 0), for several positions and bulk moduli.
#![allow(clippy::unwrap_used)]

use hydraulic_servo::nonlinear::{self, Inputs};
use hydraulic_servo::test_support::*;

#[derive(Clone, Copy, Debug)]
struct C(f64, f64);
impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
}

/// Eigenvalues of a 4×4 matrix: characteristic polynomial by Faddeev-LeVerrier, roots by
/// Durand-Kerner.
fn eigenvalues(a: [[f64; 4]; 4]) -> [C; 4] {
    let n = 4;
    let mut coef = [0.0; 5]; // λ⁴ + c1 λ³ + c2 λ² + c3 λ + c4
    coef[0] = 1.0;
    let mut m = [[0.0; 4]; 4];
    for k in 1..=n {
        // M_k = A·M_{k−1} + c_{k−1}·I, c_k = −tr(A·M_k)/k
        let mut am = [[0.0; 4]; 4];
        for i in 0..n {
            for j in 0..n {
                am[i][j] = (0..n).map(|l| a[i][l] * m[l][j]).sum();
            }
        }
        for i in 0..n {
            for j in 0..n {
                m[i][j] = am[i][j] + if i == j { coef[k - 1] } else { 0.0 };
            }
        }
        let mut tr = 0.0;
        for i in 0..n {
            tr += (0..n).map(|l| a[i][l] * m[l][i]).sum::<f64>();
        }
        coef[k] = -tr / k as f64;
    }
    let p = |z: C| {
        let mut acc = C(1.0, 0.0);
        for &c in &coef[1..] {
            acc = acc.mul(z).add(C(c, 0.0));
        }
        acc
    };
    let scale = coef[1..]
        .iter()
        .enumerate()
        .map(|(i, c)| c.abs().powf(1.0 / (i + 1) as f64))
        .fold(0.0, f64::max);
    let mut z = [C(0.0, 0.0); 4];
    let seed = C(0.4, 0.9);
    let mut w = C(scale, 0.0);
    for zi in &mut z {
        *zi = w;
        w = w.mul(seed);
    }
    for _ in 0..2000 {
        for i in 0..n {
            let mut den = C(1.0, 0.0);
            for j in 0..n {
                if i != j {
                    den = den.mul(z[i].sub(z[j]));
                }
            }
            z[i] = z[i].sub(p(z[i]).div(den));
        }
    }
    z
}

fn natural_frequency(beta_e: f64, theta: f64) -> (f64, f64) {
    let m = plant(|v| {
        v.beta_e = beta_e;
        v.theta_start = theta;
    });
    let p = *m.params();
    let y0 = *m.state();
    let inp = Inputs::default();
    let mut jac = [[0.0; 4]; 4];
    let mut f0 = [0.0; 5];
    nonlinear::rhs(&p, &inp, &y0, &mut f0);
    for (i, v) in f0.iter().enumerate().take(4) {
        assert!(v.abs() < 1e-6, "not at equilibrium: dy[{i}] = {v}");
    }
    let scale = [1e-3, 1e-3, 1e6, 1e6];
    for j in 0..4 {
        let d = 1e-6 * scale[j];
        let (mut yp, mut ym) = (y0, y0);
        yp[j] += d;
        ym[j] -= d;
        let (mut fp, mut fm) = ([0.0; 5], [0.0; 5]);
        nonlinear::rhs(&p, &inp, &yp, &mut fp);
        nonlinear::rhs(&p, &inp, &ym, &mut fm);
        for i in 0..4 {
            jac[i][j] = (fp[i] - fm[i]) / (2.0 * d);
        }
    }
    let ev = eigenvalues(jac);
    let osc = ev
        .iter()
        .copied()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .unwrap();
    (osc.abs(), p.omega_h(p.x_of_theta(theta)))
}

#[test]
fn linearised_frequency_matches_omega_h() {
    for beta_e in [2e8, 1e9, 2e9] {
        for theta in [0.0, 0.4, 0.8] {
            let (w, wh) = natural_frequency(beta_e, theta);
            println!(
                "beta_e {beta_e:e} theta {theta}: eigenvalue |λ| = {w:.2} rad/s, omega_h = {wh:.2} rad/s ({:.2} Hz), rel. diff {:.2e}",
                wh / (2.0 * std::f64::consts::PI),
                w / wh - 1.0
            );
            assert!((w / wh - 1.0).abs() < 0.02);
        }
    }
    // the expected figure: about 51 Hz at mid stroke (x_p = 0.1 m, θ = 0.4 rad)
    let (_, wh) = natural_frequency(1e9, 0.4);
    assert!((wh / (2.0 * std::f64::consts::PI) - 51.0).abs() < 1.5);
}

//! Least squares by the normal equations with Cholesky (the regressors here are few and scaled),
//! with the parameters' standard errors.

// Index loops read like the formulas here.
#![allow(clippy::needless_range_loop)]

use crate::Result;

/// The solution of min ‖A·x − b‖ and its statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct LeastSquares {
    pub x: Vec<f64>,
    /// Standard error of each parameter (σ̂·√diag((AᵀA)⁻¹)).
    pub std_err: Vec<f64>,
    /// Coefficient of determination of the regression.
    pub r2: f64,
    pub rms_residual: f64,
}

/// Solves the least-squares problem for the rows of `a` (each of length m) and targets `b`.
pub fn least_squares(a: &[Vec<f64>], b: &[f64]) -> Result<LeastSquares> {
    let n = a.len().min(b.len());
    let m = a.first().map(Vec::len).unwrap_or(0);
    if n <= m || m == 0 {
        return Err(format!("least squares: {n} rows for {m} unknowns").into());
    }
    // Column scaling for conditioning.
    let mut scale = vec![0.0; m];
    for row in a.iter().take(n) {
        for (s, v) in scale.iter_mut().zip(row) {
            *s += v * v;
        }
    }
    for s in scale.iter_mut() {
        *s = if *s > 0.0 { 1.0 / s.sqrt() } else { 1.0 };
    }
    let mut ata = vec![vec![0.0; m]; m];
    let mut atb = vec![0.0; m];
    for (row, &y) in a.iter().zip(b).take(n) {
        for i in 0..m {
            let ai = row[i] * scale[i];
            atb[i] += ai * y;
            for j in 0..=i {
                ata[i][j] += ai * row[j] * scale[j];
            }
        }
    }
    for i in 0..m {
        for j in 0..i {
            ata[j][i] = ata[i][j];
        }
        // The scaled matrix has a unit diagonal: a 1e-12 ridge keeps an over-parameterized
        // (exactly rank-deficient) regression solvable and changes nothing measurable else.
        ata[i][i] += 1e-12;
    }
    let l = cholesky(&ata)?;
    let z = solve_cholesky(&l, &atb);
    let x: Vec<f64> = z.iter().zip(&scale).map(|(z, s)| z * s).collect();
    let mean = b.iter().take(n).sum::<f64>() / n as f64;
    let mut ss_res = 0.0;
    let mut ss_tot = 0.0;
    for (row, &y) in a.iter().zip(b).take(n) {
        let pred: f64 = row.iter().zip(&x).map(|(a, x)| a * x).sum();
        ss_res += (y - pred).powi(2);
        ss_tot += (y - mean).powi(2);
    }
    let sigma2 = ss_res / (n - m) as f64;
    // diag of (AᵀA)⁻¹ in the scaled variables, unscaled.
    let mut std_err = vec![0.0; m];
    for i in 0..m {
        let mut e = vec![0.0; m];
        e[i] = 1.0;
        let col = solve_cholesky(&l, &e);
        std_err[i] = (sigma2 * col[i]).max(0.0).sqrt() * scale[i];
    }
    Ok(LeastSquares {
        x,
        std_err,
        r2: if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            1.0
        },
        rms_residual: (ss_res / n as f64).sqrt(),
    })
}

fn cholesky(a: &[Vec<f64>]) -> Result<Vec<Vec<f64>>> {
    let m = a.len();
    let mut l = vec![vec![0.0; m]; m];
    for i in 0..m {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if s <= 0.0 {
                    return Err("least squares: the regressors are linearly dependent".into());
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    Ok(l)
}

fn solve_cholesky(l: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let m = l.len();
    let mut y = vec![0.0; m];
    for i in 0..m {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = vec![0.0; m];
    for i in (0..m).rev() {
        let mut s = y[i];
        for k in i + 1..m {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    x
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn recovers_a_line() {
        let a: Vec<Vec<f64>> = (0..10).map(|i| vec![i as f64, 1.0]).collect();
        let b: Vec<f64> = (0..10).map(|i| 3.0 * i as f64 - 2.0).collect();
        let ls = least_squares(&a, &b).unwrap();
        assert!((ls.x[0] - 3.0).abs() < 1e-9 && (ls.x[1] + 2.0).abs() < 1e-9);
        assert!(ls.r2 > 0.999_999);
    }
}

//! Least squares through nalgebra's SVD on column-scaled regressors, with the parameters'
//! standard errors.

use crate::Result;
use nalgebra::{DMatrix, DVector};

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
    if n <= m || m == 0 || a.iter().take(n).any(|row| row.len() != m) {
        return Err(format!("least squares: {n} rows for {m} unknowns").into());
    }
    let raw = DMatrix::from_fn(n, m, |i, j| a[i][j]);
    // Column scaling to unit norm, for conditioning.
    let scale: Vec<f64> = raw
        .column_iter()
        .map(|c| {
            let norm = c.norm();
            if norm > 0.0 { 1.0 / norm } else { 1.0 }
        })
        .collect();
    let scaled = DMatrix::from_fn(n, m, |i, j| raw[(i, j)] * scale[j]);
    let target = DVector::from_fn(n, |i, _| b[i]);
    let svd = scaled.clone().svd(true, true);
    let largest = svd.singular_values.max();
    // Directions with a singular value below 1e-12 of the largest are treated as absent (an
    // over-parameterized regression stays solvable); they carry no information anyway.
    let cutoff = 1e-12 * largest;
    if largest <= 0.0 || svd.singular_values.iter().any(|s| !s.is_finite()) {
        return Err("least squares: the regressors are zero or not finite".into());
    }
    let z = svd
        .solve(&target, cutoff)
        .map_err(|e| format!("least squares: {e}"))?;
    let x: Vec<f64> = z.iter().zip(&scale).map(|(z, s)| z * s).collect();
    let residual = &target - &scaled * &z;
    let ss_res = residual.norm_squared();
    let mean = target.mean();
    let ss_tot = target.iter().map(|y| (y - mean).powi(2)).sum::<f64>();
    let sigma2 = ss_res / (n - m) as f64;
    // diag((AᵀA)⁻¹) = Σ_k (V_ik / σ_k)² in the scaled variables, then unscaled.
    let v_t = svd.v_t.as_ref().ok_or("least squares: the SVD has no V")?;
    let std_err = (0..m)
        .map(|i| {
            let d: f64 = svd
                .singular_values
                .iter()
                .enumerate()
                .filter(|(_, s)| **s > cutoff)
                .map(|(k, s)| (v_t[(k, i)] / s).powi(2))
                .sum();
            (sigma2 * d).max(0.0).sqrt() * scale[i]
        })
        .collect();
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

    #[test]
    fn standard_errors_match_the_textbook_formula_for_a_mean() {
        // y = c + noise: the standard error of c is s/√n.
        let b = [1.0, 2.0, 4.0, 1.0, 2.0];
        let a: Vec<Vec<f64>> = b.iter().map(|_| vec![1.0]).collect();
        let ls = least_squares(&a, &b).unwrap();
        let n = b.len() as f64;
        let mean = b.iter().sum::<f64>() / n;
        let s = (b.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        assert!((ls.x[0] - mean).abs() < 1e-12);
        assert!((ls.std_err[0] - s / n.sqrt()).abs() < 1e-12);
    }
}

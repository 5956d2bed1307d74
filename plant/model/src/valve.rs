//! Critically lapped 4/3 servo valve: four metering edges P→A, A→T, P→B, B→T, each with the
//! turbulent orifice law Q = kv·x_v·√|Δp|·sign(Δp) (the kq·ka·√ΔP·u terms of eq. 28),
//! regularised near Δp = 0 so that the Jacobian stays finite.

use super::params::Params;

/// Regularised signed square root: Δp / (Δp² + dp_reg²)^¼.
///
/// Equals sign(Δp)·√|Δp| to within 0.25 % for |Δp| ≥ 10·dp_reg, is odd, C∞, and has the finite
/// slope 1/√dp_reg at Δp = 0 (a laminar orifice there).
#[inline(always)]
pub fn signed_sqrt(dp: f64, dp_reg2: f64) -> f64 {
    dp / (dp * dp + dp_reg2).sqrt().sqrt()
}

/// Spool position actually used: the command saturated at ±u_sat.
#[inline(always)]
pub fn saturate(u: f64, u_sat: f64) -> f64 {
    u.clamp(-u_sat, u_sat)
}

/// The spool's physical range, an invariant of every state: it starts at sat(u) and its lag
/// runs toward sat(u), so |x_v| ≤ u_sat.
pub fn check_spool(p: &Params, x_v: f64) -> Result<(), String> {
    if x_v.abs() <= p.u_sat {
        Ok(())
    } else {
        Err(format!(
            "the spool position x_v = {} V lies beyond its saturation u_sat = {} V",
            fmi_core::Num(x_v),
            fmi_core::Num(p.u_sat)
        ))
    }
}

/// Flows into chamber 1 and chamber 2 \[m³/s\] for spool position `xv` \[V\] and chamber pressures.
///
/// x_v ≥ 0 opens P→A and B→T, x_v < 0 opens A→T and P→B (critically lapped: no overlap, no
/// underlap, no flow at x_v = 0):
///   Q1 = kv·(x⁺·S(Ps − P1) − x⁻·S(P1 − Pt))
///   Q2 = kv·(x⁻·S(Ps − P2) − x⁺·S(P2 − Pt))
/// with x⁺ = max(x_v, 0), x⁻ = max(−x_v, 0) and S the regularised signed square root.
#[inline(always)]
pub fn flows(p: &Params, xv: f64, p1: f64, p2: f64) -> (f64, f64) {
    if xv >= 0.0 {
        let q1 = p.kv * xv * signed_sqrt(p.ps - p1, p.dp_reg2);
        let q2 = -p.kv * xv * signed_sqrt(p2 - p.pt, p.dp_reg2);
        (q1, q2)
    } else {
        let xn = -xv;
        let q1 = -p.kv * xn * signed_sqrt(p1 - p.pt, p.dp_reg2);
        let q2 = p.kv * xn * signed_sqrt(p.ps - p2, p.dp_reg2);
        (q1, q2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_sqrt_is_sqrt_away_from_zero() {
        let r2 = 1e10;
        for dp in [1e6, 2e7, -3.5e6] {
            let exact = f64::signum(dp) * f64::abs(dp).sqrt();
            assert!((signed_sqrt(dp, r2) / exact - 1.0).abs() < 3e-3);
        }
        assert_eq!(signed_sqrt(0.0, r2), 0.0);
        assert!((signed_sqrt(1.0, r2) - 1.0 / 1e5f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn rated_flow() {
        let v = super::super::Values::default();
        let p = Params::from_values(&v);
        // At 10 V and 35 bar across an edge, the flow is 10 l/min.
        let q = p.kv * 10.0 * 35e5f64.sqrt();
        assert!((q * 60000.0 - 10.0).abs() < 1e-9);
    }
}

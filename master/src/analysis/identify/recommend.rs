//! The controller parameters identify recommends from the fits, and the rules that give them.

use super::fit::Identified;
use super::steady::Steady;
use crate::import::fmu::Value;

/// What `identify` recommends for the controller, and whether to trust it.
#[derive(Clone, Debug)]
pub struct Recommendation {
    pub id: Identified,
    pub j1: f64,
    pub d1: f64,
    pub d1_retract: f64,
    /// From the input's range through the mapping; `None` when it declares none.
    pub u_max: Option<f64>,
    /// Where that range comes from, for the report.
    pub u_max_from: String,
    pub lambda_d: f64,
    pub r_max: f64,
    /// The controller's sample period: the step the experiment ran at (the loop's step).
    pub ts: f64,
    /// The command that holds the plant at rest \[V\] (the fit's constant load) and whether it
    /// was found because the given offset did not hold it ([`find_hold`](super::find_hold)).
    pub hold: f64,
    pub hold_found: bool,
    /// The perturbation bound measured \[V\] and the Γ it gives ([`gamma_for`]).
    pub perturbation: f64,
    pub gamma: f64,
    /// Half-width of the dead band found in V, 0 when none is significant, and its std. error.
    pub deadband: f64,
    pub deadband_found: f64,
    pub deadband_std_err: f64,
    /// The fit's quality in words, and why it is refused (if it is).
    pub quality: String,
    pub refusal: Option<String>,
}

/// Γ for a perturbation bound `perturbation` \[V\] on a plant of inertia `j1` \[V·s²/rad\], at least
/// the default 1. Assumption 1 (eq. 3) asks Γ > |Ψ|, and the sliding condition of eq. 23,
/// Γ·R_max·(k1/ε0) > (k1/ε0)·|x̃2|, holds with |x̃2| ≤ R_max·|Ψ| (eq. 12, 18) for exactly that
/// Γ. Ψ is in the observer model's unit (eq. 4: θ̈ = α3·ū + Ψ, rad/s²), and a command of
/// `perturbation` volts is an acceleration of perturbation/J1 there (u = J1·α3·ū + D1·x̂2, eq. 34).
pub fn gamma_for(perturbation: f64, j1: f64) -> f64 {
    let gamma = perturbation.abs() / j1;
    if gamma.is_finite() {
        gamma.max(1.0)
    } else {
        1.0
    }
}

/// The perturbation bound identify measures \[V\]: the holding command (the controller's eq. 32
/// has no constant load, so all of it is Ψ for the observer) plus three rms residuals of the
/// step experiment's fit (what the model leaves unexplained at steady velocity).
pub fn perturbation_bound(hold: f64, steady: &Steady) -> f64 {
    hold.abs() + 3.0 * steady.rms_residual
}

/// The boundary layer εc of the switching function sat(ŝ/εc) (rad/s, `switching = 2`) for Γ
/// at λd and Ts: at least 0.2 (Section 5's), and wide enough that the switching term does not
/// chatter between samples. Inside the layer eq. 23 reads ŝ̇ = −(G/εc)·ŝ with G = Γ·R_max·(k1/ε0)
/// and k1/ε0 = 3λd (eq. 15, 21); sampled every Ts the layer holds ŝ without overshoot while
/// G·Ts/εc ≤ 1. A Γ measured from a large load (a drive holding its load) with εc = 0.2 puts
/// G·Ts/εc far above 2: u then switches between ±u_max every sample.
pub fn eps_c_for(gamma: f64, lambda_d: f64, ts: f64) -> f64 {
    let eps_c = switching_gain(gamma, lambda_d) * ts;
    if eps_c.is_finite() {
        eps_c.max(0.2)
    } else {
        0.2
    }
}

/// The controller's switching gain for Γ at λd (eq. 21), as the controller computes it; k1/ε0 = 3λd
/// whatever ε0 (eq. 15).
fn switching_gain(gamma: f64, lambda_d: f64) -> f64 {
    use tsmcspo_control::spo::{SpoGains, r_max};
    tsmcspo_control::laws::switching_gain(
        gamma,
        &SpoGains::from_pole(lambda_d, 1.0),
        r_max(lambda_d),
    )
}

/// λd for Ts: 20 1/s (the paper's faster pole) unless eq. 17's λd·Ts ≤ 1/15 asks for less.
pub fn lambda_d_for(ts: f64) -> f64 {
    20.0_f64.min(1.0 / (15.0 * ts))
}

impl Recommendation {
    /// The boundary layer of sat(ŝ/εc) that the recommended Γ needs ([`eps_c_for`]).
    pub fn eps_c(&self) -> f64 {
        eps_c_for(self.gamma, self.lambda_d, self.ts)
    }

    /// The controller parameters to set, as (name, value).
    pub fn parameters(&self) -> Vec<(String, Value)> {
        let mut p = vec![
            ("J1".to_string(), Value::Real(self.j1)),
            ("D1".to_string(), Value::Real(self.d1)),
            ("D1_retract".to_string(), Value::Real(self.d1_retract)),
            ("lambda_d".to_string(), Value::Real(self.lambda_d)),
            ("Ts".to_string(), Value::Real(self.ts)),
            ("gamma".to_string(), Value::Real(self.gamma)),
            ("eps_c".to_string(), Value::Real(self.eps_c())),
        ];
        if let Some(u) = self.u_max {
            p.push(("u_max".to_string(), Value::Real(u)));
        }
        if self.deadband > 0.0 {
            p.push(("u_db".to_string(), Value::Real(self.deadband)));
        }
        p
    }

    pub fn report(&self) -> String {
        let mut s = self.id.report();
        s.push_str(&format!(
            "dead band: {:.4} +- {:.4} V in the controller's unit ({})\n",
            self.deadband_found,
            self.deadband_std_err,
            if self.deadband > 0.0 {
                "significant: compensated in the fit, recommended as u_db"
            } else {
                "not significant"
            }
        ));
        s.push_str(&format!("fit quality: {}\n", self.quality));
        if self.hold_found {
            s.push_str(&format!(
                "holding command: the plant needs about {:.4} V to hold; identified around it (as --offset {:.4})\n",
                self.hold, self.hold
            ));
        }
        s.push_str("recommended controller parameters:\n");
        s.push_str(&format!("  J1         = {:.6e} V.s2/rad\n", self.j1));
        s.push_str(&format!("  D1         = {:.6} V.s/rad\n", self.d1));
        s.push_str(&format!(
            "  D1_retract = {:.6} V.s/rad (with asymmetry = 1; D1 extending at steady velocity {:.6})\n",
            self.d1_retract,
            self.id.steady.map_or(f64::NAN, |s| s.d1_extend)
        ));
        match self.u_max {
            Some(u) => s.push_str(&format!(
                "  u_max      = {u:.6} V ({})\n",
                self.u_max_from
            )),
            None => s.push_str(
                "  u_max      : the plant's input declares no range; set it to your actuator's limit\n",
            ),
        }
        s.push_str(&format!(
            "  lambda_d   = {:.1} 1/s for Ts = {} s (eq. 17: lambda_d*Ts = {:.3} <= 1/15; eq. 18: R_max = {:.5} s)\n",
            self.lambda_d,
            self.ts,
            self.lambda_d * self.ts,
            self.r_max
        ));
        s.push_str(&format!(
            "  gamma      = {:.6} rad/s2 (perturbation bound {:.4} V = |holding command| + 3 x rms residual, over J1: Assumption 1, eq. 3, 23)\n",
            self.gamma, self.perturbation
        ));
        s.push_str(&format!(
            "  eps_c      = {:.6} rad/s (sat switching: Gamma*R_max*3*lambda_d*Ts = {:.4} over the least 0.2, so that the switching term does not chatter between samples)\n",
            self.eps_c(),
            switching_gain(self.gamma, self.lambda_d) * self.ts
        ));
        if self.deadband > 0.0 {
            s.push_str(&format!(
                "  u_db       = {:.6} V (dead-band compensation)\n",
                self.deadband
            ));
        }
        match &self.refusal {
            Some(r) => s.push_str(&format!("REFUSED: {r}\n")),
            None => s.push_str("accepted: set these on the controller\n"),
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_boundary_layer_keeps_the_switching_gain_within_one_sample() {
        // The own plant's Γ ≈ 7 at λd = 20: Section 5's 0.2 is wide enough.
        assert_eq!(eps_c_for(7.0, 20.0, 0.002), 0.2);
        // A loaded drive's Γ = 600: G·Ts/εc = 1 exactly, at 10x the layer for 10x the step.
        let g = 600.0 * tsmcspo_control::spo::r_max(20.0) * 60.0; // Γ·R_max·3λd, by hand
        let eps_c = eps_c_for(600.0, 20.0, 0.002);
        assert!((g * 0.002 / eps_c - 1.0).abs() < 1e-12, "{eps_c}");
        assert!((eps_c_for(600.0, 20.0, 0.02) / eps_c - 10.0).abs() < 1e-9);
        assert_eq!(eps_c_for(f64::NAN, 20.0, 0.002), 0.2);
    }
}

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

/// λd for Ts: 20 1/s (the paper's faster pole) unless eq. 17's λd·Ts ≤ 1/15 asks for less.
pub fn lambda_d_for(ts: f64) -> f64 {
    20.0_f64.min(1.0 / (15.0 * ts))
}

impl Recommendation {
    /// The controller parameters to set, as (name, value).
    pub fn parameters(&self) -> Vec<(String, Value)> {
        let mut p = vec![
            ("J1".to_string(), Value::Real(self.j1)),
            ("D1".to_string(), Value::Real(self.d1)),
            ("D1_retract".to_string(), Value::Real(self.d1_retract)),
            ("lambda_d".to_string(), Value::Real(self.lambda_d)),
            ("Ts".to_string(), Value::Real(self.ts)),
            ("gamma".to_string(), Value::Real(self.gamma)),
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
        if self.deadband > 0.0 {
            s.push_str(&format!(
                "  u_db       = {:.6} V (dead-band compensation)\n",
                self.deadband
            ));
        }
        match &self.refusal {
            Some(r) => s.push_str(&format!("REFUSED: {r}\n")),
            None => s.push_str("accepted: set these on the controller (switching = 2, eps_c = 0.2 for a real plant)\n"),
        }
        s
    }
}

//! The paper's scenarios as loop configurations, shared by the demo, the tests and the benches.

use crate::Result;
use crate::closed_loop::coupling::LoopConfig;
use crate::import::fmu::{Fmu, Value};

/// The four laws of Table 2 and their `controller` selector values.
pub const LAWS: [(&str, i32); 4] = [("SMC", 1), ("SMCSPO", 2), ("TSMC", 3), ("TSMCSPO", 4)];

pub fn law_value(name: &str) -> Result<i32> {
    LAWS.iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|(_, v)| *v)
        .ok_or_else(|| format!("unknown law `{name}` (SMC, SMCSPO, TSMC, TSMCSPO)").into())
}

/// Section 4: the reduced plant (`model` = 1, exact angle fed back), the built-in Figure 6
/// reference, 0-40 s, the controller's defaults (Table 1, J1 = 3.47, D1 = 45.35, sign switching).
pub fn section4(law: &str) -> Result<LoopConfig> {
    Ok(LoopConfig::new(law)
        .controller("controller", Value::Int(law_value(law)?))
        .controller("reference", Value::Int(1))
        .plant("model", Value::Int(1)))
}

/// The paper's rig numbers of Section 5: (law, λd, max error in degrees).
pub const PAPER_RIG: [(&str, f64, f64); 4] = [
    ("TSMCSPO", 10.0, 0.292),
    ("TSMCSPO", 20.0, 0.2285),
    ("SMCSPO", 10.0, 0.985),
    ("SMCSPO", 20.0, 0.6864),
];

/// Section 5's analogue: the nonlinear plant (`model` = 2) with its encoder fed back, a ±10 V
/// command limit, sat switching with εc = 0.2, Γ = 1, J1 and D1 as identified, and the Figure 6
/// reference offset to start at the plant's `theta_start`.
pub fn section5(
    law: &str,
    lambda_d: f64,
    j1: f64,
    d1: f64,
    theta_start: f64,
) -> Result<LoopConfig> {
    let mut cfg = LoopConfig::new(&format!("{law}_ld{lambda_d}"))
        .controller("controller", Value::Int(law_value(law)?))
        .controller("reference", Value::Int(1))
        .controller("theta_d0", Value::Real(theta_start))
        .controller("lambda_d", Value::Real(lambda_d))
        .controller("u_max", Value::Real(10.0))
        .controller("switching", Value::Int(2))
        .controller("eps_c", Value::Real(0.2))
        .controller("gamma", Value::Real(1.0))
        .controller("J1", Value::Real(j1))
        .controller("D1", Value::Real(d1))
        .plant("model", Value::Int(2));
    cfg.encoder = true;
    Ok(cfg)
}

/// A parameter's value as the FMU starts it (read from a fresh instance in initialization mode,
/// where FMI 2.0 allows fmi2GetReal).
pub fn start_value(fmu: &Fmu, name: &str) -> Result<f64> {
    let mut s = fmu.instantiate("start_value")?;
    s.setup_experiment(0.0, 1.0)?;
    s.enter_initialization_mode()?;
    s.get_real(name)
}

/// Beyond the paper: a Section 5 loop with the controller's direction-dependent damping
/// (`asymmetry` = direction): `d1_extend` for x̂2 ≥ 0 (the `D1` parameter) and `d1_retract`
/// for x̂2 < 0 (docs/controller.md, eq. 34a-34c).
pub fn section5_asymmetric(
    law: &str,
    lambda_d: f64,
    j1: f64,
    d1_extend: f64,
    d1_retract: f64,
    theta_start: f64,
) -> Result<LoopConfig> {
    let mut cfg = section5(law, lambda_d, j1, d1_extend, theta_start)?
        .controller("asymmetry", Value::Int(1))
        .controller("D1_retract", Value::Real(d1_retract));
    cfg.label = format!("{law}+asym_ld{lambda_d}");
    Ok(cfg)
}

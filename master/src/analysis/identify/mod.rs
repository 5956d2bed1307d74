//! Identification of J1 and D1 of eq. 32 (J1·θ̈ = u − D1·θ̇ − Ψ) from any plant FMU, through a
//! [`Mapping`] of its variables (the interface's `u` and `theta` by default), and the controller
//! parameters it recommends ([`identify_mapped`], [`Recommendation`]: also u_max, λd, the dead
//! band, and a verdict).
//!
//! **Experiment.** The plant alone, stepped at h = 2 ms; u = PRBS + Kp·(θ0 − θ): a pseudo-random
//! binary sequence of ±`amplitude` volts with random hold times of 1 to 100 steps (a flat
//! spectrum from about 0.05 Hz up to the Nyquist frequency) plus a weak proportional feedback that
//! only keeps the link near its start angle θ0 (its pole, Kp/D1, lies below 1 rad/s). The
//! regression uses the u actually applied, so the feedback biases nothing on noise-free data.
//!
//! **Model.** With v_k = (θ_{k+1} − θ_k)/h the mean velocity over step k and u held over the
//! step (zero-order hold), eq. 32 is exactly
//!
//! ```text
//! v_k = a·v_{k−1} + β0·u_k + β1·u_{k−1} + γ·(θ_k − θ0) + c,   a = exp(−h·D1/J1),
//! D1 = (1 − a)/(β0 + β1),   J1 = −D1·h / ln a
//! ```
//!
//! (γ absorbs a load that grows with the angle, such as the reduced plant's h·θ or gravity's
//! change with the angle; c a constant load such as an unbalanced weight). Fit A solves it by
//! least squares; fit A± splits β0, β1 by the sign of u − offset (the excitation's centre, the
//! holding command of a loaded plant) and gives D1 extending (u > 0) and
//! retracting (u < 0), which differ for a single-rod cylinder.
//!
//! **When J1 cannot be identified.** On a valve-controlled cylinder J1/D1 is a fraction of a
//! millisecond (≈ 0.3 ms for the nonlinear plant FMU): a = exp(−h·D1/J1) ≈ 1e-3, and what the
//! 2 ms samples show of the fast dynamics is the lightly damped hydraulic mode (≈ 400 rad/s),
//! which a second-order model cannot fit (fit A's R² falls well below 1 and its a is that
//! ringing, not a lag). Fit A is used only when it explains the data (R² ≥ 0.999) and its lag
//! is resolvable (a three standard errors above 0, J1/D1 ≥ h/2). Otherwise `identify` uses
//! fit L, a low-frequency fit: u, v and θ pass through the same low-pass filter F (two first-
//! order stages at ω_f = 20 rad/s, far below the hydraulic mode), which leaves the linear
//! relation v = G(z)·u intact and removes the ringing; at low frequency
//! G ≈ (1/D1)·(1 − T_eq·p), so
//!
//! ```text
//! F v = (1/D1)·F u − (T_eq/D1)·d/dt(F u) + γ·F(θ − θ0) + c,   J1 = D1·T_eq
//! ```
//!
//! T_eq is the velocity response's total low-frequency lag: for eq. 32 it is J1/D1, for the
//! cylinder the hydraulic mode's 2·ζ_h/ω_h plus any valve lag and the lag of the pressures'
//! swing between the load-holding levels of the two directions. J1 = D1·T_eq is thus the
//! hydraulic-mode equivalent in the wide sense: the second-order model with the same
//! low-frequency phase. Fit B, a third-order velocity model (v_k on v_{k−1}, v_{k−2}, u_k,
//! u_{k−1}, u_{k−2}, θ_k − θ0 and 1), is reported beside it: its pole pair is the hydraulic mode
//! (ω_h, ζ_h), which lies below the 250 Hz Nyquist frequency, and 2·ζ_h·D1/ω_h is the narrow
//! hydraulic-mode equivalent. The report says which J1 was used. The SPO treats what the model
//! misses as perturbation, so J1 is not critical: D1 matters more.

mod excitation;
mod fit;
mod recommend;
mod steady;

pub use excitation::{Excitation, Record, SplitMix, excite, excite_mapped};
pub use fit::{Identified, J1Source, fit};
pub use recommend::{Recommendation, eps_c_for, gamma_for, lambda_d_for, perturbation_bound};
pub use steady::{
    STEP_HOLD, STEP_WINDOW, Steady, Window, fit_deadband, fit_steady, steady_gains, step_windows,
    through_deadband,
};

use crate::Result;
use crate::import::fmu::Value;
use crate::plant::PlantModel;
use crate::plant::mapping::Mapping;

/// Excites the plant FMU and fits J1, D1.
/// Also runs the step experiment for the direction split at steady velocity ([`Steady`]).
pub fn identify(
    plant: &dyn PlantModel,
    params: &[(String, Value)],
    ex: &Excitation,
) -> Result<Identified> {
    let mut id = fit(&excite(plant, params, ex)?)?;
    id.steady = Some(steady_gains(plant, params, ex, id.stiffness)?);
    Ok(id)
}

/// The controller's default sample period `Ts` in s, the start value of its variable table (the
/// recommendation takes the step identify ran at, `Recommendation::ts`).
pub fn controller_sample_period() -> f64 {
    tsmcspo_control::Parameters::default().Ts
}

/// Passes of the PRBS at most: the first around the given offset, each further one around the
/// holding command the previous fit found.
const HOLD_PASSES: usize = 3;

/// The PRBS experiment and its fit around a command that holds the plant. A constant load
/// (a weight, a load torque) turns the plant backwards under steps around a command that does not
/// hold it, and the step experiment then sees one direction only. The PRBS's centering feedback
/// keeps the plant near its start even so, and its fit's constant load is the holding command
/// (v = 0 at θ0 in eq. 32 with the load: u = offset): when it lies more than half the amplitude
/// away from the excitation's centre, the experiment runs again around it. Refused, naming the
/// command, when it does not settle or when the steps around it (±2 × amplitude) would leave the
/// input's range. Returns the record, its fit and the excitation it ran with.
pub fn find_hold(
    plant: &dyn PlantModel,
    mapping: &Mapping,
    params: &[(String, Value)],
    ex: &Excitation,
    u_max: Option<f64>,
) -> Result<(Record, Identified, Excitation)> {
    let mut ex = ex.clone();
    let mut hold = ex.offset;
    for pass in 1..=HOLD_PASSES {
        let rec = excite_mapped(plant, mapping, params, &ex)?;
        let span = rec
            .theta
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        let moved = span.1 - span.0;
        if moved.is_nan() || moved <= 1e-9 {
            return Err(format!(
                "identification refused: the position `{}` did not move under the excitation (+-{} around {}); check the mapping (input `{}`, gain {}) and raise --amplitude",
                mapping.position.name, ex.amplitude, ex.offset, mapping.input.name, mapping.input.gain
            )
            .into());
        }
        let id = fit(&rec)?;
        hold = id.offset;
        if (hold - ex.offset).abs() <= 0.5 * ex.amplitude {
            return Ok((rec, id, ex));
        }
        let reach = hold.abs() + 2.0 * ex.amplitude;
        if let Some(limit) = u_max.filter(|&limit| reach > limit) {
            return Err(format!(
                "identification refused: the plant needs about {hold:.3} V to hold, and the steps of +-2 x {} V around it reach {reach:.3} V, beyond the input's range +-{limit}: run with --offset {hold:.3} and a smaller --amplitude",
                ex.amplitude
            )
            .into());
        }
        if pass == HOLD_PASSES {
            break;
        }
        ex.offset = hold;
    }
    Err(format!(
        "identification refused: the holding command did not settle in {HOLD_PASSES} passes: the plant needs about {hold:.3} V to hold (the last pass ran around {:.3} V); run with --offset {hold:.3}",
        ex.offset
    )
    .into())
}

/// Identification through a mapping: the PRBS fit (again around the holding command when the
/// given offset does not hold the plant, [`find_hold`]), the step experiment, a dead band if the
/// steps show one (then the PRBS fit again with the command the valve passes), the
/// recommendation and its verdict.
pub fn identify_mapped(
    plant: &dyn PlantModel,
    mapping: &Mapping,
    params: &[(String, Value)],
    ex: &Excitation,
    u_max: Option<(f64, String)>,
) -> Result<Recommendation> {
    let (rec, id, held) = find_hold(plant, mapping, params, ex, u_max.as_ref().map(|u| u.0))?;
    let hold_found = held.offset != ex.offset;
    let ex = &held;
    let mut id = id;
    // The steps must outlast the velocity lag J1/D1 (10 lags, at least the own plant's 0.6 s).
    let hold_s = STEP_HOLD.max(10.0 * id.j1 / id.d1).min(10.0);
    let windows = step_windows(plant, mapping, params, ex, hold_s)?;
    let (db, db_se) = fit_deadband(&windows)?;
    // Significant: well above its standard error and 2 % of the excitation.
    let found = db > 3.0 * db_se && db > 0.02 * ex.amplitude;
    let deadband = if found { db } else { 0.0 };
    if found {
        let passed = Record {
            h: rec.h,
            u: rec.u.iter().map(|&u| through_deadband(u, db)).collect(),
            theta: rec.theta.clone(),
            centre: through_deadband(rec.centre, db),
        };
        id = fit(&passed)?;
    }
    let steady = fit_steady(&windows, id.stiffness, deadband, hold_s)?;
    id.steady = Some(steady);
    let mut refusal = None;
    let quality = match id.j1_source {
        J1Source::VelocityLag => format!(
            "good: fit A explains the velocity (R2 = {:.6} >= 0.999, free-run fit {:.1} %)",
            id.r2, id.sim_fit_a
        ),
        J1Source::LowFrequency => {
            if id.r2_fit_l < 0.98 {
                refusal = Some(format!(
                    "the low-frequency fit explains too little (R2 = {:.4} < 0.98): the plant is not close to eq. 32 over this excitation; try a smaller --amplitude, a longer --duration or an --offset that holds the plant in its working range",
                    id.r2_fit_l
                ));
            }
            format!(
                "fair: J1 is the low-frequency equivalent (fit L R2 = {:.6}; fit A R2 = {:.4} < 0.999)",
                id.r2_fit_l, id.r2
            )
        }
        J1Source::Floor => {
            refusal = Some("J1 is not identifiable from this response (no resolvable lag, no low-frequency lag)".into());
            "poor".into()
        }
    };
    if windows.iter().any(|w| w.omega.abs() < 1e-12) {
        refusal.get_or_insert_with(|| {
            format!(
                "the plant did not move in some step of +-{} around {} (a dead band or a limit stop?): raise --amplitude",
                ex.amplitude, ex.offset
            )
        });
    }
    // The PRBS and the steps see the same plant only if their D1 agree.
    let d1_steps = 0.5 * (steady.d1_extend + steady.d1_retract);
    if !(0.67..=1.5).contains(&(id.d1 / d1_steps)) {
        refusal.get_or_insert_with(|| {
            format!(
                "the PRBS fit (D1 = {:.4}) and the steps (D1 = {d1_steps:.4}) disagree: a dead band, a limit or a nonlinearity that this excitation cannot separate; try a larger --amplitude",
                id.d1
            )
        });
    }
    if found && db > 0.8 * ex.amplitude {
        refusal.get_or_insert_with(|| {
            format!(
                "the dead band found ({db:.4}) is close to the excitation's amplitude {}: raise --amplitude to at least {:.3}",
                ex.amplitude,
                2.0 * db
            )
        });
    }
    // The controller samples at the loop's step, the step identify ran at.
    let ts = ex.h;
    let lambda_d = lambda_d_for(ts);
    let perturbation = perturbation_bound(id.offset, &steady);
    Ok(Recommendation {
        j1: id.j1,
        d1: id.d1,
        d1_retract: steady.d1_retract,
        u_max: u_max.as_ref().map(|u| u.0),
        u_max_from: u_max.map(|u| u.1).unwrap_or_default(),
        lambda_d,
        r_max: tsmcspo_control::spo::r_max(lambda_d),
        ts,
        hold: id.offset,
        hold_found,
        perturbation,
        gamma: gamma_for(perturbation, id.j1),
        deadband,
        deadband_found: db,
        deadband_std_err: db_se,
        quality,
        refusal,
        id,
    })
}

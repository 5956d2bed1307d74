//! The TSMCSPO controller core: the paper's TSMCSPO (Wang et al. 2019, Section 2.3 and eq. 34)
//! and its comparison laws SMC, SMCSPO and TSMC (Section 4), with the sliding perturbation
//! observer (Section 2.2), one sample instant at a time. The FMU `tsmcspo` wraps it; firmware and
//! PLC runtimes call it directly ([`capi`], `include/tsmcspo_control.h`). The code the FMU runs
//! is the code the target runs, and the results are the same bits.
//!
//! `no_std`, no heap, no panic on any input: a parameter outside its range is a
//! [`ParameterError`], and non-finite inputs give non-finite outputs that the caller refuses
//! ([`Outputs::first_non_finite`]). All arithmetic is `f64` with `libm`'s functions (pure Rust),
//! so that every platform computes the same bits.
//!
//! The source is a picture of the design:
//! - [`spo`]: the observer (eq. 4-6, 13-16), its pole placement (eq. 15) and R_max (eq. 18);
//! - [`laws`]: SMC, SMCSPO, TSMC, TSMCSPO and the singularity rule (eq. 19-22, 34);
//! - [`reference`](mod@reference): the built-in Figure 6 trajectory;
//! - [`sampler`]: the sample instants k·Ts from the start time;
//! - [`Parameters`]: generated from the FMU's variable table (the one source of truth), with
//!   the checks of its rows; [`check`] adds the relations between parameters;
//! - this file: one sample instant, [`Controller::sample`].
//!
//! At each sample instant t_k the controller samples its inputs, brings the observer from
//! t_(k−1) to t_k (ū held, measurement interpolated between the two samples), evaluates the law
//! at t_k, and limits u to ±u_max.
#![cfg_attr(not(test), no_std)]

// A static library for a hosted C program (a PLC runtime on Linux) takes std's panic handler;
// the code itself uses core only, which the bare-metal build proves.
#[cfg(all(not(test), not(target_os = "none")))]
extern crate std;

pub mod capi;
pub mod laws;
mod parameters;
pub mod reference;
pub mod sampler;
pub mod spo;

pub use parameters::{ParameterError, Parameters, enums, vr};

use laws::{Desired, Gains};
use reference::Figure6;
use sampler::Sampler;
use spo::{Discrete, Spo, SpoGains};

/// The `controller` selector's values (from the table, see [`enums::Controller`]).
pub const SMC: i32 = enums::Controller::SMC.value();
pub const SMCSPO: i32 = enums::Controller::SMCSPO.value();
pub const TSMC: i32 = enums::Controller::TSMC.value();
pub const TSMCSPO: i32 = enums::Controller::TSMCSPO.value();

/// The inputs at a sample instant (the FMU's inputs of the same names).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// measured link angle θ1 \[rad\]
    pub theta: f64,
    /// measured link velocity (SMC and TSMC only) \[rad/s\]
    pub omega: f64,
    /// desired angle θ1d (`reference` = inputs) \[rad\]
    pub theta_ref: f64,
    /// desired velocity \[rad/s\]
    pub omega_ref: f64,
    /// desired acceleration \[rad/s2\]
    pub alpha_ref: f64,
}

/// What one sample instant computes (the FMU's outputs of the same names).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// servo-valve command, limited to ±u_max \[V\]
    pub u: f64,
    /// reference angle, velocity and acceleration used at the sample
    pub theta_d: f64,
    pub omega_d: f64,
    pub alpha_d: f64,
    /// SPO estimates x̂1, x̂2 and Ψ̂ (eq. A2)
    pub theta_hat: f64,
    pub omega_hat: f64,
    pub psi_hat: f64,
    /// sliding variable of the active law
    pub s_hat: f64,
    /// measured tracking error θ − θd \[rad\]
    pub e: f64,
    /// normalized SPO input ū = (u − D1·x̂2)/(J1·α3) held over the sample period (eq. 34)
    pub u_bar: f64,
}

impl Outputs {
    /// Every output by its name in the FMU, in the FMU's order.
    pub fn named(&self) -> [(&'static str, f64); 10] {
        [
            ("u", self.u),
            ("theta_d", self.theta_d),
            ("omega_d", self.omega_d),
            ("alpha_d", self.alpha_d),
            ("theta_hat", self.theta_hat),
            ("omega_hat", self.omega_hat),
            ("psi_hat", self.psi_hat),
            ("s_hat", self.s_hat),
            ("e", self.e),
            ("u_bar", self.u_bar),
        ]
    }

    /// The first output that is not finite, if any: such a sample is refused by the caller.
    /// Inlined: its caller runs it every sample.
    #[inline(always)]
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        // Fast path: a sum of finite values is finite or overflows to ±inf, and a NaN or an
        // infinity makes the sum NaN or infinite: a finite sum proves every value finite.
        let sum = self.u
            + self.theta_d
            + self.omega_d
            + self.alpha_d
            + self.theta_hat
            + self.omega_hat
            + self.psi_hat
            + self.s_hat
            + self.e
            + self.u_bar;
        if sum.is_finite() {
            return None;
        }
        self.first_non_finite_by_name()
    }

    #[cold]
    #[inline(never)]
    fn first_non_finite_by_name(&self) -> Option<(&'static str, f64)> {
        self.named().into_iter().find(|(_, x)| !x.is_finite())
    }
}

/// What the fixed parameters λd, ε0 and Ts determine: the SPO's gains (eq. 15), R_max
/// (eq. 18) and the observer's exact discretization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    pub spo: SpoGains,
    /// R_max of eq. 18 \[s\]
    pub r_max: f64,
    /// `None` for a design it refuses (RK4 then, see `Spo::advance_with`)
    discrete: Option<Discrete>,
}

impl Design {
    pub fn new(p: &Parameters) -> Self {
        let spo = SpoGains::from_pole(p.lambda_d, p.eps_0);
        Design {
            spo,
            r_max: spo::r_max(p.lambda_d),
            discrete: Discrete::new(&spo, p.Ts),
        }
    }
}

/// The controller's state between sample instants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    pub sampler: Sampler,
    pub spo: Spo,
    /// the measured angle at the last sample instant
    pub theta_prev: f64,
    /// ū held since the last sample instant
    pub u_bar_prev: f64,
}

impl State {
    /// Before the first sample instant, at `t0`, with sample period `ts`.
    pub fn new(t0: f64, ts: f64) -> Self {
        State {
            sampler: Sampler::new(t0, ts),
            spo: Spo::default(),
            theta_prev: 0.0,
            u_bar_prev: 0.0,
        }
    }
}

/// The relations between parameters that one row of the table cannot say. λd·Ts ≤ 1: the
/// sampled observer needs it (eq. 17 advises ≤ 1/15).
pub fn check_relations(p: &Parameters) -> Result<(), ParameterError> {
    if p.lambda_d * p.Ts <= 1.0 {
        Ok(())
    } else {
        Err(ParameterError {
            name: c"lambda_d",
            value: p.lambda_d,
            requirement:
                c"<= 1/Ts (the sampled observer needs lambda_d·Ts <= 1; eq. 17 advises <= 1/15)",
        })
    }
}

impl core::fmt::Display for ParameterError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "parameter {} = {} is out of range: it must be {}",
            self.name.to_str().unwrap_or("?"),
            self.value,
            self.requirement.to_str().unwrap_or("?")
        )
    }
}

/// Every check: each row of the table, then the relations.
pub fn check(p: &Parameters) -> Result<(), ParameterError> {
    p.check_rows()?;
    check_relations(p)
}

/// The controller for one set of parameters: the parameters, what they determine, and the
/// built-in reference. Its state lives apart ([`State`]), so that a caller can run a sample on
/// a copy and drop it (the FMU refuses a step whose outputs are not finite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controller {
    parameters: Parameters,
    design: Design,
    gains: Gains,
    figure6: Figure6,
}

impl Controller {
    /// The controller for checked parameters ([`check`]).
    pub fn new(p: &Parameters) -> Result<Self, ParameterError> {
        check(p)?;
        Ok(Self::unchecked(p))
    }

    /// The controller for parameters the caller checks itself (the FMU checks with its own
    /// messages, and shows the calculated parameters of a design it then refuses). Unchecked
    /// values never panic; they give non-finite outputs.
    pub fn unchecked(p: &Parameters) -> Self {
        let design = Design::new(p);
        Controller {
            parameters: *p,
            design,
            gains: Gains::new(p, &design.spo, design.r_max),
            figure6: Figure6::new(),
        }
    }

    /// New values of the tunable parameters, with the design of the fixed ones kept (they
    /// cannot change while the controller runs). Unchecked, as [`Controller::unchecked`].
    pub fn retune(&mut self, p: &Parameters) {
        self.parameters = *p;
        self.gains = Gains::new(p, &self.design.spo, self.design.r_max);
    }

    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    pub fn design(&self) -> &Design {
        &self.design
    }

    /// The reference at t_k: the inputs, or Figure 6 plus theta_d0.
    fn desired(&self, tk: f64, inputs: &Inputs) -> Desired {
        let p = &self.parameters;
        if p.reference == enums::Reference::figure6.value() {
            let (theta, omega, alpha) = self.figure6.at(tk);
            Desired {
                theta: theta + p.theta_d0,
                omega,
                alpha,
            }
        } else {
            Desired {
                theta: inputs.theta_ref,
                omega: inputs.omega_ref,
                alpha: inputs.alpha_ref,
            }
        }
    }

    /// One sample instant `tk` (the instant `st.sampler.next` is due at): advances the observer
    /// in `st` and returns the outputs to hold. The caller marks the instant done
    /// (`st.sampler.done()`) once it accepts the outputs.
    pub fn sample(&self, st: &mut State, tk: f64, inputs: &Inputs) -> Outputs {
        let p = &self.parameters;
        let theta = inputs.theta;
        let g = &self.design.spo;
        if st.sampler.next == 0 {
            st.spo = Spo::start(theta);
        } else {
            st.spo.advance_with(
                self.design.discrete.as_ref(),
                st.theta_prev,
                theta,
                st.u_bar_prev,
                st.sampler.ts,
                g,
            );
        }
        let est = st.spo.estimate(theta, g);
        let desired = self.desired(tk, inputs);
        let gains = &self.gains;
        let cmd = match p.controller {
            SMC => laws::smc(p, theta, inputs.omega, &desired),
            SMCSPO => laws::smcspo(p, &est, &desired),
            TSMC => laws::tsmc(p, gains, theta, inputs.omega, &desired),
            _ => laws::tsmcspo(p, gains, &est, &desired),
        };
        let u = limit(cmd.u, p.u_max);
        // The SPO's input is what the plant really gets, the limit included (eq. 34 inverted,
        // with the same velocity term as the law: eq. 34b of docs/controller.md). With
        // dead-band compensation the valve passes u (the offset is eaten by its dead band).
        let u_bar = (u - laws::damping(p, est.x2)) / (p.J1 * g.alpha3);
        let u = limit(laws::deadband_inverse(u, p.u_db, p.u_db_band), p.u_max);
        st.theta_prev = theta;
        st.u_bar_prev = u_bar;
        Outputs {
            u,
            theta_d: desired.theta,
            omega_d: desired.omega,
            alpha_d: desired.alpha,
            theta_hat: est.x1,
            omega_hat: est.x2,
            psi_hat: est.psi,
            s_hat: cmd.s,
            e: theta - desired.theta,
            u_bar,
        }
    }
}

/// ±u_max without f64::clamp, which panics unless u_max >= 0 (a NaN u stays NaN and is refused
/// by the caller).
pub fn limit(u: f64, u_max: f64) -> f64 {
    if u > u_max {
        u_max
    } else if u < -u_max {
        -u_max
    } else {
        u
    }
}

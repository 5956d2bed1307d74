//! The controller FMU `tsmcspo`: the paper's TSMCSPO (Wang et al. 2019, Section 2.3 and eq. 34)
//! and its comparison laws SMC, SMCSPO and TSMC (Section 4), with the sliding perturbation
//! observer (Section 2.2), as a sampled-data controller.
//!
//! The source is a picture of the design:
//! - [`spo`]: the observer (eq. 4-6, 13-16), its pole placement (eq. 15) and R_max (eq. 18);
//! - [`laws`]: SMC, SMCSPO, TSMC, TSMCSPO and the singularity rule (eq. 19-22, 34);
//! - [`reference`](mod@reference): the built-in Figure 6 trajectory;
//! - [`sampler`]: the sample instants k·Ts from the start time;
//! - this file: the FMI model gluing them together.
//!
//! At each sample instant t_k the controller samples its inputs, brings the observer from
//! t_(k−1) to t_k (ū held, measurement interpolated between the two samples), evaluates the law
//! at t_k, limits u to ±u_max, and holds the result until t_(k+1). After fmi2DoStep(t, h) the
//! outputs are those of the last sample instant in [t, t + h).

pub mod laws;
pub mod reference;
pub mod sampler;
pub mod spo;
pub mod variables;

mod generated {
    include!(concat!(env!("OUT_DIR"), "/values.rs"));
    include!(concat!(env!("OUT_DIR"), "/fmi2.rs"));
}
pub use generated::{GUID, MODEL_DESCRIPTION_XML, Values, enums, vr};

use fmi_core::{Log, Model, ModelError, StateError, StateReader, StateWriter, require};
use laws::{Asymmetry, Desired, Gains, Switching};
use reference::Figure6;
use sampler::Sampler;
use spo::{Discrete, Spo, SpoGains};

/// The `controller` enumeration's values (from the table, see [`enums::Controller`]).
pub const SMC: i32 = enums::Controller::SMC.value();
pub const SMCSPO: i32 = enums::Controller::SMCSPO.value();
pub const TSMC: i32 = enums::Controller::TSMC.value();
pub const TSMCSPO: i32 = enums::Controller::TSMCSPO.value();

/// The most sample instants one fmi2DoStep runs (bounded work per call): a longer step is
/// discarded, and the master splits it. 100 000 samples are 200 s at the paper's Ts = 2 ms.
pub const MAX_SAMPLES_PER_STEP: u32 = 100_000;

/// The controller's state beyond the variable values.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Internal {
    sampler: Sampler,
    spo: Spo,
    /// the measured angle at the last sample instant
    theta_prev: f64,
    /// ū held since the last sample instant
    u_bar_prev: f64,
    /// consecutive samples with u at ±u_max (for the one-second saturation warning; a log
    /// matter only, so not part of the serialized FMU state)
    saturated: u64,
}

impl Internal {
    fn new(t0: f64, ts: f64) -> Self {
        Internal {
            sampler: Sampler::new(t0, ts),
            spo: Spo::default(),
            theta_prev: 0.0,
            u_bar_prev: 0.0,
            saturated: 0,
        }
    }
}

/// What one sample instant computes: the held outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Outputs {
    u: f64,
    desired: Desired,
    theta_hat: f64,
    omega_hat: f64,
    psi_hat: f64,
    s_hat: f64,
    e: f64,
    u_bar: f64,
}

impl Outputs {
    fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        // Fast path: a sum of finite values is finite or overflows to ±inf, and a NaN or an
        // infinity makes the sum NaN or infinite: a finite sum proves every value finite.
        let sum = self.u
            + self.desired.theta
            + self.desired.omega
            + self.desired.alpha
            + self.theta_hat
            + self.omega_hat
            + self.psi_hat
            + self.s_hat
            + self.e
            + self.u_bar;
        if sum.is_finite() {
            return None;
        }
        [
            ("u", self.u),
            ("theta_d", self.desired.theta),
            ("omega_d", self.desired.omega),
            ("alpha_d", self.desired.alpha),
            ("theta_hat", self.theta_hat),
            ("omega_hat", self.omega_hat),
            ("psi_hat", self.psi_hat),
            ("s_hat", self.s_hat),
            ("e", self.e),
            ("u_bar", self.u_bar),
        ]
        .into_iter()
        .find(|(_, x)| !x.is_finite())
    }
}

/// The gains the laws use, derived from the parameters once at initialization and again
/// whenever a tunable parameter changes (not in every step).
#[derive(Clone, Copy)]
struct Context {
    spo: SpoGains,
    gains: Gains,
}

#[derive(Clone)]
pub struct Controller {
    values: Values,
    state: Internal,
    figure6: Figure6,
    /// the observer's exact discretization for λd, ε0, Ts (fixed parameters: made again only
    /// where they can change, see `update_design`); `None` for a design it refuses (RK4 then)
    discrete: Option<Discrete>,
    /// gains derived from the parameters, see `update_design` and `parameters_changed`
    ctx: Context,
}

impl Controller {
    fn spo_gains(v: &Values) -> SpoGains {
        SpoGains {
            k1: v.k1,
            k2: v.k2,
            alpha3: v.alpha3,
            eps0: v.eps_0,
        }
    }

    fn gains(v: &Values) -> Gains {
        Gains {
            j1: v.J1,
            d1: v.D1,
            d1_retract: v.D1_retract,
            asymmetry: if v.asymmetry == enums::Asymmetry::direction.value() {
                Asymmetry::Direction
            } else {
                Asymmetry::Off
            },
            beta: v.beta,
            eta: v.eta,
            r: v.r,
            delta: v.delta,
            eps_c: v.eps_c,
            // eq. 21: Γ·R_max·(k1/ε0)
            cap: laws::terminal_cap(v.r, v.delta),
            switching_gain: v.gamma * v.R_max * (v.k1 / v.eps_0),
            switching: if v.switching == enums::Switching::sat.value() {
                Switching::Sat
            } else {
                Switching::Sign
            },
            k1_smc: v.K1,
            c: v.c,
            eta2: v.eta2,
            eta3: v.eta3,
        }
    }

    fn context(v: &Values) -> Context {
        Context {
            spo: Self::spo_gains(v),
            gains: Self::gains(v),
        }
    }

    /// What the fixed parameters λd, ε0 and Ts determine: the calculated parameters (eq. 15
    /// and eq. 18) and the observer's discretization; then the gains. Called where fixed
    /// parameters can change: initialization and a restored FMU state.
    fn update_design(&mut self) {
        let v = &mut self.values;
        let g = SpoGains::from_pole(v.lambda_d, v.eps_0);
        v.k1 = g.k1;
        v.k2 = g.k2;
        v.alpha3 = g.alpha3;
        v.R_max = spo::r_max(v.lambda_d);
        self.discrete = Discrete::new(&g, v.Ts);
        self.ctx = Self::context(&self.values);
    }

    /// The reference at t_k: the inputs, or Figure 6 plus theta_d0.
    fn desired(&self, tk: f64) -> Desired {
        let v = &self.values;
        if v.reference == enums::Reference::figure6.value() {
            let (theta, omega, alpha) = self.figure6.at(tk);
            Desired {
                theta: theta + v.theta_d0,
                omega,
                alpha,
            }
        } else {
            Desired {
                theta: v.theta_ref,
                omega: v.omega_ref,
                alpha: v.alpha_ref,
            }
        }
    }

    /// One sample instant t_k: advances `st` (observer) and returns the outputs to hold.
    fn run_sample(&self, st: &mut Internal, tk: f64, ctx: &Context) -> Outputs {
        let v = &self.values;
        let theta = v.theta;
        let g = &ctx.spo;
        if st.sampler.next == 0 {
            st.spo = Spo::start(theta);
        } else {
            st.spo.advance_with(
                self.discrete.as_ref(),
                st.theta_prev,
                theta,
                st.u_bar_prev,
                st.sampler.ts,
                g,
            );
        }
        let est = st.spo.estimate(theta, g);
        let desired = self.desired(tk);
        let gains = &ctx.gains;
        let cmd = match v.controller {
            SMC => laws::smc(gains, theta, v.omega, &desired),
            SMCSPO => laws::smcspo(gains, &est, &desired),
            TSMC => laws::tsmc(gains, theta, v.omega, &desired),
            _ => laws::tsmcspo(gains, &est, &desired),
        };
        let u = limit(cmd.u, v.u_max);
        // The SPO's input is what the plant really gets, the limit included (eq. 34 inverted,
        // with the same velocity term as the law: eq. 34b of docs/controller.md). With
        // dead-band compensation the valve passes u (the offset is eaten by its dead band).
        let u_bar = (u - laws::damping(gains, est.x2)) / (v.J1 * g.alpha3);
        let u = limit(laws::deadband_inverse(u, v.u_db, v.u_db_band), v.u_max);
        st.theta_prev = theta;
        st.u_bar_prev = u_bar;
        Outputs {
            u,
            desired,
            theta_hat: est.x1,
            omega_hat: est.x2,
            psi_hat: est.psi,
            s_hat: cmd.s,
            e: theta - desired.theta,
            u_bar,
        }
    }

    fn hold(&mut self, o: &Outputs) {
        let v = &mut self.values;
        v.u = o.u;
        v.theta_d = o.desired.theta;
        v.omega_d = o.desired.omega;
        v.alpha_d = o.desired.alpha;
        v.theta_hat = o.theta_hat;
        v.omega_hat = o.omega_hat;
        v.psi_hat = o.psi_hat;
        v.s_hat = o.s_hat;
        v.e = o.e;
        v.u_bar = o.u_bar;
    }

    /// The outputs the first sample at `t0` would give with the current inputs, without
    /// advancing anything: what the outputs show before the first fmi2DoStep.
    fn preview(&mut self, t0: f64) {
        let mut st = Internal::new(t0, self.values.Ts);
        let o = self.run_sample(&mut st, t0, &self.ctx);
        if o.first_non_finite().is_none() {
            self.hold(&o);
        }
    }

    /// The sample instant `tk`, the next of `st`: the law, the check of its outputs, the
    /// saturation warning. What fmi2DoStep/fmi3DoStep run for each instant in their step and
    /// fmi3ActivateModelPartition for its tick. On an error the caller drops `st` (a copy), so the
    /// state stays that of the last good instant.
    fn sample(&self, st: &mut Internal, tk: f64, log: &mut dyn Log) -> Result<Outputs, ModelError> {
        let o = self.run_sample(st, tk, &self.ctx);
        if let Some((name, x)) = o.first_non_finite() {
            return Err(ModelError::discard(format!(
                "at the sample instant t = {} the output {name} = {x} is not finite: the step is refused and the outputs keep their last values",
                fmi_core::Num(tk)
            )));
        }
        st.sampler.done();
        // Warn once when u has sat at its limit for more than one second of samples.
        if o.u.abs() >= self.values.u_max {
            st.saturated += 1;
            if st.saturated == (1.0 / st.sampler.ts).floor() as u64 + 1 {
                log.warning(
                    "u has been at +-u_max for more than 1 s of samples: the plant does not follow; check J1 and D1 (identify the plant first), u_max and the signs of the coupling",
                );
            }
        } else {
            st.saturated = 0;
        }
        Ok(o)
    }

    fn check_inputs(&self) -> Result<(), ModelError> {
        let v = &self.values;
        // The layer refuses non-finite sets, so this holds in practice: check it cheaply first.
        if (v.theta + v.omega + v.theta_ref + v.omega_ref + v.alpha_ref).is_finite() {
            return Ok(());
        }
        for (name, x) in [
            ("theta", v.theta),
            ("omega", v.omega),
            ("theta_ref", v.theta_ref),
            ("omega_ref", v.omega_ref),
            ("alpha_ref", v.alpha_ref),
        ] {
            if !x.is_finite() {
                return Err(ModelError::discard(format!(
                    "input {name} = {x} is not a finite number: the step is refused and the outputs keep their last values"
                )));
            }
        }
        Ok(())
    }
}

/// ±u_max without f64::clamp, which panics unless u_max >= 0 (a NaN u stays NaN and is refused
/// by the caller).
fn limit(u: f64, u_max: f64) -> f64 {
    if u > u_max {
        u_max
    } else if u < -u_max {
        -u_max
    } else {
        u
    }
}

impl Model for Controller {
    type Values = Values;
    const DESCRIPTION: &'static fmi_core::ModelDescription = &variables::DESCRIPTION;
    const GUID: &'static str = GUID;

    fn new() -> Self {
        let values = Values::default();
        let mut c = Controller {
            state: Internal::new(0.0, values.Ts),
            figure6: Figure6::new(),
            discrete: None,
            ctx: Self::context(&values),
            values,
        };
        c.update_design();
        c
    }

    fn values(&self) -> &Values {
        &self.values
    }

    fn values_mut(&mut self) -> &mut Values {
        &mut self.values
    }

    /// What the table's ranges cannot say (`check_parameters` checks every row against its
    /// `min`/`max` and enumeration before this).
    fn check_relations(&self) -> Result<(), ModelError> {
        let v = &self.values;
        let lt = v.lambda_d * v.Ts;
        require(
            "lambda_d",
            v.lambda_d,
            lt <= 1.0,
            &format!(
                "<= 1/Ts = {} (the sampled observer needs lambda_d·Ts <= 1; eq. 17 advises <= 1/15)",
                fmi_core::Num(1.0 / v.Ts)
            ),
        )
    }

    fn update_initial_values(&mut self, start_time: f64) {
        self.update_design();
        if self.check_parameters().is_ok() {
            self.preview(start_time);
        }
    }

    /// Only tunable parameters change while stepping: the gains, not the design.
    fn parameters_changed(&mut self) {
        self.ctx = Self::context(&self.values);
    }

    fn exit_initialization(
        &mut self,
        start_time: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        self.update_design();
        self.state = Internal::new(start_time, self.values.Ts);
        self.preview(start_time);
        if log.events_enabled() {
            let v = &self.values;
            let law = enums::Controller::from_value(v.controller).map_or("?", |c| c.name());
            log.event(&format!(
                "{law} initialized at t = {start_time} s: Ts = {} s, lambda_d = {} 1/s (k1 = {}, k2 = {}, alpha3 = {}, R_max = {} s, eq. 15 and 18)",
                v.Ts, v.lambda_d, v.k1, v.k2, v.alpha3, v.R_max
            ));
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        self.check_inputs()?;
        let mut st = self.state;
        let mut last = None;
        let mut samples = 0u32;
        while let Some(tk) = st.sampler.due(t + h) {
            samples += 1;
            if samples > MAX_SAMPLES_PER_STEP {
                return Err(ModelError::discard(format!(
                    "the step of {} s needs more than {MAX_SAMPLES_PER_STEP} samples of Ts = {} s: it is refused (split it into shorter steps)",
                    fmi_core::Num(h),
                    fmi_core::Num(st.sampler.ts)
                )));
            }
            last = Some(self.sample(&mut st, tk, log)?);
        }
        self.state = st;
        if let Some(o) = last {
            self.hold(&o);
        }
        Ok(())
    }

    fn write_state(&self, w: &mut StateWriter) {
        let s = &self.state;
        w.f64(s.sampler.t0);
        w.f64(s.sampler.ts);
        w.u64(s.sampler.next);
        w.f64s(&s.spo.x);
        w.f64(s.theta_prev);
        w.f64(s.u_bar_prev);
    }

    fn read_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        let t0 = r.f64()?;
        let ts = r.f64()?;
        let next = r.u64()?;
        let mut x = [0.0; 3];
        r.f64s(&mut x)?;
        let theta_prev = r.f64()?;
        let u_bar_prev = r.f64()?;
        if !(ts > 0.0 && t0.is_finite()) {
            return Err(StateError::InvalidValue("the controller's sampler"));
        }
        self.state = Internal {
            sampler: Sampler { t0, ts, next },
            spo: Spo { x },
            theta_prev,
            u_bar_prev,
            saturated: 0,
        };
        self.update_design();
        Ok(())
    }
}

fmi2::export_fmi2!(Controller);

/// The FMI 3.0 description generated from the same table (instantiation token and XML); the
/// FMI 3.0 entry points of the same model sit beside the FMI 2.0 ones in one shared library.
pub mod fmi3_description {
    include!(concat!(env!("OUT_DIR"), "/fmi3.rs"));
}
fmi3::export_fmi3!(
    Controller,
    fmi3_description::INSTANTIATION_TOKEN,
    scheduled_execution = fmi3_scheduled_description::INSTANTIATION_TOKEN
);

/// The FMI 3.0 Scheduled Execution FMU `tsmcspo_clocked` of the same table (token and XML).
pub mod fmi3_scheduled_description {
    include!(concat!(env!("OUT_DIR"), "/fmi3_scheduled.rs"));
}

/// Scheduled Execution: the clock `sample` ticks at the sample instants t0 + k·Ts, and each
/// activation runs the one instant due, with the code fmi3DoStep runs for it.
impl fmi3::scheduled_execution::ScheduledModel for Controller {
    const SCHEDULED_EXECUTION: &'static fmi3::scheduled_execution::ScheduledExecutionDescription =
        &variables::SCHEDULED_EXECUTION;

    fn clock_interval(&self) -> f64 {
        self.values.Ts
    }

    fn next_tick(&self) -> f64 {
        self.state.sampler.instant(self.state.sampler.next)
    }

    fn activate(&mut self, log: &mut dyn Log) -> Result<(), ModelError> {
        self.check_inputs()?;
        let mut st = self.state;
        let tk = st.sampler.instant(st.sampler.next);
        let o = self.sample(&mut st, tk, log)?;
        self.state = st;
        self.hold(&o);
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod tests;

//! The controller FMU `tsmcspo`: the paper's TSMCSPO (Wang et al. 2019, Section 2.3 and eq. 34)
//! and its comparison laws SMC, SMCSPO and TSMC (Section 4), with the sliding perturbation
//! observer (Section 2.2), as a sampled-data controller.
//!
//! The source is a picture of the design:
//! - the controller core, crate `tsmcspo-control` (no_std, the code firmware runs too):
//!   [`spo`], the observer (eq. 4-6, 13-16), its pole placement (eq. 15) and R_max (eq. 18);
//!   [`laws`], SMC, SMCSPO, TSMC, TSMCSPO and the singularity rule (eq. 19-22, 34);
//!   [`reference`](mod@reference), the built-in Figure 6 trajectory; [`sampler`], the sample
//!   instants k·Ts from the start time; one sample instant, `tsmcspo_control::Controller`;
//! - [`variables`]: the variable table, from which the core's `Parameters` are generated;
//! - this file: the FMI model around the core (state, checks, logging, serialization).
//!
//! At each sample instant t_k the controller samples its inputs, brings the observer from
//! t_(k−1) to t_k (ū held, measurement interpolated between the two samples), evaluates the law
//! at t_k, limits u to ±u_max, and holds the result until t_(k+1). After fmi2DoStep(t, h) the
//! outputs are those of the last sample instant in [t, t + h).

pub mod variables;

/// The controller core the FMU wraps (no_std, also built for firmware): the observer, the laws,
/// the reference and the sampler, under their former paths.
pub use tsmcspo_control::{laws, reference, sampler, spo};

mod generated {
    include!(concat!(env!("OUT_DIR"), "/values.rs"));
    include!(concat!(env!("OUT_DIR"), "/fmi2.rs"));
}
pub use generated::{GUID, MODEL_DESCRIPTION_XML, Values, enums, vr};

use fmi_core::{
    Clock, Log, Model, ModelError, Num, StateError, StateReader, StateWriter, VariableValues,
    require,
};
use sampler::Sampler;
use spo::Spo;
use tsmcspo_control::{Inputs, Outputs, Parameters};

pub use tsmcspo_control::{SMC, SMCSPO, TSMC, TSMCSPO};

/// The most sample instants one fmi2DoStep runs (bounded work per call): a longer step is
/// discarded, and the master splits it. 100 000 samples are 200 s at the paper's Ts = 2 ms.
pub const MAX_SAMPLES_PER_STEP: u32 = 100_000;

/// The controller's state beyond the variable values.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Internal {
    core: tsmcspo_control::State,
    /// consecutive samples with u at ±u_max (for the one-second saturation warning; a log
    /// matter only, so not part of the serialized FMU state)
    saturated: u64,
}

impl Internal {
    fn new(t0: f64, ts: f64) -> Self {
        Internal {
            core: tsmcspo_control::State::new(t0, ts),
            saturated: 0,
        }
    }

    /// The invariants of the controller's state, which a restored FMU state must keep: before
    /// initialization no sample has run; after it the sample clock is the one initialization
    /// started at the start time with the period Ts, and it stands at the time (every instant
    /// before it run, none after it). The observer's states are estimates: finite is all
    /// (`read_state`).
    fn check(&self, ts: f64, clock: &Clock) -> Result<(), ModelError> {
        let sampler = &self.core.sampler;
        let refused = |what: String| Err(ModelError::error(what));
        if !clock.initialized {
            if sampler.next != 0 {
                return refused(format!(
                    "the sampler's next sample index {} is not 0 before initialization",
                    sampler.next
                ));
            }
            return Ok(());
        }
        if sampler.ts != ts {
            return refused(format!(
                "the sampler's period {} s is not Ts = {} s",
                Num(sampler.ts),
                Num(ts)
            ));
        }
        if sampler.t0 != clock.start_time {
            return refused(format!(
                "the sampler's start time {} s is not the start time {} s",
                Num(sampler.t0),
                Num(clock.start_time)
            ));
        }
        if !sampler.stands_at(clock.time, clock.scheduled) {
            return refused(format!(
                "the sampler's next sample index {} (t = {} s) does not follow the time t = {} s: every sample before the time has run, and none after it",
                sampler.next,
                Num(sampler.instant(sampler.next)),
                Num(clock.time)
            ));
        }
        Ok(())
    }
}

#[derive(Clone)]
pub struct Controller {
    values: Values,
    state: Internal,
    /// the core for the parameters in `values`: made again where fixed parameters can change
    /// (`update_design`), retuned when a tunable one does (`parameters_changed`)
    core: tsmcspo_control::Controller,
}

/// The parameters in the values, by the value references of the one table.
fn parameters(v: &Values) -> Parameters {
    Parameters::from_value_references(
        |vr| v.real(vr).unwrap_or(f64::NAN),
        |vr| v.integer(vr).unwrap_or(i32::MIN),
    )
}

impl Controller {
    /// What the fixed parameters λd, ε0 and Ts determine: the calculated parameters (eq. 15
    /// and eq. 18) and the observer's discretization; then the gains. Called where fixed
    /// parameters can change: initialization and a restored FMU state.
    fn update_design(&mut self) {
        self.core = tsmcspo_control::Controller::unchecked(&parameters(&self.values));
        self.show_design();
    }

    /// The core's design as the calculated parameters.
    fn show_design(&mut self) {
        let d = self.core.design();
        let v = &mut self.values;
        v.k1 = d.spo.k1;
        v.k2 = d.spo.k2;
        v.alpha3 = d.spo.alpha3;
        v.R_max = d.r_max;
    }

    fn inputs(&self) -> Inputs {
        let v = &self.values;
        Inputs {
            theta: v.theta,
            omega: v.omega,
            theta_ref: v.theta_ref,
            omega_ref: v.omega_ref,
            alpha_ref: v.alpha_ref,
        }
    }

    fn hold(&mut self, o: &Outputs) {
        let v = &mut self.values;
        v.u = o.u;
        v.theta_d = o.theta_d;
        v.omega_d = o.omega_d;
        v.alpha_d = o.alpha_d;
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
        let mut st = tsmcspo_control::State::new(t0, self.values.Ts);
        let o = self.core.sample(&mut st, t0, &self.inputs());
        if o.first_non_finite().is_none() {
            self.hold(&o);
        }
    }

    /// The sample instant `tk`, the next of `st`: the law, the check of its outputs, the
    /// saturation warning. What fmi2DoStep/fmi3DoStep run for each instant in their step and
    /// fmi3ActivateModelPartition for its tick. On an error the caller drops `st` (a copy), so the
    /// state stays that of the last good instant. Inlined into its callers, which run it every
    /// sample.
    #[inline(always)]
    fn sample(&self, st: &mut Internal, tk: f64, log: &mut dyn Log) -> Result<Outputs, ModelError> {
        let o = self.core.sample(&mut st.core, tk, &self.inputs());
        if let Some((name, x)) = o.first_non_finite() {
            return Err(ModelError::discard(format!(
                "at the sample instant t = {} the output {name} = {x} is not finite: the step is refused and the outputs keep their last values",
                fmi_core::Num(tk)
            )));
        }
        st.core.sampler.done();
        // Warn once when u has sat at its limit for more than one second of samples.
        if o.u.abs() >= self.values.u_max {
            st.saturated += 1;
            if st.saturated == (1.0 / st.core.sampler.ts).floor() as u64 + 1 {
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

impl Model for Controller {
    type Values = Values;
    const DESCRIPTION: &'static fmi_core::ModelDescription = &variables::DESCRIPTION;
    const GUID: &'static str = GUID;

    fn new() -> Self {
        let values = Values::default();
        let mut c = Controller {
            state: Internal::new(0.0, values.Ts),
            core: tsmcspo_control::Controller::unchecked(&parameters(&values)),
            values,
        };
        c.show_design();
        c
    }

    fn values(&self) -> &Values {
        &self.values
    }

    fn values_mut(&mut self) -> &mut Values {
        &mut self.values
    }

    /// What the table's ranges cannot say (`check_parameters` checks every row against its
    /// `min`/`max` and a selector's values before this).
    fn check_relations(&self) -> Result<(), ModelError> {
        let v = &self.values;
        require(
            "lambda_d",
            v.lambda_d,
            tsmcspo_control::check_relations(&parameters(v)).is_ok(),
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
        self.core.retune(&parameters(&self.values));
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
        while let Some(tk) = st.core.sampler.due(t + h) {
            samples += 1;
            if samples > MAX_SAMPLES_PER_STEP {
                return Err(ModelError::discard(format!(
                    "the step of {} s needs more than {MAX_SAMPLES_PER_STEP} samples of Ts = {} s: it is refused (split it into shorter steps)",
                    fmi_core::Num(h),
                    fmi_core::Num(st.core.sampler.ts)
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
        let s = &self.state.core;
        w.f64(s.sampler.t0);
        w.f64(s.sampler.ts);
        w.u64(s.sampler.next);
        w.f64s(&s.spo.x);
        w.f64(s.theta_prev);
        w.f64(s.u_bar_prev);
    }

    fn read_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        let t0 = r.finite("the sampler's start time")?;
        let ts = r.finite("the sampler's period")?;
        let next = r.u64()?;
        let mut x = [0.0; 3];
        r.finite_f64s(&mut x, "the observer's state")?;
        let theta_prev = r.finite("the angle of the last sample")?;
        let u_bar_prev = r.finite("the u_bar held since the last sample")?;
        self.state = Internal {
            core: tsmcspo_control::State {
                sampler: Sampler { t0, ts, next },
                spo: Spo { x },
                theta_prev,
                u_bar_prev,
            },
            saturated: 0,
        };
        self.update_design();
        Ok(())
    }

    fn check_state(&self, clock: &Clock) -> Result<(), ModelError> {
        self.state.check(self.values.Ts, clock)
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
        let sampler = &self.state.core.sampler;
        sampler.instant(sampler.next)
    }

    fn activate(&mut self, log: &mut dyn Log) -> Result<(), ModelError> {
        self.check_inputs()?;
        let mut st = self.state;
        let tk = st.core.sampler.instant(st.core.sampler.next);
        let o = self.sample(&mut st, tk, log)?;
        self.state = st;
        self.hold(&o);
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod tests;

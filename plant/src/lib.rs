//! The plant FMU `hydraulic_servo`: the paper's hydraulic servo (Wang et al. 2019, Section 3.1)
//! as an FMI 2.0 and FMI 3.0 Co-Simulation and Model Exchange FMU. The model is the crate
//! `hydraulic_servo_model` (plant/model), re-exported here:
//!
//! - `variables`: the variable table (interface, parameters, units);
//! - `params`: parameters as the equations use them, and their checks;
//! - `valve`: the critically lapped 4/3 servo valve (flow terms of eq. 28);
//! - `nonlinear`: model 2, cylinder + link (eq. 25-28);
//! - `reduced`: model 1, the identified 2nd-order model (eq. 32, 35);
//! - `integrator`: the DOPRI5 embedded pair with step control;
//! - `encoder`: the encoder's quantization of theta;
//! - `state_table`: the Model Exchange states and event indicators;
//!
//! and in this crate: `continuous`, the same model as a continuous-time model (Model Exchange);
//! this file, the glue to the FMI layer (`fmi_core::Model`).

pub mod continuous;
#[cfg(feature = "test-support")]
pub mod test_support;
pub use hydraulic_servo_model::{
    Values, encoder, enums, integrator, nonlinear, params, reduced, state_table, valve, variables,
    vr,
};

mod generated {
    include!(concat!(env!("OUT_DIR"), "/fmi2.rs"));
}
pub use generated::{GUID, MODEL_DESCRIPTION_XML};

use fmi_core::{Log, Model, ModelError, StateError, StateReader, StateWriter};
use integrator::{Failure, Stats, StepControl, Tolerance};
use nonlinear::Inputs;
use params::Params;

pub use encoder::quantize;

/// Model 1 (`model` = 1) and model 2 (`model` = 2, default).
pub const MODEL_REDUCED: i32 = enums::PlantModel::reduced.value();
pub const MODEL_NONLINEAR: i32 = enums::PlantModel::nonlinear.value();

#[derive(Clone)]
pub struct HydraulicServo {
    values: Values,
    params: Params,
    /// State of model 2: [x_p, v_p, P1, P2, x_v].
    y: [f64; nonlinear::N],
    /// State of model 1: [θ, θ̇].
    yr: [f64; reduced::N],
    ctl: StepControl,
    stats: Stats,
}

impl HydraulicServo {
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The state of model 2, [x_p, v_p, P1, P2, x_v].
    pub fn state(&self) -> &[f64; nonlinear::N] {
        &self.y
    }

    /// Integrator counters since initialization.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    fn inputs(&self) -> Inputs {
        Inputs {
            u: self.values.u,
            f_ext: self.values.F_ext,
        }
    }

    /// Parameters, calculated parameters and the initial state from the current values.
    fn initialize(&mut self) {
        let p = Params::from_values(&self.values);
        self.params = p;
        let inp = self.inputs();
        let theta0 = self.values.theta_start;
        self.y = nonlinear::initial_state(&p, theta0, &inp);
        self.yr = [theta0, 0.0];
        self.ctl = StepControl::default();
        self.stats = Stats::default();
        let v = &mut self.values;
        v.A1 = p.a1;
        v.A2 = p.a2;
        v.kv = p.kv;
        v.m_eq = p.m_eq;
        v.omega_h = p.omega_h(p.x_of_theta(theta0));
        v.p_start = self.y[nonlinear::P1];
        self.update_outputs();
    }

    fn update_outputs(&mut self) {
        let p = &self.params;
        let v = &mut self.values;
        if v.model == MODEL_REDUCED {
            let theta = self.yr[reduced::THETA];
            let omega = self.yr[reduced::OMEGA];
            v.theta = theta;
            v.omega = omega;
            v.x_p = p.x_of_theta(theta);
            v.v_p = p.r * omega;
            v.p1 = v.p_start;
            v.p2 = v.p_start;
            v.x_v = v.u;
            v.F_hyd = 0.0;
            v.F_stop = 0.0;
        } else {
            let y = &self.y;
            v.x_p = y[nonlinear::X];
            v.v_p = y[nonlinear::V];
            v.theta = p.theta_of_x(y[nonlinear::X]);
            v.omega = y[nonlinear::V] / p.r;
            v.p1 = y[nonlinear::P1];
            v.p2 = y[nonlinear::P2];
            v.x_v = valve::saturate(y[nonlinear::XV], p.u_sat);
            v.F_hyd = p.a1 * y[nonlinear::P1] - p.a2 * y[nonlinear::P2];
            v.F_stop = nonlinear::stop_force(p, y[nonlinear::X], y[nonlinear::V]);
        }
        v.theta_meas = quantize(v.theta, v.encoder_resolution);
        v.n_steps = i32::try_from(self.stats.accepted).unwrap_or(i32::MAX);
        v.n_rejected = i32::try_from(self.stats.rejected).unwrap_or(i32::MAX);
    }

    fn step_nonlinear(&mut self, t: f64, h: f64) -> Result<(), Failure> {
        let p = self.params;
        let inp = self.inputs();
        if p.tau_v <= 0.0 {
            self.y[nonlinear::XV] = valve::saturate(inp.u, p.u_sat);
        }
        let mut atol = nonlinear::SCALE;
        for a in &mut atol {
            *a *= p.rtol;
        }
        let tol = Tolerance {
            rtol: p.rtol,
            atol,
            h_max: p.h_max,
        };
        let mut y = self.y;
        let mut ctl = self.ctl;
        let mut stats = self.stats;
        integrator::integrate(
            |y, dy| nonlinear::rhs(&p, &inp, y, dy),
            |y| nonlinear::project(&p, y),
            &mut y,
            t,
            t + h,
            &tol,
            &mut ctl,
            &mut stats,
        )?;
        self.y = y;
        self.ctl = ctl;
        self.stats = stats;
        Ok(())
    }

    fn step_reduced(&mut self, t: f64, h: f64) -> Result<(), Failure> {
        let p = self.params;
        let inp = self.inputs();
        let mut atol = reduced::SCALE;
        for a in &mut atol {
            *a *= p.rtol;
        }
        let tol = Tolerance {
            rtol: p.rtol,
            atol,
            h_max: p.h_max.max(h),
        };
        let mut y = self.yr;
        let mut ctl = self.ctl;
        let mut stats = self.stats;
        integrator::integrate(
            |y, dy| reduced::rhs(&p, &inp, y, dy),
            |_| {},
            &mut y,
            t,
            t + h,
            &tol,
            &mut ctl,
            &mut stats,
        )?;
        self.yr = y;
        self.ctl = ctl;
        self.stats = stats;
        Ok(())
    }
}

impl Model for HydraulicServo {
    type Values = Values;
    const DESCRIPTION: &'static fmi_core::ModelDescription = &variables::DESCRIPTION;
    const GUID: &'static str = GUID;

    fn new() -> Self {
        let values = Values::default();
        let params = Params::from_values(&values);
        let mut m = HydraulicServo {
            values,
            params,
            y: [0.0; nonlinear::N],
            yr: [0.0; reduced::N],
            ctl: StepControl::default(),
            stats: Stats::default(),
        };
        m.initialize();
        m
    }

    fn values(&self) -> &Values {
        &self.values
    }

    fn values_mut(&mut self) -> &mut Values {
        &mut self.values
    }

    fn check_relations(&self) -> Result<(), ModelError> {
        params::check(&self.values)
    }

    fn update_initial_values(&mut self, _start_time: f64) {
        self.initialize();
    }

    fn declared_real(
        &self,
        t: f64,
        vr: u32,
        event_indicators: bool,
    ) -> Option<Result<f64, String>> {
        fmi_core::model_exchange::declared_real(self, t, vr, event_indicators)
    }

    fn exit_initialization(
        &mut self,
        _start_time: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        self.initialize();
        let tau_v = self.values.tau_v;
        if tau_v > 0.0 && tau_v < params::TAU_V_INSTANT {
            log.warning(&format!(
                "tau_v = {} s is below {} s: the spool runs as instantaneous (tau_v = 0), which the integrator resolves without the steps such a lag needs",
                fmi_core::Num(tau_v),
                fmi_core::Num(params::TAU_V_INSTANT)
            ));
        }
        if log.events_enabled() {
            log.event(&format!(
                "model {} initialized at theta = {} rad, p1 = p2 = {} Pa, omega_h = {} rad/s",
                self.values.model, self.values.theta, self.values.p_start, self.values.omega_h
            ));
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        if !(self.values.u.is_finite() && self.values.F_ext.is_finite()) {
            return Err(ModelError::discard(format!(
                "inputs u = {} and F_ext = {} must be finite",
                self.values.u, self.values.F_ext
            )));
        }
        let result = if self.values.model == MODEL_REDUCED {
            self.step_reduced(t, h)
        } else {
            self.step_nonlinear(t, h)
        };
        match result {
            Ok(()) => {
                self.update_outputs();
                Ok(())
            }
            Err(f) => Err(ModelError::discard(f.message(t, h))),
        }
    }

    fn write_state(&self, w: &mut StateWriter) {
        w.f64s(&self.y);
        w.f64s(&self.yr);
        integrator::write_state(&self.ctl, &self.stats, w);
    }

    fn read_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        r.finite_f64s(&mut self.y, "the nonlinear model's state")?;
        r.finite_f64s(&mut self.yr, "the reduced model's state")?;
        // (The pressures may be below p_vap: in Model Exchange the importer's solver crosses
        // the bound before the event projects.)
        (self.ctl, self.stats) = integrator::read_state(r)?;
        self.params = Params::from_values(&self.values);
        Ok(())
    }

    /// Before initialization the state is made again from the parameters at its end.
    fn check_state(&self, clock: &fmi_core::Clock) -> Result<(), ModelError> {
        if !clock.initialized {
            return Ok(());
        }
        nonlinear::check_state(&self.params, &self.y).map_err(ModelError::error)
    }
}

fmi2::export_fmi2!(HydraulicServo, model_exchange);

/// The FMI 3.0 description generated from the same table (instantiation token and XML); the
/// FMI 3.0 entry points of the same model sit beside the FMI 2.0 ones in one shared library.
pub mod fmi3_description {
    include!(concat!(env!("OUT_DIR"), "/fmi3.rs"));
}
fmi3::export_fmi3!(
    HydraulicServo,
    fmi3_description::INSTANTIATION_TOKEN,
    model_exchange
);

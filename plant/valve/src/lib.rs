//! The FMU `hydraulic_servo_valve`: the plant `hydraulic_servo` split at the valve/cylinder
//! seam, valve side. Command u and chamber pressures p1, p2 in; the flows Q1, Q2 into the
//! chambers out. The equations are the plant's own (`hydraulic_servo_model::valve` and
//! `params`, re-exported here in the module `plant`), so the two halves coupled by a master are
//! the plant's model with a coupling error, which is what they are for
//! (fmu-test/test_split_plant.py).
//!
//! A step [t, t + h) with u held: the spool x_v runs toward sat(u) with its lag tau_v (exact for
//! the held command; at once for tau_v = 0, the default), and Q1, Q2 are the valve's flows at
//! the step's end spool against the pressures set at t. After DoStep(t, h) they are the flows a
//! master holds over the cylinder's step [t, t + h).

pub use hydraulic_servo_split::valve as variables;

pub mod plant;

use hydraulic_servo_split::{split_plant_fmu, split_plant_model_items};
split_plant_fmu!(ServoValve);

use fmi_core::{Log, Model, ModelError, Num, StateError, StateReader, StateWriter};
use plant::params::Params;

#[derive(Clone)]
pub struct ServoValve {
    values: Values,
    params: Params,
    /// The spool's state (the plant's y[XV]), in volts.
    spool: f64,
}

impl ServoValve {
    pub fn params(&self) -> &Params {
        &self.params
    }

    fn set_flows(&mut self) {
        let p = &self.params;
        let xv = plant::valve::saturate(self.spool, p.u_sat);
        let (q1, q2) = plant::valve::flows(p, xv, self.values.p1, self.values.p2);
        let v = &mut self.values;
        v.Q1 = q1;
        v.Q2 = q2;
        v.x_v = xv;
    }

    fn initialize(&mut self) {
        self.params = Params::from_values(&plant::values_of(&self.values));
        self.values.kv = self.params.kv;
        let u = if self.values.u.is_finite() {
            self.values.u
        } else {
            0.0
        };
        self.spool = plant::valve::saturate(u, self.params.u_sat);
        if self.values.p1.is_finite() && self.values.p2.is_finite() {
            self.set_flows();
        }
    }
}

impl Model for ServoValve {
    split_plant_model_items!();

    fn new() -> Self {
        let values = Values::default();
        let mut m = ServoValve {
            params: Params::from_values(&plant::values_of(&values)),
            values,
            spool: 0.0,
        };
        m.initialize();
        m
    }

    fn do_step(&mut self, _t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        let v = &self.values;
        if !(v.u.is_finite() && v.p1.is_finite() && v.p2.is_finite()) {
            return Err(ModelError::discard(format!(
                "inputs u = {}, p1 = {} and p2 = {} must be finite",
                Num(v.u),
                Num(v.p1),
                Num(v.p2)
            )));
        }
        let p = &self.params;
        let target = plant::valve::saturate(v.u, p.u_sat);
        // The plant's spool lag, tau_v·ẋ_v = sat(u) − x_v, exact for the held command.
        self.spool = if p.tau_v > 0.0 {
            target + (self.spool - target) * libm::exp(-h / p.tau_v)
        } else {
            target
        };
        self.set_flows();
        Ok(())
    }

    fn write_state(&self, w: &mut StateWriter) {
        w.f64(self.spool);
    }

    fn read_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        self.spool = r.finite("the spool position")?;
        self.params = Params::from_values(&plant::values_of(&self.values));
        Ok(())
    }

    /// Before initialization the spool is set again from u at its end.
    fn check_state(&self, clock: &fmi_core::Clock) -> Result<(), ModelError> {
        if !clock.initialized {
            return Ok(());
        }
        plant::valve::check_spool(&self.params, self.spool).map_err(ModelError::error)
    }
}

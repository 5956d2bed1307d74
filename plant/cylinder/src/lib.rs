//! The FMU `hydraulic_servo_cylinder`: the plant `hydraulic_servo` split at the valve/cylinder
//! seam, cylinder side. Flows Q1, Q2 into the chambers and the load F_ext in; chamber
//! pressures, piston and link angle out. The equations are the plant's own
//! (`nonlinear::cylinder_rhs`, the same integrator and vapour bound, from
//! `hydraulic_servo_model`, re-exported here in the module `plant`): with the valve FMU it is the
//! plant's model, coupled by a master.
//!
//! A step [t, t + h) integrates eq. 25-28 with the flows held, with the plant's DOPRI5 pair and
//! step control (rtol, h_max); a failed integration is a Discard with the reason.

pub use hydraulic_servo_split::cylinder as variables;

pub mod plant;

use hydraulic_servo_split::{split_plant_fmu, split_plant_model_items};
split_plant_fmu!(Cylinder);

use fmi_core::{Log, Model, ModelError, Num, StateError, StateReader, StateWriter};
use plant::integrator::{self, Stats, StepControl, Tolerance};
use plant::nonlinear::{self, Inputs};
use plant::params::Params;

/// The cylinder's state: (x_p, v_p, P1, P2), the plant's first four.
pub const N: usize = 4;

#[derive(Clone)]
pub struct Cylinder {
    values: Values,
    params: Params,
    y: [f64; N],
    ctl: StepControl,
    stats: Stats,
}

impl Cylinder {
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// (x_p, v_p, P1, P2).
    pub fn state(&self) -> &[f64; N] {
        &self.y
    }

    fn initialize(&mut self) {
        let p = Params::from_values(&plant::values_of(&self.values));
        self.params = p;
        let inputs = Inputs {
            u: 0.0,
            f_ext: self.values.F_ext,
        };
        let y = nonlinear::initial_state(&p, self.values.theta_start, &inputs);
        self.y = [y[0], y[1], y[2], y[3]];
        self.ctl = StepControl::default();
        self.stats = Stats::default();
        let v = &mut self.values;
        v.A1 = p.a1;
        v.A2 = p.a2;
        v.m_eq = p.m_eq;
        v.omega_h = p.omega_h(p.x_of_theta(v.theta_start));
        v.p_start = self.y[nonlinear::P1];
        self.update_outputs();
    }

    fn update_outputs(&mut self) {
        let p = &self.params;
        let y = &self.y;
        let v = &mut self.values;
        v.x_p = y[nonlinear::X];
        v.v_p = y[nonlinear::V];
        v.theta = p.theta_of_x(y[nonlinear::X]);
        v.omega = y[nonlinear::V] / p.r;
        v.p1 = y[nonlinear::P1];
        v.p2 = y[nonlinear::P2];
        v.F_hyd = p.a1 * y[nonlinear::P1] - p.a2 * y[nonlinear::P2];
        v.F_stop = nonlinear::stop_force(p, y[nonlinear::X], y[nonlinear::V]);
        v.theta_meas = plant::encoder::quantize(v.theta, v.encoder_resolution);
        v.n_steps = i32::try_from(self.stats.accepted).unwrap_or(i32::MAX);
        v.n_rejected = i32::try_from(self.stats.rejected).unwrap_or(i32::MAX);
    }
}

impl Model for Cylinder {
    split_plant_model_items!();

    fn new() -> Self {
        let values = Values::default();
        let mut m = Cylinder {
            params: Params::from_values(&plant::values_of(&values)),
            values,
            y: [0.0; N],
            ctl: StepControl::default(),
            stats: Stats::default(),
        };
        m.initialize();
        m
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        let v = &self.values;
        let (q1, q2, f_ext) = (v.Q1, v.Q2, v.F_ext);
        if !(q1.is_finite() && q2.is_finite() && f_ext.is_finite()) {
            return Err(ModelError::discard(format!(
                "inputs Q1 = {}, Q2 = {} and F_ext = {} must be finite",
                Num(q1),
                Num(q2),
                Num(f_ext)
            )));
        }
        let p = self.params;
        let mut atol = [0.0; N];
        for (a, s) in atol.iter_mut().zip(nonlinear::SCALE) {
            *a = s * p.rtol;
        }
        let tol = Tolerance {
            rtol: p.rtol,
            atol,
            h_max: p.h_max,
        };
        let mut y = self.y;
        let mut ctl = self.ctl;
        let mut stats = self.stats;
        let result = integrator::integrate(
            |y, dy| *dy = nonlinear::cylinder_rhs(&p, f_ext, (y[0], y[1], y[2], y[3]), (q1, q2)),
            |y| nonlinear::project(&p, y),
            &mut y,
            t,
            t + h,
            &tol,
            &mut ctl,
            &mut stats,
        );
        match result {
            Ok(()) => {
                self.y = y;
                self.ctl = ctl;
                self.stats = stats;
                self.update_outputs();
                Ok(())
            }
            Err(f) => Err(ModelError::discard(f.message(t, h))),
        }
    }

    fn write_state(&self, w: &mut StateWriter) {
        w.f64s(&self.y);
        integrator::write_state(&self.ctl, &self.stats, w);
    }

    fn read_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        r.finite_f64s(&mut self.y, "the cylinder's state")?;
        (self.ctl, self.stats) = integrator::read_state(r)?;
        self.params = Params::from_values(&plant::values_of(&self.values));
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

//! The plant as a continuous-time model for Model Exchange: the importer's solver integrates
//! the plant's state through the very right-hand sides the Co-Simulation integrator uses
//! (`nonlinear::rhs` with the vapour-bound projection `nonlinear::project` at events, and
//! `reduced::rhs`).
//!
//! The states are [x_p, v_p, p1, p2, x_v] for both models (a modelDescription.xml fixes their
//! number). Model 1 (reduced, eq. 32) runs in the same slots through the linear map of eq. 25:
//! x_p = x_p0 + R·θ, v_p = R·θ̇; its pressures and spool are held (zero derivatives).

use crate::nonlinear::{self, P1, P2, V, X, XV};
use crate::{HydraulicServo, MODEL_REDUCED, reduced, valve};
use fmi_core::ModelError;
use fmi_core::model_exchange::{ContinuousModel, ModelExchangeDescription};

impl HydraulicServo {
    fn is_reduced(&self) -> bool {
        self.values.model == MODEL_REDUCED
    }

    /// The state as the right-hand side sees it: with τv = 0 the spool follows the input at
    /// once (as in `step_nonlinear`), so x_v is sat(u) and its derivative 0.
    fn effective_state(&self) -> [f64; nonlinear::N] {
        let mut y = self.y;
        if self.params.tau_v <= 0.0 && !self.is_reduced() {
            y[XV] = valve::saturate(self.values.u, self.params.u_sat);
        }
        y
    }

    /// Model 1's state [θ, θ̇] from the slots x_p, v_p (eq. 25).
    fn reduced_of(&self, y: &[f64]) -> [f64; reduced::N] {
        let p = &self.params;
        [p.theta_of_x(y[X]), y[V] * p.inv_r]
    }
}

impl ContinuousModel for HydraulicServo {
    const MODEL_EXCHANGE: &'static ModelExchangeDescription = &crate::state_table::MODEL_EXCHANGE;

    fn check_model_exchange(&self) -> Result<(), ModelError> {
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.effective_state());
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.y.copy_from_slice(x);
        if self.is_reduced() {
            self.yr = self.reduced_of(x);
        }
    }

    fn derivatives(&self, _t: f64, dx: &mut [f64]) {
        let mut dy = [0.0; nonlinear::N];
        if self.is_reduced() {
            let mut dyr = [0.0; reduced::N];
            reduced::rhs(&self.params, &self.inputs(), &self.yr, &mut dyr);
            dy[X] = self.params.r * self.yr[reduced::OMEGA];
            dy[V] = self.params.r * dyr[reduced::OMEGA];
        } else {
            nonlinear::rhs(
                &self.params,
                &self.inputs(),
                &self.effective_state(),
                &mut dy,
            );
        }
        dx.copy_from_slice(&dy);
    }

    fn event_indicators(&self, _t: f64, z: &mut [f64]) {
        if self.is_reduced() {
            // Eq. 32 has neither end stops nor a vapour bound: no events.
            z.fill(1.0);
            return;
        }
        let y = &self.y;
        let p = &self.params;
        z.copy_from_slice(&[y[X], p.stroke - y[X], y[P1] - p.p_vap, y[P2] - p.p_vap]);
    }

    fn update_outputs(&mut self, _t: f64) {
        let y = self.y;
        self.y = self.effective_state();
        HydraulicServo::update_outputs(self);
        self.y = y;
    }

    fn update_at_event(&mut self, _t: f64) -> bool {
        if self.is_reduced() {
            return false;
        }
        let before = self.y;
        nonlinear::project(&self.params, &mut self.y);
        self.y != before
    }
}

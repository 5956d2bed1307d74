//! The FMU `valve_amplifier`: a proportional-valve amplifier card. A bipolar command u \[V\]
//! becomes the currents of a two-coil valve's solenoids, i_a for u > 0 and i_b for u < 0, with
//! gain, dead-band jump, saturation, command ramp and dither (`card`).
//!
//! - `variables`: the variable table (interface, parameters, units);
//! - `card`: the card's equations, plain Rust;
//! - this file: the glue to the FMI layer (`fmi_core::Model`).

pub mod card;
pub mod variables;

mod generated {
    include!(concat!(env!("OUT_DIR"), "/values.rs"));
    include!(concat!(env!("OUT_DIR"), "/fmi2.rs"));
}
pub use generated::{GUID, MODEL_DESCRIPTION_XML, Values, vr};

use card::{Currents, Ramp, Settings};
use fmi_core::{Log, Model, ModelError, Num, StateError, StateReader, StateWriter, require};

#[derive(Clone)]
pub struct ValveAmplifier {
    values: Values,
    ramp: Ramp,
    /// The dither-above-half-the-step-rate warning was logged since initialization (a log
    /// matter only, so not part of the serialized FMU state).
    dither_warned: bool,
}

impl ValveAmplifier {
    pub fn settings(&self) -> Settings {
        let v = &self.values;
        Settings {
            gain: v.gain,
            u_threshold: v.u_threshold,
            i_jump: v.i_jump,
            i_max: v.i_max,
            slew_rate: v.slew_rate,
            dither_amplitude: v.dither_amplitude,
            dither_frequency: v.dither_frequency,
        }
    }

    /// The ramp's state.
    pub fn ramp(&self) -> &Ramp {
        &self.ramp
    }

    fn set_outputs(&mut self, c: Currents) {
        let v = &mut self.values;
        v.i_a = c.i_a;
        v.i_b = c.i_b;
        v.i_signed = c.i_signed;
        v.u_ramped = c.u_ramped;
    }

    /// At rest on the current command at `t`, outputs for it (the dither as sampled at t).
    fn initialize(&mut self, t: f64) {
        let u = if self.values.u.is_finite() {
            self.values.u
        } else {
            0.0
        };
        self.ramp = Ramp::settled(u, t);
        self.dither_warned = false;
        let c = card::currents(&self.settings(), u, t, 0.0);
        self.set_outputs(c);
    }
}

/// What the table's ranges cannot say: relations between parameters.
pub fn check(v: &Values) -> Result<(), ModelError> {
    require(
        "i_jump",
        v.i_jump,
        v.i_jump < v.i_max,
        &format!("< i_max = {}", Num(v.i_max)),
    )?;
    require(
        "dither_amplitude",
        v.dither_amplitude,
        v.dither_amplitude <= v.i_max,
        &format!("<= i_max = {}", Num(v.i_max)),
    )
}

impl Model for ValveAmplifier {
    type Values = Values;
    const DESCRIPTION: &'static fmi_core::ModelDescription = &variables::DESCRIPTION;
    const GUID: &'static str = GUID;

    fn new() -> Self {
        let mut m = ValveAmplifier {
            values: Values::default(),
            ramp: Ramp::settled(0.0, 0.0),
            dither_warned: false,
        };
        m.initialize(0.0);
        m
    }

    fn values(&self) -> &Values {
        &self.values
    }

    fn values_mut(&mut self) -> &mut Values {
        &mut self.values
    }

    fn check_relations(&self) -> Result<(), ModelError> {
        check(&self.values)
    }

    fn update_initial_values(&mut self, start_time: f64) {
        self.initialize(start_time);
    }

    fn exit_initialization(
        &mut self,
        start_time: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        if !self.values.u.is_finite() {
            return Err(ModelError::error(format!(
                "input u = {} must be finite",
                Num(self.values.u)
            )));
        }
        self.initialize(start_time);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        let u = self.values.u;
        if !u.is_finite() {
            return Err(ModelError::discard(format!(
                "input u = {} must be finite",
                Num(u)
            )));
        }
        let s = self.settings();
        // A step holds the dither's mean: at or above half the step rate little or none of it
        // reaches the valve (`card`), so say so once.
        if !self.dither_warned && s.dither_amplitude > 0.0 && 2.0 * s.dither_frequency * h >= 1.0 {
            self.dither_warned = true;
            log.warning(
                "dither_frequency is at or above half the communication rate, 1/(2h): a step carries the dither's mean over the step, little or none of it (none at whole periods); shorten the step or lower dither_frequency",
            );
        }
        self.ramp.advance(u, t, t + h, s.slew_rate);
        let c = card::currents(&s, self.ramp.value, t, h);
        self.set_outputs(c);
        Ok(())
    }

    fn write_state(&self, w: &mut StateWriter) {
        let r = &self.ramp;
        w.f64s(&[r.from, r.since, r.target, r.value]);
    }

    fn read_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        let mut ramp = [0.0; 4];
        r.finite_f64s(&mut ramp, "the command ramp")?;
        let [from, since, target, value] = ramp;
        self.ramp = Ramp {
            from,
            since,
            target,
            value,
        };
        Ok(())
    }

    /// Before initialization the ramp is settled again at its end.
    fn check_state(&self, clock: &fmi_core::Clock) -> Result<(), ModelError> {
        if !clock.initialized {
            return Ok(());
        }
        self.ramp
            .check(clock.start_time, clock.time)
            .map_err(ModelError::error)
    }
}

fmi2::export_fmi2!(ValveAmplifier);

/// The FMI 3.0 description generated from the same table (instantiation token and XML); the
/// FMI 3.0 entry points of the same model sit beside the FMI 2.0 ones in one shared library.
pub mod fmi3_description {
    include!(concat!(env!("OUT_DIR"), "/fmi3.rs"));
}
fmi3::export_fmi3!(ValveAmplifier, fmi3_description::INSTANTIATION_TOKEN);

//! The controller FMU `tsmcspo` (skeleton: the laws come with issue 3).

pub mod variables;

mod generated {
    include!(concat!(env!("OUT_DIR"), "/values.rs"));
}
pub use generated::{GUID, MODEL_DESCRIPTION_XML, Values, vr};

use fmi2::{Log, Model, ModelError, StateError, StateReader, StateWriter};

#[derive(Clone)]
pub struct Controller {
    values: Values,
}

impl Model for Controller {
    type Values = Values;
    const DESCRIPTION: &'static fmi2::ModelDescription = &variables::DESCRIPTION;
    const GUID: &'static str = GUID;

    fn new() -> Self {
        Controller {
            values: Values::default(),
        }
    }
    fn values(&self) -> &Values {
        &self.values
    }
    fn values_mut(&mut self) -> &mut Values {
        &mut self.values
    }
    fn check_parameters(&self) -> Result<(), ModelError> {
        fmi2::require("Ts", self.values.Ts, self.values.Ts > 0.0, "> 0")
    }
    fn exit_initialization(&mut self, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        Ok(())
    }
    fn write_state(&self, _w: &mut StateWriter) {}
    fn read_state(&mut self, _r: &mut StateReader) -> Result<(), StateError> {
        Ok(())
    }
}

fmi2::export_fmi2!(Controller);

//! A small variable table for the tests of both standards' generators (feature
//! `test-support`): one enumeration, a default experiment, the variables the test gives.

use crate::description::{
    DefaultExperiment, EnumerationItem, EnumerationType, Feedthrough, ModelDescription, Unit,
    Variable,
};
use crate::model_exchange::{ContinuousState, ModelExchangeDescription};

/// A table named `name` (identifier `identifier`) over `units` and `variables`, with the
/// enumeration type "Mode" (one item, 1).
pub const fn table(
    name: &'static str,
    identifier: &'static str,
    units: &'static [Unit],
    variables: &'static [Variable],
) -> ModelDescription {
    ModelDescription {
        model_name: name,
        model_identifier: identifier,
        description: "test",
        version: "1",
        author: "a",
        generation_tool: "test",
        state_magic: *b"TESTST\0\0",
        units,
        enumerations: &[EnumerationType {
            name: "Mode",
            items: &[EnumerationItem {
                name: "one",
                value: 1,
                description: "1",
            }],
        }],
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.002,
        },
        feedthrough: Feedthrough::AllInputs,
        variables,
    }
}

/// State tables over a fixture table with the variables `k` (a parameter) and `y` (value
/// reference 2 taken), that both standards' generators must refuse, with a word of the reason.
pub const BAD_STATE_TABLES: [(ModelExchangeDescription, &str); 2] = [
    (
        ModelExchangeDescription {
            states: &[ContinuousState {
                state: "k",
                derivative_value_reference: 10,
                nominal: 1.0,
            }],
            event_indicators: &[],
        },
        "must be a continuous",
    ),
    (
        ModelExchangeDescription {
            states: &[ContinuousState {
                state: "y",
                derivative_value_reference: 2,
                nominal: 1.0,
            }],
            event_indicators: &[],
        },
        "used twice",
    ),
];

/// The table of the probe model (`probe_model!`): an input `what` that tells the model to
/// misbehave, and a tunable `gain` whose check only the model can make (it must stay below 10).
pub const PROBE: ModelDescription = ModelDescription {
    model_name: "probe",
    model_identifier: "probe",
    description: "a model that misbehaves on request",
    version: "1",
    author: "tests",
    generation_tool: "tests",
    state_magic: *b"PROBEST\0",
    units: &[],
    enumerations: &[],
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 0.1,
    },
    feedthrough: Feedthrough::AllInputs,
    variables: &[
        Variable::real("what", 0, 0.0, "0 fine, 1 panic, 2 discard").input(),
        Variable::real("gain", 1, 1.0, "must stay below 10").tunable(),
    ],
};

/// The values of the probe model.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeValues {
    pub what: f64,
    pub gain: f64,
}

impl crate::VariableValues for ProbeValues {
    fn index_of(vr: u32) -> Option<usize> {
        (vr < 2).then_some(vr as usize)
    }
    fn real(&self, vr: u32) -> Option<f64> {
        match vr {
            0 => Some(self.what),
            1 => Some(self.gain),
            _ => None,
        }
    }
    fn real_mut(&mut self, vr: u32) -> Option<&mut f64> {
        match vr {
            0 => Some(&mut self.what),
            1 => Some(&mut self.gain),
            _ => None,
        }
    }
    fn integer(&self, _: u32) -> Option<i32> {
        None
    }
    fn integer_mut(&mut self, _: u32) -> Option<&mut i32> {
        None
    }
    fn boolean(&self, _: u32) -> Option<bool> {
        None
    }
    fn boolean_mut(&mut self, _: u32) -> Option<&mut bool> {
        None
    }
}

/// Defines `$name`, a model over [`PROBE`] that misbehaves on request (`what` = 1: a panic in
/// the step, 2: a discarded step) and whose `gain` must stay below 10, in the calling crate, so
/// that the tests of each standard can add what their layer asks of a model.
#[macro_export]
macro_rules! probe_model {
    ($name:ident) => {
        #[derive(Clone)]
        pub struct $name {
            pub values: $crate::fixture::ProbeValues,
        }

        impl $crate::Model for $name {
            type Values = $crate::fixture::ProbeValues;
            const DESCRIPTION: &'static $crate::ModelDescription = &$crate::fixture::PROBE;
            const GUID: &'static str = "{probe}";
            fn new() -> Self {
                $name {
                    values: $crate::fixture::ProbeValues {
                        what: 0.0,
                        gain: 1.0,
                    },
                }
            }
            fn values(&self) -> &Self::Values {
                &self.values
            }
            fn values_mut(&mut self) -> &mut Self::Values {
                &mut self.values
            }
            fn check_parameters(&self) -> Result<(), $crate::ModelError> {
                $crate::require("gain", self.values.gain, self.values.gain < 10.0, "< 10")
            }
            fn exit_initialization(
                &mut self,
                _: f64,
                _: &mut dyn $crate::Log,
            ) -> Result<(), $crate::ModelError> {
                Ok(())
            }
            fn do_step(
                &mut self,
                _: f64,
                _: f64,
                _: &mut dyn $crate::Log,
            ) -> Result<(), $crate::ModelError> {
                match self.values.what as i32 {
                    1 => panic!("the probe was told to panic"),
                    2 => Err($crate::ModelError::discard("the probe refuses this step")),
                    _ => Ok(()),
                }
            }
            fn write_state(&self, _: &mut $crate::StateWriter) {}
            fn read_state(
                &mut self,
                _: &mut $crate::StateReader,
            ) -> Result<(), $crate::StateError> {
                Ok(())
            }
        }
    };
}

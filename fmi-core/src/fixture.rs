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

/// The variables of the generators' tests, one of each kind: an input and an output in rad, a
/// tunable gain, a calculated parameter, an enumeration, an Integer and a Boolean parameter.
pub const EVERY_KIND: &[Variable] = &[
    Variable::real("x", 0, 1.0, "an input")
        .input()
        .unit("rad")
        .display_unit("deg"),
    Variable::real("y", 1, 0.0, "an output")
        .output()
        .unit("rad"),
    Variable::real("k", 2, 2.0, "a gain").tunable().min(0.0),
    Variable::real("k2", 3, 0.0, "derived").calculated_parameter(),
    Variable::enumeration("mode", 4, "Mode", 1, "a mode").parameter(),
    Variable::integer("n", 5, 3, "a count").parameter().min(1.0),
    Variable::boolean("on", 6, true, "a switch").parameter(),
];

/// The first five of [`EVERY_KIND`] (Reals and the enumeration).
pub const VARIABLES: &[Variable] = EVERY_KIND.split_at(5).0;

/// The generators' test table "t" over the unit rad and `variables`.
pub const fn table_of(variables: &'static [Variable]) -> ModelDescription {
    table("t", "t", &[crate::units::RAD], variables)
}

/// The variables of the documentation page's tests: a description that needs escaping, and value
/// references that are not indices.
pub const PAGE_VARIABLES: &[Variable] = &[
    Variable::real("x", 7, 1.5, "an \"input\" <x> & more")
        .input()
        .unit("rad")
        .display_unit("deg"),
    Variable::real("k2", 8, 0.0, "derived").calculated_parameter(),
    Variable::enumeration("mode", 9, "Mode", 1, "a mode").parameter(),
];

/// The documentation page's test table, with a name that needs escaping.
pub const PAGE_TABLE: ModelDescription = table("m<1>", "m", &[], PAGE_VARIABLES);

/// A selector's enumeration: two items whose values are not 1, 2.
pub const GEAR: EnumerationType = EnumerationType {
    name: "Gear",
    items: &[
        EnumerationItem {
            name: "low",
            value: 1,
            description: "slow",
        },
        EnumerationItem {
            name: "high",
            value: 3,
            description: "fast",
        },
    ],
};

/// One selector parameter over [`GEAR`].
pub const GEARS: &[Variable] = &[Variable::selector("gear", 0, &GEAR, 3, "gear").parameter()];

/// A Model Exchange description over [`VARIABLES`]: the output `y` a continuous state whose
/// derivative has value reference 10, and one event indicator (11).
pub const MODEL_EXCHANGE: ModelExchangeDescription = ModelExchangeDescription {
    states: &[ContinuousState {
        state: "y",
        derivative_value_reference: 10,
        nominal: 1.0,
    }],
    event_indicators: &[crate::model_exchange::EventIndicator {
        name: "z_y",
        value_reference: 11,
        description: "y crosses 0",
    }],
};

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

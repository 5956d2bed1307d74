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

//! The plant's Model Exchange table: its continuous states (model 2, eq. 27-28 with the spool
//! lag), their nominal magnitudes, and its event indicators. Read by the build script for the
//! FMI 2.0 and FMI 3.0 modelDescription.xml and by `continuous` at run time.

use fmi_core::model_exchange::{ContinuousState, EventIndicator, ModelExchangeDescription};

/// The state vector [x_p, v_p, P1, P2, x_v] of `nonlinear`, in that order.
pub const MODEL_EXCHANGE: ModelExchangeDescription = ModelExchangeDescription {
    states: &[
        ContinuousState {
            state: "x_p",
            derivative_value_reference: 300,
            nominal: 0.1,
        },
        ContinuousState {
            state: "v_p",
            derivative_value_reference: 301,
            nominal: 0.1,
        },
        ContinuousState {
            state: "p1",
            derivative_value_reference: 302,
            nominal: 1e7,
        },
        ContinuousState {
            state: "p2",
            derivative_value_reference: 303,
            nominal: 1e7,
        },
        ContinuousState {
            state: "x_v",
            derivative_value_reference: 304,
            nominal: 1.0,
        },
    ],
    event_indicators: &[
        EventIndicator {
            name: "z_stop_low",
            value_reference: 310,
            description: "x_p: the piston meets the lower end stop where it crosses 0",
        },
        EventIndicator {
            name: "z_stop_high",
            value_reference: 311,
            description: "stroke - x_p: the piston meets the upper end stop where it crosses 0",
        },
        EventIndicator {
            name: "z_cavitation_1",
            value_reference: 312,
            description: "p1 - p_vap: chamber 1 reaches the vapour bound where it crosses 0",
        },
        EventIndicator {
            name: "z_cavitation_2",
            value_reference: 313,
            description: "p2 - p_vap: chamber 2 reaches the vapour bound where it crosses 0",
        },
    ],
};

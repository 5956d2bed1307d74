//! The split valve FMU's variable table. Its parameters and its command are the plant's rows
//! (`hydraulic_servo_model::variables`: the same names, value references, defaults, ranges and
//! units); the chamber pressures in and the flows out are the seam to the cylinder FMU.

use fmi_core::description::*;
use fmi_core::units;
use hydraulic_servo_model::variables as plant_variables;
use plant_variables::row;

pub const DESCRIPTION: ModelDescription = ModelDescription {
    model_name: "hydraulic_servo_valve",
    model_identifier: "hydraulic_servo_valve",
    description: "The critically lapped 4/3 servo valve of hydraulic_servo alone (flow terms of eq. 28): command u and chamber pressures p1, p2 in, flows Q1, Q2 into the chambers out",
    version: "0.1.0",
    author: "tsmcspo-fmu developers",
    generation_tool: "tsmcspo-fmu",
    state_magic: *b"TSVALVE\0",
    units: &[units::V, units::S, units::PA, plant_variables::M3_PER_S],
    enumerations: &[],
    default_experiment: plant_variables::DESCRIPTION.default_experiment,
    // A step samples u, p1 and p2 at its start and leaves the flows it computed until the next
    // step (initialization computes them from the initial inputs): no output depends on an
    // input directly, so a Gauss-Seidel master steps the valve first, on the new command, and
    // the cylinder on its flows, as the two are meant to be coupled.
    feedthrough: Feedthrough::Held,
    variables: &[
        row("u"),
        Variable::real(
            "p1",
            1,
            0.0,
            "cap-side chamber pressure P1 (from the cylinder)",
        )
        .input()
        .unit("Pa")
        .display_unit("MPa"),
        Variable::real(
            "p2",
            2,
            0.0,
            "rod-side chamber pressure P2 (from the cylinder)",
        )
        .input()
        .unit("Pa")
        .display_unit("MPa"),
        Variable::real("Q1", 10, 0.0, "flow into chamber 1 (eq. 28), for the step")
            .output()
            .unit("m3/s")
            .display_unit("l/min"),
        Variable::real("Q2", 11, 0.0, "flow into chamber 2 (eq. 28), for the step")
            .output()
            .unit("m3/s")
            .display_unit("l/min"),
        Variable::real("x_v", 17, 0.0, "spool position in volts at the step's end")
            .output()
            .unit("V"),
        row("Ps"),
        row("Pt"),
        row("Q_nom"),
        row("dp_nom"),
        row("u_nom"),
        row("u_sat"),
        row("tau_v"),
        row("dp_reg"),
        row("kv"),
    ],
};

//! The split cylinder FMU's variable table. Its parameters, its load input and its outputs are
//! the plant's rows (`hydraulic_servo_model::variables`: the same names, value references,
//! defaults, ranges and units); the flows in are the seam to the valve FMU.

use fmi_core::description::*;
use fmi_core::units;
use hydraulic_servo_model::variables as plant_variables;
use plant_variables::row;

pub const DESCRIPTION: ModelDescription = ModelDescription {
    model_name: "hydraulic_servo_cylinder",
    model_identifier: "hydraulic_servo_cylinder",
    description: "The single-rod cylinder and link of hydraulic_servo alone (eq. 25-28 without the valve): flows Q1, Q2 into the chambers and the load F_ext in, chamber pressures, piston and link angle out",
    version: "0.1.0",
    author: "tsmcspo-fmu developers",
    generation_tool: "tsmcspo-fmu",
    state_magic: *b"TSCYLND\0",
    units: &[
        units::RAD,
        units::RAD_PER_S,
        units::S,
        units::PER_S,
        units::N,
        units::M,
        units::M_PER_S,
        units::M2,
        units::M3,
        units::KG,
        units::KG_M2,
        units::PA,
        units::M3_PER_S_PA,
        units::N_S_PER_M,
        plant_variables::M_PER_S2,
        plant_variables::N_PER_M,
        plant_variables::M3_PER_S,
    ],
    enumerations: &[],
    default_experiment: plant_variables::DESCRIPTION.default_experiment,
    // Every output is a state of the integrator, as in the plant.
    feedthrough: Feedthrough::None,
    variables: &[
        row("F_ext"),
        Variable::real(
            "Q1",
            2,
            0.0,
            "flow into chamber 1 (from the valve), up to ±600 l/min",
        )
        .input()
        .range(-1e-2, 1e-2)
        .unit("m3/s")
        .display_unit("l/min"),
        Variable::real(
            "Q2",
            3,
            0.0,
            "flow into chamber 2 (from the valve), up to ±600 l/min",
        )
        .input()
        .range(-1e-2, 1e-2)
        .unit("m3/s")
        .display_unit("l/min"),
        row("theta"),
        row("omega"),
        row("theta_meas"),
        row("x_p"),
        row("v_p"),
        row("p1"),
        row("p2"),
        row("F_hyd"),
        row("F_stop"),
        row("n_steps"),
        row("n_rejected"),
        row("theta_start"),
        row("encoder_resolution"),
        row("d_bore"),
        row("d_rod"),
        row("stroke"),
        row("V01"),
        row("V02"),
        row("R"),
        row("x_p0"),
        row("beta_e"),
        row("Ct"),
        row("b"),
        row("m_piston"),
        row("J_link"),
        row("m_load"),
        row("r_load"),
        row("g"),
        row("k_stop"),
        row("d_stop"),
        row("delta_stop"),
        row("p_vap"),
        row("p_cav"),
        row("rtol"),
        row("h_max"),
        row("A1"),
        row("A2"),
        row("m_eq"),
        row("omega_h"),
        row("p_start"),
    ],
};

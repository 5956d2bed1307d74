//! The controller FMU's variable table: the one source of truth for modelDescription.xml, the
//! GUID and the value struct. Names as in ../shared/INTERFACE.md.

use fmi2::description::*;
use fmi2::units;

pub const CONTROLLER: EnumerationType = EnumerationType {
    name: "Controller",
    items: &[
        EnumerationItem {
            name: "SMC",
            value: 1,
            description: "sliding mode control, full state feedback (Section 4 (a))",
        },
        EnumerationItem {
            name: "SMCSPO",
            value: 2,
            description: "SMC with the sliding perturbation observer",
        },
        EnumerationItem {
            name: "TSMC",
            value: 3,
            description: "terminal sliding mode control, full state feedback (Section 4 (c))",
        },
        EnumerationItem {
            name: "TSMCSPO",
            value: 4,
            description: "terminal SMC with the sliding perturbation observer (eq. 34)",
        },
    ],
};

pub const REFERENCE: EnumerationType = EnumerationType {
    name: "Reference",
    items: &[
        EnumerationItem {
            name: "inputs",
            value: 0,
            description: "use the inputs theta_ref, omega_ref, alpha_ref",
        },
        EnumerationItem {
            name: "figure6",
            value: 1,
            description: "the built-in trajectory of the paper's Figure 6",
        },
    ],
};

pub const DESCRIPTION: ModelDescription = ModelDescription {
    model_name: "tsmcspo",
    model_identifier: "tsmcspo",
    description: "TSMCSPO trajectory-tracking controller for a hydraulic servo (Wang et al. 2019), with SMC, SMCSPO and TSMC",
    version: "0.1.0",
    author: "tsmcspo-fmu developers",
    units: &[
        units::RAD,
        units::RAD_PER_S,
        units::RAD_PER_S2,
        units::V,
        units::S,
        units::PER_S,
        units::V_S2_PER_RAD,
        units::V_S_PER_RAD,
    ],
    enumerations: &[CONTROLLER, REFERENCE],
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 40.0,
        step_size: 0.002,
    },
    variables: &[
        Variable::real("theta", 0, 0.0, "measured link angle θ1 (encoder)")
            .input()
            .unit("rad")
            .display_unit("deg"),
        Variable::real(
            "omega",
            1,
            0.0,
            "measured link velocity (SMC and TSMC only)",
        )
        .input()
        .unit("rad/s"),
        Variable::real("theta_ref", 2, 0.0, "desired angle θ1d")
            .input()
            .unit("rad")
            .display_unit("deg"),
        Variable::real("omega_ref", 3, 0.0, "desired velocity")
            .input()
            .unit("rad/s"),
        Variable::real("alpha_ref", 4, 0.0, "desired acceleration")
            .input()
            .unit("rad/s2"),
        Variable::real("u", 10, 0.0, "servo-valve command, limited to ±u_max")
            .output()
            .discrete()
            .unit("V"),
        Variable::real(
            "theta_d",
            11,
            0.0,
            "reference angle used at the last sample",
        )
        .output()
        .discrete()
        .unit("rad")
        .display_unit("deg"),
        Variable::real(
            "omega_d",
            12,
            0.0,
            "reference velocity used at the last sample",
        )
        .output()
        .discrete()
        .unit("rad/s"),
        Variable::real(
            "alpha_d",
            13,
            0.0,
            "reference acceleration used at the last sample",
        )
        .output()
        .discrete()
        .unit("rad/s2"),
        Variable::real("theta_hat", 14, 0.0, "SPO estimate x̂1")
            .output()
            .discrete()
            .unit("rad")
            .display_unit("deg"),
        Variable::real("omega_hat", 15, 0.0, "SPO estimate x̂2")
            .output()
            .discrete()
            .unit("rad/s"),
        Variable::real("psi_hat", 16, 0.0, "SPO perturbation estimate Ψ̂ (eq. A2)")
            .output()
            .discrete()
            .unit("rad/s2"),
        Variable::real("s_hat", 17, 0.0, "sliding variable")
            .output()
            .discrete()
            .unit("rad/s"),
        Variable::enumeration("controller", 100, "Controller", 4, "control law").parameter(),
        Variable::enumeration("reference", 101, "Reference", 0, "reference source").parameter(),
        Variable::real("Ts", 102, 0.002, "controller sample period (Remark 3)")
            .parameter()
            .unit("s"),
        Variable::real("J1", 103, 3.47, "identified inertia of eq. 32")
            .tunable()
            .unit("V.s2/rad"),
        Variable::real("D1", 104, 45.35, "identified damping of eq. 32")
            .tunable()
            .unit("V.s/rad"),
        Variable::real(
            "lambda_d",
            105,
            10.0,
            "SPO design pole λd (eq. 15, Table 1)",
        )
        .parameter()
        .unit("1/s"),
        Variable::real("u_max", 106, 1000.0, "command limit")
            .tunable()
            .unit("V"),
    ],
};

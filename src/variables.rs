//! The controller FMU's variable table: the one source of truth for modelDescription.xml, the
//! GUID and the value struct. Names as in docs/INTERFACE.md; equations and sections are those of
//! Wang, Lee, Kallu, Abbasi, Ahn, "Trajectory Tracking Control of a Hydraulic System Using TSMCSPO
//! based on Sliding Perturbation Observer", Applied Sciences 9(7), 1455 (2019),
//! doi:10.3390/app9071455 (errata: docs/errata.md).

use fmi_core::description::*;
use fmi_core::units;

/// V·s²/rad, the unit of J1 in eq. 32.
const V_S2_PER_RAD: Unit = Unit::new("V.s2/rad", BaseUnit::si(1, 2, -1, -1, -1));

/// V·s/rad, the unit of D1 in eq. 32.
const V_S_PER_RAD: Unit = Unit::new("V.s/rad", BaseUnit::si(1, 2, -2, -1, -1));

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

pub const SWITCHING: EnumerationType = EnumerationType {
    name: "Switching",
    items: &[
        EnumerationItem {
            name: "sign",
            value: 1,
            description: "sign(ŝ), as in the paper's simulation (eq. 21, 34)",
        },
        EnumerationItem {
            name: "sat",
            value: 2,
            description: "sat(ŝ/eps_c), as in the paper's experiment (Section 5)",
        },
    ],
};

pub const ASYMMETRY: EnumerationType = EnumerationType {
    name: "Asymmetry",
    items: &[
        EnumerationItem {
            name: "off",
            value: 0,
            description: "one damping D1 for both directions, u = J1·α3·ū + D1·x̂2 (eq. 34, the paper)",
        },
        EnumerationItem {
            name: "direction",
            value: 1,
            description: "beyond the paper: D1 while extending (x̂2 ≥ 0), D1_retract while retracting (x̂2 < 0), in the law and in the SPO's ū (single-rod cylinder)",
        },
    ],
};

pub const DESCRIPTION: ModelDescription = ModelDescription {
    model_name: "tsmcspo",
    model_identifier: "tsmcspo",
    description: "TSMCSPO trajectory-tracking controller for a hydraulic servo (Wang et al. 2019), with SMC, SMCSPO and TSMC",
    version: "0.1.0",
    author: "tsmcspo-fmu developers",
    generation_tool: "tsmcspo-fmu",
    state_magic: *b"TSFMUST\0",
    units: &[
        units::RAD,
        units::RAD_PER_S,
        units::RAD_PER_S2,
        units::V,
        units::S,
        units::PER_S,
        V_S2_PER_RAD,
        V_S_PER_RAD,
    ],
    enumerations: &[CONTROLLER, REFERENCE, SWITCHING, ASYMMETRY],
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 40.0,
        step_size: 0.002,
    },
    // u follows θ and the reference at the same sample instant.
    feedthrough: Feedthrough::AllInputs,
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
        Variable::real(
            "s_hat",
            17,
            0.0,
            "sliding variable of the active law (ŝ for SMCSPO/TSMCSPO, s for SMC/TSMC)",
        )
        .output()
        .discrete()
        .unit("rad/s"),
        Variable::real(
            "e",
            18,
            0.0,
            "measured tracking error θ − θd at the last sample",
        )
        .output()
        .discrete()
        .unit("rad")
        .display_unit("deg"),
        Variable::real(
            "u_bar",
            19,
            0.0,
            "normalized SPO input ū = (u − D1·x̂2)/(J1·α3) applied over the sample period (eq. 34)",
        )
        .output()
        .discrete(),
        // The selectors are Integers (min/max, items named in the description): masters
        // without Enumeration types (OSP libcosim, Ecos) set them like any Integer.
        Variable::selector("controller", 100, &CONTROLLER, 4, "control law").parameter(),
        Variable::selector("reference", 101, &REFERENCE, 0, "reference source").parameter(),
        Variable::real("Ts", 102, 0.002, "controller sample period (Remark 3)")
            .parameter().range(1e-6, 1.0)
            .unit("s"),
        Variable::real("J1", 103, 3.47, "identified inertia of eq. 32")
            .tunable().range(1e-3, 1e3)
            .unit("V.s2/rad"),
        Variable::real("D1", 104, 45.35, "identified damping of eq. 32")
            .tunable().range(0.0, 1e4)
            .unit("V.s/rad"),
        Variable::real(
            "lambda_d",
            105,
            10.0,
            "SPO design pole λd (eq. 15, Table 1)",
        )
        .parameter().range(1e-2, 1e6)
        .unit("1/s"),
        Variable::real(
            "u_max",
            106,
            1000.0,
            "command limit; the default never binds: the paper's simulation needs at most 29 V (TSMCSPO)",
        )
        .tunable().range(1e-3, 1e4)
        .unit("V"),
        // --- gains of the laws (Table 1, Section 4), tunable online ---
        Variable::real(
            "beta",
            107,
            10.0,
            "β of the terminal surface s = ė + β|e|^r sign(e) (eq. 19, Table 1) [rad^(1-r)/s]",
        )
        .tunable().range(1e-3, 1e3),
        Variable::real(
            "eta",
            108,
            10.0,
            "η1 of the terminal reaching term η|ŝ|^r sign(ŝ) of TSMCSPO (eq. 21, 34, Table 1)",
        )
        .tunable().range(0.0, 1e3),
        Variable::real(
            "r",
            109,
            0.7,
            "fractional power r of TSMC and TSMCSPO, 0 < r < 1 (Table 1)",
        )
        .tunable().range(0.01, 1.0),
        Variable::real(
            "delta",
            110,
            0.01,
            "Δ of the singularity rule (eq. 22): |e| < Δ counts as e = 0 (Table 1)",
        )
        .tunable().range(1e-9, 1.0)
        .unit("rad"),
        Variable::real(
            "eps_c",
            111,
            1.0,
            "εc, boundary layer of sat(s/εc) in SMC, SMCSPO and TSMCSPO with switching = sat (Table 1; 0.2 in the experiment)",
        )
        .tunable().range(1e-6, 1e3)
        .unit("rad/s"),
        Variable::real(
            "eps_0",
            112,
            1.0,
            "ε0, boundary layer of the SPO's sat(x̃1/ε0) (eq. 6)",
        )
        .parameter().range(1e-6, 1e3)
        .unit("rad"),
        Variable::real(
            "gamma",
            113,
            1.0,
            "Γ, assumed bound of the perturbation |Ψ| (Assumption 1); TSMCSPO switching gain Γ·R_max·k1/ε0",
        )
        .tunable().range(0.0, 1e3)
        .unit("rad/s2"),
        Variable::real(
            "K1",
            114,
            10.0,
            "K1, reaching gain of SMC and SMCSPO (Section 4)",
        )
        .tunable().range(0.0, 1e4)
        .unit("rad/s2"),
        Variable::real(
            "c",
            115,
            10.0,
            "c, slope of the linear surface s = ė + c·e of SMC and SMCSPO (Section 4)",
        )
        .tunable().range(1e-3, 1e3)
        .unit("1/s"),
        Variable::real(
            "eta2",
            116,
            0.6,
            "η2, switching gain of TSMC (Section 4 (c))",
        )
        .tunable().range(0.0, 1e3)
        .unit("rad/s2"),
        Variable::real(
            "eta3",
            117,
            10.0,
            "η3, terminal reaching gain of TSMC (Section 4 (c))",
        )
        .tunable().range(0.0, 1e3),
        Variable::selector(
            "switching",
            118,
            &SWITCHING,
            1,
            "switching function of TSMCSPO",
        )
        .tunable(),
        Variable::real(
            "theta_d0",
            119,
            0.0,
            "offset added to the built-in Figure 6 reference (reference = 1), e.g. the plant's start angle",
        )
        .parameter().range(-1e3, 1e3)
        .unit("rad")
        .display_unit("deg"),
        // --- beyond the paper: direction-dependent damping (docs/controller.md, eq. 34a-34c) ---
        Variable::selector(
            "asymmetry",
            120,
            &ASYMMETRY,
            0,
            "velocity term of the laws",
        )
        .tunable(),
        Variable::real(
            "D1_retract",
            121,
            45.35,
            "damping of eq. 32 while retracting (velocity < 0), used when asymmetry = 1; D1 is then the extending one",
        )
        .tunable().range(0.0, 1e4)
        .unit("V.s/rad"),
        // --- SPO design values derived from lambda_d and eps_0 (eq. 15, 18) ---
        Variable::real(
            "k1",
            130,
            0.0,
            "SPO gain k1 = 3·λd·ε0 (eq. 15: k1/ε0 = 3λd)",
        )
        .calculated_parameter()
        .unit("rad/s"),
        Variable::real(
            "k2",
            131,
            0.0,
            "SPO gain k2 = 3·λd²·ε0 (eq. 15: k2/ε0 = 3λd²)",
        )
        .calculated_parameter()
        .unit("rad/s2"),
        Variable::real("alpha3", 132, 0.0, "SPO gain α3 = √(λd/3) (eq. 15) [s^-1/2]")
            .calculated_parameter(),
        Variable::real(
            "R_max",
            133,
            0.0,
            "R_max = max over ω of |x̃2/Ψ| (eq. 18), 0.11877 s for λd = 10",
        )
        .calculated_parameter()
        .unit("s"),
        // --- beyond the paper: dead-band compensation (docs/controller.md), off by default ---
        Variable::real(
            "u_db",
            134,
            0.0,
            "dead-band compensation: u is offset by ±u_db outside ±u_db_band (the inverse of an overlapped valve spool's dead band); 0 turns it off",
        )
        .tunable().range(0.0, 1e3)
        .unit("V"),
        Variable::real(
            "u_db_band",
            135,
            0.05,
            "half-width of the band around u = 0 in which the dead-band compensation ramps linearly from 0 to ±(u_db_band + u_db)",
        )
        .tunable().range(1e-6, 1e3)
        .unit("V"),
    ],
};

/// The controller's FMI 3.0 Scheduled Execution FMU `tsmcspo_clocked`: the same table, with
/// the sample period as an input clock. Its interval is the parameter Ts and its first tick is
/// the start time; every input and output is clocked by it.
pub const SCHEDULED_EXECUTION: ScheduledExecutionDescription = ScheduledExecutionDescription {
    model_identifier: "tsmcspo_clocked",
    clock: ClockDescription {
        name: "sample",
        value_reference: 1000,
        description: "the sample instants t0 + k·Ts: each activation samples the inputs and updates the outputs (interval: the parameter Ts)",
        priority: 0,
        interval_parameter: "Ts",
    },
};

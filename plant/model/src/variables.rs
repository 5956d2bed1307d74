//! The plant FMU's variable table: the one source of truth for modelDescription.xml, the GUID and
//! the value struct. The interface names (u, F_ext, theta, omega, theta_meas, x_p, v_p, p1, p2,
//! model, theta_start, encoder_resolution) are fixed by docs/INTERFACE.md; the physical
//! parameters are named here and documented in plant/README.md.
//!
//! Value references: inputs 0.., outputs 10.., parameters 100.. (geometry 100, hydraulics 110,
//! valve 120, mechanics 130, end stops 140, cavitation 150, reduced model 160, integrator 170),
//! calculated parameters 200...

use fmi_core::description::*;
use fmi_core::units;

/// V·s²/rad, the unit of J1 in eq. 32.
const V_S2_PER_RAD: Unit = Unit::new("V.s2/rad", BaseUnit::si(1, 2, -1, -1, -1));

/// V·s/rad, the unit of D1 in eq. 32.
const V_S_PER_RAD: Unit = Unit::new("V.s/rad", BaseUnit::si(1, 2, -2, -1, -1));

/// V/rad, the unit of h in eq. 35 read as a load in volts.
const V_PER_RAD: Unit = Unit::new("V/rad", BaseUnit::si(1, 2, -3, -1, -1));

/// N/V: stall force per volt, for F_ext in the reduced model.
const N_PER_V: Unit = Unit::new("N/V", BaseUnit::si(0, -1, 1, 1, 0));

/// m/s², for the gravitational acceleration.
pub const M_PER_S2: Unit = Unit {
    name: "m/s2",
    base_unit: BaseUnit {
        m: 1,
        s: -2,
        ..BaseUnit::ONE
    },
    display_units: &[],
};
/// N/m, for the end-stop stiffness.
pub const N_PER_M: Unit = Unit {
    name: "N/m",
    base_unit: BaseUnit {
        kg: 1,
        s: -2,
        ..BaseUnit::ONE
    },
    display_units: &[],
};
/// m³/s, for the valve's nominal flow.
pub const M3_PER_S: Unit = Unit {
    name: "m3/s",
    base_unit: BaseUnit {
        m: 3,
        s: -1,
        ..BaseUnit::ONE
    },
    display_units: &[DisplayUnit {
        name: "l/min",
        factor: 60000.0,
        offset: 0.0,
    }],
};
pub const MODEL: EnumerationType = EnumerationType {
    name: "PlantModel",
    items: &[
        EnumerationItem {
            name: "reduced",
            value: 1,
            description: "reduced model J1·θ̈ = u − D1·θ̇ − h·θ − F_ext/F_gain (eq. 32 with Ψ of eq. 35)",
        },
        EnumerationItem {
            name: "nonlinear",
            value: 2,
            description: "nonlinear single-rod cylinder, 4/3 servo valve, link (eq. 25-28)",
        },
    ],
};

const DEG_0_018: f64 = 0.018 * core::f64::consts::PI / 180.0;

pub const DESCRIPTION: ModelDescription = ModelDescription {
    model_name: "hydraulic_servo",
    model_identifier: "hydraulic_servo",
    description: "Hydraulic servo of the TSMCSPO paper (Wang et al. 2019): valve-controlled single-rod cylinder driving a link (eq. 25-28, nonlinear) or the identified 2nd-order model (eq. 32, 35)",
    version: "0.1.0",
    author: "tsmcspo-fmu developers",
    generation_tool: "tsmcspo-fmu",
    state_magic: *b"TSFMUST\0",
    units: &[
        units::RAD,
        units::RAD_PER_S,
        units::V,
        units::S,
        units::PER_S,
        V_S2_PER_RAD,
        V_S_PER_RAD,
        V_PER_RAD,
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
        N_PER_V,
        M_PER_S2,
        N_PER_M,
        M3_PER_S,
    ],
    enumerations: &[MODEL],
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 40.0,
        step_size: 0.002,
    },
    // Every output is a state of the integrator: u and F_ext act on the next step only.
    feedthrough: Feedthrough::None,
    variables: &[
        // ---- inputs
        Variable::real("u", 0, 0.0, "servo-valve command (saturated at ±u_sat)")
            .input()
            .unit("V"),
        Variable::real(
            "F_ext",
            1,
            0.0,
            "external load on the piston, positive against extension (adds to F_d of eq. 27)",
        )
        .input()
        .range(-1e6, 1e6)
        .unit("N"),
        // ---- outputs
        Variable::real(
            "theta",
            10,
            0.0,
            "link angle θ1 (eq. 25: x_p = x_p0 + R·θ1)",
        )
        .output()
        .unit("rad")
        .display_unit("deg"),
        Variable::real("omega", 11, 0.0, "link angular velocity θ̇1")
            .output()
            .unit("rad/s")
            .display_unit("deg/s"),
        Variable::real(
            "theta_meas",
            12,
            0.0,
            "encoder reading: theta quantized to encoder_resolution",
        )
        .output()
        .unit("rad")
        .display_unit("deg"),
        Variable::real("x_p", 13, 0.0, "piston position x_L (0 .. stroke)")
            .output()
            .unit("m"),
        Variable::real("v_p", 14, 0.0, "piston velocity ẋ_L")
            .output()
            .unit("m/s"),
        Variable::real("p1", 15, 0.0, "cap-side chamber pressure P1 (eq. 28)")
            .output()
            .unit("Pa")
            .display_unit("MPa"),
        Variable::real("p2", 16, 0.0, "rod-side chamber pressure P2 (eq. 28)")
            .output()
            .unit("Pa")
            .display_unit("MPa"),
        Variable::real(
            "x_v",
            17,
            0.0,
            "spool position in volts (= saturated u when tau_v = 0)",
        )
        .output()
        .unit("V"),
        Variable::real(
            "F_hyd",
            18,
            0.0,
            "hydraulic force A1·P1 − A2·P2 on the piston",
        )
        .output()
        .unit("N"),
        Variable::real("F_stop", 19, 0.0, "end-stop force on the piston")
            .output()
            .unit("N"),
        Variable::integer(
            "n_steps",
            20,
            0,
            "accepted internal integrator steps since initialization",
        )
        .output(),
        Variable::integer(
            "n_rejected",
            21,
            0,
            "rejected internal integrator steps since initialization",
        )
        .output(),
        // ---- interface parameters
        // An Integer selector (min/max, items named in the description), settable by
        // masters without Enumeration types (OSP libcosim, Ecos).
        Variable::selector("model", 100, &MODEL, 2, "plant model").parameter(),
        Variable::real("theta_start", 101, 0.0, "initial link angle")
            .parameter()
            .unit("rad")
            .display_unit("deg"),
        Variable::real(
            "encoder_resolution",
            102,
            DEG_0_018,
            "encoder quantum (0.018°, Section 5); 0 turns quantization off",
        )
        .parameter()
        .min(0.0)
        .unit("rad")
        .display_unit("deg"),
        // ---- geometry
        Variable::real(
            "d_bore",
            103,
            0.04,
            "piston (bore) diameter; A1 = π/4·d_bore²",
        )
        .parameter()
        .range(1e-3, 1.0)
        .unit("m"),
        Variable::real(
            "d_rod",
            104,
            0.02,
            "rod diameter; A2 = π/4·(d_bore² − d_rod²)",
        )
        .parameter()
        // Below d_bore's own max, so that a bore reaches it.
        .range(0.0, 0.99)
        .unit("m"),
        Variable::real(
            "stroke",
            105,
            0.2,
            "stroke L: end stops at x_p = 0 and x_p = L",
        )
        .parameter()
        .range(1e-3, 10.0)
        .unit("m"),
        Variable::real("V01", 106, 4e-5, "dead volume of chamber 1 (at x_p = 0)")
            .parameter()
            .range(1e-9, 1.0)
            .unit("m3"),
        Variable::real("V02", 107, 4e-5, "dead volume of chamber 2 (at x_p = L)")
            .parameter()
            .range(1e-9, 1.0)
            .unit("m3"),
        Variable::real("R", 108, 0.2, "link radius of eq. 25 (x_p = x_p0 + R·θ)")
            .parameter()
            .range(1e-3, 10.0)
            .unit("m"),
        Variable::real("x_p0", 109, 0.02, "piston position at θ = 0")
            .parameter()
            .range(0.0, 10.0)
            .unit("m"),
        // ---- hydraulics
        // Ps > Pt: the least supply lies above the tank at its start value.
        Variable::real("Ps", 110, 20e6, "supply pressure")
            .parameter()
            .range(1e5, 1e9)
            .unit("Pa")
            .display_unit("MPa"),
        // p_vap + p_cav < Pt: at least atmospheric, above the vapour bound's band at its start
        // values (the split valve, without p_vap, reaches its least Pt alone).
        Variable::real("Pt", 111, 0.0, "tank pressure")
            .parameter()
            .range(0.0, 1e8)
            .unit("Pa")
            .display_unit("MPa"),
        Variable::real("beta_e", 112, 1.0e9, "effective bulk modulus βe")
            .parameter()
            .range(1e6, 1e11)
            .unit("Pa")
            .display_unit("MPa"),
        Variable::real(
            "Ct",
            113,
            2e-13,
            "internal (cross-piston) leakage coefficient",
        )
        .parameter()
        .range(0.0, 1e-9)
        .unit("m3/(s.Pa)"),
        // ---- valve
        Variable::real(
            "Q_nom",
            120,
            10.0 / 60000.0,
            "valve nominal flow per metering edge at dp_nom and u_nom (10 l/min)",
        )
        .parameter()
        .range(1e-9, 1.0)
        .unit("m3/s")
        .display_unit("l/min"),
        Variable::real("dp_nom", 121, 35e5, "pressure drop per edge of the rating")
            .parameter()
            .range(1e3, 1e9)
            .unit("Pa")
            .display_unit("MPa"),
        Variable::real("u_nom", 122, 10.0, "command of the rating")
            .parameter()
            .range(1e-3, 1e3)
            .unit("V"),
        Variable::real("u_sat", 123, 10.0, "spool saturation: |x_v| ≤ u_sat")
            .parameter()
            .range(1e-3, 1e3)
            .unit("V"),
        Variable::real(
            "tau_v",
            124,
            0.0,
            "spool time constant τv; 0 (and any value below 1e-6 s): the spool follows u at once",
        )
        .parameter()
        .range(0.0, 10.0)
        .unit("s"),
        Variable::real(
            "dp_reg",
            125,
            1e5,
            "regularisation pressure of √|Δp| near Δp = 0",
        )
        .parameter()
        .range(1.0, 1e8)
        .unit("Pa")
        .display_unit("MPa"),
        // ---- mechanics
        Variable::real("b", 130, 2000.0, "viscous friction on the piston")
            .parameter()
            .range(0.0, 1e7)
            .unit("N.s/m"),
        Variable::real("m_piston", 131, 3.0, "mass of piston and rod")
            .parameter()
            .range(1e-3, 1e4)
            .unit("kg"),
        Variable::real(
            "J_link",
            132,
            6.0,
            "inertia of the link (with its load) about the joint",
        )
        .parameter()
        .range(0.0, 1e4)
        .unit("kg.m2"),
        Variable::real("m_load", 133, 20.0, "mass of link and load, for gravity")
            .parameter()
            .range(0.0, 1e4)
            .unit("kg"),
        Variable::real(
            "r_load",
            134,
            0.45,
            "distance joint to centre of gravity (horizontal at θ = 0)",
        )
        .parameter()
        .range(0.0, 10.0)
        .unit("m"),
        Variable::real("g", 135, 9.81, "gravitational acceleration")
            .parameter()
            .range(-100.0, 100.0)
            .unit("m/s2"),
        // ---- end stops
        Variable::real("k_stop", 140, 1e8, "end-stop stiffness")
            .parameter()
            .range(1.0, 1e10)
            .unit("N/m"),
        Variable::real("d_stop", 141, 2e5, "end-stop damping (full at delta_stop)")
            .parameter()
            .range(0.0, 1e8)
            .unit("N.s/m"),
        Variable::real(
            "delta_stop",
            142,
            1e-4,
            "penetration over which the end-stop damping ramps up from 0",
        )
        .parameter()
        .range(1e-9, 1.0)
        .unit("m"),
        // ---- cavitation
        Variable::real(
            "p_vap",
            150,
            -0.95e5,
            "vapour bound (gauge, like Ps and Pt): pressures stay above it",
        )
        .parameter()
        // p_vap + p_cav < Pt: below the tank at its start value with the least band.
        .range(-1e6, -1e3)
        .unit("Pa")
        .display_unit("MPa"),
        Variable::real(
            "p_cav",
            151,
            0.5e5,
            "band above p_vap in which the bulk modulus falls to 0",
        )
        .parameter()
        // p_vap + p_cav < Pt: below the tank at its start value from the least vapour bound.
        .range(1.0, 5e5)
        .unit("Pa")
        .display_unit("MPa"),
        // ---- reduced model
        Variable::real("J1", 160, 3.47, "identified inertia of eq. 32")
            .parameter()
            .range(1e-3, 1e3)
            .unit("V.s2/rad"),
        Variable::real("D1", 161, 45.35, "identified damping of eq. 32")
            .parameter()
            .range(0.0, 1e4)
            .unit("V.s/rad"),
        Variable::real("h", 162, 1.0, "load gain of eq. 35, Ψ = h·θ, in volts")
            .parameter()
            .range(-1e4, 1e4)
            .unit("V/rad"),
        Variable::real(
            "F_gain",
            163,
            2500.0,
            "force per volt by which F_ext enters eq. 32 (Section 5: 1 V ≈ 2500 N)",
        )
        .parameter()
        .range(1e-3, 1e9)
        .unit("N/V"),
        // ---- integrator
        Variable::real(
            "rtol",
            170,
            1e-6,
            "relative tolerance of the embedded Runge-Kutta pair (absolute ones scale with it)",
        )
        .parameter()
        .range(1e-13, 1e-2),
        Variable::real("h_max", 171, 1e-2, "largest internal step")
            .parameter()
            .range(1e-6, 1e3)
            .unit("s"),
        // ---- calculated parameters
        Variable::real("A1", 200, 0.0, "cap-side piston area")
            .calculated_parameter()
            .unit("m2"),
        Variable::real("A2", 201, 0.0, "rod-side (annulus) piston area")
            .calculated_parameter()
            .unit("m2"),
        Variable::real("kv", 202, 0.0, "valve flow gain = Q_nom/(u_nom·√dp_nom)")
            .calculated_parameter(),
        Variable::real(
            "m_eq",
            203,
            0.0,
            "equivalent mass at the piston m_piston + J_link/R²",
        )
        .calculated_parameter()
        .unit("kg"),
        Variable::real(
            "omega_h",
            204,
            0.0,
            "hydraulic natural frequency √(βe(A1²/V1 + A2²/V2)/m_eq) at theta_start",
        )
        .calculated_parameter()
        .unit("1/s"),
        Variable::real(
            "p_start",
            205,
            0.0,
            "initial pressure of both chambers (static equilibrium at u = 0)",
        )
        .calculated_parameter()
        .unit("Pa")
        .display_unit("MPa"),
    ],
};

/// The plant's row `name`, for the tables of the split valve and cylinder FMUs (plant/split),
/// which take their parameters and outputs from here. A name that is not in the table stops the
/// build.
#[allow(clippy::panic)] // const: panics at compile time only
pub const fn row(name: &str) -> Variable {
    let rows = DESCRIPTION.variables;
    let mut i = 0;
    while i < rows.len() {
        if same_str(rows[i].name, name) {
            return rows[i];
        }
        i += 1;
    }
    panic!("no such plant variable")
}

const fn same_str(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

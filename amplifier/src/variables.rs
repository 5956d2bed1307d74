//! The amplifier FMU's variable table: the one source of truth for modelDescription.xml, the
//! GUID and the value struct. The names are the interface (amplifier/README.md); currents are
//! in A at the interface (SI) and displayed in mA.
//!
//! Value references: input 0, outputs 10.., parameters 100...

use fmi_core::description::*;
use fmi_core::units;

const MILLI: DisplayUnit = DisplayUnit {
    name: "mA",
    factor: 1000.0,
    offset: 0.0,
};

/// Ampere, displayed in mA (what a valve's data sheet gives).
pub const A: Unit = Unit {
    name: "A",
    base_unit: BaseUnit::si(0, 0, 0, 1, 0),
    display_units: &[MILLI],
};

/// A/V, the card's gain, displayed in mA/V.
pub const A_PER_V: Unit = Unit {
    name: "A/V",
    base_unit: BaseUnit::si(-1, -2, 3, 2, 0),
    display_units: &[DisplayUnit {
        name: "mA/V",
        ..MILLI
    }],
};

/// V/s, the command ramp's slew rate.
pub const V_PER_S: Unit = Unit::new("V/s", BaseUnit::si(1, 2, -4, -1, 0));

/// Hz, the dither frequency.
pub const HZ: Unit = Unit::new("Hz", BaseUnit::si(0, 0, -1, 0, 0));

pub const DESCRIPTION: ModelDescription = ModelDescription {
    model_name: "valve_amplifier",
    model_identifier: "valve_amplifier",
    description: "Proportional-valve amplifier card: a bipolar command u [V] becomes two solenoid currents i_a (u > 0) and i_b (u < 0) with gain, dead-band jump, saturation, command ramp and dither",
    version: "0.1.0",
    author: "tsmcspo-fmu developers",
    generation_tool: "tsmcspo-fmu",
    state_magic: *b"VALVAMP\0",
    units: &[units::V, A, A_PER_V, V_PER_S, HZ],
    enumerations: &[],
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 0.002,
    },
    // After DoStep(t, h) the currents are those for the command set at t (no delay through the
    // card): every output depends on the input at the same communication point.
    feedthrough: Feedthrough::AllInputs,
    variables: &[
        // ---- input
        Variable::real("u", 0, 0.0, "bipolar command: u > 0 drives coil A, u < 0 coil B")
            .input()
            .unit("V"),
        // ---- outputs
        Variable::real("i_a", 10, 0.0, "coil A current (u > 0), held over the step")
            .output()
            .unit("A")
            .display_unit("mA"),
        Variable::real("i_b", 11, 0.0, "coil B current (u < 0), held over the step")
            .output()
            .unit("A")
            .display_unit("mA"),
        Variable::real(
            "i_signed",
            12,
            0.0,
            "signed current i_a − i_b: the card's output stage before the split onto the coils",
        )
        .output()
        .unit("A")
        .display_unit("mA"),
        Variable::real(
            "u_ramped",
            13,
            0.0,
            "the command after the ramp (slew-rate limit) at the end of the step",
        )
        .output()
        .unit("V"),
        // ---- parameters
        Variable::real("gain", 100, 0.08, "current per volt of command")
            .parameter()
            .range(0.0, 100.0)
            .unit("A/V")
            .display_unit("mA/V"),
        Variable::real(
            "u_threshold",
            101,
            0.0,
            "dead-band threshold: |u| at or below it gives no current",
        )
        .parameter()
        .range(0.0, 1e3)
        .unit("V"),
        Variable::real(
            "i_jump",
            102,
            0.0,
            "dead-band jump: current offset added once |u| exceeds u_threshold (< i_max)",
        )
        .parameter()
        // Below i_max's own max, so that a saturation reaches it.
        .range(0.0, 99.0)
        .unit("A")
        .display_unit("mA"),
        Variable::real("i_max", 103, 0.8, "saturation of each coil current")
            .parameter()
            .range(1e-6, 100.0)
            .unit("A")
            .display_unit("mA"),
        Variable::real(
            "slew_rate",
            104,
            0.0,
            "command ramp: largest rate of change of the command; 0 turns the ramp off",
        )
        .parameter()
        .range(0.0, 1e9)
        .unit("V/s"),
        Variable::real(
            "dither_amplitude",
            105,
            0.0,
            "dither: amplitude of the sine current added to the signed current (<= i_max); 0 turns it off",
        )
        .parameter()
        .range(0.0, 100.0)
        .unit("A")
        .display_unit("mA"),
        Variable::real(
            "dither_frequency",
            106,
            100.0,
            "dither frequency; each step carries the dither's mean over the step",
        )
        .parameter()
        .range(1e-3, 1e6)
        .unit("Hz"),
    ],
};

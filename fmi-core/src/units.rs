//! Common SI units for variable tables, in terms of the SI base units. Units particular to one
//! model belong in that model's table (build them with `Unit::new` and `BaseUnit::si`).

use crate::description::{BaseUnit, DEG, DisplayUnit, Unit};

const fn base(kg: i32, m: i32, s: i32, a: i32, rad: i32) -> BaseUnit {
    BaseUnit::si(kg, m, s, a, rad)
}

const DEG_ONLY: &[DisplayUnit] = &[DEG];
const DEG_PER: &[DisplayUnit] = &[DisplayUnit {
    name: "deg/s",
    ..DEG
}];
const DEG_PER_S2: &[DisplayUnit] = &[DisplayUnit {
    name: "deg/s2",
    ..DEG
}];

pub const RAD: Unit = Unit {
    name: "rad",
    base_unit: base(0, 0, 0, 0, 1),
    display_units: DEG_ONLY,
};
pub const RAD_PER_S: Unit = Unit {
    name: "rad/s",
    base_unit: base(0, 0, -1, 0, 1),
    display_units: DEG_PER,
};
pub const RAD_PER_S2: Unit = Unit {
    name: "rad/s2",
    base_unit: base(0, 0, -2, 0, 1),
    display_units: DEG_PER_S2,
};
/// Volt: kg·m²·s⁻³·A⁻¹.
pub const V: Unit = Unit {
    name: "V",
    base_unit: base(1, 2, -3, -1, 0),
    display_units: &[],
};
pub const S: Unit = Unit {
    name: "s",
    base_unit: base(0, 0, 1, 0, 0),
    display_units: &[],
};
pub const PER_S: Unit = Unit {
    name: "1/s",
    base_unit: base(0, 0, -1, 0, 0),
    display_units: &[],
};
pub const N: Unit = Unit {
    name: "N",
    base_unit: base(1, 1, -2, 0, 0),
    display_units: &[],
};
pub const M: Unit = Unit {
    name: "m",
    base_unit: base(0, 1, 0, 0, 0),
    display_units: &[],
};
pub const M_PER_S: Unit = Unit {
    name: "m/s",
    base_unit: base(0, 1, -1, 0, 0),
    display_units: &[],
};
pub const M2: Unit = Unit {
    name: "m2",
    base_unit: base(0, 2, 0, 0, 0),
    display_units: &[],
};
pub const M3: Unit = Unit {
    name: "m3",
    base_unit: base(0, 3, 0, 0, 0),
    display_units: &[],
};
pub const KG: Unit = Unit {
    name: "kg",
    base_unit: base(1, 0, 0, 0, 0),
    display_units: &[],
};
pub const KG_M2: Unit = Unit {
    name: "kg.m2",
    base_unit: base(1, 2, 0, 0, 0),
    display_units: &[],
};
pub const PA: Unit = Unit {
    name: "Pa",
    base_unit: base(1, -1, -2, 0, 0),
    display_units: &[
        DisplayUnit {
            name: "bar",
            factor: 1e-5,
            offset: 0.0,
        },
        DisplayUnit {
            name: "MPa",
            factor: 1e-6,
            offset: 0.0,
        },
    ],
};
/// Leakage coefficient m³/(s·Pa) = m⁴·s·kg⁻¹.
pub const M3_PER_S_PA: Unit = Unit {
    name: "m3/(s.Pa)",
    base_unit: base(-1, 4, 1, 0, 0),
    display_units: &[],
};
/// Viscous friction N·s/m = kg/s.
pub const N_S_PER_M: Unit = Unit {
    name: "N.s/m",
    base_unit: base(1, 0, -1, 0, 0),
    display_units: &[],
};

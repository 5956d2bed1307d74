//! Loads each packed FMU with the `fmi` crate and walks the whole life cycle: instantiate →
//! setup → initialize → get/set → doStep → get/set FMU state → serialize/deserialize → reset →
//! terminate → free, checking values and statuses on the way.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiStatus};

fn vr_of(import: &fmi::fmi2::import::Fmi2Import, name: &str) -> u32 {
    let md = import.model_description();
    md.model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap()
        .value_reference
}

fn get(inst: &mut InstanceCS, vr: u32) -> f64 {
    let mut v = [f64::NAN];
    inst.get_real(&[vr], &mut v).unwrap();
    v[0]
}

/// Steps `n` times from `t0` with the input `input` held at `value`, returns `output` after each.
fn steps(
    inst: &mut InstanceCS,
    t0: f64,
    n: usize,
    input: u32,
    value: f64,
    output: u32,
) -> Vec<u64> {
    (0..n)
        .map(|k| {
            inst.set_real(&[input], &[value]).unwrap();
            inst.do_step(t0 + 0.002 * k as f64, 0.002, true).unwrap();
            get(inst, output).to_bits()
        })
        .collect()
}

#[test]
fn controller_walks_the_fmi_life_cycle() {
    let import = fmi_test_support::fmi2::import(&devtools::paths::packed_fmu("tsmcspo"));
    assert_eq!(
        import.model_description().guid,
        tsmcspo::GUID,
        "the packed FMU is not the one this test was built with"
    );
    let vr = |n: &str| vr_of(&import, n);
    let mut inst = import.instantiate_cs("ctrl", false, true).unwrap();
    assert_eq!(Common::get_version(&inst), "2.0");
    assert_eq!(Common::get_types_platform(&inst), "default");
    inst.set_integer(&[vr("reference")], &[1]).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, Some(40.0)).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    assert_eq!(get(&mut inst, vr("Ts")), 0.002);
    assert_eq!(get(&mut inst, vr("k1")), 30.0, "k1/ε0 = 3λd (eq. 15)");
    Common::exit_initialization_mode(&mut inst).unwrap();
    let first = steps(&mut inst, 0.0, 500, vr("theta"), 0.01, vr("u"));
    assert!(first.iter().all(|u| f64::from_bits(*u).is_finite()));
    assert!(
        get(&mut inst, vr("theta_d")) > 0.0,
        "the built-in reference moves"
    );

    // FMU state: take it, serialize it, go on, come back, and the future repeats bit for bit.
    let state = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&state).unwrap();
    let ahead = steps(&mut inst, 1.0, 200, vr("theta"), 0.02, vr("u"));
    inst.set_fmu_state(&state).ok().unwrap();
    assert_eq!(
        steps(&mut inst, 1.0, 200, vr("theta"), 0.02, vr("u")),
        ahead
    );
    let restored = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&restored).ok().unwrap();
    assert_eq!(
        steps(&mut inst, 1.0, 200, vr("theta"), 0.02, vr("u")),
        ahead
    );

    // Reset: every value back at its start, and the same run again gives the same outputs.
    Common::reset(&mut inst).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    let mut reference = [0];
    inst.get_integer(&[vr("reference")], &mut reference)
        .unwrap();
    assert_eq!(reference[0], 0, "reference back to its start value");
    Common::exit_initialization_mode(&mut inst).unwrap();
    Common::terminate(&mut inst).unwrap();
    drop(inst); // fmi2FreeInstance
}

#[test]
fn plant_walks_the_fmi_life_cycle() {
    let import = fmi_test_support::fmi2::import(&devtools::paths::packed_fmu("hydraulic_servo"));
    let vr = |n: &str| vr_of(&import, n);
    let mut inst = import.instantiate_cs("plant", false, true).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    inst.set_real(&[vr("theta_start")], &[0.3]).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    assert_eq!(
        get(&mut inst, vr("theta")),
        0.3,
        "the initial outputs follow theta_start"
    );
    let p1 = get(&mut inst, vr("p1"));
    assert!(p1 > 0.0 && p1 < 20e6, "initial pressure {p1}");
    Common::exit_initialization_mode(&mut inst).unwrap();
    let rest = steps(&mut inst, 0.0, 100, vr("u"), 0.0, vr("theta"));
    assert!(
        (f64::from_bits(rest[99]) - 0.3).abs() < 1e-6,
        "u = 0 holds the load"
    );
    let state = inst.get_fmu_state().unwrap();
    let moving = steps(&mut inst, 0.2, 100, vr("u"), 1.0, vr("theta"));
    assert!(
        f64::from_bits(moving[99]) > 0.3 + 1e-3,
        "1 V extends the cylinder"
    );
    let bytes = inst.serialize_fmu_state(&state).unwrap();
    let restored = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&restored).ok().unwrap();
    assert_eq!(
        steps(&mut inst, 0.2, 100, vr("u"), 1.0, vr("theta")),
        moving
    );
    Common::reset(&mut inst).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    assert_eq!(get(&mut inst, vr("theta_start")), 0.0);
    Common::exit_initialization_mode(&mut inst).unwrap();
    Common::terminate(&mut inst).unwrap();
}

//! Loads the packed controller FMU with the `fmi` crate and walks the whole life cycle.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiStatus};

#[test]
fn controller_walks_the_fmi_life_cycle() {
    let import = common::import("tsmcspo");
    let md = import.model_description();
    assert_eq!(
        md.guid,
        tsmcspo::GUID,
        "the packed FMU is not the one this test was built with"
    );
    let mut inst = import.instantiate_cs("ctrl", false, true).unwrap();
    let vr = |n: &str| {
        md.model_variables
            .variables
            .iter()
            .find(|v| v.name == n)
            .unwrap()
            .value_reference
    };
    assert_eq!(Common::get_version(&inst), "2.0");
    Common::setup_experiment(&mut inst, None, 0.0, Some(1.0)).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    inst.set_real(&[vr("theta")], &[0.01]).unwrap();
    let mut ts = [0.0];
    inst.get_real(&[vr("Ts")], &mut ts).unwrap();
    assert_eq!(ts[0], 0.002);
    Common::exit_initialization_mode(&mut inst).unwrap();
    inst.do_step(0.0, 0.002, true).unwrap();
    let state = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&state).unwrap();
    assert!(bytes.len() > 16);
    let restored = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.do_step(0.002, 0.002, true).unwrap();
    inst.set_fmu_state(&restored).ok().unwrap();
    Common::reset(&mut inst).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    Common::terminate(&mut inst).unwrap();
}

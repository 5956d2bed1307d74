//! The controller core's parameters come from the FMU's variable table: `control/src/parameters.rs`
//! and the generated block of `control/include/tsmcspo_control.h` are reviewed copies of what the
//! generator makes of `src/variables.rs`. After a change of the table, refresh them (with the
//! golden files and the modelDescription.xml copy) by `UPDATE_GOLDEN=1 cargo test -p tsmcspo` and
//! review the diff.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi_core::VariableValues;
use std::path::{Path, PathBuf};
use tsmcspo::variables::DESCRIPTION;
use tsmcspo_control::Parameters;

const BEGIN: &str =
    "/* BEGIN generated from the variable table (tests/control_parameters.rs refreshes it) */\n";
const END: &str = "/* END generated from the variable table */\n";

fn control(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("control")
        .join(path)
}

#[test]
fn the_cores_parameters_are_generated_from_the_table() {
    let fresh = fmi_core::codegen::parameters::rust_parameters(&DESCRIPTION).unwrap();
    assert_eq!(
        devtools::golden::check_exact(&control("src/parameters.rs"), &fresh),
        Ok(())
    );
}

#[test]
fn the_c_headers_parameters_are_generated_from_the_table() {
    let path = control("include/tsmcspo_control.h");
    let block = fmi_core::codegen::parameters::c_parameters(&DESCRIPTION, "tsmcspo").unwrap();
    assert_eq!(
        devtools::golden::check_block(&path, BEGIN, END, &block),
        Ok(())
    );
}

/// The FMU reads the core's parameters from its values by value reference: every field equals
/// the FMU's start value, and a set through the FMU's dispatch reaches the field of that name.
#[test]
fn the_fmu_and_the_core_agree_on_every_parameter() {
    let values = tsmcspo::Values::default();
    let p = Parameters::from_value_references(
        |vr| values.real(vr).unwrap(),
        |vr| values.integer(vr).unwrap(),
    );
    assert_eq!(p, Parameters::default());
    let mut seen = 0;
    for v in DESCRIPTION.variables {
        if v.causality != fmi_core::description::Causality::Parameter {
            continue;
        }
        seen += 1;
        let mut values = tsmcspo::Values::default();
        let mut expected = Parameters::default();
        if v.base_type == fmi_core::description::BaseType::Real {
            *values.real_mut(v.value_reference).unwrap() = 0.125;
            assert!(expected.set_real(v.value_reference, 0.125), "{}", v.name);
        } else {
            *values.integer_mut(v.value_reference).unwrap() = 7;
            assert!(expected.set_integer(v.value_reference, 7), "{}", v.name);
        }
        let p = Parameters::from_value_references(
            |vr| values.real(vr).unwrap(),
            |vr| values.integer(vr).unwrap(),
        );
        assert_eq!(p, expected, "{}", v.name);
        assert_ne!(p, Parameters::default(), "{}", v.name);
    }
    assert!(seen > 20, "{seen} parameters");
}

/// The core's row checks refuse what the FMU's table refuses, naming the same parameter.
#[test]
fn the_cores_checks_follow_the_table() {
    assert_eq!(tsmcspo_control::check(&Parameters::default()), Ok(()));
    let with = |change: fn(&mut Parameters)| {
        let mut p = Parameters::default();
        change(&mut p);
        p
    };
    for (p, name) in [
        (with(|p| p.Ts = 0.0), "Ts"),
        (with(|p| p.r = 1.5), "r"),
        (with(|p| p.J1 = f64::NAN), "J1"),
        (with(|p| p.controller = 5), "controller"),
        (with(|p| p.lambda_d = 600.0), "lambda_d"),
    ] {
        let e = tsmcspo_control::check(&p).unwrap_err();
        assert_eq!(e.name.to_str().unwrap(), name, "{e}");
    }
}

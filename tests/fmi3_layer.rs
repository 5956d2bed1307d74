//! What only the FMI 3.0 layer has, through the C ABI of the packed FMI 3.0 FMUs: the
//! instantiation checks of fmi3InstantiateCoSimulation, the typed get/set functions (Float64,
//! Int32, Int64 for enumerations, Boolean, and the types without variables), nValues, the
//! independent variable time, the out flags of fmi3DoStep, the refused interfaces and
//! capabilities, and states that do not cross standards. The rules both layers share are in
//! fmi3_same_rules.rs.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi_test_support::fmi2::Raw;
use fmi_test_support::fmi3::{DISCARD, ERROR, OK, Raw3, WARNING, attribute};
use std::ptr::{null, null_mut};

const TIME: u32 = 0x7fff_ffff;

#[test]
fn instantiation_refuses_foreign_tokens_empty_names_event_mode_and_other_interfaces() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let wrong = c"{00000000-0000-0000-0000-000000000000}";
    assert!(raw.instantiate_with(c"x", wrong, false).is_null());
    let own = raw.token.to_str().unwrap();
    assert!(raw.captured.contains(own) && raw.captured.contains(wrong.to_str().unwrap()));
    raw.captured.take();
    assert!(raw.instantiate_with(c"", &raw.token, false).is_null());
    assert!(raw.captured.contains("instanceName is missing or empty"));
    assert!(raw.instantiate_with(c"x", &raw.token, true).is_null());
    assert!(raw.captured.contains("hasEventMode=\"false\""));
    unsafe {
        let me = raw.lib.fmi3InstantiateModelExchange(
            c"x".as_ptr(),
            raw.token.as_ptr(),
            raw.resources.as_ptr(),
            false,
            false,
            null_mut(),
            None,
        );
        assert!(me.is_null());
        let se = raw.lib.fmi3InstantiateScheduledExecution(
            c"x".as_ptr(),
            raw.token.as_ptr(),
            raw.resources.as_ptr(),
            false,
            false,
            raw.env(),
            None,
            None,
            None,
            None,
        );
        assert!(se.is_null());
    }
    // Without a logger the instance works and says nothing.
    let c = unsafe {
        raw.lib.fmi3InstantiateCoSimulation(
            c"quiet".as_ptr(),
            raw.token.as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            null_mut(),
            None,
            None,
        )
    };
    assert!(!c.is_null());
    unsafe { raw.lib.fmi3FreeInstance(c) };
}

#[test]
fn each_variable_is_reached_through_its_fmi3_type_only() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let c = raw.instantiate();
    let theta = [raw.vr("theta")];
    let controller = [raw.vr("controller")];
    unsafe {
        // A selector is an Int32, as in FMI 2.0 (an Integer): not reached through Int64.
        assert_eq!(raw.set_i64(c, "controller", 2), ERROR);
        assert!(
            raw.captured
                .contains("(controller) is of type Int32, not Int64")
        );
        raw.lib.fmi3Reset(c);
        assert_eq!(
            raw.lib
                .fmi3SetInt32(c, controller.as_ptr(), 1, [2].as_ptr(), 1),
            OK
        );
        raw.lib.fmi3Reset(c);
        assert_eq!(
            raw.lib
                .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            OK
        );
        // A Float64 through Int32: refused, the type named.
        let mut i = [0i32];
        assert_eq!(
            raw.lib
                .fmi3GetInt32(c, theta.as_ptr(), 1, i.as_mut_ptr(), 1),
            ERROR
        );
        assert!(
            raw.captured
                .contains("(theta) is of type Float64, not Int32")
        );
        raw.lib.fmi3Reset(c);
        assert_eq!(
            raw.lib
                .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            OK
        );
        let mut e = [0i32];
        assert_eq!(
            raw.lib
                .fmi3GetInt32(c, controller.as_ptr(), 1, e.as_mut_ptr(), 1),
            OK
        );
        assert_eq!(e[0], 4, "the start value after reset");
        // Types without variables: an empty call is fine, a value reference is refused.
        let mut f = [0f32];
        assert_eq!(raw.lib.fmi3GetFloat32(c, null(), 0, f.as_mut_ptr(), 0), OK);
        assert_eq!(
            raw.lib
                .fmi3GetFloat32(c, theta.as_ptr(), 1, f.as_mut_ptr(), 1),
            ERROR
        );
        assert!(
            raw.captured
                .contains("(theta) is of type Float64, not Float32")
        );
        raw.lib.fmi3FreeInstance(c);
    }
}

#[test]
fn n_values_must_match_and_null_arrays_are_errors() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let c = raw.instantiate();
    let vr = [raw.vr("theta")];
    unsafe {
        let v = [0.1, 0.2];
        assert_eq!(
            raw.lib.fmi3SetFloat64(c, vr.as_ptr(), 1, v.as_ptr(), 2),
            ERROR
        );
        assert!(
            raw.captured
                .contains("nValues = 2 but nValueReferences = 1")
        );
        raw.lib.fmi3Reset(c);
        assert_eq!(raw.lib.fmi3SetFloat64(c, vr.as_ptr(), 1, null(), 1), ERROR);
        assert!(raw.captured.contains("values[] is NULL"));
        raw.lib.fmi3FreeInstance(c);
    }
}

#[test]
fn time_is_the_independent_variable_and_do_step_reports_it() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("hydraulic_servo"));
    assert_eq!(
        attribute(&raw.xml, "Float64", "valueReference"),
        TIME.to_string()
    );
    let c = raw.instantiate();
    unsafe {
        assert_eq!(
            raw.lib
                .fmi3EnterInitializationMode(c, false, 0.0, 1.5, false, 0.0),
            OK
        );
        assert_eq!(raw.lib.fmi3ExitInitializationMode(c), OK);
    }
    let time = |c| {
        let mut t = [f64::NAN];
        assert_eq!(
            unsafe {
                raw.lib
                    .fmi3GetFloat64(c, [TIME].as_ptr(), 1, t.as_mut_ptr(), 1)
            },
            OK
        );
        t[0]
    };
    assert_eq!(time(c), 1.5);
    let (status, terminate, last) = raw.step(c, 1.5, 0.25);
    assert_eq!((status, terminate, last), (OK, false, 1.75));
    assert_eq!(time(c), 1.75);
    unsafe {
        assert_eq!(
            raw.lib
                .fmi3SetFloat64(c, [TIME].as_ptr(), 1, [0.0].as_ptr(), 1),
            ERROR
        );
        assert!(raw.captured.contains("cannot set time"));
        raw.lib.fmi3FreeInstance(c);
    }
}

#[test]
fn do_step_out_pointers_are_checked() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let c = raw.initialized();
    let (mut e, mut t, mut r) = (true, true, true);
    unsafe {
        let status = raw
            .lib
            .fmi3DoStep(c, 0.0, 0.002, true, &mut e, &mut t, &mut r, null_mut());
        assert_eq!(status, ERROR);
        assert!(raw.captured.contains("lastSuccessfulTime is NULL"));
        assert!(!e && !t && !r, "the flags are defined on every return");
        raw.lib.fmi3FreeInstance(c);
    }
}

#[test]
fn absent_capabilities_are_refused_with_the_attribute_that_says_so() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let c = raw.initialized();
    unsafe {
        let mut n = 7usize;
        assert_eq!(raw.lib.fmi3GetNumberOfContinuousStates(c, &mut n), ERROR);
        assert!(
            raw.captured
                .contains("fmi3GetNumberOfContinuousStates: not supported")
        );
        raw.lib.fmi3Reset(c);
        assert_eq!(raw.lib.fmi3EnterEventMode(c), ERROR);
        assert!(raw.captured.contains("hasEventMode=\"false\""));
        raw.lib.fmi3Reset(c);
        assert_eq!(raw.lib.fmi3EnterConfigurationMode(c), ERROR);
        assert!(raw.captured.contains("no clocks"));
        raw.lib.fmi3Reset(c);
        let (vr, order, mut v) = ([raw.vr("theta")], [1], [0.0]);
        assert_eq!(
            raw.lib
                .fmi3GetOutputDerivatives(c, vr.as_ptr(), 1, order.as_ptr(), v.as_mut_ptr(), 1),
            ERROR
        );
        assert!(raw.captured.contains("maxOutputDerivativeOrder=\"0\""));
        raw.lib.fmi3FreeInstance(c);
    }
}

#[test]
fn debug_logging_names_unknown_categories_and_events_need_it() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let c = raw.instantiate();
    unsafe {
        let names = [c"logEvents".as_ptr(), c"logNoSuch".as_ptr()];
        assert_eq!(
            raw.lib.fmi3SetDebugLogging(c, true, 2, names.as_ptr()),
            WARNING
        );
        assert!(
            raw.captured
                .contains("unknown log categories [\"logNoSuch\"]")
        );
        assert_eq!(
            raw.lib
                .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            OK
        );
        raw.captured.take();
        assert_eq!(raw.lib.fmi3ExitInitializationMode(c), OK);
        let events = raw.captured.take();
        assert!(
            events
                .iter()
                .any(|(s, cat, _)| *s == OK as i32 && cat == "logEvents"),
            "{events:?}"
        );
        raw.lib.fmi3FreeInstance(c);
    }
}

/// FMI 3.0: with loggingOn = false the logger is called for errors only, until
/// fmi3SetDebugLogging enables a category.
#[test]
fn without_logging_on_only_errors_reach_the_logger() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let c = raw.instantiate_quiet();
    let (theta, nan) = ([raw.vr("theta")], [f64::NAN]);
    unsafe {
        assert_eq!(
            raw.lib
                .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            OK
        );
        assert_eq!(raw.lib.fmi3ExitInitializationMode(c), OK);
        assert_eq!(
            raw.lib
                .fmi3SetFloat64(c, theta.as_ptr(), 1, nan.as_ptr(), 1),
            DISCARD
        );
        let names = [c"logNoSuch".as_ptr()];
        assert_eq!(
            raw.lib.fmi3SetDebugLogging(c, false, 1, names.as_ptr()),
            WARNING
        );
        assert!(
            raw.captured.take().is_empty(),
            "no events, warnings or discards"
        );

        let names = [c"logStatusDiscard".as_ptr()];
        assert_eq!(raw.lib.fmi3SetDebugLogging(c, true, 1, names.as_ptr()), OK);
        assert_eq!(
            raw.lib
                .fmi3SetFloat64(c, theta.as_ptr(), 1, nan.as_ptr(), 1),
            DISCARD
        );
        let logged = raw.captured.take();
        assert!(
            logged.len() == 1
                && logged
                    .iter()
                    .all(|(s, cat, _)| *s == DISCARD as i32 && cat == "logStatusDiscard"),
            "{logged:?}"
        );

        assert_eq!(raw.lib.fmi3EnterConfigurationMode(c), ERROR);
        let logged = raw.captured.take();
        assert!(
            logged
                .iter()
                .any(|(s, cat, _)| *s == ERROR as i32 && cat == "logStatusError"),
            "errors are logged whatever the categories: {logged:?}"
        );
        raw.lib.fmi3FreeInstance(c);
    }
}

#[test]
fn states_do_not_cross_standards() {
    let two = Raw::load(&devtools::paths::packed_fmu("tsmcspo"));
    let three = Raw3::load(&devtools::paths::packed_fmu3("tsmcspo"));
    let c2 = two.instantiate();
    let c3 = three.initialized();
    unsafe {
        let mut s = null_mut();
        assert_eq!(two.lib.fmi2GetFMUstate(c2, &mut s), 0);
        let mut size = 0;
        assert_eq!(two.lib.fmi2SerializedFMUstateSize(c2, s, &mut size), 0);
        let mut bytes = vec![0i8; size];
        assert_eq!(
            two.lib
                .fmi2SerializeFMUstate(c2, s, bytes.as_mut_ptr(), size),
            0
        );
        let mut s3 = null_mut();
        let status =
            three
                .lib
                .fmi3DeserializeFMUState(c3, bytes.as_ptr() as *const u8, size, &mut s3);
        assert_eq!(status, ERROR);
        assert!(three.captured.contains("the state belongs to another FMU"));
        assert!(s3.is_null());
        two.lib.fmi2FreeFMUstate(c2, &mut s);
        two.lib.fmi2FreeInstance(c2);
        three.lib.fmi3FreeInstance(c3);
    }
}

#[test]
fn a_non_finite_input_is_discarded_and_stepping_goes_on() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("hydraulic_servo"));
    let c = raw.initialized();
    assert_eq!(raw.set_f64(c, "u", 1.0), OK);
    assert_eq!(raw.set_f64(c, "u", f64::NAN), DISCARD);
    assert!(raw.captured.contains("u = NaN is not a finite number"));
    assert_eq!(raw.get_f64(c, "u"), 1.0);
    assert_eq!(raw.step(c, 0.0, 0.01).0, OK);
    assert!(raw.get_f64(c, "theta").is_finite());
    unsafe { raw.lib.fmi3FreeInstance(c) };
}

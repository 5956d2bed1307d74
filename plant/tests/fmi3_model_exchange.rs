//! The plant's FMI 3.0 Model Exchange interface through the C ABI of the packed FMU: the state
//! machine (Initialization, Event and Continuous-Time Mode), the array lengths, the states, their
//! nominals, derivatives and event indicators against the model's own equations, refused
//! non-finite states, outputs that follow the states, and FMU states in Model Exchange.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi3::binding::fmi3Instance;
use fmi_test_support::fmi3::{DISCARD, ERROR, OK, Raw3};
use std::ptr::null_mut;

const N: usize = 5;
const NZ: usize = 4;

fn instantiate_me(raw: &Raw3) -> fmi3Instance {
    let c = unsafe {
        raw.lib.fmi3InstantiateModelExchange(
            c"plant".as_ptr(),
            raw.token.as_ptr(),
            raw.resources.as_ptr(),
            false,
            // loggingOn, so that the discards' messages are logged too
            true,
            raw.env(),
            Some(fmi_test_support::capture::fmi3_logger),
        )
    };
    assert!(!c.is_null(), "{:?}", raw.captured.take());
    c
}

/// Instantiated, initialized, through the initial event iteration, in Continuous-Time Mode.
fn continuous_time_mode(raw: &Raw3) -> fmi3Instance {
    let c = instantiate_me(raw);
    unsafe {
        assert_eq!(
            raw.lib
                .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            OK
        );
        assert_eq!(raw.lib.fmi3ExitInitializationMode(c), OK);
        let (mut a, mut b, mut d, mut e, mut f, mut t) = (true, true, true, true, true, 1.0);
        assert_eq!(
            raw.lib
                .fmi3UpdateDiscreteStates(c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut t),
            OK
        );
        assert!(!a && !b && !f);
        assert_eq!(raw.lib.fmi3EnterContinuousTimeMode(c), OK);
    }
    c
}

fn states(raw: &Raw3, c: fmi3Instance) -> [f64; N] {
    let mut x = [f64::NAN; N];
    assert_eq!(
        unsafe { raw.lib.fmi3GetContinuousStates(c, x.as_mut_ptr(), N) },
        OK
    );
    x
}

fn derivatives(raw: &Raw3, c: fmi3Instance) -> [f64; N] {
    let mut dx = [f64::NAN; N];
    assert_eq!(
        unsafe {
            raw.lib
                .fmi3GetContinuousStateDerivatives(c, dx.as_mut_ptr(), N)
        },
        OK
    );
    dx
}

#[test]
fn sizes_nominals_and_the_initial_state_are_those_of_the_state_table() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("hydraulic_servo"));
    let c = instantiate_me(&raw);
    unsafe {
        let (mut n, mut nz) = (0, 0);
        assert_eq!(raw.lib.fmi3GetNumberOfContinuousStates(c, &mut n), OK);
        assert_eq!(raw.lib.fmi3GetNumberOfEventIndicators(c, &mut nz), OK);
        assert_eq!((n, nz), (N, NZ));
        let mut nominals = [0.0; N];
        assert_eq!(
            raw.lib
                .fmi3GetNominalsOfContinuousStates(c, nominals.as_mut_ptr(), N),
            OK
        );
        assert_eq!(nominals, [0.1, 0.1, 1e7, 1e7, 1.0]);
        raw.lib.fmi3FreeInstance(c);
    }
    let c = continuous_time_mode(&raw);
    let x = states(&raw, c);
    // At rest at theta_start = 0: x_p = x_p0, both chambers at the equilibrium pressure.
    assert_eq!(x[0], raw.get_f64(c, "x_p0"));
    assert_eq!(x[1], 0.0);
    assert_eq!(x[2], x[3]);
    assert_eq!(x[2], raw.get_f64(c, "p_start"));
    let dx = derivatives(&raw, c);
    assert_eq!(dx[0], 0.0, "at rest");
    assert!(dx.iter().all(|d| d.is_finite()));
    unsafe { raw.lib.fmi3FreeInstance(c) };
}

#[test]
fn derivatives_and_outputs_follow_the_states_and_inputs_set() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("hydraulic_servo"));
    let c = continuous_time_mode(&raw);
    let mut x = states(&raw, c);
    x[0] += 0.01; // 1 cm further out
    x[1] = 0.05;
    unsafe {
        assert_eq!(raw.lib.fmi3SetTime(c, 0.1), OK);
        assert_eq!(raw.lib.fmi3SetContinuousStates(c, x.as_ptr(), N), OK);
    }
    assert_eq!(raw.get_f64(c, "x_p"), x[0]);
    assert_eq!(raw.get_f64(c, "v_p"), 0.05);
    let r = raw.get_f64(c, "R");
    let theta = raw.get_f64(c, "theta");
    assert!(
        (theta - 0.01 / r).abs() < 1e-15,
        "theta = (x_p - x_p0)/R (eq. 25)"
    );
    assert_eq!(derivatives(&raw, c)[0], 0.05, "dx_p/dt = v_p (eq. 27)");
    // A valve command opens P->A: chamber 1 fills, its pressure rises.
    let dp1_closed = derivatives(&raw, c)[2];
    assert_eq!(raw.set_f64(c, "u", 5.0), OK);
    let dp1_open = derivatives(&raw, c)[2];
    assert!(dp1_open > dp1_closed, "{dp1_open} > {dp1_closed}");
    assert_eq!(
        raw.get_f64(c, "x_v"),
        5.0,
        "tau_v = 0: the spool follows u at once"
    );
    let mut z = [f64::NAN; NZ];
    assert_eq!(
        unsafe { raw.lib.fmi3GetEventIndicators(c, z.as_mut_ptr(), NZ) },
        OK
    );
    let stroke = raw.get_f64(c, "stroke");
    assert_eq!(z[0], x[0]);
    assert_eq!(z[1], stroke - x[0]);
    assert!(z[2] > 0.0 && z[3] > 0.0);
    unsafe { raw.lib.fmi3FreeInstance(c) };
}

#[test]
fn bad_lengths_non_finite_states_and_wrong_modes_are_refused() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("hydraulic_servo"));
    let c = continuous_time_mode(&raw);
    let before = states(&raw, c);
    unsafe {
        let mut x = [0.0; N];
        assert_eq!(raw.lib.fmi3GetContinuousStates(c, x.as_mut_ptr(), 3), ERROR);
        assert!(raw.captured.contains("3 states asked for, this FMU has 5"));
        raw.lib.fmi3FreeInstance(c);
        let c = continuous_time_mode(&raw);
        let mut bad = before;
        bad[2] = f64::NAN;
        assert_eq!(raw.lib.fmi3SetContinuousStates(c, bad.as_ptr(), N), DISCARD);
        assert!(raw.captured.contains("p1 = NaN is not a finite number"));
        assert_eq!(states(&raw, c), before, "the states are left as they were");
        // Co-Simulation and Event-Mode calls are not Continuous-Time Mode calls.
        let (mut a, mut b, mut d, mut t) = (false, false, false, 0.0);
        assert_eq!(
            raw.lib
                .fmi3DoStep(c, 0.0, 0.01, true, &mut a, &mut b, &mut d, &mut t),
            ERROR
        );
        assert!(raw.captured.contains("fmi3DoStep: illegal call sequence"));
        raw.lib.fmi3FreeInstance(c);
        let c = continuous_time_mode(&raw);
        assert_eq!(raw.lib.fmi3EnterEventMode(c), OK);
        assert_eq!(
            raw.lib.fmi3SetContinuousStates(c, before.as_ptr(), N),
            ERROR
        );
        assert!(
            raw.captured
                .contains("fmi3SetContinuousStates: illegal call sequence")
        );
        raw.lib.fmi3FreeInstance(c);
    }
}

#[test]
fn a_state_reset_at_the_vapour_bound_is_reported_at_the_event() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("hydraulic_servo"));
    let c = continuous_time_mode(&raw);
    let p_vap = raw.get_f64(c, "p_vap");
    let mut x = states(&raw, c);
    x[3] = p_vap - 1e3; // chamber 2 just below the vapour bound
    unsafe {
        assert_eq!(raw.lib.fmi3SetContinuousStates(c, x.as_ptr(), N), OK);
        let mut z = [0.0; NZ];
        assert_eq!(raw.lib.fmi3GetEventIndicators(c, z.as_mut_ptr(), NZ), OK);
        assert!(z[3] < 0.0, "the indicator has crossed");
        assert_eq!(raw.lib.fmi3EnterEventMode(c), OK);
        let (mut a, mut b, mut d, mut changed, mut f, mut t) = (true, true, true, false, true, 1.0);
        assert_eq!(
            raw.lib.fmi3UpdateDiscreteStates(
                c,
                &mut a,
                &mut b,
                &mut d,
                &mut changed,
                &mut f,
                &mut t
            ),
            OK
        );
        assert!(changed, "valuesOfContinuousStatesChanged");
        assert_eq!(raw.lib.fmi3EnterContinuousTimeMode(c), OK);
    }
    assert_eq!(
        states(&raw, c)[3],
        p_vap,
        "projected onto the bound as the CS integrator does"
    );
    unsafe { raw.lib.fmi3FreeInstance(c) };
}

#[test]
fn fmu_states_round_trip_in_model_exchange() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("hydraulic_servo"));
    let c = continuous_time_mode(&raw);
    let mut x = states(&raw, c);
    x[1] = 0.02;
    unsafe {
        raw.lib.fmi3SetTime(c, 0.5);
        raw.lib.fmi3SetContinuousStates(c, x.as_ptr(), N);
        let mut s = null_mut();
        assert_eq!(raw.lib.fmi3GetFMUState(c, &mut s), OK);
        let saved = derivatives(&raw, c);
        let mut y = x;
        y[1] = -0.3;
        raw.lib.fmi3SetContinuousStates(c, y.as_ptr(), N);
        assert_ne!(derivatives(&raw, c), saved);
        assert_eq!(raw.lib.fmi3SetFMUState(c, s), OK);
        assert_eq!(states(&raw, c), x);
        assert_eq!(derivatives(&raw, c), saved);
        raw.lib.fmi3FreeFMUState(c, &mut s);
        raw.lib.fmi3FreeInstance(c);
    }
}

#[test]
fn the_reduced_model_runs_in_the_same_state_slots() {
    let raw = Raw3::load(&devtools::paths::packed_fmu3("hydraulic_servo"));
    let c = instantiate_me(&raw);
    unsafe {
        // The selector `model` is an Int32, as FMI 2.0's Integer.
        let model = [raw.vr("model")];
        assert_eq!(
            raw.lib.fmi3SetInt32(c, model.as_ptr(), 1, [1].as_ptr(), 1),
            OK
        );
        assert_eq!(
            raw.lib
                .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            OK
        );
        assert_eq!(raw.lib.fmi3ExitInitializationMode(c), OK);
        let (mut a, mut b, mut d, mut e, mut f, mut t) = (true, true, true, true, true, 1.0);
        raw.lib
            .fmi3UpdateDiscreteStates(c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut t);
        assert_eq!(raw.lib.fmi3EnterContinuousTimeMode(c), OK);
    }
    let (r, j1, d1) = (
        raw.get_f64(c, "R"),
        raw.get_f64(c, "J1"),
        raw.get_f64(c, "D1"),
    );
    assert_eq!(raw.set_f64(c, "u", 2.0), OK);
    let dx = derivatives(&raw, c);
    // At rest at theta = 0: J1·θ̈ = u (eq. 32), seen at the piston as R·θ̈.
    assert!((dx[1] - r * 2.0 / j1).abs() < 1e-12, "{dx:?}");
    assert_eq!(&dx[2..], &[0.0, 0.0, 0.0], "pressures and spool are held");
    let mut x = states(&raw, c);
    x[1] = r * 0.5; // θ̇ = 0.5 rad/s
    unsafe { raw.lib.fmi3SetContinuousStates(c, x.as_ptr(), N) };
    assert!((raw.get_f64(c, "omega") - 0.5).abs() < 1e-15);
    let dx = derivatives(&raw, c);
    assert!((dx[1] - r * (2.0 - d1 * 0.5) / j1).abs() < 1e-12, "{dx:?}");
    unsafe { raw.lib.fmi3FreeInstance(c) };
}

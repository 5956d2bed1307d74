//! The controller's DoStep and ActivateModelPartition allocate nothing, in both standards: a
//! counting global allocator around calls into its exported C entry points (the same code the
//! cdylib exports, linked here as an rlib).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi_test_support::alloc::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// The controller set up to log its saturation warning, for the no-allocation tests of both
/// standards: a command limit of 1 mV against a 1 rad reference puts `u` at `u_max` from the first
/// sample, so the warning ("u has been at +-u_max ...") comes once, after more than 1 s of samples.
/// Each test registers its standard's logger with a [`Warnings`] as the environment.
mod saturation {
    use std::ffi::c_void;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// `u_max` and `theta_ref`, set to [`VALUES`] before initialization.
    pub const VALUE_REFERENCES: [u32; 2] = [tsmcspo::vr::u_max, tsmcspo::vr::theta_ref];
    pub const VALUES: [f64; 2] = [1e-3, 1.0];
    /// The default sample period `Ts`, and the samples run: 2 s, the warning's sample well inside.
    pub const TS: f64 = 0.002;
    pub const SAMPLES: usize = 1000;

    /// The warnings an instance's logger received, counted without allocating.
    #[derive(Default)]
    pub struct Warnings(AtomicUsize);

    impl Warnings {
        /// The instance environment to register with the logger.
        pub fn environment(&self) -> *mut c_void {
            self as *const Warnings as *mut c_void
        }

        /// For a logger: counts the message if it is a warning.
        ///
        /// # Safety
        /// `environment` is null or from [`Warnings::environment`] of a live `Warnings`.
        pub unsafe fn note(environment: *mut c_void, is_warning: bool) {
            // SAFETY: by the contract above.
            if let Some(w) = unsafe { (environment as *const Warnings).as_ref() }
                && is_warning
            {
                w.0.fetch_add(1, Ordering::SeqCst);
            }
        }

        pub fn count(&self) -> usize {
            self.0.load(Ordering::SeqCst)
        }
    }

    /// The set-up and the run of either standard: `set_limits` with [`VALUE_REFERENCES`] and
    /// [`VALUES`], `initialize`, then `sample(t)` at each of the [`SAMPLES`] sample times with
    /// the allocations counted; returns their count.
    pub fn allocations_while_saturated(
        set_limits: impl FnOnce(&[u32], &[f64]),
        initialize: impl FnOnce(),
        mut sample: impl FnMut(f64),
    ) -> usize {
        set_limits(&VALUE_REFERENCES, &VALUES);
        initialize();
        let (allocations, ()) = super::count_allocations(|| {
            for k in 0..SAMPLES {
                sample(TS * k as f64);
            }
        });
        allocations
    }
}

/// fmi2DoStep.
mod fmi2_do_step {
    use super::*;
    use fmi2::ffi::{FMI2_CO_SIMULATION, Fmi2CallbackFunctions, Fmi2Status};
    use std::ffi::CString;

    /// The counter is per thread: the harness's other threads cannot disturb it.
    #[test]
    fn do_step_allocates_nothing_for_any_law_and_reference() {
        // The counter does see allocations.
        let (seen, ()) = count_allocations(|| drop(std::hint::black_box(vec![1u8; 16])));
        assert_eq!(seen, 1);

        let callbacks = Fmi2CallbackFunctions::without_logger();
        let guid = CString::new(tsmcspo::GUID).unwrap();
        for controller in 1..=4 {
            for reference in 0..=1 {
                unsafe {
                    let c = tsmcspo::fmi2Instantiate(
                        c"a".as_ptr(),
                        FMI2_CO_SIMULATION,
                        guid.as_ptr(),
                        std::ptr::null(),
                        &callbacks,
                        0,
                        0,
                    );
                    assert!(!c.is_null());
                    let vr = [tsmcspo::vr::controller, tsmcspo::vr::reference];
                    let v = [controller, reference];
                    assert_eq!(
                        tsmcspo::fmi2SetInteger(c, vr.as_ptr(), 2, v.as_ptr()),
                        Fmi2Status::Ok
                    );
                    assert_eq!(tsmcspo::fmi2EnterInitializationMode(c), Fmi2Status::Ok);
                    assert_eq!(tsmcspo::fmi2ExitInitializationMode(c), Fmi2Status::Ok);
                    let inputs = [
                        tsmcspo::vr::theta,
                        tsmcspo::vr::omega,
                        tsmcspo::vr::theta_ref,
                    ];
                    let (allocations, ()) = count_allocations(|| {
                        // The next communication point is where the last step ended.
                        let mut t = 0.0_f64;
                        for k in 0..5000 {
                            let x = [0.01 * t.sin(), 0.01 * t.cos(), 0.02 * t];
                            assert_eq!(
                                tsmcspo::fmi2SetReal(c, inputs.as_ptr(), 3, x.as_ptr()),
                                Fmi2Status::Ok
                            );
                            // Steps of 0.7 Ts, Ts and 2.5 Ts: zero, one or several samples per step.
                            let h = [0.0014, 0.002, 0.005][k % 3];
                            // Some laws saturate here: the step that says so returns Warning.
                            let status = tsmcspo::fmi2DoStep(c, t, h, 1);
                            assert!(matches!(status, Fmi2Status::Ok | Fmi2Status::Warning));
                            t += h;
                        }
                    });
                    tsmcspo::fmi2FreeInstance(c);
                    assert_eq!(
                        allocations, 0,
                        "controller {controller}, reference {reference}"
                    );
                }
            }
        }
    }

    /// Counts the warnings of the instance whose environment is a `Warnings`; allocates nothing.
    unsafe extern "C" fn counting_logger(
        environment: *mut std::ffi::c_void,
        _name: *const std::ffi::c_char,
        status: Fmi2Status,
        _category: *const std::ffi::c_char,
        _message: *const std::ffi::c_char,
    ) {
        // SAFETY: the test registers this logger with `Warnings::environment` of a live `Warnings`.
        unsafe { saturation::Warnings::note(environment, status == Fmi2Status::Warning) };
    }

    /// With a logger registered and logging on, the saturation warning (u at u_max for over a
    /// second) reaches the master from inside fmi2DoStep, and still nothing is allocated.
    #[test]
    fn a_warning_logged_from_do_step_allocates_nothing() {
        type Variadic = unsafe extern "C" fn(
            *mut std::ffi::c_void,
            *const std::ffi::c_char,
            Fmi2Status,
            *const std::ffi::c_char,
            *const std::ffi::c_char,
            ...
        );
        type Fixed = unsafe extern "C" fn(
            *mut std::ffi::c_void,
            *const std::ffi::c_char,
            Fmi2Status,
            *const std::ffi::c_char,
            *const std::ffi::c_char,
        );
        let warnings = saturation::Warnings::default();
        let mut callbacks = Fmi2CallbackFunctions::without_logger();
        callbacks.component_environment = warnings.environment();
        // SAFETY (test): the FMU passes no variadic arguments (it escapes `%`), so a logger that
        // reads only the fixed ones is called soundly on the platforms we build for.
        callbacks.logger = Some(unsafe { std::mem::transmute::<Fixed, Variadic>(counting_logger) });
        let guid = CString::new(tsmcspo::GUID).unwrap();
        let mut returned_warning = 0;
        unsafe {
            let c = tsmcspo::fmi2Instantiate(
                c"a".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                1,
            );
            assert!(!c.is_null());
            let allocations = saturation::allocations_while_saturated(
                |vr, v| {
                    let status = tsmcspo::fmi2SetReal(c, vr.as_ptr(), vr.len(), v.as_ptr());
                    assert_eq!(status, Fmi2Status::Ok);
                },
                || {
                    assert_eq!(tsmcspo::fmi2EnterInitializationMode(c), Fmi2Status::Ok);
                    assert_eq!(tsmcspo::fmi2ExitInitializationMode(c), Fmi2Status::Ok);
                },
                |t| {
                    let status = tsmcspo::fmi2DoStep(c, t, saturation::TS, 1);
                    assert!(matches!(status, Fmi2Status::Ok | Fmi2Status::Warning));
                    returned_warning += usize::from(status == Fmi2Status::Warning);
                },
            );
            tsmcspo::fmi2FreeInstance(c);
            assert_eq!(warnings.count(), 1);
            // The step that logged the warning returned fmi2Warning, and only that one.
            assert_eq!(returned_warning, 1);
            assert_eq!(allocations, 0);
        }
    }
}

/// fmi3DoStep and fmi3ActivateModelPartition.
mod fmi3_do_step {
    use super::saturation::Warnings;
    use super::*;
    use fmi3::ffi::Fmi3Status;
    use fmi3::ffi::{Fmi3Instance, Fmi3InstanceEnvironment, Fmi3LogMessageCallback};
    use std::ffi::{CString, c_char};
    use std::ptr::{null, null_mut};
    const CLOCK: u32 = tsmcspo::variables::SCHEDULED_EXECUTION
        .clock
        .value_reference;

    /// An instance of the controller, Co-Simulation or Scheduled Execution (tsmcspo_clocked), with
    /// `logger` and its `environment`; logging is on when there is a logger (loggingOn, every
    /// category), as a master that wants the messages asks.
    fn instance(
        scheduled: bool,
        environment: Fmi3InstanceEnvironment,
        logger: Fmi3LogMessageCallback,
    ) -> Fmi3Instance {
        let logging_on = logger.is_some().into();
        let c = unsafe {
            if scheduled {
                let token =
                    CString::new(tsmcspo::fmi3_scheduled_description::INSTANTIATION_TOKEN).unwrap();
                tsmcspo::fmi3InstantiateScheduledExecution(
                    c"c".as_ptr(),
                    token.as_ptr(),
                    null(),
                    0,
                    logging_on,
                    environment,
                    logger,
                    None,
                    None,
                    None,
                )
            } else {
                let token = CString::new(tsmcspo::fmi3_description::INSTANTIATION_TOKEN).unwrap();
                tsmcspo::fmi3InstantiateCoSimulation(
                    c"c".as_ptr(),
                    token.as_ptr(),
                    null(),
                    0,
                    logging_on,
                    0,
                    0,
                    null(),
                    0,
                    environment,
                    logger,
                    None,
                )
            }
        };
        assert!(!c.is_null());
        c
    }

    /// Through Initialization Mode, starting at 0.
    fn initialize(c: Fmi3Instance) {
        unsafe {
            assert_eq!(
                tsmcspo::fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
                Fmi3Status::Ok
            );
            assert_eq!(tsmcspo::fmi3ExitInitializationMode(c), Fmi3Status::Ok);
        }
    }

    /// The counter is per thread: the harness's other threads cannot disturb it.
    #[test]
    fn fmi3_do_step_allocates_nothing_for_any_law() {
        let (seen, ()) = count_allocations(|| drop(std::hint::black_box(vec![1u8; 16])));
        assert_eq!(seen, 1, "the counter sees allocations");

        let inputs = [
            tsmcspo::vr::theta,
            tsmcspo::vr::omega,
            tsmcspo::vr::theta_ref,
        ];
        let laws = [tsmcspo::vr::controller, tsmcspo::vr::reference];
        for controller in 1..=4i32 {
            unsafe {
                let c = instance(false, null_mut(), None);
                let v = [controller, 1];
                assert_eq!(
                    tsmcspo::fmi3SetInt32(c, laws.as_ptr(), 2, v.as_ptr(), 2),
                    Fmi3Status::Ok
                );
                initialize(c);
                let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
                let mut u = [0.0];
                let mut time = 0.0f64;
                let (allocations, ()) = count_allocations(|| {
                    for k in 0..5000 {
                        let x = [0.01 * time.sin(), 0.01 * time.cos(), 0.02 * time];
                        assert_eq!(
                            tsmcspo::fmi3SetFloat64(c, inputs.as_ptr(), 3, x.as_ptr(), 3),
                            Fmi3Status::Ok
                        );
                        let h = [0.0014, 0.002, 0.005][k % 3];
                        let status =
                            tsmcspo::fmi3DoStep(c, time, h, 1, &mut e, &mut t, &mut r, &mut last);
                        // Some laws saturate here: the step that says so returns Warning.
                        assert!(matches!(status, Fmi3Status::Ok | Fmi3Status::Warning));
                        // Each step starts where the last one ended.
                        time = last;
                        let vr = [tsmcspo::vr::u];
                        assert_eq!(
                            tsmcspo::fmi3GetFloat64(c, vr.as_ptr(), 1, u.as_mut_ptr(), 1),
                            Fmi3Status::Ok
                        );
                    }
                });
                tsmcspo::fmi3FreeInstance(c);
                assert_eq!(allocations, 0, "controller {controller}");
            }
        }
    }

    /// The same for the Scheduled Execution FMU tsmcspo_clocked of the same binary: setting the
    /// inputs, fmi3ActivateModelPartition at every tick and reading u allocate nothing.
    #[test]
    fn fmi3_activate_model_partition_allocates_nothing_for_any_law() {
        let clock = CLOCK;
        let inputs = [
            tsmcspo::vr::theta,
            tsmcspo::vr::omega,
            tsmcspo::vr::theta_ref,
        ];
        let laws = [tsmcspo::vr::controller, tsmcspo::vr::reference];
        for controller in 1..=4i32 {
            unsafe {
                let c = instance(true, null_mut(), None);
                let v = [controller, 1];
                assert_eq!(
                    tsmcspo::fmi3SetInt32(c, laws.as_ptr(), 2, v.as_ptr(), 2),
                    Fmi3Status::Ok
                );
                initialize(c);
                let mut u = [0.0];
                let (allocations, ()) = count_allocations(|| {
                    for k in 0..5000 {
                        let time = 0.002 * k as f64;
                        let x = [0.01 * time.sin(), 0.01 * time.cos(), 0.02 * time];
                        assert_eq!(
                            tsmcspo::fmi3SetFloat64(c, inputs.as_ptr(), 3, x.as_ptr(), 3),
                            Fmi3Status::Ok
                        );
                        assert_eq!(
                            tsmcspo::fmi3ActivateModelPartition(c, clock, time),
                            Fmi3Status::Ok
                        );
                        let vr = [tsmcspo::vr::u];
                        assert_eq!(
                            tsmcspo::fmi3GetFloat64(c, vr.as_ptr(), 1, u.as_mut_ptr(), 1),
                            Fmi3Status::Ok
                        );
                    }
                });
                tsmcspo::fmi3FreeInstance(c);
                assert_eq!(allocations, 0, "controller {controller}");
                assert!(
                    u[0].is_finite() && u[0] != 0.0,
                    "the ticks ran: u = {}",
                    u[0]
                );
            }
        }
    }

    /// Counts the warnings of the instance whose environment is a `Warnings`; allocates nothing.
    unsafe extern "C" fn counting_logger(
        environment: Fmi3InstanceEnvironment,
        status: Fmi3Status,
        _category: *const c_char,
        _message: *const c_char,
    ) {
        // SAFETY: the tests register this logger with `Warnings::environment` of a live `Warnings`.
        unsafe { Warnings::note(environment, status == Fmi3Status::Warning) };
    }

    /// With a logger registered, the saturation warning reaches the importer from inside
    /// fmi3DoStep and from inside fmi3ActivateModelPartition, once, and still nothing is allocated.
    #[test]
    fn a_warning_logged_from_a_step_or_an_activation_allocates_nothing() {
        for scheduled in [false, true] {
            let warnings = Warnings::default();
            let logger: Fmi3LogMessageCallback = Some(counting_logger);
            let c = instance(scheduled, warnings.environment(), logger);
            let mut returned_warning = 0;
            unsafe {
                let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
                let allocations = saturation::allocations_while_saturated(
                    |vr, v| {
                        let (n, m) = (vr.len(), v.len());
                        let status = tsmcspo::fmi3SetFloat64(c, vr.as_ptr(), n, v.as_ptr(), m);
                        assert_eq!(status, Fmi3Status::Ok);
                    },
                    || initialize(c),
                    |time| {
                        let status = if scheduled {
                            tsmcspo::fmi3ActivateModelPartition(c, CLOCK, time)
                        } else {
                            let h = saturation::TS;
                            tsmcspo::fmi3DoStep(c, time, h, 1, &mut e, &mut t, &mut r, &mut last)
                        };
                        let ok = matches!(status, Fmi3Status::Ok | Fmi3Status::Warning);
                        assert!(ok, "sample at {time} s: {status:?}");
                        returned_warning += usize::from(status == Fmi3Status::Warning);
                    },
                );
                tsmcspo::fmi3FreeInstance(c);
                let what = if scheduled { "activation" } else { "step" };
                assert_eq!(warnings.count(), 1, "{what}");
                // The call that logged the warning returned fmi3Warning, and only that one.
                assert_eq!(returned_warning, 1, "{what}");
                assert_eq!(allocations, 0, "{what}");
            }
        }
    }
}

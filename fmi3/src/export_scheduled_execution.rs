//! The Scheduled Execution entry points of `export_fmi3!`: those of a model with a Scheduled
//! Execution FMU (`scheduled_execution`), and the refusals of a model without one.

/// The Scheduled Execution entry points of a model without a Scheduled Execution FMU: they
/// refuse, with the reason (used by `export_fmi3!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_without_scheduled_execution {
    ($model:ty) => {
        mod fmi3_scheduled_execution_exports {
            use super::*;
            use $crate::ffi::*;
            use $crate::instance as i;

            type M = $model;

            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                _name: Fmi3String,
                _token: Fmi3String,
                _resources: Fmi3String,
                _visible: Fmi3BooleanIn,
                _logging_on: Fmi3BooleanIn,
                environment: Fmi3InstanceEnvironment,
                log_message: Fmi3LogMessageCallback,
                _clock_update: Fmi3ClockUpdateCallback,
                _lock: Fmi3LockPreemptionCallback,
                _unlock: Fmi3UnlockPreemptionCallback,
            ) -> Fmi3Instance {
                i::instantiate_refused::<M>(
                    "fmi3InstantiateScheduledExecution",
                    "Scheduled Execution",
                    environment,
                    log_message,
                )
            }

            const NO_CLOCKS: &str = "this FMU has no clocks and no structural parameters";

            $crate::__fmi3_no_variables!(M, fmi3GetClock, Clock, false, _v: *mut Fmi3Clock);
            $crate::__fmi3_no_variables!(M, fmi3SetClock, Clock, true, _v: *const Fmi3BooleanIn);

            $crate::__fmi3_unsupported!(M, fmi3GetIntervalDecimal, NO_CLOCKS, _vr: *const Fmi3ValueReference, _nvr: usize, _i: *mut f64, _q: *mut Fmi3IntervalQualifier);
            $crate::__fmi3_unsupported!(M, fmi3GetIntervalFraction, NO_CLOCKS, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut u64, _r: *mut u64, _q: *mut Fmi3IntervalQualifier);
            $crate::__fmi3_unsupported!(M, fmi3GetShiftDecimal, NO_CLOCKS, _vr: *const Fmi3ValueReference, _nvr: usize, _s: *mut f64);
            $crate::__fmi3_unsupported!(M, fmi3GetShiftFraction, NO_CLOCKS, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut u64, _r: *mut u64);
            $crate::__fmi3_unsupported!(M, fmi3SetIntervalDecimal, NO_CLOCKS, _vr: *const Fmi3ValueReference, _nvr: usize, _i: *const f64);
            $crate::__fmi3_unsupported!(M, fmi3SetIntervalFraction, NO_CLOCKS, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const u64, _r: *const u64);
            $crate::__fmi3_unsupported!(M, fmi3SetShiftDecimal, NO_CLOCKS, _vr: *const Fmi3ValueReference, _nvr: usize, _s: *const f64);
            $crate::__fmi3_unsupported!(M, fmi3SetShiftFraction, NO_CLOCKS, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const u64, _r: *const u64);
            $crate::__fmi3_unsupported!(M, fmi3ActivateModelPartition, NO_CLOCKS, _clock: Fmi3ValueReference, _t: f64);
        }
        pub use fmi3_scheduled_execution_exports::*;
    };
}

/// A clock function that refuses with its reason (used by `__fmi3_scheduled_execution!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_clock_refused {
    ($m:ty, $name:ident, $body:ident, $($arg:ident: $ty:ty),*) => {
        /// # Safety
        /// As the FMI 3.0 standard specifies.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: $crate::ffi::Fmi3Instance,
            vr: *const $crate::ffi::Fmi3ValueReference,
            nvr: usize,
            $($arg: $ty),*
        ) -> $crate::ffi::Fmi3Status {
            $(let _ = $arg;)*
            // SAFETY: the importer's arguments, passed on as the standard specifies them.
            unsafe { $crate::scheduled_execution::$body::<$m>(c, stringify!($name), vr, nvr) }
        }
    };
}

/// The Scheduled Execution entry points of a `ScheduledModel` (used by
/// `export_fmi3!(Model, TOKEN, scheduled_execution = SE_TOKEN)`). A Co-Simulation instance of
/// the same binary refuses the clock functions itself.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_scheduled_execution {
    ($model:ty) => {
        mod fmi3_scheduled_execution_exports {
            use super::*;
            use $crate::ffi::*;
            use $crate::scheduled_execution as se;

            type M = $model;

            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                visible: Fmi3BooleanIn,
                logging_on: Fmi3BooleanIn,
                environment: Fmi3InstanceEnvironment,
                log_message: Fmi3LogMessageCallback,
                clock_update: Fmi3ClockUpdateCallback,
                lock: Fmi3LockPreemptionCallback,
                unlock: Fmi3UnlockPreemptionCallback,
            ) -> Fmi3Instance {
                // SAFETY: the importer's arguments, passed on as the standard specifies them.
                unsafe {
                    se::instantiate_scheduled_execution::<M>(
                        name,
                        token,
                        resources,
                        visible,
                        logging_on,
                        environment,
                        log_message,
                        clock_update,
                        lock,
                        unlock,
                    )
                }
            }
            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                c: Fmi3Instance,
                clock: Fmi3ValueReference,
                activation_time: f64,
            ) -> Fmi3Status {
                // SAFETY: the importer's arguments, passed on as the standard specifies them.
                unsafe { se::activate_model_partition::<M>(c, clock, activation_time) }
            }
            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                intervals: *mut f64,
                qualifiers: *mut Fmi3IntervalQualifier,
            ) -> Fmi3Status {
                // SAFETY: the importer's arguments, passed on as the standard specifies them.
                unsafe { se::get_interval_decimal::<M>(c, vr, nvr, intervals, qualifiers) }
            }
            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                shifts: *mut f64,
            ) -> Fmi3Status {
                // SAFETY: the importer's arguments, passed on as the standard specifies them.
                unsafe { se::get_shift_decimal::<M>(c, vr, nvr, shifts) }
            }
            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetClock(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _values: *mut Fmi3Clock,
            ) -> Fmi3Status {
                // SAFETY: the importer's arguments, passed on as the standard specifies them.
                unsafe { se::clock_value_refused::<M>(c, "fmi3GetClock", false, vr, nvr) }
            }
            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetClock(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _values: *const Fmi3BooleanIn,
            ) -> Fmi3Status {
                // SAFETY: the importer's arguments, passed on as the standard specifies them.
                unsafe { se::clock_value_refused::<M>(c, "fmi3SetClock", true, vr, nvr) }
            }
            $crate::__fmi3_clock_refused!(M, fmi3GetIntervalFraction, fraction_refused, _counters: *mut u64, _r: *mut u64, _q: *mut Fmi3IntervalQualifier);
            $crate::__fmi3_clock_refused!(M, fmi3GetShiftFraction, fraction_refused, _counters: *mut u64, _r: *mut u64);
            $crate::__fmi3_clock_refused!(M, fmi3SetIntervalDecimal, set_refused, _i: *const f64);
            $crate::__fmi3_clock_refused!(M, fmi3SetIntervalFraction, set_refused, _counters: *const u64, _r: *const u64);
            $crate::__fmi3_clock_refused!(M, fmi3SetShiftDecimal, set_refused, _s: *const f64);
            $crate::__fmi3_clock_refused!(M, fmi3SetShiftFraction, set_refused, _counters: *const u64, _r: *const u64);
        }
        pub use fmi3_scheduled_execution_exports::*;
    };
}

//! `export_fmi3!(Model, TOKEN)`: every C entry point of the FMI 3.0 API for one model. Invoke
//! it once, in the FMU's crate root, beside `fmi2::export_fmi2!`. The bodies live in
//! `instance`; these are thin, un-prefixed `extern "C"` shims with the standard's signatures,
//! so the shared library exports exactly the standard's symbols. The functions of interfaces
//! and capabilities the FMU does not have (Model Exchange, Scheduled Execution, clocks,
//! derivatives, event mode) are exported too, as the standard requires, and refuse with a
//! message.

#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty, $token:expr) => {
        $crate::__fmi3_common!($model, $token);
        $crate::__fmi3_without_model_exchange!($model);
        $crate::__fmi3_without_scheduled_execution!($model);
    };
    ($model:ty, $token:expr, model_exchange) => {
        $crate::__fmi3_common!($model, $token);
        $crate::__fmi3_model_exchange!($model);
        $crate::__fmi3_without_scheduled_execution!($model);
    };
    // The model's Scheduled Execution FMU (`scheduled_execution`), a separate FMU with its own
    // token, served by the same binary.
    ($model:ty, $token:expr, scheduled_execution = $se_token:expr) => {
        $crate::__fmi3_common!($model, $token, Some($se_token));
        $crate::__fmi3_without_model_exchange!($model);
        $crate::__fmi3_scheduled_execution!($model);
    };
}

/// The entry points every FMI 3.0 FMU of this layer has (used by `export_fmi3!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_common {
    ($model:ty, $token:expr) => {
        $crate::__fmi3_common!($model, $token, None);
    };
    ($model:ty, $token:expr, $se_token:expr) => {
        impl $crate::Fmi3Model for $model {
            const INSTANTIATION_TOKEN: &'static str = $token;
            const SCHEDULED_EXECUTION_TOKEN: Option<&'static str> = $se_token;
        }

        mod fmi3_exports {
            use super::*;
            use core::ffi::c_char;
            use $crate::ffi::*;
            use $crate::instance as i;

            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                i::get_version()
            }
            $crate::__fmi3_forward!(M, fmi3SetDebugLogging => set_debug_logging(
                c: Fmi3Instance, on: Fmi3BooleanIn, n: usize, categories: *const Fmi3String,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, fmi3InstantiateCoSimulation => instantiate_co_simulation(
                name: Fmi3String, token: Fmi3String, resources: Fmi3String, visible: Fmi3BooleanIn,
                logging_on: Fmi3BooleanIn, event_mode_used: Fmi3BooleanIn,
                early_return_allowed: Fmi3BooleanIn, required: *const Fmi3ValueReference,
                n_required: usize, environment: Fmi3InstanceEnvironment,
                log_message: Fmi3LogMessageCallback,
                intermediate_update: Fmi3IntermediateUpdateCallback,
            ) -> Fmi3Instance);
            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(c: Fmi3Instance) {
                // SAFETY: the importer's instance, passed on as the standard specifies it.
                unsafe { i::free_instance::<M>(c) }
            }
            $crate::__fmi3_forward!(M, fmi3EnterInitializationMode => enter_initialization_mode(
                c: Fmi3Instance, tolerance_defined: Fmi3BooleanIn, tolerance: f64, start_time: f64,
                stop_time_defined: Fmi3BooleanIn, stop_time: f64,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, core fmi3ExitInitializationMode => exit_initialization_mode[
                INITIALIZATION_MODE
            ](c: Fmi3Instance) -> Fmi3Status);
            $crate::__fmi3_forward!(M, core fmi3Terminate => terminate[TERMINATE](
                c: Fmi3Instance,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, core fmi3Reset => reset[ANY](c: Fmi3Instance) -> Fmi3Status);

            // Float64 values include `time`; enumerations are Int64, and a value beyond 32 bits
            // is refused by name; a set is refused or written as a whole.
            $crate::__fmi3_forward!(M, values fmi3GetFloat64 => get::<Float64>[GET], *mut f64);
            $crate::__fmi3_forward!(M, values fmi3GetInt32 => get::<Int32>[GET], *mut i32);
            $crate::__fmi3_forward!(M, values fmi3GetInt64 => get::<Int64>[GET], *mut i64);
            $crate::__fmi3_forward!(M, values fmi3GetBoolean => get::<Boolean>[GET], *mut Fmi3Boolean);
            $crate::__fmi3_forward!(M, values fmi3SetFloat64 => set::<Float64>[SET], *const f64);
            $crate::__fmi3_forward!(M, values fmi3SetInt32 => set::<Int32>[SET], *const i32);
            $crate::__fmi3_forward!(M, values fmi3SetInt64 => set::<Int64>[SET], *const i64);
            $crate::__fmi3_forward!(M, values fmi3SetBoolean => set::<Boolean>[SET], *const Fmi3BooleanIn);

            $crate::__fmi3_no_variables!(M, fmi3GetFloat32, Float32, false, _v: *mut f32, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3GetInt8, Int8, false, _v: *mut i8, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3GetUInt8, UInt8, false, _v: *mut u8, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3GetInt16, Int16, false, _v: *mut i16, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3GetUInt16, UInt16, false, _v: *mut u16, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3GetUInt32, UInt32, false, _v: *mut u32, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3GetUInt64, UInt64, false, _v: *mut u64, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3GetString, String, false, _v: *mut Fmi3String, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3GetBinary, Binary, false, _sizes: *mut usize, _v: *mut Fmi3Binary, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3SetFloat32, Float32, true, _v: *const f32, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3SetInt8, Int8, true, _v: *const i8, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3SetUInt8, UInt8, true, _v: *const u8, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3SetInt16, Int16, true, _v: *const i16, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3SetUInt16, UInt16, true, _v: *const u16, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3SetUInt32, UInt32, true, _v: *const u32, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3SetUInt64, UInt64, true, _v: *const u64, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3SetString, String, true, _v: *const Fmi3String, _n: usize);
            $crate::__fmi3_no_variables!(M, fmi3SetBinary, Binary, true, _sizes: *const usize, _v: *const Fmi3Binary, _n: usize);

            // Every FMU-state function is allowed in every state but Fatal.
            $crate::__fmi3_forward!(M, core fmi3GetFMUState => fmu_state::get[ANY](
                c: Fmi3Instance, state: *mut Fmi3FmuState,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, core fmi3SetFMUState => fmu_state::set[ANY](
                c: Fmi3Instance, state: Fmi3FmuState,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, core fmi3FreeFMUState => fmu_state::free[ANY](
                c: Fmi3Instance, state: *mut Fmi3FmuState,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, core fmi3SerializedFMUStateSize => fmu_state::serialized_size[ANY](
                c: Fmi3Instance, state: Fmi3FmuState, size: *mut usize,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, core fmi3SerializeFMUState => fmu_state::serialize[ANY](
                c: Fmi3Instance, state: Fmi3FmuState, buffer: *mut Fmi3Byte, size: usize,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, core fmi3DeserializeFMUState => fmu_state::deserialize[ANY](
                c: Fmi3Instance, buffer: *const Fmi3Byte, size: usize, state: *mut Fmi3FmuState,
            ) -> Fmi3Status);

            $crate::__fmi3_forward!(M, fmi3DoStep => do_step(
                c: Fmi3Instance, t: f64, h: f64, no_set_prior: Fmi3BooleanIn,
                event_handling_needed: *mut Fmi3Boolean, terminate_simulation: *mut Fmi3Boolean,
                early_return: *mut Fmi3Boolean, last_successful_time: *mut f64,
            ) -> Fmi3Status);

            use $crate::capabilities::refusals;
            const NO_CLOCKS: &str = "this FMU has no structural parameters (and its Co-Simulation and Model Exchange interfaces no clocks)";

            $crate::__fmi3_unsupported!(M, fmi3GetNumberOfVariableDependencies, &refusals::dependencies(), _vr: Fmi3ValueReference, _n: *mut usize);
            $crate::__fmi3_unsupported!(M, fmi3GetVariableDependencies, &refusals::dependencies(), _vr: Fmi3ValueReference, _e: *mut usize, _i: *mut Fmi3ValueReference, _ei: *mut usize, _k: *mut Fmi3DependencyKind, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetDirectionalDerivative, &refusals::derivatives(), _u: *const Fmi3ValueReference, _nu: usize, _k: *const Fmi3ValueReference, _nk: usize, _s: *const f64, _ns: usize, _o: *mut f64, _no: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetAdjointDerivative, &refusals::derivatives(), _u: *const Fmi3ValueReference, _nu: usize, _k: *const Fmi3ValueReference, _nk: usize, _s: *const f64, _ns: usize, _o: *mut f64, _no: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetOutputDerivatives, &refusals::output_derivatives(), _vr: *const Fmi3ValueReference, _nvr: usize, _orders: *const i32, _v: *mut f64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3EnterConfigurationMode, NO_CLOCKS);
            $crate::__fmi3_unsupported!(M, fmi3ExitConfigurationMode, NO_CLOCKS);
            $crate::__fmi3_unsupported!(M, fmi3EnterStepMode, &refusals::event_mode());
            $crate::__fmi3_unsupported!(M, fmi3EvaluateDiscreteStates, &refusals::event_mode());
        }
        pub use fmi3_exports::*;
    };
}

/// An entry point that hands its arguments to the generic body of the same name in `instance`
/// (used by `export_fmi3!`): one line per function instead of a hand-written shim each.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_forward {
    // A body of the core (`fmi_core::instance`), with the states of `mask` it is allowed in.
    ($m:ty, core $name:ident => $($body:ident)::+[$allowed:ident]($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty) => {
        $crate::__core::forward!($name => $crate::__core::instance::$($body)::+::<$crate::instance::Fmi3, $m>[
            $crate::instance::mask::$allowed
        ], ($($arg: $ty),*) -> $ret);
    };
    // The Model Exchange arrays of the core: an instance, the array, its length.
    ($m:ty, array $name:ident => $body:ident[$allowed:ident], $values:ty) => {
        $crate::__fmi3_forward!($m, core $name => model_exchange::$body[$allowed](
            c: $crate::ffi::Fmi3Instance,
            values: $values,
            n: usize,
        ) -> $crate::ffi::Fmi3Status);
    };
    // fmi3Get/Set<Type>: the core's body for the type, with the same five arguments, `values`
    // of the type's C pointer.
    ($m:ty, values $name:ident => $direction:ident::<$t:ident>[$allowed:ident], $values:ty) => {
        /// # Safety
        /// As the FMI 3.0 standard specifies.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: $crate::ffi::Fmi3Instance,
            vr: *const $crate::ffi::Fmi3ValueReference,
            nvr: usize,
            values: $values,
            n_values: usize,
        ) -> $crate::ffi::Fmi3Status {
            // SAFETY: the importer's arguments, passed on as the standard specifies them.
            unsafe {
                $crate::__core::instance::values::$direction::<
                    $crate::instance::Fmi3,
                    $m,
                    $crate::instance::$t,
                >(c, $crate::instance::mask::$allowed, vr, nvr, values, n_values)
            }
        }
    };
    ($m:ty, $name:ident => $body:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty) => {
        $crate::__core::forward!($name => $crate::instance::$body::<$m>, ($($arg: $ty),*) -> $ret);
    };
}

/// A get or set function of a type without variables in the FMU (used by `export_fmi3!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_variables {
    ($m:ty, $name:ident, $access:ident, $setter:expr, $($arg:ident: $ty:ty),*) => {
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
            // SAFETY: the importer's instance and value references, passed on as the standard
            // specifies them.
            unsafe {
                $crate::instance::no_variables_of_type::<$m>(
                    c,
                    stringify!($name),
                    $crate::instance::Access::$access,
                    $setter,
                    vr,
                    nvr,
                )
            }
        }
    };
}

/// A function of a capability the FMU declares absent (used by `export_fmi3!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($m:ty, $name:ident, $why:expr $(, $arg:ident: $ty:ty)*) => {
        /// # Safety
        /// As the FMI 3.0 standard specifies.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: $crate::ffi::Fmi3Instance
            $(, $arg: $ty)*
        ) -> $crate::ffi::Fmi3Status {
            $(let _ = $arg;)*
            // SAFETY: the importer's instance, passed on as the standard specifies it.
            unsafe { $crate::instance::unsupported::<$m>(c, stringify!($name), $why) }
        }
    };
}

/// The Model Exchange entry points of a Co-Simulation-only FMU: they refuse, with the reason
/// (used by `export_fmi3!`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_without_model_exchange {
    ($model:ty) => {
        mod fmi3_model_exchange_exports {
            use super::*;
            use $crate::ffi::*;
            use $crate::instance as i;

            type M = $model;

            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                _name: Fmi3String,
                _token: Fmi3String,
                _resources: Fmi3String,
                _visible: Fmi3BooleanIn,
                _logging_on: Fmi3BooleanIn,
                environment: Fmi3InstanceEnvironment,
                log_message: Fmi3LogMessageCallback,
            ) -> Fmi3Instance {
                i::instantiate_refused::<M>(
                    "fmi3InstantiateModelExchange",
                    "Model Exchange",
                    environment,
                    log_message,
                )
            }
            use $crate::capabilities::refusals;
            const NO_MODEL_EXCHANGE: &str = "this is a Co-Simulation instance (no Model Exchange in FMI 3.0)";

            $crate::__fmi3_unsupported!(M, fmi3EnterEventMode, &refusals::event_mode());
            $crate::__fmi3_unsupported!(M, fmi3UpdateDiscreteStates, &refusals::event_mode(), _a: *mut Fmi3Boolean, _b: *mut Fmi3Boolean, _c_changed: *mut Fmi3Boolean, _d: *mut Fmi3Boolean, _e: *mut Fmi3Boolean, _t: *mut f64);
            $crate::__fmi3_unsupported!(M, fmi3EnterContinuousTimeMode, NO_MODEL_EXCHANGE);
            $crate::__fmi3_unsupported!(M, fmi3CompletedIntegratorStep, NO_MODEL_EXCHANGE, _no_set: Fmi3BooleanIn, _e: *mut Fmi3Boolean, _t: *mut Fmi3Boolean);
            $crate::__fmi3_unsupported!(M, fmi3SetTime, NO_MODEL_EXCHANGE, _time: f64);
            $crate::__fmi3_unsupported!(M, fmi3SetContinuousStates, NO_MODEL_EXCHANGE, _x: *const f64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetContinuousStateDerivatives, NO_MODEL_EXCHANGE, _dx: *mut f64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetEventIndicators, NO_MODEL_EXCHANGE, _z: *mut f64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetContinuousStates, NO_MODEL_EXCHANGE, _x: *mut f64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetNominalsOfContinuousStates, NO_MODEL_EXCHANGE, _x: *mut f64, _n: usize);
            $crate::__fmi3_unsupported!(M, fmi3GetNumberOfEventIndicators, NO_MODEL_EXCHANGE, _n: *mut usize);
            $crate::__fmi3_unsupported!(M, fmi3GetNumberOfContinuousStates, NO_MODEL_EXCHANGE, _n: *mut usize);
        }
        pub use fmi3_model_exchange_exports::*;
    };
}

/// The Model Exchange entry points of an FMU whose model is a `ContinuousModel` (used by
/// `export_fmi3!(Model, TOKEN, model_exchange)`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_model_exchange {
    ($model:ty) => {
        mod fmi3_model_exchange_exports {
            use super::*;
            use $crate::ffi::*;
            use $crate::instance as i;
            use $crate::model_exchange::ContinuousModel;

            type M = $model;

            $crate::__fmi3_forward!(M, fmi3InstantiateModelExchange => instantiate_model_exchange(
                name: Fmi3String, token: Fmi3String, resources: Fmi3String, visible: Fmi3BooleanIn,
                logging_on: Fmi3BooleanIn, environment: Fmi3InstanceEnvironment,
                log_message: Fmi3LogMessageCallback,
            ) -> Fmi3Instance);
            $crate::__fmi3_forward!(M, core fmi3EnterEventMode => model_exchange::enter_event_mode[
                CONTINUOUS_TIME_MODE
            ](c: Fmi3Instance) -> Fmi3Status);
            $crate::__fmi3_forward!(M, fmi3UpdateDiscreteStates => update_discrete_states(
                c: Fmi3Instance, need_update: *mut Fmi3Boolean, terminate: *mut Fmi3Boolean,
                nominals_changed: *mut Fmi3Boolean, values_changed: *mut Fmi3Boolean,
                next_defined: *mut Fmi3Boolean, next_time: *mut f64,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, core fmi3EnterContinuousTimeMode => model_exchange::enter_continuous_time_mode[
                EVENT_MODE
            ](c: Fmi3Instance) -> Fmi3Status);
            $crate::__fmi3_forward!(M, fmi3CompletedIntegratorStep => completed_integrator_step(
                c: Fmi3Instance, no_set_prior: Fmi3BooleanIn, enter_event_mode: *mut Fmi3Boolean,
                terminate: *mut Fmi3Boolean,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, core fmi3SetTime => model_exchange::set_time[SET_TIME](
                c: Fmi3Instance, time: f64,
            ) -> Fmi3Status);
            $crate::__fmi3_forward!(M, array fmi3SetContinuousStates => set_continuous_states[CONTINUOUS_TIME_MODE], *const f64);
            $crate::__fmi3_forward!(M, array fmi3GetContinuousStateDerivatives => get_derivatives[GET_CONTINUOUS], *mut f64);
            $crate::__fmi3_forward!(M, array fmi3GetEventIndicators => get_event_indicators[GET_CONTINUOUS], *mut f64);
            $crate::__fmi3_forward!(M, array fmi3GetContinuousStates => get_continuous_states[GET_CONTINUOUS], *mut f64);
            $crate::__fmi3_forward!(M, array fmi3GetNominalsOfContinuousStates => get_nominals_of_continuous_states[GET_NOMINALS], *mut f64);
            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                c: Fmi3Instance,
                n: *mut usize,
            ) -> Fmi3Status {
                let count = <M as ContinuousModel>::MODEL_EXCHANGE
                    .event_indicators
                    .len();
                // SAFETY: the importer's arguments, passed on as the standard specifies them.
                unsafe { i::get_number_of::<M>(c, "fmi3GetNumberOfEventIndicators", n, count) }
            }
            /// # Safety
            /// As the FMI 3.0 standard specifies.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                c: Fmi3Instance,
                n: *mut usize,
            ) -> Fmi3Status {
                let count = <M as ContinuousModel>::MODEL_EXCHANGE.states.len();
                // SAFETY: the importer's arguments, passed on as the standard specifies them.
                unsafe { i::get_number_of::<M>(c, "fmi3GetNumberOfContinuousStates", n, count) }
            }
        }
        pub use fmi3_model_exchange_exports::*;
    };
}

//! `export_fmi2!(Model)`: the 34 C entry points of the FMI 2.0 Co-Simulation API for one model;
//! `export_fmi2!(Model, model_exchange)` adds the 10 of Model Exchange for a `ContinuousModel`
//! (and lets fmi2Instantiate accept fmi2ModelExchange). Invoke it once, in the FMU's crate root.
//! Each entry point is one forward (`fmi_core::forward!`) to its body in `instance` or in the
//! core (with the states it is allowed in), with the standard's name and signature, so the
//! cdylib exports exactly the standard's symbols.

#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::__fmi2_co_simulation!($model, instantiate);
    };
    ($model:ty, model_exchange) => {
        $crate::__fmi2_co_simulation!($model, instantiate_model_exchange);
        $crate::__fmi2_model_exchange!($model);
    };
}

/// The entry points every FMI 2.0 FMU exports; `$instantiate` is the body of fmi2Instantiate.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_co_simulation {
    ($model:ty, $instantiate:ident) => {
        mod fmi2_exports {
            use super::*;
            use core::ffi::c_char;
            use $crate::__core::forward;
            use $crate::__core::instance::{self as lifecycle, fmu_state};
            use $crate::ffi::*;
            use $crate::instance::{self as i, Fmi2, mask};

            type M = $model;
            type C = Fmi2Component;
            type Vr = *const Fmi2ValueReference;
            type S = Fmi2Status;

            forward!(safe fmi2GetTypesPlatform => i::get_types_platform, () -> *const c_char);
            forward!(safe fmi2GetVersion => i::get_version, () -> *const c_char);
            forward!(fmi2SetDebugLogging => i::set_debug_logging::<M>, (c: C, on: Fmi2Boolean, n: usize, categories: *const Fmi2String) -> S);
            forward!(fmi2Instantiate => i::$instantiate::<M>, (name: Fmi2String, fmu_type: Fmi2Type, guid: Fmi2String, resources: Fmi2String, functions: *const Fmi2CallbackFunctions, visible: Fmi2Boolean, logging_on: Fmi2Boolean) -> C);
            forward!(fmi2FreeInstance => i::free_instance::<M>, (c: C));
            forward!(fmi2SetupExperiment => i::setup_experiment::<M>, (c: C, tol_defined: Fmi2Boolean, tol: f64, start: f64, stop_defined: Fmi2Boolean, stop: f64) -> S);
            forward!(fmi2EnterInitializationMode => lifecycle::enter_initialization_mode::<Fmi2, M>[mask::INSTANTIATED], (c: C) -> S);
            forward!(fmi2ExitInitializationMode => lifecycle::exit_initialization_mode::<Fmi2, M>[mask::INITIALIZATION_MODE], (c: C) -> S);
            forward!(fmi2Terminate => lifecycle::terminate::<Fmi2, M>[mask::TERMINATE], (c: C) -> S);
            forward!(fmi2Reset => lifecycle::reset::<Fmi2, M>[mask::FREE_INSTANCE], (c: C) -> S);
            forward!(fmi2GetReal => i::get::<M, i::Real>, (c: C, vr: Vr, nvr: usize, value: *mut f64) -> S);
            forward!(fmi2GetInteger => i::get::<M, i::Integer>, (c: C, vr: Vr, nvr: usize, value: *mut Fmi2Integer) -> S);
            forward!(fmi2GetBoolean => i::get::<M, i::Boolean>, (c: C, vr: Vr, nvr: usize, value: *mut Fmi2Boolean) -> S);
            forward!(fmi2GetString => i::get_string::<M>, (c: C, vr: Vr, nvr: usize, value: *mut Fmi2String) -> S);
            forward!(fmi2SetReal => i::set::<M, i::Real>, (c: C, vr: Vr, nvr: usize, value: *const f64) -> S);
            forward!(fmi2SetInteger => i::set::<M, i::Integer>, (c: C, vr: Vr, nvr: usize, value: *const Fmi2Integer) -> S);
            forward!(fmi2SetBoolean => i::set::<M, i::Boolean>, (c: C, vr: Vr, nvr: usize, value: *const Fmi2Boolean) -> S);
            forward!(fmi2SetString => i::set_string::<M>, (c: C, vr: Vr, nvr: usize, value: *const Fmi2String) -> S);
            forward!(fmi2GetFMUstate => fmu_state::get::<Fmi2, M>[mask::FREE_INSTANCE], (c: C, state: *mut Fmi2FmuState) -> S);
            forward!(fmi2SetFMUstate => fmu_state::set::<Fmi2, M>[mask::FREE_INSTANCE], (c: C, state: Fmi2FmuState) -> S);
            forward!(fmi2FreeFMUstate => fmu_state::free::<Fmi2, M>[mask::ANY], (c: C, state: *mut Fmi2FmuState) -> S);
            forward!(fmi2SerializedFMUstateSize => fmu_state::serialized_size::<Fmi2, M>[mask::FREE_INSTANCE], (c: C, state: Fmi2FmuState, size: *mut usize) -> S);
            forward!(fmi2SerializeFMUstate => fmu_state::serialize::<Fmi2, M>[mask::FREE_INSTANCE], (c: C, state: Fmi2FmuState, buffer: *mut Fmi2Byte, size: usize) -> S);
            forward!(fmi2DeSerializeFMUstate => fmu_state::deserialize::<Fmi2, M>[mask::FREE_INSTANCE], (c: C, buffer: *const Fmi2Byte, size: usize, state: *mut Fmi2FmuState) -> S);
            forward!(fmi2GetDirectionalDerivative => i::get_directional_derivative::<M>, (c: C, unknown: Vr, n_unknown: usize, known: Vr, n_known: usize, dv_known: *const f64, dv_unknown: *mut f64) -> S);
            forward!(fmi2SetRealInputDerivatives => i::set_real_input_derivatives::<M>, (c: C, vr: Vr, nvr: usize, order: *const Fmi2Integer, value: *const f64) -> S);
            forward!(fmi2GetRealOutputDerivatives => i::get_real_output_derivatives::<M>, (c: C, vr: Vr, nvr: usize, order: *const Fmi2Integer, value: *mut f64) -> S);
            forward!(fmi2DoStep => lifecycle::do_step::<Fmi2, M>[mask::DO_STEP], (c: C, t: f64, h: f64, no_set_prior: Fmi2Boolean) -> S);
            forward!(fmi2CancelStep => i::cancel_step::<M>, (c: C) -> S);
            forward!(fmi2GetStatus => i::get_status::<M>, (c: C, kind: Fmi2StatusKind, value: *mut Fmi2Status) -> S);
            forward!(fmi2GetRealStatus => i::get_real_status::<M>, (c: C, kind: Fmi2StatusKind, value: *mut f64) -> S);
            forward!(fmi2GetIntegerStatus => i::get_integer_status::<M>, (c: C, kind: Fmi2StatusKind, value: *mut Fmi2Integer) -> S);
            forward!(fmi2GetBooleanStatus => i::get_boolean_status::<M>, (c: C, kind: Fmi2StatusKind, value: *mut Fmi2Boolean) -> S);
            forward!(fmi2GetStringStatus => i::get_string_status::<M>, (c: C, kind: Fmi2StatusKind, value: *mut Fmi2String) -> S);
        }
        pub use fmi2_exports::*;
    };
}

/// The FMI 2.0 Model Exchange entry points of a `ContinuousModel`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_model_exchange {
    ($model:ty) => {
        mod fmi2_model_exchange_exports {
            use super::*;
            use $crate::__core::forward;
            use $crate::__core::instance::model_exchange;
            use $crate::ffi::*;
            use $crate::instance::{self as i, Fmi2, mask};

            type M = $model;
            type C = Fmi2Component;
            type S = Fmi2Status;

            forward!(fmi2EnterEventMode => model_exchange::enter_event_mode::<Fmi2, M>[mask::EVENT_MODE | mask::CONTINUOUS_TIME_MODE], (c: C) -> S);
            forward!(fmi2NewDiscreteStates => i::new_discrete_states::<M>, (c: C, info: *mut Fmi2EventInfo) -> S);
            forward!(fmi2EnterContinuousTimeMode => model_exchange::enter_continuous_time_mode::<Fmi2, M>[mask::EVENT_MODE], (c: C) -> S);
            forward!(fmi2CompletedIntegratorStep => i::completed_integrator_step::<M>, (c: C, no_set_prior: Fmi2Boolean, enter_event_mode: *mut Fmi2Boolean, terminate_simulation: *mut Fmi2Boolean) -> S);
            forward!(fmi2SetTime => model_exchange::set_time::<Fmi2, M>[mask::SET_TIME], (c: C, time: f64) -> S);
            forward!(fmi2SetContinuousStates => model_exchange::set_continuous_states::<Fmi2, M>[mask::SET_CONTINUOUS_STATES], (c: C, x: *const f64, nx: usize) -> S);
            forward!(fmi2GetDerivatives => model_exchange::get_derivatives::<Fmi2, M>[mask::GET_CONTINUOUS], (c: C, dx: *mut f64, nx: usize) -> S);
            forward!(fmi2GetEventIndicators => model_exchange::get_event_indicators::<Fmi2, M>[mask::GET_CONTINUOUS], (c: C, z: *mut f64, ni: usize) -> S);
            forward!(fmi2GetContinuousStates => model_exchange::get_continuous_states::<Fmi2, M>[mask::GET_CONTINUOUS], (c: C, x: *mut f64, nx: usize) -> S);
            forward!(fmi2GetNominalsOfContinuousStates => model_exchange::get_nominals_of_continuous_states::<Fmi2, M>[mask::GET_NOMINALS], (c: C, x: *mut f64, nx: usize) -> S);
        }
        pub use fmi2_model_exchange_exports::*;
    };
}

//! The C API for firmware and PLC runtimes, declared in `include/tsmcspo_control.h`: the caller
//! owns all memory (a `tsmcspo_controller` is plain storage, static or on the stack), initializes
//! it once with the parameters and calls [`tsmcspo_step`] once per sample period Ts. No heap,
//! no global state; every function returns a status instead of panicking, and a refused call
//! leaves the controller as it was.
//!
//! The functions are Rust functions too: Rust firmware calls them as they are. Their C symbols
//! exist with the feature `capi` (the static library, firmware), not in the FMU.
#![allow(non_camel_case_types)]

use crate::{Controller, Inputs, Outputs, ParameterError, Parameters, State};
use core::ffi::c_char;

/// Done.
pub const TSMCSPO_OK: i32 = 0;
/// A parameter is out of range: the error says which (init only).
pub const TSMCSPO_BAD_PARAMETER: i32 = 1;
/// An output is not finite (non-finite inputs): the sample is refused, the outputs and the
/// controller keep their last values.
pub const TSMCSPO_NOT_FINITE: i32 = 2;
/// A null pointer, or a controller that `tsmcspo_init` has not initialized.
pub const TSMCSPO_NOT_INITIALIZED: i32 = 3;

/// 64-bit words of a `tsmcspo_controller` (the storage the header declares).
pub const TSMCSPO_CONTROLLER_WORDS: usize = 128;

/// Written first into an initialized controller ("TSMCSPO" and a layout version).
const MAGIC: u64 = 0x5453_4d43_5350_4f01;

/// The storage of one controller: opaque to C, which only allocates it.
#[repr(C)]
pub struct tsmcspo_controller {
    words: [u64; TSMCSPO_CONTROLLER_WORDS],
}

impl Default for tsmcspo_controller {
    /// Zeroed storage: refused by every function until `tsmcspo_init`.
    fn default() -> Self {
        tsmcspo_controller {
            words: [0; TSMCSPO_CONTROLLER_WORDS],
        }
    }
}

#[repr(C)]
struct Instance {
    magic: u64,
    controller: Controller,
    state: State,
}

const _: () = assert!(
    core::mem::size_of::<Instance>() <= core::mem::size_of::<tsmcspo_controller>()
        && core::mem::align_of::<Instance>() <= core::mem::align_of::<tsmcspo_controller>()
);

/// Which parameter `tsmcspo_init` refused, its value and the range it must lie in (static,
/// NUL-terminated strings).
#[repr(C)]
pub struct tsmcspo_parameter_error {
    pub name: *const c_char,
    pub value: f64,
    pub requirement: *const c_char,
}

impl Default for tsmcspo_parameter_error {
    fn default() -> Self {
        tsmcspo_parameter_error {
            name: core::ptr::null(),
            value: 0.0,
            requirement: core::ptr::null(),
        }
    }
}

impl From<ParameterError> for tsmcspo_parameter_error {
    fn from(e: ParameterError) -> Self {
        tsmcspo_parameter_error {
            name: e.name.as_ptr(),
            value: e.value,
            requirement: e.requirement.as_ptr(),
        }
    }
}

/// The initialized instance in `c`, if `c` is one.
fn instance<'a>(c: *mut tsmcspo_controller) -> Option<&'a mut Instance> {
    if c.is_null() {
        return None;
    }
    let instance = c.cast::<Instance>();
    // SAFETY: `c` is non-null and points to a caller-owned `tsmcspo_controller` (the contract of
    // every function here), which is large and aligned enough for an `Instance` (asserted
    // above); the magic word is read as a plain u64, which every bit pattern is.
    let magic = unsafe { core::ptr::addr_of!((*instance).magic).read() };
    if magic != MAGIC {
        return None;
    }
    // SAFETY: the magic word says `tsmcspo_init` wrote a valid `Instance` there; the caller
    // does not use `c` from elsewhere during the call.
    Some(unsafe { &mut *instance })
}

/// Writes the table's start values (Table 1 and Section 4) into `*parameters`.
///
/// # Safety
/// `parameters` is null or points to writable memory for a `tsmcspo_parameters`.
#[cfg_attr(feature = "capi", unsafe(no_mangle))]
pub unsafe extern "C" fn tsmcspo_default_parameters(parameters: *mut Parameters) {
    if !parameters.is_null() {
        // SAFETY: non-null and writable by the contract above.
        unsafe { parameters.write(Parameters::default()) };
    }
}

/// Checks `*parameters` and initializes `*controller` with them, the first sample instant at
/// `start_time` \[s\]. On TSMCSPO_BAD_PARAMETER, `*error` (if not null) names the parameter and
/// `*controller` is left as it was.
///
/// # Safety
/// `controller` points to writable storage for a `tsmcspo_controller`; `parameters` to a
/// `tsmcspo_parameters`; `error` is null or writable. Any of them may be null (refused).
#[cfg_attr(feature = "capi", unsafe(no_mangle))]
pub unsafe extern "C" fn tsmcspo_init(
    controller: *mut tsmcspo_controller,
    parameters: *const Parameters,
    start_time: f64,
    error: *mut tsmcspo_parameter_error,
) -> i32 {
    if controller.is_null() || parameters.is_null() {
        return TSMCSPO_NOT_INITIALIZED;
    }
    // SAFETY: non-null and readable by the contract above; every bit pattern is a valid
    // `Parameters` (f64 and i32 fields only).
    let p = unsafe { parameters.read() };
    let checked = if start_time.is_finite() {
        Controller::new(&p)
    } else {
        Err(ParameterError {
            name: c"start_time",
            value: start_time,
            requirement: c"finite",
        })
    };
    match checked {
        Ok(c) => {
            let instance = Instance {
                magic: MAGIC,
                controller: c,
                state: State::new(start_time, p.Ts),
            };
            // SAFETY: non-null, writable, and large and aligned enough (asserted above).
            unsafe { controller.cast::<Instance>().write(instance) };
            TSMCSPO_OK
        }
        Err(e) => {
            if !error.is_null() {
                // SAFETY: non-null and writable by the contract above.
                unsafe { error.write(e.into()) };
            }
            TSMCSPO_BAD_PARAMETER
        }
    }
}

/// The next sample instant t0 + k·Ts: reads `*inputs`, writes `*outputs`. On
/// TSMCSPO_NOT_FINITE the controller and `*outputs` keep their last values.
///
/// # Safety
/// `controller` was initialized by `tsmcspo_init` (or is zeroed or null: refused); `inputs` is
/// readable, `outputs` writable (null: refused).
#[cfg_attr(feature = "capi", unsafe(no_mangle))]
pub unsafe extern "C" fn tsmcspo_step(
    controller: *mut tsmcspo_controller,
    inputs: *const Inputs,
    outputs: *mut Outputs,
) -> i32 {
    let Some(instance) = instance(controller) else {
        return TSMCSPO_NOT_INITIALIZED;
    };
    if inputs.is_null() || outputs.is_null() {
        return TSMCSPO_NOT_INITIALIZED;
    }
    // SAFETY: non-null and readable by the contract above; every bit pattern is valid.
    let inputs = unsafe { inputs.read() };
    let mut state = instance.state;
    let tk = state.sampler.instant(state.sampler.next);
    let o = instance.controller.sample(&mut state, tk, &inputs);
    if o.first_non_finite().is_some() {
        return TSMCSPO_NOT_FINITE;
    }
    state.sampler.done();
    instance.state = state;
    // SAFETY: non-null and writable by the contract above.
    unsafe { outputs.write(o) };
    TSMCSPO_OK
}

/// The calculated parameters of the initialized design: k1, k2, α3 (eq. 15) and R_max
/// (eq. 18), as the FMU shows them.
#[allow(non_snake_case)]
#[repr(C)]
pub struct tsmcspo_design {
    pub k1: f64,
    pub k2: f64,
    pub alpha3: f64,
    pub R_max: f64,
}

/// Writes the design of an initialized controller into `*design`.
///
/// # Safety
/// As `tsmcspo_step`; `design` is writable (null: refused).
#[cfg_attr(feature = "capi", unsafe(no_mangle))]
pub unsafe extern "C" fn tsmcspo_get_design(
    controller: *mut tsmcspo_controller,
    design: *mut tsmcspo_design,
) -> i32 {
    let Some(instance) = instance(controller) else {
        return TSMCSPO_NOT_INITIALIZED;
    };
    if design.is_null() {
        return TSMCSPO_NOT_INITIALIZED;
    }
    let d = instance.controller.design();
    // SAFETY: non-null and writable by the contract above.
    unsafe {
        design.write(tsmcspo_design {
            k1: d.spo.k1,
            k2: d.spo.k2,
            alpha3: d.spo.alpha3,
            R_max: d.r_max,
        })
    };
    TSMCSPO_OK
}

#[cfg(all(feature = "panic-handler", target_os = "none"))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

//! FMI 3.0 Scheduled Execution for a sampled model with one periodic input clock.
//!
//! The Scheduled Execution FMU of a model is a separate FMU (its own modelDescription.xml,
//! modelIdentifier and instantiation token) served by the same binary and the same instance
//! type as its Co-Simulation FMU: the variables, get/set rules, logging, FMU state and reset are
//! those of `instance`. This module adds what Scheduled Execution has beyond them:
//! `fmi3InstantiateScheduledExecution`, Clock Activation Mode (the state after
//! `fmi3ExitInitializationMode`), `fmi3ActivateModelPartition` and the clock's interval and
//! shift.
//!
//! The clock is a time-based periodic input clock with `intervalVariability="fixed"` and no
//! `intervalDecimal`: its interval is a fixed parameter of the model, which the importer reads
//! with `fmi3GetIntervalDecimal` and `fmi3GetShiftDecimal` in Initialization Mode. Every input
//! and every output of the table is clocked by it. The model runs one tick per activation, and
//! an activation must be the model's next tick: an early, late, skipped or repeated one is
//! refused with both times named, because a sampled model's state is defined only at its ticks.

use crate::Fmi3Model;
use crate::ffi::*;
use crate::instance::{Fmi3, Instance, Request, emit, instantiate};
use fmi_core::instance as core_instance;
use fmi_core::model::{Log, ModelError};
use fmi_core::raw::{slice, slice_mut, text};
use fmi_core::{Interface, State, Status};

pub use fmi_core::description::{ClockDescription, ScheduledExecutionDescription};

/// The model side of Scheduled Execution: a sampled model that runs one tick at a time.
pub trait ScheduledModel: Fmi3Model {
    const SCHEDULED_EXECUTION: &'static ScheduledExecutionDescription;

    /// The clock's interval in s, from the parameters as they are now.
    fn clock_interval(&self) -> f64;

    /// The delay of the first tick after the start time, in s.
    fn clock_shift(&self) -> f64 {
        0.0
    }

    /// The time of the next tick that has not run (valid once initialization has ended).
    fn next_tick(&self) -> f64;

    /// Runs the tick at `next_tick()`: samples the inputs, updates the state and the outputs.
    /// Must not allocate on success.
    fn activate(&mut self, log: &mut dyn Log) -> Result<(), ModelError>;
}

fn mask(states: &[State]) -> u16 {
    states.iter().fold(0, |m, s| m | s.bit())
}

/// How close an activation time must be to the tick: the rounding of a master's running sum of
/// intervals, far below one interval (an activation one tick early or late is refused).
fn tick_tolerance(interval: f64, t: f64) -> f64 {
    1e-6 * interval + 4.0 * f64::EPSILON * t.abs()
}

/// The instantiation token of the model's FMU of `interface`: Co-Simulation and Model Exchange
/// share the model's FMI 3.0 FMU, Scheduled Execution is a separate FMU with its own token.
pub fn token_of<M: Fmi3Model>(interface: Interface) -> &'static str {
    match interface {
        Interface::ScheduledExecution => M::SCHEDULED_EXECUTION_TOKEN.unwrap_or_default(),
        Interface::CoSimulation | Interface::ModelExchange => M::INSTANTIATION_TOKEN,
    }
}

/// For fmi3InstantiateCoSimulation and fmi3InstantiateModelExchange: the message refusing the
/// token of the model's Scheduled Execution FMU, which is another FMU (the other way round,
/// `instantiate_scheduled_execution` refuses the Co-Simulation token).
pub fn token_of_other_interface<M: Fmi3Model>(interface: Interface, token: &str) -> Option<String> {
    (interface != Interface::ScheduledExecution && M::SCHEDULED_EXECUTION_TOKEN == Some(token))
        .then(|| {
            format!(
                "instantiationToken {token} is that of the Scheduled Execution FMU of {} (with a clock): instantiate it with fmi3InstantiateScheduledExecution, or load the {interface:?} FMU (token {})",
                M::DESCRIPTION.model_identifier,
                M::INSTANTIATION_TOKEN
            )
        })
}

/// fmi3InstantiateScheduledExecution. The model has a single clock and a single model
/// partition, so it never preempts itself and needs neither the clock-update nor the lock
/// callbacks.
///
/// # Safety
/// Pointers as the FMI 3.0 standard specifies them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_scheduled_execution<M: ScheduledModel>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3BooleanIn,
    logging_on: Fmi3BooleanIn,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    _clock_update: Fmi3ClockUpdateCallback,
    _lock_preemption: Fmi3LockPreemptionCallback,
    _unlock_preemption: Fmi3UnlockPreemptionCallback,
) -> Fmi3Instance {
    const F: &str = "fmi3InstantiateScheduledExecution";
    // SAFETY: strings from the importer are NUL-terminated or null.
    let token = unsafe { text(instantiation_token) }.unwrap_or_default();
    if token == M::INSTANTIATION_TOKEN {
        emit(
            log_message,
            environment,
            Fmi3Status::Error,
            &format!(
                "{F}: instantiationToken {token} is that of the Co-Simulation FMU {}, which has no clocks: instantiate it with fmi3InstantiateCoSimulation, or load the Scheduled Execution FMU {}",
                M::DESCRIPTION.model_identifier,
                M::SCHEDULED_EXECUTION.model_identifier
            ),
        );
        return core::ptr::null_mut();
    }
    let request = Request {
        function: F,
        instance_name,
        instantiation_token,
        resource_path,
        logging_on,
        environment,
        log_message,
    };
    // SAFETY: the importer's pointers, as this function's contract says.
    unsafe { instantiate::<M>(&request, Interface::ScheduledExecution, None, || None) }
}

/// The frame of the clock functions: a Co-Simulation instance of the same binary has no
/// clocks (its FMU declares none); every value reference must be the clock's.
///
/// # Safety
/// `c` as for `instance_mut`; `vr` valid for `nvr` elements.
unsafe fn with_clocks<M: ScheduledModel>(
    c: Fmi3Instance,
    function: &'static str,
    allowed: &[State],
    vr: *const Fmi3ValueReference,
    nvr: usize,
    out_null: bool,
    body: impl FnOnce(&mut Instance<M>, usize) -> Status,
) -> Fmi3Status {
    // SAFETY: `c` as the standard specifies (the caller's contract).
    let instance = unsafe { core_instance::instance_mut::<Fmi3, M>(c) };
    core_instance::run(instance, function, mask(allowed), |inst| {
        if inst.interface() != Interface::ScheduledExecution {
            return inst.fail(
                function,
                Status::Error,
                &format!(
                    "not supported: this is a {:?} instance and its FMU has no clocks",
                    inst.interface()
                ),
            );
        }
        if nvr > 0 && (vr.is_null() || out_null) {
            return inst.fail(
                function,
                Status::Error,
                "valueReferences[] or an array of values is NULL",
            );
        }
        let clock = &M::SCHEDULED_EXECUTION.clock;
        // SAFETY: `vr` holds `nvr` elements (the caller's contract), checked non-null.
        let refs = unsafe { slice(vr, nvr) };
        if let Some(r) = refs.iter().find(|r| **r != clock.value_reference) {
            return inst.fail(
                function,
                Status::Error,
                &format!(
                    "value reference {r} is not a clock: the only clock is {} (value reference {})",
                    clock.name, clock.value_reference
                ),
            );
        }
        body(inst, nvr)
    })
}

/// The clock's interval, checked: a positive finite number.
fn interval<M: ScheduledModel>(inst: &Instance<M>, function: &str) -> Result<f64, Status> {
    let interval = inst.model().clock_interval();
    if interval.is_finite() && interval > 0.0 {
        Ok(interval)
    } else {
        let clock = &M::SCHEDULED_EXECUTION.clock;
        Err(inst.fail(
            function,
            Status::Error,
            &format!(
                "the interval of clock {} is {} = {interval}: it must be a positive finite number",
                clock.name, clock.interval_parameter
            ),
        ))
    }
}

/// fmi3GetIntervalDecimal. The interval is that of the fixed parameter: in Initialization
/// Mode it is reported as fmi3IntervalChanged (the importer could not know it from the XML, and
/// the parameter may have been set since an earlier call), in Clock Activation Mode as
/// fmi3IntervalUnchanged (a fixed clock's interval cannot change once initialized).
///
/// # Safety
/// Arrays valid for `nvr` elements.
pub unsafe fn get_interval_decimal<M: ScheduledModel>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    intervals: *mut f64,
    qualifiers: *mut Fmi3IntervalQualifier,
) -> Fmi3Status {
    const F: &str = "fmi3GetIntervalDecimal";
    let fill = |inst: &mut Instance<M>, n: usize| {
        let interval = match interval(inst, F) {
            Ok(i) => i,
            Err(status) => return status,
        };
        let qualifier = if inst.state() == State::InitializationMode {
            INTERVAL_CHANGED
        } else {
            INTERVAL_UNCHANGED
        };
        // SAFETY: both arrays hold `n` = `nvr` elements (this function's contract), checked
        // non-null by `with_clocks`; they are the importer's output arrays, of different types.
        let (interval_slots, qualifier_slots) =
            unsafe { (slice_mut(intervals, n), slice_mut(qualifiers, n)) };
        interval_slots.fill(interval);
        qualifier_slots.fill(qualifier);
        Status::Ok
    };
    let out_null = intervals.is_null() || qualifiers.is_null();
    let allowed = [State::InitializationMode, State::ClockActivationMode];
    // SAFETY: `c` and `vr` as this function's contract says.
    unsafe { with_clocks::<M>(c, F, &allowed, vr, nvr, out_null, fill) }
}

/// fmi3GetShiftDecimal: the first tick's delay after the start time.
///
/// # Safety
/// Arrays valid for `nvr` elements.
pub unsafe fn get_shift_decimal<M: ScheduledModel>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    shifts: *mut f64,
) -> Fmi3Status {
    let fill = |inst: &mut Instance<M>, n: usize| {
        // SAFETY: `shifts` holds `n` = `nvr` elements (this function's contract), checked
        // non-null by `with_clocks`.
        let slots = unsafe { slice_mut(shifts, n) };
        slots.fill(inst.model().clock_shift());
        Status::Ok
    };
    let allowed = [State::InitializationMode, State::ClockActivationMode];
    let f = "fmi3GetShiftDecimal";
    // SAFETY: `c` and `vr` as this function's contract says.
    unsafe { with_clocks::<M>(c, f, &allowed, vr, nvr, shifts.is_null(), fill) }
}

/// fmi3GetIntervalFraction and fmi3GetShiftFraction: the clock declares no `supportsFraction`.
///
/// # Safety
/// `vr` valid for `nvr` elements.
pub unsafe fn fraction_refused<M: ScheduledModel>(
    c: Fmi3Instance,
    function: &'static str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    let refuse = |inst: &mut Instance<M>, _: usize| {
        let clock = &M::SCHEDULED_EXECUTION.clock;
        inst.fail(
            function,
            Status::Error,
            &format!(
                "clock {} declares supportsFraction=\"false\": read its interval and shift with fmi3GetIntervalDecimal and fmi3GetShiftDecimal",
                clock.name
            ),
        )
    };
    // SAFETY: `c` and `vr` as this function's contract says.
    unsafe { with_clocks::<M>(c, function, &ANY_SCHEDULED, vr, nvr, false, refuse) }
}

/// fmi3SetIntervalDecimal/Fraction and fmi3SetShiftDecimal/Fraction: the interval is the
/// model's parameter, not the importer's, and the shift follows from it.
///
/// # Safety
/// `vr` valid for `nvr` elements.
pub unsafe fn set_refused<M: ScheduledModel>(
    c: Fmi3Instance,
    function: &'static str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    let refuse = |inst: &mut Instance<M>, _: usize| {
        let clock = &M::SCHEDULED_EXECUTION.clock;
        inst.fail(
            function,
            Status::Error,
            &format!(
                "clock {} has intervalVariability=\"fixed\" without intervalDecimal: its interval is the parameter {}, so set {} (before fmi3ExitInitializationMode) and read the interval with fmi3GetIntervalDecimal",
                clock.name, clock.interval_parameter, clock.interval_parameter
            ),
        )
    };
    // SAFETY: `c` and `vr` as this function's contract says.
    unsafe { with_clocks::<M>(c, function, &ANY_SCHEDULED, vr, nvr, false, refuse) }
}

/// fmi3GetClock and fmi3SetClock. A Co-Simulation instance of the same binary answers as one
/// without clocks; a Scheduled Execution instance refuses its input clock with the reason: it is
/// activated with fmi3ActivateModelPartition, never set, and it is not an output clock.
///
/// # Safety
/// `vr` valid for `nvr` elements.
pub unsafe fn clock_value_refused<M: ScheduledModel>(
    c: Fmi3Instance,
    function: &'static str,
    setter: bool,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    // SAFETY: by the contract of this function.
    let interface = unsafe { crate::instance::instance_ref::<M>(c) }.map(|i| i.interface());
    if interface != Some(Interface::ScheduledExecution) {
        // SAFETY: `c` and `vr` as this function's contract says.
        return unsafe {
            crate::instance::no_variables_of_type::<M>(
                c,
                function,
                crate::instance::Access::Clock,
                setter,
                vr,
                nvr,
            )
        };
    }
    if nvr == 0 {
        // SAFETY: `c` as the standard specifies (this function's contract).
        let instance = unsafe { core_instance::instance_mut::<Fmi3, M>(c) };
        return core_instance::run(instance, function, mask(&ANY_SCHEDULED), |_| Status::Ok);
    }
    let refuse = |inst: &mut Instance<M>, _: usize| {
        let clock = &M::SCHEDULED_EXECUTION.clock;
        let why = if setter {
            "fmi3SetClock must not be called in Scheduled Execution: activate its model partition with fmi3ActivateModelPartition"
        } else {
            "fmi3GetClock reads output clocks, and this FMU has none"
        };
        inst.fail(
            function,
            Status::Error,
            &format!("{} is an input clock: {why}", clock.name),
        )
    };
    // SAFETY: `c` and `vr` as this function's contract says.
    unsafe { with_clocks::<M>(c, function, &ANY_SCHEDULED, vr, nvr, false, refuse) }
}

/// The states a clock function may be called in at all (the state checks of each function are
/// stricter where the standard says so).
const ANY_SCHEDULED: [State; 4] = [
    State::Instantiated,
    State::InitializationMode,
    State::ClockActivationMode,
    State::Terminated,
];

/// fmi3ActivateModelPartition: runs the model's next tick if `activation_time` is it.
/// Allocation-free and lock-free on the success path. In Scheduled Execution fmi3Discard is
/// treated as fmi3Error (`Instance::fail`), so a tick the model refuses is fmi3Error.
///
/// # Safety
/// `c` as for `instance_mut`.
pub unsafe fn activate_model_partition<M: ScheduledModel>(
    c: Fmi3Instance,
    clock_reference: Fmi3ValueReference,
    activation_time: f64,
) -> Fmi3Status {
    const F: &str = "fmi3ActivateModelPartition";
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { core_instance::instance_mut::<Fmi3, M>(c) };
    core_instance::run(instance, F, State::ClockActivationMode.bit(), |inst| {
        let clock = &M::SCHEDULED_EXECUTION.clock;
        if clock_reference != clock.value_reference {
            return inst.fail(
                F,
                Status::Error,
                &format!(
                    "clockReference {clock_reference} is not an input clock: the only clock is {} (value reference {})",
                    clock.name, clock.value_reference
                ),
            );
        }
        let tick = inst.model().next_tick();
        if !activation_time.is_finite() {
            return inst.fail(
                F,
                Status::Error,
                &format!(
                    "clock {} activated at activationTime = {activation_time}, which is not a finite number (its next tick is t = {tick})",
                    clock.name
                ),
            );
        }
        let interval = match interval(inst, F) {
            Ok(i) => i,
            Err(status) => return status,
        };
        let tol = tick_tolerance(interval, tick);
        if (activation_time - tick).abs() > tol {
            let what = if activation_time < inst.time() - tol {
                "back in time"
            } else if (activation_time - (tick - interval)).abs() <= tol {
                "a tick that has run already"
            } else if activation_time < tick {
                "early (between ticks)"
            } else if activation_time < tick + interval - tol {
                "late (between ticks)"
            } else {
                "late: ticks in between were skipped"
            };
            return inst.fail(
                F,
                Status::Error,
                &format!(
                    "clock {} activated at t = {activation_time}, but its next tick is t = {tick} (interval {} = {interval} s): the activation is {what}; activate every tick once, in order",
                    clock.name, clock.interval_parameter
                ),
            );
        }
        let (model, mut log) = inst.split();
        match model.activate(&mut log) {
            Ok(()) => {
                let status = log.status();
                inst.set_time(activation_time);
                status
            }
            Err(e) => inst.fail(F, Status::Error, &e.message),
        }
    })
}

/// `fmi3IntervalQualifier` values (fmi3FunctionTypes.h).
pub const INTERVAL_NOT_YET_KNOWN: Fmi3IntervalQualifier = 0;
pub const INTERVAL_UNCHANGED: Fmi3IntervalQualifier = 1;
pub const INTERVAL_CHANGED: Fmi3IntervalQualifier = 2;

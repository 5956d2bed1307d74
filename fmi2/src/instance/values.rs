//! fmi2Get/Set of Real, Integer and Boolean values: the variable table decides what may be read
//! or written, in which state, and in which range. One generic body per direction, typed by a
//! [`ValueType`]; the export shims call these bodies directly.

use super::{Instance, State, component, mask, run, slice, slice_mut};
use crate::description::{BaseType, Causality, Value, Variable};
use crate::ffi::*;
use crate::frame::Status;
use crate::model::{Model, VariableValues};
use crate::rules::{self, SetPhase};

/// One of the FMI 2.0 base types as the C API passes it.
pub trait ValueType {
    /// The C type of one value.
    type C: Copy;
    /// "Real", "Integer", "Boolean".
    const NAME: &'static str;
    const GET: &'static str;
    const SET: &'static str;
    fn matches(t: BaseType) -> bool;
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<Self::C>;
    /// Writes `x`, returning the previous value, or `None` if `vr` has no slot of this type.
    fn write<V: VariableValues>(values: &mut V, vr: u32, x: Self::C) -> Option<Self::C>;
    fn value(x: Self::C) -> Value;
    /// A Real declared beside the table (`Model::declared_real`) as this type, if it is Real.
    fn declared(_x: f64) -> Option<Self::C> {
        None
    }
}

/// fmi2Real.
pub enum Real {}
/// fmi2String: no variable of these FMUs has it, so every value reference is refused.
pub enum Text {}
/// fmi2Integer, also for enumerations.
pub enum Integer {}
/// fmi2Boolean.
pub enum Boolean {}

impl ValueType for Text {
    type C = Fmi2String;
    const NAME: &'static str = "String";
    const GET: &'static str = "fmi2GetString";
    const SET: &'static str = "fmi2SetString";
    fn matches(_: BaseType) -> bool {
        false
    }
    fn read<V: VariableValues>(_: &V, _: u32) -> Option<Fmi2String> {
        None
    }
    fn write<V: VariableValues>(_: &mut V, _: u32, _: Fmi2String) -> Option<Fmi2String> {
        None
    }
    fn value(_: Fmi2String) -> Value {
        Value::Boolean(false)
    }
}

impl ValueType for Real {
    type C = f64;
    const NAME: &'static str = "Real";
    const GET: &'static str = "fmi2GetReal";
    const SET: &'static str = "fmi2SetReal";
    fn matches(t: BaseType) -> bool {
        t == BaseType::Real
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<f64> {
        values.real(vr)
    }
    fn write<V: VariableValues>(values: &mut V, vr: u32, x: f64) -> Option<f64> {
        values.real_mut(vr).map(|slot| core::mem::replace(slot, x))
    }
    fn value(x: f64) -> Value {
        Value::Real(x)
    }
    fn declared(x: f64) -> Option<f64> {
        Some(x)
    }
}

impl ValueType for Integer {
    type C = Fmi2Integer;
    const NAME: &'static str = "Integer";
    const GET: &'static str = "fmi2GetInteger";
    const SET: &'static str = "fmi2SetInteger";
    fn matches(t: BaseType) -> bool {
        matches!(t, BaseType::Integer | BaseType::Enumeration(_))
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<Fmi2Integer> {
        values.integer(vr)
    }
    fn write<V: VariableValues>(values: &mut V, vr: u32, x: Fmi2Integer) -> Option<Fmi2Integer> {
        values
            .integer_mut(vr)
            .map(|slot| core::mem::replace(slot, x))
    }
    fn value(x: Fmi2Integer) -> Value {
        Value::Integer(x)
    }
}

impl ValueType for Boolean {
    type C = Fmi2Boolean;
    const NAME: &'static str = "Boolean";
    const GET: &'static str = "fmi2GetBoolean";
    const SET: &'static str = "fmi2SetBoolean";
    fn matches(t: BaseType) -> bool {
        t == BaseType::Boolean
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<Fmi2Boolean> {
        values
            .boolean(vr)
            .map(|b| if b { FMI2_TRUE } else { FMI2_FALSE })
    }
    fn write<V: VariableValues>(values: &mut V, vr: u32, x: Fmi2Boolean) -> Option<Fmi2Boolean> {
        values
            .boolean_mut(vr)
            .map(|slot| core::mem::replace(slot, x != FMI2_FALSE))
            .map(|old| if old { FMI2_TRUE } else { FMI2_FALSE })
    }
    fn value(x: Fmi2Boolean) -> Value {
        Value::Boolean(x != FMI2_FALSE)
    }
}

impl<M: Model> Instance<M> {
    /// The table entry of `vr`, if it is a variable of type `T`.
    #[inline]
    pub(super) fn variable<T: ValueType>(
        &self,
        function: &str,
        vr: u32,
    ) -> Result<&'static Variable, Fmi2Status> {
        match M::Values::index_of(vr).and_then(|i| M::DESCRIPTION.variables.get(i)) {
            Some(variable) if T::matches(variable.base_type) => Ok(variable),
            found => Err(self.refuse_reference::<T>(function, vr, found)),
        }
    }

    /// Logs why `vr` is not a variable of type `T` (off the hot path).
    #[cold]
    fn refuse_reference<T: ValueType>(
        &self,
        function: &str,
        vr: u32,
        found: Option<&Variable>,
    ) -> Fmi2Status {
        let message = match found {
            None => format!("unknown value reference {vr}"),
            Some(variable) => format!(
                "value reference {vr} ({}) is not a {} variable",
                variable.name,
                T::NAME
            ),
        };
        self.fail(function, Fmi2Status::Error, &message)
    }

    /// Whether the standard lets the master set `v` in the current state.
    #[inline]
    fn settable(&self, v: &Variable) -> bool {
        let phase = match self.state {
            State::Instantiated | State::InitializationMode => SetPhase::Configuring,
            State::StepComplete | State::EventMode => SetPhase::Stepping,
            State::ContinuousTimeMode => SetPhase::ContinuousTime,
            _ => SetPhase::Closed,
        };
        rules::settable(v, phase)
    }

    #[cold]
    fn refuse_set(&self, function: &str, v: &Variable) -> Fmi2Status {
        let message = rules::refuse_set_message(v, self.state);
        self.fail(function, Fmi2Status::Error, &message)
    }

    /// Checks a value against the table: a non-finite Real is discarded, a value out of range
    /// or not an item of its enumeration is an error.
    #[inline]
    fn check_range(&self, function: &str, v: &Variable, value: Value) -> Result<(), Fmi2Status> {
        rules::check_value(M::DESCRIPTION, v, value)
            .map_err(|(refusal, message)| self.fail(function, Status::refusing(refusal), &message))
    }
}

/// fmi2GetReal, fmi2GetInteger, fmi2GetBoolean.
///
/// # Safety
/// `c` as the standard specifies; `vr` and `value` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn get<M: Model, T: ValueType>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T::C,
) -> Fmi2Status {
    let function = T::GET;
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, function, mask::GET, |inst| {
        if nvr > 0 && (vr.is_null() || value.is_null()) {
            return inst.fail(function, Fmi2Status::Error, "vr[] or value[] is NULL");
        }
        inst.refresh();
        // SAFETY: both arrays hold `nvr` elements (this function's contract), checked non-null.
        let (refs, out) = unsafe { (slice(vr, nvr), slice_mut(value, nvr)) };
        for (r, slot) in refs.iter().zip(out.iter_mut()) {
            // The generated accessor answers only value references of its type: the table
            // lookup is needed only to say why one is refused.
            let value = T::read(inst.model.values(), *r).map(Ok).or_else(|| {
                // The derivatives, declared beside the table.
                let declared = inst
                    .model
                    .declared_real(inst.last_successful_time, *r, false)?;
                Some(declared.and_then(|x| {
                    T::declared(x).ok_or_else(|| {
                        format!("value reference {r} is a Real variable, not {}", T::NAME)
                    })
                }))
            });
            match value {
                Some(Ok(x)) => *slot = x,
                Some(Err(message)) => return inst.fail(function, Fmi2Status::Error, &message),
                None => {
                    if let Err(status) = inst.variable::<T>(function, *r) {
                        return status;
                    }
                    return inst.fail(
                        function,
                        Fmi2Status::Error,
                        &format!("value reference {r} has no {} value", T::NAME),
                    );
                }
            }
        }
        Fmi2Status::Ok
    })
}

/// fmi2SetReal, fmi2SetInteger, fmi2SetBoolean: every value is checked (settable in this
/// state, finite, in range) before any is written, so a refused call changes nothing.
///
/// # Safety
/// `c` as the standard specifies; `vr` and `value` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn set<M: Model, T: ValueType>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T::C,
) -> Fmi2Status {
    let function = T::SET;
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { component::<M>(c) };
    run(instance, function, mask::SET, |inst| {
        if nvr > 0 && (vr.is_null() || value.is_null()) {
            return inst.fail(function, Fmi2Status::Error, "vr[] or value[] is NULL");
        }
        // SAFETY: both arrays hold `nvr` elements (this function's contract), checked non-null.
        let (refs, values) = unsafe { (slice(vr, nvr), slice(value, nvr)) };
        let mut tunes = false;
        for (r, x) in refs.iter().zip(values) {
            let v = match inst.variable::<T>(function, *r) {
                Ok(v) => v,
                Err(status) => return status,
            };
            if !inst.settable(v) {
                return inst.refuse_set(function, v);
            }
            if let Err(status) = inst.check_range(function, v, T::value(*x)) {
                return status;
            }
            tunes |= v.causality == Causality::Parameter;
        }
        // All values passed: write them all, then check the parameters once. A refused
        // parameter set restores every value of the call (a copy, taken only when a
        // tunable parameter is set while stepping: no copy on the inputs' hot path).
        let tunes = tunes && matches!(inst.state, State::StepComplete | State::EventMode);
        let before = tunes.then(|| inst.model.values().clone());
        for (r, x) in refs.iter().zip(values) {
            if T::write(inst.model.values_mut(), *r, *x).is_none() {
                return inst.fail(
                    function,
                    Fmi2Status::Error,
                    &format!("value reference {r} has no {} slot", T::NAME),
                );
            }
        }
        if inst.marks_dirty() {
            inst.dirty = true;
        }
        if let Some(before) = before {
            if let Err(e) = inst.model.check_parameters() {
                *inst.model.values_mut() = before;
                return inst.model_error(function, &e);
            }
            inst.model.parameters_changed();
        }
        Fmi2Status::Ok
    })
}

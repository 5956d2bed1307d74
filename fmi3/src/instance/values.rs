//! fmi3Get/Set of Float64, Int32, Int64 (enumerations) and Boolean values: the variable table
//! decides what may be read or written, in which state, and in which range.

use super::{Instance, State, instance_mut, mask, slice, slice_mut, with_instance};
use crate::ffi::*;
use crate::{Fmi3Model, TIME_VALUE_REFERENCE};
use fmi2::description::{BaseType, Causality, Value, Variable};
use fmi2::frame::Status;
use fmi2::model::VariableValues;
use fmi2::rules::{self, SetPhase};

/// The variable types of the FMI 3.0 get/set functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
}

impl Access {
    /// The access a table variable takes: enumerations go through fmi3Get/SetInt64.
    fn of(t: BaseType) -> Access {
        match t {
            BaseType::Real => Access::Float64,
            BaseType::Integer => Access::Int32,
            BaseType::Enumeration(_) => Access::Int64,
            BaseType::Boolean => Access::Boolean,
        }
    }
}

/// The FMI 3.0 type of a table variable, as messages name it.
fn type_text(t: BaseType) -> &'static str {
    match t {
        BaseType::Real => "Float64",
        BaseType::Integer => "Int32",
        BaseType::Enumeration(_) => "Enumeration (read and written as Int64)",
        BaseType::Boolean => "Boolean",
    }
}

impl<M: Fmi3Model> Instance<M> {
    /// The table variable behind `vr`, if it is of the type `access` reads and writes.
    fn variable(
        &self,
        function: &str,
        vr: u32,
        access: Access,
    ) -> Result<&'static Variable, Fmi3Status> {
        let Some(variable) = M::Values::index_of(vr).and_then(|i| M::DESCRIPTION.variables.get(i))
        else {
            return Err(self.fail(
                function,
                Fmi3Status::Error,
                &format!("unknown value reference {vr}"),
            ));
        };
        let actual = Access::of(variable.base_type);
        if actual == access {
            Ok(variable)
        } else {
            Err(self.fail(
                function,
                Fmi3Status::Error,
                &format!(
                    "value reference {vr} ({}) is of type {}, not {access:?}",
                    variable.name,
                    type_text(variable.base_type)
                ),
            ))
        }
    }

    /// Whether the standard lets the importer set `v` in the current state.
    fn settable(&self, v: &Variable) -> bool {
        let phase = match self.state {
            State::Instantiated | State::InitializationMode => SetPhase::Configuring,
            State::StepMode | State::EventMode | State::ClockActivationMode => SetPhase::Stepping,
            State::ContinuousTimeMode => SetPhase::ContinuousTime,
            _ => SetPhase::Closed,
        };
        rules::settable(v, phase)
    }

    fn refuse_set(&self, function: &str, v: &Variable) -> Fmi3Status {
        let message = rules::refuse_set_message(v, self.state);
        self.fail(function, Fmi3Status::Error, &message)
    }

    /// Checks a value against the table with the rules both standards share.
    fn check_range(&self, function: &str, v: &Variable, value: Value) -> Result<(), Fmi3Status> {
        rules::check_value(M::DESCRIPTION, v, value)
            .map_err(|(refusal, message)| self.fail(function, Status::refusing(refusal), &message))
    }

    /// In Step Mode a new tunable parameter must pass the model's check, else it is undone.
    fn after_set(
        &mut self,
        function: &str,
        v: &Variable,
        undo: impl FnOnce(&mut M),
    ) -> Result<(), Fmi3Status> {
        if self.state == State::InitializationMode {
            self.dirty = true;
        }
        self.outputs_stale = true;
        if matches!(
            self.state,
            State::StepMode | State::EventMode | State::ClockActivationMode
        ) && v.causality == Causality::Parameter
        {
            if let Err(e) = self.model.check_parameters() {
                undo(&mut self.model);
                return Err(self.model_error(function, &e));
            }
            self.model.parameters_changed();
        }
        Ok(())
    }
}

/// The checks every get and set starts with: non-null arrays, and one value per value
/// reference (every variable of these FMUs is a scalar).
fn check_arrays<M: Fmi3Model>(
    inst: &Instance<M>,
    function: &str,
    vr_null: bool,
    value_null: bool,
    nvr: usize,
    n_values: usize,
) -> Result<(), Fmi3Status> {
    if nvr > 0 && (vr_null || value_null) {
        return Err(inst.fail(
            function,
            Fmi3Status::Error,
            "valueReferences[] or values[] is NULL",
        ));
    }
    if n_values != nvr {
        return Err(inst.fail(
            function,
            Fmi3Status::Error,
            &format!("nValues = {n_values} but nValueReferences = {nvr}: every variable of this FMU is a scalar"),
        ));
    }
    Ok(())
}

/// The get and set functions of the types these FMUs have no variables of (Float32, the other
/// integer widths, String, Binary, Clock): an empty call succeeds, any value reference is
/// refused with its real type named.
///
/// # Safety
/// `c` as for `instance_mut`; `vr` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn no_variables_of_type<M: Fmi3Model>(
    c: Fmi3Instance,
    function: &'static str,
    access: Access,
    setter: bool,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    let allowed = if setter { mask::SET } else { mask::GET };
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, function, allowed, |inst| {
        if nvr > 0 && vr.is_null() {
            return inst.fail(function, Fmi3Status::Error, "valueReferences[] is NULL");
        }
        // SAFETY: `vr` holds `nvr` elements (this function's contract), checked non-null.
        match unsafe { slice(vr, nvr) }.first() {
            None => Fmi3Status::Ok,
            Some(&r) if r == TIME_VALUE_REFERENCE => inst.fail(
                function,
                Fmi3Status::Error,
                &format!("value reference {r} (time) is of type Float64, not {access:?}"),
            ),
            Some(&r) => match inst.variable(function, r, access) {
                Err(status) => status,
                Ok(_) => Fmi3Status::Error,
            },
        }
    })
}

/// One FMI 3.0 type these FMUs have variables of, as its get and set functions pass it.
pub trait Typed {
    /// What `fmi3Get<Type>` writes.
    type Out: Copy;
    /// What `fmi3Set<Type>` reads.
    type In: Copy + core::fmt::Display;
    const ACCESS: Access;
    const GET: &'static str;
    const SET: &'static str;
    /// The value of `vr`, or `None` if it has no value of this type.
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<Self::Out>;
    /// The table's value of `x`, or `None` if it does not fit (an Int64 beyond 32 bits).
    fn value(x: Self::In) -> Option<Value>;
    /// The independent variable, for the one type that reads it.
    fn time(_t: f64) -> Option<Self::Out> {
        None
    }
    /// A Float64 declared beside the table (`Model::declared_real`), for the one type that
    /// reads it.
    fn declared(_x: f64) -> Option<Self::Out> {
        None
    }
}

/// fmi3Float64.
pub enum Float64 {}
/// fmi3Int32.
pub enum Int32 {}
/// fmi3Int64: the enumerations, whose values are 32-bit in the table.
pub enum Int64 {}
/// fmi3Boolean.
pub enum Boolean {}

impl Typed for Float64 {
    type Out = f64;
    type In = f64;
    const ACCESS: Access = Access::Float64;
    const GET: &'static str = "fmi3GetFloat64";
    const SET: &'static str = "fmi3SetFloat64";
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<f64> {
        values.real(vr)
    }
    fn value(x: f64) -> Option<Value> {
        Some(Value::Real(x))
    }
    fn time(t: f64) -> Option<f64> {
        Some(t)
    }
    fn declared(x: f64) -> Option<f64> {
        Some(x)
    }
}

impl Typed for Int32 {
    type Out = i32;
    type In = i32;
    const ACCESS: Access = Access::Int32;
    const GET: &'static str = "fmi3GetInt32";
    const SET: &'static str = "fmi3SetInt32";
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<i32> {
        values.integer(vr)
    }
    fn value(x: i32) -> Option<Value> {
        Some(Value::Integer(x))
    }
}

impl Typed for Int64 {
    type Out = i64;
    type In = i64;
    const ACCESS: Access = Access::Int64;
    const GET: &'static str = "fmi3GetInt64";
    const SET: &'static str = "fmi3SetInt64";
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<i64> {
        values.integer(vr).map(i64::from)
    }
    fn value(x: i64) -> Option<Value> {
        i32::try_from(x).ok().map(Value::Integer)
    }
}

impl Typed for Boolean {
    type Out = Fmi3Boolean;
    type In = Fmi3BooleanIn;
    const ACCESS: Access = Access::Boolean;
    const GET: &'static str = "fmi3GetBoolean";
    const SET: &'static str = "fmi3SetBoolean";
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<Fmi3Boolean> {
        values.boolean(vr)
    }
    /// Booleans are read as bytes: non-zero is true.
    fn value(b: Fmi3BooleanIn) -> Option<Value> {
        Some(Value::Boolean(b != 0))
    }
}

/// Writes `x` into the slot of its type, returning the value it replaces, or `None` if `r`
/// has no slot of that type.
fn write_value<V: VariableValues>(values: &mut V, r: u32, x: Value) -> Option<Value> {
    match x {
        Value::Real(x) => values
            .real_mut(r)
            .map(|slot| Value::Real(core::mem::replace(slot, x))),
        Value::Integer(x) => values
            .integer_mut(r)
            .map(|slot| Value::Integer(core::mem::replace(slot, x))),
        Value::Boolean(x) => values
            .boolean_mut(r)
            .map(|slot| Value::Boolean(core::mem::replace(slot, x))),
    }
}

/// The frame of the typed get and set functions: the instance frame, then the array checks
/// (`check_arrays`); `body` runs once they passed, so it may take both arrays as slices of
/// `nvr` elements.
#[allow(clippy::too_many_arguments)]
fn with_arrays<M: Fmi3Model>(
    instance: Option<&mut Instance<M>>,
    function: &'static str,
    allowed: u16,
    vr_null: bool,
    values_null: bool,
    nvr: usize,
    n_values: usize,
    body: impl FnOnce(&mut Instance<M>) -> Fmi3Status,
) -> Fmi3Status {
    with_instance(instance, function, allowed, |inst| {
        match check_arrays(inst, function, vr_null, values_null, nvr, n_values) {
            Err(status) => status,
            Ok(()) => body(inst),
        }
    })
}

/// The body of fmi3GetFloat64/Int32/Int64/Boolean.
///
/// # Safety
/// `c` as for `instance_mut`; `vr` and `value` valid for `nvr` elements (or `nvr == 0`).
unsafe fn get_values<M: Fmi3Model, T: Typed>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut T::Out,
    n_values: usize,
) -> Fmi3Status {
    let (function, access) = (T::GET, T::ACCESS);
    // SAFETY: `c` as the standard specifies (the caller's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_arrays(
        instance,
        function,
        mask::GET,
        vr.is_null(),
        value.is_null(),
        nvr,
        n_values,
        |inst| {
            inst.refresh();
            // SAFETY: both arrays hold `nvr` elements (the caller's contract), checked non-null
            // by `with_arrays`; `value` is the importer's output array, aliased by neither.
            let (refs, out) = unsafe { (slice(vr, nvr), slice_mut(value, nvr)) };
            for (r, slot) in refs.iter().zip(out.iter_mut()) {
                let time = if *r == TIME_VALUE_REFERENCE {
                    T::time(inst.time)
                } else {
                    None
                };
                // The derivatives and event indicators, declared beside the table.
                let declared = match time {
                    None if M::Values::index_of(*r).is_none() => {
                        inst.model.declared_real(inst.time, *r, true)
                    }
                    _ => None,
                };
                let declared = match declared.map(|x| x.map(T::declared)) {
                    None => None,
                    Some(Ok(Some(x))) => Some(x),
                    Some(Ok(None)) => {
                        return inst.fail(
                            function,
                            Fmi3Status::Error,
                            &format!("value reference {r} is of type Float64, not {access:?}"),
                        );
                    }
                    Some(Err(message)) => return inst.fail(function, Fmi3Status::Error, &message),
                };
                let time = time.or(declared);
                if time.is_none()
                    && let Err(status) = inst.variable(function, *r, access)
                {
                    return status;
                }
                match time.or_else(|| T::read(inst.model.values(), *r)) {
                    Some(x) => *slot = x,
                    None => {
                        return inst.fail(
                            function,
                            Fmi3Status::Error,
                            &format!("value reference {r} has no {access:?} value"),
                        );
                    }
                }
            }
            Fmi3Status::Ok
        },
    )
}

/// The body of fmi3SetFloat64/Int32/Int64/Boolean: every value is checked (settable in this
/// state, finite, in range) before any is written, so a refused call changes nothing.
///
/// # Safety
/// `c` as for `instance_mut`; `vr` and `value` valid for `nvr` elements (or `nvr == 0`).
unsafe fn set_values<M: Fmi3Model, T: Typed>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const T::In,
    n_values: usize,
) -> Fmi3Status {
    let (function, access) = (T::SET, T::ACCESS);
    // SAFETY: `c` as the standard specifies (the caller's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_arrays(
        instance,
        function,
        mask::SET,
        vr.is_null(),
        value.is_null(),
        nvr,
        n_values,
        |inst| {
            // SAFETY: both arrays hold `nvr` elements (the caller's contract), checked non-null
            // by `with_arrays`.
            let (refs, values) = unsafe { (slice(vr, nvr), slice(value, nvr)) };
            for (r, x) in refs.iter().zip(values) {
                if *r == TIME_VALUE_REFERENCE {
                    return inst.fail(
                        function,
                        Fmi3Status::Error,
                        &format!(
                            "cannot set time (value reference {r}): it is the independent variable"
                        ),
                    );
                }
                let v = match inst.variable(function, *r, access) {
                    Ok(v) => v,
                    Err(status) => return status,
                };
                if !inst.settable(v) {
                    return inst.refuse_set(function, v);
                }
                let Some(value) = T::value(*x) else {
                    return inst.fail(
                        function,
                        Fmi3Status::Error,
                        &format!("{} = {x} is out of the range of a 32-bit integer", v.name),
                    );
                };
                if let Err(status) = inst.check_range(function, v, value) {
                    return status;
                }
            }
            for (r, x) in refs.iter().zip(values) {
                let variable =
                    M::Values::index_of(*r).and_then(|i| M::DESCRIPTION.variables.get(i));
                let (Some(v), Some(value)) = (variable, T::value(*x)) else {
                    continue;
                };
                let Some(old) = write_value(inst.model.values_mut(), *r, value) else {
                    return inst.fail(
                        function,
                        Fmi3Status::Error,
                        &format!("value reference {r} has no {access:?} slot"),
                    );
                };
                let r = *r;
                if let Err(status) = inst.after_set(function, v, |m| {
                    write_value(m.values_mut(), r, old);
                }) {
                    return status;
                }
            }
            Fmi3Status::Ok
        },
    )
}

/// A typed `fmi3Get<Type>` or `fmi3Set<Type>`: the shared body for one type.
macro_rules! typed {
    ($(#[$doc:meta])* $name:ident = $body:ident::<$t:ty>($values:ty)) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// As the standard specifies.
        pub unsafe fn $name<M: Fmi3Model>(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            value: $values,
            n_values: usize,
        ) -> Fmi3Status {
            // SAFETY: the arrays as this function's contract says.
            unsafe { $body::<M, $t>(c, vr, nvr, value, n_values) }
        }
    };
}

typed!(
    /// Float64 values, and `time`.
    get_float64 = get_values::<Float64>(*mut f64)
);
typed!(get_int32 = get_values::<Int32>(*mut i32));
typed!(
    /// Enumerations are read with fmi3GetInt64.
    get_int64 = get_values::<Int64>(*mut i64)
);
typed!(get_boolean = get_values::<Boolean>(*mut Fmi3Boolean));
typed!(set_float64 = set_values::<Float64>(*const f64));
typed!(set_int32 = set_values::<Int32>(*const i32));
typed!(
    /// Enumerations are set with fmi3SetInt64; values beyond 32 bits are refused by name.
    set_int64 = set_values::<Int64>(*const i64)
);
typed!(
    /// Booleans are read as bytes (non-zero is true).
    set_boolean = set_values::<Boolean>(*const Fmi3BooleanIn)
);

//! fmi3Get/Set of Float64, Int32, Int64 (enumerations) and Boolean values: the variable table
//! decides what may be read or written, in which state, and in which range.

use super::{Instance, State, mask, slice, slice_mut, with_instance};
use crate::ffi::*;
use crate::{Fmi3Model, TIME_VALUE_REFERENCE};
use fmi2::description::{BaseType, Causality, Value, Variable};
use fmi2::model::VariableValues;
use fmi2::rules::{self, Refusal, SetPhase};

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
        let Some(index) = M::Values::index_of(vr) else {
            return Err(self.fail(
                function,
                Fmi3Status::Error,
                &format!("unknown value reference {vr}"),
            ));
        };
        let variable = &M::DESCRIPTION.variables[index];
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
            State::StepMode | State::EventMode => SetPhase::Stepping,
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
        rules::check_value(&M::DESCRIPTION, v, value).map_err(|(refusal, message)| {
            let status = match refusal {
                Refusal::Discard => Fmi3Status::Discard,
                Refusal::Error => Fmi3Status::Error,
            };
            self.fail(function, status, &message)
        })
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
        if matches!(self.state, State::StepMode | State::EventMode)
            && v.causality == Causality::Parameter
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

/// The body shared by fmi3GetFloat64/Int32/Int64/Boolean.
///
/// # Safety
/// `vr` and `value` valid for `nvr` elements (or `nvr == 0`).
#[allow(clippy::too_many_arguments)]
unsafe fn get_values<M: Fmi3Model, T: Copy>(
    c: Fmi3Instance,
    function: &'static str,
    access: Access,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut T,
    n_values: usize,
    read: impl Fn(&Instance<M>, u32) -> Option<T>,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, function, mask::GET, |inst| {
            if let Err(status) =
                check_arrays(inst, function, vr.is_null(), value.is_null(), nvr, n_values)
            {
                return status;
            }
            inst.refresh();
            let refs = slice(vr, nvr);
            let out = slice_mut(value, nvr);
            for (r, slot) in refs.iter().zip(out.iter_mut()) {
                if !(access == Access::Float64 && *r == TIME_VALUE_REFERENCE)
                    && let Err(status) = inst.variable(function, *r, access)
                {
                    return status;
                }
                match read(inst, *r) {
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
        })
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_float64<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut f64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get_values::<M, f64>(
            c,
            "fmi3GetFloat64",
            Access::Float64,
            vr,
            nvr,
            value,
            n_values,
            |inst, r| {
                if r == TIME_VALUE_REFERENCE {
                    Some(inst.time)
                } else {
                    inst.model.values().real(r)
                }
            },
        )
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_int32<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut i32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get_values::<M, i32>(
            c,
            "fmi3GetInt32",
            Access::Int32,
            vr,
            nvr,
            value,
            n_values,
            |inst, r| inst.model.values().integer(r),
        )
    }
}

/// Enumerations are read with fmi3GetInt64.
///
/// # Safety
/// As the standard specifies.
pub unsafe fn get_int64<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut i64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get_values::<M, i64>(
            c,
            "fmi3GetInt64",
            Access::Int64,
            vr,
            nvr,
            value,
            n_values,
            |inst, r| inst.model.values().integer(r).map(i64::from),
        )
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn get_boolean<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        get_values::<M, Fmi3Boolean>(
            c,
            "fmi3GetBoolean",
            Access::Boolean,
            vr,
            nvr,
            value,
            n_values,
            |inst, r| inst.model.values().boolean(r),
        )
    }
}

/// The get and set functions of the types these FMUs have no variables of (Float32, the other
/// integer widths, String, Binary, Clock): an empty call succeeds, any value reference is
/// refused with its real type named.
///
/// # Safety
/// `vr` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn no_variables_of_type<M: Fmi3Model>(
    c: Fmi3Instance,
    function: &'static str,
    access: Access,
    setter: bool,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    let allowed = if setter { mask::SET } else { mask::GET };
    unsafe {
        with_instance::<M>(c, function, allowed, |inst| {
            if nvr > 0 && vr.is_null() {
                return inst.fail(function, Fmi3Status::Error, "valueReferences[] is NULL");
            }
            match slice(vr, nvr).first() {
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
}

/// The body shared by fmi3SetFloat64/Int32/Int64/Boolean: every value is checked (settable in
/// this state, finite, in range) before any is written, so a refused call changes nothing.
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<M: Fmi3Model, T: Copy + core::fmt::Display>(
    c: Fmi3Instance,
    function: &'static str,
    access: Access,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const T,
    n_values: usize,
    as_value: impl Fn(T) -> Option<Value>,
    write: impl Fn(&mut M::Values, u32, Value) -> Option<Value>,
) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, function, mask::SET, |inst| {
            if let Err(status) =
                check_arrays(inst, function, vr.is_null(), value.is_null(), nvr, n_values)
            {
                return status;
            }
            let refs = slice(vr, nvr);
            let values = slice(value, nvr);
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
                let Some(value) = as_value(*x) else {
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
                let (Some(index), Some(value)) = (M::Values::index_of(*r), as_value(*x)) else {
                    continue;
                };
                let v = &M::DESCRIPTION.variables[index];
                let Some(old) = write(inst.model.values_mut(), *r, value) else {
                    return inst.fail(
                        function,
                        Fmi3Status::Error,
                        &format!("value reference {r} has no {access:?} slot"),
                    );
                };
                let r = *r;
                if let Err(status) = inst.after_set(function, v, |m| {
                    write(m.values_mut(), r, old);
                }) {
                    return status;
                }
            }
            Fmi3Status::Ok
        })
    }
}

fn write_real<V: VariableValues>(vals: &mut V, r: u32, x: Value) -> Option<Value> {
    let slot = vals.real_mut(r)?;
    let old = *slot;
    if let Value::Real(x) = x {
        *slot = x;
    }
    Some(Value::Real(old))
}

fn write_integer<V: VariableValues>(vals: &mut V, r: u32, x: Value) -> Option<Value> {
    let slot = vals.integer_mut(r)?;
    let old = *slot;
    if let Value::Integer(x) = x {
        *slot = x;
    }
    Some(Value::Integer(old))
}

fn write_boolean<V: VariableValues>(vals: &mut V, r: u32, x: Value) -> Option<Value> {
    let slot = vals.boolean_mut(r)?;
    let old = *slot;
    if let Value::Boolean(x) = x {
        *slot = x;
    }
    Some(Value::Boolean(old))
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_float64<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const f64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        set_values::<M, f64>(
            c,
            "fmi3SetFloat64",
            Access::Float64,
            vr,
            nvr,
            value,
            n_values,
            |x| Some(Value::Real(x)),
            write_real,
        )
    }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_int32<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const i32,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        set_values::<M, i32>(
            c,
            "fmi3SetInt32",
            Access::Int32,
            vr,
            nvr,
            value,
            n_values,
            |x| Some(Value::Integer(x)),
            write_integer,
        )
    }
}

/// Enumerations are set with fmi3SetInt64; values beyond 32 bits are refused by name.
///
/// # Safety
/// As the standard specifies.
pub unsafe fn set_int64<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const i64,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        set_values::<M, i64>(
            c,
            "fmi3SetInt64",
            Access::Int64,
            vr,
            nvr,
            value,
            n_values,
            |x| i32::try_from(x).ok().map(Value::Integer),
            write_integer,
        )
    }
}

/// # Safety
/// As the standard specifies; booleans are read as bytes (non-zero is true).
pub unsafe fn set_boolean<M: Fmi3Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const Fmi3BooleanIn,
    n_values: usize,
) -> Fmi3Status {
    unsafe {
        set_values::<M, Fmi3BooleanIn>(
            c,
            "fmi3SetBoolean",
            Access::Boolean,
            vr,
            nvr,
            value,
            n_values,
            |b| Some(Value::Boolean(b != 0)),
            write_boolean,
        )
    }
}

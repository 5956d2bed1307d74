//! Get and set of values against the variable table: the table decides what may be read or
//! written, in which state, and in which range. One body per direction for every standard and
//! type; a standard describes each of its typed functions with a [`ValueType`].

use super::{Instance, Standard, State, Status, instance_mut, run};
use crate::description::{BaseType, Causality, Value, Variable};
use crate::model::{Model, VariableValues};
use crate::raw;
use crate::rules::{self, SetPhase};
use core::ffi::c_void;
use core::marker::PhantomData;
use core::slice;

/// One typed get/set pair of a standard, as its C API passes the values.
pub trait ValueType {
    /// What the get function writes.
    type Out: Copy;
    /// What the set function reads.
    type In: Copy + core::fmt::Display;
    /// Its name and its functions' names.
    type Names: TypeNames;
    /// Whether a table variable of this base type is read and written with this type.
    fn matches(t: BaseType) -> bool;
    /// The value of `vr`, or `None` if it has no value of this type.
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<Self::Out>;
    /// The table's value of `x`, or `None` if it does not fit (an Int64 beyond 32 bits).
    fn value(x: Self::In) -> Option<Value>;
    /// Writes `x` into the slot of `vr` of this type: `false` if there is none (or `x` does
    /// not fit). Typed, so that a set writes its slot without going through [`Value`].
    fn write<V: VariableValues>(values: &mut V, vr: u32, x: Self::In) -> bool;
    /// The independent variable, for the one type that reads it.
    fn time(_t: f64) -> Option<Self::Out> {
        None
    }
    /// A Real declared beside the table (`Model::declared_real`), for the one type that reads
    /// it.
    fn declared(_x: f64) -> Option<Self::Out> {
        None
    }
}

/// The names one standard gives a typed get/set pair, for its messages (made by
/// [`type_names!`](crate::type_names)).
pub trait TypeNames {
    /// The type ("Real", "Float64").
    const NAME: &'static str;
    const GET: &'static str;
    const SET: &'static str;
}

/// `type_names!("fmi2": RealNames = "Real", ...)`: for each type, a marker naming its get and
/// set functions (`fmi2GetReal`, `fmi2SetReal`), for the value types of this module.
#[macro_export]
macro_rules! type_names {
    ($prefix:literal: $($(#[$doc:meta])* $marker:ident = $name:literal),* $(,)?) => {$(
        $(#[$doc])*
        pub enum $marker {}
        impl $crate::instance::values::TypeNames for $marker {
            const NAME: &'static str = $name;
            const GET: &'static str = concat!($prefix, "Get", $name);
            const SET: &'static str = concat!($prefix, "Set", $name);
        }
    )*};
}

/// A standard's C boolean in its get (`Out`) or set (`In`) functions.
pub trait CBoolean: Copy + core::fmt::Display {
    fn from_bool(b: bool) -> Self;
    /// Non-zero is true.
    fn is_true(self) -> bool;
}

impl CBoolean for i32 {
    fn from_bool(b: bool) -> Self {
        i32::from(b)
    }
    fn is_true(self) -> bool {
        self != 0
    }
}

impl CBoolean for u8 {
    fn from_bool(b: bool) -> Self {
        u8::from(b)
    }
    fn is_true(self) -> bool {
        self != 0
    }
}

impl CBoolean for bool {
    fn from_bool(b: bool) -> Self {
        b
    }
    fn is_true(self) -> bool {
        self
    }
}

/// The Reals of the table (FMI 2.0 Real, FMI 3.0 Float64), `time` where the standard reads it,
/// and the Reals declared beside the table.
pub struct Float64<N>(PhantomData<N>);

/// The Integers of the table (FMI 2.0 Integer, FMI 3.0 Int32); with `ENUMERATIONS`, the
/// enumerations too (FMI 2.0 reads and writes them as Integer).
pub struct Int32<N, const ENUMERATIONS: bool>(PhantomData<N>);

/// The enumerations, whose values are 32-bit in the table, as 64-bit integers (FMI 3.0 Int64):
/// a value beyond 32 bits does not fit.
pub struct Int64<N>(PhantomData<N>);

/// The Booleans of the table, as the standard's C types carry them.
pub struct Boolean<N, Out, In>(PhantomData<(N, Out, In)>);

impl<N: TypeNames> ValueType for Float64<N> {
    type Out = f64;
    type In = f64;
    type Names = N;
    fn matches(t: BaseType) -> bool {
        t == BaseType::Real
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<f64> {
        values.real(vr)
    }
    fn value(x: f64) -> Option<Value> {
        Some(Value::Real(x))
    }
    #[inline(always)]
    fn write<V: VariableValues>(values: &mut V, vr: u32, x: f64) -> bool {
        values.real_mut(vr).map(|slot| *slot = x).is_some()
    }
    fn time(t: f64) -> Option<f64> {
        Some(t)
    }
    fn declared(x: f64) -> Option<f64> {
        Some(x)
    }
}

impl<N: TypeNames, const ENUMERATIONS: bool> ValueType for Int32<N, ENUMERATIONS> {
    type Out = i32;
    type In = i32;
    type Names = N;
    fn matches(t: BaseType) -> bool {
        match t {
            BaseType::Integer => true,
            BaseType::Enumeration(_) => ENUMERATIONS,
            _ => false,
        }
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<i32> {
        values.integer(vr)
    }
    fn value(x: i32) -> Option<Value> {
        Some(Value::Integer(x))
    }
    #[inline(always)]
    fn write<V: VariableValues>(values: &mut V, vr: u32, x: i32) -> bool {
        values.integer_mut(vr).map(|slot| *slot = x).is_some()
    }
}

impl<N: TypeNames> ValueType for Int64<N> {
    type Out = i64;
    type In = i64;
    type Names = N;
    fn matches(t: BaseType) -> bool {
        matches!(t, BaseType::Enumeration(_))
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<i64> {
        values.integer(vr).map(i64::from)
    }
    fn value(x: i64) -> Option<Value> {
        i32::try_from(x).ok().map(Value::Integer)
    }
    #[inline(always)]
    fn write<V: VariableValues>(values: &mut V, vr: u32, x: i64) -> bool {
        match (i32::try_from(x), values.integer_mut(vr)) {
            (Ok(x), Some(slot)) => {
                *slot = x;
                true
            }
            _ => false,
        }
    }
}

impl<N: TypeNames, Out: CBoolean, In: CBoolean> ValueType for Boolean<N, Out, In> {
    type Out = Out;
    type In = In;
    type Names = N;
    fn matches(t: BaseType) -> bool {
        t == BaseType::Boolean
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<Out> {
        values.boolean(vr).map(Out::from_bool)
    }
    fn value(b: In) -> Option<Value> {
        Some(Value::Boolean(b.is_true()))
    }
    #[inline(always)]
    fn write<V: VariableValues>(values: &mut V, vr: u32, b: In) -> bool {
        values
            .boolean_mut(vr)
            .map(|slot| *slot = b.is_true())
            .is_some()
    }
}

impl<S: Standard, M: Model> Instance<S, M> {
    /// The table variable behind `vr`, if it is read and written as `wanted` (`matches`).
    #[inline(always)]
    pub fn variable(
        &self,
        function: &str,
        vr: u32,
        wanted: &str,
        matches: impl FnOnce(BaseType) -> bool,
    ) -> Result<&'static Variable, Status> {
        match M::Values::index_of(vr).and_then(|i| M::DESCRIPTION.variables.get(i)) {
            Some(variable) if matches(variable.base_type) => Ok(variable),
            found => Err(self.refuse_reference(function, vr, wanted, found)),
        }
    }

    /// Logs why `vr` is not a variable of type `wanted` (off the hot path).
    #[cold]
    fn refuse_reference(
        &self,
        function: &str,
        vr: u32,
        wanted: &str,
        found: Option<&Variable>,
    ) -> Status {
        let message = match found {
            None => format!("unknown value reference {vr}"),
            Some(variable) => format!(
                "value reference {vr} ({}) is of type {}, not {wanted}",
                variable.name,
                S::type_name(variable.base_type)
            ),
        };
        self.fail(function, Status::Error, &message)
    }

    /// Whether the standard lets the importer set `v` in the current state.
    #[inline(always)]
    fn settable(&self, v: &Variable) -> bool {
        let phase = match self.state {
            State::Instantiated | State::InitializationMode => SetPhase::Configuring,
            State::StepMode | State::EventMode | State::ClockActivationMode => SetPhase::Stepping,
            State::ContinuousTimeMode => SetPhase::ContinuousTime,
            _ => SetPhase::Closed,
        };
        rules::settable(v, phase)
    }

    #[cold]
    fn refuse_set(&self, function: &str, v: &Variable) -> Status {
        let message = rules::refuse_set_message(v, S::state_name(self.state));
        self.fail(function, Status::Error, &message)
    }

    /// Checks one value of a set: a variable of this type, settable in this state, of the
    /// table's type, finite and in range. `Ok(true)` for a parameter.
    #[inline(always)]
    fn check_set<T: ValueType>(&self, r: u32, x: T::In) -> Result<bool, Status> {
        let function = T::Names::SET;
        if S::TIME_VALUE_REFERENCE == Some(r) {
            return Err(self.fail(
                function,
                Status::Error,
                &format!("cannot set time (value reference {r}): it is the independent variable"),
            ));
        }
        let v = self.variable(function, r, T::Names::NAME, T::matches)?;
        if !self.settable(v) {
            return Err(self.refuse_set(function, v));
        }
        let Some(value) = T::value(x) else {
            return Err(self.fail(
                function,
                Status::Error,
                &format!("{} = {x} is out of the range of a 32-bit integer", v.name),
            ));
        };
        rules::check_value(M::DESCRIPTION, v, value).map_err(|(refusal, message)| {
            self.fail(function, Status::refusing(refusal), &message)
        })?;
        Ok(v.causality == Causality::Parameter)
    }

    /// The value of `r` as `T`: the independent variable where the standard has it, a table
    /// variable, or a Real declared beside the table (the derivatives and, where the standard
    /// declares them as variables, the event indicators); `None` if it is none of these.
    #[inline(always)]
    fn value_of<T: ValueType>(&self, r: u32) -> Option<Result<T::Out, String>> {
        if S::TIME_VALUE_REFERENCE == Some(r)
            && let Some(t) = T::time(self.time)
        {
            return Some(Ok(t));
        }
        if let Some(x) = T::read(self.model.values(), r) {
            return Some(Ok(x));
        }
        if M::Values::index_of(r).is_some() {
            return None;
        }
        let declared = self
            .model
            .declared_real(self.time, r, S::EVENT_INDICATOR_VARIABLES)?;
        Some(declared.and_then(|x| {
            T::declared(x).ok_or_else(|| {
                format!(
                    "value reference {r} is of type {}, not {}",
                    S::type_name(BaseType::Real),
                    T::Names::NAME
                )
            })
        }))
    }

    /// Reads `refs` into `out`.
    #[inline(always)]
    pub fn get_values<T: ValueType>(&mut self, refs: &[u32], out: &mut [T::Out]) -> Status {
        let function = T::Names::GET;
        self.refresh();
        for (r, slot) in refs.iter().zip(out.iter_mut()) {
            match self.value_of::<T>(*r) {
                Some(Ok(x)) => *slot = x,
                Some(Err(message)) => return self.fail(function, Status::Error, &message),
                None => {
                    // The table lookup is needed only to say why `r` is refused.
                    if let Err(status) = self.variable(function, *r, T::Names::NAME, T::matches) {
                        return status;
                    }
                    return self.fail(
                        function,
                        Status::Error,
                        &format!("value reference {r} has no {} value", T::Names::NAME),
                    );
                }
            }
        }
        Status::Ok
    }

    /// Sets `refs` to `values` atomically: every value is checked (settable in this state, of
    /// its type, finite, in range) before any is written, and a tunable parameter set while
    /// stepping that the model's check refuses restores every value of the call. So a refused
    /// call changes nothing.
    #[inline(always)]
    pub fn set_values<T: ValueType>(&mut self, refs: &[u32], values: &[T::In]) -> Status {
        let mut parameters = false;
        for (r, x) in refs.iter().zip(values) {
            match self.check_set::<T>(*r, *x) {
                Ok(parameter) => parameters |= parameter,
                Err(status) => return status,
            }
        }
        if parameters
            && matches!(
                self.state,
                State::StepMode | State::EventMode | State::ClockActivationMode
            )
        {
            return self.tune::<T>(refs, values);
        }
        if let Err(status) = self.write_values::<T>(refs, values) {
            return status;
        }
        self.mark_dirty();
        Status::Ok
    }

    /// Writes values `check_set` passed; `Err` (logged) for a value reference without a slot of
    /// the type, after the values before it were written.
    #[inline(always)]
    fn write_values<T: ValueType>(&mut self, refs: &[u32], values: &[T::In]) -> Result<(), Status> {
        for (r, x) in refs.iter().zip(values) {
            if !T::write(self.model.values_mut(), *r, *x) {
                return Err(self.fail(
                    T::Names::SET,
                    Status::Error,
                    &format!("value reference {r} has no {} slot", T::Names::NAME),
                ));
            }
        }
        Ok(())
    }

    /// The set of a call with a tunable parameter while stepping: from a copy of the values,
    /// restored if a write or the model's check of the parameters fails. Out of line: the
    /// copy is never taken on the inputs' hot path.
    #[cold]
    #[inline(never)]
    fn tune<T: ValueType>(&mut self, refs: &[u32], values: &[T::In]) -> Status {
        let before = self.model.values().clone();
        if let Err(status) = self.write_values::<T>(refs, values) {
            *self.model.values_mut() = before;
            return status;
        }
        self.mark_dirty();
        if let Err(e) = self.model.check_parameters() {
            *self.model.values_mut() = before;
            return self.model_error(T::Names::SET, &e);
        }
        self.model.parameters_changed();
        Status::Ok
    }
}

/// Whether the arrays pass the checks every get and set starts with: non-null arrays, and
/// one value per value reference (every variable of these FMUs is a scalar; FMI 2.0 passes
/// `n_values = nvr`). Two comparisons on the importer's every-step call; the refusal
/// ([`refuse_arrays`]) is out of line.
#[inline(always)]
fn arrays_pass(null: bool, nvr: usize, n_values: usize) -> bool {
    !(nvr > 0 && null) && n_values == nvr
}

/// Why the arrays fail [`arrays_pass`].
#[cold]
#[inline(never)]
fn refuse_arrays<S: Standard, M: Model>(
    inst: &Instance<S, M>,
    function: &str,
    null: bool,
    nvr: usize,
    n_values: usize,
) -> Status {
    if nvr > 0 && null {
        return inst.fail(function, Status::Error, S::NULL_ARRAYS);
    }
    inst.fail(
        function,
        Status::Error,
        &format!(
            "nValues = {n_values} but nValueReferences = {nvr}: every variable of this FMU is a scalar"
        ),
    )
}

/// A typed get of either standard, allowed in `allowed`.
///
/// # Safety
/// `c` as for `instance_mut`; `vr` and `value` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn get<S: Standard, M: Model, T: ValueType>(
    c: *mut c_void,
    allowed: u16,
    vr: *const u32,
    nvr: usize,
    value: *mut T::Out,
    n_values: usize,
) -> Status {
    // SAFETY: `c` as the caller's contract says.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, T::Names::GET, allowed, |inst| {
        let null = vr.is_null() || value.is_null();
        if !arrays_pass(null, nvr, n_values) {
            return refuse_arrays(inst, T::Names::GET, null, nvr, n_values);
        }
        if nvr == 1 {
            // SAFETY: one element each (the caller's contract), checked non-null; `value` is
            // the importer's output, aliased by neither.
            let (r, out) = unsafe { (&*vr, &mut *value) };
            // The importer's every-step get of one output: a body of its own, without loops.
            return inst.get_values::<T>(slice::from_ref(r), slice::from_mut(out));
        }
        // SAFETY: both arrays hold `nvr` elements (the caller's contract), checked
        // non-null; `value` is the importer's output array, aliased by neither.
        let (refs, out) = unsafe { (raw::slice(vr, nvr), raw::slice_mut(value, nvr)) };
        inst.get_values::<T>(refs, out)
    })
}

/// A typed set of either standard, allowed in `allowed`.
///
/// # Safety
/// `c` as for `instance_mut`; `vr` and `value` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn set<S: Standard, M: Model, T: ValueType>(
    c: *mut c_void,
    allowed: u16,
    vr: *const u32,
    nvr: usize,
    value: *const T::In,
    n_values: usize,
) -> Status {
    // SAFETY: `c` as the caller's contract says.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, T::Names::SET, allowed, |inst| {
        let null = vr.is_null() || value.is_null();
        if !arrays_pass(null, nvr, n_values) {
            return refuse_arrays(inst, T::Names::SET, null, nvr, n_values);
        }
        if nvr == 1 {
            // SAFETY: one element each (the caller's contract), checked non-null.
            let (r, x) = unsafe { (&*vr, &*value) };
            // The importer's every-step set of one input: a body of its own, without loops.
            return inst.set_values::<T>(slice::from_ref(r), slice::from_ref(x));
        }
        // SAFETY: both arrays hold `nvr` elements (the caller's contract), checked non-null.
        let (refs, values) = unsafe { (raw::slice(vr, nvr), raw::slice(value, nvr)) };
        inst.set_values::<T>(refs, values)
    })
}

/// The get and set functions of a type the FMU has no variables of: an empty call succeeds,
/// any value reference is refused with its real type named.
///
/// # Safety
/// `c` as for `instance_mut`; `vr` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn no_variables_of_type<S: Standard, M: Model>(
    c: *mut c_void,
    function: &str,
    type_name: &str,
    allowed: u16,
    vr: *const u32,
    nvr: usize,
    value_null: bool,
) -> Status {
    // SAFETY: `c` as the caller's contract says.
    let instance = unsafe { instance_mut::<S, M>(c) };
    run(instance, function, allowed, |inst| {
        if nvr > 0 && (vr.is_null() || value_null) {
            return inst.fail(function, Status::Error, S::NULL_ARRAYS);
        }
        // SAFETY: `vr` holds `nvr` elements (the contract), checked non-null if nvr > 0.
        match unsafe { raw::slice(vr, nvr) }.first() {
            None => Status::Ok,
            Some(&r) if S::TIME_VALUE_REFERENCE == Some(r) => inst.fail(
                function,
                Status::Error,
                &format!(
                    "value reference {r} (time) is of type {}, not {type_name}",
                    S::type_name(BaseType::Real)
                ),
            ),
            Some(&r) => match inst.variable(function, r, type_name, |_| false) {
                Err(status) => status,
                Ok(_) => Status::Error,
            },
        }
    })
}

//! fmi2Get/Set of Real, Integer and Boolean values: the FMI 2.0 types as the core's get and set
//! bodies read and write them (`fmi_core::instance::values`).

use super::{Fmi2, mask};
use crate::ffi::*;
use fmi_core::description::{BaseType, Value};
use fmi_core::instance::values::{self as core_values, ValueType};
use fmi_core::model::{Model, VariableValues};

/// fmi2Real.
pub enum Real {}
/// fmi2Integer, also for enumerations.
pub enum Integer {}
/// fmi2Boolean.
pub enum Boolean {}

impl ValueType for Real {
    type Out = f64;
    type In = f64;
    const NAME: &'static str = "Real";
    const GET: &'static str = "fmi2GetReal";
    const SET: &'static str = "fmi2SetReal";
    fn matches(t: BaseType) -> bool {
        t == BaseType::Real
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<f64> {
        values.real(vr)
    }
    fn value(x: f64) -> Option<Value> {
        Some(Value::Real(x))
    }
    fn declared(x: f64) -> Option<f64> {
        Some(x)
    }
}

impl ValueType for Integer {
    type Out = Fmi2Integer;
    type In = Fmi2Integer;
    const NAME: &'static str = "Integer";
    const GET: &'static str = "fmi2GetInteger";
    const SET: &'static str = "fmi2SetInteger";
    fn matches(t: BaseType) -> bool {
        matches!(t, BaseType::Integer | BaseType::Enumeration(_))
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<Fmi2Integer> {
        values.integer(vr)
    }
    fn value(x: Fmi2Integer) -> Option<Value> {
        Some(Value::Integer(x))
    }
}

impl ValueType for Boolean {
    type Out = Fmi2Boolean;
    type In = Fmi2Boolean;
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
    fn value(x: Fmi2Boolean) -> Option<Value> {
        Some(Value::Boolean(x != FMI2_FALSE))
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
    value: *mut T::Out,
) -> Fmi2Status {
    // SAFETY: as this function's contract says.
    unsafe { core_values::get::<Fmi2, M, T>(c, mask::GET, vr, nvr, value, nvr) }.into()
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
    value: *const T::In,
) -> Fmi2Status {
    // SAFETY: as this function's contract says.
    unsafe { core_values::set::<Fmi2, M, T>(c, mask::SET, vr, nvr, value, nvr) }.into()
}

/// fmi2GetString and fmi2SetString: these FMUs have no String variables, so every value
/// reference is refused.
///
/// # Safety
/// `c` as the standard specifies; `vr` valid for `nvr` elements (or `nvr == 0`).
pub unsafe fn no_strings<M: Model>(
    c: Fmi2Component,
    function: &'static str,
    allowed: u16,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value_null: bool,
) -> Fmi2Status {
    // SAFETY: as this function's contract says.
    unsafe {
        core_values::no_variables_of_type::<Fmi2, M>(
            c, function, "String", allowed, vr, nvr, value_null,
        )
    }
    .into()
}

/// A typed `fmi2Get<Type>` or `fmi2Set<Type>` with the standard's signature.
macro_rules! typed {
    ($name:ident = $body:ident::<$t:ty>($values:ty)) => {
        /// # Safety
        /// As the standard specifies.
        pub unsafe fn $name<M: Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: $values,
        ) -> Fmi2Status {
            // SAFETY: the arrays as this function's contract says.
            unsafe { $body::<M, $t>(c, vr, nvr, value) }
        }
    };
}

typed!(get_real = get::<Real>(*mut f64));
typed!(get_integer = get::<Integer>(*mut Fmi2Integer));
typed!(get_boolean = get::<Boolean>(*mut Fmi2Boolean));
typed!(set_real = set::<Real>(*const f64));
typed!(set_integer = set::<Integer>(*const Fmi2Integer));
typed!(set_boolean = set::<Boolean>(*const Fmi2Boolean));

/// # Safety
/// As the standard specifies.
pub unsafe fn get_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    let null = value.is_null();
    // SAFETY: as this function's contract says.
    unsafe { no_strings::<M>(c, "fmi2GetString", mask::GET, vr, nvr, null) }
}

/// # Safety
/// As the standard specifies.
pub unsafe fn set_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    let null = value.is_null();
    // SAFETY: as this function's contract says.
    unsafe { no_strings::<M>(c, "fmi2SetString", mask::SET, vr, nvr, null) }
}

//! fmi3Get/Set of Float64, Int32, Int64 (enumerations) and Boolean values: the FMI 3.0 types as
//! the core's get and set bodies read and write them (`fmi_core::instance::values`).

use super::{Fmi3, mask};
use crate::Fmi3Model;
use crate::ffi::*;
use fmi_core::description::{BaseType, Value};
use fmi_core::instance::values::{self as core_values, ValueType};
use fmi_core::model::VariableValues;

/// The variable types of the FMI 3.0 get/set functions these FMUs have no variables of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Float32,
    Int8,
    UInt8,
    Int16,
    UInt16,
    UInt32,
    UInt64,
    String,
    Binary,
    Clock,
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
    let name = format!("{access:?}");
    // SAFETY: as this function's contract says.
    unsafe {
        core_values::no_variables_of_type::<Fmi3, M>(c, function, &name, allowed, vr, nvr, false)
    }
    .into()
}

/// fmi3Float64, and `time`.
pub enum Float64 {}
/// fmi3Int32.
pub enum Int32 {}
/// fmi3Int64: the enumerations, whose values are 32-bit in the table.
pub enum Int64 {}
/// fmi3Boolean.
pub enum Boolean {}

impl ValueType for Float64 {
    type Out = f64;
    type In = f64;
    const NAME: &'static str = "Float64";
    const GET: &'static str = "fmi3GetFloat64";
    const SET: &'static str = "fmi3SetFloat64";
    fn matches(t: BaseType) -> bool {
        t == BaseType::Real
    }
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

impl ValueType for Int32 {
    type Out = i32;
    type In = i32;
    const NAME: &'static str = "Int32";
    const GET: &'static str = "fmi3GetInt32";
    const SET: &'static str = "fmi3SetInt32";
    fn matches(t: BaseType) -> bool {
        t == BaseType::Integer
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<i32> {
        values.integer(vr)
    }
    fn value(x: i32) -> Option<Value> {
        Some(Value::Integer(x))
    }
}

impl ValueType for Int64 {
    type Out = i64;
    type In = i64;
    const NAME: &'static str = "Int64";
    const GET: &'static str = "fmi3GetInt64";
    const SET: &'static str = "fmi3SetInt64";
    fn matches(t: BaseType) -> bool {
        matches!(t, BaseType::Enumeration(_))
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<i64> {
        values.integer(vr).map(i64::from)
    }
    fn value(x: i64) -> Option<Value> {
        i32::try_from(x).ok().map(Value::Integer)
    }
}

impl ValueType for Boolean {
    type Out = Fmi3Boolean;
    type In = Fmi3BooleanIn;
    const NAME: &'static str = "Boolean";
    const GET: &'static str = "fmi3GetBoolean";
    const SET: &'static str = "fmi3SetBoolean";
    fn matches(t: BaseType) -> bool {
        t == BaseType::Boolean
    }
    fn read<V: VariableValues>(values: &V, vr: u32) -> Option<Fmi3Boolean> {
        values.boolean(vr)
    }
    /// Booleans are read as bytes: non-zero is true.
    fn value(b: Fmi3BooleanIn) -> Option<Value> {
        Some(Value::Boolean(b != 0))
    }
}

/// A typed `fmi3Get<Type>` or `fmi3Set<Type>`: the core's body for one type.
macro_rules! typed {
    ($(#[$doc:meta])* $name:ident = $body:ident::<$t:ty>($values:ty, $allowed:expr)) => {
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
            unsafe { core_values::$body::<Fmi3, M, $t>(c, $allowed, vr, nvr, value, n_values) }
                .into()
        }
    };
}

typed!(
    /// Float64 values, and `time`.
    get_float64 = get::<Float64>(*mut f64, mask::GET)
);
typed!(get_int32 = get::<Int32>(*mut i32, mask::GET));
typed!(
    /// Enumerations are read with fmi3GetInt64.
    get_int64 = get::<Int64>(*mut i64, mask::GET)
);
typed!(get_boolean = get::<Boolean>(*mut Fmi3Boolean, mask::GET));
typed!(set_float64 = set::<Float64>(*const f64, mask::SET));
typed!(set_int32 = set::<Int32>(*const i32, mask::SET));
typed!(
    /// Enumerations are set with fmi3SetInt64; values beyond 32 bits are refused by name.
    set_int64 = set::<Int64>(*const i64, mask::SET)
);
typed!(
    /// Booleans are read as bytes (non-zero is true); the whole call is refused or written.
    set_boolean = set::<Boolean>(*const Fmi3BooleanIn, mask::SET)
);

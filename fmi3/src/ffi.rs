//! The C types of the FMI 3.0 API (fmi3PlatformTypes.h, fmi3FunctionTypes.h).

use core::ffi::{c_char, c_void};

pub type Fmi3Instance = *mut c_void;
pub type Fmi3InstanceEnvironment = *mut c_void;
pub type Fmi3FmuState = *mut c_void;
pub type Fmi3ValueReference = u32;
pub type Fmi3String = *const c_char;
pub type Fmi3Byte = u8;
pub type Fmi3Binary = *const Fmi3Byte;
/// `fmi3Boolean` is C `bool`. Values coming from the master are read through `u8` (any non-zero
/// byte is true), so that a stray byte is never an invalid Rust `bool`.
pub type Fmi3Boolean = bool;
pub type Fmi3BooleanIn = u8;
pub type Fmi3Clock = bool;

/// `fmi3Status`: a C enum with the core's values (FMI 3.0 has no status beyond Fatal), so the
/// core's status is passed to the importer as it is.
pub type Fmi3Status = fmi_core::Status;

/// `fmi3DependencyKind`, `fmi3IntervalQualifier`: C enums, passed as int.
pub type Fmi3DependencyKind = core::ffi::c_int;
pub type Fmi3IntervalQualifier = core::ffi::c_int;

/// `void logMessage(instanceEnvironment, status, category, message)`: in FMI 3.0 the message is
/// plain text, not a printf format.
pub type Fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, Fmi3String)>;
pub type Fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        Fmi3InstanceEnvironment,
        f64,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut f64,
    ),
>;
pub type Fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(Fmi3InstanceEnvironment)>;
pub type Fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type Fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

pub const VERSION: &core::ffi::CStr = c"3.0";

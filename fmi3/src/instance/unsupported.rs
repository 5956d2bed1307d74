//! The functions of the capabilities these FMUs declare absent.

use super::{Fmi3, mask};
use crate::Fmi3Model;
use crate::ffi::*;
use fmi_core::instance as core_instance;

/// Every function of a capability these FMUs declare absent: fmi3Error and a message naming
/// the attribute of modelDescription.xml that says so.
///
/// # Safety
/// `c` as for `instance_mut`.
pub unsafe fn unsupported<M: Fmi3Model>(c: Fmi3Instance, function: &str, why: &str) -> Fmi3Status {
    let why = format!("not supported: {why}");
    // SAFETY: `c` as the standard specifies (this function's contract).
    unsafe { core_instance::unsupported::<Fmi3, M>(c, function, mask::ANY, &why) }
}

//! The functions of the capabilities these FMUs declare absent.

use super::{instance_mut, mask, with_instance};
use crate::Fmi3Model;
use crate::ffi::*;

/// Every function of a capability these FMUs declare absent: fmi3Error and a message naming
/// the attribute of modelDescription.xml that says so.
///
/// # Safety
/// `c` as for `instance_mut`.
pub unsafe fn unsupported<M: Fmi3Model>(c: Fmi3Instance, function: &str, why: &str) -> Fmi3Status {
    // SAFETY: `c` as the standard specifies (this function's contract).
    let instance = unsafe { instance_mut::<M>(c) };
    with_instance(instance, function, mask::ANY, |inst| {
        inst.fail(
            function,
            Fmi3Status::Error,
            &format!("not supported: {why}"),
        )
    })
}

//! The functions of the capabilities these FMUs declare absent.

use super::{mask, with_instance};
use crate::Fmi3Model;
use crate::ffi::*;

/// Every function of a capability these FMUs declare absent: fmi3Error and a message naming
/// the attribute of modelDescription.xml that says so.
///
/// # Safety
/// `c` as for `with_instance`.
pub unsafe fn unsupported<M: Fmi3Model>(c: Fmi3Instance, function: &str, why: &str) -> Fmi3Status {
    unsafe {
        with_instance::<M>(c, function, mask::ANY, |inst| {
            inst.fail(
                function,
                Fmi3Status::Error,
                &format!("not supported: {why}"),
            )
        })
    }
}

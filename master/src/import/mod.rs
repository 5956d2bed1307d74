//! The FMUs: FMI 2.0 and 3.0 archives unpacked, their descriptions read (by
//! `fmi_description`), their binaries loaded and called through the FMI C API.

pub mod archive;
pub mod clocked;
pub mod fmu;
pub mod locate;

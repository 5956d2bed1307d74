//! The controller's FMI 3.0 Scheduled Execution FMU (`fmi3/tsmcspo_clocked.fmu`) behind the
//! loop's controller slave: the loop's `do_step(t, h)` becomes `fmi3ActivateModelPartition`
//! of the clock at t, with h the clock's interval.
//!
//! The `fmi` crate's FMI 3.0 import (0.8) refuses the standard's `BaseUnit` attribute `A` and
//! `Float64` attributes `unit`/`displayUnit` in its schema (the README's known importer
//! limitation), so the archive is unpacked here and its library driven through the crate's raw
//! FMI 3.0 binding. The variables are those of the Co-Simulation controller (the same table); only the
//! clock, the token and the Int32 variables are read from the clocked description.

use crate::Result;
use fmi::fmi3::binding::{self, Fmi3Binding, fmi3Instance, fmi3Status};
use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char, c_void};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

const OK: fmi3Status = binding::fmi3Status_fmi3OK;
const WARNING: fmi3Status = binding::fmi3Status_fmi3Warning;

/// The value of `name` in the first `<element ...>` tag of `xml` that has `key="value"`.
fn attribute_of(xml: &str, element: &str, key: Option<(&str, &str)>, name: &str) -> Option<String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    loop {
        match reader.read_event().ok()? {
            quick_xml::events::Event::Eof => return None,
            quick_xml::events::Event::Empty(e) | quick_xml::events::Event::Start(e)
                if e.name().as_ref() == element.as_bytes() =>
            {
                let get = |k: &str| {
                    e.try_get_attribute(k)
                        .ok()
                        .flatten()
                        .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
                };
                if key.is_none_or(|(k, v)| get(k).as_deref() == Some(v)) {
                    return get(name);
                }
            }
            _ => {}
        }
    }
}

/// The value references of the `Int32` variables (set with fmi3SetInt32; the enumerations go
/// through fmi3SetInt64).
fn int32_value_references(xml: &str) -> HashSet<u32> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut out = HashSet::new();
    while let Ok(event) = reader.read_event() {
        match event {
            quick_xml::events::Event::Eof => break,
            quick_xml::events::Event::Empty(e) if e.name().as_ref() == b"Int32" => {
                if let Some(vr) = e
                    .try_get_attribute("valueReference")
                    .ok()
                    .flatten()
                    .and_then(|a| a.unescape_value().ok()?.parse().ok())
                {
                    out.insert(vr);
                }
            }
            _ => {}
        }
    }
    out
}

/// Forwards warnings and errors of the FMU to stderr, as the FMI 2.0 slaves' logger does.
unsafe extern "C" fn log_to_stderr(
    _env: *mut c_void,
    status: fmi3Status,
    _category: *const c_char,
    message: *const c_char,
) {
    if status >= WARNING && !message.is_null() {
        // SAFETY: the FMU passes a NUL-terminated message.
        let text = unsafe { CStr::from_ptr(message) }.to_string_lossy();
        eprintln!("fmu: {text}");
    }
}

/// A loaded Scheduled Execution controller FMU; the unpacked archive is removed on drop.
pub struct ClockedFmu {
    path: PathBuf,
    dir: PathBuf,
    lib: Fmi3Binding,
    token: CString,
    clock: u32,
    int32: HashSet<u32>,
}

impl ClockedFmu {
    pub fn load(path: &Path) -> Result<ClockedFmu> {
        static UNPACKED: AtomicU64 = AtomicU64::new(0);
        let archive = std::fs::File::open(path)
            .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
        let mut zip = zip::ZipArchive::new(archive)
            .map_err(|e| format!("{} is not an FMU archive: {e}", path.display()))?;
        let mut xml = String::new();
        zip.by_name("modelDescription.xml")
            .map_err(|e| format!("{}: {e}", path.display()))?
            .read_to_string(&mut xml)?;
        let missing = |what: &str| format!("{}: no {what} in modelDescription.xml", path.display());
        let model_identifier = attribute_of(&xml, "ScheduledExecution", None, "modelIdentifier")
            .ok_or_else(|| missing("<ScheduledExecution>"))?;
        let token = attribute_of(&xml, "fmiModelDescription", None, "instantiationToken")
            .ok_or_else(|| missing("instantiationToken"))?;
        let clock = attribute_of(
            &xml,
            "Clock",
            Some(("causality", "input")),
            "valueReference",
        )
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| missing("input <Clock>"))?;
        let dir = std::env::temp_dir().join(format!(
            "closed-loop-{}-{}-{model_identifier}",
            std::process::id(),
            UNPACKED.fetch_add(1, Ordering::Relaxed)
        ));
        zip.extract(&dir)
            .map_err(|e| format!("unpacking {}: {e}", path.display()))?;
        let library = devtools::paths::fmi3_host_binary(&dir, &model_identifier);
        // SAFETY: the library is an FMI 3.0 binary; loading it runs no code of ours.
        let lib = unsafe { Fmi3Binding::new(&library) }
            .map_err(|e| format!("loading {}: {e}", library.display()))?;
        Ok(ClockedFmu {
            path: path.to_path_buf(),
            dir,
            lib,
            token: CString::new(token)?,
            clock,
            int32: int32_value_references(&xml),
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A new instance, in the state *instantiated*.
    pub fn instantiate(self: &Arc<Self>, name: &str) -> Result<ClockedInstance> {
        let instance_name = CString::new(name)?;
        // SAFETY: the strings outlive the call; the logger is a plain function.
        let inst = unsafe {
            self.lib.fmi3InstantiateScheduledExecution(
                instance_name.as_ptr(),
                self.token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                std::ptr::null_mut(),
                Some(log_to_stderr),
                None,
                None,
                None,
            )
        };
        if inst.is_null() {
            return Err(format!(
                "fmi3InstantiateScheduledExecution of {} failed",
                self.path.display()
            )
            .into());
        }
        Ok(ClockedInstance {
            fmu: Arc::clone(self),
            inst,
            name: name.to_string(),
            start: 0.0,
            stop: None,
            interval: f64::NAN,
        })
    }
}

impl Drop for ClockedFmu {
    fn drop(&mut self) {
        // The library stays mapped while loaded; the files can go.
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// One Scheduled Execution instance of the controller.
pub struct ClockedInstance {
    fmu: Arc<ClockedFmu>,
    inst: fmi3Instance,
    name: String,
    start: f64,
    stop: Option<f64>,
    /// The clock's interval, read in Initialization Mode.
    interval: f64,
}

impl ClockedInstance {
    fn check(&self, what: &str, status: fmi3Status) -> Result {
        if status == OK || status == WARNING {
            Ok(())
        } else {
            Err(format!("{what} of `{}` returned status {status}", self.name).into())
        }
    }

    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result {
        // SAFETY: the slices hold the counts passed.
        let status = unsafe {
            self.fmu.lib.fmi3SetFloat64(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check("fmi3SetFloat64", status)
    }

    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result {
        // SAFETY: as above.
        let status = unsafe {
            self.fmu.lib.fmi3GetFloat64(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        self.check("fmi3GetFloat64", status)
    }

    /// An Integer or Enumeration value.
    pub fn set_integer(&mut self, vr: u32, v: i32) -> Result {
        // SAFETY: one value reference, one value.
        let status = unsafe {
            if self.fmu.int32.contains(&vr) {
                self.fmu
                    .lib
                    .fmi3SetInt32(self.inst, [vr].as_ptr(), 1, [v].as_ptr(), 1)
            } else {
                self.fmu
                    .lib
                    .fmi3SetInt64(self.inst, [vr].as_ptr(), 1, [i64::from(v)].as_ptr(), 1)
            }
        };
        self.check("fmi3SetInt32/Int64", status)
    }

    /// FMI 3.0 has no fmi2SetupExperiment: the times go to fmi3EnterInitializationMode.
    pub fn setup_experiment(&mut self, start: f64, stop: f64) {
        self.start = start;
        self.stop = Some(stop);
    }

    pub fn enter_initialization_mode(&mut self) -> Result {
        // SAFETY: a live instance.
        let status = unsafe {
            self.fmu.lib.fmi3EnterInitializationMode(
                self.inst,
                false,
                0.0,
                self.start,
                self.stop.is_some(),
                self.stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", status)
    }

    /// Reads the clock's interval and shift (Initialization Mode), then leaves it.
    pub fn exit_initialization_mode(&mut self) -> Result {
        let (mut interval, mut qualifier, mut shift) = ([f64::NAN], [0], [f64::NAN]);
        let clock = [self.fmu.clock];
        // SAFETY: one clock, arrays of one.
        let status = unsafe {
            self.fmu.lib.fmi3GetIntervalDecimal(
                self.inst,
                clock.as_ptr(),
                1,
                interval.as_mut_ptr(),
                qualifier.as_mut_ptr(),
            )
        };
        self.check("fmi3GetIntervalDecimal", status)?;
        // SAFETY: as above.
        let status = unsafe {
            self.fmu
                .lib
                .fmi3GetShiftDecimal(self.inst, clock.as_ptr(), 1, shift.as_mut_ptr())
        };
        self.check("fmi3GetShiftDecimal", status)?;
        if shift[0] != 0.0 {
            return Err(format!(
                "the clock of `{}` has a shift of {} s: this loop ticks from the start time",
                self.name, shift[0]
            )
            .into());
        }
        self.interval = interval[0];
        // SAFETY: a live instance.
        let status = unsafe { self.fmu.lib.fmi3ExitInitializationMode(self.inst) };
        self.check("fmi3ExitInitializationMode", status)
    }

    /// The loop's step [t, t + h) of the controller: the clock's tick at t. The loop's step must
    /// be the clock's interval (one tick per step, as in the Co-Simulation loop with h = Ts).
    pub fn activate(&mut self, t: f64, h: f64) -> Result {
        if h != self.interval {
            return Err(format!(
                "the clocked controller `{}` ticks every {} s (its Ts): run the loop with h = {} (not {h})",
                self.name, self.interval, self.interval
            )
            .into());
        }
        // SAFETY: a live instance.
        let status = unsafe {
            self.fmu
                .lib
                .fmi3ActivateModelPartition(self.inst, self.fmu.clock, t)
        };
        if status == OK || status == WARNING {
            Ok(())
        } else {
            Err(format!(
                "fmi3ActivateModelPartition(t = {t}) of `{}` returned status {status}",
                self.name
            )
            .into())
        }
    }

    pub fn terminate(&mut self) -> Result {
        // SAFETY: a live instance.
        let status = unsafe { self.fmu.lib.fmi3Terminate(self.inst) };
        self.check("fmi3Terminate", status)
    }
}

impl Drop for ClockedInstance {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { self.fmu.lib.fmi3FreeInstance(self.inst) };
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    const XML: &str = r#"<fmiModelDescription instantiationToken="{t}">
  <ScheduledExecution modelIdentifier="m_clocked"/>
  <ModelVariables>
    <Clock name="out" valueReference="7" causality="output" intervalVariability="triggered"/>
    <Clock name="tick" valueReference="9" causality="input" intervalVariability="fixed" priority="0"/>
    <Int32 name="n" valueReference="3" causality="parameter"/>
    <Enumeration name="mode" valueReference="4" causality="parameter"/>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn the_description_gives_identifier_token_input_clock_and_int32_variables() {
        assert_eq!(
            attribute_of(XML, "ScheduledExecution", None, "modelIdentifier").unwrap(),
            "m_clocked"
        );
        assert_eq!(
            attribute_of(XML, "fmiModelDescription", None, "instantiationToken").unwrap(),
            "{t}"
        );
        assert_eq!(
            attribute_of(XML, "Clock", Some(("causality", "input")), "valueReference").unwrap(),
            "9"
        );
        assert_eq!(
            attribute_of(XML, "CoSimulation", None, "modelIdentifier"),
            None
        );
        assert_eq!(int32_value_references(XML), HashSet::from([3]));
    }
}

//! The controller's FMI 3.0 Scheduled Execution FMU (`fmi3/tsmcspo_clocked.fmu`) behind the
//! loop's controller slave: the loop's `do_step(t, h)` becomes `fmi3ActivateModelPartition`
//! of the clock at t, with h the clock's interval. The same import runs FMI 3.0 Co-Simulation
//! FMUs (components of a plant system), whose `do_step` is `fmi3DoStep`.
//!
//! The `fmi` crate's FMI 3.0 import (0.8) refuses the standard's `BaseUnit` attribute `A` and
//! `Float64` attributes `unit`/`displayUnit` in its schema (the README's known importer
//! limitation), so the description is read by [`fmi_description`], as the FMI 2.0
//! one, and the library driven through the crate's raw FMI 3.0 binding. The variables are
//! those of the Co-Simulation controller (the same table); only the clock, the token and the
//! Int32 variables are read from the clocked description.

use crate::Result;
use crate::import::archive::{Unpacked, fmi3_host_binary};
use fmi_description::{ModelDescription, Standard};
use fmi_sys::fmi3::{self as binding, Fmi3Binding, fmi3Instance, fmi3Status};
use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char, c_void};
use std::path::Path;
use std::sync::Arc;

const OK: fmi3Status = binding::fmi3Status_fmi3OK;
const WARNING: fmi3Status = binding::fmi3Status_fmi3Warning;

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

/// A loaded FMI 3.0 FMU: the controller's Scheduled Execution FMU (with its input clock), or a
/// Co-Simulation FMU (a system's component; no clock); the unpacked archive is removed on drop.
pub struct ClockedFmu {
    unpacked: Unpacked,
    lib: Fmi3Binding,
    token: CString,
    /// The input clock of Scheduled Execution; `None`: Co-Simulation.
    clock: Option<u32>,
    int32: HashSet<u32>,
}

/// The FMI 3.0 functions a Co-Simulation instance calls, checked when the library loads (the
/// binding's own call of a missing one would panic).
macro_rules! require_fmi3 {
    ($lib:expr, $path:expr, $($f:ident),*) => {
        $(
            if let Err(e) = &$lib.$f {
                return Err(format!("{}: its binary lacks {}: {e}", $path.display(), stringify!($f)).into());
            }
        )*
    };
}

/// What the loop takes from a Scheduled Execution description: its modelIdentifier, the input
/// clock and the Int32 variables (set with fmi3SetInt32; the enumerations go through
/// fmi3SetInt64).
fn scheduled_execution_of(
    d: &ModelDescription,
) -> std::result::Result<(String, u32, HashSet<u32>), String> {
    if d.standard != Standard::Fmi3 {
        return Err(format!("it is FMI {}, not FMI 3.0", d.fmi_version));
    }
    let se = d
        .scheduled_execution
        .as_ref()
        .ok_or("it declares no <ScheduledExecution>")?;
    let clock = d
        .variables
        .iter()
        .find(|v| v.kind == "Clock" && v.causality == "input")
        .ok_or("it declares no input <Clock>")?;
    let int32 = d
        .variables
        .iter()
        .filter(|v| v.kind == "Int32")
        .map(|v| v.value_reference)
        .collect();
    Ok((se.model_identifier.clone(), clock.value_reference, int32))
}

impl ClockedFmu {
    pub fn load(path: &Path) -> Result<ClockedFmu> {
        let unpacked = Unpacked::new(path)?;
        let d = &unpacked.description;
        let (model_identifier, clock, int32) = scheduled_execution_of(d).map_err(|why| {
            format!(
                "cannot import {} as Scheduled Execution: {why}",
                path.display()
            )
        })?;
        d.warn_unused("closed-loop", path);
        let library = fmi3_host_binary(&unpacked.dir, &model_identifier);
        // SAFETY: the library is an FMI 3.0 binary; loading it runs no code of ours.
        let lib = unsafe { Fmi3Binding::new(&library) }
            .map_err(|e| format!("loading {}: {e}", library.display()))?;
        let token = CString::new(d.instantiation_token.as_str())?;
        Ok(ClockedFmu {
            unpacked,
            lib,
            token,
            clock: Some(clock),
            int32,
        })
    }

    /// An FMI 3.0 Co-Simulation FMU (a component of a plant system).
    pub fn load_co_simulation(path: &Path) -> Result<ClockedFmu> {
        let unpacked = Unpacked::new(path)?;
        let d = &unpacked.description;
        let cs = d.co_simulation.as_ref().ok_or_else(|| {
            format!(
                "cannot import {}: it has no <CoSimulation> (this master runs Co-Simulation FMUs)",
                path.display()
            )
        })?;
        d.warn_unused("closed-loop", path);
        let library = fmi3_host_binary(&unpacked.dir, &cs.model_identifier);
        // SAFETY: the library is an FMI 3.0 binary; loading it runs its initializers only.
        let lib = unsafe { Fmi3Binding::new(&library) }
            .map_err(|e| format!("loading {}: {e}", library.display()))?;
        require_fmi3!(
            lib,
            library,
            fmi3InstantiateCoSimulation,
            fmi3FreeInstance,
            fmi3EnterInitializationMode,
            fmi3ExitInitializationMode,
            fmi3Terminate,
            fmi3SetFloat64,
            fmi3GetFloat64,
            fmi3SetInt32,
            fmi3SetInt64,
            fmi3DoStep
        );
        let int32 = d
            .variables
            .iter()
            .filter(|v| v.kind == "Int32")
            .map(|v| v.value_reference)
            .collect();
        let token = CString::new(d.instantiation_token.as_str())?;
        Ok(ClockedFmu {
            unpacked,
            lib,
            token,
            clock: None,
            int32,
        })
    }

    /// The checked modelDescription.xml.
    pub fn description(&self) -> &ModelDescription {
        &self.unpacked.description
    }

    pub fn path(&self) -> &Path {
        &self.unpacked.path
    }

    /// A new instance, in the state *instantiated*.
    pub fn instantiate(self: &Arc<Self>, name: &str) -> Result<ClockedInstance> {
        let instance_name = CString::new(name)?;
        // FMI 3.0: a native path with a trailing separator.
        let resources = CString::new(format!(
            "{}{}",
            self.unpacked.dir.join("resources").display(),
            std::path::MAIN_SEPARATOR
        ))?;
        let inst = match self.clock {
            // SAFETY: the strings outlive the call; the logger is a plain function.
            Some(_) => unsafe {
                self.lib.fmi3InstantiateScheduledExecution(
                    instance_name.as_ptr(),
                    self.token.as_ptr(),
                    std::ptr::null(),
                    false,
                    // loggingOn: warnings are debug logging; `log_to_stderr` shows them and errors.
                    true,
                    std::ptr::null_mut(),
                    Some(log_to_stderr),
                    None,
                    None,
                    None,
                )
            },
            // SAFETY: as above; no intermediate variables (a null list of length 0).
            None => unsafe {
                self.lib.fmi3InstantiateCoSimulation(
                    instance_name.as_ptr(),
                    self.token.as_ptr(),
                    resources.as_ptr(),
                    false,
                    true,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    std::ptr::null_mut(),
                    Some(log_to_stderr),
                    None,
                )
            },
        };
        if inst.is_null() {
            return Err(format!("fmi3Instantiate of {} failed", self.path().display()).into());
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
        let Some(clock) = self.fmu.clock else {
            // SAFETY: a live instance.
            let status = unsafe { self.fmu.lib.fmi3ExitInitializationMode(self.inst) };
            return self.check("fmi3ExitInitializationMode", status);
        };
        let (mut interval, mut qualifier, mut shift) = ([f64::NAN], [0], [f64::NAN]);
        let clock = [clock];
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
        let Some(clock) = self.fmu.clock else {
            return self.do_step(t, h);
        };
        if h != self.interval {
            return Err(format!(
                "the clocked controller `{}` ticks every {} s (its Ts): run the loop with h = {} (not {h})",
                self.name, self.interval, self.interval
            )
            .into());
        }
        // SAFETY: a live instance.
        let status = unsafe { self.fmu.lib.fmi3ActivateModelPartition(self.inst, clock, t) };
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

    /// A Co-Simulation step [t, t + h). An FMU that asks for event handling or to end the
    /// simulation is refused: this master has no event mode for components.
    fn do_step(&mut self, t: f64, h: f64) -> Result {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
        // SAFETY: a live instance; the four out-pointers are locals.
        let status = unsafe {
            self.fmu.lib.fmi3DoStep(
                self.inst,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        if status != OK && status != WARNING {
            return Err(format!(
                "fmi3DoStep(t = {t}, h = {h}) of `{}` returned status {status}",
                self.name
            )
            .into());
        }
        if event || terminate || early {
            return Err(format!(
                "fmi3DoStep(t = {t}) of `{}` asks for {}: this master has no event mode for components",
                self.name,
                if terminate { "the end of the simulation" } else { "event handling" }
            )
            .into());
        }
        Ok(())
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

    const XML: &str = r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="{t}">
  <ScheduledExecution modelIdentifier="m_clocked"/>
  <ModelVariables>
    <Clock name="out" valueReference="7" causality="output" intervalVariability="triggered"/>
    <Clock name="tick" valueReference="9" causality="input" intervalVariability="fixed" priority="0"/>
    <Int32 name="n" valueReference="3" causality="parameter" variability="fixed" start="1"/>
    <Enumeration name="mode" valueReference="4" declaredType="Mode" causality="parameter" variability="fixed" start="1"/>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;

    #[test]
    fn the_description_gives_identifier_input_clock_and_int32_variables() {
        let d = ModelDescription::parse(XML).unwrap();
        let (id, clock, int32) = scheduled_execution_of(&d).unwrap();
        assert_eq!((id.as_str(), clock), ("m_clocked", 9));
        assert_eq!(int32, HashSet::from([3]));
        assert_eq!(d.instantiation_token, "{t}");
        let cs = XML.replace("ScheduledExecution", "CoSimulation");
        let e = scheduled_execution_of(&ModelDescription::parse(&cs).unwrap()).unwrap_err();
        assert!(e.contains("no <ScheduledExecution>"), "{e}");
    }
}

//! A thin layer over the FMI 2.0 C API of a packed FMU: its variables by name, and Co-Simulation
//! slaves of it. The description is read by [`fmi_description`] (which takes what the
//! FMI XSDs take), the binary driven through the `fmi` crate's raw bindings. The controller's
//! FMI 3.0 Scheduled Execution FMU and FMI 3.0 Co-Simulation FMUs (a plant system's
//! components) stand behind the same slaves ([`crate::import::clocked`]).

use crate::Result;
use crate::import::archive::Unpacked;
use crate::import::clocked::{ClockedFmu, ClockedInstance};
use fmi_description::{ModelDescription, Standard};
use fmi_sys::fmi2::{
    self as binding, Fmi2Binding, fmi2CallbackFunctions, fmi2Component, fmi2Status,
};
use std::collections::{HashMap, HashSet};
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::Path;
use std::sync::Arc;

/// The loaded library of an FMU and what instantiating it takes; the unpacked files live as
/// long as an instance does.
struct Library {
    binding: Fmi2Binding,
    guid: CString,
    resources: CString,
    unpacked: Unpacked,
}

/// Which standard's binary a packed FMU's slaves run.
enum Backend {
    Fmi2(Arc<Library>),
    /// An FMI 3.0 Co-Simulation FMU (a component of a plant system).
    Fmi3(Arc<ClockedFmu>),
}

/// A packed FMU, unzipped once; any number of slaves can be instantiated from it.
pub struct Fmu {
    backend: Backend,
    vrs: HashMap<String, u32>,
    /// The names of the Real variables, and of the Integer and Enumeration ones.
    reals: HashSet<String>,
    integers: HashSet<String>,
    /// The model's Scheduled Execution FMU (the same variables), which `instantiate` then uses.
    clocked: Option<Arc<ClockedFmu>>,
}

/// The functions a Co-Simulation slave calls, checked when the library loads (a missing one
/// would otherwise stop the master at its first call).
macro_rules! require_functions {
    ($binding:expr, $path:expr, $($f:ident),*) => {
        $(
            if let Err(e) = &$binding.$f {
                return Err(format!(
                    "{}: its binary lacks {}: {e}",
                    $path.display(),
                    stringify!($f)
                )
                .into());
            }
        )*
    };
}

impl Fmu {
    /// An FMI 2.0 Co-Simulation FMU, or an FMI 3.0 one.
    pub fn load(path: &Path) -> Result<Fmu> {
        let unpacked = Unpacked::new(path)?;
        let d = &unpacked.description;
        if d.standard == Standard::Fmi3 {
            drop(unpacked);
            let fmu = Arc::new(ClockedFmu::load_co_simulation(path)?);
            let (vrs, reals, integers) = tables(fmu.description());
            return Ok(Fmu {
                backend: Backend::Fmi3(fmu),
                vrs,
                reals,
                integers,
                clocked: None,
            });
        }
        if d.standard != Standard::Fmi2 {
            return Err(format!(
                "cannot import {}: it is FMI {}; this master runs FMI 2.0 and 3.0 Co-Simulation FMUs",
                path.display(),
                d.fmi_version
            )
            .into());
        }
        let cs = d.co_simulation.as_ref().ok_or_else(|| {
            format!(
                "cannot import {}: it has no <CoSimulation> (this master runs Co-Simulation FMUs)",
                path.display()
            )
        })?;
        d.warn_unused("closed-loop", path);
        let library = unpacked.fmi2_library(&cs.model_identifier)?;
        // SAFETY: the library is the FMU's FMI 2.0 binary; loading it runs its initializers only.
        let binding = unsafe { Fmi2Binding::new(&library) }
            .map_err(|e| format!("loading {}: {e}", library.display()))?;
        require_functions!(
            binding,
            library,
            fmi2Instantiate,
            fmi2FreeInstance,
            fmi2SetupExperiment,
            fmi2EnterInitializationMode,
            fmi2ExitInitializationMode,
            fmi2Terminate,
            fmi2SetReal,
            fmi2GetReal,
            fmi2SetInteger,
            fmi2DoStep
        );
        let (vrs, reals, integers) = tables(d);
        let guid = CString::new(d.instantiation_token.as_str())?;
        let resources = CString::new(unpacked.resource_uri())?;
        Ok(Fmu {
            backend: Backend::Fmi2(Arc::new(Library {
                binding,
                guid,
                resources,
                unpacked,
            })),
            vrs,
            reals,
            integers,
            clocked: None,
        })
    }

    /// The checked modelDescription.xml.
    pub fn description(&self) -> &ModelDescription {
        match &self.backend {
            Backend::Fmi2(library) => &library.unpacked.description,
            Backend::Fmi3(fmu) => fmu.description(),
        }
    }

    /// Slaves of this FMU are instances of its Scheduled Execution FMU at `path` (the
    /// controller's `fmi3/tsmcspo_clocked.fmu`: the same variables and value references, and
    /// each step one tick of its clock).
    pub fn with_scheduled_execution(mut self, path: &Path) -> Result<Fmu> {
        self.clocked = Some(Arc::new(ClockedFmu::load(path)?));
        Ok(self)
    }

    /// `x` as a value of the variable `name`: Real, or Integer/Enumeration when `x` is a whole
    /// number (a study file writes both as numbers).
    pub fn value(&self, name: &str, x: f64) -> Result<Value> {
        self.vr(name)?;
        if self.reals.contains(name) {
            Ok(Value::Real(x))
        } else if !self.integers.contains(name) {
            Err(format!("`{name}` is neither Real, Integer nor Enumeration").into())
        } else if x.fract() == 0.0 && x.abs() <= f64::from(i32::MAX) {
            Ok(Value::Int(x as i32))
        } else {
            Err(format!("`{name}` is an Integer or Enumeration; {x} is not a whole number").into())
        }
    }

    pub fn path(&self) -> &Path {
        match &self.backend {
            Backend::Fmi2(library) => &library.unpacked.path,
            Backend::Fmi3(fmu) => fmu.path(),
        }
    }

    pub fn vr(&self, name: &str) -> Result<u32> {
        self.vrs.get(name).copied().ok_or_else(|| {
            format!(
                "{} has no variable named `{name}`",
                self.path()
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default()
            )
            .into()
        })
    }

    /// A new Co-Simulation slave, in the state *instantiated*.
    pub fn instantiate(&self, name: &str) -> Result<Slave> {
        if let Some(clocked) = &self.clocked {
            return Ok(Slave {
                inst: Inner::Clocked(clocked.instantiate(name)?),
                name: name.to_string(),
                vrs: self.vrs.clone(),
            });
        }
        let lib = match &self.backend {
            Backend::Fmi2(library) => library,
            Backend::Fmi3(fmu) => {
                return Ok(Slave {
                    inst: Inner::Clocked(fmu.instantiate(name)?),
                    name: name.to_string(),
                    vrs: self.vrs.clone(),
                });
            }
        };
        let instance_name = CString::new(name)?;
        // The FMU keeps a pointer to the callbacks for the instance's life: boxed, they stay put.
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(closed_loop_fmi2_logger),
            allocateMemory: Some(libc::calloc),
            freeMemory: Some(libc::free),
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        });
        // SAFETY: the strings and the callbacks outlive the call (the callbacks the instance).
        let component = unsafe {
            lib.binding.fmi2Instantiate(
                instance_name.as_ptr(),
                binding::fmi2Type_fmi2CoSimulation,
                lib.guid.as_ptr(),
                lib.resources.as_ptr(),
                &*callbacks,
                0,
                // loggingOn: warnings and the reasons of discards are debug logging (README,
                // "Logging"); the stderr logger shows warnings and errors of them.
                1,
            )
        };
        if component.is_null() {
            return Err(format!("fmi2Instantiate of {} failed", self.path().display()).into());
        }
        Ok(Slave {
            inst: Inner::Cs(Instance {
                library: Arc::clone(lib),
                component,
                _callbacks: callbacks,
            }),
            name: name.to_string(),
            vrs: self.vrs.clone(),
        })
    }
}

/// The variables' value references by name, and the names of the Real (Float64) and of the
/// Integer, Enumeration and Int32/Int64 ones.
fn tables(d: &ModelDescription) -> (HashMap<String, u32>, HashSet<String>, HashSet<String>) {
    let vrs = d
        .variables
        .iter()
        .map(|v| (v.name.clone(), v.value_reference))
        .collect();
    let names_of = |keep: fn(&fmi_description::Variable) -> bool| {
        d.variables
            .iter()
            .filter(|v| keep(v))
            .map(|v| v.name.clone())
            .collect::<HashSet<String>>()
    };
    let reals = names_of(|v| matches!(v.kind.as_str(), "Real" | "Float64"));
    let integers = names_of(|v| {
        matches!(
            v.kind.as_str(),
            "Integer" | "Enumeration" | "Int32" | "Int64"
        )
    });
    (vrs, reals, integers)
}

/// One FMI 2.0 Co-Simulation instance, freed on drop.
struct Instance {
    library: Arc<Library>,
    component: fmi2Component,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { self.library.binding.fmi2FreeInstance(self.component) };
    }
}

impl Instance {
    fn enter_initialization_mode(&mut self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe {
            self.library
                .binding
                .fmi2EnterInitializationMode(self.component)
        }
    }

    fn exit_initialization_mode(&mut self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe {
            self.library
                .binding
                .fmi2ExitInitializationMode(self.component)
        }
    }

    fn terminate(&mut self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { self.library.binding.fmi2Terminate(self.component) }
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        // SAFETY: a live instance; both slices hold `vrs.len()` elements (checked by the caller).
        unsafe {
            self.library.binding.fmi2SetReal(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
            )
        }
    }

    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> fmi2Status {
        // SAFETY: as above (the caller checked the lengths).
        unsafe {
            self.library.binding.fmi2GetReal(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        }
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        // SAFETY: as above; the callers pass one reference and one value.
        unsafe {
            self.library.binding.fmi2SetInteger(
                self.component,
                vrs.as_ptr(),
                vrs.len().min(values.len()),
                values.as_ptr(),
            )
        }
    }

    fn setup_experiment(&mut self, start: f64, stop: f64) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe {
            self.library
                .binding
                .fmi2SetupExperiment(self.component, 0, 0.0, start, 1, stop)
        }
    }

    fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { self.library.binding.fmi2DoStep(self.component, t, h, 1) }
    }
}

/// The status word of a call, as the standard names it.
fn status_name(status: fmi2Status) -> String {
    match status {
        binding::fmi2Status_fmi2OK => "fmi2OK".into(),
        binding::fmi2Status_fmi2Warning => "fmi2Warning".into(),
        binding::fmi2Status_fmi2Discard => "fmi2Discard".into(),
        binding::fmi2Status_fmi2Error => "fmi2Error".into(),
        binding::fmi2Status_fmi2Fatal => "fmi2Fatal".into(),
        binding::fmi2Status_fmi2Pending => "fmi2Pending".into(),
        other => format!("the unknown status {other}"),
    }
}

/// OK and Warning go on (the FMU has logged the warning); anything else is an error.
fn succeeded(status: fmi2Status) -> bool {
    status == binding::fmi2Status_fmi2OK || status == binding::fmi2Status_fmi2Warning
}

/// The instance behind a slave: FMI 2.0 Co-Simulation, or FMI 3.0 Scheduled Execution. A
/// loop has two slaves for its whole run, so the size of the larger variant costs nothing, and
/// boxing it would add a pointer hop to every call of the hot loop.
#[allow(clippy::large_enum_variant)]
enum Inner {
    Cs(Instance),
    Clocked(ClockedInstance),
}

/// A value for a parameter: Real, or Integer/Enumeration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Int(i32),
}

/// One instance of an FMU.
pub struct Slave {
    inst: Inner,
    name: String,
    vrs: HashMap<String, u32>,
}

fn status(what: &str, name: &str, status: fmi2Status) -> Result {
    if succeeded(status) {
        Ok(())
    } else {
        Err(format!("{what} of `{name}` returned {}", status_name(status)).into())
    }
}

impl Slave {
    pub fn vr(&self, var: &str) -> Result<u32> {
        self.vrs
            .get(var)
            .copied()
            .ok_or_else(|| format!("`{}` has no variable named `{var}`", self.name).into())
    }

    pub fn set(&mut self, var: &str, value: Value) -> Result {
        let vr = self.vr(var)?;
        match value {
            Value::Real(v) => self.set_reals(&[vr], &[v]),
            Value::Int(v) => match &mut self.inst {
                Inner::Cs(inst) => {
                    let s = inst.set_integer(&[vr], &[v]);
                    status("fmi2SetInteger", &self.name, s)
                        .map_err(|e| format!("{e} (setting `{var}` = {v})").into())
                }
                Inner::Clocked(inst) => inst.set_integer(vr, v),
            },
        }
    }

    pub fn set_real(&mut self, var: &str, v: f64) -> Result {
        self.set(var, Value::Real(v))
    }

    pub fn get_real(&mut self, var: &str) -> Result<f64> {
        let vr = self.vr(var)?;
        let mut v = [0.0];
        self.get_reals(&[vr], &mut v)?;
        Ok(v[0])
    }

    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result {
        match &mut self.inst {
            Inner::Cs(inst) => {
                if vrs.len() != values.len() {
                    return Err("set_reals: value references and values differ in length".into());
                }
                status("fmi2SetReal", &self.name, inst.set_real(vrs, values))
            }
            Inner::Clocked(inst) => inst.set_reals(vrs, values),
        }
    }

    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result {
        if vrs.len() != values.len() {
            return Err("get_reals: value references and values differ in length".into());
        }
        match &mut self.inst {
            Inner::Cs(inst) => status("fmi2GetReal", &self.name, inst.get_real(vrs, values)),
            Inner::Clocked(inst) => inst.get_reals(vrs, values),
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: f64) -> Result {
        match &mut self.inst {
            Inner::Cs(inst) => status(
                "fmi2SetupExperiment",
                &self.name,
                inst.setup_experiment(start, stop),
            ),
            Inner::Clocked(inst) => {
                inst.setup_experiment(start, stop);
                Ok(())
            }
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Result {
        match &mut self.inst {
            Inner::Cs(inst) => status(
                "fmi2EnterInitializationMode",
                &self.name,
                inst.enter_initialization_mode(),
            ),
            Inner::Clocked(inst) => inst.enter_initialization_mode(),
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Result {
        match &mut self.inst {
            Inner::Cs(inst) => status(
                "fmi2ExitInitializationMode",
                &self.name,
                inst.exit_initialization_mode(),
            ),
            Inner::Clocked(inst) => inst.exit_initialization_mode(),
        }
    }

    /// One communication step. The hot path of every loop: the error message is formatted only
    /// when the step fails (formatted on every call, it cost ~1 µs per loop step, three times
    /// the two FMUs' own calls; benches/master_overhead.py).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result {
        let inst = match &mut self.inst {
            Inner::Cs(inst) => inst,
            Inner::Clocked(inst) => return inst.activate(t, h),
        };
        let s = inst.do_step(t, h);
        if succeeded(s) {
            Ok(())
        } else {
            Err(format!(
                "fmi2DoStep(t = {t}, h = {h}) of `{}` returned {}",
                self.name,
                status_name(s)
            )
            .into())
        }
    }

    pub fn terminate(&mut self) -> Result {
        match &mut self.inst {
            Inner::Cs(inst) => status("fmi2Terminate", &self.name, inst.terminate()),
            Inner::Clocked(inst) => inst.terminate(),
        }
    }
}

unsafe extern "C" {
    /// src/import/fmi2_logger.c: formats an FMU's message and calls [`closed_loop_fmi2_log`].
    fn closed_loop_fmi2_logger(
        component_environment: *mut c_void,
        instance_name: *const c_char,
        // The C enum fmi2Status, as the binding types it (an int in the function's C header).
        status: fmi2Status,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

/// An FMI 2.0 FMU's message, formatted (src/import/fmi2_logger.c): warnings, errors and fatal errors
/// go to the `log` facade; a NULL pointer is read as an empty text.
#[unsafe(no_mangle)]
extern "C" fn closed_loop_fmi2_log(
    status: c_int,
    instance_name: *const c_char,
    message: *const c_char,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            std::borrow::Cow::Borrowed("")
        } else {
            // SAFETY: not NULL, and the FMU (or the formatting buffer) passes a NUL-terminated
            // string valid for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy()
        }
    };
    // fmi2Warning, fmi2Error, fmi2Fatal: 1, 3, 4 (fmi2Discard's reasons are debug logging).
    // Through the `log` facade, as the `fmi` crate's own messages: the binary's logger says
    // where they go (stderr for `closed-loop`, the run's row for `closed-loop-batch`).
    let _ = instance_name;
    match status {
        1 => log::warn!("{}", text(message)),
        3 | 4 => log::error!("{}", text(message)),
        _ => {}
    }
}

/// Forwards the FMUs' and the `fmi` crate's messages (the `log` facade) to stderr.
struct StderrLogger;

impl log::Log for StderrLogger {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!("fmu: {}", record.args());
        }
    }
    fn flush(&self) {}
}

static LOGGER: StderrLogger = StderrLogger;

/// Installs the stderr logger once (later calls are no-ops).
pub fn init_logging() {
    if log::set_logger(&LOGGER).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
}

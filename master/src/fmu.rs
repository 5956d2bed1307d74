//! A thin layer over the `fmi` crate: one packed FMU, its variables by name, and Co-Simulation
//! slaves of it. Everything goes through the FMI 2.0 C API of the `.fmu` archive, except for the
//! controller's FMI 3.0 Scheduled Execution FMU (`clocked`), which the same slaves can drive.

use crate::Result;
use crate::clocked::{ClockedFmu, ClockedInstance};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::schema::fmi2::ScalarVariableElement;
use fmi::traits::FmiImport;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A packed FMU, unzipped once; any number of slaves can be instantiated from it.
pub struct Fmu {
    import: Fmi2Import,
    path: PathBuf,
    vrs: HashMap<String, u32>,
    /// The names of the Real variables, and of the Integer and Enumeration ones.
    reals: HashSet<String>,
    integers: HashSet<String>,
    /// The model's Scheduled Execution FMU (the same variables), which `instantiate` then uses.
    clocked: Option<Arc<ClockedFmu>>,
}

impl Fmu {
    pub fn load(path: &Path) -> Result<Fmu> {
        let import = fmi::import::from_path::<Fmi2Import>(path)
            .map_err(|e| format!("cannot import {}: {e}", path.display()))?;
        let vrs = import
            .model_description()
            .model_variables
            .variables
            .iter()
            .map(|v| (v.name.clone(), v.value_reference))
            .collect();
        let names_of = |keep: fn(&ScalarVariableElement) -> bool| -> HashSet<String> {
            import
                .model_description()
                .model_variables
                .variables
                .iter()
                .filter(|v| keep(&v.elem))
                .map(|v| v.name.clone())
                .collect()
        };
        let reals = names_of(|e| matches!(e, ScalarVariableElement::Real(_)));
        let integers = names_of(|e| {
            matches!(
                e,
                ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration
            )
        });
        Ok(Fmu {
            import,
            path: path.to_path_buf(),
            vrs,
            reals,
            integers,
            clocked: None,
        })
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
        &self.path
    }

    pub fn vr(&self, name: &str) -> Result<u32> {
        self.vrs.get(name).copied().ok_or_else(|| {
            format!(
                "{} has no variable named `{name}`",
                self.path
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
        let inst = self
            .import
            .instantiate_cs(name, false, false)
            .map_err(|e| format!("fmi2Instantiate of {} failed: {e}", self.path.display()))?;
        Ok(Slave {
            inst: Inner::Cs(inst),
            name: name.to_string(),
            vrs: self.vrs.clone(),
        })
    }
}

/// The instance behind a slave: FMI 2.0 Co-Simulation, or FMI 3.0 Scheduled Execution. A
/// loop has two slaves for its whole run, so the size of the larger variant costs nothing, and
/// boxing it would add a pointer hop to every call of the hot loop.
#[allow(clippy::large_enum_variant)]
enum Inner {
    Cs(InstanceCS),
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

fn status<T, E: std::fmt::Display>(
    what: &str,
    name: &str,
    r: std::result::Result<T, E>,
) -> Result<T> {
    r.map_err(|e| format!("{what} of `{name}` returned {e}").into())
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
                Inner::Cs(inst) => status(
                    &format!("fmi2SetInteger({var})"),
                    &self.name,
                    Common::set_integer(inst, &[vr], &[v]),
                )
                .map(|_| ()),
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
            Inner::Cs(inst) => status(
                "fmi2SetReal",
                &self.name,
                Common::set_real(inst, vrs, values),
            )
            .map(|_| ()),
            Inner::Clocked(inst) => inst.set_reals(vrs, values),
        }
    }

    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result {
        if vrs.len() != values.len() {
            return Err("get_reals: value references and values differ in length".into());
        }
        match &mut self.inst {
            Inner::Cs(inst) => status(
                "fmi2GetReal",
                &self.name,
                Common::get_real(inst, vrs, values),
            )
            .map(|_| ()),
            Inner::Clocked(inst) => inst.get_reals(vrs, values),
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: f64) -> Result {
        match &mut self.inst {
            Inner::Cs(inst) => status(
                "fmi2SetupExperiment",
                &self.name,
                Common::setup_experiment(inst, None, start, Some(stop)),
            )
            .map(|_| ()),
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
                Common::enter_initialization_mode(inst),
            )
            .map(|_| ()),
            Inner::Clocked(inst) => inst.enter_initialization_mode(),
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Result {
        match &mut self.inst {
            Inner::Cs(inst) => status(
                "fmi2ExitInitializationMode",
                &self.name,
                Common::exit_initialization_mode(inst),
            )
            .map(|_| ()),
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
        match CoSimulation::do_step(inst, t, h, true) {
            Ok(_) => Ok(()),
            Err(e) => Err(format!(
                "fmi2DoStep(t = {t}, h = {h}) of `{}` returned {e}",
                self.name
            )
            .into()),
        }
    }

    pub fn terminate(&mut self) -> Result {
        match &mut self.inst {
            Inner::Cs(inst) => {
                status("fmi2Terminate", &self.name, Common::terminate(inst)).map(|_| ())
            }
            Inner::Clocked(inst) => inst.terminate(),
        }
    }
}

/// Forwards the FMUs' log messages (which the `fmi` crate hands to the `log` facade) to stderr.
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

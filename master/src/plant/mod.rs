//! What the loops drive as a plant: one Co-Simulation FMU, or an SSP system of them
//! ([`SystemPlant`]: a `.ssp` archive, a folder with `SystemStructure.ssd`, or a `.ssd` file).
//!
//! [`PlantModel`] is a plant that can be instantiated any number of times (identification runs
//! several experiments, a study many loops); [`PlantInstance`] is one running plant: its
//! parameters set by name, its ports resolved to handles once, then initialized, stepped and
//! read through the handles. A system's variables are its top connectors, the connectors the
//! master drives or reads, and every component's variables under their qualified names
//! (`axis.valve.gain`), so a mapping names them and a study varies them as one FMU's.

pub mod mapping;
pub mod wrapper;

use crate::Result;
use crate::import::archive::Structure;
use crate::import::fmu::{Fmu, Slave, Value};
use crate::plant::mapping::{VarInfo, var_infos};
use crate::ssp::system::{Flat, Inserted, Ports, SystemDescription, between};
use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A plant the loops can instantiate.
pub trait PlantModel {
    /// Where it was loaded from, for messages.
    fn path(&self) -> &Path;
    /// The variables a mapping may name, with their type, causality and range.
    fn variables(&self) -> HashMap<String, VarInfo>;
    /// A new instance, not yet initialized.
    fn new_instance(&self, name: &str) -> Result<Box<dyn PlantInstance + '_>>;
    /// The largest |value| of the input `input` that still acts on the plant with the
    /// parameters `set`, and why, where the plant knows more than the input's declared range
    /// (a system's amplifier card saturates). `None` by default.
    fn input_limit(&self, _input: &str, _set: &[(String, Value)]) -> Option<(f64, String)> {
        None
    }
}

/// One running plant. Handles come from [`PlantInstance::input`] and
/// [`PlantInstance::output`]; a step allocates nothing.
pub trait PlantInstance {
    /// A parameter's start value, before [`PlantInstance::initialize`].
    fn set(&mut self, name: &str, value: Value) -> Result;
    fn input(&self, name: &str) -> Result<u32>;
    fn output(&self, name: &str) -> Result<u32>;
    /// Set-up, initialization mode and its end, from `start` to `stop`.
    fn initialize(&mut self, start: f64, stop: f64) -> Result;
    fn set_inputs(&mut self, inputs: &[u32], values: &[f64]) -> Result;
    fn get_outputs(&mut self, outputs: &[u32], values: &mut [f64]) -> Result;
    fn do_step(&mut self, t: f64, h: f64) -> Result;
    fn terminate(&mut self) -> Result;
}

impl PlantModel for Fmu {
    fn path(&self) -> &Path {
        Fmu::path(self)
    }
    fn variables(&self) -> HashMap<String, VarInfo> {
        var_infos(self.description())
    }
    fn new_instance(&self, name: &str) -> Result<Box<dyn PlantInstance + '_>> {
        Ok(Box::new(self.instantiate(name)?))
    }
}

impl PlantInstance for Slave {
    fn set(&mut self, name: &str, value: Value) -> Result {
        Slave::set(self, name, value)
    }
    fn input(&self, name: &str) -> Result<u32> {
        self.vr(name)
    }
    fn output(&self, name: &str) -> Result<u32> {
        self.vr(name)
    }
    fn initialize(&mut self, start: f64, stop: f64) -> Result {
        self.setup_experiment(start, stop)?;
        self.enter_initialization_mode()?;
        self.exit_initialization_mode()
    }
    fn set_inputs(&mut self, inputs: &[u32], values: &[f64]) -> Result {
        self.set_reals(inputs, values)
    }
    fn get_outputs(&mut self, outputs: &[u32], values: &mut [f64]) -> Result {
        self.get_reals(outputs, values)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result {
        Slave::do_step(self, t, h)
    }
    fn terminate(&mut self) -> Result {
        Slave::terminate(self)
    }
}

/// A two-coil valve's amplifier card the master puts between the command and the coils: an
/// FMU with the input `u` and the outputs `i_a`, `i_b`, which drive the connectors `coils`.
#[derive(Clone, Debug, PartialEq)]
pub struct Amplifier {
    pub source: PathBuf,
    pub coils: [String; 2],
}

/// The component name the amplifier gets in the system, and the input the command drives.
pub const AMPLIFIER: &str = "amplifier";
pub const AMPLIFIER_INPUT: &str = "amplifier.u";

/// What the master needs of a system: its [`Ports`], an amplifier to add, and how many
/// Gauss-Seidel steps of the components make one step of the master (0 or 1: one).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Wiring {
    pub ports: Ports,
    pub amplifier: Option<Amplifier>,
    pub substeps: usize,
}

/// The conversion of the amplifier's `output` (its declared unit) to the unit of the connector
/// `target` it drives; the identity when either declares none.
fn amplifier_output(
    description: &SystemDescription,
    amplifier: &Structure,
    output: &str,
    target: &str,
) -> Result<(String, String, f64, f64, Option<String>)> {
    let from = amplifier.units.get(output);
    let to = description.unit_of(target);
    let (factor, offset, note) = match (from, &to) {
        (Some(a), Some(b)) if a != b => {
            let definition = |u: &str| {
                amplifier
                    .unit_definitions
                    .get(u)
                    .or_else(|| description.units.get(u))
                    .cloned()
                    .ok_or_else(|| format!("the unit `{u}` of amplifier.{output} -> {target} is defined neither in the amplifier's UnitDefinitions nor in <ssd:Units>"))
            };
            let (f, o) = between(&definition(a)?, &definition(b)?).ok_or_else(|| {
                format!("amplifier.{output} [{a}] cannot drive {target} [{b}]: they measure different quantities")
            })?;
            let note = format!(
                "amplifier.{output} -> {target}: unit conversion {a} -> {b} ({b} = {f} * {a} + {o})"
            );
            (f, o, Some(note))
        }
        _ => (1.0, 0.0, None),
    };
    Ok((output.to_string(), target.to_string(), factor, offset, note))
}

/// An SSP system as a plant: the description resolved ([`Flat`]) and every component's FMU
/// loaded once.
pub struct SystemPlant {
    pub(crate) path: PathBuf,
    pub flat: Flat,
    pub description: SystemDescription,
    pub(crate) fmus: Vec<Fmu>,
    pub(crate) variables: HashMap<String, VarInfo>,
    pub(crate) substeps: usize,
}

/// Whether `path` names a system (`.ssp`, `.ssd`, or a folder) rather than one FMU.
pub fn is_system(path: &Path) -> bool {
    path.is_dir()
        || path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("ssp") || e.eq_ignore_ascii_case("ssd"))
}

impl SystemPlant {
    /// Reads the system at `path` (`.ssp`, folder or `.ssd`) with the master's `wiring` and
    /// loads its components.
    pub fn load(path: &Path, wiring: &Wiring) -> Result<SystemPlant> {
        SystemPlant::of(path, SystemDescription::open(path)?, wiring)
    }

    /// The system `description` read from `path` (a wrapper's plant part, say) with the
    /// master's `wiring`; loads its components.
    pub fn of(path: &Path, description: SystemDescription, wiring: &Wiring) -> Result<SystemPlant> {
        let mut plant = SystemPlant {
            path: path.to_path_buf(),
            flat: Flat {
                components: Vec::new(),
                outputs: Vec::new(),
                delayed: Vec::new(),
                inputs: Vec::new(),
                notes: Vec::new(),
            },
            description,
            fmus: Vec::new(),
            variables: HashMap::new(),
            substeps: wiring.substeps.max(1),
        };
        // Read once per FMU. One whose description cannot be read is taken as direct
        // everywhere; loading it below says what is wrong with it.
        let structures: RefCell<HashMap<PathBuf, std::result::Result<Structure, String>>> =
            RefCell::default();
        let structure_of = |source: &Path| -> Result<Structure> {
            Ok(structures
                .borrow_mut()
                .entry(source.to_path_buf())
                .or_insert_with(|| Structure::of_fmu(source).map_err(|e| e.to_string()))
                .clone()?)
        };
        let mut ports = wiring.ports.clone();
        let mut notes = Vec::new();
        if let Some(amplifier) = &wiring.amplifier {
            let s = Structure::of_fmu(&amplifier.source)?;
            let mut outputs = Vec::new();
            for (output, coil) in ["i_a", "i_b"].iter().zip(&amplifier.coils) {
                let (o, t, f, off, note) = amplifier_output(&plant.description, &s, output, coil)?;
                outputs.push((o, t, f, off));
                notes.extend(note);
            }
            ports.insert.push(Inserted {
                name: AMPLIFIER.into(),
                source: amplifier.source.clone(),
                outputs,
            });
            if !ports.drive.iter().any(|d| d == AMPLIFIER_INPUT) {
                ports.drive.push(AMPLIFIER_INPUT.into());
            }
        }
        plant.flat = Flat::with_ports(&plant.description, &ports, &structure_of)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        plant.flat.notes.extend(notes);
        for c in &plant.flat.components {
            let s =
                Structure::of_fmu(&c.source).map_err(|e| format!("component {}: {e}", c.path))?;
            if !s.co_simulation {
                let offers = if s.model_exchange {
                    "Model Exchange only"
                } else {
                    "no Co-Simulation interface"
                };
                return Err(format!(
                    "component {}: its FMU {} offers {offers}; this master runs Co-Simulation components: export it with Co-Simulation",
                    c.path,
                    c.source.display()
                )
                .into());
            }
            if c.implementation.as_deref() == Some("ModelExchange") {
                plant.flat.notes.push(format!(
                    "component {} is marked implementation=\"ModelExchange\"; its FMU offers Co-Simulation too, which the master runs",
                    c.path
                ));
            }
            plant
                .fmus
                .push(Fmu::load(&c.source).map_err(|e| format!("component {}: {e}", c.path))?);
        }
        plant.check_connectors()?;
        plant.variables = plant.collect_variables();
        Ok(plant)
    }

    /// Every connector the wiring sets or reads on a component is a variable of its FMU: a
    /// mistyped name (in the SSD, or a flag's `axis.valve.i`) is refused here, before anything
    /// runs, with the names the FMU has.
    fn check_connectors(&self) -> Result<()> {
        let missing = |i: usize, name: &str, role: &str| -> Result<()> {
            let d = self.fmus[i].description();
            if d.variable(name).is_some() {
                return Ok(());
            }
            let named = |causality: &str| {
                let names: Vec<&str> = d
                    .variables
                    .iter()
                    .filter(|v| v.causality == causality)
                    .map(|v| v.name.as_str())
                    .collect();
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            };
            Err(format!(
                "component {}: its FMU has no variable `{name}` ({role}); its inputs: {}; outputs: {}",
                self.flat.components[i].path,
                named("input"),
                named("output")
            )
            .into())
        };
        for (i, c) in self.flat.components.iter().enumerate() {
            for (input, source) in &c.inputs {
                missing(i, input, "an input the wiring sets")?;
                if let Some(j) = source.component {
                    missing(j, &source.connector, "an output the wiring reads")?;
                }
            }
        }
        for (name, source) in &self.flat.outputs {
            if let Some(j) = source.component {
                missing(j, &source.connector, &format!("read as {name}"))?;
            }
        }
        Ok(())
    }

    /// The components' variables under their qualified names, the inputs the master sets and
    /// the outputs it reads. A top input's range is the range of the component inputs it
    /// feeds, taken back through their transformations (the tightest of them).
    fn collect_variables(&self) -> HashMap<String, VarInfo> {
        let mut vars = HashMap::new();
        for (c, fmu) in self.flat.components.iter().zip(&self.fmus) {
            for (name, info) in var_infos(fmu.description()) {
                vars.insert(format!("{}.{name}", c.path), info);
            }
        }
        for name in &self.flat.inputs {
            let mut info = VarInfo {
                kind: "Real".into(),
                causality: "input".into(),
                min: None,
                max: None,
            };
            for c in &self.flat.components {
                for (input, s) in &c.inputs {
                    if s.component.is_some() || s.connector != *name {
                        continue;
                    }
                    let Some(target) = vars.get(&format!("{}.{input}", c.path)) else {
                        continue;
                    };
                    let back = |x: f64| (x - s.offset) / s.factor;
                    let (lo, hi) = match (target.min.map(back), target.max.map(back)) {
                        (a, b) if s.factor < 0.0 => (b, a),
                        (a, b) => (a, b),
                    };
                    info.min = max_of(info.min, lo);
                    info.max = min_of(info.max, hi);
                }
            }
            vars.insert(name.clone(), info);
        }
        for (name, _) in &self.flat.outputs {
            vars.entry(name.clone()).or_insert(VarInfo {
                kind: "Real".into(),
                causality: "output".into(),
                min: None,
                max: None,
            });
        }
        vars
    }

    /// The components' FMUs, in the order of `flat.components`.
    pub fn component_fmus(&self) -> &[Fmu] {
        &self.fmus
    }

    /// What the master should tell the user about the system: its components in stepping
    /// order, the loops it breaks and what it reinterpreted.
    pub fn summary(&self) -> Vec<String> {
        let order: Vec<&str> = self
            .flat
            .components
            .iter()
            .map(|c| c.path.as_str())
            .collect();
        let mut lines = vec![format!(
            "plant system {}: {} component(s), stepped Gauss-Seidel in the order {}",
            self.path.display(),
            order.len(),
            order.join(", ")
        )];
        for (component, input) in &self.flat.delayed {
            lines.push(format!(
                "algebraic loop (outputs that depend directly on each other's inputs, by the components' ModelStructure) broken at {component}.{input}: it gets the value of the previous communication step"
            ));
        }
        lines.push(format!(
            "communication step: fixed, {} component step(s) per step of the master (no component is asked to vary its step or to save its state)",
            self.substeps
        ));
        lines.extend(self.flat.notes.iter().cloned());
        lines
    }
}

fn max_of(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, None) | (None, x) => x,
    }
}

fn min_of(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, None) | (None, x) => x,
    }
}

// The system's instances are the Gauss-Seidel master's (`PlantModel for SystemPlant`, in
// cosim::gauss_seidel); what the amplifier card limits is the plant's own.
impl SystemPlant {
    /// Through the amplifier: the command at which its current stops growing. Above its dead
    /// band the card gives |i| = min(i_jump + gain·|u|, i_max) (amplifier/README.md), so the
    /// current saturates at |u| = (i_max − i_jump)/gain, or sooner where a coil input the
    /// card drives declares a smaller maximum (taken back through the connection's units).
    /// The parameters are those `set` gives, else the system's bindings of the card (a
    /// wrapper's), else the card's start values.
    pub fn amplifier_limit(&self, input: &str, set: &[(String, Value)]) -> Option<(f64, String)> {
        let card = self
            .flat
            .components
            .iter()
            .position(|c| c.path == AMPLIFIER)
            .filter(|_| input == AMPLIFIER_INPUT)?;
        let parameter = |name: &str| -> Option<f64> {
            let qualified = format!("{AMPLIFIER}.{name}");
            set.iter()
                .rev()
                .find_map(|(n, v)| match v {
                    Value::Real(x) if *n == qualified => Some(*x),
                    _ => None,
                })
                .or_else(|| {
                    // A binding in the system (a wrapper's ParameterBindings of the card).
                    let bound = self.flat.components[card].parameters.iter().rev();
                    bound
                        .filter(|(n, _)| n == name)
                        .find_map(|(_, v)| v.trim().parse().ok())
                })
                .or_else(|| {
                    let v = self.fmus[card]
                        .description()
                        .variables
                        .iter()
                        .find(|v| v.name == name)?;
                    v.start.as_deref()?.trim().parse().ok()
                })
        };
        let (gain, i_jump, i_max) = (
            parameter("gain")?,
            parameter("i_jump")?,
            parameter("i_max")?,
        );
        if gain.is_nan() || gain <= 0.0 {
            return None;
        }
        let command = |current: f64| (current - i_jump) / gain;
        let mut limit = command(i_max);
        let mut why = format!(
            "u_max through the amplifier: its current saturates at i_max = {i_max} A, reached at |u| = (i_max - i_jump) / gain = ({i_max} - {i_jump}) / {gain} = {limit} V"
        );
        for c in &self.flat.components {
            for (name, s) in &c.inputs {
                let driven =
                    s.component == Some(card) && (s.connector == "i_a" || s.connector == "i_b");
                let declared = self
                    .variables
                    .get(&format!("{}.{name}", c.path))
                    .and_then(|v| v.max);
                let (true, Some(max)) = (driven, declared) else {
                    continue;
                };
                let current = (max - s.offset) / s.factor;
                if s.factor > 0.0 && current < i_max && command(current) < limit {
                    limit = command(current);
                    why = format!(
                        "u_max through the amplifier: {}.{name} declares a maximum of {max} ({current} A at amplifier.{}), reached at |u| = ({current} - {i_jump}) / {gain} = {limit} V, before the card saturates at i_max = {i_max} A",
                        c.path, s.connector
                    );
                }
            }
        }
        (limit.is_finite() && limit > 0.0).then_some((limit, why))
    }
}

/// The plant at `path`: a system (`.ssp`, `.ssd`, a folder) with the master's `wiring`, or
/// one FMU (an amplifier needs a system to go in). The lines to tell the user come with it
/// (empty for an FMU).
pub fn load_plant(path: &Path, wiring: &Wiring) -> Result<(Box<dyn PlantModel>, Vec<String>)> {
    if is_system(path) {
        let system = SystemPlant::load(path, wiring)?;
        let summary = system.summary();
        Ok((Box::new(system), summary))
    } else if wiring.amplifier.is_some() {
        Err(format!(
            "{}: an amplifier goes into a system; wrap the FMU in an .ssd of one component",
            path.display()
        )
        .into())
    } else if wiring.substeps != 1 {
        Err(format!(
            "substeps {}: {} is one FMU, stepped once per step of the controller; substeps couple a system's components (wrap the FMU in an .ssd of one component, or give a smaller step)",
            wiring.substeps,
            path.display()
        )
        .into())
    } else {
        Ok((Box::new(Fmu::load(path)?), Vec::new()))
    }
}

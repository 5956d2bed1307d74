//! The plant the command line names (one FMU, or an SSP system), with its mapping to the
//! controller and its typed parameters (`identify` and `loop`).

use crate::PlantArgs;
use closed_loop::mapping::{self, Mapping, VarInfo};
use closed_loop::plant::{
    AMPLIFIER_INPUT, Amplifier, PlantModel, SystemPlant, Wiring, is_system, load_plant,
};
use closed_loop::system::{Element, Ports, SystemDescription};
use closed_loop::wrapper::Wrapper;
use closed_loop::{Result, Value};
use std::collections::HashMap;
use std::path::Path;

/// A plant resolved from the command line: the model, its variables, the mapping, the typed
/// parameters and the communication step.
pub struct Plant {
    pub model: Box<dyn PlantModel>,
    pub vars: HashMap<String, VarInfo>,
    pub mapping: Mapping,
    pub params: Vec<(String, Value)>,
    pub h: f64,
    /// Where the range of the plant's input (`vars`) comes from, for the user.
    pub input_range: String,
}

/// The step the controller's sample period asks for when the command line names none.
pub const DEFAULT_STEP: f64 = 0.002;

/// The wrapper at `path`, if it is one (a system whose top holds a component `controller`).
/// An `.ssd` of the controller and one plant FMU is the older mapping form (`None`).
fn wrapper_at(path: &Path, mapping_form: bool) -> Result<Option<Wrapper>> {
    if !is_system(path) {
        return Ok(None);
    }
    let description = match SystemDescription::open(path) {
        Ok(d) => d,
        // The older form is read by its own reader, which says what is wrong.
        Err(_) if mapping_form => return Ok(None),
        Err(e) => return Err(e),
    };
    let plant_elements: Vec<&Element> = description
        .system
        .elements
        .iter()
        .filter(
            |e| !matches!(e, Element::Component(c) if c.name == closed_loop::wrapper::CONTROLLER),
        )
        .collect();
    if mapping_form && matches!(plant_elements.as_slice(), [Element::Component(_)]) {
        return Ok(None);
    }
    Wrapper::split(&description)
}

impl PlantArgs {
    pub fn resolve(&self) -> Result<Plant> {
        let mut params = self.params.clone();
        if let Some(m) = self.model {
            params.push(format!("model={m}"));
        }
        let wrapper = match (&self.ssd, &self.plant) {
            (Some(ssd), None) => wrapper_at(ssd, true)?.map(|w| (ssd, w)),
            (_, Some(plant)) => wrapper_at(plant, false)?.map(|w| (plant, w)),
            (None, None) => None,
        };
        if let Some((path, wrapper)) = wrapper {
            return self.resolve_wrapper(path, wrapper, &params);
        }
        let amplifier = match (&self.amplifier, &self.coils) {
            (Some(fmu), Some(coils)) => match coils.split_once(',') {
                Some((a, b)) if !a.trim().is_empty() && !b.trim().is_empty() => Some(Amplifier {
                    source: fmu.clone(),
                    coils: [a.trim().to_string(), b.trim().to_string()],
                }),
                _ => {
                    return Err(format!("--coils {coils}: expected CONNECTOR_A,CONNECTOR_B").into());
                }
            },
            (None, None) => None,
            _ => return Err("--amplifier and --coils go together".into()),
        };
        // Through an amplifier the command is its input u, in V.
        let input = match (&self.input, &amplifier) {
            (Some(i), _) => Some(i.clone()),
            (None, Some(_)) => Some(AMPLIFIER_INPUT.to_string()),
            (None, None) => None,
        };
        let mut mapping = match (&self.ssd, &input, &self.position) {
            (Some(ssd), None, None) if self.velocity.is_none() => {
                let mut m = Mapping::from_ssd(ssd)?;
                m.plant_params.extend(mapping::parse_params(&params)?);
                m
            }
            (Some(_), _, _) => {
                return Err(
                    "give the mapping either as --ssd or as --input/--position/--velocity, not both"
                        .into(),
                );
            }
            (None, Some(i), Some(p)) => Mapping::from_cli(i, p, self.velocity.as_deref(), &params)?,
            (None, None, None) if self.velocity.is_none() => {
                // The project's own names: u in, theta and omega out.
                let mut m = Mapping::hydraulic_servo(false);
                m.plant_params = mapping::parse_params(&params)?;
                m.measured = None;
                m
            }
            _ => {
                return Err(
                    "the command-line mapping needs both --input and --position (--velocity goes with them)"
                        .into(),
                );
            }
        };
        if let Some(p) = &self.plant {
            mapping.plant = Some(p.clone());
        }
        let path = mapping.plant.clone().ok_or(
            "no plant: give --plant PATH (.fmu, .ssp, .ssd or a folder with SystemStructure.ssd), or an .ssd whose plant component has a source",
        )?;
        let ports = if is_system(&path) {
            // A system without the own plant's velocity output `omega` has none by default.
            if self.input.is_none() && self.ssd.is_none() {
                mapping.truth = None;
            }
            let mut read = vec![mapping.position.name.clone()];
            read.extend(mapping.velocity.iter().map(|v| v.name.clone()));
            read.extend(mapping.truth.iter().map(|v| v.name.clone()));
            Ports {
                drive: vec![mapping.input.name.clone()],
                read,
                insert: Vec::new(),
            }
        } else {
            Ports::default()
        };
        let wiring = Wiring {
            ports,
            amplifier,
            substeps: self.substeps()?,
        };
        let (model, notes) = load_plant(&path, &wiring)?;
        for line in &notes {
            println!("{line}");
        }
        self.plant(model, mapping)
    }

    /// The plant with its variables, this command line's step, the mapping checked and the
    /// parameters typed.
    fn plant(&self, model: Box<dyn PlantModel>, mapping: Mapping) -> Result<Plant> {
        let vars = model.variables();
        Plant {
            params: Vec::new(),
            h: self.step()?,
            input_range: "the plant input's declared range through the mapping".to_string(),
            model,
            vars,
            mapping,
        }
        .checked()
    }

    /// A wrapper says where the controller plugs in: the flags that say it too are refused,
    /// the others (`--param`, `--substeps`, `--step`) apply.
    fn resolve_wrapper(&self, path: &Path, wrapper: Wrapper, params: &[String]) -> Result<Plant> {
        let given: Vec<&str> = [
            ("--ssd", self.ssd.is_some() && self.plant.is_some()),
            ("--input", self.input.is_some()),
            ("--position", self.position.is_some()),
            ("--velocity", self.velocity.is_some()),
            ("--amplifier", self.amplifier.is_some()),
            ("--coils", self.coils.is_some()),
        ]
        .into_iter()
        .filter_map(|(flag, set)| set.then_some(flag))
        .collect();
        if !given.is_empty() {
            return Err(format!(
                "{} is a wrapper: its connections say where the controller plugs in, so {} cannot; change the wrapper, or give the plant system itself with the flags",
                path.display(),
                given.join(", ")
            )
            .into());
        }
        let wiring = Wiring {
            ports: wrapper.ports(),
            amplifier: None,
            substeps: self.substeps()?,
        };
        let mut mapping = wrapper.mapping.clone();
        mapping.plant = Some(path.to_path_buf());
        mapping.plant_params = mapping::parse_params(params)?;
        let system = SystemPlant::of(path, wrapper.plant, &wiring)?;
        for line in wrapper.notes.iter().chain(&system.summary()) {
            println!("{line}");
        }
        self.plant(Box::new(system), mapping)
    }

    /// `--substeps N`, 1 when absent; as a study's `substeps`, a whole number 1..=1000.
    fn substeps(&self) -> Result<usize> {
        match self.substeps {
            None => Ok(1),
            Some(n @ 1..=1000) => Ok(n),
            Some(n) => Err(format!("--substeps {n}: a whole number 1..=1000").into()),
        }
    }

    fn step(&self) -> Result<f64> {
        match self.step {
            Some(h) if h > 0.0 && h.is_finite() => Ok(h),
            Some(h) => Err(format!("--step {h}: must be a positive number of seconds").into()),
            None => Ok(DEFAULT_STEP),
        }
    }
}

impl Plant {
    /// The mapping checked against the plant's variables, the parameters typed.
    fn checked(mut self) -> Result<Plant> {
        let (vars, mapping) = (&self.vars, &mut self.mapping);
        if mapping
            .measured
            .as_ref()
            .is_some_and(|m| !vars.contains_key(&m.name))
        {
            mapping.measured = None;
        }
        mapping.check(vars)?;
        self.params = mapping.typed_plant_params(vars)?;
        // Through an amplifier the command acts only up to where the card saturates.
        if let Some((limit, why)) = self.model.input_limit(&mapping.input.name, &self.params) {
            println!("{why}");
            if let Some(v) = self.vars.get_mut(&mapping.input.name) {
                v.min = Some(v.min.map_or(-limit, |m| m.max(-limit)));
                v.max = Some(v.max.map_or(limit, |m| m.min(limit)));
            }
            self.input_range = "through the amplifier: where its current stops growing".to_string();
        }
        Ok(self)
    }
}

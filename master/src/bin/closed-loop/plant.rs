//! The plant the command line names (one FMU, or an SSP system), with its mapping to the
//! controller and its typed parameters (`identify` and `loop`).

use crate::PlantArgs;
use closed_loop::mapping::{self, Mapping, VarInfo};
use closed_loop::plant::{AMPLIFIER_INPUT, Amplifier, PlantModel, Wiring, is_system, load_plant};
use closed_loop::system::Ports;
use closed_loop::{Result, Value};
use std::collections::HashMap;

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

impl PlantArgs {
    pub fn resolve(&self) -> Result<Plant> {
        let mut params = self.params.clone();
        if let Some(m) = self.model {
            params.push(format!("model={m}"));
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
            (Some(ssd), None, None) => {
                let mut m = Mapping::from_ssd(ssd)?;
                m.plant_params.extend(mapping::parse_params(&params)?);
                m
            }
            (Some(_), _, _) => {
                return Err(
                    "give the mapping either as --ssd or as --input/--position, not both".into(),
                );
            }
            (None, Some(i), Some(p)) => Mapping::from_cli(i, p, self.velocity.as_deref(), &params)?,
            (None, None, None) => {
                // The project's own names: u in, theta and omega out.
                let mut m = Mapping::hydraulic_servo(false);
                m.plant_params = mapping::parse_params(&params)?;
                m.measured = None;
                m
            }
            _ => return Err("the command-line mapping needs both --input and --position".into()),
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
            substeps: self.substeps.unwrap_or(1),
        };
        let (model, notes) = load_plant(&path, &wiring)?;
        for line in &notes {
            println!("{line}");
        }
        let mut vars = model.variables();
        if mapping
            .measured
            .as_ref()
            .is_some_and(|m| !vars.contains_key(&m.name))
        {
            mapping.measured = None;
        }
        mapping.check(&vars)?;
        let params = mapping.typed_plant_params(&vars)?;
        // Through an amplifier the command acts only up to where the card saturates.
        let mut input_range = "the plant input's declared range through the mapping".to_string();
        if let Some((limit, why)) = model.input_limit(&mapping.input.name, &params) {
            println!("{why}");
            if let Some(v) = vars.get_mut(&mapping.input.name) {
                v.min = Some(v.min.map_or(-limit, |m| m.max(-limit)));
                v.max = Some(v.max.map_or(limit, |m| m.min(limit)));
            }
            input_range = "through the amplifier: where its current stops growing".to_string();
        }
        let h = match self.step {
            Some(h) if h > 0.0 && h.is_finite() => h,
            Some(h) => {
                return Err(format!("--step {h}: must be a positive number of seconds").into());
            }
            None => DEFAULT_STEP,
        };
        Ok(Plant {
            model,
            vars,
            mapping,
            params,
            h,
            input_range,
        })
    }
}

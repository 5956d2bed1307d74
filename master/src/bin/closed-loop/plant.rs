//! The plant FMU the command line names, with its mapping to the controller and its typed
//! parameters (`identify` and `loop`).

use crate::PlantArgs;
use closed_loop::mapping::{self, Mapping, VarInfo};
use closed_loop::{Fmu, Result, Value};
use std::collections::HashMap;

/// A plant resolved from the command line: the FMU, its variables, the mapping and the typed
/// parameters.
pub struct Plant {
    pub fmu: Fmu,
    pub vars: HashMap<String, VarInfo>,
    pub mapping: Mapping,
    pub params: Vec<(String, Value)>,
}

impl PlantArgs {
    pub fn resolve(&self) -> Result<Plant> {
        let mut params = self.params.clone();
        if let Some(m) = self.model {
            params.push(format!("model={m}"));
        }
        let mut mapping = match (&self.ssd, &self.input, &self.position) {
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
            "no plant FMU: give --plant PATH.fmu (or an .ssd whose plant component has a source)",
        )?;
        let vars = mapping::model_variables(&path)?;
        if mapping
            .measured
            .as_ref()
            .is_some_and(|m| !vars.contains_key(&m.name))
        {
            mapping.measured = None;
        }
        mapping.check(&vars)?;
        let params = mapping.typed_plant_params(&vars)?;
        Ok(Plant {
            fmu: Fmu::load(&path)?,
            vars,
            mapping,
            params,
        })
    }
}

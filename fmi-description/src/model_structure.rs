//! What an importer that couples FMUs needs beyond the variables: ModelStructure's outputs
//! with their dependencies (which inputs an output depends on directly decides the stepping
//! order of a system) and `UnitDefinitions` (to convert values given in other units).

use crate::schema::{Node, Refusal};
use crate::{ModelDescription, Standard, number};
use std::collections::{HashMap, HashSet};

/// The SI base units of a [`BaseUnit`]'s exponents, in their order.
pub const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// A unit's `<BaseUnit>`: SI value = factor · value + offset, of the dimension `exponents`
/// (kg, m, s, A, K, mol, cd, rad).
#[derive(Clone, Debug, PartialEq)]
pub struct BaseUnit {
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
}

/// An output of ModelStructure: its name and the variables it depends on, `None` when it
/// lists none (it depends on every input, as both standards say).
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    pub name: String,
    pub dependencies: Option<Vec<String>>,
}

impl ModelDescription {
    /// The inputs some output depends on directly.
    pub fn direct_inputs(&self) -> HashSet<String> {
        let inputs: Vec<&str> = self
            .variables
            .iter()
            .filter(|v| v.causality == "input")
            .map(|v| v.name.as_str())
            .collect();
        let mut direct = HashSet::new();
        for output in &self.outputs {
            match &output.dependencies {
                None => direct.extend(inputs.iter().map(|n| n.to_string())),
                Some(names) => direct.extend(
                    names
                        .iter()
                        .filter(|n| inputs.contains(&n.as_str()))
                        .cloned(),
                ),
            }
        }
        direct
    }
}

/// `UnitDefinitions` by name (a unit without a `<BaseUnit>` is dimensionless, factor 1).
pub(crate) fn unit_definitions(root: &Node) -> HashMap<String, BaseUnit> {
    root.child("UnitDefinitions")
        .into_iter()
        .flat_map(|d| d.children("Unit"))
        .filter_map(|u| {
            let base = u.child("BaseUnit")?;
            let mut exponents = [0; 8];
            for (x, key) in exponents.iter_mut().zip(BASE_UNITS) {
                *x = base
                    .attribute(key)
                    .and_then(|v| v.trim().parse().ok())
                    .unwrap_or(0);
            }
            let definition = BaseUnit {
                exponents,
                factor: number(base.attribute("factor")).unwrap_or(1.0),
                offset: number(base.attribute("offset")).unwrap_or(0.0),
            };
            Some((u.attribute("name")?.to_string(), definition))
        })
        .collect()
}

/// ModelStructure's outputs: FMI 2.0 `<Outputs><Unknown index dependencies/>` (1-based
/// indices of the ScalarVariables), FMI 3.0 `<Output valueReference dependencies/>`.
pub(crate) fn outputs(root: &Node, standard: Standard) -> Result<Vec<Output>, Refusal> {
    let variables: Vec<&Node> = root
        .child("ModelVariables")
        .map(|m| m.children.iter().collect())
        .unwrap_or_default();
    let name_of = |n: &Node| n.attribute("name").unwrap_or_default().to_string();
    let by_reference: HashMap<&str, &Node> = variables
        .iter()
        .filter_map(|v| Some((v.attribute("valueReference")?.trim(), *v)))
        .collect();
    let find = |item: &str| -> Option<String> {
        match standard {
            Standard::Fmi2 => item
                .trim()
                .parse::<usize>()
                .ok()
                .and_then(|i| i.checked_sub(1))
                .and_then(|i| variables.get(i))
                .map(|v| name_of(v)),
            Standard::Fmi3 => by_reference.get(item.trim()).map(|v| name_of(v)),
        }
    };
    let listed: Vec<&Node> = match (standard, root.child("ModelStructure")) {
        (_, None) => Vec::new(),
        (Standard::Fmi2, Some(s)) => s
            .children("Outputs")
            .flat_map(|o| o.children("Unknown"))
            .collect(),
        (Standard::Fmi3, Some(s)) => s.children("Output").collect(),
    };
    let key = match standard {
        Standard::Fmi2 => "index",
        Standard::Fmi3 => "valueReference",
    };
    listed
        .into_iter()
        .map(|o| {
            let name = o.attribute(key).and_then(find).unwrap_or_default();
            let dependencies = o
                .attribute("dependencies")
                .map(|list| {
                    list.split_whitespace()
                        .map(|item| {
                            find(item).ok_or_else(|| Refusal {
                                line: o.line,
                                reason: format!(
                                    "ModelStructure: a dependency `{item}` names no variable"
                                ),
                            })
                        })
                        .collect::<Result<Vec<_>, _>>()
                })
                .transpose()?;
            Ok(Output { name, dependencies })
        })
        .collect()
}

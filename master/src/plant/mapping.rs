//! How any plant FMU connects to the controller: the command input (with a gain and an offset),
//! the position output (with a gain), the velocity output if there is one, and start values for
//! the plant's parameters.
//!
//! ```text
//!   plant input   = input.gain · u + input.offset          (u in the controller's unit, V)
//!   theta         = position.gain · plant position output   (controller's unit, rad)
//!   omega         = velocity.gain · plant velocity output    (or a filtered difference of theta)
//! ```
//!
//! Two ways to write it down:
//! - **SSP** (`.ssd`, SSP 1.0): the connections `controller.u → plant.X`, `plant.Y →
//!   controller.theta` and optionally `plant.Z → controller.omega`, each with an optional
//!   `ssc:LinearTransformation factor offset`; the plant's parameters as `plant.NAME` in the
//!   system's ParameterBindings, inline or in a `.ssv` file (`source=`), and the controller's as
//!   `controller.NAME`. An `ssd:Annotation type="org.tsmcspo.mapping"` may name the plant's exact
//!   position (`<Truth connector="theta" factor="1"/>`) when `theta` is an encoder reading, so the
//!   metrics use the exact angle. [`Mapping::from_ssd`] reads it as a [`wrapper`](crate::plant::wrapper)
//!   whose plant is one FMU, with the same reader and rules (prefixes, units, refusals).
//! - **Command line**: `--input NAME[:GAIN[:OFFSET]] --position NAME[:GAIN] [--velocity
//!   NAME[:GAIN]] [--param NAME=VALUE ...]`, where GAIN may be a number, `deg` (π/180) or `rpm`
//!   (π/30). [`Port::parse`].

use crate::Result;
use crate::import::fmu::Value;
use fmi_description::ModelDescription;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// One plant variable and its linear transformation to or from the controller's unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Port {
    pub name: String,
    pub gain: f64,
    pub offset: f64,
}

impl Port {
    pub fn new(name: &str) -> Port {
        Port {
            name: name.to_string(),
            gain: 1.0,
            offset: 0.0,
        }
    }

    /// `NAME[:GAIN[:OFFSET]]`; GAIN may be `deg` (π/180) or `rpm` (π/30).
    pub fn parse(spec: &str) -> Result<Port> {
        let mut parts = spec.split(':');
        let name = parts.next().unwrap_or_default().trim();
        if name.is_empty() {
            return Err(format!("`{spec}`: expected NAME[:GAIN[:OFFSET]]").into());
        }
        let number = |s: &str| -> Result<f64> {
            match s.trim() {
                "deg" => Ok(std::f64::consts::PI / 180.0),
                "rpm" => Ok(std::f64::consts::PI / 30.0),
                x => x
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| format!("`{spec}`: `{x}` is not a finite number").into()),
            }
        };
        let gain = parts.next().map(number).transpose()?.unwrap_or(1.0);
        let offset = parts.next().map(number).transpose()?.unwrap_or(0.0);
        if gain == 0.0 {
            return Err(format!("`{spec}`: a gain of 0 disconnects the variable").into());
        }
        Ok(Port {
            name: name.to_string(),
            gain,
            offset,
        })
    }
}

/// A plant variable's declared type and range, from its modelDescription.xml.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VarInfo {
    pub kind: String,
    pub causality: String,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// The mapping of one plant FMU to the controller.
#[derive(Clone, Debug, PartialEq)]
pub struct Mapping {
    /// The plant FMU, when the mapping names it (an SSD component's `source`).
    pub plant: Option<PathBuf>,
    pub input: Port,
    pub position: Port,
    pub velocity: Option<Port>,
    /// The exact position for the metrics, when `position` is a measurement (an encoder).
    pub truth: Option<Port>,
    /// A measured position to record in the trace (default: `position`), when the loop feeds
    /// back the exact one.
    pub measured: Option<Port>,
    /// Start values of the plant's parameters, as text until the FMU says their type.
    pub plant_params: Vec<(String, String)>,
    /// Controller parameters the mapping carries (`controller.NAME` in an SSD).
    pub controller_params: Vec<(String, String)>,
}

impl Mapping {
    /// The project's own plant `hydraulic_servo`: `u` in, `theta` (or the encoder's
    /// `theta_meas`) and `omega` out, all in the controller's units.
    pub fn hydraulic_servo(encoder: bool) -> Mapping {
        Mapping {
            plant: None,
            input: Port::new("u"),
            position: Port::new(if encoder { "theta_meas" } else { "theta" }),
            velocity: Some(Port::new("omega")),
            truth: Some(Port::new("theta")),
            measured: Some(Port::new("theta_meas")),
            plant_params: Vec::new(),
            controller_params: Vec::new(),
        }
    }

    /// The command-line form.
    pub fn from_cli(
        input: &str,
        position: &str,
        velocity: Option<&str>,
        params: &[String],
    ) -> Result<Mapping> {
        let plant_params = parse_params(params)?;
        Ok(Mapping {
            plant: None,
            input: Port::parse(input)?,
            position: Port::parse(position)?,
            velocity: velocity.map(Port::parse).transpose()?,
            truth: None,
            measured: None,
            plant_params,
            controller_params: Vec::new(),
        })
    }

    /// The position the metrics use: the exact one if named, else the fed-back one.
    pub fn truth(&self) -> &Port {
        self.truth.as_ref().unwrap_or(&self.position)
    }

    /// The position recorded as the trace's `theta_meas`.
    pub fn measured(&self) -> &Port {
        self.measured.as_ref().unwrap_or(&self.position)
    }

    /// The plant's parameters as values of the type its modelDescription.xml declares.
    pub fn typed_plant_params(
        &self,
        vars: &HashMap<String, VarInfo>,
    ) -> Result<Vec<(String, Value)>> {
        typed(&self.plant_params, vars, "plant")
    }

    /// Checks every named variable against the plant's modelDescription.xml.
    pub fn check(&self, vars: &HashMap<String, VarInfo>) -> Result {
        let need = |port: &Port, causality: &str, role: &str| -> Result {
            match vars.get(&port.name) {
                None => Err(format!(
                    "the plant has no variable `{}` (the mapping's {role}); its inputs: {}; outputs: {}",
                    port.name,
                    names_of(vars, "input"),
                    names_of(vars, "output")
                )
                .into()),
                Some(v) if v.kind != "Real" => Err(format!(
                    "the plant's `{}` (the mapping's {role}) is {}, not Real",
                    port.name, v.kind
                )
                .into()),
                Some(v) if v.causality != causality => Err(format!(
                    "the plant's `{}` (the mapping's {role}) has causality {}, expected {causality}",
                    port.name, v.causality
                )
                .into()),
                Some(_) => Ok(()),
            }
        };
        need(&self.input, "input", "command input")?;
        need(&self.position, "output", "position")?;
        if let Some(v) = &self.velocity {
            need(v, "output", "velocity")?;
        }
        if let Some(t) = &self.truth {
            need(t, "output", "exact position")?;
        }
        Ok(())
    }

    /// The command limit in the controller's unit that keeps the plant's input inside its
    /// declared [min, max]: the smaller distance of the two ends from the offset, divided by
    /// the gain. `None` when the input declares no range.
    pub fn u_max(&self, vars: &HashMap<String, VarInfo>) -> Option<f64> {
        let v = vars.get(&self.input.name)?;
        let g = self.input.gain.abs();
        let up = v.max.map(|m| (m - self.input.offset) / g);
        let down = v.min.map(|m| (self.input.offset - m) / g);
        let limit = match (up, down) {
            (Some(a), Some(b)) => a.min(b),
            (Some(a), None) => a,
            (None, Some(b)) => b,
            (None, None) => return None,
        };
        (limit > 0.0).then_some(limit)
    }

    /// What feeds the controller's `omega`, in words, for the user.
    pub fn velocity_source(&self) -> String {
        match &self.velocity {
            Some(v) => format!("the plant's `{}` x {}", v.name, v.gain),
            None => format!(
                "no velocity output: the controller's omega gets a filtered difference of theta \
(first order, {VELOCITY_FILTER} rad/s); SMCSPO and TSMCSPO do not use it, they use the SPO's own estimate omega_hat"
            ),
        }
    }
}

/// `NAME=VALUE` pairs of the command line, as text until the FMU says their type.
pub fn parse_params(params: &[String]) -> Result<Vec<(String, String)>> {
    params
        .iter()
        .map(|p| {
            p.split_once('=')
                .map(|(n, v)| (n.trim().to_string(), v.trim().to_string()))
                .ok_or_else(|| format!("--param {p}: expected NAME=VALUE").into())
        })
        .collect()
}

/// Corner frequency of the filtered difference that stands in for a missing velocity output.
pub const VELOCITY_FILTER: f64 = 100.0;

fn names_of(vars: &HashMap<String, VarInfo>, causality: &str) -> String {
    let mut n: Vec<&str> = vars
        .iter()
        .filter(|(_, v)| v.causality == causality)
        .map(|(k, _)| k.as_str())
        .collect();
    n.sort_unstable();
    if n.is_empty() {
        "none".into()
    } else {
        n.join(", ")
    }
}

/// "the plant has no variable `m_load`", with the variables of that name inside the
/// components of a system (`axis.cylinder.m_load`) as the names to give.
fn unknown_variable(vars: &HashMap<String, VarInfo>, name: &str, who: &str) -> String {
    let suffix = format!(".{name}");
    let mut inside: Vec<&str> = vars
        .keys()
        .filter(|k| k.ends_with(&suffix))
        .map(String::as_str)
        .collect();
    inside.sort_unstable();
    match inside.as_slice() {
        [] => format!("the {who} has no variable named `{name}`"),
        _ => format!(
            "the {who} has no variable named `{name}`; a system's variables are named by their component's path: {}",
            inside.join(", ")
        ),
    }
}

/// Text values to the types the FMU declares (Integer, Enumeration, Boolean → Int).
pub fn typed(
    params: &[(String, String)],
    vars: &HashMap<String, VarInfo>,
    who: &str,
) -> Result<Vec<(String, Value)>> {
    params
        .iter()
        .map(|(name, text)| {
            let info = vars
                .get(name)
                .ok_or_else(|| unknown_variable(vars, name, who))?;
            let bad = || match info.kind.as_str() {
                "Real" => format!(
                    "{who} parameter {name} = `{text}`: not a Real (a plain number, in the unit the FMU declares for it)"
                ),
                kind => format!("{who} parameter {name} = `{text}`: not a {kind}"),
            };
            let v = match info.kind.as_str() {
                "Real" => Value::Real(
                    text.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(bad)?,
                ),
                "Integer" | "Enumeration" => Value::Int(text.parse::<i32>().map_err(|_| bad())?),
                other => {
                    return Err(format!(
                        "{who} parameter {name}: {other} parameters cannot be set here (Real, Integer and Enumeration can)"
                    )
                    .into());
                }
            };
            Ok((name.clone(), v))
        })
        .collect()
}

/// `x` as a value of the variable `name` in `vars`: Real, or Integer/Enumeration when `x` is
/// a whole number (a study file writes both as numbers).
pub fn value_of(vars: &HashMap<String, VarInfo>, name: &str, x: f64, who: &str) -> Result<Value> {
    let info = vars
        .get(name)
        .ok_or_else(|| unknown_variable(vars, name, who))?;
    match info.kind.as_str() {
        "Real" => Ok(Value::Real(x)),
        "Integer" | "Enumeration" if x.fract() == 0.0 && x.abs() <= f64::from(i32::MAX) => {
            Ok(Value::Int(x as i32))
        }
        "Integer" | "Enumeration" => {
            Err(format!("`{name}` is an Integer or Enumeration; {x} is not a whole number").into())
        }
        _ => Err(format!("`{name}` is neither Real, Integer nor Enumeration").into()),
    }
}

/// The modelDescription.xml of a packed FMU: every variable's type, causality and range.
pub fn model_variables(fmu: &Path) -> Result<HashMap<String, VarInfo>> {
    Ok(var_infos(&ModelDescription::from_fmu(fmu)?))
}

/// The variables of a modelDescription.xml (checked as [`ModelDescription::parse`] does).
pub fn parse_model_variables(xml: &str) -> Result<HashMap<String, VarInfo>> {
    Ok(var_infos(&ModelDescription::parse(xml)?))
}

/// The variables of a checked model description.
pub fn var_infos(d: &ModelDescription) -> HashMap<String, VarInfo> {
    d.variables
        .iter()
        .map(|v| {
            // FMI 3.0's types under FMI 2.0's names, which the mapping's checks speak.
            let kind = match v.kind.as_str() {
                "Float64" => "Real",
                "Int32" | "Int64" => "Integer",
                other => other,
            };
            let info = VarInfo {
                kind: kind.to_string(),
                causality: v.causality.clone(),
                min: v.min,
                max: v.max,
            };
            (v.name.clone(), info)
        })
        .collect()
}

/// Reads the parameters of a `.ssv` file as (name, text).
pub fn read_ssv(path: &Path) -> Result<Vec<(String, String)>> {
    Ok(ssp_description::read_ssv(path)?
        .into_iter()
        .map(|p| (p.name, p.value))
        .collect())
}

/// Writes a `.ssv` parameter set (SSP 1.0).
pub fn write_ssv(path: &Path, set_name: &str, params: &[(String, Value)]) -> Result {
    let values: Vec<(String, ssp_description::ssv::Value)> = params
        .iter()
        .map(|(name, v)| {
            let v = match *v {
                Value::Real(x) => ssp_description::ssv::Value::Real(x),
                Value::Int(i) => ssp_description::ssv::Value::Integer(i),
            };
            (name.clone(), v)
        })
        .collect();
    ssp_description::write_ssv(path, set_name, &values)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn cli_form_and_input_range() {
        let m = Mapping::from_cli("i:80:40", "x:2", Some("n:rpm"), &["m=3".into()]).unwrap();
        assert_eq!(
            m.velocity.as_ref().unwrap().gain,
            std::f64::consts::PI / 30.0
        );
        let vars = parse_model_variables(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="p" guid="{g}">
            <CoSimulation modelIdentifier="p"/>
            <ModelVariables>
            <ScalarVariable name="i" valueReference="0" causality="input"><Real min="-800" max="800" start="0"/></ScalarVariable>
            <ScalarVariable name="m" valueReference="1" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
            </ModelVariables><ModelStructure/></fmiModelDescription>"#,
        )
        .unwrap();
        // (800 − 40)/80 above, (40 + 800)/80 below: the smaller one.
        assert_eq!(m.u_max(&vars), Some(9.5));
        assert_eq!(
            m.typed_plant_params(&vars).unwrap(),
            vec![("m".into(), Value::Int(3))]
        );
        assert!(Port::parse("x:0").is_err());
        assert!(Port::parse("x:abc").is_err());
        assert!(m.check(&vars).is_err(), "x is not a plant output");
    }
}

//! What a system master needs to know of a component's modelDescription.xml beyond its
//! variables: the interfaces it offers and which inputs its outputs depend on directly
//! (ModelStructure), for the stepping order of a system ([`crate::system::Flat`]).

use crate::Result;
use quick_xml::events::{BytesStart, Event};
use ssp_description::{BASE_UNITS, Unit};
use std::collections::{HashMap, HashSet};
use std::io::Read;
use std::path::Path;

/// The interfaces and direct dependencies of one FMU.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Structure {
    pub fmi_version: String,
    pub co_simulation: bool,
    pub model_exchange: bool,
    pub can_handle_variable_step: bool,
    pub can_get_and_set_state: bool,
    /// The inputs some output depends on directly (an output without `dependencies` depends
    /// on every input, as both standards say).
    pub feedthrough: HashSet<String>,
    /// The declared unit of each variable that has one.
    pub units: HashMap<String, String>,
    /// `UnitDefinitions`, as the SSD's units.
    pub unit_definitions: HashMap<String, Unit>,
}

fn attr(e: &BytesStart, key: &str) -> Result<Option<String>> {
    for a in e.attributes() {
        let a = a?;
        if a.key.local_name().as_ref() == key.as_bytes() {
            return Ok(Some(a.unescape_value()?.into_owned()));
        }
    }
    Ok(None)
}

/// Reads the structure from the modelDescription.xml inside the FMU at `fmu`.
pub fn of_fmu(fmu: &Path) -> Result<Structure> {
    let file =
        std::fs::File::open(fmu).map_err(|e| format!("cannot open {}: {e}", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| format!("{} is not an FMU archive: {e}", fmu.display()))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| format!("{}: {e}", fmu.display()))?
        .read_to_string(&mut xml)?;
    parse(&xml).map_err(|e| format!("{}: {e}", fmu.display()).into())
}

/// Reads the structure from modelDescription.xml text (FMI 2.0 or 3.0).
pub fn parse(xml: &str) -> Result<Structure> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut s = Structure::default();
    // FMI 2.0 refers to variables by their 1-based index, FMI 3.0 by value reference.
    let mut by_index: Vec<(String, String)> = Vec::new();
    let mut by_vr: HashMap<String, (String, String)> = HashMap::new();
    let mut inputs: Vec<String> = Vec::new();
    let mut outputs: Vec<Option<Vec<String>>> = Vec::new();
    let mut in_variables = false;
    let mut variable: Option<String> = None;
    let mut unit: Option<String> = None;
    let mut in_outputs = false;
    let is_true = |v: Option<String>| matches!(v.as_deref(), Some("true") | Some("1"));
    loop {
        let (e, empty) = match reader.read_event()? {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) => {
                match e.local_name().as_ref() {
                    b"ModelVariables" => in_variables = false,
                    b"Outputs" => in_outputs = false,
                    _ => {}
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = e.local_name();
        match name.as_ref() {
            b"fmiModelDescription" => s.fmi_version = attr(&e, "fmiVersion")?.unwrap_or_default(),
            b"CoSimulation" => {
                s.co_simulation = true;
                s.can_handle_variable_step =
                    is_true(attr(&e, "canHandleVariableCommunicationStepSize")?);
                // FMI 2.0 spells it FMUstate, FMI 3.0 FMUState.
                s.can_get_and_set_state = is_true(attr(&e, "canGetAndSetFMUstate")?)
                    || is_true(attr(&e, "canGetAndSetFMUState")?);
            }
            b"ModelExchange" => s.model_exchange = true,
            b"ModelVariables" if !empty => in_variables = true,
            b"Unit" if !in_variables => unit = attr(&e, "name")?,
            b"BaseUnit" => {
                if let Some(name) = unit.take() {
                    let mut exponents = [0; 8];
                    for (x, key) in exponents.iter_mut().zip(BASE_UNITS) {
                        *x = attr(&e, key)?.and_then(|v| v.parse().ok()).unwrap_or(0);
                    }
                    let number = |key: &str| -> Result<Option<f64>> {
                        Ok(attr(&e, key)?.and_then(|v| v.trim().parse().ok()))
                    };
                    let definition = Unit {
                        exponents,
                        factor: number("factor")?.unwrap_or(1.0),
                        offset: number("offset")?.unwrap_or(0.0),
                    };
                    s.unit_definitions.insert(name, definition);
                }
            }
            // FMI 2.0: the unit on the type element inside the ScalarVariable.
            b"Real" if in_variables => {
                if let (Some(v), Some(u)) = (variable.clone(), attr(&e, "unit")?) {
                    s.units.insert(v, u);
                }
            }
            b"Outputs" if !empty => in_outputs = true,
            // FMI 2.0 outputs: <Outputs><Unknown index dependencies/></Outputs>.
            b"Unknown" if in_outputs => outputs.push(dependencies(&e, &by_index, None)?),
            // FMI 3.0 outputs: <Output valueReference dependencies/>.
            b"Output" if !in_variables => outputs.push(dependencies(&e, &by_index, Some(&by_vr))?),
            _ if in_variables => {
                variable = attr(&e, "name")?;
                if let (Some(n), Some(u)) = (variable.clone(), attr(&e, "unit")?) {
                    // FMI 3.0: the unit on the variable itself.
                    s.units.insert(n, u);
                }
                if let (Some(n), Some(causality)) = (attr(&e, "name")?, attr(&e, "causality")?) {
                    if causality == "input" {
                        inputs.push(n.clone());
                    }
                    let entry = (n, causality);
                    if let Some(vr) = attr(&e, "valueReference")? {
                        by_vr.insert(vr, entry.clone());
                    }
                    by_index.push(entry);
                } else if name.as_ref() == b"ScalarVariable" {
                    // FMI 2.0's default causality is local: it still takes an index.
                    by_index.push((attr(&e, "name")?.unwrap_or_default(), "local".into()));
                }
            }
            _ => {}
        }
    }
    for deps in outputs {
        match deps {
            None => s.feedthrough.extend(inputs.iter().cloned()),
            Some(names) => s
                .feedthrough
                .extend(names.into_iter().filter(|n| inputs.contains(n))),
        }
    }
    Ok(s)
}

/// The names an output lists in `dependencies`, or `None` when it lists none (it depends on
/// everything).
fn dependencies(
    e: &BytesStart,
    by_index: &[(String, String)],
    by_vr: Option<&HashMap<String, (String, String)>>,
) -> Result<Option<Vec<String>>> {
    let Some(list) = attr(e, "dependencies")? else {
        return Ok(None);
    };
    let mut names = Vec::new();
    for item in list.split_whitespace() {
        let found = match by_vr {
            Some(vrs) => vrs.get(item).map(|v| v.0.clone()),
            None => item
                .parse::<usize>()
                .ok()
                .and_then(|i| i.checked_sub(1))
                .and_then(|i| by_index.get(i))
                .map(|v| v.0.clone()),
        };
        names.push(
            found.ok_or_else(|| {
                format!("ModelStructure: a dependency `{item}` names no variable")
            })?,
        );
    }
    Ok(Some(names))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn fmi2_outputs_name_the_inputs_they_depend_on() {
        let s = parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="v" guid="g">
            <CoSimulation modelIdentifier="v" canHandleVariableCommunicationStepSize="true"/>
            <ModelVariables>
              <ScalarVariable name="i" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
              <ScalarVariable name="p" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
              <ScalarVariable name="spool" valueReference="2"><Real/></ScalarVariable>
              <ScalarVariable name="q" valueReference="3" causality="output"><Real/></ScalarVariable>
              <ScalarVariable name="x" valueReference="4" causality="output"><Real/></ScalarVariable>
            </ModelVariables>
            <ModelStructure><Outputs>
              <Unknown index="4" dependencies="2 3"/>
              <Unknown index="5" dependencies=""/>
            </Outputs></ModelStructure></fmiModelDescription>"#,
        )
        .unwrap();
        assert!(s.co_simulation && !s.model_exchange && s.can_handle_variable_step);
        assert_eq!(s.feedthrough, HashSet::from(["p".to_string()]));
        let all = parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="v" guid="g"><ModelExchange modelIdentifier="v"/>
            <ModelVariables>
              <ScalarVariable name="i" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
              <ScalarVariable name="q" valueReference="3" causality="output"><Real/></ScalarVariable>
            </ModelVariables>
            <ModelStructure><Outputs><Unknown index="2"/></Outputs></ModelStructure></fmiModelDescription>"#,
        )
        .unwrap();
        assert!(!all.co_simulation && all.model_exchange);
        assert_eq!(all.feedthrough, HashSet::from(["i".to_string()]));
    }

    #[test]
    fn fmi3_outputs_refer_to_value_references() {
        let s = parse(
            r#"<fmiModelDescription fmiVersion="3.0" modelName="v" instantiationToken="g">
            <CoSimulation modelIdentifier="v" canGetAndSetFMUState="true"/>
            <ModelVariables>
              <Float64 name="u" valueReference="7" causality="input" start="0"/>
              <Float64 name="w" valueReference="8" causality="input" start="0"/>
              <Float64 name="y" valueReference="9" causality="output"/>
            </ModelVariables>
            <ModelStructure><Output valueReference="9" dependencies="8"/></ModelStructure>
            </fmiModelDescription>"#,
        )
        .unwrap();
        assert_eq!(s.fmi_version, "3.0");
        assert_eq!(s.feedthrough, HashSet::from(["w".to_string()]));
    }
}

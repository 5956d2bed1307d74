//! A plant that is an SSP 1.0 system: a `.ssp` archive or a folder with `SystemStructure.ssd`,
//! read by [`ssp_description`] (what it takes and refuses is said there), resolved here into
//! what a master couples. An FMU component runs as Co-Simulation, whatever `implementation`
//! says, when the FMU offers it; a parameter value with a unit is converted to the unit the
//! component's FMU declares.
//!
//! A connection may name a connector inside a system element with a dotted path
//! (`endElement="plant" endConnector="axis.coil_a"`: the connector `coil_a` of the system
//! `axis` inside `plant`), which a wrapper around an unchanged user system needs to reach a
//! command connector the system does not expose; the connection that ended there (a stimulus)
//! is replaced, and a note says so. This is this master's extension: SSP 1.0 connects only an
//! element's own connectors.
//!
//! [`Flat`] resolves the tree into what a master couples: the components under their qualified
//! names (`outer.inner.component`), every component input's source (another component's output
//! or an input connector of the top system) with the transformations on the way composed, the
//! top system's outputs, the parameters of each component (an outer binding overrides an inner
//! one), and an order in which a Gauss-Seidel master steps them (from the components'
//! ModelStructure: only a cycle of direct dependencies is an algebraic loop).

use crate::Result;
use crate::import::archive::Structure;
use ssp_description::finite;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

pub use ssp_description::{
    Component, Connection, Connector, DefaultExperiment, Element, End, Parameter, Scratch, System,
    SystemDescription, Unit, between, compose, conversion,
};

/// A value's way from its source to where it is used: `factor · source + offset`.
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    /// The index of the component in [`Flat::components`], or `None` for an input connector of
    /// the top system.
    pub component: Option<usize>,
    pub connector: String,
    pub factor: f64,
    pub offset: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct FlatComponent {
    /// `system.inner.component`, the top system's name left out.
    pub path: String,
    pub source: PathBuf,
    /// The SSD's `implementation` of the component, if it gives one.
    pub implementation: Option<String>,
    /// (variable, value as text), the outermost binding last so that it wins.
    pub parameters: Vec<(String, String)>,
    /// (input connector, where its value comes from), for every connection that ends at the
    /// component; an input nothing is connected to keeps its start value.
    pub inputs: Vec<(String, Source)>,
}

/// A system resolved for a master (see the module's documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Flat {
    /// In Gauss-Seidel order: every component after the components its inputs come from,
    /// except across the connections in `delayed`.
    pub components: Vec<FlatComponent>,
    /// The top system's output connectors and their sources.
    pub outputs: Vec<(String, Source)>,
    /// Feedback loops broken: (component path, input connector) that gets the value of the
    /// previous communication step.
    pub delayed: Vec<(String, String)>,
    /// The inputs the master sets: the top system's input connectors, then the connectors it
    /// was asked to drive ([`Flat::with_ports`]) under their qualified names.
    pub inputs: Vec<String>,
    /// What was reinterpreted or replaced on the way, for the user.
    pub notes: Vec<String>,
}

/// Where every connection in the tree ends: (qualified end) → (qualified start, factor, offset).
type Wiring = HashMap<(String, String), (String, String, f64, f64)>;

fn qualify(path: &str, element: Option<&str>) -> String {
    match (path.is_empty(), element) {
        (_, None) => path.to_string(),
        (true, Some(e)) => e.to_string(),
        (false, Some(e)) => format!("{path}.{e}"),
    }
}

/// What [`collect`] gathers from the whole tree.
#[derive(Default)]
struct Collected {
    wiring: Wiring,
    components: Vec<FlatComponent>,
    systems: Vec<String>,
    /// (depth, the parameter under its qualified name)
    bindings: Vec<(usize, Parameter)>,
    notes: Vec<String>,
    /// Connector ends that a connection of an outer system reaches into (a dotted connector),
    /// and that connection, for the note: the inner connection that ended there gives way.
    reached: HashMap<(String, String), String>,
}

/// Where a connection's end is: the element's path relative to `system` (`None`: a connector
/// of the system itself), the connector's name and its declaration, if any. A dotted connector
/// that a system element does not declare reaches into it (`axis.coil_a` of `plant`: the
/// connector `coil_a` of `plant.axis`).
fn locate_end<'a>(
    system: &'a System,
    end: &End,
) -> (Option<String>, String, Option<&'a Connector>) {
    let Some(name) = &end.element else {
        let declared = system.connectors.iter().find(|c| c.name == end.connector);
        return (None, end.connector.clone(), declared);
    };
    let not_declared = (Some(name.clone()), end.connector.clone(), None);
    let Some(element) = system.elements.iter().find(|x| match x {
        Element::Component(c) => c.name == *name,
        Element::System(s) => s.name == *name,
    }) else {
        return not_declared;
    };
    let connectors = match element {
        Element::Component(c) => &c.connectors,
        Element::System(s) => &s.connectors,
    };
    if let Some(c) = connectors.iter().find(|c| c.name == end.connector) {
        return (Some(name.clone()), end.connector.clone(), Some(c));
    }
    if let (Element::System(inner), Some((first, rest))) = (element, end.connector.split_once('.'))
    {
        let inside = End {
            element: Some(first.to_string()),
            connector: rest.to_string(),
        };
        if let (Some(path), connector, Some(c)) = locate_end(inner, &inside) {
            return (Some(format!("{name}.{path}")), connector, Some(c));
        }
    }
    not_declared
}

/// A connector's role in a connection of `system`: whether data leaves it (`Some(true)`: an
/// element's output, the system's own input), enters it (`Some(false)`), or it is not declared
/// (or `inout`); and its unit.
pub(crate) fn role(system: &System, end: &End) -> (Option<bool>, Option<String>) {
    let (element, _, declared) = locate_end(system, end);
    let Some(c) = declared else {
        return (None, None);
    };
    let own = element.is_none();
    let leaves = match c.kind.as_str() {
        "output" | "calculatedParameter" => Some(!own),
        "input" | "parameter" => Some(own),
        _ => None,
    };
    (leaves, c.unit.clone())
}

fn describe_end(path: &str, end: &End) -> String {
    describe(&(qualify(path, end.element.as_deref()), end.connector.clone()))
}

/// A bound value in the unit the component's FMU declares for the variable (`declared`: the
/// FMU's units, or why they could not be read), and a line for the user when it was
/// converted. A value without a unit, or in the declared unit, goes in as written.
fn in_declared_unit(
    component: &str,
    variable: &str,
    p: &Parameter,
    declared: &std::result::Result<Structure, String>,
    units: &HashMap<String, Unit>,
) -> Result<(String, Option<String>)> {
    let Some(from) = &p.unit else {
        return Ok((p.value.clone(), None));
    };
    let who = format!("parameter {component}.{variable} = {} {from}", p.value);
    let fmu = declared
        .as_ref()
        .map_err(|e| format!("{who}: the unit its FMU declares cannot be read: {e}"))?;
    let to = fmu.units.get(variable);
    if to == Some(from) {
        return Ok((p.value.clone(), None));
    }
    let in_to = to.map_or("the unit of the variable".to_string(), |t| {
        format!("`{t}`, the FMU's unit")
    });
    let from_unit = p.unit_in_set.as_ref().or_else(|| units.get(from)).ok_or_else(|| {
        format!("{who}: the unit `{from}` is defined neither in the parameter set's <ssv:Units> nor in <ssd:Units>: define it there, or give the value in {in_to}")
    })?;
    let x = finite(&p.value)
        .ok_or_else(|| format!("{who}: a value with a unit must be a finite number"))?;
    let Some(to) = to else {
        // Without a declared unit the FMU takes the value as it comes: only a coherent SI unit
        // (factor 1, no offset) says the same number.
        if (from_unit.factor, from_unit.offset) == (1.0, 0.0) {
            return Ok((p.value.clone(), None));
        }
        let si = from_unit.factor * x + from_unit.offset;
        return Err(format!(
            "{who}: the FMU declares no unit for {variable}, so `{from}` cannot be converted to it: give the value in SI units ({si}) or declare the variable's unit in the FMU"
        )
        .into());
    };
    let to_unit = fmu.unit_definitions.get(to).or_else(|| units.get(to)).ok_or_else(|| {
        format!("{who}: the FMU's unit `{to}` of {variable} is defined neither in its UnitDefinitions nor in <ssd:Units>: define `{to}` in <ssd:Units>, or give the value in `{to}`")
    })?;
    let (factor, offset) = between(from_unit, to_unit).ok_or_else(|| {
        format!("{who}: `{from}` cannot be converted to `{to}` (the FMU's unit of {variable}): they measure different quantities; give the value in `{to}`")
    })?;
    if (factor, offset) == (1.0, 0.0) {
        return Ok((p.value.clone(), None));
    }
    let y = factor * x + offset;
    Ok((
        y.to_string(),
        Some(format!(
            "{who}: unit conversion {from} -> {to}, the FMU's unit ({to} = {factor} * {from} + {offset}): set to {y} {to}"
        )),
    ))
}

fn collect(
    system: &System,
    path: &str,
    depth: usize,
    units: &HashMap<String, Unit>,
    out: &mut Collected,
) -> Result {
    out.systems.push(path.to_string());
    for p in &system.parameters {
        let name = qualify(path, Some(&p.name));
        out.bindings.push((depth, Parameter { name, ..p.clone() }));
    }
    for c in &system.connections {
        let (start_role, start_unit) = role(system, &c.start);
        let (end_role, end_unit) = role(system, &c.end);
        let written = format!(
            "the connection {} -> {} in system {}",
            describe_end(path, &c.start),
            describe_end(path, &c.end),
            system.name
        );
        // The standard: start and end say nothing of the direction; the connectors' kinds do.
        let (from, to, from_unit, to_unit) = match (start_role, end_role) {
            (Some(false), Some(true)) => {
                out.notes.push(format!(
                    "{written} is written end to start: read as {} -> {} (the kinds of the connectors give the direction)",
                    describe_end(path, &c.end),
                    describe_end(path, &c.start)
                ));
                (&c.end, &c.start, end_unit, start_unit)
            }
            (Some(a), Some(b)) if a == b => {
                let what = if a { "two sources" } else { "two sinks" };
                return Err(format!(
                    "{written} joins {what} (see the connectors' kinds): it cannot carry a value"
                )
                .into());
            }
            _ => (&c.start, &c.end, start_unit, end_unit),
        };
        let mut transformation = (c.factor, c.offset);
        if let (false, Some(a), Some(b)) = (c.suppress_unit_conversion, &from_unit, &to_unit) {
            if a != b {
                let converted = conversion(units, a, b).map_err(|e| format!("{written}: {e}"))?;
                out.notes.push(format!(
                    "{written}: unit conversion {a} -> {b} ({b} = {} * {a} + {})",
                    converted.0, converted.1
                ));
                transformation = compose(converted, transformation);
            }
        }
        let at = |e: &End| {
            let (element, connector, _) = locate_end(system, e);
            let reaches = element != e.element;
            ((qualify(path, element.as_deref()), connector), reaches)
        };
        let (end, reaches_in) = at(to);
        let (start, _) = at(from);
        if reaches_in {
            out.reached.insert(end.clone(), written.clone());
        } else if let Some(outer) = out.reached.get(&end) {
            out.notes.push(format!(
                "{written} is replaced by {outer}, which reaches into it"
            ));
            continue;
        }
        if out
            .wiring
            .insert(
                end.clone(),
                (start.0, start.1, transformation.0, transformation.1),
            )
            .is_some()
        {
            return Err(format!(
                "{} is the end of two connections in system {}",
                describe(&end),
                system.name
            )
            .into());
        }
    }
    for element in &system.elements {
        match element {
            Element::Component(c) => {
                let p = qualify(path, Some(&c.name));
                for b in &c.parameters {
                    let name = format!("{p}.{}", b.name);
                    out.bindings
                        .push((depth + 1, Parameter { name, ..b.clone() }));
                }
                out.components.push(FlatComponent {
                    path: p,
                    source: c.source.clone(),
                    implementation: c.implementation.clone(),
                    parameters: Vec::new(),
                    inputs: Vec::new(),
                });
            }
            Element::System(s) => collect(s, &qualify(path, Some(&s.name)), depth + 1, units, out)?,
        }
    }
    Ok(())
}

/// A qualified connector for a message: `axis.valve.i`, or `command of the top system`.
fn describe(at: &(String, String)) -> String {
    if at.0.is_empty() {
        format!("{} of the top system", at.1)
    } else {
        format!("{}.{}", at.0, at.1)
    }
}

fn placeholder() -> Source {
    Source {
        component: None,
        connector: String::new(),
        factor: 1.0,
        offset: 0.0,
    }
}

/// valve's coils): each of its `outputs` (output, connector inside the system, factor,
/// offset) drives that connector, replacing what was connected to it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Inserted {
    pub name: String,
    pub source: PathBuf,
    pub outputs: Vec<(String, String, f64, f64)>,
}

/// The master's ports on a system: `drive` names connectors it sets (a top input, or any
/// component or system connector inside; a connection that ended there, a stimulus, is
/// removed and a note says so), `read` connectors it reads besides the top outputs (a
/// component's output, or a system connector inside), `insert` components it adds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ports {
    pub drive: Vec<String>,
    pub read: Vec<String>,
    pub insert: Vec<Inserted>,
}

impl Flat {
    /// The system as its connectors give it: the top inputs in, the top outputs out; the
    /// components' ModelStructure and units read from their FMUs.
    pub fn new(description: &SystemDescription) -> Result<Flat> {
        Flat::with_ports(description, &Ports::default(), &Structure::of_fmu)
    }

    /// The system with the master's [`Ports`]. `structure_of(source)` reads what a component's
    /// FMU declares: which inputs its outputs depend on directly (ModelStructure), which
    /// decides the stepping order, and the units its parameter values are converted to. For
    /// an FMU that cannot be read every input is taken as direct, and a value with a unit is
    /// refused.
    pub fn with_ports(
        description: &SystemDescription,
        ports: &Ports,
        structure_of: &dyn Fn(&Path) -> Result<Structure>,
    ) -> Result<Flat> {
        let (drive, read) = (&ports.drive, &ports.read);
        let top = &description.system;
        let mut collected = Collected::default();
        collect(top, "", 0, &description.units, &mut collected)?;
        let Collected {
            mut wiring,
            mut components,
            systems,
            mut bindings,
            notes: collected_notes,
            ..
        } = collected;
        let mut notes = description.notes.clone();
        notes.extend(collected_notes);
        for inserted in &ports.insert {
            let taken = components.iter().any(|c| c.path == inserted.name)
                || systems.contains(&inserted.name);
            if taken || inserted.name.is_empty() || inserted.name.contains('.') {
                return Err(format!(
                    "cannot add the component `{}`: the system has an element of that name (or it is not a plain name)",
                    inserted.name
                )
                .into());
            }
            components.push(FlatComponent {
                path: inserted.name.clone(),
                source: inserted.source.clone(),
                implementation: None,
                parameters: Vec::new(),
                inputs: Vec::new(),
            });
            for (output, target, factor, offset) in &inserted.outputs {
                let at = top.locate(target);
                let known = at.0.is_empty()
                    || components.iter().any(|c| c.path == at.0)
                    || systems.contains(&at.0);
                if !known {
                    return Err(format!(
                        "{}.{output} -> {target}: the system has no element {}",
                        inserted.name, at.0
                    )
                    .into());
                }
                if let Some((element, connector, _, _)) = wiring.remove(&at) {
                    notes.push(format!(
                        "{target}: the connection from {} into it is replaced by {}.{output}",
                        describe(&(element, connector)),
                        inserted.name
                    ));
                }
                wiring.insert(
                    at,
                    (inserted.name.clone(), output.clone(), *factor, *offset),
                );
            }
        }
        let index: HashMap<String, usize> = components
            .iter()
            .enumerate()
            .map(|(i, c)| (c.path.clone(), i))
            .collect();
        let mut driven: HashMap<(String, String), String> = HashMap::new();
        for name in drive {
            let at = top.locate(name);
            if !at.0.is_empty() && !index.contains_key(&at.0) && !systems.contains(&at.0) {
                return Err(format!(
                    "the master's input {name}: the system has no element {}",
                    at.0
                )
                .into());
            }
            if at.0.is_empty() && !top.connectors.iter().any(|c| c.name == at.1) {
                return Err(format!(
                    "the master's input {name}: the top system has no such connector"
                )
                .into());
            }
            if let Some((element, connector, _, _)) = wiring.remove(&at) {
                notes.push(format!(
                    "{name}: the connection from {} into it is replaced by the master's input",
                    describe(&(element, connector))
                ));
            }
            if let Some(&i) = index.get(&at.0) {
                components[i].inputs.push((at.1.clone(), placeholder()));
            }
            driven.insert(at, name.clone());
        }
        // Follows a value back through system connectors to a component output or a top input.
        let trace = |mut at: (String, String)| -> Result<Source> {
            let (mut factor, mut offset) = (1.0, 0.0);
            let asked = describe(&at);
            for _ in 0..=wiring.len() {
                if let Some(name) = driven.get(&at) {
                    return Ok(Source {
                        component: None,
                        connector: name.clone(),
                        factor,
                        offset,
                    });
                }
                let Some((element, connector, f, o)) = wiring.get(&at) else {
                    if let Some(&i) = index.get(&at.0) {
                        // A component's own output, read by the master.
                        return Ok(Source {
                            component: Some(i),
                            connector: at.1,
                            factor,
                            offset,
                        });
                    }
                    if at.0.is_empty() && top.connectors.iter().any(|c| c.name == at.1) {
                        return Ok(Source {
                            component: None,
                            connector: at.1,
                            factor,
                            offset,
                        });
                    }
                    if at.0.is_empty() {
                        // A name the top system does not have: a mistyped --position, or a
                        // connection from a connector nobody declared.
                        let names: Vec<&str> =
                            top.connectors.iter().map(|c| c.name.as_str()).collect();
                        let what = if describe(&at) == asked {
                            format!("the top system has no connector `{}`", at.1)
                        } else {
                            format!(
                                "{asked} is connected to {}, which is not a connector of the top system",
                                describe(&at)
                            )
                        };
                        return Err(format!(
                            "{what}; it has: {} (a connector inside is named by its path, e.g. axis.cylinder.x)",
                            names.join(", ")
                        )
                        .into());
                    }
                    return Err(format!(
                        "{asked} is connected to {}, which is connected to nothing",
                        describe(&at)
                    )
                    .into());
                };
                (factor, offset) = compose((*f, *o), (factor, offset));
                if let Some(&i) = index.get(element) {
                    return Ok(Source {
                        component: Some(i),
                        connector: connector.clone(),
                        factor,
                        offset,
                    });
                }
                if !systems.contains(element) {
                    return Err(format!(
                        "the connection to {} starts at {element}.{connector}: no such element",
                        describe(&at)
                    )
                    .into());
                }
                at = (element.clone(), connector.clone());
            }
            Err(format!("{asked}: the connections through system connectors form a cycle").into())
        };
        for (end, _) in wiring.iter() {
            if let Some(&i) = index.get(&end.0) {
                components[i].inputs.push((end.1.clone(), placeholder()));
            }
        }
        for c in &mut components {
            c.inputs.sort_by(|a, b| a.0.cmp(&b.0));
            for (name, source) in &mut c.inputs {
                *source = trace((c.path.clone(), name.clone()))?;
            }
        }
        let mut outputs = top
            .connectors
            .iter()
            .filter(|c| c.kind == "output")
            .map(|c| Ok((c.name.clone(), trace((String::new(), c.name.clone()))?)))
            .collect::<Result<Vec<_>>>()?;
        for name in read {
            if outputs.iter().any(|(n, _)| n == name) {
                continue;
            }
            let at = top.locate(name);
            if !at.0.is_empty() && !index.contains_key(&at.0) && !systems.contains(&at.0) {
                return Err(format!(
                    "the master's output {name}: the system has no element {}",
                    at.0
                )
                .into());
            }
            outputs.push((name.clone(), trace(at)?));
        }
        let mut inputs: Vec<String> = top
            .connectors
            .iter()
            .filter(|c| c.kind == "input")
            .map(|c| c.name.clone())
            .collect();
        for name in drive {
            if !inputs.contains(name) {
                inputs.push(name.clone());
            }
        }
        let structures: Vec<std::result::Result<Structure, String>> = components
            .iter()
            .map(|c| structure_of(&c.source).map_err(|e| e.to_string()))
            .collect();
        // Parameters: the innermost bindings first, so that an outer one overrides them.
        bindings.sort_by_key(|b| std::cmp::Reverse(b.0));
        for (_, p) in bindings {
            let (i, owner) = components
                .iter_mut()
                .enumerate()
                .filter(|(_, c)| p.name.starts_with(&format!("{}.", c.path)))
                .max_by_key(|(_, c)| c.path.len())
                .ok_or_else(|| format!("parameter {}: no component of that name", p.name))?;
            let variable = p.name[owner.path.len() + 1..].to_string();
            let (value, note) = in_declared_unit(
                &owner.path,
                &variable,
                &p,
                &structures[i],
                &description.units,
            )?;
            notes.extend(note);
            owner.parameters.push((variable, value));
        }
        let feedthrough = |c: &FlatComponent, input: &str| {
            structures[index[&c.path]]
                .as_ref()
                .map_or(true, |s| s.feedthrough.contains(input))
        };
        let (order, delayed, lagged) = gauss_seidel_order(&components, &feedthrough);
        for (i, inputs) in lagged {
            notes.push(format!(
                "{} steps before the component(s) its input(s) {} come from: it takes their values of the previous communication step, and none of its outputs depends on them directly (ModelStructure), so this is no algebraic loop",
                components[i].path,
                inputs.join(", ")
            ));
        }
        let renumber: HashMap<usize, usize> = order
            .iter()
            .enumerate()
            .map(|(new, &old)| (old, new))
            .collect();
        let fix = |s: &mut Source| s.component = s.component.map(|i| renumber[&i]);
        let mut ordered: Vec<FlatComponent> =
            order.iter().map(|&i| components[i].clone()).collect();
        for c in &mut ordered {
            for (_, s) in &mut c.inputs {
                fix(s);
            }
        }
        for (_, s) in &mut outputs {
            fix(s);
        }
        let delayed = delayed
            .into_iter()
            .map(|(i, input)| (components[i].path.clone(), input))
            .collect();
        Ok(Flat {
            components: ordered,
            outputs,
            delayed,
            inputs,
            notes,
        })
    }
}

/// The order to step the components in, and the inputs that take a value of the previous
/// step. An input is *direct* when an output of its component depends on it (ModelStructure):
/// its source must step first, or the input lags. The order is a topological order of the
/// direct connections (Kahn's, among the components ready the one with the fewest sources
/// still to step, then the first in the description), so a source whose outputs depend on no
/// input (a state) steps first. A cycle of direct connections is an algebraic loop: it is
/// broken at the first component of the description still waiting, whose waiting direct
/// inputs take the previous step's value (returned, to be named); the other lagging inputs,
/// which no output depends on, are returned per component.
#[allow(clippy::type_complexity)]
fn gauss_seidel_order(
    components: &[FlatComponent],
    feedthrough: &dyn Fn(&FlatComponent, &str) -> bool,
) -> (Vec<usize>, Vec<(usize, String)>, Vec<(usize, Vec<String>)>) {
    let n = components.len();
    // (input, source component, direct)
    let edges: Vec<Vec<(&str, usize, bool)>> = components
        .iter()
        .map(|c| {
            c.inputs
                .iter()
                .filter_map(|(input, s)| {
                    s.component
                        .map(|j| (input.as_str(), j, feedthrough(c, input)))
                })
                .collect()
        })
        .collect();
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut delayed = Vec::new();
    while order.len() < n {
        let waiting = |i: usize, direct: bool, done: &[bool]| {
            edges[i]
                .iter()
                .filter(|(_, j, d)| *d == direct && !done[*j])
                .count()
        };
        let next = (0..n)
            .filter(|&i| !done[i] && waiting(i, true, &done) == 0)
            .min_by_key(|&i| (waiting(i, false, &done), i));
        let i = match next {
            Some(i) => i,
            None => {
                let Some(i) = (0..n).find(|&i| !done[i]) else {
                    break;
                };
                for (input, j, direct) in &edges[i] {
                    if *direct && !done[*j] {
                        delayed.push((i, input.to_string()));
                    }
                }
                i
            }
        };
        done[i] = true;
        order.push(i);
    }
    let position: Vec<usize> = {
        let mut p = vec![0; n];
        for (k, &i) in order.iter().enumerate() {
            p[i] = k;
        }
        p
    };
    let lagged = (0..n)
        .filter_map(|i| {
            let late: Vec<String> = edges[i]
                .iter()
                .filter(|(_, j, direct)| !direct && position[*j] >= position[i])
                .map(|(input, _, _)| input.to_string())
                .collect();
            (!late.is_empty()).then_some((i, late))
        })
        .collect();
    (order, delayed, lagged)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::panic)]
    use super::*;
    use ssp_description::refusals::{SSD_TYPE, SSP_TYPE};

    /// A valve and a cylinder in a subsystem, the way a system tool writes them: the command
    /// enters the top system, passes the subsystem's connector and a LinearTransformation (V to
    /// mA), the position leaves through both, parameters bound at three levels.
    const NESTED: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="vendor">
  <ssd:System name="top">
    <ssd:Connectors>
      <ssd:Connector name="command" kind="input"><ssc:Real unit="V"/></ssd:Connector>
      <ssd:Connector name="position" kind="output"/>
    </ssd:Connectors>
    <ssd:ParameterBindings>
      <ssd:ParameterBinding prefix="axis.valve."><ssd:ParameterValues>
        <ssv:ParameterSet version="1.0" name="outer"><ssv:Parameters>
          <ssv:Parameter name="gain"><ssv:Real value="3"/></ssv:Parameter>
        </ssv:Parameters></ssv:ParameterSet>
      </ssd:ParameterValues></ssd:ParameterBinding>
    </ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:System name="axis">
        <ssd:Connectors>
          <ssd:Connector name="i_cmd" kind="input"/>
          <ssd:Connector name="x" kind="output"/>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding><ssd:ParameterValues>
            <ssv:ParameterSet version="1.0" name="mid"><ssv:Parameters>
              <ssv:Parameter name="valve.gain"><ssv:Real value="2"/></ssv:Parameter>
              <ssv:Parameter name="cylinder.mass"><ssv:Real value="20"/></ssv:Parameter>
            </ssv:Parameters></ssv:ParameterSet>
          </ssd:ParameterValues></ssd:ParameterBinding>
        </ssd:ParameterBindings>
        <ssd:Elements>
          <ssd:Component name="cylinder" source="resources/cylinder.fmu" implementation="CoSimulation">
            <ssd:Connectors>
              <ssd:Connector name="q" kind="input"/>
              <ssd:Connector name="x" kind="output"/>
              <ssd:Connector name="p" kind="output"/>
            </ssd:Connectors>
          </ssd:Component>
          <ssd:Component name="valve" source="resources/valve.fmu">
            <ssd:Connectors>
              <ssd:Connector name="i" kind="input"/>
              <ssd:Connector name="p" kind="input"/>
              <ssd:Connector name="q" kind="output"/>
            </ssd:Connectors>
            <ssd:ParameterBindings>
              <ssd:ParameterBinding><ssd:ParameterValues>
                <ssv:ParameterSet version="1.0" name="inner"><ssv:Parameters>
                  <ssv:Parameter name="gain"><ssv:Real value="1"/></ssv:Parameter>
                  <ssv:Parameter name="dead_band"><ssv:Real value="0.1"/></ssv:Parameter>
                </ssv:Parameters></ssv:ParameterSet>
              </ssd:ParameterValues></ssd:ParameterBinding>
            </ssd:ParameterBindings>
            <ssd:ElementGeometry x1="0" y1="0" x2="1" y2="1"/>
          </ssd:Component>
        </ssd:Elements>
        <ssd:Connections>
          <ssd:Connection startConnector="i_cmd" endElement="valve" endConnector="i">
            <ssc:LinearTransformation factor="80" offset="2"/>
          </ssd:Connection>
          <ssd:Connection startElement="valve" startConnector="q" endElement="cylinder" endConnector="q"/>
          <ssd:Connection startElement="cylinder" startConnector="p" endElement="valve" endConnector="p"/>
          <ssd:Connection startElement="cylinder" startConnector="x" endConnector="x"/>
        </ssd:Connections>
      </ssd:System>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startConnector="command" endElement="axis" endConnector="i_cmd">
        <ssc:LinearTransformation factor="0.5" offset="1"/>
      </ssd:Connection>
      <ssd:Connection startElement="axis" startConnector="x" endConnector="position">
        <ssc:LinearTransformation factor="1000"/>
      </ssd:Connection>
    </ssd:Connections>
    <ssd:Annotations/>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="4"/>
</ssd:SystemStructureDescription>"#;

    fn flat() -> Flat {
        Flat::new(&SystemDescription::parse(NESTED, Path::new("/d")).unwrap()).unwrap()
    }

    fn component<'a>(f: &'a Flat, path: &str) -> &'a FlatComponent {
        f.components.iter().find(|c| c.path == path).unwrap()
    }

    type Declared = &'static [(&'static str, &'static [&'static str])];

    /// What the components' FMUs declare, by the file name of their source: (FMU, the inputs
    /// its outputs depend on directly, its variables' units).
    fn declaring(direct: Declared, units: Declared) -> impl Fn(&Path) -> Result<Structure> {
        move |source| {
            let file = source.file_name().unwrap().to_str().unwrap();
            let of = |table: Declared| {
                table
                    .iter()
                    .find(|(n, _)| *n == file)
                    .map_or(&[][..], |(_, v)| *v)
            };
            Ok(Structure {
                feedthrough: of(direct).iter().map(|s| s.to_string()).collect(),
                units: of(units)
                    .iter()
                    .map(|s| {
                        let (variable, unit) = s.split_once(' ').unwrap();
                        (variable.to_string(), unit.to_string())
                    })
                    .collect(),
                ..Structure::default()
            })
        }
    }

    #[test]
    fn model_structure_orders_the_loop_and_only_a_direct_cycle_is_an_algebraic_loop() {
        let d = SystemDescription::parse(NESTED, Path::new("/d")).unwrap();
        // The valve's flow depends on the pressure at once; the cylinder's outputs are states.
        let valve_only = declaring(&[("valve.fmu", &["p"])], &[]);
        let f = Flat::with_ports(&d, &Ports::default(), &valve_only).unwrap();
        let paths: Vec<&str> = f.components.iter().map(|c| c.path.as_str()).collect();
        assert_eq!(paths, ["axis.cylinder", "axis.valve"]);
        assert!(f.delayed.is_empty(), "no algebraic loop: {:?}", f.delayed);
        assert!(
            f.notes.iter().any(|n| n.starts_with(
                "axis.cylinder steps before the component(s) its input(s) q come from"
            ) && n.contains("no algebraic loop")),
            "{:?}",
            f.notes
        );
        // The other way round the valve's pressure input lags instead, still no loop.
        let cylinder_only = declaring(&[("cylinder.fmu", &["q"])], &[]);
        let f = Flat::with_ports(&d, &Ports::default(), &cylinder_only).unwrap();
        assert_eq!(f.components[0].path, "axis.valve");
        assert!(f.delayed.is_empty());
        // Both direct: an algebraic loop, broken at a named input. So is every input of an FMU
        // that cannot be read.
        let both = declaring(&[("valve.fmu", &["p"]), ("cylinder.fmu", &["q"])], &[]);
        let f = Flat::with_ports(&d, &Ports::default(), &both).unwrap();
        assert_eq!(f.delayed, vec![("axis.cylinder".into(), "q".into())]);
        let f = Flat::with_ports(&d, &Ports::default(), &|_| Err("no FMU".into())).unwrap();
        assert_eq!(f.delayed, vec![("axis.cylinder".into(), "q".into())]);
    }

    #[test]
    fn reads_nested_systems_connectors_and_the_default_experiment() {
        let d = SystemDescription::parse(NESTED, Path::new("/d")).unwrap();
        assert_eq!(d.name, "vendor");
        assert_eq!(
            d.default_experiment,
            Some(DefaultExperiment {
                start: 0.0,
                stop: Some(4.0)
            })
        );
        let Element::System(axis) = &d.system.elements[0] else {
            panic!("axis is a system")
        };
        assert_eq!(axis.connectors.len(), 2);
        let Element::Component(valve) = &axis.elements[1] else {
            panic!("valve is a component")
        };
        assert_eq!(valve.source, PathBuf::from("/d/resources/valve.fmu"));
        assert_eq!(
            d.system.parameters,
            vec![Parameter {
                name: "axis.valve.gain".into(),
                value: "3".into(),
                unit: None,
                unit_in_set: None
            }]
        );
    }

    #[test]
    fn resolves_sources_through_system_connectors_composing_transformations() {
        let f = flat();
        let paths: Vec<&str> = f.components.iter().map(|c| c.path.as_str()).collect();
        // The valve's flow feeds the cylinder, whose pressure feeds the valve back: with every
        // input taken as direct (no ModelStructure), an algebraic loop, broken at the first
        // component of the description, the cylinder: it steps first on the flow of the
        // previous step, the valve then on the cylinder's new pressure.
        assert_eq!(paths, ["axis.cylinder", "axis.valve"]);
        assert_eq!(f.delayed, vec![("axis.cylinder".into(), "q".into())]);
        let valve = &f.components[1];
        // command → ×0.5 + 1 → axis.i_cmd → ×80 + 2 → valve.i: 40·command + 82.
        assert_eq!(
            valve.inputs[0],
            (
                "i".to_string(),
                Source {
                    component: None,
                    connector: "command".into(),
                    factor: 40.0,
                    offset: 82.0
                }
            )
        );
        assert_eq!(valve.inputs[1].1.component, Some(0));
        assert_eq!(f.components[0].inputs[0].1.component, Some(1));
        assert_eq!(
            f.outputs,
            vec![(
                "position".to_string(),
                Source {
                    component: Some(0),
                    connector: "x".into(),
                    factor: 1000.0,
                    offset: 0.0
                }
            )]
        );
    }

    #[test]
    fn an_outer_binding_overrides_an_inner_one() {
        let f = flat();
        let valve = component(&f, "axis.valve");
        let gain: Vec<&str> = valve
            .parameters
            .iter()
            .filter(|(n, _)| n == "gain")
            .map(|(_, v)| v.as_str())
            .collect();
        assert_eq!(
            gain,
            ["1", "2", "3"],
            "set in this order: the outermost wins"
        );
        assert!(
            valve
                .parameters
                .contains(&("dead_band".into(), "0.1".into()))
        );
        assert_eq!(
            component(&f, "axis.cylinder").parameters,
            vec![("mass".into(), "20".into())]
        );
    }

    #[test]
    fn what_is_not_supported_is_refused_naming_the_element() {
        // (what the description says, what it says instead, what the message says)
        #[rustfmt::skip]
        let cases = [
            (r#"<ssc:LinearTransformation factor="1000"/>"#, r#"<ssc:BooleanMappingTransformation/>"#,
             "<BooleanMappingTransformation> in system top: only LinearTransformation is supported on a connection; convert"),
            (r#"<ssd:Annotations/>"#, r#"<ssd:SignalDictionaries/>"#,
             "<SignalDictionaries> in system top: signal dictionaries are not supported; connect the signals directly"),
            (r#"startElement="cylinder" startConnector="x" endConnector="x""#, r#"startElement="pump" startConnector="x" endConnector="x""#,
             "axis.x starts at axis.pump.x: no such element"),
            (r#"<ssv:Parameter name="cylinder.mass">"#, r#"<ssv:Parameter name="piston.mass">"#,
             "parameter axis.piston.mass: no component of that name"),
            (r#"<ssd:Connection startConnector="command" endElement="axis" endConnector="i_cmd">"#,
             r#"<ssd:Connection startConnector="cmd" endElement="axis" endConnector="i_cmd">"#,
             "axis.valve.i is connected to cmd of the top system, which is not a connector of the top system; it has: command, position"),
            (r#"<ssd:Component name="valve" source="resources/valve.fmu">"#,
             r#"<ssd:Component name="valve" source="valve.mo" type="application/x-modelica">"#,
             "<Component name=\"valve\" type=\"application/x-modelica\"> in system axis: not a component type of SSP 1.0; a component is an FMU"),
            (r#"<ssd:ParameterBinding prefix="axis.valve.">"#, r#"<ssd:ParameterBinding prefix="axis.valve." sourceBase="component">"#,
             "<ParameterBinding sourceBase=\"component\"> in system top: a parameter source inside the component's FMU is not supported; extract the .ssv"),
            (r#"<ssd:ParameterBinding prefix="axis.valve.">"#, r##"<ssd:ParameterBinding prefix="axis.valve." source="#outer">"##,
             "<ParameterBinding source=\"#outer\"> in system top: a reference into the document is not supported; give the .ssv file"),
            (r#"<ssd:ParameterBinding prefix="axis.valve."><ssd:ParameterValues>"#,
             r#"<ssd:ParameterBinding prefix="axis.valve."><ssd:ParameterMapping/><ssd:ParameterValues>"#,
             "<ParameterMapping> in system top: parameter mappings are not supported; give the parameters"),
            (r#"<ssd:Annotations/>"#, r#"<ssd:Sketch/>"#,
             "<Sketch> in system top: not an element this reader knows"),
        ];
        for (from, to, message) in cases {
            assert!(NESTED.contains(from), "{from}");
            let text = NESTED.replacen(from, to, 1);
            let d = SystemDescription::parse(&text, Path::new("/d"));
            let e = d.and_then(|d| Flat::new(&d)).unwrap_err().to_string();
            assert!(e.contains(message), "{to}: {e}");
        }
    }

    #[test]
    fn parameter_sets_in_ssv_files_take_the_bindings_prefix() {
        let dir = std::env::temp_dir().join(format!("system_test_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("valve.ssv"),
            r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="v"><ssv:Parameters>
            <ssv:Parameter name="dead_band"><ssv:Real value="0.25"/></ssv:Parameter>
            </ssv:Parameters></ssv:ParameterSet>"#,
        )
        .unwrap();
        let text = NESTED.replacen(
            r#"<ssd:ParameterBinding prefix="axis.valve.">"#,
            r#"<ssd:ParameterBinding source="valve.ssv" prefix="axis.valve."/><ssd:ParameterBinding prefix="axis.valve.">"#,
            1,
        );
        std::fs::write(dir.join("SystemStructure.ssd"), text).unwrap();
        let f = Flat::new(&SystemDescription::read(&dir).unwrap()).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let valve = component(&f, "axis.valve");
        assert_eq!(valve.source, dir.join("resources/valve.fmu"));
        let dead_band: Vec<&str> = valve
            .parameters
            .iter()
            .filter(|(n, _)| n == "dead_band")
            .map(|(_, v)| v.as_str())
            .collect();
        assert_eq!(dead_band, ["0.1", "0.25"]);
    }

    /// A cylinder's position in m to a system output in mm (a unit conversion), its velocity
    /// through a connection written end to start, its pressure with the conversion suppressed.
    const UNITS: &str = r#"<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="u">
  <ssd:System name="bench">
    <ssd:Connectors>
      <ssd:Connector name="position" kind="output"><ssc:Real unit="mm"/></ssd:Connector>
      <ssd:Connector name="velocity" kind="output"><ssc:Real unit="m/s"/></ssd:Connector>
      <ssd:Connector name="pressure" kind="output"><ssc:Real unit="bar"/></ssd:Connector>
      <ssd:Connector name="temperature" kind="output"><ssc:Real unit="degC"/></ssd:Connector>
    </ssd:Connectors>
    <ssd:Elements>
      <ssd:Component name="cylinder" source="c.fmu">
        <ssd:Connectors>
          <ssd:Connector name="x" kind="output"><ssc:Real unit="m"/></ssd:Connector>
          <ssd:Connector name="v" kind="output"><ssc:Real unit="m/s"/></ssd:Connector>
          <ssd:Connector name="p" kind="output"><ssc:Real unit="Pa"/></ssd:Connector>
          <ssd:Connector name="T" kind="output"><ssc:Real unit="K"/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="cylinder" startConnector="x" endConnector="position"/>
      <ssd:Connection startConnector="velocity" endElement="cylinder" endConnector="v"/>
      <ssd:Connection startElement="cylinder" startConnector="p" endConnector="pressure" suppressUnitConversion="true">
        <ssc:LinearTransformation factor="1e-5"/>
      </ssd:Connection>
      <ssd:Connection startElement="cylinder" startConnector="T" endConnector="temperature"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:Units>
    <ssc:Unit name="m"><ssc:BaseUnit m="1"/></ssc:Unit>
    <ssc:Unit name="mm"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit>
    <ssc:Unit name="m/s"><ssc:BaseUnit m="1" s="-1"/></ssc:Unit>
    <ssc:Unit name="Pa"><ssc:BaseUnit kg="1" m="-1" s="-2"/></ssc:Unit>
    <ssc:Unit name="bar"><ssc:BaseUnit kg="1" m="-1" s="-2" factor="1e5"/></ssc:Unit>
    <ssc:Unit name="K"><ssc:BaseUnit K="1"/></ssc:Unit>
    <ssc:Unit name="degC"><ssc:BaseUnit K="1" offset="273.15"/></ssc:Unit>
  </ssd:Units>
</ssd:SystemStructureDescription>"#;

    #[test]
    fn connector_units_convert_and_the_kinds_give_the_direction() {
        let f = Flat::new(&SystemDescription::parse(UNITS, Path::new("/d")).unwrap()).unwrap();
        let out = |name: &str| {
            let (_, s) = f.outputs.iter().find(|(n, _)| n == name).unwrap();
            (s.connector.as_str(), s.factor, s.offset)
        };
        assert_eq!(out("position"), ("x", 1000.0, 0.0));
        assert_eq!(out("velocity"), ("v", 1.0, 0.0));
        assert_eq!(
            out("pressure"),
            ("p", 1e-5, 0.0),
            "the conversion suppressed"
        );
        assert_eq!(out("temperature"), ("T", 1.0, -273.15));
        assert!(
            f.notes.iter().any(|n| n.contains(
                "the connection velocity of the top system -> cylinder.v in system bench is written end to start: read as cylinder.v -> velocity of the top system"
            )),
            "{:?}",
            f.notes
        );
        assert!(
            f.notes
                .iter()
                .any(|n| n.contains("unit conversion m -> mm")),
            "{:?}",
            f.notes
        );
        let refused = |from: &str, to: &str| {
            assert!(UNITS.contains(from), "{from}");
            let text = UNITS.replacen(from, to, 1);
            let d = SystemDescription::parse(&text, Path::new("/d"));
            d.and_then(|d| Flat::new(&d)).unwrap_err().to_string()
        };
        let e = refused(r#"<ssc:Real unit="mm"/>"#, r#"<ssc:Real unit="inch"/>"#);
        assert!(
            e.contains("the unit `inch` is not defined in <ssd:Units>"),
            "{e}"
        );
        let e = refused(r#"<ssc:Real unit="mm"/>"#, r#"<ssc:Real unit="K"/>"#);
        assert!(
            e.contains("`m` cannot be converted to `K`: they measure different quantities"),
            "{e}"
        );
        let e = refused(
            r#"<ssd:Connector name="velocity" kind="output">"#,
            r#"<ssd:Connector name="velocity" kind="input">"#,
        );
        assert!(e.contains("joins two sources"), "{e}");
    }

    /// A cylinder whose parameters come in other units than its FMU declares: units from the
    /// set's own `ssv:Units` (g) and from `ssd:Units` (bar, degC, Pa, kg).
    const PARAMETER_UNITS: &str = r#"<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p">
  <ssd:System name="bench">
    <ssd:Elements>
      <ssd:Component name="cylinder" source="c.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding><ssd:ParameterValues>
            <ssv:ParameterSet version="1.0" name="load"><ssv:Parameters>
              <ssv:Parameter name="mass"><ssv:Real value="100000" unit="g"/></ssv:Parameter>
              <ssv:Parameter name="p_supply"><ssv:Real value="200" unit="bar"/></ssv:Parameter>
              <ssv:Parameter name="oil_temperature"><ssv:Real value="40" unit="degC"/></ssv:Parameter>
              <ssv:Parameter name="x_start"><ssv:Real value="0.05" unit="m"/></ssv:Parameter>
              <ssv:Parameter name="damping"><ssv:Real value="400" unit="N.s/m"/></ssv:Parameter>
              <ssv:Parameter name="stops"><ssv:Integer value="2"/></ssv:Parameter>
            </ssv:Parameters>
            <ssv:Units><ssc:Unit name="g"><ssc:BaseUnit kg="1" factor="0.001"/></ssc:Unit></ssv:Units>
            </ssv:ParameterSet>
          </ssd:ParameterValues></ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
  </ssd:System>
  <ssd:Units>
    <ssc:Unit name="kg"><ssc:BaseUnit kg="1"/></ssc:Unit>
    <ssc:Unit name="bar"><ssc:BaseUnit kg="1" m="-1" s="-2" factor="1e5"/></ssc:Unit>
    <ssc:Unit name="Pa"><ssc:BaseUnit kg="1" m="-1" s="-2"/></ssc:Unit>
    <ssc:Unit name="K"><ssc:BaseUnit K="1"/></ssc:Unit>
    <ssc:Unit name="degC"><ssc:BaseUnit K="1" offset="273.15"/></ssc:Unit>
    <ssc:Unit name="m"><ssc:BaseUnit m="1"/></ssc:Unit>
    <ssc:Unit name="N.s/m"><ssc:BaseUnit kg="1" s="-1"/></ssc:Unit>
    <ssc:Unit name="kN.s/m"><ssc:BaseUnit kg="1" s="-1" factor="1000"/></ssc:Unit>
  </ssd:Units>
</ssd:SystemStructureDescription>"#;

    /// The cylinder's FMU: its variables' units (damping and stops declare none).
    const CYLINDER_UNITS: Declared = &[(
        "c.fmu",
        &["mass kg", "p_supply Pa", "oil_temperature K", "x_start m"],
    )];

    fn flat_with_units(text: &str, units: Declared) -> Result<Flat> {
        let d = SystemDescription::parse(text, Path::new("/d"))?;
        Flat::with_ports(&d, &Ports::default(), &declaring(&[], units))
    }

    #[test]
    fn parameter_values_with_units_are_converted_to_the_units_the_fmu_declares() {
        let f = flat_with_units(PARAMETER_UNITS, CYLINDER_UNITS).unwrap();
        let value = |name: &str| -> f64 {
            let c = component(&f, "cylinder");
            let (_, v) = c.parameters.iter().find(|(n, _)| n == name).unwrap();
            v.parse().unwrap()
        };
        assert!((value("mass") - 100.0).abs() < 1e-12, "{}", value("mass"));
        assert_eq!(value("p_supply"), 2e7);
        assert!((value("oil_temperature") - 313.15).abs() < 1e-12);
        // In the declared unit, in a coherent SI unit on a variable without one, or without a
        // unit: the value as written.
        let written = |name: &str| {
            let c = component(&f, "cylinder");
            c.parameters
                .iter()
                .find(|(n, _)| n == name)
                .unwrap()
                .1
                .clone()
        };
        assert_eq!(
            [written("x_start"), written("damping"), written("stops")],
            ["0.05", "400", "2"]
        );
        let said = |what: &str| f.notes.iter().any(|n| n.contains(what));
        assert!(
            said(
                "parameter cylinder.p_supply = 200 bar: unit conversion bar -> Pa, the FMU's unit (Pa = 100000 * bar + 0): set to 20000000 Pa"
            ),
            "{:?}",
            f.notes
        );
        assert!(said(
            "parameter cylinder.mass = 100000 g: unit conversion g -> kg"
        ));
        assert!(said(
            "parameter cylinder.oil_temperature = 40 degC: unit conversion degC -> K"
        ));
        assert_eq!(
            f.notes.len(),
            3,
            "only the conversions are said: {:?}",
            f.notes
        );

        // (what the set says, what it says instead, the refusal)
        #[rustfmt::skip]
        let cases = [
            (r#"value="100000" unit="g""#, r#"value="100000" unit="oz""#,
             "parameter cylinder.mass = 100000 oz: the unit `oz` is defined neither in the parameter set's <ssv:Units> nor in <ssd:Units>: define it there, or give the value in `kg`, the FMU's unit"),
            (r#"value="100000" unit="g""#, r#"value="100000" unit="bar""#,
             "parameter cylinder.mass = 100000 bar: `bar` cannot be converted to `kg` (the FMU's unit of mass): they measure different quantities; give the value in `kg`"),
            (r#"value="400" unit="N.s/m""#, r#"value="0.4" unit="kN.s/m""#,
             "parameter cylinder.damping = 0.4 kN.s/m: the FMU declares no unit for damping, so `kN.s/m` cannot be converted to it: give the value in SI units (400) or declare"),
        ];
        for (from, to, refusal) in cases {
            assert!(PARAMETER_UNITS.contains(from), "{from}");
            let text = PARAMETER_UNITS.replacen(from, to, 1);
            let e = flat_with_units(&text, CYLINDER_UNITS)
                .unwrap_err()
                .to_string();
            assert!(e.contains(refusal), "{to}: {e}");
        }
        // A unit the FMU declares but nothing defines; an FMU whose units cannot be read.
        let e = flat_with_units(PARAMETER_UNITS, &[("c.fmu", &["mass lb"])]).unwrap_err();
        assert!(
            e.to_string().contains("the FMU's unit `lb` of mass is defined neither in its UnitDefinitions nor in <ssd:Units>"),
            "{e}"
        );
        let d = SystemDescription::parse(PARAMETER_UNITS, Path::new("/d")).unwrap();
        let e = Flat::with_ports(
            &d,
            &Ports::default(),
            &|_| Err("c.fmu: no such file".into()),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("parameter cylinder.mass = 100000 g: the unit its FMU declares cannot be read: c.fmu: no such file"),
            "{e}"
        );
    }

    #[test]
    fn a_ssv_file_brings_its_own_units() {
        let dir = std::env::temp_dir().join(format!("system_units_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("load.ssv"),
            r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
              xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0" name="load">
            <ssv:Parameters><ssv:Parameter name="mass"><ssv:Real value="2500" unit="g"/></ssv:Parameter></ssv:Parameters>
            <ssv:Units><ssc:Unit name="g"><ssc:BaseUnit kg="1" factor="0.001"/></ssc:Unit></ssv:Units>
            </ssv:ParameterSet>"#,
        )
        .unwrap();
        let text = PARAMETER_UNITS.replacen(
            "<ssd:ParameterBindings>",
            r#"<ssd:ParameterBindings><ssd:ParameterBinding source="load.ssv"/>"#,
            1,
        );
        // The inline set binds after the file: drop its mass so that the file's is the one.
        let text = text.replacen(
            r#"<ssv:Parameter name="mass"><ssv:Real value="100000" unit="g"/></ssv:Parameter>"#,
            "",
            1,
        );
        std::fs::write(dir.join("SystemStructure.ssd"), text).unwrap();
        let d = SystemDescription::read(&dir);
        std::fs::remove_dir_all(&dir).unwrap();
        let f = Flat::with_ports(
            &d.unwrap(),
            &Ports::default(),
            &declaring(&[], CYLINDER_UNITS),
        )
        .unwrap();
        let c = component(&f, "cylinder");
        let mass: f64 = c
            .parameters
            .iter()
            .find(|(n, _)| n == "mass")
            .unwrap()
            .1
            .parse()
            .unwrap();
        assert!((mass - 2.5).abs() < 1e-12, "{mass}");
    }

    #[test]
    fn a_chain_of_plain_connections_passes_values_bit_for_bit() {
        assert_eq!(compose((1.0, 0.0), (1.0, 0.0)), (1.0, 0.0));
        assert_eq!(compose((2.0, 0.5), (1.0, 0.0)), (2.0, 0.5));
        assert_eq!(compose((1.0, 0.0), (3.0, -1.0)), (3.0, -1.0));
        assert_eq!(compose((2.0, 1.0), (3.0, -1.0)), (6.0, 2.0));
    }

    /// A system as a tool exports it on its own: a stimulus into the cylinder's flow, the
    /// position out in mm (the description's own units), parameters bound in it.
    const INNER: &str = r#"<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="inner">
  <ssd:System name="axis">
    <ssd:Connectors><ssd:Connector name="x" kind="output"><ssc:Real unit="mm"/></ssd:Connector></ssd:Connectors>
    <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
      <ssv:ParameterSet version="1.0" name="own"><ssv:Parameters>
        <ssv:Parameter name="cyl.mass"><ssv:Real value="MASS"/></ssv:Parameter>
        <ssv:Parameter name="cyl.damping"><ssv:Real value="1"/></ssv:Parameter>
        <ssv:Parameter name="cyl.area"><ssv:Real value="1"/></ssv:Parameter>
      </ssv:Parameters></ssv:ParameterSet>
    </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:Component name="stim" source="resources/stim.fmu">
        <ssd:Connectors><ssd:Connector name="y" kind="output"/></ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="cyl" source="resources/cyl.fmu">
        <ssd:Connectors>
          <ssd:Connector name="q" kind="input"/>
          <ssd:Connector name="x" kind="output"><ssc:Real unit="m"/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="stim" startConnector="y" endElement="cyl" endConnector="q"/>
      <ssd:Connection startElement="cyl" startConnector="x" endConnector="x"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:Units>
    <ssc:Unit name="m"><ssc:BaseUnit m="1"/></ssc:Unit>
    <ssc:Unit name="mm"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit>
  </ssd:Units>
</ssd:SystemStructureDescription>"#;

    /// A system that holds INNER as the component `plant` (TYPE, SOURCE filled in), drives
    /// the cylinder's flow from its own input through a dotted connector and binds parameters
    /// on the component and above it.
    const OUTER: &str = r#"<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="outer">
  <ssd:System name="top">
    <ssd:Connectors>
      <ssd:Connector name="cmd" kind="input"/>
      <ssd:Connector name="pos" kind="output"/>
    </ssd:Connectors>
    <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
      <ssv:ParameterSet version="1.0" name="top"><ssv:Parameters>
        <ssv:Parameter name="plant.cyl.area"><ssv:Real value="3"/></ssv:Parameter>
      </ssv:Parameters></ssv:ParameterSet>
    </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:Component name="plant" type="TYPE" source="SOURCE">
        <ssd:Connectors><ssd:Connector name="x" kind="output"/></ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="component"><ssv:Parameters>
            <ssv:Parameter name="cyl.damping"><ssv:Real value="2"/></ssv:Parameter>
            <ssv:Parameter name="cyl.area"><ssv:Real value="2"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startConnector="cmd" endElement="plant" endConnector="cyl.q"/>
      <ssd:Connection startElement="plant" startConnector="x" endConnector="pos"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>"#;

    fn scratch_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("system_test_{}_{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn outer(kind: &str, source: &str) -> String {
        OUTER.replace("TYPE", kind).replace("SOURCE", source)
    }

    /// The value a flat component gets for `name`: the last binding wins.
    fn bound<'a>(c: &'a FlatComponent, name: &str) -> &'a str {
        c.parameters
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
            .unwrap()
    }

    #[test]
    fn a_referenced_ssd_is_a_nested_system_and_the_components_bindings_follow_its_own() {
        let dir = scratch_dir("ssd");
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/inner.ssd"), INNER.replace("MASS", "1")).unwrap();
        std::fs::write(dir.join("outer.ssd"), outer(SSD_TYPE, "sub/inner.ssd")).unwrap();
        let d = SystemDescription::read(&dir.join("outer.ssd")).unwrap();
        let f = Flat::new(&d).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let cyl = component(&f, "plant.cyl");
        // Relative to the referenced SSD, not to the one that references it.
        assert_eq!(cyl.source, dir.join("sub/resources/cyl.fmu"));
        // Its own binding, the component's after it (wins), the enclosing system's above both.
        assert_eq!(
            (
                bound(cyl, "mass"),
                bound(cyl, "damping"),
                bound(cyl, "area")
            ),
            ("1", "2", "3")
        );
        // The dotted connector reaches in and replaces the stimulus' connection.
        let (_, q) = cyl.inputs.iter().find(|(n, _)| n == "q").unwrap();
        assert_eq!((q.component, q.connector.as_str()), (None, "cmd"));
        assert!(
            f.notes.iter().any(|n| n.contains(
                "plant.stim.y -> plant.cyl.q in system plant is replaced by the connection cmd of the top system -> plant.cyl.q"
            )),
            "{:?}",
            f.notes
        );
        // The referenced description's units apply inside it: m -> mm.
        let (_, pos) = &f.outputs[0];
        assert_eq!((pos.factor, pos.connector.as_str()), (1000.0, "x"));
        assert!(
            d.notes
                .iter()
                .any(|n| n.contains("component plant is the system axis of sub/inner.ssd")),
            "{:?}",
            d.notes
        );
    }

    #[test]
    fn a_referenced_package_resolves_inside_its_own_root_and_a_fragment_picks_its_ssd() {
        use std::io::Write;
        let dir = scratch_dir("ssp");
        let mut zip = zip::ZipWriter::new(std::fs::File::create(dir.join("sub.ssp")).unwrap());
        let options = zip::write::SimpleFileOptions::default();
        for (name, mass) in [("SystemStructure.ssd", "1"), ("Variant.ssd", "5")] {
            zip.start_file(name, options).unwrap();
            zip.write_all(INNER.replace("MASS", mass).as_bytes())
                .unwrap();
        }
        zip.finish().unwrap();
        for (source, mass) in [("sub.ssp", "1"), ("sub.ssp#Variant.ssd", "5")] {
            let text = outer(SSP_TYPE, source);
            let d = SystemDescription::parse(&text, &dir).unwrap();
            let f = Flat::new(&d).unwrap();
            let cyl = component(&f, "plant.cyl");
            let unpacked = d.unpacked.0[0].clone();
            assert_eq!(cyl.source, unpacked.join("resources/cyl.fmu"));
            assert_eq!(bound(cyl, "mass"), mass);
            drop((d, f));
            assert!(!unpacked.exists(), "{} is left behind", unpacked.display());
        }
        let e = SystemDescription::parse(&outer(SSP_TYPE, "sub.ssp#sub/Variant.ssd"), &dir)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("the fragment names an SSD at the package's root"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn cycles_escaping_sources_and_foreign_connectors_are_refused_by_name() {
        let dir = scratch_dir("refused");
        std::fs::write(dir.join("inner.ssd"), INNER.replace("MASS", "1")).unwrap();
        // a.ssd holds b.ssd, which holds a.ssd again.
        std::fs::write(dir.join("a.ssd"), outer(SSD_TYPE, "b.ssd")).unwrap();
        std::fs::write(dir.join("b.ssd"), outer(SSD_TYPE, "a.ssd")).unwrap();
        let e = SystemDescription::read(&dir.join("a.ssd"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("a reference cycle: "), "{e}");
        assert!(e.contains("a.ssd -> ") && e.ends_with("a.ssd"), "{e}");
        let refused = |kind: &str, source: &str| {
            SystemDescription::parse(&outer(kind, source), &dir)
                .unwrap_err()
                .to_string()
        };
        for escaping in [
            "../inner.ssd",
            "/etc/inner.ssd",
            "file:inner.ssd",
            "sub/../../x.ssd",
        ] {
            let e = refused(SSD_TYPE, escaping);
            assert!(
                e.contains(&format!(
                    "source=\"{escaping}\">: the source must be a relative path inside the folder"
                )),
                "{e}"
            );
        }
        let e = refused(SSD_TYPE, "#axis");
        assert!(
            e.contains("a reference to a system of this document is not supported"),
            "{e}"
        );
        let e = refused(SSD_TYPE, "inner.ssd#axis");
        assert!(e.contains("an .ssd is referenced whole"), "{e}");
        let text = outer(SSD_TYPE, "inner.ssd").replace(
            r#"<ssd:Connector name="x" kind="output"/></ssd:Connectors>"#,
            r#"<ssd:Connector name="v" kind="output"/></ssd:Connectors>"#,
        );
        let e = SystemDescription::parse(&text, &dir)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("component plant declares the connector v, which the system it references (inner.ssd) does not have; its connectors: x"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! The SSD reader: a `SystemStructure.ssd` (a file, a folder, or an `.ssp` archive) to a
//! [`SystemDescription`], its referenced systems read in their components' places.

use crate::Result;
use crate::archive::{stays_inside, unpack_ssp};
use crate::model::{
    Annotation, Component, Connection, Connector, DefaultExperiment, Element, End, Parameter,
    Scratch, System, SystemDescription,
};
use crate::refusals::{FMU_TYPE, SSP_TYPE, check, skip_or_refuse};
use crate::ssv::{parameter_set, read_ssv};
use crate::units::{Unit, read_units};
use crate::xml::{Node, parse_tree};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// How deep referenced systems may nest (a package that holds a copy of itself would
/// otherwise unpack without end).
const MAX_REFERENCE_DEPTH: usize = 16;

/// What reading a description and the descriptions it references shares.
#[derive(Default)]
struct Context {
    /// The descriptions being read, outermost first (canonical paths, a package's with its
    /// SSD's name): a reference to one of them is a cycle.
    open: Vec<PathBuf>,
    /// How many references deep the reader is (0: the description itself).
    depth: usize,
    units: HashMap<String, Unit>,
    notes: Vec<String>,
    unpacked: Scratch,
    /// The annotations of the description itself and of its top system.
    annotations: Vec<Annotation>,
}

impl Context {
    /// Adds a description's units; a name already defined otherwise is refused.
    fn add_units(&mut self, units: HashMap<String, Unit>, from: &str) -> Result {
        for (name, unit) in units {
            match self.units.get(&name) {
                Some(known) if *known != unit => {
                    return Err(format!(
                        "the unit `{name}` of {from} is defined otherwise than in the referencing description: give it another name in one of them"
                    )
                    .into());
                }
                Some(_) => {}
                None => {
                    self.units.insert(name, unit);
                }
            }
        }
        Ok(())
    }
}

impl SystemDescription {
    /// Reads a `.ssd` file, or a folder's `SystemStructure.ssd`.
    pub fn read(path: &Path) -> Result<SystemDescription> {
        let ssd = if path.is_dir() {
            path.join("SystemStructure.ssd")
        } else {
            path.to_path_buf()
        };
        let text = std::fs::read_to_string(&ssd)
            .map_err(|e| format!("cannot read {}: {e}", ssd.display()))?;
        let dir = ssd.parent().unwrap_or(Path::new("."));
        let mut context = Context::default();
        context
            .open
            .push(std::fs::canonicalize(&ssd).unwrap_or(ssd.clone()));
        SystemDescription::parse_in(&text, dir, context)
            .map_err(|e| format!("{}: {e}", ssd.display()).into())
    }

    /// Reads a system: an `.ssp` archive (unpacked into a temporary folder that the
    /// description owns), a folder with `SystemStructure.ssd`, or an `.ssd` file.
    pub fn open(path: &Path) -> Result<SystemDescription> {
        let archive = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
        if !archive {
            return SystemDescription::read(path);
        }
        let mut dirs = Scratch(vec![unpack_ssp(path)?]);
        let mut description = SystemDescription::read(&dirs.0[0])?;
        if let Some(referenced) = Arc::get_mut(&mut description.unpacked) {
            dirs.0.append(&mut referenced.0);
        }
        description.unpacked = Arc::new(dirs);
        Ok(description)
    }

    /// Parses SSD text; `dir` is where its `source`s are relative to.
    pub fn parse(text: &str, dir: &Path) -> Result<SystemDescription> {
        SystemDescription::parse_in(text, dir, Context::default())
    }

    fn parse_in(text: &str, dir: &Path, mut context: Context) -> Result<SystemDescription> {
        let (name, system, default_experiment, units) = read_description(text, dir, &mut context)?;
        context.add_units(units, "the description")?;
        let Context {
            units,
            notes,
            unpacked,
            annotations,
            ..
        } = context;
        Ok(SystemDescription {
            name,
            system,
            default_experiment,
            units,
            notes,
            unpacked: Arc::new(unpacked),
            annotations,
        })
    }
}

/// The parts of an SSD: its name, top system, default experiment and own units.
type Parts = (
    String,
    System,
    Option<DefaultExperiment>,
    HashMap<String, Unit>,
);

fn read_description(text: &str, dir: &Path, context: &mut Context) -> Result<Parts> {
    let root = parse_tree(text)?;
    if root.name != "SystemStructureDescription" {
        return Err(format!("<{}> is not an ssd:SystemStructureDescription", root.name).into());
    }
    let mut system = None;
    let mut default_experiment = None;
    let mut units = HashMap::new();
    for child in &root.children {
        match child.name.as_str() {
            "System" => {
                if context.depth == 0 {
                    for list in child.children_named("Annotations") {
                        context.annotations.extend(annotations(list)?);
                    }
                }
                system = Some(read_system(child, dir, context)?);
            }
            "Annotations" if context.depth == 0 => {
                context.annotations.extend(annotations(child)?);
            }
            "DefaultExperiment" => {
                let start = child.number("startTime", 0.0)?;
                let stop = child
                    .attr("stopTime")
                    .map(|_| child.number("stopTime", 0.0))
                    .transpose()?;
                if stop.is_some_and(|s| s <= start) {
                    return Err(format!(
                        "<DefaultExperiment>: stopTime {stop:?} must follow startTime {start}"
                    )
                    .into());
                }
                default_experiment = Some(DefaultExperiment { start, stop });
            }
            "Units" => units = read_units(child)?,
            "Enumerations" => {}
            _ => skip_or_refuse(child, "the system structure description")?,
        }
    }
    Ok((
        root.attr("name").unwrap_or_default().to_string(),
        system.ok_or("the description has no <ssd:System>")?,
        default_experiment,
        units,
    ))
}

/// The `ssc:Annotation`s of an `Annotations` element, as written.
fn annotations(list: &Node) -> Result<Vec<Annotation>> {
    list.children_named("Annotation")
        .map(|a| {
            Ok(Annotation {
                kind: a.need("type")?.to_string(),
                content: a.children.clone(),
            })
        })
        .collect()
}

fn read_connectors(node: &Node, inside: &str) -> Result<Vec<Connector>> {
    let mut out = Vec::new();
    for c in &node.children {
        if c.name != "Connector" {
            skip_or_refuse(c, inside)?;
            continue;
        }
        let mut unit = None;
        for t in &c.children {
            if t.name == "Real" {
                unit = t.attr("unit").map(str::to_string);
            } else if !matches!(
                t.name.as_str(),
                "Integer" | "Boolean" | "String" | "Enumeration" | "Binary"
            ) {
                skip_or_refuse(t, &format!("connector {}", c.need("name")?))?;
            }
        }
        out.push(Connector {
            name: c.need("name")?.to_string(),
            kind: c.need("kind")?.to_string(),
            unit,
        });
    }
    Ok(out)
}

/// The parameters of ParameterBindings, inline or in `.ssv` files.
fn read_bindings(node: &Node, dir: &Path, inside: &str) -> Result<Vec<Parameter>> {
    let mut out = Vec::new();
    for b in &node.children {
        if b.name != "ParameterBinding" {
            skip_or_refuse(b, inside)?;
            continue;
        }
        check(b, inside)?;
        // SSP 1.0: the prefix is prepended to every name of the source as it stands ("valve."
        // carries its own dot).
        let prefix = b.attr("prefix").unwrap_or_default();
        let mut set = Vec::new();
        if let Some(source) = b.attr("source") {
            set.extend(read_ssv(&dir.join(source))?);
        }
        for c in &b.children {
            match c.name.as_str() {
                "ParameterValues" => {
                    for p in c.children_named("ParameterSet") {
                        set.extend(parameter_set(p, inside)?);
                    }
                }
                _ => skip_or_refuse(c, inside)?,
            }
        }
        out.extend(set.into_iter().map(|p| Parameter {
            name: format!("{prefix}{}", p.name),
            ..p
        }));
    }
    Ok(out)
}

fn read_end(node: &Node, side: &str) -> Result<End> {
    Ok(End {
        element: node.attr(&format!("{side}Element")).map(str::to_string),
        connector: node.need(&format!("{side}Connector"))?.to_string(),
    })
}

fn read_system(node: &Node, dir: &Path, context: &mut Context) -> Result<System> {
    let name = node.need("name")?.to_string();
    let inside = format!("system {name}");
    let mut system = System {
        name,
        connectors: Vec::new(),
        elements: Vec::new(),
        connections: Vec::new(),
        parameters: Vec::new(),
    };
    for child in &node.children {
        match child.name.as_str() {
            "Connectors" => system.connectors = read_connectors(child, &inside)?,
            "ParameterBindings" => system.parameters = read_bindings(child, dir, &inside)?,
            "Elements" => {
                for e in &child.children {
                    system.elements.push(match e.name.as_str() {
                        "Component" => read_component(e, dir, &inside, context)?,
                        "System" => Element::System(read_system(e, dir, context)?),
                        _ => {
                            skip_or_refuse(e, &inside)?;
                            continue;
                        }
                    });
                }
            }
            "Connections" => {
                for c in &child.children {
                    if c.name != "Connection" {
                        skip_or_refuse(c, &inside)?;
                        continue;
                    }
                    let mut connection = Connection {
                        start: read_end(c, "start")?,
                        end: read_end(c, "end")?,
                        factor: 1.0,
                        offset: 0.0,
                        suppress_unit_conversion: c.attr("suppressUnitConversion") == Some("true")
                            || c.attr("suppressUnitConversion") == Some("1"),
                    };
                    for t in &c.children {
                        match t.name.as_str() {
                            "LinearTransformation" => {
                                connection.factor = t.number("factor", 1.0)?;
                                connection.offset = t.number("offset", 0.0)?;
                            }
                            _ => skip_or_refuse(t, &inside)?,
                        }
                    }
                    system.connections.push(connection);
                }
            }
            _ => skip_or_refuse(child, &inside)?,
        }
    }
    Ok(system)
}

/// A component of the system `system` (for messages): an FMU, or a referenced system.
fn read_component(node: &Node, dir: &Path, system: &str, context: &mut Context) -> Result<Element> {
    check(node, system)?;
    let name = node.need("name")?.to_string();
    let inside = format!("component {name}");
    let kind = node.attr("type").unwrap_or(FMU_TYPE);
    let source = node.need("source")?;
    let mut connectors = Vec::new();
    let mut parameters = Vec::new();
    for child in &node.children {
        match child.name.as_str() {
            "Connectors" => connectors = read_connectors(child, &inside)?,
            "ParameterBindings" => parameters = read_bindings(child, dir, &inside)?,
            _ => skip_or_refuse(child, &inside)?,
        }
    }
    if kind == FMU_TYPE {
        // Inside a referenced system (an unpacked package) a source stays in its folder.
        if context.depth > 0 && !stays_inside(source) {
            return Err(format!(
                "<Component name=\"{name}\" source=\"{source}\"> in a referenced system: the source must be a relative path inside its SSD's folder"
            )
            .into());
        }
        return Ok(Element::Component(Component {
            source: dir.join(source),
            implementation: node.attr("implementation").map(str::to_string),
            name,
            connectors,
            parameters,
        }));
    }
    let mut system = read_reference(&name, kind, source, dir, context)?;
    for c in &connectors {
        match system.connectors.iter().find(|s| s.name == c.name) {
            Some(s) if s.kind == c.kind => {}
            Some(s) => {
                return Err(format!(
                    "component {name} declares the connector {} as {}, but the system it references has it as {}",
                    c.name, c.kind, s.kind
                )
                .into());
            }
            None => {
                return Err(format!(
                    "component {name} declares the connector {}, which the system it references ({source}) does not have; its connectors: {}",
                    c.name,
                    system
                        .connectors
                        .iter()
                        .map(|c| c.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
                .into());
            }
        }
    }
    // SSP 1.0: the component's bindings count as the referenced top system's, after its own.
    system.name = name;
    system.parameters.extend(parameters);
    Ok(Element::System(system))
}

/// The top system of the description a component of type `kind` references.
fn read_reference(
    name: &str,
    kind: &str,
    source: &str,
    dir: &Path,
    context: &mut Context,
) -> Result<System> {
    let at = format!("<Component name=\"{name}\" source=\"{source}\">");
    let (file, fragment) = match source.split_once('#') {
        Some((file, fragment)) => (file, Some(fragment)),
        None => (source, None),
    };
    if file.is_empty() {
        return Err(format!(
            "{at}: a reference to a system of this document is not supported; put the system inline"
        )
        .into());
    }
    let scheme = file
        .split_once(':')
        .is_some_and(|(s, _)| !s.contains(['/', '\\']));
    if !stays_inside(file) || scheme {
        return Err(format!(
            "{at}: the source must be a relative path inside the folder of the SSD that references it (no `..`, no absolute path, no scheme)"
        )
        .into());
    }
    if context.depth >= MAX_REFERENCE_DEPTH {
        return Err(format!(
            "{at}: referenced systems nest deeper than {MAX_REFERENCE_DEPTH} levels"
        )
        .into());
    }
    let path = dir.join(file);
    let canonical =
        std::fs::canonicalize(&path).map_err(|e| format!("{at}: {}: {e}", path.display()))?;
    let (ssd, key) = if kind == SSP_TYPE {
        let inner = fragment.unwrap_or("SystemStructure.ssd");
        if inner.is_empty() || inner.contains(['/', '\\']) || !stays_inside(inner) {
            return Err(format!(
                "{at}: the fragment names an SSD at the package's root (`sub.ssp#Variant.ssd`)"
            )
            .into());
        }
        let key = canonical.with_file_name(format!(
            "{}#{inner}",
            canonical.file_name().unwrap_or_default().to_string_lossy()
        ));
        if context.open.contains(&key) {
            return Err(cycle(&at, &context.open, &key));
        }
        let unpacked = unpack_ssp(&path)?;
        context.unpacked.0.push(unpacked.clone());
        (unpacked.join(inner), key)
    } else {
        if let Some(f) = fragment {
            return Err(format!(
                "{at}: a fragment (`#{f}`) selects an SSD inside a package; an .ssd is referenced whole"
            )
            .into());
        }
        if context.open.contains(&canonical) {
            return Err(cycle(&at, &context.open, &canonical));
        }
        (path.clone(), canonical)
    };
    let text = std::fs::read_to_string(&ssd)
        .map_err(|e| format!("{at}: cannot read {}: {e}", ssd.display()))?;
    context.open.push(key);
    context.depth += 1;
    let read = read_description(&text, ssd.parent().unwrap_or(Path::new(".")), context);
    context.depth -= 1;
    context.open.pop();
    let (_, system, _, units) = read.map_err(|e| format!("{at}: {e}"))?;
    context.add_units(units, &at)?;
    context.notes.push(format!(
        "component {name} is the system {} of {source}, read as a nested system",
        system.name
    ));
    Ok(system)
}

fn cycle(at: &str, open: &[PathBuf], again: &Path) -> Box<dyn std::error::Error + Send + Sync> {
    let chain: Vec<String> = open
        .iter()
        .chain(std::iter::once(&again.to_path_buf()))
        .map(|p| p.display().to_string())
        .collect();
    format!("{at}: a reference cycle: {}", chain.join(" -> ")).into()
}

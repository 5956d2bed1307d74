//! An SSP system's components as one plant: Co-Simulation slaves stepped Gauss-Seidel in the
//! order [`Flat`] gives, each component's inputs set from the newest outputs of the components
//! before it (and, across a delayed connection, from the previous communication step).
//!
//! The value references, the buffers and the order are resolved once in [`SystemSlave::new`];
//! a step allocates nothing.

use super::transform;
use crate::Result;
use crate::import::fmu::{Fmu, Slave, Value};
use crate::plant::mapping::{Port, VarInfo, typed, var_infos};
use crate::plant::{PlantInstance, PlantModel, SystemPlant};
use crate::ssp::system::{Flat, Source};
use std::collections::HashMap;
use std::path::Path;

/// Where an input's value is read: a slot of a component's outputs or of the top inputs.
#[derive(Clone, Debug)]
struct Feed {
    component: Option<usize>,
    slot: usize,
    transformation: Port,
}

struct Member {
    path: String,
    slave: Slave,
    input_vrs: Vec<u32>,
    feeds: Vec<Feed>,
    inputs: Vec<f64>,
    /// The outputs something reads, and their newest values.
    output_vrs: Vec<u32>,
    outputs: Vec<f64>,
}

/// A system of Co-Simulation slaves with the interface of one plant: inputs and outputs are the
/// top system's connectors.
pub struct SystemSlave {
    members: Vec<Member>,
    input_names: Vec<String>,
    inputs: Vec<f64>,
    /// Whether the master has set each input yet: in initialization an input it has not set
    /// leaves the component's own start value in place.
    input_set: Vec<bool>,
    output_names: Vec<String>,
    output_feeds: Vec<Feed>,
    /// Gauss-Seidel steps per communication step of the master (1: the components step with
    /// the master's step).
    substeps: usize,
}

fn index_of(names: &[String], name: &str, what: &str) -> Result<usize> {
    names.iter().position(|n| n == name).ok_or_else(|| {
        format!(
            "the system has no {what} connector `{name}`; it has: {}",
            names.join(", ")
        )
        .into()
    })
}

impl SystemSlave {
    /// Loads every component's FMU, instantiates it as `<label>.<path>` and sets its bound
    /// parameters (their types from its modelDescription.xml).
    pub fn new(flat: &Flat, label: &str) -> Result<SystemSlave> {
        let fmus = flat
            .components
            .iter()
            .map(|c| Fmu::load(&c.source).map_err(|e| format!("component {}: {e}", c.path).into()))
            .collect::<Result<Vec<Fmu>>>()?;
        SystemSlave::of(flat, &fmus, label)
    }

    /// As [`SystemSlave::new`], with the components' FMUs loaded already (`fmus[i]` is
    /// `flat.components[i]`'s).
    pub fn of(flat: &Flat, fmus: &[Fmu], label: &str) -> Result<SystemSlave> {
        if fmus.len() != flat.components.len() {
            return Err("SystemSlave::of: one FMU per component".into());
        }
        let mut input_names: Vec<String> = Vec::new();
        let mut wanted: Vec<Vec<String>> = vec![Vec::new(); flat.components.len()];
        let mut feed = |source: &Source, wanted: &mut Vec<Vec<String>>| -> Feed {
            let names = match source.component {
                Some(c) => &mut wanted[c],
                None => &mut input_names,
            };
            let slot = match names.iter().position(|n| *n == source.connector) {
                Some(slot) => slot,
                None => {
                    names.push(source.connector.clone());
                    names.len() - 1
                }
            };
            Feed {
                component: source.component,
                slot,
                transformation: Port {
                    name: source.connector.clone(),
                    gain: source.factor,
                    offset: source.offset,
                },
            }
        };
        let feeds: Vec<Vec<Feed>> = flat
            .components
            .iter()
            .map(|c| c.inputs.iter().map(|(_, s)| feed(s, &mut wanted)).collect())
            .collect();
        let output_feeds: Vec<Feed> = flat
            .outputs
            .iter()
            .map(|(_, s)| feed(s, &mut wanted))
            .collect();
        let mut members = Vec::with_capacity(flat.components.len());
        for (((component, feeds), wanted), fmu) in
            flat.components.iter().zip(feeds).zip(wanted).zip(fmus)
        {
            let vars = var_infos(fmu.description());
            let mut slave = fmu.instantiate(&format!("{label}.{}", component.path))?;
            let who = format!("component {}", component.path);
            for (name, value) in typed(&component.parameters, &vars, &who)? {
                slave.set(&name, value)?;
            }
            let vr = |name: &str| -> Result<u32> {
                fmu.vr(name)
                    .map_err(|e| format!("component {}: {e}", component.path).into())
            };
            members.push(Member {
                path: component.path.clone(),
                slave,
                input_vrs: component
                    .inputs
                    .iter()
                    .map(|(n, _)| vr(n))
                    .collect::<Result<_>>()?,
                inputs: vec![0.0; feeds.len()],
                feeds,
                output_vrs: wanted.iter().map(|n| vr(n)).collect::<Result<_>>()?,
                outputs: vec![0.0; wanted.len()],
            });
        }
        Ok(SystemSlave {
            members,
            inputs: vec![0.0; input_names.len()],
            input_set: vec![false; input_names.len()],
            input_names,
            output_names: flat.outputs.iter().map(|(n, _)| n.clone()).collect(),
            output_feeds,
            substeps: 1,
        })
    }

    /// The index of a top input connector, for [`SystemSlave::set_input`].
    pub fn input(&self, name: &str) -> Result<usize> {
        index_of(&self.input_names, name, "connected input")
    }

    /// The index of a top output connector, for [`SystemSlave::output`].
    pub fn output_index(&self, name: &str) -> Result<usize> {
        index_of(&self.output_names, name, "output")
    }

    pub fn set_input(&mut self, index: usize, value: f64) {
        self.inputs[index] = value;
        self.input_set[index] = true;
    }

    /// A top output's newest value.
    pub fn output(&self, index: usize) -> f64 {
        self.read(&self.output_feeds[index])
    }

    fn read(&self, feed: &Feed) -> f64 {
        let x = match feed.component {
            Some(c) => self.members[c].outputs[feed.slot],
            None => self.inputs[feed.slot],
        };
        transform(&feed.transformation, x)
    }

    /// Sets member `m`'s inputs from the newest values of their sources.
    fn feed(&mut self, m: usize) -> Result {
        for k in 0..self.members[m].feeds.len() {
            let value = self.read(&self.members[m].feeds[k]);
            self.members[m].inputs[k] = value;
        }
        let member = &mut self.members[m];
        member.slave.set_reals(&member.input_vrs, &member.inputs)
    }

    fn collect(&mut self, m: usize) -> Result {
        let member = &mut self.members[m];
        member
            .slave
            .get_reals(&member.output_vrs, &mut member.outputs)
    }

    /// Set-up and initialization, in the stepping order: each component's inputs come from the
    /// initial outputs of the components before it, and from the inputs the master has set.
    pub fn initialize(&mut self, start: f64, stop: f64) -> Result {
        for m in 0..self.members.len() {
            self.members[m].slave.setup_experiment(start, stop)?;
            self.members[m].slave.enter_initialization_mode()?;
            let (mut vrs, mut values) = (Vec::new(), Vec::new());
            for (k, feed) in self.members[m].feeds.iter().enumerate() {
                if feed.component.is_some() || self.input_set[feed.slot] {
                    vrs.push(self.members[m].input_vrs[k]);
                    values.push(self.read(feed));
                }
            }
            self.members[m].slave.set_reals(&vrs, &values)?;
            self.members[m].slave.exit_initialization_mode()?;
            self.collect(m)?;
        }
        Ok(())
    }

    /// A component's parameter under its qualified name (`axis.valve.gain`), before
    /// initialization.
    pub fn set_parameter(&mut self, name: &str, value: Value) -> Result {
        let member = self
            .members
            .iter_mut()
            .filter(|m| {
                name.len() > m.path.len()
                    && name.starts_with(m.path.as_str())
                    && name.as_bytes()[m.path.len()] == b'.'
            })
            .max_by_key(|m| m.path.len())
            .ok_or_else(|| format!("parameter {name}: the system has no component of that name"))?;
        let variable = &name[member.path.len() + 1..];
        member.slave.set(variable, value)
    }

    /// The components step `n` times per step of the master, with h/n each, the master's
    /// inputs held (a system coupled more finely than the controller samples it).
    pub fn with_substeps(mut self, n: usize) -> SystemSlave {
        self.substeps = n.max(1);
        self
    }

    /// One communication step from `t` to `t + h`, Gauss-Seidel (in `substeps` steps of
    /// h/substeps; with one, exactly `do_step(t, h)` of each component).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result {
        let dt = h / self.substeps as f64;
        for k in 0..self.substeps {
            let tk = t + k as f64 * dt;
            for m in 0..self.members.len() {
                self.feed(m)?;
                self.members[m].slave.do_step(tk, dt)?;
                self.collect(m)?;
            }
        }
        Ok(())
    }

    pub fn terminate(&mut self) -> Result {
        for member in &mut self.members {
            member.slave.terminate()?;
        }
        Ok(())
    }
}

impl PlantInstance for SystemSlave {
    fn set(&mut self, name: &str, value: Value) -> Result {
        self.set_parameter(name, value)
    }
    fn input(&self, name: &str) -> Result<u32> {
        Ok(SystemSlave::input(self, name)? as u32)
    }
    fn output(&self, name: &str) -> Result<u32> {
        Ok(self.output_index(name)? as u32)
    }
    fn initialize(&mut self, start: f64, stop: f64) -> Result {
        SystemSlave::initialize(self, start, stop)
    }
    fn set_inputs(&mut self, inputs: &[u32], values: &[f64]) -> Result {
        if inputs.len() != values.len() {
            return Err("set_inputs: handles and values differ in length".into());
        }
        for (&i, &v) in inputs.iter().zip(values) {
            let i = i as usize;
            if i >= self.inputs.len() {
                return Err(format!("set_inputs: no input handle {i}").into());
            }
            self.set_input(i, v);
        }
        Ok(())
    }
    fn get_outputs(&mut self, outputs: &[u32], values: &mut [f64]) -> Result {
        if outputs.len() != values.len() {
            return Err("get_outputs: handles and values differ in length".into());
        }
        for (&i, v) in outputs.iter().zip(values.iter_mut()) {
            let i = i as usize;
            if i >= self.output_feeds.len() {
                return Err(format!("get_outputs: no output handle {i}").into());
            }
            *v = self.output(i);
        }
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result {
        SystemSlave::do_step(self, t, h)
    }
    fn terminate(&mut self) -> Result {
        SystemSlave::terminate(self)
    }
}

/// A system plant's instances are this master's.
impl PlantModel for SystemPlant {
    fn path(&self) -> &Path {
        &self.path
    }
    fn variables(&self) -> HashMap<String, VarInfo> {
        self.variables.clone()
    }
    fn new_instance(&self, name: &str) -> Result<Box<dyn PlantInstance + '_>> {
        Ok(Box::new(
            SystemSlave::of(&self.flat, &self.fmus, name)?.with_substeps(self.substeps),
        ))
    }
    fn input_limit(&self, input: &str, set: &[(String, Value)]) -> Option<(f64, String)> {
        self.amplifier_limit(input, set)
    }
}

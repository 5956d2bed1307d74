//! The plant as an SSP system: the packed plant FMU wrapped in a nested SSP system (its command
//! through a LinearTransformation at each level, its beta_e bound in an .ssv file with a prefix
//! at the top) steps bit for bit as the FMU alone with the same parameter.
//!
//! The plant FMU is the packed one (`cargo xtask fmu`; `cargo xtask test` packs first).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use closed_loop::gauss_seidel::SystemSlave;
use closed_loop::system::{Flat, SystemDescription};
use closed_loop::{Fmu, Value};
use std::path::{Path, PathBuf};

const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="wrapped">
  <ssd:System name="plant">
    <ssd:Connectors>
      <ssd:Connector name="command" kind="input"><ssc:Real unit="V"/></ssd:Connector>
      <ssd:Connector name="angle" kind="output"/>
      <ssd:Connector name="rate" kind="output"/>
    </ssd:Connectors>
    <ssd:ParameterBindings>
      <ssd:ParameterBinding source="servo.ssv" prefix="servo.hydraulic."/>
    </ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:System name="servo">
        <ssd:Connectors>
          <ssd:Connector name="u_half" kind="input"/>
          <ssd:Connector name="theta" kind="output"/>
          <ssd:Connector name="omega" kind="output"/>
        </ssd:Connectors>
        <ssd:Elements>
          <ssd:Component name="hydraulic" source="resources/hydraulic_servo.fmu" implementation="CoSimulation"/>
        </ssd:Elements>
        <ssd:Connections>
          <ssd:Connection startConnector="u_half" endElement="hydraulic" endConnector="u">
            <ssc:LinearTransformation factor="2"/>
          </ssd:Connection>
          <ssd:Connection startElement="hydraulic" startConnector="theta" endConnector="theta"/>
          <ssd:Connection startElement="hydraulic" startConnector="omega" endConnector="omega"/>
        </ssd:Connections>
      </ssd:System>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startConnector="command" endElement="servo" endConnector="u_half">
        <ssc:LinearTransformation factor="0.5"/>
      </ssd:Connection>
      <ssd:Connection startElement="servo" startConnector="theta" endConnector="angle"/>
      <ssd:Connection startElement="servo" startConnector="omega" endConnector="rate"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>"#;

const SSV: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="servo">
  <ssv:Parameters>
    <ssv:Parameter name="model"><ssv:Integer value="2"/></ssv:Parameter>
    <ssv:Parameter name="beta_e"><ssv:Real value="5e8"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>"#;

const H: f64 = 0.002;
const STEPS: usize = 500;

fn plant_fmu() -> PathBuf {
    let fmu = closed_loop::fmu_dir().join("hydraulic_servo.fmu");
    assert!(fmu.exists(), "{} (run `cargo xtask fmu`)", fmu.display());
    fmu
}

/// A command that moves the plant both ways: 2 V at 1.3 Hz.
fn command(k: usize) -> f64 {
    2.0 * (2.0 * std::f64::consts::PI * 1.3 * k as f64 * H).sin()
}

/// The plant FMU alone: (theta, omega) after each step.
fn alone(params: &[(&str, Value)]) -> Vec<(f64, f64)> {
    let fmu = Fmu::load(&plant_fmu()).unwrap();
    let mut s = fmu.instantiate("alone").unwrap();
    for (name, v) in params {
        s.set(name, *v).unwrap();
    }
    s.setup_experiment(0.0, 1.0).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    let vrs = [fmu.vr("theta").unwrap(), fmu.vr("omega").unwrap()];
    let u = fmu.vr("u").unwrap();
    let mut y = [0.0; 2];
    let out = (0..STEPS)
        .map(|k| {
            s.set_reals(&[u], &[command(k)]).unwrap();
            s.do_step(k as f64 * H, H).unwrap();
            s.get_reals(&vrs, &mut y).unwrap();
            (y[0], y[1])
        })
        .collect();
    s.terminate().unwrap();
    out
}

fn fixture(dir: &Path) {
    std::fs::create_dir_all(dir.join("resources")).unwrap();
    std::fs::copy(plant_fmu(), dir.join("resources/hydraulic_servo.fmu")).unwrap();
    std::fs::write(dir.join("SystemStructure.ssd"), SSD).unwrap();
    std::fs::write(dir.join("servo.ssv"), SSV).unwrap();
}

#[test]
fn the_plant_wrapped_in_a_nested_system_steps_bit_for_bit_as_the_fmu_alone() {
    let dir = std::env::temp_dir().join(format!("system_plant_{}", std::process::id()));
    fixture(&dir);
    let description = SystemDescription::read(&dir).unwrap();
    let flat = Flat::new(&description).unwrap();
    assert_eq!(flat.components.len(), 1);
    assert_eq!(flat.components[0].path, "servo.hydraulic");
    assert!(flat.delayed.is_empty());
    let stop = description.default_experiment.unwrap().stop.unwrap();
    assert_eq!(stop, STEPS as f64 * H);
    let mut system = SystemSlave::new(&flat, "wrapped").unwrap();
    let (command_in, angle, rate) = (
        system.input("command").unwrap(),
        system.output_index("angle").unwrap(),
        system.output_index("rate").unwrap(),
    );
    system.initialize(0.0, stop).unwrap();
    let through_system: Vec<(f64, f64)> = (0..STEPS)
        .map(|k| {
            system.set_input(command_in, command(k));
            system.do_step(k as f64 * H, H).unwrap();
            (system.output(angle), system.output(rate))
        })
        .collect();
    system.terminate().unwrap();
    std::fs::remove_dir_all(&dir).unwrap();

    let bound = alone(&[("model", Value::Int(2)), ("beta_e", Value::Real(5e8))]);
    let bits = |v: &[(f64, f64)]| -> Vec<(u64, u64)> {
        v.iter().map(|(a, b)| (a.to_bits(), b.to_bits())).collect()
    };
    assert_eq!(bits(&through_system), bits(&bound));
    // The plant moved, and the binding in the .ssv mattered: with the FMU's own beta_e the
    // same command gives another trajectory.
    let peak = bound
        .iter()
        .fold(0.0_f64, |m, (theta, _)| m.max(theta.abs()));
    assert!(peak > 1e-3, "the plant barely moved: {peak} rad");
    assert_ne!(bits(&alone(&[("model", Value::Int(2))])), bits(&bound));
}

#[test]
fn an_unknown_connector_is_refused_with_the_ones_there_are() {
    let dir = std::env::temp_dir().join(format!("system_plant_names_{}", std::process::id()));
    fixture(&dir);
    let flat = Flat::new(&SystemDescription::read(&dir).unwrap()).unwrap();
    let system = SystemSlave::new(&flat, "names").unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let e = system.output_index("position").unwrap_err().to_string();
    assert!(
        e.contains("no output connector `position`; it has: angle, rate"),
        "{e}"
    );
    let e = system.input("u").unwrap_err().to_string();
    assert!(
        e.contains("no connected input connector `u`; it has: command"),
        "{e}"
    );
}

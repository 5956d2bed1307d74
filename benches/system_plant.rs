//! The system plant's cost per step against its components' own: three plant FMUs in a chain
//! (`a.theta -> b.u -> ...`, the command into `a.u`, `c.theta` and `c.omega` out) stepped by
//! the master's Gauss-Seidel `SystemSlave` through the loop's `PlantInstance` seam, beside the
//! same FMI calls made by hand on three slaves (per component one fmi2SetReal of its input,
//! fmi2DoStep, one fmi2GetReal of what others read). Target: system / by hand <= 1.3.
//!
//! `cargo bench -p closed-loop --bench system_plant` (after `cargo xtask fmu`).

use closed_loop::plant::{PlantModel, SystemPlant, Wiring};
use closed_loop::{Fmu, Result};
use std::time::Instant;

const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="chain">
  <ssd:System name="chain">
    <ssd:Connectors>
      <ssd:Connector name="command" kind="input"/>
      <ssd:Connector name="theta" kind="output"/>
      <ssd:Connector name="omega" kind="output"/>
    </ssd:Connectors>
    <ssd:Elements>
      <ssd:Component name="a" source="plant.fmu"/>
      <ssd:System name="inner">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"/>
          <ssd:Connector name="theta" kind="output"/>
          <ssd:Connector name="omega" kind="output"/>
        </ssd:Connectors>
        <ssd:Elements>
          <ssd:Component name="b" source="plant.fmu"/>
          <ssd:Component name="c" source="plant.fmu"/>
        </ssd:Elements>
        <ssd:Connections>
          <ssd:Connection startConnector="u" endElement="b" endConnector="u"/>
          <ssd:Connection startElement="b" startConnector="theta" endElement="c" endConnector="u"/>
          <ssd:Connection startElement="c" startConnector="theta" endConnector="theta"/>
          <ssd:Connection startElement="c" startConnector="omega" endConnector="omega"/>
        </ssd:Connections>
      </ssd:System>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startConnector="command" endElement="a" endConnector="u"/>
      <ssd:Connection startElement="a" startConnector="theta" endElement="inner" endConnector="u"/>
      <ssd:Connection startElement="inner" startConnector="theta" endConnector="theta"/>
      <ssd:Connection startElement="inner" startConnector="omega" endConnector="omega"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>"#;

const STEPS: usize = 20_000;
const H: f64 = 0.002;

fn command(k: usize) -> f64 {
    2.0 * (2.0 * std::f64::consts::PI * 1.3 * k as f64 * H).sin()
}

/// The master's system plant: seconds for STEPS steps, and the last outputs.
fn through_system(plant: &SystemPlant) -> Result<(f64, [f64; 2])> {
    let mut p = plant.new_instance("bench")?;
    let (u, out) = (
        p.input("command")?,
        [p.output("theta")?, p.output("omega")?],
    );
    p.initialize(0.0, STEPS as f64 * H)?;
    let mut y = [0.0; 2];
    let start = Instant::now();
    for k in 0..STEPS {
        p.set_inputs(&[u], &[command(k)])?;
        p.do_step(k as f64 * H, H)?;
        p.get_outputs(&out, &mut y)?;
    }
    let seconds = start.elapsed().as_secs_f64();
    p.terminate()?;
    Ok((seconds, y))
}

/// The same FMI calls by hand.
fn by_hand(fmu: &Fmu) -> Result<(f64, [f64; 2])> {
    let mut slaves = Vec::new();
    for name in ["a", "b", "c"] {
        let mut s = fmu.instantiate(name)?;
        s.setup_experiment(0.0, STEPS as f64 * H)?;
        s.enter_initialization_mode()?;
        s.exit_initialization_mode()?;
        slaves.push(s);
    }
    let (u, theta, omega) = (fmu.vr("u")?, fmu.vr("theta")?, fmu.vr("omega")?);
    let (mut x, mut y) = ([0.0], [0.0; 2]);
    let start = Instant::now();
    for k in 0..STEPS {
        let t = k as f64 * H;
        x[0] = command(k);
        for s in &mut slaves[..2] {
            s.set_reals(&[u], &x)?;
            s.do_step(t, H)?;
            s.get_reals(&[theta], &mut x)?;
        }
        slaves[2].set_reals(&[u], &x)?;
        slaves[2].do_step(t, H)?;
        slaves[2].get_reals(&[theta, omega], &mut y)?;
    }
    let seconds = start.elapsed().as_secs_f64();
    for s in &mut slaves {
        s.terminate()?;
    }
    Ok((seconds, y))
}

fn main() -> Result {
    let fmu_path = closed_loop::fmu_dir().join("hydraulic_servo.fmu");
    if !fmu_path.exists() {
        return Err(format!("{} is missing: run `cargo xtask fmu`", fmu_path.display()).into());
    }
    let dir = closed_loop::target_dir().join("bench-system-plant");
    std::fs::create_dir_all(&dir)?;
    std::fs::copy(&fmu_path, dir.join("plant.fmu"))?;
    std::fs::write(dir.join("SystemStructure.ssd"), SSD)?;
    let plant = SystemPlant::load(&dir, &Wiring::default())?;
    let fmu = Fmu::load(&fmu_path)?;
    let (mut best_system, mut best_hand) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..7 {
        let (s, ys) = through_system(&plant)?;
        let (h, yh) = by_hand(&fmu)?;
        if ys.map(f64::to_bits) != yh.map(f64::to_bits) {
            return Err(format!("the two ways differ: {ys:?} != {yh:?}").into());
        }
        best_system = best_system.min(s);
        best_hand = best_hand.min(h);
    }
    let us = |s: f64| s / STEPS as f64 * 1e6;
    println!(
        "system plant of 3 components (nested, Gauss-Seidel, through PlantInstance): {:.3} us per step; the same FMI calls by hand: {:.3} us per step; ratio {:.3} (target <= 1.3), best of 7 x {STEPS} steps",
        us(best_system),
        us(best_hand),
        best_system / best_hand
    );
    Ok(())
}

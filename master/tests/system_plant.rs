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

mod common;
use common::closed_loop;

/// The own plant wrapped: `fmu-test/systems/wrapped_servo` (its FMU copied in by the tests).
const SSD: &str = include_str!("../../fmu-test/systems/wrapped_servo/SystemStructure.ssd");

const SSV: &str = include_str!("../../fmu-test/systems/wrapped_servo/servo.ssv");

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

/// The wrapped plant with a stimulus: a second plant component whose angle drives the
/// servo's command input inside. The command line names that input, so the stimulus's
/// connection is replaced by the controller's command (and the output says so).
const STIMULATED: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="stimulated">
  <ssd:System name="plant">
    <ssd:Connectors>
      <ssd:Connector name="angle" kind="output"/>
      <ssd:Connector name="rate" kind="output"/>
    </ssd:Connectors>
    <ssd:Elements>
      <ssd:Component name="stimulus" source="resources/hydraulic_servo.fmu"/>
      <ssd:Component name="hydraulic" source="resources/hydraulic_servo.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="servo.ssv"/>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="stimulus" startConnector="theta" endElement="hydraulic" endConnector="u"/>
      <ssd:Connection startElement="hydraulic" startConnector="theta" endConnector="angle"/>
      <ssd:Connection startElement="hydraulic" startConnector="omega" endConnector="rate"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>"#;

/// Packs the files under `dir` into an SSP archive at `ssp` (entry names relative to `dir`).
fn pack(dir: &Path, ssp: &Path, extra: Option<&str>) {
    use std::io::Write;
    let mut zip = zip::ZipWriter::new(std::fs::File::create(ssp).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    for name in [
        "SystemStructure.ssd",
        "servo.ssv",
        "resources/hydraulic_servo.fmu",
    ] {
        zip.start_file(name, options).unwrap();
        zip.write_all(&std::fs::read(dir.join(name)).unwrap())
            .unwrap();
    }
    if let Some(evil) = extra {
        zip.start_file(evil, options).unwrap();
        zip.write_all(b"outside").unwrap();
    }
    zip.finish().unwrap();
}

/// `identify` and then `loop` (with the controller identify recommends) on the plant FMU alone
/// and on the same plant as a system (a folder, an .ssp archive, and with a stimulus replaced)
/// give the same identification and the same trace, bit for bit.
#[test]
fn loop_and_identify_on_a_system_match_the_fmu_alone_bit_for_bit() {
    let dir = closed_loop::target_dir()
        .join("system-plant")
        .join("loop_and_identify");
    let _ = std::fs::remove_dir_all(&dir);
    let wrapped = dir.join("wrapped");
    fixture(&wrapped);
    let stimulated = dir.join("stimulated");
    fixture(&stimulated);
    std::fs::write(stimulated.join("SystemStructure.ssd"), STIMULATED).unwrap();
    let ssp = dir.join("wrapped.ssp");
    pack(&wrapped, &ssp, None);
    let fmu = plant_fmu();
    let run = |plant: &Path, mapping: &[&str], name: &str| -> (String, Vec<u8>) {
        let out = dir.join(name);
        let mut args = vec![
            "loop",
            "--plant",
            plant.to_str().unwrap(),
            "--t-end",
            "3",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(mapping);
        let text = closed_loop(&args);
        (text, std::fs::read(out.join("loop.csv")).unwrap())
    };
    let (alone_text, alone) = run(
        &fmu,
        &["--param", "model=2", "--param", "beta_e=5e8"],
        "alone",
    );
    let system_mapping = [
        "--input",
        "command",
        "--position",
        "angle",
        "--velocity",
        "rate",
    ];
    let (folder_text, folder) = run(&wrapped, &system_mapping, "folder");
    let (archive_text, archive) = run(&ssp, &system_mapping, "archive");
    let (stimulus_text, stimulus) = run(
        &stimulated,
        &[
            "--input",
            "hydraulic.u",
            "--position",
            "angle",
            "--velocity",
            "rate",
        ],
        "stimulus",
    );
    // The identification's recommendation, as printed, is the same through every way in.
    let recommended = |text: &str| -> String {
        text.lines()
            .filter(|l| l.contains("J1 =") || l.contains("D1 ="))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert!(!recommended(&alone_text).is_empty(), "{alone_text}");
    for (text, trace, what) in [
        (&folder_text, &folder, "folder"),
        (&archive_text, &archive, "archive"),
        (&stimulus_text, &stimulus, "stimulus"),
    ] {
        assert_eq!(
            recommended(text),
            recommended(&alone_text),
            "{what}:\n{text}"
        );
        assert!(
            trace == &alone,
            "{what}: the trace differs from the FMU alone's"
        );
    }
    assert!(
        folder_text.contains("plant system") && folder_text.contains("servo.hydraulic"),
        "{folder_text}"
    );
    assert!(
        stimulus_text.contains(
            "hydraulic.u: the connection from stimulus.theta into it is replaced by the master's input"
        ),
        "{stimulus_text}"
    );
    // The loop moved the plant (the trace is not a constant).
    let rows = String::from_utf8(alone.clone()).unwrap();
    assert!(rows.lines().count() > 1000, "{} rows", rows.lines().count());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_archive_entry_outside_its_folder_is_refused() {
    let dir = closed_loop::target_dir()
        .join("system-plant")
        .join("outside");
    let _ = std::fs::remove_dir_all(&dir);
    let wrapped = dir.join("wrapped");
    fixture(&wrapped);
    for (n, evil) in [
        "../escaped.txt",
        "/tmp/absolute.txt",
        "resources/../../up.txt",
        "..\\backslash.txt",
        "C:/drive.txt",
    ]
    .iter()
    .enumerate()
    {
        let ssp = dir.join(format!("evil{n}.ssp"));
        pack(&wrapped, &ssp, Some(evil));
        let e = closed_loop::plant::SystemPlant::load(&ssp, &Default::default())
            .err()
            .expect("refused")
            .to_string();
        assert!(
            e.contains(&format!("the entry `{evil}` would land outside")),
            "{e}"
        );
    }
    assert!(!dir.join("escaped.txt").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The same wrapped system with the plant's FMI 3.0 Co-Simulation FMU as its component steps
/// bit for bit as the FMI 2.0 FMU alone (the two archives share one model).
#[test]
fn an_fmi3_component_steps_as_the_fmi2_fmu_alone() {
    let fmi3 = closed_loop::fmu_dir()
        .join("fmi3")
        .join("hydraulic_servo.fmu");
    assert!(fmi3.exists(), "{} (run `cargo xtask fmu`)", fmi3.display());
    let dir = std::env::temp_dir().join(format!("system_plant_fmi3_{}", std::process::id()));
    fixture(&dir);
    std::fs::copy(&fmi3, dir.join("resources/hydraulic_servo.fmu")).unwrap();
    let flat = Flat::new(&SystemDescription::read(&dir).unwrap()).unwrap();
    let mut system = SystemSlave::new(&flat, "fmi3").unwrap();
    let (command_in, angle, rate) = (
        system.input("command").unwrap(),
        system.output_index("angle").unwrap(),
        system.output_index("rate").unwrap(),
    );
    system.initialize(0.0, STEPS as f64 * H).unwrap();
    let through_system: Vec<(u64, u64)> = (0..STEPS)
        .map(|k| {
            system.set_input(command_in, command(k));
            system.do_step(k as f64 * H, H).unwrap();
            (
                system.output(angle).to_bits(),
                system.output(rate).to_bits(),
            )
        })
        .collect();
    system.terminate().unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let alone: Vec<(u64, u64)> = alone(&[("model", Value::Int(2)), ("beta_e", Value::Real(5e8))])
        .iter()
        .map(|(a, b)| (a.to_bits(), b.to_bits()))
        .collect();
    assert_eq!(through_system, alone);
}

/// The own plant behind two "coils": the amplifier card's coil A current becomes the servo's
/// external force through a LinearTransformation of 1e6 N/A (F_ext declares at most 1e6 N, so
/// 1 A), coil B its command. Nothing here is a valve; the system only gives the card a coil
/// input with a declared range.
const CARD_ON_SERVO: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="card">
  <ssd:System name="bench">
    <ssd:Connectors><ssd:Connector name="angle" kind="output"/></ssd:Connectors>
    <ssd:Elements>
      <ssd:System name="axis">
        <ssd:Connectors>
          <ssd:Connector name="coil_a" kind="input"/>
          <ssd:Connector name="coil_b" kind="input"/>
          <ssd:Connector name="theta" kind="output"/>
        </ssd:Connectors>
        <ssd:Elements>
          <ssd:Component name="servo" source="resources/hydraulic_servo.fmu"/>
        </ssd:Elements>
        <ssd:Connections>
          <ssd:Connection startConnector="coil_a" endElement="servo" endConnector="F_ext">
            <ssc:LinearTransformation factor="1e6"/>
          </ssd:Connection>
          <ssd:Connection startConnector="coil_b" endElement="servo" endConnector="u"/>
          <ssd:Connection startElement="servo" startConnector="theta" endConnector="theta"/>
        </ssd:Connections>
      </ssd:System>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="axis" startConnector="theta" endConnector="angle"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>"#;

/// The command limit derived through the amplifier is where its current really stops growing:
/// stepping the card in the system at that command gives i_max, just below it less; with
/// another gain or jump the limit moves with them; a coil input that declares a smaller
/// maximum than the card's i_max sets the limit instead.
#[test]
fn the_command_limit_through_the_amplifier_is_where_its_current_saturates() {
    use closed_loop::plant::{AMPLIFIER_INPUT, Amplifier, PlantModel, SystemPlant, Wiring};
    use closed_loop::system::Ports;
    let card = closed_loop::fmu_dir().join("valve_amplifier.fmu");
    assert!(card.exists(), "{} (run `cargo xtask fmu`)", card.display());
    let dir = std::env::temp_dir().join(format!("system_plant_card_{}", std::process::id()));
    std::fs::create_dir_all(dir.join("resources")).unwrap();
    std::fs::copy(plant_fmu(), dir.join("resources/hydraulic_servo.fmu")).unwrap();
    std::fs::write(dir.join("SystemStructure.ssd"), CARD_ON_SERVO).unwrap();
    let wiring = Wiring {
        ports: Ports {
            drive: vec![AMPLIFIER_INPUT.into()],
            read: vec!["amplifier.i_signed".into()],
            insert: Vec::new(),
        },
        amplifier: Some(Amplifier {
            source: card,
            coils: ["axis.coil_a".into(), "axis.coil_b".into()],
        }),
        substeps: 1,
    };
    let plant = SystemPlant::load(&dir, &wiring).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    // |i_signed| after one step at the command u, with the card's parameters `set`.
    let current = |set: &[(String, Value)], u: f64| {
        let mut p = plant.new_instance("card").unwrap();
        for (name, v) in set {
            p.set(name, *v).unwrap();
        }
        let (input, output) = (
            p.input(AMPLIFIER_INPUT).unwrap(),
            p.output("amplifier.i_signed").unwrap(),
        );
        p.initialize(0.0, 1.0).unwrap();
        p.set_inputs(&[input], &[u]).unwrap();
        p.do_step(0.0, H).unwrap();
        let mut i = [0.0];
        p.get_outputs(&[output], &mut i).unwrap();
        p.terminate().unwrap();
        i[0].abs()
    };
    let real = |name: &str, x: f64| (format!("amplifier.{name}"), Value::Real(x));
    for (set, limit) in [
        (vec![], 10.0),
        (vec![real("gain", 0.16)], 5.0),
        (vec![real("i_jump", 0.1)], 8.75),
    ] {
        let (u_max, why) = plant.input_limit(AMPLIFIER_INPUT, &set).unwrap();
        assert!((u_max - limit).abs() < 1e-12, "{set:?}: {u_max} V: {why}");
        assert!(
            why.contains("its current saturates at i_max = 0.8 A"),
            "{why}"
        );
        let i_max = 0.8;
        assert!((current(&set, u_max) - i_max).abs() < 1e-12, "{set:?}");
        assert!(
            (current(&set, 2.0 * u_max) - i_max).abs() < 1e-12,
            "{set:?}"
        );
        assert!(current(&set, 0.99 * u_max) < i_max - 1e-4, "{set:?}");
    }
    // A card that could give 1.2 A: coil A's F_ext ends at 1e6 N = 1 A first.
    let (u_max, why) = plant
        .input_limit(AMPLIFIER_INPUT, &[real("i_max", 1.2)])
        .unwrap();
    assert!((u_max - 12.5).abs() < 1e-12, "{u_max}: {why}");
    assert!(
        why.contains("axis.servo.F_ext declares a maximum of 1000000 (1 A at amplifier.i_a)"),
        "{why}"
    );
    assert_eq!(
        plant.input_limit("axis.coil_a", &[]),
        None,
        "only the card's input"
    );
}

/// `closed-loop-batch --variables PLANT --amplifier FMU`: the system's variables with its
/// bindings applied, and the card's under the names a run's `plant` table and `--param` give
/// them (`amplifier.gain`), with its start values; without the card, none of them.
#[test]
fn the_batch_lists_the_amplifiers_parameters_beside_the_systems() {
    let card = closed_loop::fmu_dir().join("valve_amplifier.fmu");
    assert!(card.exists(), "{} (run `cargo xtask fmu`)", card.display());
    let dir = std::env::temp_dir().join(format!("system_plant_batch_{}", std::process::id()));
    fixture(&dir);
    let variables = |extra: &[&Path]| -> serde_json::Value {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_closed-loop-batch"));
        cmd.arg("--variables").arg(&dir);
        if let [card] = extra {
            cmd.arg("--amplifier").arg(card);
        }
        let out = cmd.output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let with_card = variables(&[&card]);
    let without = variables(&[]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(
        with_card["servo.hydraulic.beta_e"], 5e8,
        "the binding applied"
    );
    assert_eq!(with_card["amplifier.gain"], 0.08);
    assert_eq!(with_card["amplifier.i_max"], 0.8);
    assert_eq!(with_card["amplifier.u_threshold"], 0.0);
    assert_eq!(without["servo.hydraulic.beta_e"], 5e8);
    let cards: Vec<&String> = without
        .as_object()
        .unwrap()
        .keys()
        .filter(|k| k.starts_with("amplifier."))
        .collect();
    assert!(cards.is_empty(), "{cards:?}");
}

/// A system of one component `hydraulic` (the plant FMU at `source`) marked
/// `implementation="ModelExchange"`, its u and theta on the system's connectors.
fn marked_model_exchange(dir: &Path, source: &str) {
    std::fs::create_dir_all(dir).unwrap();
    let ssd = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="me">
  <ssd:System name="plant">
    <ssd:Connectors>
      <ssd:Connector name="u" kind="input"/>
      <ssd:Connector name="theta" kind="output"/>
    </ssd:Connectors>
    <ssd:Elements>
      <ssd:Component name="hydraulic" source="{source}" implementation="ModelExchange"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startConnector="u" endElement="hydraulic" endConnector="u"/>
      <ssd:Connection startElement="hydraulic" startConnector="theta" endConnector="theta"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>"#
    );
    std::fs::write(dir.join("SystemStructure.ssd"), ssd).unwrap();
}

/// The plant FMU copied to `to` with its modelDescription.xml's `<CoSimulation .../>` element
/// removed: an FMU that offers Model Exchange alone.
fn model_exchange_only(to: &Path) {
    use std::io::{Read, Write};
    let mut from = zip::ZipArchive::new(std::fs::File::open(plant_fmu()).unwrap()).unwrap();
    let mut zip = zip::ZipWriter::new(std::fs::File::create(to).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    for i in 0..from.len() {
        let mut entry = from.by_index(i).unwrap();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if entry.name() == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).unwrap();
            let start = xml
                .find("<CoSimulation")
                .expect("the plant offers Co-Simulation");
            let end = start + xml[start..].find("/>").unwrap() + 2;
            bytes = format!("{}{}", &xml[..start], &xml[end..]).into_bytes();
        }
        zip.start_file(entry.name(), options).unwrap();
        zip.write_all(&bytes).unwrap();
    }
    zip.finish().unwrap();
}

/// A component marked Model Exchange whose FMU also offers Co-Simulation runs as
/// Co-Simulation, and the summary says so; one whose FMU offers Model Exchange alone is refused
/// with the component's path, the FMU and what to do.
#[test]
fn a_model_exchange_component_runs_as_co_simulation_or_is_refused_by_name() {
    use closed_loop::plant::{Wiring, load_plant};
    use closed_loop::system::Ports;
    let dir = std::env::temp_dir().join(format!("system_plant_me_{}", std::process::id()));
    let wiring = Wiring {
        ports: Ports {
            drive: vec!["u".into()],
            read: vec!["theta".into()],
            insert: Vec::new(),
        },
        amplifier: None,
        substeps: 1,
    };
    marked_model_exchange(&dir, "hydraulic_servo.fmu");
    std::fs::copy(plant_fmu(), dir.join("hydraulic_servo.fmu")).unwrap();
    let (_, summary) = load_plant(&dir, &wiring).unwrap();
    assert!(
        summary.iter().any(|line| line.contains(
            "component hydraulic is marked implementation=\"ModelExchange\"; its FMU offers Co-Simulation too, which the master runs"
        )),
        "{summary:#?}"
    );

    let only = dir.join("me_only.fmu");
    model_exchange_only(&only);
    marked_model_exchange(&dir, "me_only.fmu");
    let e = load_plant(&dir, &wiring)
        .err()
        .expect("refused")
        .to_string();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        e.contains("component hydraulic: its FMU")
            && e.contains("me_only.fmu offers Model Exchange only; this master runs Co-Simulation components: export it with Co-Simulation"),
        "{e}"
    );
}

/// Mistakes in naming the plant's ports and parameters on the command line are errors that
/// name the mistake and what there is, before anything runs and never a run on something else:
/// a mistyped top connector or one inside a component, `--velocity` without the mapping it belongs to, substeps out of range or for one
/// FMU, a component's parameter by its bare name, a value with a unit, a loop too short for the
/// max-error window.
#[test]
fn mistaken_plant_flags_are_errors_that_say_what_there_is() {
    let dir = std::env::temp_dir().join(format!("system_plant_flags_{}", std::process::id()));
    fixture(&dir);
    let (system, fmu) = (dir.to_str().unwrap(), plant_fmu());
    let fmu = fmu.to_str().unwrap();
    // identify on the wrapped plant with `position` as its position.
    let at = |position: &'static str| {
        vec![
            "identify",
            "--plant",
            system,
            "--input",
            "command",
            "--position",
            position,
        ]
    };
    let mapped = at("angle");
    let refused = |args: &[&str]| -> String {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_closed-loop"))
            .args(args)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout).to_string()
            + &String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} ran:\n{text}");
        text
    };
    let cases: [(Vec<&str>, &str); 9] = [
        (
            at("servo.hydraulic.thetaa"),
            "component servo.hydraulic: its FMU has no variable `thetaa` (read as servo.hydraulic.thetaa); its inputs: u, F_ext",
        ),
        (
            vec!["identify", "--ssd", "mapping.ssd", "--velocity", "omega"],
            "give the mapping either as --ssd or as --input/--position/--velocity, not both",
        ),
        (
            at("angel"),
            "the top system has no connector `angel`; it has: command, angle, rate",
        ),
        (
            vec!["identify", "--plant", fmu, "--velocity", "omga"],
            "the command-line mapping needs both --input and --position (--velocity goes with them)",
        ),
        (
            [&mapped[..], &["--substeps", "0"]].concat(),
            "--substeps 0: a whole number 1..=1000",
        ),
        (
            vec!["identify", "--plant", fmu, "--substeps", "3"],
            "is one FMU, stepped once per step of the controller",
        ),
        (
            vec!["loop", "--plant", fmu, "--t-end", "0.5"],
            "--t-end 0.5: the max error is taken from t = 1 s on; give more than 1 s",
        ),
        (
            [&mapped[..], &["--param", "beta_e=5e8"]].concat(),
            "has no variable named `beta_e`; a system's variables are named by their component's path: servo.hydraulic.beta_e",
        ),
        (
            [&mapped[..], &["--param", "servo.hydraulic.beta_e=5e8 Pa"]].concat(),
            "servo.hydraulic.beta_e = `5e8 Pa`: not a Real (a plain number, in the unit the FMU declares for it)",
        ),
    ];
    for (args, expected) in cases {
        let text = refused(&args);
        assert!(text.contains(expected), "{args:?}:\n{text}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

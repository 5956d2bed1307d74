//! Plants this project did not write, built with pythonfmu (fmu-test/vendor_plants/), through
//! the `closed-loop` command line a user runs: identification through a mapping within 20 % of
//! the models' true J1/D1 equivalent, then the loop on the Figure 6 reference. And the own
//! nonlinear plant through an SSP mapping gives Section 5's run bit for bit.
//!
//! pythonfmu's FMUs embed CPython and expect libpython's symbols in the process, which a Rust
//! master does not have: the binary runs with the venv Python's libpython in LD_PRELOAD.
//! The controller FMU is the packed one (`cargo xtask fmu`; `cargo xtask test` packs first).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::number_after;

fn root() -> PathBuf {
    closed_loop::workspace_root()
}

fn python() -> PathBuf {
    root().join(".venv").join("bin").join("python")
}

/// libpython of the venv's interpreter (pythonfmu's FMUs need it loaded globally).
fn libpython() -> String {
    let out = Command::new(python())
        .args([
            "-c",
            "import sysconfig,os;print(os.path.join(sysconfig.get_config_var('LIBDIR'),sysconfig.get_config_var('INSTSONAME')))",
        ])
        .output()
        .expect("the venv's python (cargo xtask test sets it up)");
    let p = String::from_utf8(out.stdout).unwrap().trim().to_string();
    assert!(
        Path::new(&p).exists(),
        "libpython {p} not found: pythonfmu's FMUs need a shared libpython"
    );
    p
}

/// Builds one vendor plant with pythonfmu into the test's own directory (tests run in
/// parallel: none reads an FMU that another is writing).
fn build(script: &str, test: &str) -> PathBuf {
    let dir = closed_loop::target_dir().join("vendor-plants").join(test);
    std::fs::create_dir_all(&dir).unwrap();
    let src = root().join("fmu-test").join("vendor_plants");
    let status = Command::new(python())
        .args(["-m", "pythonfmu", "build", "-f"])
        .arg(src.join(script))
        .arg(src.join("bounded.py"))
        .arg("-d")
        .arg(&dir)
        .status()
        .expect("pythonfmu (fmu-test/requirements.txt)");
    assert!(status.success(), "pythonfmu build {script} failed");
    dir.join(script.replace(".py", ".fmu"))
}

/// Runs `closed-loop ARGS` with libpython preloaded; returns whether it succeeded and its
/// stdout and stderr.
fn closed_loop_status(args: &[&str]) -> (bool, String) {
    common::closed_loop_status(args, &[("LD_PRELOAD", libpython())])
}

fn closed_loop(args: &[&str]) -> String {
    let (ok, text) = closed_loop_status(args);
    assert!(ok, "closed-loop {args:?} failed:\n{text}");
    text
}

fn within(x: f64, truth: f64, rel: f64) -> bool {
    (x / truth - 1.0).abs() <= rel
}

/// identify, then loop with its controller.ssv; returns (identify's output, loop's output).
fn identify_and_loop(
    fmu: &Path,
    mapping: &[&str],
    amplitude: &str,
    name: &str,
) -> (String, String) {
    let out = closed_loop::target_dir().join("vendor-plants").join(name);
    let fmu = fmu.to_str().unwrap();
    let out_s = out.to_str().unwrap();
    let mut args = vec![
        "identify",
        "--plant",
        fmu,
        "--amplitude",
        amplitude,
        "--out",
        out_s,
    ];
    args.extend_from_slice(mapping);
    let id = closed_loop(&args);
    let ssv = out.join("controller.ssv");
    let ssv_s = ssv.to_str().unwrap();
    let mut args = vec![
        "loop",
        "--plant",
        fmu,
        "--controller-params",
        ssv_s,
        "--out",
        out_s,
        "--no-plots",
    ];
    args.extend_from_slice(mapping);
    let run = closed_loop(&args);
    (id, run)
}

/// The mappings, in the command-line form: coil current = 80 mA/V·u, theta = 2 rad/m·x.
const CYLINDER: [&str; 6] = [
    "--input",
    "i_coil:80",
    "--position",
    "rod_position:2",
    "--param",
    "x_start=0.05",
];
/// torque = 0.2 N.m/V·u, theta = π/180·angle, omega = π/30·speed.
const DRIVE: [&str; 6] = [
    "--input",
    "torque_cmd:0.2",
    "--position",
    "shaft_angle_deg:deg",
    "--velocity",
    "shaft_speed_rpm:rpm",
];

/// identify's recommendation within 20 % of the model's true J1, D1 equivalent, accepted.
fn assert_identified(id: &str, j1: f64, d1: f64) {
    assert!(within(number_after(id, "  J1         ="), j1, 0.2), "{id}");
    assert!(within(number_after(id, "  D1         ="), d1, 0.2), "{id}");
    assert!(id.contains("accepted"), "{id}");
}

/// The loop's demo metrics: Figure 6 tracked to a few hundredths of a degree, no warning.
fn assert_tracks(run: &str) {
    let max_error = number_after(run, "max error 1-25 s");
    assert!(max_error < 0.05, "max error {max_error} deg:\n{run}");
    assert!(number_after(run, "steady state") < 0.01, "{run}");
    assert!(!run.contains("WARNING"), "{run}");
}

#[test]
fn linear_cylinder_in_metres_with_dead_band_and_no_velocity() {
    let fmu = build("VendorCylinder.py", "cylinder");
    // m = 20 kg, K = 5 N/mA, c = 4000 N.s/m, 80 mA/V, 2 rad/m, dead band 120 mA.
    let (j1, d1, db) = (
        20.0 / (5.0 * 80.0 * 2.0),
        4000.0 / (5.0 * 80.0 * 2.0),
        120.0 / 80.0,
    );
    let (id, run) = identify_and_loop(&fmu, &CYLINDER, "4", "cylinder");
    assert_identified(&id, j1, d1);
    assert!(within(number_after(&id, "  u_db       ="), db, 0.2), "{id}");
    assert!(
        within(number_after(&id, "  u_max      ="), 10.0, 1e-9),
        "{id}"
    );
    assert!(id.contains("no velocity output"), "{id}");
    // Figure 6 (45 deg peak) on 2 rad/m: 0.39 m of stroke.
    assert_tracks(&run);
}

#[test]
fn electric_drive_torque_in_angle_in_degrees_speed_in_rpm() {
    let fmu = build("VendorDrive.py", "drive");
    // J = 0.01 kg.m2, b = 0.05 N.m.s/rad, 0.2 N.m/V.
    let (j1, d1) = (0.01 / 0.2, 0.05 / 0.2);
    let (id, run) = identify_and_loop(&fmu, &DRIVE, "1", "drive");
    assert_identified(&id, j1, d1);
    assert!(id.contains("not significant"), "no dead band: {id}");
    assert_tracks(&run);
}

#[test]
fn own_nonlinear_plant_through_an_ssp_mapping_is_section5_bit_for_bit() {
    let dir = closed_loop::target_dir().join("vendor-plants").join("own");
    std::fs::create_dir_all(&dir).unwrap();
    let plant = closed_loop::fmu_dir().join("hydraulic_servo.fmu");
    let ssd = dir.join("own.ssd");
    std::fs::write(
        &ssd,
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="own">
  <ssd:System name="loop">
    <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
      <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
        <ssv:Parameter name="plant.model"><ssv:Integer value="2"/></ssv:Parameter>
      </ssv:Parameters></ssv:ParameterSet>
    </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:Component name="controller" source="tsmcspo.fmu"/>
      <ssd:Component name="plant" source="{}"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="controller" startConnector="u" endElement="plant" endConnector="u"/>
      <ssd:Connection startElement="plant" startConnector="theta_meas" endElement="controller" endConnector="theta"/>
      <ssd:Connection startElement="plant" startConnector="omega" endElement="controller" endConnector="omega"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:Annotations><ssc:Annotation type="org.tsmcspo.mapping"><Truth connector="theta"/></ssc:Annotation></ssd:Annotations>
</ssd:SystemStructureDescription>
"#,
            plant.display()
        ),
    )
    .unwrap();
    let fmu = closed_loop::Fmu::load(&plant).unwrap();
    let theta_start = closed_loop::scenarios::start_value(&fmu, "theta_start").unwrap();
    let (j1, d1) = (3.0e-3, 8.0);
    let ssv = dir.join("section5.ssv");
    use closed_loop::Value::Real;
    closed_loop::mapping::write_ssv(
        &ssv,
        "section5",
        &[
            ("J1".into(), Real(j1)),
            ("D1".into(), Real(d1)),
            ("lambda_d".into(), Real(10.0)),
            ("u_max".into(), Real(10.0)),
            ("theta_d0".into(), Real(theta_start)),
        ],
    )
    .unwrap();
    let reference = dir.join("run.csv");
    closed_loop(&[
        "run",
        "--section",
        "5",
        "--law",
        "TSMCSPO",
        "--j1",
        "3.0e-3",
        "--d1",
        "8",
        "--out",
        reference.to_str().unwrap(),
    ]);
    closed_loop(&[
        "loop",
        "--ssd",
        ssd.to_str().unwrap(),
        "--controller-params",
        ssv.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--no-plots",
    ]);
    let a = std::fs::read_to_string(reference).unwrap();
    let b = std::fs::read_to_string(dir.join("loop.csv")).unwrap();
    assert!(a.lines().count() > 20000);
    assert!(a == b, "the mapped loop differs from Section 5's run");
}

/// Controller parameters (name, value) as `.ssv` text values, written to `path`.
fn write_params(path: &Path, params: &[(String, String)]) {
    let typed: Vec<(String, closed_loop::Value)> = params
        .iter()
        .map(|(n, v)| (n.clone(), closed_loop::Value::Real(v.parse().unwrap())))
        .collect();
    closed_loop::mapping::write_ssv(path, "test", &typed).unwrap();
}

#[test]
fn dead_band_compensation_is_what_makes_the_cylinder_track() {
    let fmu = build("VendorCylinder.py", "cylinder_db");
    let (_, with) = identify_and_loop(&fmu, &CYLINDER, "4", "cylinder_db");
    let dir = closed_loop::target_dir()
        .join("vendor-plants")
        .join("cylinder_db");
    let mut params = closed_loop::mapping::read_ssv(&dir.join("controller.ssv")).unwrap();
    params.retain(|(n, _)| n != "u_db");
    let ssv = dir.join("no_compensation.ssv");
    write_params(&ssv, &params);
    let fmu_s = fmu.to_str().unwrap();
    let mut args = vec![
        "loop",
        "--plant",
        fmu_s,
        "--controller-params",
        ssv.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--no-plots",
    ];
    args.extend_from_slice(&CYLINDER);
    let without = closed_loop(&args);
    let (e_with, e_without) = (
        number_after(&with, "max error 1-25 s"),
        number_after(&without, "max error 1-25 s"),
    );
    assert!(
        e_without > 5.0 * e_with,
        "with u_db {e_with} deg, without {e_without} deg"
    );
}

#[test]
fn a_controller_far_from_its_plant_warns_instead_of_failing_silently() {
    let fmu = build("VendorDrive.py", "drive_defaults");
    let dir = closed_loop::target_dir()
        .join("vendor-plants")
        .join("drive_defaults");
    std::fs::create_dir_all(&dir).unwrap();
    // The controller's defaults (the paper's rig, J1 = 3.47, D1 = 45.35) on a 0.05/0.25 drive.
    let ssv = dir.join("defaults.ssv");
    write_params(&ssv, &[("u_max".into(), "10".into())]);
    let out = closed_loop(&[
        "loop",
        "--plant",
        fmu.to_str().unwrap(),
        "--input",
        "torque_cmd:0.2",
        "--position",
        "shaft_angle_deg:deg",
        "--velocity",
        "shaft_speed_rpm:rpm",
        "--controller-params",
        ssv.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--no-plots",
    ]);
    assert!(
        out.contains("fmu: u has been at +-u_max for more than 1 s of samples"),
        "the controller FMU's warning: {out}"
    );
    assert!(
        out.contains("WARNING: the command u sat at +-u_max"),
        "{out}"
    );
    assert!(number_after(&out, "max error 1-25 s") > 10.0, "{out}");
}

#[test]
fn a_reference_from_a_csv_drives_the_loop() {
    let fmu = build("VendorDrive.py", "drive_csv");
    let dir = closed_loop::target_dir()
        .join("vendor-plants")
        .join("drive_csv");
    // From the drive's start angle (10 deg), a slow sine of 0.3 rad; theta_ref only: the
    // master differentiates it.
    let theta0 = 10f64.to_radians();
    let mut csv = String::from("t,theta_ref\n");
    for k in 0..=2000 {
        let t = k as f64 * 0.01;
        csv.push_str(&format!("{t},{}\n", theta0 + 0.3 * (0.5 * t).sin()));
    }
    std::fs::create_dir_all(&dir).unwrap();
    let reference = dir.join("reference.csv");
    std::fs::write(&reference, csv).unwrap();
    let fmu_s = fmu.to_str().unwrap();
    let mut args = vec![
        "loop",
        "--plant",
        fmu_s,
        "--reference-csv",
        reference.to_str().unwrap(),
        "--t-end",
        "20",
        "--out",
        dir.to_str().unwrap(),
        "--no-plots",
    ];
    args.extend_from_slice(&DRIVE);
    let run = closed_loop(&args);
    assert!(run.contains("reference: "), "{run}");
    // The controller's theta_d is the CSV's reference at each t.
    let out = std::fs::read_to_string(dir.join("loop.csv")).unwrap();
    let row: Vec<f64> = out
        .lines()
        .nth(1 + 5000)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((row[0] - 10.0).abs() < 1e-9);
    assert!(
        (row[1] - (theta0 + 0.3 * 5f64.sin())).abs() < 1e-4,
        "{row:?}"
    );
    assert!((row[3] - row[1]).abs() < 1e-3, "tracking: {row:?}");
    assert!(!run.contains("WARNING"), "{run}");
}

#[test]
fn identification_refuses_with_the_reason_when_it_cannot_be_trusted() {
    let fmu = build("VendorCylinder.py", "cylinder_refused");
    let fmu = fmu.to_str().unwrap();
    let identify = |amplitude: &str| {
        let mut args = vec!["identify", "--plant", fmu, "--amplitude", amplitude];
        args.extend_from_slice(&CYLINDER);
        closed_loop_status(&args)
    };
    // Inside the 1.5 V dead band nothing moves.
    let (ok, text) = identify("1");
    assert!(!ok, "{text}");
    assert!(
        text.contains("refused") && text.contains("did not move"),
        "{text}"
    );
    // Just outside it the steps at +-A barely move: the dead band is as wide as the excitation.
    let (ok, text) = identify("1.7");
    assert!(!ok, "{text}");
    assert!(
        text.contains("REFUSED") && text.contains("raise --amplitude"),
        "{text}"
    );
}

#[test]
fn mistyped_flags_are_errors_with_a_suggestion() {
    let out = Command::new(env!("CARGO_BIN_EXE_closed-loop"))
        .args(["identify", "--plnat", "x.fmu"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("--plant"), "{err}");
}

/// Builds a vendor system of fmu-test/vendor_plants (`build.py`: the folder with its FMUs and
/// the .ssp archive) into the test's own directory; returns (folder, archive).
fn build_system(name: &str, test: &str) -> (PathBuf, PathBuf) {
    let dir = closed_loop::target_dir().join("vendor-plants").join(test);
    std::fs::create_dir_all(&dir).unwrap();
    let status = Command::new(python())
        .current_dir(root().join("fmu-test").join("vendor_plants"))
        .args([
            "-c",
            "import sys, build; build.build_system(sys.argv[1], sys.argv[2])",
            name,
        ])
        .arg(&dir)
        .status()
        .expect("pythonfmu (fmu-test/requirements.txt)");
    assert!(status.success(), "building the system {name} failed");
    (dir.join(name), dir.join(format!("{name}.ssp")))
}

/// The motor as an electrical and a mechanical FMU: identify through the system recovers the
/// analytic J1 = J·R/k_m = 0.2 V·s²/rad and D1 = b·R/k_m + k_m = 0.54 V·s/rad
/// (fmu-test/vendor_plants/README.md; the armature's L/R = 1 ms is neglected) within 5 %, because
/// the ModelStructure orders the pair without an algebraic loop; the loop then tracks Figure 6.
#[test]
fn a_motor_of_two_fmus_identifies_within_five_percent_and_tracks() {
    let (folder, archive) = build_system("motor", "motor-system");
    let mapping = [
        "--input",
        "voltage",
        "--position",
        "angle",
        "--velocity",
        "speed",
    ];
    let (id, run) = identify_and_loop(&folder, &mapping, "1", "motor-system");
    assert!(
        id.contains("stepped Gauss-Seidel in the order electrical, mechanical"),
        "{id}"
    );
    assert!(
        id.contains("so this is no algebraic loop") && !id.contains("algebraic loop (outputs"),
        "{id}"
    );
    let (j1, d1) = (
        number_after(&id, "  J1         ="),
        number_after(&id, "  D1         ="),
    );
    assert!(within(j1, 0.2, 0.05), "J1 = {j1}:\n{id}");
    assert!(within(d1, 0.54, 0.05), "D1 = {d1}:\n{id}");
    assert!(id.contains("accepted"), "{id}");
    assert_tracks(&run);
    // The .ssp archive is the same system: the same identification.
    let from_archive = closed_loop(&[
        "identify",
        "--plant",
        archive.to_str().unwrap(),
        "--input",
        "voltage",
        "--position",
        "angle",
        "--velocity",
        "speed",
    ]);
    assert_eq!(
        number_after(&from_archive, "  J1         ="),
        j1,
        "{from_archive}"
    );
}

/// The valve amplifier FMU (`cargo xtask fmu` packs it).
fn amplifier_fmu() -> String {
    let amplifier = closed_loop::fmu_dir().join("valve_amplifier.fmu");
    assert!(
        amplifier.exists(),
        "{} (cargo xtask fmu)",
        amplifier.display()
    );
    amplifier.to_str().unwrap().to_string()
}

/// The valve_cylinder bench's mapping through the amplifier: the command to the amplifier,
/// its currents to the axis' coils, the position in mm and the velocity in m/s on the bench,
/// the components at 1 ms under the controller's 2 ms.
fn bench_mapping(amplifier: &str) -> [&str; 10] {
    [
        "--amplifier",
        amplifier,
        "--coils",
        "axis.coil_a,axis.coil_b",
        "--position",
        "position:0.002",
        "--velocity",
        "velocity:2",
        "--substeps",
        "2",
    ]
}

/// The bench of fmu-test/vendor_plants/valve_cylinder (a two-coil valve and a cylinder with
/// load, pythonfmu FMUs, in a nested system with a coil stimulus), driven through the valve
/// amplifier FMU (target/fmu/valve_amplifier.fmu, 80 mA/V) that replaces the stimulus:
/// identify recovers the analytic linearisation J1 = 0.78125 V·s²/rad, D1 = 15.625 V·s/rad
/// (fmu-test/vendor_plants/README.md: 80 mA/V, 2 rad/m) within 5 %, and the loop tracks
/// Figure 6 with a max error at most twice that of the same axis as one FMU
/// (ValveCylinderAxis in a system of one component, the same amplifier). The components step
/// at 1 ms (--substeps 2) under the controller's 2 ms: at 2 ms the flow held over a step adds
/// about 4 % to the identified lag (note: vendor.md).
#[test]
fn the_valve_and_cylinder_bench_through_the_amplifier_identifies_and_tracks() {
    let amplifier = amplifier_fmu();
    let amplifier = amplifier.as_str();
    let (bench, _) = build_system("valve_cylinder", "valve-cylinder-bench");
    let single = closed_loop::target_dir()
        .join("vendor-plants")
        .join("valve-cylinder-single");
    std::fs::create_dir_all(single.join("resources")).unwrap();
    std::fs::copy(
        root().join("fmu-test/systems/valve_cylinder_axis/SystemStructure.ssd"),
        single.join("SystemStructure.ssd"),
    )
    .unwrap();
    let status = Command::new(python())
        .current_dir(root().join("fmu-test").join("vendor_plants"))
        .args([
            "-c",
            "import sys, build; build.build_fmu('ValveCylinderAxis.py', sys.argv[1])",
        ])
        .arg(single.join("resources"))
        .status()
        .unwrap();
    assert!(status.success(), "building ValveCylinderAxis failed");
    let (id, run) = identify_and_loop(
        &bench,
        &bench_mapping(amplifier),
        "1",
        "valve-cylinder-bench",
    );
    for said in [
        "axis.coil_a: the connection from stimulus.i_a into it is replaced by amplifier.i_a",
        "amplifier.i_a -> axis.coil_a: unit conversion A -> mA (mA = 1000 * A + 0)",
        "u_max through the amplifier: its current saturates at i_max = 0.8 A",
        "  u_max      = 10.000000 V (through the amplifier: where its current stops growing)",
        "unit conversion m -> mm",
        "is written end to start: read as axis.v -> velocity of the top system",
        "axis.cylinder steps before the component(s) its input(s) q_a, q_b come from",
        "2 component step(s) per step of the master",
    ] {
        assert!(id.contains(said), "`{said}` not in:\n{id}");
    }
    let (j1, d1) = (
        number_after(&id, "  J1         ="),
        number_after(&id, "  D1         ="),
    );
    assert!(within(j1, 0.78125, 0.05), "J1 = {j1}:\n{id}");
    assert!(within(d1, 15.625, 0.05), "D1 = {d1}:\n{id}");
    let single_mapping = [
        "--amplifier",
        amplifier,
        "--coils",
        "axis.i_a,axis.i_b",
        "--position",
        "axis.x:2",
        "--velocity",
        "axis.v:2",
    ];
    let (_, alone) = identify_and_loop(&single, &single_mapping, "1", "valve-cylinder-single");
    let (coupled, one) = (
        number_after(&run, "max error 1-25 s"),
        number_after(&alone, "max error 1-25 s"),
    );
    assert!(
        one > 0.0 && coupled <= 2.0 * one,
        "max error {coupled} deg coupled, {one} deg as one FMU:\n{run}\n{alone}"
    );
    assert_tracks(&run);
}

/// The bench bound with `cylinder_in_other_units.ssv` (the load in g, kN.s/m and mm, each unit
/// defined in the set; the cylinder's FMU declares kg, N.s/m and m) instead of `cylinder.ssv`
/// (the FMU's units): the master converts the values, says so, and identifies the same plant
/// to the last digit (the conversions are exact in binary: 100000 * 0.001 = 100, ...).
#[test]
fn parameter_values_in_other_units_are_converted_to_the_fmus_and_identify_the_same_plant() {
    let amplifier = amplifier_fmu();
    let (bench, _) = build_system("valve_cylinder", "valve-cylinder-units");
    let ssd = std::fs::read_to_string(bench.join("SystemStructure.ssd")).unwrap();
    let binding = "resources/cylinder.ssv";
    assert!(ssd.contains(binding));
    let other = bench.join("other_units.ssd");
    let other_ssd = ssd.replacen(binding, "resources/cylinder_in_other_units.ssv", 1);
    std::fs::write(&other, other_ssd).unwrap();
    let identify = |plant: &Path, out: &str| {
        let out = closed_loop::target_dir().join("vendor-plants").join(out);
        let mut args = vec!["identify", "--plant", plant.to_str().unwrap()];
        args.extend(bench_mapping(&amplifier));
        args.extend(["--amplitude", "1", "--out", out.to_str().unwrap()]);
        let text = closed_loop(&args);
        let ssv = std::fs::read_to_string(out.join("controller.ssv")).unwrap();
        (text, ssv)
    };
    let (as_declared, declared_ssv) = identify(&bench, "units-as-declared");
    let (converted, converted_ssv) = identify(&other, "units-converted");
    for said in [
        "parameter axis.cylinder.mass = 100000 g: unit conversion g -> kg, the FMU's unit (kg = 0.001 * g + 0): set to 100 kg",
        "parameter axis.cylinder.damping = 0.4 kN.s/m: unit conversion kN.s/m -> N.s/m",
        "parameter axis.cylinder.x_start = 50 mm: unit conversion mm -> m",
    ] {
        assert!(converted.contains(said), "`{said}` not in:\n{converted}");
    }
    assert!(!as_declared.contains("parameter axis."), "{as_declared}");
    assert!(converted_ssv.contains("name=\"J1\""), "{converted_ssv}");
    assert_eq!(converted_ssv, declared_ssv);
    for key in ["  J1         =", "  D1         =", "  D1_retract ="] {
        assert_eq!(
            number_after(&converted, key),
            number_after(&as_declared, key),
            "{key}"
        );
    }
}

/// A vendor FMU that fails in fmi2Instantiate and logs it with NULL pointers (pythonfmu's
/// exporter, when its Python class cannot be imported) is an error naming the FMU and the FMU's
/// own message, not a crash of the master.
#[test]
fn an_fmu_failing_to_instantiate_is_an_error_with_its_message_not_a_crash() {
    let dir = closed_loop::target_dir()
        .join("vendor-plants")
        .join("missing-module");
    std::fs::create_dir_all(&dir).unwrap();
    // Without bounded.py, which VendorCylinder.py imports.
    let status = Command::new(python())
        .args(["-m", "pythonfmu", "build", "-f"])
        .arg(root().join("fmu-test/vendor_plants/VendorCylinder.py"))
        .arg("-d")
        .arg(&dir)
        .status()
        .unwrap();
    assert!(status.success(), "pythonfmu build failed");
    let out = Command::new(env!("CARGO_BIN_EXE_closed-loop"))
        .env("LD_PRELOAD", libpython())
        .args(["identify", "--plant"])
        .arg(dir.join("VendorCylinder.fmu"))
        .args(["--input", "i_coil:80", "--position", "rod_position:2"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{:?}:\n{text}", out.status);
    assert!(
        text.contains("No module named 'bounded'") && text.contains("fmi2Instantiate of"),
        "{text}"
    );
}

/// The folder of one test's outputs under target/vendor-plants.
fn test_dir(parts: &[&str]) -> PathBuf {
    parts
        .iter()
        .fold(closed_loop::target_dir().join("vendor-plants"), |d, p| {
            d.join(p)
        })
}

/// The value of parameter `name` in the .ssv at `path`.
fn ssv_value(path: &Path, name: &str) -> f64 {
    let params = closed_loop::mapping::read_ssv(path).unwrap();
    let (_, value) = params
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no {name} in {params:?}"));
    value.parse().unwrap()
}

/// The mapping of the loaded_motor bench: the command into the system under test's open `U`,
/// its angle and speed.
const LOADED_MOTOR: [&str; 6] = [
    "--input",
    "SuT.U",
    "--position",
    "SuT.phiB",
    "--velocity",
    "SuT.wB",
];

/// The drive under a constant load (fmu-test/vendor_plants/loaded_motor: 3 N.m on a motor that
/// needs u = R*tau/k_m = 12 V to hold it, half its +-24 V; J1 = 0.02, D1 = 0.54): identify without
/// an --offset finds the holding command, identifies around it, and recommends Γ from the load,
/// Ψ/J1 = 12 V / 0.02 = 600 rad/s² (Assumption 1), instead of the default 1. Around 0 V every
/// step turns the motor backwards: identify refused this plant before.
#[test]
fn a_drive_under_a_constant_load_is_identified_around_the_holding_command_it_finds() {
    let (folder, _) = build_system("loaded_motor", "loaded-motor");
    let out = test_dir(&["loaded-motor", "identified"]);
    let mut args = vec![
        "identify",
        "--plant",
        folder.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(&LOADED_MOTOR);
    let id = closed_loop(&args);
    let hold = number_after(&id, "the plant needs about");
    assert!(within(hold, 12.0, 0.01), "holding command {hold}:\n{id}");
    let (j1, d1) = (
        number_after(&id, "  J1         ="),
        number_after(&id, "  D1         ="),
    );
    assert!(within(j1, 0.02, 0.05), "J1 = {j1}:\n{id}");
    assert!(within(d1, 0.54, 0.05), "D1 = {d1}:\n{id}");
    assert!(
        within(number_after(&id, "D1_retract ="), 0.54, 0.05),
        "{id}"
    );
    let gamma = number_after(&id, "  gamma      =");
    assert!(within(gamma, 600.0, 0.1), "gamma = {gamma}:\n{id}");
    assert!(id.contains("accepted"), "{id}");
    let written = ssv_value(&out.join("controller.ssv"), "gamma");
    assert!(
        within(written, gamma, 1e-6),
        "{written} written, {gamma} printed"
    );
    // That Γ's switching gain Γ·R_max·3λd ≈ 2,200 rad/s² needs a boundary layer of about
    // 4.4 rad/s at Ts = 2 ms to hold ŝ between samples: Section 5's 0.2 chatters at ±u_max.
    let eps_c = number_after(&id, "  eps_c      =");
    assert!((3.0..6.0).contains(&eps_c), "eps_c = {eps_c}:\n{id}");
    let written = ssv_value(&out.join("controller.ssv"), "eps_c");
    assert!(
        within(written, eps_c, 1e-6),
        "{written} written, {eps_c} printed"
    );
}

/// Steps of +-2 x 7 V around the 12 V the loaded drive needs would leave its +-24 V: refused,
/// naming the holding command and the flag that takes it.
#[test]
fn a_holding_command_beyond_the_range_of_the_steps_is_refused_naming_it() {
    let (folder, _) = build_system("loaded_motor", "loaded-motor-refused");
    let mut args = vec![
        "identify",
        "--plant",
        folder.to_str().unwrap(),
        "--amplitude",
        "7",
    ];
    args.extend_from_slice(&LOADED_MOTOR);
    let (ok, text) = closed_loop_status(&args);
    assert!(!ok, "{text}");
    assert!(
        text.contains("refused") && text.contains("run with --offset"),
        "{text}"
    );
    let hold = number_after(&text, "the plant needs about");
    assert!(within(hold, 12.0, 0.01), "{text}");
}

/// identify --step 0.001 recommends the controller for that sample period: Ts = 0.001 in
/// controller.ssv (it wrote the default 0.002), and λd within eq. 17 for it.
#[test]
fn the_controllers_sample_period_follows_identifys_step() {
    let fmu = build("VendorDrive.py", "drive_step");
    let out = test_dir(&["drive_step"]);
    let mut args = vec![
        "identify",
        "--plant",
        fmu.to_str().unwrap(),
        "--step",
        "0.001",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(&DRIVE);
    let id = closed_loop(&args);
    assert!(id.contains("for Ts = 0.001 s"), "{id}");
    let value = |name: &str| ssv_value(&out.join("controller.ssv"), name);
    assert_eq!(value("Ts"), 0.001);
    assert!(value("lambda_d") * 0.001 <= 1.0 / 15.0);
    // The drive carries no load: Γ stays the default, and so does Section 5's boundary layer.
    assert_eq!(value("gamma"), 1.0);
    assert_eq!(value("eps_c"), 0.2);
}

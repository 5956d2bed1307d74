//! What the XML promises, the FMU accepts; what the FMU accepts, it can compute. Read from the
//! packed FMUs' own modelDescription.xml (FMI 2.0 and FMI 3.0), for every FMU:
//! - every declared `min` and `max` of a parameter or input is accepted by the set function, and
//!   the next representable value beyond it is refused;
//! - every parameter at each end of its range (the declared bound, or ±1e300 where the XML
//!   declares none), the others at their start values, initializes and steps with fmi2OK and
//!   finite outputs, or is refused at initialization with a message that names the range;
//! - every declared bound of a parameter is reachable: initialization accepts it alone, or with
//!   one other parameter at one of its own bounds (a relation such as d_rod < d_bore may need
//!   that one).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use devtools::paths::PACKED_FMUS as FMUS;
use fmi::fmi2::binding;
use fmi_test_support::fmi2::Raw;
use fmi_test_support::fmi3::Raw3;
use std::io::Read;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Real,
    Integer,
}

/// One settable variable of a modelDescription.xml with at least one declared bound.
#[derive(Clone, Debug)]
struct Declared {
    name: String,
    kind: Kind,
    causality: String,
    min: Option<f64>,
    max: Option<f64>,
}

/// The value of `name="..."` in the start tag `tag` (its attributes, the element name split
/// off or not), if present.
fn attr(tag: &str, name: &str) -> Option<String> {
    let tag = format!(" {tag}");
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    tag[at..].split('"').next().map(str::to_string)
}

/// `s` up to the end of the tag it starts in: the first `>` outside quotes (descriptions may hold
/// a `>`).
fn tag_end(s: &str) -> &str {
    let mut quoted = false;
    for (i, ch) in s.char_indices() {
        match ch {
            '"' => quoted = !quoted,
            '>' if !quoted => return &s[..i],
            _ => {}
        }
    }
    s
}

fn number(tag: &str, name: &str) -> Option<f64> {
    attr(tag, name).map(|s| s.parse().unwrap_or_else(|_| panic!("{name}={s} in {tag}")))
}

fn fmi2_xml(name: &str) -> String {
    let archive = std::fs::File::open(devtools::paths::packed_fmu(name)).unwrap();
    let mut zip = zip::ZipArchive::new(archive).unwrap();
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    xml
}

/// FMI 2.0: `<ScalarVariable ...>` with its type element `<Real .../>` (or Integer).
fn fmi2_declared(xml: &str) -> Vec<Declared> {
    let mut out = Vec::new();
    for block in xml.split("<ScalarVariable ").skip(1) {
        let block = block.split("</ScalarVariable>").next().unwrap();
        let head = tag_end(block);
        let body = &block[head.len()..];
        let (kind, type_tag) = if let Some(t) = body.split("<Real").nth(1) {
            (Kind::Real, tag_end(t))
        } else if let Some(t) = body.split("<Integer").nth(1) {
            (Kind::Integer, tag_end(t))
        } else {
            continue;
        };
        let d = Declared {
            name: attr(head, "name").unwrap(),
            kind,
            causality: attr(head, "causality").unwrap_or_default(),
            min: number(type_tag, "min"),
            max: number(type_tag, "max"),
        };
        out.push(d);
    }
    out
}

/// FMI 3.0: `<Float64 .../>`, `<Int32 .../>` in ModelVariables.
fn fmi3_declared(xml: &str) -> Vec<Declared> {
    let variables = xml.split("<ModelVariables>").nth(1).unwrap();
    let variables = variables.split("</ModelVariables>").next().unwrap();
    let mut out = Vec::new();
    for (element, kind) in [("<Float64 ", Kind::Real), ("<Int32 ", Kind::Integer)] {
        for tag in variables.split(element).skip(1) {
            let tag = tag_end(tag);
            out.push(Declared {
                name: attr(tag, "name").unwrap(),
                kind,
                causality: attr(tag, "causality").unwrap_or_default(),
                min: number(tag, "min"),
                max: number(tag, "max"),
            });
        }
    }
    out
}

fn settable_with_bounds(all: Vec<Declared>) -> Vec<Declared> {
    all.into_iter()
        .filter(|d| matches!(d.causality.as_str(), "parameter" | "input"))
        .filter(|d| d.min.is_some() || d.max.is_some())
        .collect()
}

/// The next f64 above `x` (finite `x`).
fn next_up(x: f64) -> f64 {
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let bits = x.to_bits();
    f64::from_bits(if x > 0.0 { bits + 1 } else { bits - 1 })
}

fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// (value, accepted?) for each bound of `d`: the bound itself, and the next value beyond.
fn boundary_probes(d: &Declared) -> Vec<(f64, bool)> {
    let mut probes = Vec::new();
    match d.kind {
        Kind::Real => {
            if let Some(min) = d.min {
                probes.push((min, true));
                probes.push((next_down(min), false));
            }
            if let Some(max) = d.max {
                probes.push((max, true));
                probes.push((next_up(max), false));
            }
        }
        Kind::Integer => {
            if let Some(min) = d.min {
                probes.push((min, true));
                if min > f64::from(i32::MIN) {
                    probes.push((min - 1.0, false));
                }
            }
            if let Some(max) = d.max {
                probes.push((max, true));
                if max < f64::from(i32::MAX) {
                    probes.push((max + 1.0, false));
                }
            }
        }
    }
    probes
}

const FMI2_OK: i32 = binding::fmi2Status_fmi2OK as i32;

fn fmi2_set(raw: &Raw, c: binding::fmi2Component, d: &Declared, x: f64) -> i32 {
    let vr = [raw.vr(&d.name)];
    unsafe {
        match d.kind {
            Kind::Real => raw.lib.fmi2SetReal(c, vr.as_ptr(), 1, &x) as i32,
            Kind::Integer => {
                let i = x as i32;
                raw.lib.fmi2SetInteger(c, vr.as_ptr(), 1, &i) as i32
            }
        }
    }
}

/// Sets every declared bound of every FMU and the next value beyond it, each in a fresh
/// instance: `set(fmu, variable, value)` returns whether the set returned OK and what was logged.
fn every_bound_is_accepted_and_the_next_value_refused(
    declared: impl Fn(&str) -> Vec<Declared>,
    set: impl Fn(&str, &Declared, f64) -> (bool, Vec<(i32, String, String)>),
) {
    let mut failures = Vec::new();
    let mut checked = 0;
    for fmu in FMUS {
        for d in settable_with_bounds(declared(fmu)) {
            for (x, accepted) in boundary_probes(&d) {
                let (ok, log) = set(fmu, &d, x);
                checked += 1;
                if ok != accepted {
                    let bound = if accepted {
                        "declared"
                    } else {
                        "beyond the bound"
                    };
                    failures.push(format!("{fmu}: {} = {x:e} ({bound}): {log:?}", d.name));
                }
            }
        }
    }
    assert!(checked > 60, "only {checked} bounds found in the XML");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn fmi2_every_declared_bound_is_accepted_and_the_next_value_refused() {
    let raws: Vec<Raw> = FMUS
        .iter()
        .map(|fmu| Raw::load(&devtools::paths::packed_fmu(fmu)))
        .collect();
    let raw = |fmu: &str| &raws[FMUS.iter().position(|f| *f == fmu).unwrap()];
    every_bound_is_accepted_and_the_next_value_refused(
        |fmu| fmi2_declared(&fmi2_xml(fmu)),
        |fmu, d, x| {
            let raw = raw(fmu);
            let c = raw.instantiate_logging(true);
            let status = fmi2_set(raw, c, d, x);
            unsafe { raw.lib.fmi2FreeInstance(c) };
            (status == FMI2_OK, raw.captured.take())
        },
    );
}

#[test]
fn fmi3_every_declared_bound_is_accepted_and_the_next_value_refused() {
    let raws: Vec<Raw3> = FMUS
        .iter()
        .map(|fmu| Raw3::load(&devtools::paths::packed_fmu3(fmu)))
        .collect();
    let raw = |fmu: &str| &raws[FMUS.iter().position(|f| *f == fmu).unwrap()];
    every_bound_is_accepted_and_the_next_value_refused(
        |fmu| fmi3_declared(&raw(fmu).xml),
        |fmu, d, x| {
            let raw = raw(fmu);
            let c = raw.instantiate();
            let vr = [raw.vr(&d.name)];
            let status = unsafe {
                match d.kind {
                    Kind::Real => raw.lib.fmi3SetFloat64(c, vr.as_ptr(), 1, &x, 1),
                    Kind::Integer => raw.lib.fmi3SetInt32(c, vr.as_ptr(), 1, &(x as i32), 1),
                }
            };
            unsafe { raw.lib.fmi3FreeInstance(c) };
            (status == fmi_test_support::fmi3::OK, raw.captured.take())
        },
    );
}

/// Communication steps of 2 ms each probe runs: the valve fully open one way, then the other.
const STEPS: usize = 100;

/// The configurations each probe runs in: every control law with both switching functions
/// (controller), both plant models (plant), the one configuration of the others.
fn configurations(fmu: &str) -> Vec<Vec<(&'static str, i32)>> {
    match fmu {
        "valve_amplifier" | "hydraulic_servo_valve" | "hydraulic_servo_cylinder" => vec![vec![]],
        "tsmcspo" => (1..=4)
            .flat_map(|law| {
                (1..=2)
                    .map(move |sw| vec![("controller", law), ("switching", sw), ("reference", 1)])
            })
            .collect(),
        _ => vec![vec![("model", 1)], vec![("model", 2)]],
    }
}

/// One run of `fmu` with parameter `d` at `x`: None if it computed (every step fmi2OK, every
/// real output finite) or was refused at initialization with a range message, else what failed.
fn run_at(raw: &Raw, fmu: &str, d: &Declared, x: f64, config: &[(&str, i32)]) -> Option<String> {
    let outputs: Vec<u32> = fmi2_declared(&fmi2_xml_cached(fmu))
        .iter()
        .filter(|v| v.kind == Kind::Real && v.causality == "output")
        .map(|v| raw.vr(&v.name))
        .collect();
    let lib = &raw.lib;
    let c = raw.instantiate_logging(true);
    let what = format!("{fmu} {} = {x:e} with {config:?}", d.name);
    let result = unsafe {
        (|| {
            for (name, value) in config {
                let vr = raw.vr(name);
                assert_eq!(lib.fmi2SetInteger(c, &vr, 1, value) as i32, FMI2_OK);
            }
            let status = fmi2_set(raw, c, d, x);
            if status != FMI2_OK {
                return Some(format!("{what}: the set returned {status}"));
            }
            assert_eq!(
                lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) as i32,
                FMI2_OK
            );
            assert_eq!(lib.fmi2EnterInitializationMode(c) as i32, FMI2_OK);
            let status = lib.fmi2ExitInitializationMode(c) as i32;
            if status != FMI2_OK {
                let log = raw.captured.take();
                let refused = status == binding::fmi2Status_fmi2Error as i32
                    && log.iter().any(|(_, _, m)| m.contains("out of range"));
                return (!refused)
                    .then(|| format!("{what}: initialization returned {status}: {log:?}"));
            }
            let h = 0.002;
            let mut y = vec![0.0; outputs.len()];
            for k in 0..STEPS {
                let t = k as f64 * h;
                let commanded = matches!(
                    fmu,
                    "hydraulic_servo" | "valve_amplifier" | "hydraulic_servo_valve"
                );
                if commanded && d.name != "u" {
                    let u = if k < STEPS / 2 { 10.0 } else { -10.0 };
                    let vr = raw.vr("u");
                    lib.fmi2SetReal(c, &vr, 1, &u);
                }
                let status = lib.fmi2DoStep(c, t, h, 1) as i32;
                if status != FMI2_OK {
                    return Some(format!(
                        "{what}: fmi2DoStep at t = {t} returned {status}: {:?}",
                        raw.captured.take()
                    ));
                }
                lib.fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr());
                if let Some(i) = y.iter().position(|v| !v.is_finite()) {
                    return Some(format!("{what}: at t = {} output #{i} is {}", t + h, y[i]));
                }
            }
            None
        })()
    };
    unsafe { lib.fmi2FreeInstance(c) };
    raw.captured.take();
    result
}

fn fmi2_xml_cached(fmu: &str) -> String {
    use std::collections::HashMap;
    use std::sync::Mutex;
    static CACHE: Mutex<Option<HashMap<String, String>>> = Mutex::new(None);
    let mut cache = CACHE.lock().unwrap();
    cache
        .get_or_insert_with(HashMap::new)
        .entry(fmu.to_string())
        .or_insert_with(|| fmi2_xml(fmu))
        .clone()
}

#[test]
fn every_parameter_and_input_computes_at_both_ends_of_its_range() {
    let mut failures = Vec::new();
    let mut runs = 0;
    for fmu in FMUS {
        let raw = Raw::load(&devtools::paths::packed_fmu(fmu));
        let settable: Vec<Declared> = fmi2_declared(&fmi2_xml_cached(fmu))
            .into_iter()
            .filter(|d| d.kind == Kind::Real)
            .filter(|d| matches!(d.causality.as_str(), "parameter" | "input"))
            .collect();
        // The controller, the plant and its cylinder have dozens; the amplifier its command and 7
        // parameters, the plant's valve its 3 inputs and 8 parameters.
        let least = match fmu {
            "valve_amplifier" => 8,
            "hydraulic_servo_valve" => 11,
            _ => 21,
        };
        assert!(
            settable.len() >= least,
            "{fmu}: {} real parameters and inputs",
            settable.len()
        );
        for d in &settable {
            for x in [d.min.unwrap_or(-1e300), d.max.unwrap_or(1e300)] {
                for config in configurations(fmu) {
                    runs += 1;
                    if let Some(failure) = run_at(&raw, fmu, d, x, &config) {
                        failures.push(failure);
                        break;
                    }
                }
            }
        }
    }
    assert!(runs > 500, "only {runs} runs");
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// ExitInitializationMode's status with `settings` (each variable at a value) set in a fresh
/// instance; None where a set was refused.
fn initialization_status(raw: &Raw, settings: &[(&Declared, f64)]) -> Option<i32> {
    let c = raw.instantiate_logging(false);
    let status = unsafe {
        if settings
            .iter()
            .any(|(d, x)| fmi2_set(raw, c, d, *x) != FMI2_OK)
        {
            None
        } else {
            assert_eq!(
                raw.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) as i32,
                FMI2_OK
            );
            assert_eq!(raw.lib.fmi2EnterInitializationMode(c) as i32, FMI2_OK);
            Some(raw.lib.fmi2ExitInitializationMode(c) as i32)
        }
    };
    unsafe { raw.lib.fmi2FreeInstance(c) };
    raw.captured.take();
    status
}

/// The declared bounds of `d`.
fn bounds(d: &Declared) -> impl Iterator<Item = f64> {
    d.min.into_iter().chain(d.max)
}

#[test]
fn every_declared_bound_of_a_parameter_initializes_alone_or_beside_one_other_bound() {
    let accepted = |status: Option<i32>| {
        status.is_some_and(|s| s == FMI2_OK || s == binding::fmi2Status_fmi2Warning as i32)
    };
    let mut unreachable = Vec::new();
    for fmu in FMUS {
        let raw = Raw::load(&devtools::paths::packed_fmu(fmu));
        let parameters: Vec<Declared> = settable_with_bounds(fmi2_declared(&fmi2_xml(fmu)))
            .into_iter()
            .filter(|d| d.causality == "parameter")
            .collect();
        let mut walked = 0;
        for d in &parameters {
            for x in bounds(d) {
                walked += 1;
                let reached = accepted(initialization_status(&raw, &[(d, x)]))
                    || parameters.iter().filter(|o| o.name != d.name).any(|o| {
                        bounds(o).any(|y| accepted(initialization_status(&raw, &[(d, x), (o, y)])))
                    });
                if !reached {
                    unreachable.push(format!("{fmu}: {} = {x:e}", d.name));
                }
            }
        }
        println!(
            "{fmu}: {walked} declared bounds of {} parameters walked",
            parameters.len()
        );
        assert!(
            walked >= parameters.len() && walked > 0,
            "{fmu}: {walked} bounds"
        );
    }
    assert!(
        unreachable.is_empty(),
        "declared bounds that initialization refuses alone and beside every other bound:\n{}",
        unreachable.join("\n")
    );
}

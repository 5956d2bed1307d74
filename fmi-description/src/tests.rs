#![allow(clippy::unwrap_used, clippy::panic)]
use super::*;
use std::collections::HashSet;
use std::path::PathBuf;

/// Descriptions written the way exporters write them (`accepted/`), and ones the FMI XSDs
/// refuse, each with the line and the reason in its first comment (`refused/`).
/// fmu-test/test_model_descriptions.py checks both sets against the standard's XSDs.
fn fixtures(set: &str) -> Vec<(PathBuf, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("fixtures")
        .join(set);
    let mut files: Vec<(PathBuf, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect();
    files.sort();
    assert!(files.len() >= 4, "too few fixtures in {}", dir.display());
    files
}

#[test]
fn what_exporters_write_is_taken() {
    for (path, xml) in fixtures("accepted") {
        let d = ModelDescription::parse(&xml).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(!d.variables.is_empty(), "{}", path.display());
        assert!(d.co_simulation.is_some(), "{}", path.display());
    }
}

#[test]
fn what_the_xsd_refuses_is_refused_with_its_line_and_reason() {
    for (path, xml) in fixtures("refused") {
        let expected = xml
            .lines()
            .find_map(|l| l.trim().strip_prefix("<!-- refused at line "))
            .and_then(|l| l.strip_suffix(" -->"))
            .unwrap_or_else(|| panic!("{}: no `refused at line N: ...` comment", path.display()));
        let (line, reason) = expected.split_once(": ").unwrap();
        let e = ModelDescription::parse(&xml)
            .err()
            .unwrap_or_else(|| panic!("{} was taken", path.display()));
        assert_eq!(
            e.0.line,
            line.parse::<usize>().unwrap(),
            "{}: {e}",
            path.display()
        );
        assert!(e.0.reason.contains(reason), "{}: {e}", path.display());
    }
}

#[test]
fn the_dymola_description_gives_its_variables_ranges_and_what_is_unused() {
    let (_, xml) = fixtures("accepted")
        .into_iter()
        .find(|(p, _)| p.to_string_lossy().contains("dymola"))
        .unwrap();
    let d = ModelDescription::parse(&xml).unwrap();
    assert_eq!(d.standard, Standard::Fmi2);
    assert_eq!(
        d.instantiation_token,
        "{9a3c1d4e-5b6f-4a7e-8c9d-0e1f2a3b4c5d}"
    );
    assert_eq!(
        d.co_simulation.as_ref().unwrap().model_identifier,
        "RotationalMassDamper"
    );
    let tau = d.variable("tau").unwrap();
    assert_eq!(
        (
            tau.value_reference,
            tau.kind.as_str(),
            tau.causality.as_str()
        ),
        (352_321_536, "Real", "input")
    );
    // J's min comes from its declared type Modelica.Units.SI.MomentOfInertia.
    assert_eq!(d.variable("J").unwrap().min, Some(0.0));
    assert_eq!(d.variable("initType").unwrap().kind, "Enumeration");
    let unused = d.unused.join("\n");
    assert!(unused.contains("VendorAnnotations of Dymola"), "{unused}");
    assert!(unused.contains("Annotations on 1 element(s)"), "{unused}");
}

#[test]
fn xsi_attributes_and_open_interface_attributes_are_reported_unused() {
    let (_, xml) = fixtures("accepted")
        .into_iter()
        .find(|(p, _)| p.to_string_lossy().contains("fmi3"))
        .unwrap();
    let d = ModelDescription::parse(&xml).unwrap();
    assert_eq!(d.standard, Standard::Fmi3);
    let unused = d.unused.join("\n");
    assert!(unused.contains("xsi:noNamespaceSchemaLocation"), "{unused}");
    assert!(unused.contains("CoSimulation@threadSafe"), "{unused}");
    assert!(unused.contains("CoSimulation@v:solver"), "{unused}");
    assert_eq!(d.variable("u").unwrap().min, Some(-10.0));
    assert_eq!(d.variable("sample").unwrap().kind, "Clock");
}

#[test]
fn the_shipped_descriptions_are_taken_with_nothing_unused() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    for file in [
        "modelDescription/modelDescription.xml",
        "modelDescription/fmi3/modelDescription.xml",
        "modelDescription/fmi3_clocked/modelDescription.xml",
        "plant/modelDescription/modelDescription.xml",
        "plant/modelDescription/fmi3/modelDescription.xml",
    ] {
        let xml = std::fs::read_to_string(root.join(file)).unwrap();
        let d = ModelDescription::parse(&xml).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(d.unused.is_empty(), "{file}: {:?}", d.unused);
        assert!(d.variable("theta").is_some(), "{file}");
    }
}

#[test]
fn duplicate_names_are_refused_with_both_lines() {
    let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{g}">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0"><Real/></ScalarVariable>
    <ScalarVariable name="x" valueReference="1"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;
    let e = ModelDescription::parse(xml).unwrap_err();
    assert_eq!(e.0.line, 5);
    assert!(e.0.reason.contains("the first is on line 4"), "{e}");
    let fmi1 = xml.replace("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"");
    let e = ModelDescription::parse(&fmi1).unwrap_err();
    assert!(e.0.reason.contains("reads FMI 2.0 and 3.0"), "{e}");
}

#[test]
fn fmi2_outputs_name_the_inputs_they_depend_on() {
    let d = ModelDescription::parse(
        r#"<fmiModelDescription fmiVersion="2.0" modelName="v" guid="g">
        <CoSimulation modelIdentifier="v" canHandleVariableCommunicationStepSize="true"/>
        <UnitDefinitions><Unit name="mA"><BaseUnit A="1" factor="0.001"/></Unit></UnitDefinitions>
        <ModelVariables>
          <ScalarVariable name="i" valueReference="0" causality="input"><Real unit="mA" start="0"/></ScalarVariable>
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
    assert_eq!(d.direct_inputs(), HashSet::from(["p".to_string()]));
    assert_eq!(d.variable("i").unwrap().unit.as_deref(), Some("mA"));
    assert_eq!(
        d.unit_definitions["mA"],
        BaseUnit {
            exponents: [0, 0, 0, 1, 0, 0, 0, 0],
            factor: 0.001,
            offset: 0.0
        }
    );
    let all = ModelDescription::parse(
        r#"<fmiModelDescription fmiVersion="2.0" modelName="v" guid="g"><ModelExchange modelIdentifier="v"/>
        <ModelVariables>
          <ScalarVariable name="i" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
          <ScalarVariable name="q" valueReference="3" causality="output"><Real/></ScalarVariable>
        </ModelVariables>
        <ModelStructure><Outputs><Unknown index="2"/></Outputs></ModelStructure></fmiModelDescription>"#,
    )
    .unwrap();
    assert_eq!(all.direct_inputs(), HashSet::from(["i".to_string()]));
    let dangling = ModelDescription::parse(
        r#"<fmiModelDescription fmiVersion="2.0" modelName="v" guid="g"><ModelExchange modelIdentifier="v"/>
        <ModelVariables>
          <ScalarVariable name="q" valueReference="3" causality="output"><Real/></ScalarVariable>
        </ModelVariables>
        <ModelStructure><Outputs><Unknown index="1" dependencies="7"/></Outputs></ModelStructure></fmiModelDescription>"#,
    )
    .unwrap_err();
    assert!(
        dangling
            .to_string()
            .contains("a dependency `7` names no variable"),
        "{dangling}"
    );
}

#[test]
fn fmi3_outputs_refer_to_value_references() {
    let d = ModelDescription::parse(
        r#"<fmiModelDescription fmiVersion="3.0" modelName="v" instantiationToken="g">
        <CoSimulation modelIdentifier="v" canGetAndSetFMUState="true"/>
        <ModelVariables>
          <Float64 name="u" valueReference="7" causality="input" start="0" unit="V"/>
          <Float64 name="w" valueReference="8" causality="input" start="0"/>
          <Float64 name="y" valueReference="9" causality="output"/>
        </ModelVariables>
        <ModelStructure><Output valueReference="9" dependencies="8"/></ModelStructure>
        </fmiModelDescription>"#,
    )
    .unwrap();
    assert_eq!(d.direct_inputs(), HashSet::from(["w".to_string()]));
    assert_eq!(d.variable("u").unwrap().unit.as_deref(), Some("V"));
    assert_eq!(
        d.outputs,
        [Output {
            name: "y".into(),
            dependencies: Some(vec!["w".into()])
        }]
    );
}

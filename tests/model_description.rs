//! The reviewed copy of the generated modelDescription.xml must be current, and the GUID must be
//! the hash of the description. When the variable table changes this test fails; refresh the
//! copy with `UPDATE_GOLDEN=1 cargo test -p tsmcspo --test model_description` and review the diff
//! (the same switch as for every golden file, see `devtools::golden`).
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[test]
fn reviewed_model_description_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription/modelDescription.xml");
    let result = devtools::golden::check_description(
        &path,
        tsmcspo::MODEL_DESCRIPTION_XML,
        "guid",
        tsmcspo::GUID,
        fmi_core::hash::guid_of,
    );
    assert_eq!(result, Ok(()));
}

/// The `<Unknown .../>` lines of one ModelStructure element, by variable name.
fn unknowns(xml: &str, element: &str) -> Vec<(String, String)> {
    let names: Vec<&str> = xml
        .split("<ScalarVariable")
        .skip(1)
        .map(|v| v.split('"').nth(1).unwrap_or(""))
        .collect();
    let body = xml
        .split(&format!("<{element}>"))
        .nth(1)
        .and_then(|rest| rest.split(&format!("</{element}>")).next())
        .unwrap_or("");
    body.lines()
        .filter(|l| l.contains("<Unknown"))
        .map(|l| {
            let attr = |a: &str| {
                l.split(&format!("{a}=\""))
                    .nth(1)
                    .and_then(|r| r.split('"').next())
                    .map(String::from)
            };
            let index: usize = attr("index").and_then(|i| i.parse().ok()).unwrap_or(0);
            let name = names.get(index.wrapping_sub(1)).copied().unwrap_or("?");
            (
                name.to_string(),
                attr("dependencies").unwrap_or_else(|| "(absent)".into()),
            )
        })
        .collect()
}

fn indices_of(xml: &str, names: &[&str]) -> String {
    let all: Vec<&str> = xml
        .split("<ScalarVariable")
        .skip(1)
        .map(|v| v.split('"').nth(1).unwrap_or(""))
        .collect();
    names
        .iter()
        .map(|n| (all.iter().position(|a| a == n).unwrap_or(usize::MAX) + 1).to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn every_output_declares_its_dependencies() {
    let xml = tsmcspo::MODEL_DESCRIPTION_XML;
    let inputs = indices_of(
        xml,
        &["theta", "omega", "theta_ref", "omega_ref", "alpha_ref"],
    );
    let outputs = unknowns(xml, "Outputs");
    assert_eq!(outputs.len(), 10, "{outputs:?}");
    // The command follows the measured angle and the reference at the same sample instant.
    assert!(
        outputs.contains(&("u".to_string(), inputs.clone())),
        "{outputs:?}"
    );
    assert!(outputs.iter().all(|(_, d)| *d == inputs), "{outputs:?}");
    // Every initial unknown names its dependencies too.
    let initial = unknowns(xml, "InitialUnknowns");
    assert!(initial.iter().all(|(_, d)| d != "(absent)"), "{initial:?}");

    let plant = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("plant/modelDescription/modelDescription.xml"),
    )
    .unwrap_or_default();
    let outputs = unknowns(&plant, "Outputs");
    for name in ["theta", "omega", "theta_meas", "x_p", "v_p", "p1", "p2"] {
        // A plant state does not depend on u or F_ext at the same communication point: no
        // algebraic loop through the controller.
        assert!(
            outputs.contains(&(name.to_string(), String::new())),
            "{name}: {outputs:?}"
        );
    }
}

/// docs/INTERFACE.md lists every variable of both FMUs: those its own tables do not list are the
/// generated table of each FMU's block, refreshed with the reviewed copies.
#[test]
fn the_interface_document_lists_every_variable() {
    const BEGIN: &str = "<!-- BEGIN generated";
    const END: &str = "<!-- END generated -->\n";
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/INTERFACE.md");
    for (fmu, table) in [
        ("tsmcspo", &tsmcspo::variables::DESCRIPTION),
        (
            "hydraulic_servo",
            &hydraulic_servo_model::variables::DESCRIPTION,
        ),
    ] {
        let text = std::fs::read_to_string(&path).unwrap();
        let hand_written = fmi_core::codegen::interface::hand_written_rows(&text, BEGIN, END);
        let fresh = fmi_core::codegen::interface::table(table, &hand_written);
        let begin =
            format!("{BEGIN} from the variable table of {fmu} (tests/model_description.rs) -->\n");
        let result = devtools::golden::check_block(&path, &begin, END, &fresh);
        assert_eq!(result, Ok(()), "{fmu}");
    }
}

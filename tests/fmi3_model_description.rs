//! The reviewed copy of the generated FMI 3.0 modelDescription.xml must be current, and the
//! instantiation token must be its hash. Refresh it with
//! `UPDATE_GOLDEN=1 cargo test -p tsmcspo --test fmi3_model_description` and review the diff
//! (the same switch as for every golden file, see `devtools::golden`).
#![allow(clippy::unwrap_used)]

#[test]
fn reviewed_fmi3_model_description_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription/fmi3/modelDescription.xml");
    let result = devtools::golden::check_description(
        &path,
        tsmcspo::fmi3_description::MODEL_DESCRIPTION_XML,
        "instantiationToken",
        tsmcspo::fmi3_description::INSTANTIATION_TOKEN,
        fmi_core::hash::guid_of,
    );
    assert_eq!(result, Ok(()));
}

/// The same for the Scheduled Execution FMU `tsmcspo_clocked` (same table, with the clock).
#[test]
fn reviewed_fmi3_scheduled_execution_model_description_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription/fmi3_clocked/modelDescription.xml");
    let result = devtools::golden::check_description(
        &path,
        tsmcspo::fmi3_scheduled_description::MODEL_DESCRIPTION_XML,
        "instantiationToken",
        tsmcspo::fmi3_scheduled_description::INSTANTIATION_TOKEN,
        fmi_core::hash::guid_of,
    );
    assert_eq!(result, Ok(()));
}

/// The importer limitation the README documents: the `fmi` crate 0.8 (its `fmi-schema` 0.8.0)
/// reads `<BaseUnit>` exponents as `a`/`k` and has no `unit`/`displayUnit` on `<Float64>`, and it
/// refuses unknown attributes, so its import fails on our correct FMI 3.0 description, on these
/// three and nothing else. When an update of the crate reads it, this fails: revise the README's
/// note and the raw-binding workarounds.
#[test]
fn the_fmi_crate_0_8_refuses_the_standard_attributes_a_unit_and_display_unit() {
    use fmi::schema::traits::FmiModelDescription;
    type Description = fmi::schema::fmi3::Fmi3ModelDescription;
    let mut xml = tsmcspo::fmi3_description::MODEL_DESCRIPTION_XML.to_string();
    assert!(xml.contains("<BaseUnit kg=\"1\" m=\"2\" s=\"-3\" A=\"-1\"/>"));
    // Each refusal names the attribute; without it the next one shows.
    for (element, attribute) in [
        ("BaseUnit", "A"),
        ("Float64", "unit"),
        ("Float64", "displayUnit"),
    ] {
        let refused = Description::deserialize(&xml).map(|_| ()).unwrap_err();
        let text = format!("{refused:?}");
        assert!(
            text.contains("UnknownField") && text.contains(&format!("\"{attribute}\"")),
            "{attribute}: {text}"
        );
        xml = without_attribute(&xml, element, attribute);
    }
    let rest = Description::deserialize(&xml).map(|_| ());
    assert!(rest.is_ok(), "{rest:?}");
}

/// `xml` with every `attribute="..."` of the `<element ...>` tags removed.
fn without_attribute(xml: &str, element: &str, attribute: &str) -> String {
    let pattern = format!(" {attribute}=\"");
    xml.split_inclusive('>')
        .map(|tag| {
            let mut tag = tag.to_string();
            if tag.trim_start().starts_with(&format!("<{element} ")) {
                while let Some(i) = tag.find(&pattern) {
                    let end = i + pattern.len() + tag[i + pattern.len()..].find('"').unwrap() + 1;
                    tag.replace_range(i..end, "");
                }
            }
            tag
        })
        .collect()
}

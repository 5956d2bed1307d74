// The build script of either half of the split plant (plant/valve, plant/cylinder), included by
// each after its `mod variables` (the half's table, whose rows are the plant's table's, which it
// compiles as `variables::plant_variables`). Generates into OUT_DIR: the half's value struct,
// modelDescription.xml (FMI 2.0 and 3.0), GUID / token and documentation; and `plant_values.rs`,
// the plant's own value struct, which the plant's equations (plant/src, compiled into the half
// under `plant`) read their parameters from, with `plant::values_of`, which fills it from the
// half's values.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let half = &variables::DESCRIPTION;
    let plant = &variables::plant_variables::DESCRIPTION;
    let fmu = fmi_core::codegen::Fmu {
        table: half,
        model_exchange: None,
        scheduled_execution: None,
        documentation: std::path::Path::new("src/documentation.html"),
    };
    let out_dir = fmu.build_script(
        &["src/variables.rs", "../src/variables.rs"],
        &[&fmi2::codegen::Fmi2, &fmi3::codegen::Fmi3],
    )?;
    let mut code = fmi_core::codegen::rust_values(plant)?;
    code.push_str(&values_of(half, plant));
    std::fs::write(out_dir.join("plant_values.rs"), code)?;
    Ok(())
}

/// `values_of`: the plant's values with every parameter and input the half shares with the plant
/// (the same row, so the same name and type), the others at the plant's defaults, which the
/// half's equations do not read.
fn values_of(
    half: &fmi_core::description::ModelDescription,
    plant: &fmi_core::description::ModelDescription,
) -> String {
    use fmi_core::description::Causality;
    let settable = |c: Causality| matches!(c, Causality::Parameter | Causality::Input);
    let mut code = String::from(
        "\n/// The plant's values with this FMU's parameters and inputs (the others at the plant's\n/// defaults, which this FMU's equations do not read).\npub fn values_of(v: &crate::Values) -> Values {\n    Values {\n",
    );
    for v in half.variables.iter().filter(|v| settable(v.causality)) {
        if plant
            .variables
            .iter()
            .any(|p| p.name == v.name && settable(p.causality))
        {
            code.push_str(&format!("        {0}: v.{0},\n", v.name));
        }
    }
    code.push_str("        ..Default::default()\n    }\n}\n");
    code
}

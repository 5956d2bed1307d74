//! The build script of either half of the split plant (plant/valve, plant/cylinder): from the
//! half's table (`crate::valve`, `crate::cylinder`) and the plant's, into OUT_DIR: the half's
//! value struct, modelDescription.xml (FMI 2.0 and 3.0), GUID / token and documentation; and
//! `values_of.rs`, with `values_of`, which fills the plant's own value struct
//! (`hydraulic_servo_model::Values`), which the plant's equations read their parameters from,
//! from the half's values.

use fmi_core::codegen::{Fmu, Generator};
use fmi_core::description::ModelDescription;

/// The whole build script of the half whose table is `half`, for the `standards` it exports.
pub fn build_script(
    half: &ModelDescription,
    standards: &[&dyn Generator],
) -> Result<(), Box<dyn std::error::Error>> {
    let plant = &hydraulic_servo_model::variables::DESCRIPTION;
    let fmu = Fmu {
        table: half,
        model_exchange: None,
        scheduled_execution: None,
        documentation: std::path::Path::new("src/documentation.html"),
    };
    // The tables are in crates the script depends on: cargo runs it again when they change.
    let out_dir = fmu.build_script(&[], standards)?;
    std::fs::write(out_dir.join("values_of.rs"), values_of(half, plant))?;
    Ok(())
}

/// `values_of`: the plant's values with every parameter and input the half shares with the plant
/// (the same row, so the same name and type), the others at the plant's defaults, which the
/// half's equations do not read.
fn values_of(half: &ModelDescription, plant: &ModelDescription) -> String {
    use fmi_core::description::Causality;
    let settable = |c: Causality| matches!(c, Causality::Parameter | Causality::Input);
    let mut code = String::from(
        "\n/// The plant's values with this FMU's parameters and inputs (the others at the plant's\n/// defaults, which this FMU's equations do not read).\npub fn values_of(v: &crate::Values) -> hydraulic_servo_model::Values {\n    hydraulic_servo_model::Values {\n",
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

//! Generates, from the plant's variable table and state table (`hydraulic_servo_model`'s
//! `variables` and `state_table`) and into OUT_DIR only: for FMI 2.0 and FMI 3.0 each
//! modelDescription.xml declaring Model Exchange and Co-Simulation, its GUID or token and
//! documentation/index.html (around src/documentation.html). The value struct is the model's.

use hydraulic_servo_model::{state_table, variables};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fmu = fmi_core::codegen::Fmu {
        table: &variables::DESCRIPTION,
        model_exchange: Some(&state_table::MODEL_EXCHANGE),
        scheduled_execution: None,
        documentation: std::path::Path::new("src/documentation.html"),
    };
    fmu.build_script(
        // The tables are in a crate the script depends on: cargo runs it again when they change.
        &[],
        &[&fmi2::codegen::Fmi2, &fmi3::codegen::Fmi3],
    )?;
    Ok(())
}

//! Generates, from the plant's variable table (src/variables.rs) and state table
//! (src/state_table.rs) and into OUT_DIR only: the value struct, and for FMI 2.0 and FMI 3.0
//! each modelDescription.xml declaring Model Exchange and Co-Simulation, its GUID or token and
//! documentation/index.html (around src/documentation.html).

#[path = "src/variables.rs"]
mod variables;

#[path = "src/state_table.rs"]
mod state_table;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fmu = fmi_core::codegen::Fmu {
        table: &variables::DESCRIPTION,
        model_exchange: Some(&state_table::MODEL_EXCHANGE),
        scheduled_execution: None,
        documentation: std::path::Path::new("src/documentation.html"),
    };
    fmu.build_script(
        &["src/variables.rs", "src/state_table.rs"],
        &[&fmi2::codegen::Fmi2, &fmi3::codegen::Fmi3],
    )?;
    Ok(())
}

//! Generates, from the controller's variable table (src/variables.rs) and into OUT_DIR only: the
//! value struct, and for FMI 2.0 and FMI 3.0 each modelDescription.xml, its GUID or token and
//! documentation/index.html (around src/documentation.html), with the Scheduled Execution FMU
//! tsmcspo_clocked of the same table.

// The table is the library's module `variables`; the build script compiles the same file, from
// the top of the crate where the project's layout keeps build.rs.
#[path = "src/variables.rs"]
mod variables;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fmu = fmi_core::codegen::Fmu {
        table: &variables::DESCRIPTION,
        model_exchange: None,
        scheduled_execution: Some(&variables::SCHEDULED_EXECUTION),
        documentation: std::path::Path::new("src/documentation.html"),
    };
    fmu.build_script(
        &["src/variables.rs"],
        &[&fmi2::codegen::Fmi2, &fmi3::codegen::Fmi3],
    )?;
    Ok(())
}

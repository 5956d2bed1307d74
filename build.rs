//! Generates modelDescription.xml, the GUID, the value struct and documentation/index.html
//! (around src/documentation.html) of the controller FMU from its variable table (src/variables.rs),
//! into OUT_DIR only.

#[path = "src/variables.rs"]
mod variables;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo::rerun-if-changed=src/variables.rs");
    let out_dir = std::path::PathBuf::from(std::env::var("OUT_DIR")?);
    fmi2::codegen::generate(&variables::DESCRIPTION, &out_dir)?;
    fmi2::codegen::html::write_documentation(
        &variables::DESCRIPTION,
        std::path::Path::new("src/documentation.html"),
        &out_dir,
    )?;
    // The FMI 3.0 description of the same table (fmi3/modelDescription.xml, fmi3.rs).
    fmi3::codegen::generate(
        &variables::DESCRIPTION,
        std::path::Path::new("src/documentation.html"),
        &out_dir,
    )?;
    // The Scheduled Execution FMU tsmcspo_clocked of the same table (fmi3_scheduled/...).
    fmi3::scheduled_execution_codegen::generate(
        &variables::DESCRIPTION,
        &variables::SCHEDULED_EXECUTION,
        std::path::Path::new("src/documentation.html"),
        &out_dir,
    )
}

//! Generates into OUT_DIR, from the valve's table (src/variables.rs, which takes its rows from the
//! plant's table): its value struct, modelDescription.xml (FMI 2.0 and 3.0), GUID / token and
//! documentation; and the plant's own value struct (`plant_values.rs`), which the plant's
//! equations (plant/src, compiled into this crate) read their parameters from.

#[path = "src/variables.rs"]
mod variables;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo::rerun-if-changed=src/variables.rs");
    println!("cargo::rerun-if-changed=src/documentation.html");
    println!("cargo::rerun-if-changed=../src/variables.rs");
    let out_dir = std::path::PathBuf::from(std::env::var("OUT_DIR")?);
    std::fs::write(
        out_dir.join("plant_values.rs"),
        fmi_core::codegen::rust_values(&variables::plant_variables::DESCRIPTION)?,
    )?;
    let fmu = fmi_core::codegen::Fmu {
        table: &variables::DESCRIPTION,
        model_exchange: None,
        scheduled_execution: None,
        documentation: std::path::Path::new("src/documentation.html"),
    };
    fmu.generate(&out_dir, &[&fmi2::codegen::Fmi2, &fmi3::codegen::Fmi3])
}

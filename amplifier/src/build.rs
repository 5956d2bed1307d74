//! Generates, from the amplifier's variable table (src/variables.rs) and into OUT_DIR only: the
//! value struct, and for FMI 2.0 and FMI 3.0 each modelDescription.xml (Co-Simulation), its GUID
//! or token and documentation/index.html (around src/documentation.html).

// The build script sits beside the table it compiles, so the table is its module `variables`
// as it is the library's.
mod variables;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo::rerun-if-changed=src/variables.rs");
    println!("cargo::rerun-if-changed=src/documentation.html");
    let out_dir = std::path::PathBuf::from(std::env::var("OUT_DIR")?);
    let fmu = fmi_core::codegen::Fmu {
        table: &variables::DESCRIPTION,
        model_exchange: None,
        scheduled_execution: None,
        documentation: std::path::Path::new("src/documentation.html"),
    };
    fmu.generate(&out_dir, &[&fmi2::codegen::Fmi2, &fmi3::codegen::Fmi3])
}

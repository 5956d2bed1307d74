//! Compiles the master's FMI 2.0 logger (src/import/fmi2_logger.c): a variadic C function, which
//! stable Rust cannot define.

fn main() {
    println!("cargo::rerun-if-changed=src/import/fmi2_logger.c");
    cc::Build::new()
        .file("src/import/fmi2_logger.c")
        .warnings_into_errors(true)
        .compile("closed_loop_fmi2_logger");
}

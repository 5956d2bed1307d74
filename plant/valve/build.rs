//! The valve's build script: the split plant's generation (`hydraulic_servo_split::build`) of
//! its table (`hydraulic_servo_split::valve`, whose rows are the plant's).

fn main() -> Result<(), Box<dyn std::error::Error>> {
    hydraulic_servo_split::build::build_script(
        &hydraulic_servo_split::valve::DESCRIPTION,
        &[&fmi2::codegen::Fmi2, &fmi3::codegen::Fmi3],
    )
}

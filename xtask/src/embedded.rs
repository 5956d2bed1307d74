//! `cargo xtask embedded`: the controller core on a Cortex-M4F. Builds, with Debian's rustc and
//! `-Z build-std` (rustup cannot add targets here), the core's C library
//! (`target/embedded/thumbv7em-none-eabihf/release/libtsmcspo_control.a`, for C firmware with
//! `control/include/tsmcspo_control.h`) and the test firmware (`firmware/`), then runs the
//! firmware in QEMU on traces of the FMU's closed loop (`tests/embedded.rs`: u bit for bit) and
//! measures it (`benches/embedded.rs`: flash, RAM, instructions per sample).

use crate::Result;
use crate::pack::workspace_root;
use crate::setup::{self, cargo, run};
use devtools::firmware::{TARGET, embedded_target_dir, firmware_dir};
use std::process::Command;

/// The standard library parts a bare-metal build needs (no std, no heap), with the C memory
/// functions from compiler_builtins.
const BUILD_STD: [&str; 4] = [
    "-Z",
    "build-std=core,compiler_builtins",
    "-Z",
    "build-std-features=compiler-builtins-mem",
];

fn bare_metal_cargo() -> Command {
    let mut command = cargo();
    command
        .env("RUSTC", setup::DEBIAN_RUSTC)
        .env("RUSTC_BOOTSTRAP", "1")
        .env("CARGO_TARGET_DIR", embedded_target_dir());
    command
}

/// The core's static library and the firmware, for thumbv7em-none-eabihf.
pub fn build_firmware() -> Result {
    setup::ensure_embedded_toolchain()?;
    run(bare_metal_cargo()
        .args([
            "rustc",
            "-p",
            "tsmcspo-control",
            "--release",
            "--target",
            TARGET,
        ])
        .args([
            "--features",
            "capi,panic-handler",
            "--crate-type",
            "staticlib",
        ])
        .args(BUILD_STD))?;
    run(bare_metal_cargo()
        .current_dir(firmware_dir())
        .args(["build", "--release", "--target", TARGET])
        .args(BUILD_STD))?;
    Ok(())
}

pub fn embedded() -> Result {
    crate::pack::build_and_pack_with(crate::pack::Scope::HostOnly)?;
    build_firmware()?;
    run(cargo().current_dir(workspace_root()).args([
        "test",
        "-p",
        "tsmcspo",
        "--test",
        "embedded",
        "--",
        "--nocapture",
    ]))?;
    run(cargo().args(["bench", "-p", "tsmcspo", "--bench", "embedded"]))
}

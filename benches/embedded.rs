//! The controller core on a Cortex-M4F: the test firmware's flash and RAM, and the cost of one
//! sample, counted in QEMU (`-icount`, calibrated by the firmware, see devtools::firmware) on
//! Table 2's TSMCSPO run and its saturated variant, in instructions and in µs at 168 MHz
//! against the 2 ms sample period. Build the firmware first: `cargo xtask embedded`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use closed_loop::replay::record;
use closed_loop::scenarios::section4;
use closed_loop::{Fmu, Value};
use devtools::firmware;
use std::process::Command;

const CLOCK_HZ: f64 = 168e6;
const PERIOD_S: f64 = 0.002;

/// Flash (code and constants) and statically allocated RAM of the ELF, from its sections.
fn memory(elf: &std::path::Path) -> (u64, u64) {
    let out = Command::new("arm-none-eabi-size")
        .arg("-A")
        .arg(elf)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "arm-none-eabi-size {}: {out:?}",
        elf.display()
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let size = |name: &str| -> u64 {
        text.lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|s| s.parse().ok())
            .unwrap_or(0)
    };
    (
        size(".vector_table") + size(".text") + size(".rodata") + size(".data"),
        size(".data") + size(".bss") + size(".uninit"),
    )
}

fn main() {
    let elf = firmware::firmware_elf();
    assert!(
        elf.is_file(),
        "no firmware at {}: build it first with `cargo xtask embedded`",
        elf.display()
    );
    let (flash, ram) = memory(&elf);
    println!(
        "firmware {}: flash {flash} B, static RAM {ram} B (+ stack: the controller is 1 KiB of it)",
        elf.display()
    );
    let controller = Fmu::load(&devtools::paths::packed_fmu("tsmcspo")).unwrap();
    let plant = Fmu::load(&devtools::paths::packed_fmu("hydraulic_servo")).unwrap();
    let mut saturated = section4("TSMCSPO")
        .unwrap()
        .controller("u_max", Value::Real(15.0));
    saturated.label = "TSMCSPO_u_max_15".into();
    for cfg in [section4("TSMCSPO").unwrap(), saturated] {
        let replay = record(&controller, &plant, &cfg).unwrap();
        let dir = firmware::embedded_target_dir()
            .join("bench")
            .join(&replay.label);
        std::fs::create_dir_all(&dir).unwrap();
        replay.write_trace(&dir.join("trace.bin")).unwrap();
        let run = firmware::run(&elf, &dir).unwrap();
        let mut counts: Vec<f64> = run
            .samples
            .iter()
            .map(|s| run.instructions(s.ticks))
            .collect();
        counts.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let mean = counts.iter().sum::<f64>() / counts.len() as f64;
        let median = counts[counts.len() / 2];
        let max = counts[counts.len() - 1];
        let us = |n: f64| n / CLOCK_HZ * 1e6;
        println!(
            "{}: instructions per sample: mean {mean:.0}, median {median:.0}, max {max:.0} (calibration: {} ticks for {} instructions, {} for an empty interval); at 168 MHz and 1 instruction per cycle: mean {:.1} µs, max {:.1} µs = {:.2} % of the {} ms period",
            replay.label,
            run.loop_ticks,
            run.loop_instructions,
            run.empty_ticks,
            us(mean),
            us(max),
            us(max) / (PERIOD_S * 1e6) * 100.0,
            PERIOD_S * 1e3
        );
    }
}

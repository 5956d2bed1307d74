//! The controller core on a Cortex-M4F answers what the FMU answers, bit for bit: the test
//! firmware (`cargo xtask embedded` builds it) replays in QEMU the inputs the controller FMU got
//! in two closed loops, Table 2's TSMCSPO run (Section 4) and the same run with u limited to
//! ±15 V (saturated: the run needs 29 V), and its u must equal the FMU's at every sample.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use closed_loop::replay::{Replay, record};
use closed_loop::scenarios::section4;
use closed_loop::{Fmu, Value};
use devtools::firmware;

fn replays() -> Vec<Replay> {
    let controller = Fmu::load(&devtools::paths::packed_fmu("tsmcspo")).unwrap();
    let plant = Fmu::load(&devtools::paths::packed_fmu("hydraulic_servo")).unwrap();
    let table2 = section4("TSMCSPO").unwrap();
    let mut saturated = section4("TSMCSPO")
        .unwrap()
        .controller("u_max", Value::Real(15.0));
    saturated.label = "TSMCSPO_u_max_15".into();
    [table2, saturated]
        .iter()
        .map(|cfg| record(&controller, &plant, cfg).unwrap())
        .collect()
}

#[test]
fn the_firmware_answers_the_fmus_u_bit_for_bit() {
    for replay in replays() {
        let dir = firmware::embedded_target_dir()
            .join("replay")
            .join(&replay.label);
        std::fs::create_dir_all(&dir).unwrap();
        replay.write_trace(&dir.join("trace.bin")).unwrap();
        let run = firmware::run(&firmware::firmware_elf(), &dir).unwrap();
        assert_eq!(run.samples.len(), replay.u.len(), "{}", replay.label);
        for (k, (s, u)) in run.samples.iter().zip(&replay.u).enumerate() {
            assert_eq!(s.status, 0, "{}: sample {k} refused", replay.label);
            assert!(
                s.u.to_bits() == u.to_bits(),
                "{}: at sample {k} (t = {} s) the firmware answers u = {:e}, the FMU {u:e}",
                replay.label,
                k as f64 * 0.002,
                s.u
            );
        }
        let saturated = replay.u.iter().filter(|u| u.abs() == 15.0).count();
        if replay.label.contains("u_max") {
            assert!(
                saturated > 10,
                "{}: u saturated at {saturated} samples",
                replay.label
            );
        } else {
            assert_eq!(saturated, 0);
        }
        println!(
            "{}: {} samples, u identical bit for bit; {saturated} samples at the limit",
            replay.label,
            replay.u.len()
        );
    }
}

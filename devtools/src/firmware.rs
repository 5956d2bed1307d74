//! The test firmware (`firmware/`) for a Cortex-M4F: where `cargo xtask embedded` builds it, and
//! one run of it in QEMU's mps2-an386 board on a trace (`trace.bin` in, `u.bin` out, format in
//! firmware/src/main.rs).
//!
//! Instructions are counted with QEMU's `-icount shift=ICOUNT_SHIFT`: the virtual clock then
//! advances exactly 2^shift ns per executed instruction, and SysTick, which the firmware reads
//! around each sample, counts that clock. The firmware calibrates the ratio itself on a loop of
//! a known number of instructions and on an empty interval (the cost of the two reads), so the
//! count does not rest on QEMU's SysTick frequency. Debian's QEMU has no TCG plugins to count
//! otherwise.

use crate::paths::{target_dir, workspace_root};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// The cross target of the firmware and of the core's C library for it.
pub const TARGET: &str = "thumbv7em-none-eabihf";
/// 64 ns of virtual time per instruction: the SysTick (25 MHz) counts 1.6 per instruction.
pub const ICOUNT_SHIFT: u32 = 6;

/// Where the embedded builds go (Debian's rustc, apart from the host builds).
pub fn embedded_target_dir() -> PathBuf {
    target_dir().join("embedded")
}

pub fn firmware_elf() -> PathBuf {
    embedded_target_dir()
        .join(TARGET)
        .join("release")
        .join("tsmcspo-firmware")
}

pub fn firmware_dir() -> PathBuf {
    workspace_root().join("firmware")
}

/// One sample as the firmware answered it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub u: f64,
    /// SysTick ticks of the `tsmcspo_step` call
    pub ticks: u32,
    /// its status (0: done)
    pub status: u32,
}

#[derive(Clone, Debug)]
pub struct FirmwareRun {
    /// ticks of an empty interval (the two SysTick reads)
    pub empty_ticks: u32,
    /// ticks of the calibration loop, and its instructions
    pub loop_ticks: u32,
    pub loop_instructions: u32,
    pub samples: Vec<Sample>,
}

impl FirmwareRun {
    /// The instructions a sample of `ticks` executed.
    pub fn instructions(&self, ticks: u32) -> f64 {
        f64::from(ticks.saturating_sub(self.empty_ticks)) * f64::from(self.loop_instructions)
            / f64::from(self.loop_ticks.max(1))
    }
}

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    let mut b = [0u8; 4];
    b.copy_from_slice(&bytes[at..at + 4]);
    u32::from_le_bytes(b)
}

/// Runs the firmware `elf` in `dir` (which holds `trace.bin`) and reads `u.bin`.
pub fn run(elf: &Path, dir: &Path) -> Result<FirmwareRun, String> {
    if !elf.is_file() {
        return Err(format!(
            "{} is missing: run `cargo xtask embedded` first",
            elf.display()
        ));
    }
    let out = dir.join("u.bin");
    let _ = std::fs::remove_file(&out);
    let mut child = Command::new("qemu-system-arm")
        .args(["-machine", "mps2-an386", "-cpu", "cortex-m4", "-nographic"])
        .args(["-monitor", "none", "-serial", "none"])
        .args(["-semihosting-config", "enable=on,target=native"])
        .args(["-icount", &format!("shift={ICOUNT_SHIFT}")])
        .arg("-kernel")
        .arg(elf)
        .current_dir(dir)
        .spawn()
        .map_err(|e| format!("qemu-system-arm (Debian package qemu-system-arm): {e}"))?;
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().map_err(|e| e.to_string())? {
            break status;
        }
        if start.elapsed() > Duration::from_secs(600) {
            let _ = child.kill();
            return Err("the firmware did not finish within 600 s".into());
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    if !status.success() {
        return Err(format!("the firmware failed ({status})"));
    }
    let bytes = std::fs::read(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    if bytes.len() < 16 || bytes.len() % 16 != 0 {
        return Err(format!("{} has {} bytes", out.display(), bytes.len()));
    }
    let samples = bytes[16..]
        .chunks_exact(16)
        .map(|r| Sample {
            u: f64::from_bits(u64::from(u32_at(r, 0)) | (u64::from(u32_at(r, 4)) << 32)),
            ticks: u32_at(r, 8),
            status: u32_at(r, 12),
        })
        .collect();
    Ok(FirmwareRun {
        empty_ticks: u32_at(&bytes, 0),
        loop_ticks: u32_at(&bytes, 4),
        loop_instructions: u32_at(&bytes, 8),
        samples,
    })
}

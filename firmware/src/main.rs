//! Test firmware: replays a closed-loop input trace through the controller core's C API, one
//! `tsmcspo_step` per sample, on a Cortex-M4F (QEMU's mps2-an386, `cargo xtask embedded`).
//!
//! In (semihosting, the host's working directory): `trace.bin`, written by the host from the
//! FMU's closed loop: "TSTRACE1", the number of parameters and of samples (u32 each), the
//! parameters the FMU ran with as (value reference u32, kind u32: 0 Real, 1 Integer, value as
//! f64 or i64 bits), then per sample the five inputs (f64). Out: `u.bin`: one calibration record
//! (SysTick ticks of an empty interval and of a loop of `CALIBRATION_INSTRUCTIONS`
//! instructions), then per sample u (f64 bits), the SysTick ticks of the `tsmcspo_step` call and
//! its status. All little-endian. The host compares u with the FMU's bit for bit.
#![no_std]
#![no_main]

use core::ffi::CStr;
use cortex_m_rt::entry;
use tsmcspo_control::Parameters;
use tsmcspo_control::capi::{
    TSMCSPO_OK, tsmcspo_controller, tsmcspo_init, tsmcspo_parameter_error, tsmcspo_step,
};
use tsmcspo_control::{Inputs, Outputs};

const SYS_OPEN: u32 = 0x01;
const SYS_CLOSE: u32 = 0x02;
const SYS_WRITE0: u32 = 0x04;
const SYS_WRITE: u32 = 0x05;
const SYS_READ: u32 = 0x06;
const SYS_EXIT: u32 = 0x18;
const MODE_READ_BINARY: u32 = 1;
const MODE_WRITE_BINARY: u32 = 5;
const EXIT_SUCCESS: u32 = 0x20026;
const EXIT_FAILURE: u32 = 0x20023;

/// One semihosting call: `bkpt 0xAB` with the operation in r0 and its argument block in r1.
fn semihosting(op: u32, args: usize) -> i32 {
    let result: u32;
    // SAFETY: the debugger (QEMU) reads the argument block at `args`, alive for the call, and
    // writes only into the buffer the block names; nothing else in the program changes.
    unsafe {
        core::arch::asm!("bkpt 0xAB", inout("r0") op => result, in("r1") args, options(nostack))
    };
    result as i32
}

fn print(text: &CStr) {
    semihosting(SYS_WRITE0, text.as_ptr() as usize);
}

fn exit(success: bool) -> ! {
    loop {
        semihosting(
            SYS_EXIT,
            if success { EXIT_SUCCESS } else { EXIT_FAILURE } as usize,
        );
    }
}

fn open(name: &CStr, mode: u32) -> Result<u32, &'static CStr> {
    let args = [name.as_ptr() as u32, mode, name.count_bytes() as u32];
    let handle = semihosting(SYS_OPEN, args.as_ptr() as usize);
    if handle < 0 {
        Err(c"cannot open a file on the host\n")
    } else {
        Ok(handle as u32)
    }
}

fn read_exact(handle: u32, buffer: &mut [u8]) -> Result<(), &'static CStr> {
    let args = [handle, buffer.as_mut_ptr() as u32, buffer.len() as u32];
    // SYS_READ answers the number of bytes it did not read.
    if semihosting(SYS_READ, args.as_ptr() as usize) == 0 {
        Ok(())
    } else {
        Err(c"trace.bin ends early\n")
    }
}

fn write_all(handle: u32, buffer: &[u8]) -> Result<(), &'static CStr> {
    let args = [handle, buffer.as_ptr() as u32, buffer.len() as u32];
    if semihosting(SYS_WRITE, args.as_ptr() as usize) == 0 {
        Ok(())
    } else {
        Err(c"cannot write u.bin\n")
    }
}

// SysTick, counting down at the processor clock (24 bits).
const SYST_CSR: *mut u32 = 0xE000_E010 as *mut u32;
const SYST_RVR: *mut u32 = 0xE000_E014 as *mut u32;
const SYST_CVR: *mut u32 = 0xE000_E018 as *mut u32;

fn systick_start() {
    // SAFETY: the architecture's SysTick registers, which nothing else in this program uses.
    unsafe {
        SYST_RVR.write_volatile(0x00FF_FFFF);
        SYST_CVR.write_volatile(0);
        SYST_CSR.write_volatile(0b101); // enabled, processor clock, no interrupt
    }
}

#[inline(always)]
fn systick() -> u32 {
    // SAFETY: as in `systick_start`; a read has no side effect.
    unsafe { SYST_CVR.read_volatile() }
}

fn elapsed(before: u32, after: u32) -> u32 {
    before.wrapping_sub(after) & 0x00FF_FFFF
}

/// Instructions of the calibration loop: `subs` and `bne` per iteration.
const CALIBRATION_ITERATIONS: u32 = 10_000;
const CALIBRATION_INSTRUCTIONS: u32 = 2 * CALIBRATION_ITERATIONS;

fn count_down(iterations: u32) {
    // SAFETY: a register-only loop.
    unsafe {
        core::arch::asm!(
            "2:",
            "subs {0}, {0}, #1",
            "bne 2b",
            inout(reg) iterations => _,
            options(nomem, nostack)
        )
    };
}

fn calibration() -> [u32; 2] {
    let t0 = systick();
    let t1 = systick();
    count_down(1);
    let t2 = systick();
    count_down(CALIBRATION_ITERATIONS + 1);
    let t3 = systick();
    [elapsed(t0, t1), elapsed(t2, t3) - elapsed(t1, t2)]
}

fn u32_at(bytes: &[u8; 16], at: usize) -> u32 {
    match bytes.get(at..at + 4) {
        Some(&[a, b, c, d]) => u32::from_le_bytes([a, b, c, d]),
        _ => 0,
    }
}

/// The next f64 of `bytes`, or NaN where they end (never here: the chunk sizes match).
fn next_f64(bytes: &mut &[u8]) -> f64 {
    match bytes.split_first_chunk::<8>() {
        Some((first, rest)) => {
            *bytes = rest;
            f64::from_le_bytes(*first)
        }
        None => f64::NAN,
    }
}

const INPUT_BYTES: usize = 5 * 8;
const RECORD_BYTES: usize = 16;
const CHUNK: usize = 64;

fn run() -> Result<(), &'static CStr> {
    systick_start();
    let input = open(c"trace.bin", MODE_READ_BINARY)?;
    let output = open(c"u.bin", MODE_WRITE_BINARY)?;
    let mut header = [0u8; 16];
    read_exact(input, &mut header)?;
    if header.first_chunk::<8>() != Some(b"TSTRACE1") {
        return Err(c"trace.bin is not a trace\n");
    }
    let (parameters, samples) = (u32_at(&header, 8), u32_at(&header, 12));
    let mut p = Parameters::default();
    for _ in 0..parameters {
        let mut record = [0u8; 16];
        read_exact(input, &mut record)?;
        let mut value = &record[8..];
        let bits = next_f64(&mut value).to_bits();
        let known = match u32_at(&record, 4) {
            0 => p.set_real(u32_at(&record, 0), f64::from_bits(bits)),
            _ => p.set_integer(u32_at(&record, 0), bits as i64 as i32),
        };
        if !known {
            return Err(c"trace.bin names a parameter the core does not have\n");
        }
    }
    let mut controller = tsmcspo_controller::default();
    let mut error = tsmcspo_parameter_error::default();
    // SAFETY: pointers to live locals of the right types.
    let status = unsafe { tsmcspo_init(&mut controller, &p, 0.0, &mut error) };
    if status != TSMCSPO_OK {
        return Err(c"tsmcspo_init refused the parameters\n");
    }
    let [empty, looped] = calibration();
    let mut record = [0u8; RECORD_BYTES];
    for (dst, src) in record.iter_mut().zip(
        empty
            .to_le_bytes()
            .into_iter()
            .chain(looped.to_le_bytes())
            .chain(CALIBRATION_INSTRUCTIONS.to_le_bytes()),
    ) {
        *dst = src;
    }
    write_all(output, &record)?;
    let mut inputs = [0u8; INPUT_BYTES * CHUNK];
    let mut records = [0u8; RECORD_BYTES * CHUNK];
    let mut outputs = Outputs::default();
    let mut left = samples as usize;
    while left > 0 {
        let n = left.min(CHUNK);
        let (inputs, records) = (
            &mut inputs[..n * INPUT_BYTES],
            &mut records[..n * RECORD_BYTES],
        );
        read_exact(input, inputs)?;
        for (sample, record) in inputs
            .chunks_exact(INPUT_BYTES)
            .zip(records.chunks_exact_mut(RECORD_BYTES))
        {
            let mut bytes = sample;
            let x = Inputs {
                theta: next_f64(&mut bytes),
                omega: next_f64(&mut bytes),
                theta_ref: next_f64(&mut bytes),
                omega_ref: next_f64(&mut bytes),
                alpha_ref: next_f64(&mut bytes),
            };
            let before = systick();
            // SAFETY: pointers to live locals of the right types.
            let status = unsafe { tsmcspo_step(&mut controller, &x, &mut outputs) };
            let after = systick();
            let fields = outputs
                .u
                .to_bits()
                .to_le_bytes()
                .into_iter()
                .chain(elapsed(before, after).to_le_bytes())
                .chain((status as u32).to_le_bytes());
            for (dst, src) in record.iter_mut().zip(fields) {
                *dst = src;
            }
        }
        write_all(output, records)?;
        left -= n;
    }
    for handle in [input, output] {
        let args = [handle];
        semihosting(SYS_CLOSE, args.as_ptr() as usize);
    }
    Ok(())
}

#[entry]
fn main() -> ! {
    match run() {
        Ok(()) => exit(true),
        Err(message) => {
            print(message);
            exit(false)
        }
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    print(c"panic\n");
    exit(false)
}

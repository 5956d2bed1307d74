//! Loading and unloading leaks nothing: the C harness `tests/reload/reload.c` runs dlopen,
//! instantiate, initialize, one step, free and dlclose 110 times for each FMU in FMI 2.0 and in
//! FMI 3.0, and counts the bytes the C heap holds in use (glibc's mallinfo2) after the 10 warm-up
//! cycles and after the last. Every allocation of the FMU goes through that malloc, and a block
//! left behind at each dlclose adds at least one 32-byte chunk (the smallest) per cycle: the
//! 16-byte box of the old panic hook grew the heap by 3200 bytes over the 100 cycles. The loader's
//! own bookkeeping may grow by a step of a few chunks (seen: 112 bytes, with long library paths),
//! so the bound is 8 bytes per cycle, a quarter of the smallest leak.
#![cfg(target_os = "linux")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

const CYCLES: &str = "110";
/// Less than the smallest chunk a leaked block costs per cycle (32 bytes).
const TOLERATED_BYTES_PER_CYCLE: u64 = 8;

fn harness() -> PathBuf {
    let dir = devtools::paths::target_dir().join("reload-test");
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join(format!("reload-{}", std::process::id()));
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reload/reload.c");
    let out = Command::new("gcc")
        .args(["-std=c11", "-Wall", "-Wextra", "-Werror", "-O1"])
        .arg(&source)
        .arg("-o")
        .arg(&exe)
        .arg("-ldl")
        .output()
        .expect("gcc (cargo xtask setup installs it)");
    assert!(
        out.status.success(),
        "gcc: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

/// How many bytes the heap grew over the measured cycles, and how many cycles those were.
fn heap_growth(exe: &Path, library: &Path, version: &str, identity: &str) -> (u64, u64) {
    let out = Command::new(exe)
        .arg(library)
        .arg(version)
        .arg(identity)
        .arg(CYCLES)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}: {stdout} {}",
        library.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let numbers: Vec<u64> = stdout
        .split_whitespace()
        .map(|n| n.parse().unwrap())
        .collect();
    (numbers[1].saturating_sub(numbers[0]), numbers[2])
}

fn assert_no_leak(what: &str, (growth, cycles): (u64, u64)) {
    assert!(cycles >= 100, "{what}: only {cycles} cycles measured");
    assert!(
        growth <= TOLERATED_BYTES_PER_CYCLE * cycles,
        "{what}: the heap grew by {growth} bytes over {cycles} load-unload cycles"
    );
}

#[test]
fn loading_and_unloading_an_fmu_again_and_again_leaks_nothing() {
    let exe = harness();
    for fmu in devtools::paths::PACKED_FMUS {
        // FMI 2.0: the library of the FMI 2.0 archive, with its GUID.
        let raw = fmi_test_support::fmi2::Raw::load(&devtools::paths::packed_fmu(fmu));
        let dir = std::env::temp_dir().join(format!("reload-{}-{fmu}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut zip =
            zip::ZipArchive::new(std::fs::File::open(devtools::paths::packed_fmu(fmu)).unwrap())
                .unwrap();
        zip.extract(&dir).unwrap();
        let library = dir.join("binaries/linux64").join(format!("{fmu}.so"));
        let growth = heap_growth(&exe, &library, "2", raw.guid.to_str().unwrap());
        assert_no_leak(&format!("{fmu} FMI 2.0"), growth);
        let _ = std::fs::remove_dir_all(&dir);
        // FMI 3.0: the library of the FMI 3.0 archive, with its instantiation token.
        let raw3 = fmi_test_support::fmi3::Raw3::load(&devtools::paths::packed_fmu3(fmu));
        let library = fmi_test_support::fmi3::host_binary(&raw3.dir, fmu);
        let growth = heap_growth(&exe, &library, "3", raw3.token.to_str().unwrap());
        assert_no_leak(&format!("{fmu} FMI 3.0"), growth);
    }
    let _ = std::fs::remove_file(exe);
}

//! Instructions per FMI call of the controller, counted by callgrind: the loop a master runs at
//! h = Ts with TSMCSPO (fmi2SetReal of θ, fmi2DoStep, fmi2GetReal of u), or one of the three
//! calls alone (`set`, `get` or `step` instead of `loop`).
//!
//! ```text
//! cargo bench --bench call_cost -- loop 10000
//! ```
//! runs itself under `valgrind --tool=callgrind` when valgrind is installed and prints each
//! entry point's instructions per call, inclusive of what it calls (`callgrind_annotate
//! --inclusive=yes`, divided by the number of calls), and their sum per controller step against
//! the target. Without valgrind it just runs the loop. By hand:
//!
//! ```text
//! cargo bench --bench call_cost --no-run     # prints the path of the binary, BIN below
//! valgrind --tool=callgrind --callgrind-out-file=cc.out BIN loop 10000
//! callgrind_annotate --inclusive=yes cc.out | grep fmi2
//! ```
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi2::ffi::{FMI2_CO_SIMULATION, Fmi2CallbackFunctions, Fmi2Status};
use std::ffi::CString;
use std::hint::black_box;
use std::process::Command;

const TS: f64 = 0.002;
/// The entry points of one controller step, as callgrind names them.
const ENTRY_POINTS: [&str; 3] = ["fmi2SetReal", "fmi2DoStep", "fmi2GetReal"];
/// Instructions per controller step (the three entry points, inclusive): what the FMI 2.0
/// layer cost when it had its own copy of the instance, before the one generic core.
const TARGET: f64 = 1184.0;
/// Set in the copy of this program that runs under valgrind.
const UNDER_CALLGRIND: &str = "CALL_COST_UNDER_CALLGRIND";

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map_or("loop", String::as_str).to_string();
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    if std::env::var_os(UNDER_CALLGRIND).is_none() && count_under_callgrind(&what, n) {
        return;
    }
    run(&what, n);
}

/// Runs this program under callgrind and prints the instructions per call; `false` if valgrind
/// is not there (the loop then runs uncounted).
fn count_under_callgrind(what: &str, n: usize) -> bool {
    let out = std::env::temp_dir().join(format!("call_cost.{}.callgrind", std::process::id()));
    let status = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", out.display()))
        .arg(std::env::current_exe().unwrap())
        .args([what, &n.to_string()])
        .env(UNDER_CALLGRIND, "1")
        .stderr(std::process::Stdio::null())
        .status();
    let Ok(status) = status else {
        println!("call_cost: valgrind is not installed; the loop runs without counting");
        return false;
    };
    assert!(status.success(), "valgrind failed: {status}");
    let annotated = Command::new("callgrind_annotate")
        .arg("--inclusive=yes")
        .arg(&out)
        .output()
        .expect("callgrind_annotate (installed with valgrind)");
    let _ = std::fs::remove_file(&out);
    let text = String::from_utf8_lossy(&annotated.stdout);
    println!("call_cost: {what}, {n} calls each, instructions per call (callgrind, inclusive):");
    let mut step = 0.0;
    for name in ENTRY_POINTS {
        if let Some(total) = inclusive(&text, name) {
            let per_call = total as f64 / n as f64;
            step += per_call;
            println!("  {name:<12} {per_call:7.1}");
        }
    }
    if what == "loop" {
        let verdict = if step <= TARGET { "met" } else { "MISSED" };
        println!(
            "  {:<12} {step:7.1}  (target <= {TARGET:.0}: {verdict})",
            "per step"
        );
    }
    true
}

/// The inclusive instruction count of `function` in `callgrind_annotate --inclusive=yes`'s
/// listing, whose lines read `9,610,408 (77.15%)  ???:fmi2DoStep [/path/to/binary]`.
fn inclusive(listing: &str, function: &str) -> Option<u64> {
    listing.lines().find_map(|line| {
        let (count, rest) = line.trim_start().split_once(' ')?;
        let place = rest.split_once(')')?.1.trim();
        let name = place.split(" [").next()?.rsplit(':').next()?;
        (name == function)
            .then(|| count.replace(',', "").parse().ok())
            .flatten()
    })
}

/// The FMI 2.0 calling sequence of one controller instance, then `n` iterations of the loop.
fn run(what: &str, n: usize) {
    let callbacks = Fmi2CallbackFunctions::without_logger();
    let guid = CString::new(tsmcspo::GUID).unwrap();
    let theta_vr = [tsmcspo::vr::theta];
    let u_vr = [tsmcspo::vr::u];
    let mut u = [0.0];
    // SAFETY: the FMI 2.0 calling sequence on one instance, with valid arrays.
    unsafe {
        let c = tsmcspo::fmi2Instantiate(
            c"cost".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        let vr = [tsmcspo::vr::controller, tsmcspo::vr::reference];
        let v = [4, 1]; // TSMCSPO, built-in Figure 6 reference
        assert_eq!(
            tsmcspo::fmi2SetInteger(c, vr.as_ptr(), 2, v.as_ptr()),
            Fmi2Status::Ok
        );
        assert_eq!(tsmcspo::fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(tsmcspo::fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        let (set, step, get) = match what {
            "set" => (true, false, false),
            "step" => (false, true, false),
            "get" => (false, false, true),
            _ => (true, true, true),
        };
        for k in 0..n {
            let t = k as f64 * TS;
            let theta = [black_box(0.0399 * t)];
            if set {
                black_box(tsmcspo::fmi2SetReal(
                    c,
                    theta_vr.as_ptr(),
                    1,
                    theta.as_ptr(),
                ));
            }
            if step {
                black_box(tsmcspo::fmi2DoStep(c, t, TS, 1));
            }
            if get {
                black_box(tsmcspo::fmi2GetReal(c, u_vr.as_ptr(), 1, u.as_mut_ptr()));
            }
        }
        black_box(u);
        tsmcspo::fmi2FreeInstance(c);
    }
}

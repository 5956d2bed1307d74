//! The hand-written part of `include/tsmcspo_control.h` against the Rust side: every
//! `extern "C"` function of src/capi.rs is declared with as many parameters and every declared
//! function exists, and a C compiler agrees with Rust on the size and alignment of every struct
//! that crosses the boundary (`_Static_assert`s compiled against the header).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use core::mem::{align_of, size_of};
use std::collections::BTreeMap;
use std::path::Path;
use tsmcspo_control::capi::*;
use tsmcspo_control::{Inputs, Outputs, Parameters};

fn text(path: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap()
}

/// name → number of parameters of the functions `start` introduces in `source`.
fn functions(source: &str, start: &str) -> BTreeMap<String, usize> {
    source
        .split(start)
        .skip(1)
        .map(|rest| {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let params = rest.split_once('(').unwrap().1.split_once(')').unwrap().0;
            let count = params.split(',').filter(|p| !p.trim().is_empty()).count();
            (name, count)
        })
        .collect()
}

#[test]
fn the_header_declares_every_function_of_the_c_api() {
    let rust = functions(&text("src/capi.rs"), "pub unsafe extern \"C\" fn ");
    let header = text("include/tsmcspo_control.h");
    let mut declared = BTreeMap::new();
    for ty in ["void ", "int32_t "] {
        for (name, n) in functions(&header, &format!("\n{ty}")) {
            if name.starts_with("tsmcspo_") {
                declared.insert(name, n);
            }
        }
    }
    assert!(rust.len() >= 4, "{rust:?}");
    assert_eq!(rust, declared);
}

#[test]
fn c_and_rust_agree_on_every_struct_layout() {
    let dir = std::env::temp_dir().join(format!("tsmcspo-c-header-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut c = String::from("#include \"tsmcspo_control.h\"\n");
    for (name, size, align) in [
        (
            "tsmcspo_parameters",
            size_of::<Parameters>(),
            align_of::<Parameters>(),
        ),
        ("tsmcspo_inputs", size_of::<Inputs>(), align_of::<Inputs>()),
        (
            "tsmcspo_outputs",
            size_of::<Outputs>(),
            align_of::<Outputs>(),
        ),
        (
            "tsmcspo_design",
            size_of::<tsmcspo_design>(),
            align_of::<tsmcspo_design>(),
        ),
        (
            "tsmcspo_parameter_error",
            size_of::<tsmcspo_parameter_error>(),
            align_of::<tsmcspo_parameter_error>(),
        ),
        (
            "tsmcspo_controller",
            size_of::<tsmcspo_controller>(),
            align_of::<tsmcspo_controller>(),
        ),
    ] {
        c += &format!(
            "_Static_assert(sizeof({name}) == {size}, \"size of {name}\");\n_Static_assert(_Alignof({name}) == {align}, \"alignment of {name}\");\n"
        );
    }
    c += &format!(
        "_Static_assert(TSMCSPO_CONTROLLER_WORDS == {TSMCSPO_CONTROLLER_WORDS}, \"words\");\n_Static_assert(TSMCSPO_OK == {TSMCSPO_OK} && TSMCSPO_BAD_PARAMETER == {TSMCSPO_BAD_PARAMETER} && TSMCSPO_NOT_FINITE == {TSMCSPO_NOT_FINITE} && TSMCSPO_NOT_INITIALIZED == {TSMCSPO_NOT_INITIALIZED}, \"status codes\");\n"
    );
    let file = dir.join("layout.c");
    std::fs::write(&file, c).unwrap();
    let out = std::process::Command::new("cc")
        .args(["-std=c11", "-Wall", "-Werror", "-fsyntax-only", "-I"])
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("include"))
        .arg(&file)
        .output()
        .expect("a C compiler (cc)");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(dir).ok();
}

/// The C API's refusals: a zeroed or null controller, a bad parameter (named), non-finite
/// inputs (the outputs and the state stay).
#[test]
fn the_c_api_refuses_instead_of_failing() {
    let mut c = tsmcspo_controller::default();
    let mut out = Outputs::default();
    let x = Inputs::default();
    // SAFETY (whole test): pointers to live locals of the declared types, or null.
    unsafe {
        assert_eq!(tsmcspo_step(&mut c, &x, &mut out), TSMCSPO_NOT_INITIALIZED);
        assert_eq!(
            tsmcspo_step(core::ptr::null_mut(), &x, &mut out),
            TSMCSPO_NOT_INITIALIZED
        );
        let mut p = Parameters::default();
        tsmcspo_default_parameters(&mut p);
        assert_eq!(p, Parameters::default());
        let mut e = tsmcspo_parameter_error::default();
        let bad = Parameters { Ts: -1.0, ..p };
        assert_eq!(
            tsmcspo_init(&mut c, &bad, 0.0, &mut e),
            TSMCSPO_BAD_PARAMETER
        );
        assert_eq!(core::ffi::CStr::from_ptr(e.name).to_str().unwrap(), "Ts");
        assert_eq!(e.value, -1.0);
        assert_eq!(tsmcspo_step(&mut c, &x, &mut out), TSMCSPO_NOT_INITIALIZED);
        assert_eq!(tsmcspo_init(&mut c, &p, 0.0, &mut e), TSMCSPO_OK);
        let theta = Inputs { theta: 0.01, ..x };
        assert_eq!(tsmcspo_step(&mut c, &theta, &mut out), TSMCSPO_OK);
        let first = out;
        assert!(first.u.is_finite() && first.u != 0.0);
        let nan = Inputs {
            theta: f64::NAN,
            ..x
        };
        assert_eq!(tsmcspo_step(&mut c, &nan, &mut out), TSMCSPO_NOT_FINITE);
        assert_eq!(out, first);
        // The refused sample changed nothing: the next one is the second sample.
        let mut again = tsmcspo_controller::default();
        assert_eq!(tsmcspo_init(&mut again, &p, 0.0, &mut e), TSMCSPO_OK);
        let mut a = Outputs::default();
        let mut b = Outputs::default();
        tsmcspo_step(&mut again, &theta, &mut a);
        tsmcspo_step(&mut again, &theta, &mut a);
        tsmcspo_step(&mut c, &theta, &mut b);
        assert_eq!(a, b);
        let mut d = tsmcspo_design {
            k1: 0.0,
            k2: 0.0,
            alpha3: 0.0,
            R_max: 0.0,
        };
        assert_eq!(tsmcspo_get_design(&mut c, &mut d), TSMCSPO_OK);
        assert_eq!((d.k1, d.k2), (30.0, 300.0));
        assert_eq!(d.R_max, tsmcspo_control::spo::r_max(10.0));
    }
}

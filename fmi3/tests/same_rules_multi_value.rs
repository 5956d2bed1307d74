//! A multi-value set is atomic in both standards: a call that the model's check of its
//! parameters refuses restores every value of the call, not only the one that failed, and
//! both layers answer it with the same status and the same message. Run on the probe model
//! (whose `gain` must stay below 10, a rule only the model can check) through each layer's
//! generic entry points.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::cell::RefCell;
use std::ffi::{CStr, CString, c_void};

fmi_core::probe_model!(Probe);
fmi2::export_fmi2!(Probe);
fmi3::export_fmi3!(Probe, "{probe}");

thread_local! {
    static LOGGED: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

fn take_logged() -> Vec<String> {
    LOGGED.with(|l| std::mem::take(&mut *l.borrow_mut()))
}

fn text(p: *const std::ffi::c_char) -> String {
    // SAFETY: the layers pass NUL-terminated messages.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

unsafe extern "C" fn record3(
    _env: *mut c_void,
    _status: fmi3::ffi::Fmi3Status,
    _category: fmi3::ffi::Fmi3String,
    message: fmi3::ffi::Fmi3String,
) {
    LOGGED.with(|l| l.borrow_mut().push(text(message)));
}

/// The FMI 2.0 logger without the variadic tail (`fmi_test_support::capture::Fmi2Logger`).
unsafe extern "C" fn record2(
    _env: *mut c_void,
    _name: fmi2::ffi::Fmi2String,
    _status: i32,
    _category: fmi2::ffi::Fmi2String,
    message: fmi2::ffi::Fmi2String,
) {
    LOGGED.with(|l| l.borrow_mut().push(text(message)));
}

/// One layer's instance of the probe in Step Mode, and its multi-value set of Real values.
trait Layer {
    fn set(&mut self, refs: &[u32], values: &[f64]) -> i32;
    fn get(&mut self, vr: u32) -> f64;
}

struct Two(fmi2::ffi::Fmi2Component);
struct Three(fmi3::ffi::Fmi3Instance);

impl Two {
    fn new() -> Two {
        use fmi2::ffi::*;
        use fmi2::instance as i;
        let mut callbacks = Fmi2CallbackFunctions::without_logger();
        // SAFETY: the layer passes no variadic arguments to the logger.
        callbacks.logger = Some(unsafe { fmi_test_support::capture::as_fmi2_callback(record2) });
        let c = unsafe { i::in_step_mode::<Probe>(&callbacks, true) };
        assert!(!c.is_null());
        Two(c)
    }
}

impl Layer for Two {
    fn set(&mut self, refs: &[u32], values: &[f64]) -> i32 {
        use fmi2::instance as i;
        let status =
            unsafe { i::set::<Probe, i::Real>(self.0, refs.as_ptr(), refs.len(), values.as_ptr()) };
        status as i32
    }
    fn get(&mut self, vr: u32) -> f64 {
        use fmi2::instance as i;
        let mut x = f64::NAN;
        let status = unsafe { i::get::<Probe, i::Real>(self.0, &vr, 1, &mut x) };
        assert_eq!(status, fmi2::ffi::Fmi2Status::Ok);
        x
    }
}

impl Drop for Two {
    fn drop(&mut self) {
        unsafe { fmi2::instance::free_instance::<Probe>(self.0) };
    }
}

impl Three {
    fn new() -> Three {
        use fmi3::ffi::*;
        use fmi3::instance as i;
        let token = CString::new("{probe}").unwrap();
        unsafe {
            let c = i::instantiate_co_simulation::<Probe>(
                c"p".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                0,
                1,
                0,
                0,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                Some(record3),
                None,
            );
            assert!(!c.is_null());
            let status = i::enter_initialization_mode::<Probe>(c, 0, 0.0, 0.0, 0, 0.0);
            assert_eq!(status, Fmi3Status::Ok);
            assert_eq!(fmi3ExitInitializationMode(c), Fmi3Status::Ok);
            Three(c)
        }
    }
}

impl Layer for Three {
    fn set(&mut self, refs: &[u32], values: &[f64]) -> i32 {
        let n = refs.len();
        let status = unsafe { fmi3SetFloat64(self.0, refs.as_ptr(), n, values.as_ptr(), n) };
        status as i32
    }
    fn get(&mut self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        let status = unsafe { fmi3GetFloat64(self.0, &vr, 1, &mut x, 1) };
        assert_eq!(status, fmi3::ffi::Fmi3Status::Ok);
        x
    }
}

impl Drop for Three {
    fn drop(&mut self) {
        unsafe { fmi3::instance::free_instance::<Probe>(self.0) };
    }
}

const WHAT: u32 = 0;
const GAIN: u32 = 1;

/// What a script of multi-value sets gave in one layer: per call the status, the values of
/// `what` and `gain` after it, and the messages with the standard's names taken out.
fn run(layer: &mut dyn Layer, script: &[(&[u32], &[f64])]) -> Vec<(i32, f64, f64, Vec<String>)> {
    take_logged();
    script
        .iter()
        .map(|(refs, values)| {
            let status = layer.set(refs, values);
            let messages = take_logged()
                .into_iter()
                .map(|m| {
                    m.replace("fmi3SetFloat64", "set")
                        .replace("fmi2SetReal", "set")
                })
                .collect();
            (status, layer.get(WHAT), layer.get(GAIN), messages)
        })
        .collect()
}

#[test]
fn a_refused_multi_value_set_restores_every_value_of_the_call_in_both_standards() {
    // Both values pass and are written; then the gain fails the model's check after both were
    // written (the failing value last, then first): every value of that call is restored.
    let refused_calls: [(&[u32], &[f64]); 2] = [
        (&[WHAT, GAIN], &[0.25, 20.0]),
        (&[GAIN, WHAT], &[30.0, 0.75]),
    ];
    for refused in refused_calls {
        let script: &[(&[u32], &[f64])] = &[(&[WHAT, GAIN], &[0.5, 3.0]), refused];
        let two = run(&mut Two::new(), script);
        let three = run(&mut Three::new(), script);
        assert_eq!(two, three, "FMI 2.0 and FMI 3.0 differ");
        assert_eq!(two[0].0, 0);
        assert_eq!((two[0].1, two[0].2), (0.5, 3.0));
        assert_eq!(two[1].0, 3, "fmi2Error / fmi3Error: {:?}", two[1]);
        assert_eq!(
            (two[1].1, two[1].2),
            (0.5, 3.0),
            "every value of the refused call is restored"
        );
        assert!(
            two[1].3.iter().any(|m| m.contains("set: parameter gain = ")
                && m.contains("is out of range: it must be < 10")),
            "{:?}",
            two[1].3
        );
    }
}

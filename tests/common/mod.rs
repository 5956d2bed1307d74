//! Shared helpers of the integration tests: the packed FMUs, loaded through the `fmi` crate,
//! and a raw binding with a capturing logger for tests that call the C API directly.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi2::binding;
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use std::ffi::{CStr, CString, c_char, c_void};
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

/// Every FMU `cargo xtask fmu` packs, by modelIdentifier (FMI 2.0 archives in target/fmu, the
/// FMI 3.0 ones in target/fmu/fmi3; the controller's Scheduled Execution FMU aside).
pub const FMUS: [&str; 5] = [
    "tsmcspo",
    "hydraulic_servo",
    "valve_amplifier",
    "hydraulic_servo_valve",
    "hydraulic_servo_cylinder",
];

/// Packs the FMUs once per test binary (`cargo xtask fmu`; a no-op build when nothing changed)
/// and returns the path of `target/fmu/<name>.fmu`.
pub fn fmu_path(name: &str) -> PathBuf {
    static PACKED: OnceLock<()> = OnceLock::new();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    PACKED.get_or_init(|| {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = std::process::Command::new(cargo)
            .current_dir(&root)
            .args(["run", "--quiet", "-p", "xtask", "--", "fmu"])
            .status()
            .expect("running cargo xtask fmu");
        assert!(status.success(), "cargo xtask fmu failed");
    });
    let path = devtools::paths::fmu_dir().join(format!("{name}.fmu"));
    assert!(
        path.exists(),
        "{} is missing after cargo xtask fmu",
        path.display()
    );
    path
}

pub fn import(name: &str) -> Fmi2Import {
    fmi::import::from_path(fmu_path(name)).expect("importing the FMU")
}

/// What the FMU logged: (status, category, message), and the environment pointer it handed back.
#[derive(Default)]
pub struct Captured {
    pub messages: Mutex<Vec<(i32, String, String)>>,
    pub wrong_environment: Mutex<u32>,
}

impl Captured {
    pub fn take(&self) -> Vec<(i32, String, String)> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
    pub fn contains(&self, text: &str) -> bool {
        self.messages
            .lock()
            .unwrap()
            .iter()
            .any(|(_, _, m)| m.contains(text))
    }
}

/// A non-variadic logger: the FMU passes no variadic arguments (it escapes `%`), so reading
/// only the fixed ones is sound on the platforms we build for.
unsafe extern "C" fn capture_logger(
    env: *mut c_void,
    _name: *const c_char,
    status: i32,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    let captured = unsafe { &*(env as *const Captured) };
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // Masters format the message with printf: undo the FMU's %% escaping as they would.
    let message = text(message).replace("%%", "%");
    captured
        .messages
        .lock()
        .unwrap()
        .push((status, text(category), message));
}

/// The raw C API of one packed FMU, for tests that need pointers, states and statuses that the
/// `fmi` crate's safe wrapper does not expose.
pub struct Raw {
    pub import: Fmi2Import,
    pub lib: binding::Fmi2Binding,
    pub guid: CString,
    pub resources: CString,
    pub captured: Box<Captured>,
    pub callbacks: Box<binding::fmi2CallbackFunctions>,
}

impl Raw {
    pub fn load(name: &str) -> Raw {
        let import = import(name);
        let lib = import.binding(name).expect("loading the shared library");
        let guid = CString::new(import.model_description().guid.clone()).unwrap();
        let resources = CString::new(import.canonical_resource_path_string()).unwrap();
        let captured = Box::<Captured>::default();
        type Fixed =
            unsafe extern "C" fn(*mut c_void, *const c_char, i32, *const c_char, *const c_char);
        type Variadic = unsafe extern "C" fn(
            *mut c_void,
            *const c_char,
            binding::fmi2Status,
            *const c_char,
            *const c_char,
            ...
        );
        let logger: Fixed = capture_logger;
        let callbacks = Box::new(binding::fmi2CallbackFunctions {
            // SAFETY: see capture_logger.
            logger: Some(unsafe { std::mem::transmute::<Fixed, Variadic>(logger) }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*captured as *const Captured as *mut c_void,
        });
        Raw {
            import,
            lib,
            guid,
            resources,
            captured,
            callbacks,
        }
    }

    pub fn instantiate(&self) -> binding::fmi2Component {
        self.instantiate_logging(false)
    }

    /// fmi2Instantiate as a Co-Simulation slave with this `loggingOn`.
    pub fn instantiate_logging(&self, logging_on: bool) -> binding::fmi2Component {
        let c = unsafe {
            self.lib.fmi2Instantiate(
                c"test".as_ptr(),
                binding::fmi2Type_fmi2CoSimulation,
                self.guid.as_ptr(),
                self.resources.as_ptr(),
                &*self.callbacks,
                0,
                logging_on.into(),
            )
        };
        assert!(
            !c.is_null(),
            "fmi2Instantiate failed: {:?}",
            self.captured.take()
        );
        c
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.import
            .model_description()
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .value_reference
    }
}

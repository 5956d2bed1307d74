//! The raw FMI 2.0 C API of one packed FMU, through the `fmi` crate's binding, for tests that
//! need the pointers, states and statuses its safe wrapper does not expose; the capturing
//! logger is registered.

use crate::capture::{Captured, as_fmi2_callback, fmi2_logger};
use fmi::fmi2::binding;
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use std::ffi::{CString, c_void};
use std::path::Path;

/// The archive `fmu`, imported (unpacked) by the `fmi` crate.
pub fn import(fmu: &Path) -> Fmi2Import {
    fmi::import::from_path(fmu).unwrap_or_else(|e| panic!("importing {}: {e}", fmu.display()))
}

/// One FMU's shared library, loaded, with what instantiation needs.
pub struct Raw {
    pub import: Fmi2Import,
    pub lib: binding::Fmi2Binding,
    pub guid: CString,
    pub resources: CString,
    pub captured: Box<Captured>,
    pub callbacks: Box<binding::fmi2CallbackFunctions>,
}

impl Raw {
    /// Loads the Co-Simulation library of the archive `fmu`.
    pub fn load(fmu: &Path) -> Raw {
        let import = import(fmu);
        let description = import.model_description();
        let identifier = match (&description.co_simulation, &description.model_exchange) {
            (Some(cs), _) => cs.model_identifier.clone(),
            (None, Some(me)) => me.model_identifier.clone(),
            (None, None) => panic!("{} declares no interface", fmu.display()),
        };
        let lib = import
            .binding(&identifier)
            .expect("loading the shared library");
        let guid = CString::new(description.guid.clone()).unwrap();
        let resources = CString::new(import.canonical_resource_path_string()).unwrap();
        let captured = Box::<Captured>::default();
        let callbacks = Box::new(binding::fmi2CallbackFunctions {
            // SAFETY: the binding's logger type is the standard's variadic logger, and the FMUs
            // under test pass no variadic arguments.
            logger: Some(unsafe { as_fmi2_callback(fmi2_logger) }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: captured.environment(),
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
        // SAFETY: every pointer is to a live string or struct of `self`.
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

    /// The environment pointer the logger was registered with.
    pub fn environment(&self) -> *mut c_void {
        self.captured.environment()
    }

    /// The value reference of variable `name`.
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

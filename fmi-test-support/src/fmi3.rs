//! The raw FMI 3.0 C API of one packed FMI 3.0 FMU, through the `fmi` crate's FMI 3.0 binding,
//! with the capturing logger registered. The archive is unpacked here because the `fmi` crate's
//! FMI 3.0 schema reader (0.8) refuses the standard's `BaseUnit` attribute `A` and `Float64`
//! attributes `unit`/`displayUnit`, which fmpy's schema check accepts.

use crate::capture::{Captured, fmi3_logger};
use fmi::fmi3::binding::{self, fmi3Instance, fmi3Status};
use std::ffi::{CStr, CString, c_void};
use std::path::{Path, PathBuf};

pub const OK: fmi3Status = binding::fmi3Status_fmi3OK;
pub const WARNING: fmi3Status = binding::fmi3Status_fmi3Warning;
pub const DISCARD: fmi3Status = binding::fmi3Status_fmi3Discard;
pub const ERROR: fmi3Status = binding::fmi3Status_fmi3Error;
pub const FATAL: fmi3Status = binding::fmi3Status_fmi3Fatal;

/// The shared library of this host in an unpacked FMI 3.0 archive `dir`:
/// `binaries/<arch>-<os>/<model_identifier>.<so|dll|dylib>`.
pub fn host_binary(dir: &Path, model_identifier: &str) -> PathBuf {
    dir.join("binaries")
        .join(format!(
            "{}-{}",
            std::env::consts::ARCH,
            std::env::consts::OS
        ))
        .join(format!(
            "{model_identifier}{}",
            std::env::consts::DLL_SUFFIX
        ))
}

pub struct Raw3 {
    /// Where the archive was unpacked; removed on drop.
    pub dir: PathBuf,
    /// The FMI 3.0 modelDescription.xml of the archive.
    pub xml: String,
    pub lib: binding::Fmi3Binding,
    pub token: CString,
    pub resources: CString,
    pub captured: Box<Captured>,
}

impl Raw3 {
    /// Unpacks the archive `fmu` and loads its shared library.
    pub fn load(fmu: &Path) -> Raw3 {
        let archive =
            std::fs::File::open(fmu).unwrap_or_else(|e| panic!("opening {}: {e}", fmu.display()));
        let mut zip = zip::ZipArchive::new(archive).unwrap();
        // One folder per test thread and FMU: tests of one binary run in parallel.
        let stem = fmu
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let dir = std::env::temp_dir().join(format!(
            "fmi3-test-{}-{:?}-{stem}",
            std::process::id(),
            std::thread::current().id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        zip.extract(&dir).unwrap();
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml")).unwrap();
        let name = xml
            .split(" modelIdentifier=\"")
            .nth(1)
            .and_then(|rest| rest.split('"').next())
            .unwrap_or_else(|| panic!("{}: no modelIdentifier", fmu.display()));
        let library = host_binary(&dir, name);
        let lib =
            unsafe { binding::Fmi3Binding::new(&library) }.expect("loading the shared library");
        let token =
            CString::new(attribute(&xml, "fmiModelDescription", "instantiationToken")).unwrap();
        let resources = CString::new(format!("{}/resources/", dir.display())).unwrap();
        Raw3 {
            dir,
            xml,
            lib,
            token,
            resources,
            captured: Box::<Captured>::default(),
        }
    }

    pub fn env(&self) -> *mut c_void {
        self.captured.environment()
    }

    /// fmi3InstantiateCoSimulation with this FMU's token, or `token` if given, with loggingOn:
    /// without it an FMI 3.0 FMU logs only errors, and the tests read warnings and discards too.
    pub fn instantiate_with(
        &self,
        name: &CStr,
        token: &CStr,
        event_mode_used: bool,
    ) -> fmi3Instance {
        self.instantiate_co_simulation(name, token, event_mode_used, true)
    }

    /// fmi3InstantiateCoSimulation with this FMU's token and loggingOn = false.
    pub fn instantiate_quiet(&self) -> fmi3Instance {
        let c = self.instantiate_co_simulation(c"quiet", &self.token, false, false);
        assert!(!c.is_null(), "{:?}", self.captured.take());
        c
    }

    fn instantiate_co_simulation(
        &self,
        name: &CStr,
        token: &CStr,
        event_mode_used: bool,
        logging_on: bool,
    ) -> fmi3Instance {
        unsafe {
            self.lib.fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                self.resources.as_ptr(),
                false,
                logging_on,
                event_mode_used,
                false,
                std::ptr::null(),
                0,
                self.env(),
                Some(fmi3_logger),
                None,
            )
        }
    }

    /// fmi3InstantiateScheduledExecution with `token`.
    pub fn instantiate_scheduled_with(&self, name: &CStr, token: &CStr) -> fmi3Instance {
        unsafe {
            self.lib.fmi3InstantiateScheduledExecution(
                name.as_ptr(),
                token.as_ptr(),
                self.resources.as_ptr(),
                false,
                true,
                self.env(),
                Some(fmi3_logger),
                None,
                None,
                None,
            )
        }
    }

    pub fn instantiate(&self) -> fmi3Instance {
        let c = self.instantiate_with(c"test", &self.token, false);
        assert!(
            !c.is_null(),
            "fmi3InstantiateCoSimulation failed: {:?}",
            self.captured.take()
        );
        c
    }

    /// Instantiated, initialized at t = 0, in Step Mode.
    pub fn initialized(&self) -> fmi3Instance {
        let c = self.instantiate();
        unsafe {
            assert_eq!(
                self.lib
                    .fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                OK
            );
            assert_eq!(
                self.lib.fmi3ExitInitializationMode(c),
                OK,
                "{:?}",
                self.captured.take()
            );
        }
        c
    }

    /// The value reference of variable `name`, read from the FMI 3.0 modelDescription.xml.
    pub fn vr(&self, name: &str) -> u32 {
        let key = format!("name=\"{name}\" valueReference=\"");
        let at = self
            .xml
            .find(&key)
            .unwrap_or_else(|| panic!("no variable {name}"))
            + key.len();
        let digits: String = self.xml[at..]
            .chars()
            .take_while(char::is_ascii_digit)
            .collect();
        digits.parse().unwrap()
    }

    pub fn get_f64(&self, c: fmi3Instance, name: &str) -> f64 {
        let vr = [self.vr(name)];
        let mut v = [f64::NAN];
        let status = unsafe {
            self.lib
                .fmi3GetFloat64(c, vr.as_ptr(), 1, v.as_mut_ptr(), 1)
        };
        assert_eq!(status, OK, "get {name}: {:?}", self.captured.take());
        v[0]
    }

    pub fn set_f64(&self, c: fmi3Instance, name: &str, value: f64) -> fmi3Status {
        let vr = [self.vr(name)];
        let v = [value];
        unsafe { self.lib.fmi3SetFloat64(c, vr.as_ptr(), 1, v.as_ptr(), 1) }
    }

    /// An Integer (the selectors among them).
    pub fn set_i32(&self, c: fmi3Instance, name: &str, value: i32) -> fmi3Status {
        let vr = [self.vr(name)];
        let v = [value];
        unsafe { self.lib.fmi3SetInt32(c, vr.as_ptr(), 1, v.as_ptr(), 1) }
    }

    pub fn set_i64(&self, c: fmi3Instance, name: &str, value: i64) -> fmi3Status {
        let vr = [self.vr(name)];
        let v = [value];
        unsafe { self.lib.fmi3SetInt64(c, vr.as_ptr(), 1, v.as_ptr(), 1) }
    }

    /// fmi3DoStep; returns the status, terminateSimulation and lastSuccessfulTime.
    pub fn step(&self, c: fmi3Instance, t: f64, h: f64) -> (fmi3Status, bool, f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let status = unsafe {
            self.lib.fmi3DoStep(
                c,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        assert!(
            !event && !early,
            "the FMU never asks for events or returns early"
        );
        (status, terminate, last)
    }
}

impl Drop for Raw3 {
    fn drop(&mut self) {
        // The loaded library stays mapped after its file is unlinked.
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The value of `attribute` of the first `element` in `xml`.
pub fn attribute(xml: &str, element: &str, attribute: &str) -> String {
    let start = xml
        .find(&format!("<{element} "))
        .unwrap_or_else(|| panic!("no <{element}>"));
    let key = format!(" {attribute}=\"");
    let at = xml[start..]
        .find(&key)
        .unwrap_or_else(|| panic!("no {attribute}"))
        + start
        + key.len();
    xml[at..].split('"').next().unwrap().to_string()
}

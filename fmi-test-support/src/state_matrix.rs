//! The check of a standard's state machine through an FMU's C API: every function called in
//! every state an instance can reach, each status compared with the standard's table (which
//! the test encodes, independently of the layer's own masks), an illegal call and a capability
//! that is off logged as such, and the instance left in the error state after an Error status
//! (setters refused, getters answering). The test gives the states, how to reach them and the
//! cells; [`Api`] is each standard's part, implemented here for both loaders.

use crate::capture::Captured;
use crate::fmi2::Raw;
use crate::fmi3::Raw3;
use fmi::fmi2::binding::{self as fmi2, fmi2Component};
use fmi::fmi3::binding::{self as fmi3, fmi3Instance};
use std::fmt::Debug;

/// What the check calls of one standard's C API, besides the cells.
pub trait Api {
    type Instance: Copy;
    const OK: u32;
    const ERROR: u32;
    /// What the FMU logged.
    fn captured(&self) -> &Captured;
    /// The messages logged since the last call, forgotten.
    fn take_messages(&self) -> Vec<String> {
        self.captured()
            .take()
            .into_iter()
            .map(|(_, _, m)| m)
            .collect()
    }
    /// The statuses of setting and then getting the Real (Float64) variable `name`.
    fn set_and_get(&self, instance: Self::Instance, name: &str) -> (u32, u32);
    fn free(&self, instance: Self::Instance);
}

impl Api for Raw {
    type Instance = fmi2Component;
    const OK: u32 = fmi2::fmi2Status_fmi2OK;
    const ERROR: u32 = fmi2::fmi2Status_fmi2Error;
    fn captured(&self) -> &Captured {
        &self.captured
    }
    fn set_and_get(&self, c: fmi2Component, name: &str) -> (u32, u32) {
        let vr = [self.vr(name)];
        let mut out = [0.0];
        // SAFETY: an instance of this library; arrays of the length passed.
        unsafe {
            (
                self.lib.fmi2SetReal(c, vr.as_ptr(), 1, [0.0].as_ptr()),
                self.lib.fmi2GetReal(c, vr.as_ptr(), 1, out.as_mut_ptr()),
            )
        }
    }
    fn free(&self, c: fmi2Component) {
        // SAFETY: an instance of this library, freed once.
        unsafe { self.lib.fmi2FreeInstance(c) }
    }
}

impl Api for Raw3 {
    type Instance = fmi3Instance;
    const OK: u32 = fmi3::fmi3Status_fmi3OK;
    const ERROR: u32 = fmi3::fmi3Status_fmi3Error;
    fn captured(&self) -> &Captured {
        &self.captured
    }
    fn set_and_get(&self, c: fmi3Instance, name: &str) -> (u32, u32) {
        let set = self.set_f64(c, name, 0.0);
        let vr = [self.vr(name)];
        let mut out = [0.0];
        // SAFETY: an instance of this library; arrays of the length passed.
        let get = unsafe {
            self.lib
                .fmi3GetFloat64(c, vr.as_ptr(), 1, out.as_mut_ptr(), 1)
        };
        (set, get)
    }
    fn free(&self, c: fmi3Instance) {
        // SAFETY: an instance of this library, freed once.
        unsafe { self.lib.fmi3FreeInstance(c) }
    }
}

/// The states of the test's instance (Fatal aside: it takes a model that fails on request).
pub trait States<A: Api>: Copy + Debug + PartialEq + 'static {
    const ALL: &'static [Self];
    /// A fresh instance brought into `state`, the log of getting there forgotten.
    fn enter(api: &A, state: Self) -> A::Instance;
}

/// One function of the C API, with the states in which the standard allows it and the status
/// it gives there (a capability that is off can make "allowed" mean Error or Discard).
pub struct Cell<A: Api, S: 'static> {
    pub name: &'static str,
    pub allowed: &'static [S],
    pub status_when_allowed: u32,
    pub call: fn(&A, A::Instance) -> u32,
}

/// Runs every cell in every state, `probe` the Real variable set and got after an Error;
/// returns how many calls were made and what disagreed with the standard, one line each.
pub fn check<A: Api, S: States<A>>(
    api: &A,
    cells: &[Cell<A, S>],
    probe: &str,
) -> (usize, Vec<String>) {
    let mut failures = Vec::new();
    let mut count = 0;
    for cell in cells {
        for &state in S::ALL {
            let c = S::enter(api, state);
            let status = (cell.call)(api, c);
            let allowed = cell.allowed.contains(&state);
            let expected = if allowed {
                cell.status_when_allowed
            } else {
                A::ERROR
            };
            count += 1;
            let name = cell.name;
            if status != expected {
                failures.push(format!(
                    "{name} in {state:?}: got {status}, expected {expected}"
                ));
            }
            let log = api.take_messages();
            let said = |what: &str| log.iter().any(|m| m.contains(&format!("{name}: {what}")));
            if !allowed && !said("illegal call sequence") {
                failures.push(format!(
                    "{name} in {state:?}: no 'illegal call sequence' message: {log:?}"
                ));
            }
            if allowed && expected == A::ERROR && !said("not supported") {
                failures.push(format!(
                    "{name} in {state:?}: no 'not supported' message: {log:?}"
                ));
            }
            if status == A::ERROR {
                let (set, get) = api.set_and_get(c, probe);
                if set != A::ERROR || get != A::OK {
                    failures.push(format!(
                        "{name} in {state:?}: after the Error status, setting {probe} gave {set}, getting it {get}"
                    ));
                }
            }
            api.free(c);
        }
    }
    (count, failures)
}

/// Fails the test with every disagreement [`check`] finds, after checking that
/// `expected_calls` were made.
pub fn assert_agrees<A: Api, S: States<A>>(
    api: &A,
    cells: &[Cell<A, S>],
    probe: &str,
    expected_calls: usize,
) {
    let (count, failures) = check(api, cells, probe);
    assert_eq!(count, expected_calls);
    assert!(
        failures.is_empty(),
        "{} of {count} cells disagree with the standard:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

//! The Model Exchange functions of both standards, over a [`ContinuousModel`]: the importer's
//! solver sets time and states and reads derivatives and event indicators. The hot calls (set
//! time, set states, get derivatives, get event indicators) do not allocate on their success
//! path.

use super::{Instance, Standard, State, Status, call};
use crate::Interface;
use crate::model_exchange::{Array, ContinuousModel, refuse_states};
use crate::raw::{slice, slice_mut};
use crate::text::Num;
use core::ffi::c_void;

impl<S: Standard, M: ContinuousModel> Instance<S, M> {
    /// Refuses an array of the wrong length (or NULL).
    pub fn check_length(
        &self,
        function: &str,
        array: Array,
        null: bool,
        n: usize,
    ) -> Result<(), Status> {
        match array.length_error::<M>(null, n) {
            Some(message) => Err(self.fail(function, Status::Error, &message)),
            None => Ok(()),
        }
    }

    pub fn enter_mode(&mut self, state: State) -> Status {
        self.state = state;
        Status::Ok
    }

    /// The model's event action; returns whether the continuous states changed.
    pub fn update_at_event(&mut self) -> bool {
        let changed = self.model.update_at_event(self.time);
        self.dirty = true;
        changed
    }

    /// SetTime.
    pub fn set_model_time(&mut self, function: &str, time: f64) -> Status {
        if !time.is_finite() {
            return self.fail(
                function,
                Status::Error,
                &format!("time = {} is not a finite number", Num(time)),
            );
        }
        self.time = time;
        self.dirty = true;
        Status::Ok
    }

    /// SetContinuousStates. Non-finite states are refused with Discard (the solver may retry
    /// with a smaller step) and the states are left as they were.
    ///
    /// # Safety
    /// `x` valid for `n` elements.
    pub unsafe fn set_continuous_states(
        &mut self,
        function: &str,
        x: *const f64,
        n: usize,
    ) -> Status {
        if let Err(status) = self.check_length(function, Array::States, x.is_null(), n) {
            return status;
        }
        // SAFETY: `x` holds `n` elements (this function's contract), checked non-null.
        let values = unsafe { slice(x, n) };
        if let Some(message) = refuse_states::<M>(values) {
            return self.fail(function, Status::Discard, &message);
        }
        self.model.set_continuous_states(values);
        self.dirty = true;
        Status::Ok
    }

    /// The functions that fill an array from the model: derivatives, event indicators, states,
    /// nominals. A non-finite result is an Error with the element named, never a silent NaN.
    ///
    /// # Safety
    /// `out` valid for `n` elements.
    pub unsafe fn fill(&mut self, function: &str, array: Array, out: *mut f64, n: usize) -> Status {
        if let Err(status) = self.check_length(function, array, out.is_null(), n) {
            return status;
        }
        self.refresh();
        // SAFETY: `out` holds `n` elements (this function's contract), checked non-null.
        let values = unsafe { slice_mut(out, n) };
        match array.fill(&self.model, self.time, values) {
            Some(message) => self.fail(function, Status::Error, &message),
            None => Status::Ok,
        }
    }
}

/// The frame of a Model Exchange function: [`call`], and the refusal of an instance of another
/// interface where the standard asks for it ([`Standard::NOT_MODEL_EXCHANGE`]).
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn call_model_exchange<S: Standard, M: ContinuousModel>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<S, M>) -> Status,
) -> Status {
    // SAFETY: by the contract above.
    unsafe {
        call::<S, M>(c, function, allowed, |inst| match S::NOT_MODEL_EXCHANGE {
            Some(why) if inst.interface != Interface::ModelExchange => {
                inst.fail(function, Status::Error, why)
            }
            _ => body(inst),
        })
    }
}

/// EnterEventMode.
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn enter_event_mode<S: Standard, M: ContinuousModel>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
) -> Status {
    // SAFETY: by the contract above.
    unsafe { call_model_exchange::<S, M>(c, function, allowed, |i| i.enter_mode(State::EventMode)) }
}

/// EnterContinuousTimeMode.
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn enter_continuous_time_mode<S: Standard, M: ContinuousModel>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
) -> Status {
    let to = State::ContinuousTimeMode;
    // SAFETY: by the contract above.
    unsafe { call_model_exchange::<S, M>(c, function, allowed, |i| i.enter_mode(to)) }
}

/// SetTime.
///
/// # Safety
/// As for `instance_mut`.
pub unsafe fn set_time<S: Standard, M: ContinuousModel>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    time: f64,
) -> Status {
    // SAFETY: by the contract above.
    unsafe {
        call_model_exchange::<S, M>(c, function, allowed, |i| i.set_model_time(function, time))
    }
}

/// SetContinuousStates.
///
/// # Safety
/// As for `instance_mut`; `x` valid for `n` elements.
pub unsafe fn set_continuous_states<S: Standard, M: ContinuousModel>(
    c: *mut c_void,
    function: &str,
    allowed: u16,
    x: *const f64,
    n: usize,
) -> Status {
    // SAFETY: by the contract above.
    unsafe {
        call_model_exchange::<S, M>(c, function, allowed, |i| {
            i.set_continuous_states(function, x, n)
        })
    }
}

/// The functions that fill an array from the model, one per [`Array`].
macro_rules! fill_functions {
    ($($(#[$doc:meta])* $name:ident = $array:expr;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// As for `instance_mut`; `out` valid for `n` elements.
        pub unsafe fn $name<S: Standard, M: ContinuousModel>(
            c: *mut c_void,
            function: &str,
            allowed: u16,
            out: *mut f64,
            n: usize,
        ) -> Status {
            // SAFETY: by the contract above.
            unsafe {
                call_model_exchange::<S, M>(c, function, allowed, |i| {
                    i.fill(function, $array, out, n)
                })
            }
        }
    )*};
}

fill_functions! {
    /// GetDerivatives (FMI 3.0: GetContinuousStateDerivatives).
    get_derivatives = Array::Derivatives;
    /// GetEventIndicators.
    get_event_indicators = Array::EventIndicators;
    /// GetContinuousStates.
    get_continuous_states = Array::States;
    /// GetNominalsOfContinuousStates.
    get_nominals_of_continuous_states = Array::Nominals;
}

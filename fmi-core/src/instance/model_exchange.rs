//! The Model Exchange functions of both standards, over a [`ContinuousModel`]: the importer's
//! solver sets time and states and reads derivatives and event indicators. The hot calls (set
//! time, set states, get derivatives, get event indicators) do not allocate on their success
//! path.

use super::{Instance, Standard, State, Status};
use crate::model_exchange::{Array, ContinuousModel, refuse_states};
use crate::raw::{slice, slice_mut};
use crate::text::Num;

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

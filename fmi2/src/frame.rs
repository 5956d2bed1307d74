//! The frame of every instance function, the same in FMI 2.0 and FMI 3.0: the state check
//! (a call outside the states the function is allowed in is an error, and the instance goes to
//! the error state), the panic guard (a panic is Fatal with a message, never an unwind into C),
//! and the transitions the standards prescribe after an Error or Fatal status. Each layer
//! describes its statuses and states with the two traits below.

use crate::model::ErrorKind;
use crate::panics;
use crate::rules::Refusal;
use core::fmt::Debug;

/// A standard's status type.
pub trait Status: Copy + PartialEq {
    const DISCARD: Self;
    const ERROR: Self;
    const FATAL: Self;

    /// The status of a model's error.
    fn of(kind: ErrorKind) -> Self {
        match kind {
            ErrorKind::Discard => Self::DISCARD,
            ErrorKind::Error => Self::ERROR,
        }
    }

    /// The status of a refused value.
    fn refusing(refusal: Refusal) -> Self {
        match refusal {
            Refusal::Discard => Self::DISCARD,
            Refusal::Error => Self::ERROR,
        }
    }
}

/// A state of a standard's state machine.
pub trait MachineState: Copy + PartialEq + Debug {
    /// The states after an Error and a Fatal status.
    const ERROR: Self;
    const FATAL: Self;
    /// The bit of this state in the masks of allowed states.
    fn bit(self) -> u16;
}

/// An instance of a standard's state machine.
pub trait Machine {
    type Status: Status;
    type State: MachineState;
    fn state_mut(&mut self) -> &mut Self::State;
    fn log(&self, status: Self::Status, message: &str);
}

/// Runs `body` on `instance` if its state is in `allowed`, under the panic guard, and moves it
/// to the error states as the status says.
#[inline]
pub fn run<I: Machine>(
    instance: &mut I,
    function: &str,
    allowed: u16,
    body: impl FnOnce(&mut I) -> I::Status,
) -> I::Status {
    let state = *instance.state_mut();
    if state.bit() & allowed == 0 {
        return illegal_call(instance, function, state);
    }
    match panics::guarded(|| body(&mut *instance)) {
        Ok(status) => {
            if status == I::Status::ERROR {
                *instance.state_mut() = I::State::ERROR;
            } else if status == I::Status::FATAL {
                *instance.state_mut() = I::State::FATAL;
            }
            status
        }
        Err(text) => {
            *instance.state_mut() = I::State::FATAL;
            instance.log(
                I::Status::FATAL,
                &format!("{function}: internal error, the instance is unusable: {text}"),
            );
            I::Status::FATAL
        }
    }
}

#[cold]
fn illegal_call<I: Machine>(instance: &mut I, function: &str, state: I::State) -> I::Status {
    instance.log(
        I::Status::ERROR,
        &format!("{function}: illegal call sequence (the instance is in state {state:?})"),
    );
    if state != I::State::FATAL {
        *instance.state_mut() = I::State::ERROR;
    }
    I::Status::ERROR
}

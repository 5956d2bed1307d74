//! Which messages reach the importer's logger: one rule for both layers, from the standards'
//! text (README, "Logging"):
//!
//! - an error or a fatal error (fmi2Error/fmi3Error, fmi2Fatal/fmi3Fatal) is always reported:
//!   FMI 2.0.4 §2.1.3 says of both that the logger "was called" and has shown the message, and
//!   FMI 3.0 lets error logging be switched off by no setting;
//! - every other message (events, warnings, discards) is debug logging: reported only while its
//!   category (`description::LOG_CATEGORIES`) or `logAll` is enabled. FMI 2.0.4 §2.1.3 on
//!   fmi2Discard: "it is expected that this function has shown the prepared information message
//!   to the user if the FMU was called in debug mode (loggingOn = fmi2True). Otherwise, logger
//!   should not show a message"; §2.1.5: the logger "should only be called for log categories
//!   that were enabled"; FMI 3.0.2 §2.3.1: with loggingOn = fmi3False "the logMessage callback
//!   function must not be called";
//! - `loggingOn` at instantiation enables every category or none; SetDebugLogging then turns
//!   the categories it names (all of them for none named) on or off.
//!
//! What differs between the standards is only what an unknown category name costs; each layer
//! says that.

use crate::description::LOG_CATEGORIES;

/// What a message is. Its category is the one at the same position in `LOG_CATEGORIES`
/// (`logEvents`, `logStatusWarning`, `logStatusDiscard`, `logStatusError`, `logStatusFatal`);
/// the last category, `logAll`, lets every message pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    Event = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Severity {
    /// The severity, and so the log category, of a message with this status.
    pub fn of(status: crate::Status) -> Severity {
        use crate::Status;
        match status {
            Status::Ok => Severity::Event,
            Status::Warning => Severity::Warning,
            Status::Discard => Severity::Discard,
            Status::Error => Severity::Error,
            Status::Fatal => Severity::Fatal,
        }
    }
}

const ALL: usize = LOG_CATEGORIES.len() - 1;

/// The enabled categories, in the order of `LOG_CATEGORIES`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogFilter {
    pub categories: [bool; LOG_CATEGORIES.len()],
}

impl LogFilter {
    /// Every category `on`.
    pub const fn uniform(on: bool) -> Self {
        LogFilter {
            categories: [on; LOG_CATEGORIES.len()],
        }
    }

    /// At instantiation: `loggingOn` enables every category or none.
    pub const fn at_instantiation(logging_on: bool) -> Self {
        Self::uniform(logging_on)
    }

    /// Whether a message of this severity passes: always for errors and fatal errors, else
    /// while its own category or `logAll` is on.
    pub fn passes(&self, severity: Severity) -> bool {
        if matches!(severity, Severity::Error | Severity::Fatal) {
            return true;
        }
        let on = |i: usize| self.categories.get(i).copied().unwrap_or(false);
        on(severity as usize) || on(ALL)
    }

    pub fn events_enabled(&self) -> bool {
        self.passes(Severity::Event)
    }

    /// The names among `names` that are not declared categories.
    pub fn unknown<S: AsRef<str>>(names: &[S]) -> Vec<&str> {
        names
            .iter()
            .map(AsRef::as_ref)
            .filter(|n| !LOG_CATEGORIES.iter().any(|(c, _)| c == n))
            .collect()
    }

    /// The message about `unknown` names, with the declared ones.
    pub fn unknown_message(unknown: &[&str]) -> String {
        let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
        format!(
            "unknown log categories {unknown:?}: this FMU declares {}",
            known.join(", ")
        )
    }

    /// SetDebugLogging: `on` for every category (`names` empty) or for each named one that is
    /// declared; the others keep their setting.
    pub fn set<S: AsRef<str>>(&mut self, on: bool, names: &[S]) {
        if names.is_empty() {
            self.categories = [on; LOG_CATEGORIES.len()];
            return;
        }
        for (category, (name, _)) in self.categories.iter_mut().zip(LOG_CATEGORIES) {
            if names.iter().any(|n| n.as_ref() == *name) {
                *category = on;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn severities_name_their_categories() {
        let names: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
        assert_eq!(
            names,
            [
                "logEvents",
                "logStatusWarning",
                "logStatusDiscard",
                "logStatusError",
                "logStatusFatal",
                "logAll"
            ]
        );
    }

    #[test]
    fn a_category_or_log_all_lets_a_message_pass() {
        let mut f = LogFilter::uniform(false);
        assert!(!f.passes(Severity::Warning));
        f.set(true, &["logStatusWarning"]);
        assert!(f.passes(Severity::Warning) && !f.passes(Severity::Event));
        f.set(true, &["logAll"]);
        assert!(f.passes(Severity::Event) && f.passes(Severity::Discard));
        f.set(false, &[] as &[&str]);
        assert_eq!(f, LogFilter::uniform(false));
        let quiet = LogFilter::at_instantiation(false);
        assert!(!quiet.events_enabled() && !quiet.passes(Severity::Warning));
        assert!(!quiet.passes(Severity::Discard));
        assert!(quiet.passes(Severity::Error) && quiet.passes(Severity::Fatal));
        assert_eq!(
            LogFilter::unknown(&["logEvents", "logNoSuch"]),
            ["logNoSuch"]
        );
    }
}

//! Which of the declared log categories (`description::LOG_CATEGORIES`) reach the importer's
//! logger: one filter per instance, for both layers. What differs between the standards is
//! only where it starts and what an unknown category name costs; each layer says that.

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

const EVENTS: usize = Severity::Event as usize;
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

    /// Events (and `logAll`) as `events` says, every status category on.
    pub const fn statuses_on(events: bool) -> Self {
        let mut categories = [true; LOG_CATEGORIES.len()];
        categories[EVENTS] = events;
        categories[ALL] = events;
        LogFilter { categories }
    }

    /// Whether a message of this severity passes: its own category or `logAll` is on.
    pub fn passes(&self, severity: Severity) -> bool {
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
        let s = LogFilter::statuses_on(false);
        assert!(!s.events_enabled() && s.passes(Severity::Error) && s.passes(Severity::Warning));
        assert_eq!(
            LogFilter::unknown(&["logEvents", "logNoSuch"]),
            ["logNoSuch"]
        );
    }
}

//! The clock a whole job runs against: grounding reads it every few rows and
//! the SAT solvers between conflicts, so every stage stops at the same instant.

use std::time::{Duration, Instant};

/// A point in time after which the job stops, with the timeout it came from
/// (for messages); or none.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Deadline(Option<(Instant, Duration)>);

impl Deadline {
    /// No deadline.
    pub const NONE: Deadline = Deadline(None);

    /// The point `timeout` after `start`; a timeout beyond what the clock can
    /// represent (hundreds of years) means no deadline.
    pub fn from(start: Instant, timeout: Option<Duration>) -> Deadline {
        Deadline(timeout.and_then(|t| start.checked_add(t).map(|at| (at, t))))
    }

    /// The point `timeout` from now.
    pub fn after(timeout: Option<Duration>) -> Deadline {
        Deadline::from(Instant::now(), timeout)
    }

    /// True when there is a deadline at all.
    pub fn is_set(&self) -> bool {
        self.0.is_some()
    }

    /// True once the deadline is reached; never when there is none.
    pub fn passed(&self) -> bool {
        self.0.is_some_and(|(at, _)| Instant::now() >= at)
    }

    /// The timeout the deadline was set from.
    pub fn timeout(&self) -> Option<Duration> {
        self.0.map(|(_, t)| t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_deadline_passes_and_keeps_its_timeout() {
        let passed = Deadline::from(Instant::now(), Some(Duration::ZERO));
        assert!(passed.is_set() && passed.passed());
        assert_eq!(passed.timeout(), Some(Duration::ZERO));
        let later = Deadline::after(Some(Duration::from_secs(3600)));
        assert!(later.is_set() && !later.passed());
        assert!(!Deadline::NONE.passed() && !Deadline::NONE.is_set());
        assert_eq!(Deadline::after(Some(Duration::MAX)), Deadline::NONE, "beyond the clock: none");
    }
}

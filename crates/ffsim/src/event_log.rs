//! A bounded record of events: the first [`EVENTS_KEPT`] in full, and a
//! count of every event per kind, so a run that repeats one failure a
//! million times keeps a small summary and still says how often it happened.
//! Used by the flight software (its gain failures, its guidance) and by the
//! runner (keep-out, guidance events, divergence).

use std::collections::BTreeMap;

/// Events kept in full.
pub const EVENTS_KEPT: usize = 20;

/// What an event must say of itself.
pub trait Event {
    /// Its kind, as counted in summaries (`"gain_update_failed"`, …).
    fn kind(&self) -> &'static str;
}

/// The first events and the counts per kind.
#[derive(Debug, Clone, PartialEq)]
pub struct EventLog<E> {
    kept: Vec<E>,
    counts: BTreeMap<&'static str, u64>,
    total: u64,
}

impl<E> Default for EventLog<E> {
    fn default() -> Self {
        Self { kept: Vec::with_capacity(EVENTS_KEPT), counts: BTreeMap::new(), total: 0 }
    }
}

impl<E: Event> EventLog<E> {
    /// Record one event.
    pub fn push(&mut self, event: E) {
        *self.counts.entry(event.kind()).or_insert(0) += 1;
        self.total += 1;
        if self.kept.len() < EVENTS_KEPT {
            self.kept.push(event);
        }
    }

    /// The first events.
    pub fn kept(&self) -> &[E] {
        &self.kept
    }

    /// How many of each kind.
    pub fn counts(&self) -> &BTreeMap<&'static str, u64> {
        &self.counts
    }

    /// How many of `kind`.
    pub fn count(&self, kind: &str) -> u64 {
        self.counts.get(kind).copied().unwrap_or(0)
    }

    /// How many in all.
    pub fn total(&self) -> u64 {
        self.total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq)]
    struct E(&'static str, u32);
    impl Event for E {
        fn kind(&self) -> &'static str {
            self.0
        }
    }

    #[test]
    fn keeps_the_first_and_counts_all() {
        let mut log = EventLog::default();
        for k in 0..100 {
            log.push(E(if k % 3 == 0 { "a" } else { "b" }, k));
        }
        assert_eq!(log.kept().len(), EVENTS_KEPT);
        assert_eq!(log.kept()[0], E("a", 0));
        assert_eq!((log.count("a"), log.count("b"), log.count("c"), log.total()), (34, 66, 0, 100));
    }
}

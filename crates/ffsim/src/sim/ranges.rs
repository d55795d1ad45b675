//! Range statistics of the deputies over the output rows, and the first and
//! last rows (for the summary).

use super::snapshot::Snapshot;
use super::summary::{ControlSummary, DeputySummary, DisturbanceSummary};

/// Range statistics over the recorded rows.
#[derive(Debug, Default)]
pub(super) struct RangeTracker {
    /// The first and last rows.
    first: Option<Snapshot>,
    pub(super) last: Option<Snapshot>,
    min: Vec<f64>,
    max: Vec<f64>,
}

impl RangeTracker {
    /// Takes the row over (it is kept as the last one): no copy per row.
    pub(super) fn update(&mut self, snapshot: Snapshot) {
        let ranges = snapshot.deputies.iter().map(|d| d.position_hill.norm());
        if self.first.is_none() {
            self.first = Some(snapshot.clone());
            self.min = ranges.clone().collect();
            self.max = ranges.collect();
        } else {
            for (i, r) in ranges.enumerate() {
                self.min[i] = self.min[i].min(r);
                self.max[i] = self.max[i].max(r);
            }
        }
        self.last = Some(snapshot);
    }

    pub(super) fn deputy(
        &self,
        index: usize,
        name: String,
        control: Option<ControlSummary>,
        disturbances: DisturbanceSummary,
    ) -> DeputySummary {
        let pick = |s: &Option<Snapshot>| s.as_ref().map(|s| s.deputies[index]);
        let (first, last) = (pick(&self.first), pick(&self.last));
        DeputySummary {
            name,
            initial_range_m: first.map_or(f64::NAN, |d| d.position_hill.norm()),
            final_range_m: last.map_or(f64::NAN, |d| d.position_hill.norm()),
            min_range_m: self.min.get(index).copied().unwrap_or(f64::NAN),
            max_range_m: self.max.get(index).copied().unwrap_or(f64::NAN),
            final_position_hill_m: last.map_or([f64::NAN; 3], |d| d.position_hill.into()),
            final_velocity_hill_m_s: last.map_or([f64::NAN; 3], |d| d.velocity_hill.into()),
            control,
            disturbances,
        }
    }
}

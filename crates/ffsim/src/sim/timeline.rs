//! The run's one ordered queue of integration boundaries (DESIGN §2):
//! output times, control ticks, guidance events (the start and end of
//! transfers and slews) and actuator switching edges, each landed on exactly
//! by the integrator. The force and torque models' own discontinuities are
//! asked for interval by interval (`FormationDynamics::switching_times`) by
//! the runner.
//!
//! Nothing is listed ahead: output times `kΔ` (and the duration, always the
//! last) and ticks `kP` before the end are generated as the run reaches them
//! (computed as k·Δ, never accumulated), so a run of 10¹² s costs no memory
//! before it starts. Boundaries within [`COINCIDENT_ULPS`] units in the last
//! place of each other (the rounding of k·Δ against j·P) are one, at the
//! earliest of them (an output's own time when it is one of them); anything
//! farther apart — a thruster edge half a millisecond after a tick at
//! t = 10⁶ s — stays a boundary of its own.

/// Two boundaries closer than this many units in the last place of
/// max(|t|, 1 s) are one.
pub const COINCIDENT_ULPS: f64 = 64.0;

/// What happens at a boundary.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Boundary {
    /// s since the epoch.
    pub time_s: f64,
    /// An output row is written.
    pub output: bool,
    /// The controlled deputies' flight software ticks.
    pub tick: bool,
    /// A guidance event (see [`Timeline::guidance_events_at`]).
    pub guidance: bool,
    /// An actuator switching edge.
    pub edge: bool,
}

/// The output times `0, Δ, 2Δ, …` up to the duration, which is always the
/// last (computed as `kΔ`, never accumulated).
pub fn output_times(duration_s: f64, interval_s: f64) -> impl Iterator<Item = f64> {
    let whole = (duration_s / interval_s * (1.0 + 1e-12)).floor() as u64;
    let last_is_whole = (whole as f64 * interval_s - duration_s).abs() <= 1e-9 * duration_s;
    (0..=whole)
        .map(move |k| if k == whole && last_is_whole { duration_s } else { (k as f64 * interval_s).min(duration_s) })
        .chain((!last_is_whole).then_some(duration_s))
}

/// The flight-software ticks `0, P, 2P, …` before the end of the run
/// (computed as `kP`, never accumulated).
pub fn tick_times(duration_s: f64, period_s: f64) -> impl Iterator<Item = f64> {
    (0u64..).map(move |k| k as f64 * period_s).take_while(move |t| *t < duration_s * (1.0 - 1e-12))
}

/// The queue.
pub struct Timeline {
    outputs: std::iter::Peekable<Box<dyn Iterator<Item = f64> + Send>>,
    ticks: std::iter::Peekable<Box<dyn Iterator<Item = f64> + Send>>,
    /// Guidance event times in order, and the next one.
    guidance: Vec<f64>,
    next_guidance: usize,
    /// Pending actuator edges, in order.
    edges: Vec<f64>,
    duration_s: f64,
}

impl std::fmt::Debug for Timeline {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Timeline").field("duration_s", &self.duration_s).field("edges", &self.edges).finish()
    }
}

/// Whether `a` and `b` are one boundary.
pub fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= COINCIDENT_ULPS * f64::EPSILON * a.abs().max(b.abs()).max(1.0)
}

impl Timeline {
    /// Outputs every `output_interval_s`, ticks every `tick_period_s` (none
    /// when `None`), guidance events at `guidance_times` (any order; those
    /// outside [0, duration) are dropped).
    pub fn new(
        duration_s: f64,
        output_interval_s: f64,
        tick_period_s: Option<f64>,
        guidance_times: impl IntoIterator<Item = f64>,
    ) -> Self {
        let outputs: Box<dyn Iterator<Item = f64> + Send> = Box::new(output_times(duration_s, output_interval_s));
        let ticks: Box<dyn Iterator<Item = f64> + Send> = match tick_period_s {
            Some(p) => Box::new(tick_times(duration_s, p)),
            None => Box::new(std::iter::empty()),
        };
        let mut guidance: Vec<f64> = guidance_times.into_iter().filter(|t| *t >= 0.0 && *t < duration_s).collect();
        guidance.sort_by(f64::total_cmp);
        guidance.dedup_by(|a, b| same(*a, *b));
        Self {
            outputs: outputs.peekable(),
            ticks: ticks.peekable(),
            guidance,
            next_guidance: 0,
            edges: Vec::new(),
            duration_s,
        }
    }

    /// Add an actuator switching edge (ignored outside (now, duration)).
    pub fn add_edge(&mut self, time_s: f64, now_s: f64) {
        if time_s > now_s && time_s < self.duration_s && !same(time_s, now_s) {
            let at = self.edges.partition_point(|t| *t < time_s);
            self.edges.insert(at, time_s);
        }
    }

    /// The time of the next boundary, if any.
    pub fn peek_time(&mut self) -> Option<f64> {
        [
            self.outputs.peek().copied(),
            self.ticks.peek().copied(),
            self.guidance.get(self.next_guidance).copied(),
            self.edges.first().copied(),
        ]
        .into_iter()
        .flatten()
        .min_by(f64::total_cmp)
    }

    /// The next boundary, with everything that coincides with it.
    pub fn next_boundary(&mut self) -> Option<Boundary> {
        let earliest = self.peek_time()?;
        let mut b = Boundary { time_s: earliest, ..Default::default() };
        if let Some(o) = self.outputs.peek().copied().filter(|o| same(*o, earliest)) {
            self.outputs.next();
            b.output = true;
            // The output's own time (the duration, k·Δ) wins.
            b.time_s = o;
        }
        if self.ticks.peek().is_some_and(|k| same(*k, earliest)) {
            self.ticks.next();
            b.tick = true;
        }
        while self.guidance.get(self.next_guidance).is_some_and(|g| same(*g, earliest)) {
            self.next_guidance += 1;
            b.guidance = true;
        }
        while self.edges.first().is_some_and(|e| same(*e, earliest)) {
            self.edges.remove(0);
            b.edge = true;
        }
        Some(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_times_land_on_the_duration() {
        let times: Vec<f64> = output_times(600.0, 60.0).collect();
        assert_eq!(times.len(), 11);
        assert_eq!(times[10], 600.0);
        assert_eq!(output_times(100.0, 30.0).collect::<Vec<_>>(), vec![0.0, 30.0, 60.0, 90.0, 100.0]);
        assert_eq!(output_times(0.3, 0.1).collect::<Vec<_>>().len(), 4);
        assert_eq!(output_times(10.0, 60.0).collect::<Vec<_>>(), vec![0.0, 10.0]);
    }

    /// Outputs, ticks, guidance events and edges merged in order, coincident
    /// ones as one boundary.
    #[test]
    fn boundaries_merge_in_time_order() {
        let mut t = Timeline::new(10.0, 5.0, Some(2.0), [3.0, 6.0, 0.0, 11.0, -1.0]);
        let mut seen = Vec::new();
        while let Some(b) = t.next_boundary() {
            if b.time_s == 4.0 {
                t.add_edge(4.5, 4.0);
                t.add_edge(20.0, 4.0);
            }
            seen.push((b.time_s, b.output, b.tick, b.guidance, b.edge));
        }
        assert_eq!(
            seen,
            vec![
                (0.0, true, true, true, false),
                (2.0, false, true, false, false),
                (3.0, false, false, true, false),
                (4.0, false, true, false, false),
                (4.5, false, false, false, true),
                (5.0, true, false, false, false),
                (6.0, false, true, true, false),
                (8.0, false, true, false, false),
                (10.0, true, false, false, false),
            ]
        );
    }

    /// Near t = 10⁶ s an edge 0.5 ms after a tick is its own boundary; the
    /// rounding of k·Δ against j·P is not.
    #[test]
    fn the_coincidence_tolerance_is_a_few_ulps() {
        let t = 1e6;
        assert!(!same(t, t + 5e-4));
        assert!(same(t, t + 4.0 * f64::EPSILON * t));
        assert!(same(12345.0 * 0.1, 1234.5));
    }

    /// A huge run lists nothing ahead: the first boundaries come at once.
    #[test]
    fn nothing_is_listed_ahead() {
        let mut t = Timeline::new(1e15, 1e-3, Some(1e-3), []);
        for k in 0..1000 {
            let b = t.next_boundary().unwrap();
            assert!(b.output && b.tick && (b.time_s - k as f64 * 1e-3).abs() < 1e-12);
        }
    }
}

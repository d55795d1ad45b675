//! What the thrusters did over the time actually flown: per thruster its
//! on-time, pulses and impulse; for the set its propellant, delta-v and
//! how often the command was beyond authority.
//!
//! Over a flown piece of length Δt of a segment with delivered thrusts fᵢ
//! (constant there) from mass m:
//!
//! ```text
//! impulseᵢ += fᵢ Δt,   propellant += Σ fᵢ Δt / (Ispᵢ g₀),   Δv += Σ fᵢ Δt / m
//! ```
//!
//! Δv counts every firing, also those that only make torque (the thesis's
//! "impulse consumption"); the truth's mass changes by exactly the
//! propellant (its rate is the same sum, integrated exactly over a
//! constant segment). A pulse is a closed → open transition of the valve
//! between flown pieces; a thruster open across a tick keeps its pulse.

use serde::Serialize;

/// One thruster's use.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ThrusterUse {
    /// Time with the valve open (commanded on), s.
    pub on_time_s: f64,
    /// Closed → open transitions.
    pub pulses: u64,
    /// Delivered impulse, N·s.
    pub impulse_n_s: f64,
}

/// The use of a thruster set.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ThrusterUsage {
    /// Propellant spent, kg.
    pub propellant_kg: f64,
    /// Σ impulse / mass over the firings, m/s.
    pub delta_v_m_s: f64,
    /// Fraction of the ticks whose command was beyond authority (scaled down).
    pub thrust_saturation_fraction: f64,
    /// Ticks whose command was scaled down, and ticks.
    pub saturated_ticks: u64,
    pub ticks: u64,
    pub thrusters: Vec<ThrusterUse>,
    #[serde(skip)]
    open: Vec<bool>,
}

impl ThrusterUsage {
    /// Nothing used yet, `thrusters` thrusters.
    pub fn new(thrusters: usize) -> Self {
        Self { thrusters: vec![ThrusterUse::default(); thrusters], open: vec![false; thrusters], ..Self::default() }
    }

    /// Σ on-time of every thruster, s.
    pub fn total_on_time_s(&self) -> f64 {
        self.thrusters.iter().map(|u| u.on_time_s).sum()
    }

    /// Σ pulses of every thruster.
    pub fn total_pulses(&self) -> u64 {
        self.thrusters.iter().map(|u| u.pulses).sum()
    }

    /// A tick's command, scaled down (`saturated`) or not.
    pub fn record_tick(&mut self, saturated: bool) {
        self.ticks += 1;
        self.saturated_ticks += u64::from(saturated);
        self.thrust_saturation_fraction = self.saturated_ticks as f64 / self.ticks as f64;
    }

    /// A flown piece (module documentation): `thrusts` and `open` of the
    /// segment, `flows` the thrusters' 1/(Isp g₀), kg/s/N.
    pub fn record(&mut self, thrusts: &[f64], open: &[bool], flows: &[f64], duration_s: f64, mass_kg: f64) {
        if duration_s.is_nan() || duration_s <= 0.0 {
            return;
        }
        let mut total = 0.0;
        for (i, u) in self.thrusters.iter_mut().enumerate() {
            let impulse = thrusts[i] * duration_s;
            u.impulse_n_s += impulse;
            self.propellant_kg += impulse * flows[i];
            total += impulse;
            if open[i] {
                u.on_time_s += duration_s;
                u.pulses += u64::from(!self.open[i]);
            }
            self.open[i] = open[i];
        }
        self.delta_v_m_s += total / mass_kg;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pulses_count_openings_and_a_firing_across_pieces_is_one() {
        let mut u = ThrusterUsage::new(2);
        let flows = [0.5, 1.0];
        u.record(&[1.0, 0.0], &[true, false], &flows, 2.0, 10.0);
        u.record(&[1.0, 2.0], &[true, true], &flows, 1.0, 10.0);
        u.record(&[0.0, 0.0], &[false, false], &flows, 1.0, 10.0);
        u.record(&[3.0, 0.0], &[true, false], &flows, 1.0, 10.0);
        assert_eq!(u.thrusters[0], ThrusterUse { on_time_s: 4.0, pulses: 2, impulse_n_s: 6.0 });
        assert_eq!(u.thrusters[1], ThrusterUse { on_time_s: 1.0, pulses: 1, impulse_n_s: 2.0 });
        assert_eq!(u.propellant_kg, 6.0 * 0.5 + 2.0);
        assert_eq!((u.total_on_time_s(), u.total_pulses()), (5.0, 3));
        assert_eq!(u.delta_v_m_s, 0.8);
        u.record_tick(true);
        u.record_tick(false);
        assert_eq!(u.thrust_saturation_fraction, 0.5);
    }
}

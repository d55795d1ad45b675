//! From a thruster's commanded mean thrust over a control period to its
//! firing: a level held from the tick for an on-time (DESIGN §6.5).
//!
//! With the period P and the duty cycle δ ∈ (0, 1], the thruster may fire
//! only in the window [t_k, t_k + δP). For a commanded mean thrust f̄
//! (impulse f̄P):
//!
//! - **throttled**: the level L = f̄/δ over the whole window (the duty
//!   cycle's rescaling keeps the impulse); L rounded to the resolution;
//!   below f_min it fires at f_min for t = f̄P/f_min instead (PWM at the
//!   minimum level, impulse kept);
//! - **pulsed**: at f_max for t = f̄P/f_max (pulse-width modulation).
//!
//! Saturation is the caller's ([`super::thrusters`]): f̄ ≤ δ f_max here.
//! A firing shorter than the minimum on-time t_min is quantised to the
//! minimum impulse bit: without the Schmitt trigger to the nearer of 0 and
//! t_min (t ≥ t_min/2 fires t_min); with it, a thruster that did not fire
//! in the previous period starts only at t ≥ t_min, and one that did keeps
//! firing (t_min) down to t ≥ t_min/2 — a dead band with hysteresis against
//! chattering (Wie, "Space Vehicle Dynamics and Control", 2nd ed., §7.4).
//! The delivered impulse is therefore the commanded one except for the
//! resolution and the minimum-impulse quantisation (tested).

use super::thruster::{Firing, ThrusterModel};

/// A thruster's firing in one period: `level_n` from the tick for `on_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    /// Thrust while on, N.
    pub level_n: f64,
    /// On-time from the tick, s (0: off).
    pub on_s: f64,
}

impl Pulse {
    pub const OFF: Pulse = Pulse { level_n: 0.0, on_s: 0.0 };

    /// The commanded impulse, N·s.
    pub fn impulse(&self) -> f64 {
        self.level_n * self.on_s
    }
}

/// How the period is modulated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// The control period P, s.
    pub period_s: f64,
    /// δ ∈ (0, 1].
    pub duty_cycle: f64,
    /// Whether the minimum on-time has the Schmitt trigger's hysteresis.
    pub schmitt_trigger: bool,
}

impl Window {
    /// δP, s.
    pub fn length_s(&self) -> f64 {
        self.duty_cycle * self.period_s
    }
}

/// The firing of a thruster of `model` for the mean thrust `mean_n`
/// (≥ 0, ≤ δ f_max) over `window`; `was_firing`: it fired in the previous
/// period (for the Schmitt trigger).
pub fn modulate(mean_n: f64, model: &ThrusterModel, window: &Window, was_firing: bool) -> Pulse {
    if mean_n.is_nan() || mean_n <= 0.0 {
        return Pulse::OFF;
    }
    let impulse = mean_n * window.period_s;
    let w = window.length_s();
    let pulse = match model.firing {
        Firing::Pulsed => Pulse { level_n: model.max_thrust_n, on_s: impulse / model.max_thrust_n },
        Firing::Throttled => {
            let level = quantise(mean_n / window.duty_cycle, model.resolution_n).min(model.max_thrust_n);
            if level >= model.min_thrust_n && level > 0.0 {
                Pulse { level_n: level, on_s: w }
            } else if model.min_thrust_n > 0.0 {
                Pulse { level_n: model.min_thrust_n, on_s: impulse / model.min_thrust_n }
            } else {
                Pulse::OFF
            }
        }
    };
    let on_s = minimum_on_time(pulse.on_s.min(w), model.min_on_time_s, window.schmitt_trigger, was_firing).min(w);
    if on_s > 0.0 {
        Pulse { level_n: pulse.level_n, on_s }
    } else {
        Pulse::OFF
    }
}

/// `value` to the nearest multiple of `step` (0: unchanged).
fn quantise(value: f64, step: f64) -> f64 {
    if step > 0.0 {
        (value / step).round() * step
    } else {
        value
    }
}

/// The on-time `t` after the minimum on-time `t_min` (module documentation).
fn minimum_on_time(t: f64, t_min: f64, schmitt: bool, was_firing: bool) -> f64 {
    if t >= t_min {
        return t;
    }
    let fires = if schmitt && !was_firing { false } else { t >= 0.5 * t_min };
    if fires {
        t_min
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::super::thruster::ThrusterPreset;
    use super::*;

    const WINDOW: Window = Window { period_s: 1.0, duty_cycle: 1.0, schmitt_trigger: false };

    /// Without quantisation the firing's impulse is the commanded one.
    #[test]
    fn the_impulse_is_kept_by_throttling_duty_cycle_and_pwm() {
        let mut feep = ThrusterPreset::Feep.model();
        feep.resolution_n = 0.0;
        for duty in [1.0, 0.5, 0.2] {
            let w = Window { duty_cycle: duty, ..WINDOW };
            let p = modulate(12e-6, &feep, &w, false);
            assert_eq!(p.on_s, duty);
            assert!((p.impulse() - 12e-6).abs() <= 1e-21, "{p:?}");
            assert!((p.level_n - 12e-6 / duty).abs() <= 1e-20);
        }
        // Hall below its minimum: PWM at 5 mN for 0.4 s gives 2 mN·s.
        let mut hall = ThrusterPreset::Hall.model();
        hall.resolution_n = 0.0;
        let p = modulate(2e-3, &hall, &WINDOW, false);
        assert_eq!(p.level_n, 5e-3);
        assert!((p.on_s - 0.4).abs() < 1e-15);
        // Hydrazine: 1 N for 37 ms gives 37 mN·s.
        let p = modulate(37e-3, &ThrusterPreset::Hydrazine.model(), &Window { period_s: 1.0, ..WINDOW }, false);
        assert_eq!(p.level_n, 1.0);
        assert!((p.on_s - 0.037).abs() < 1e-15);
    }

    #[test]
    fn the_resolution_rounds_the_level() {
        let feep = ThrusterPreset::Feep.model(); // 0.1 µN steps
        let p = modulate(12.34e-6, &feep, &WINDOW, false);
        assert!((p.level_n - 12.3e-6).abs() < 1e-18);
        assert_eq!(modulate(0.04e-6, &feep, &WINDOW, false), Pulse::OFF);
    }

    /// Minimum impulse bit: 20 ms at 1 N; 12 ms rounds up, 8 ms drops;
    /// the trigger starts only at 20 ms and holds down to 10 ms.
    #[test]
    fn short_firings_are_quantised_to_the_minimum_impulse_bit() {
        let h = ThrusterPreset::Hydrazine.model();
        let pwm = |mean: f64, schmitt: bool, was: bool| {
            modulate(mean, &h, &Window { schmitt_trigger: schmitt, ..WINDOW }, was).on_s
        };
        assert_eq!(pwm(12e-3, false, false), 0.02);
        assert_eq!(pwm(8e-3, false, false), 0.0);
        assert_eq!(pwm(12e-3, true, false), 0.0);
        assert_eq!(pwm(12e-3, true, true), 0.02);
        assert_eq!(pwm(8e-3, true, true), 0.0);
        assert!((pwm(25e-3, true, false) - 0.025).abs() < 1e-15);
    }

    #[test]
    fn zero_or_bad_commands_do_not_fire() {
        let h = ThrusterPreset::Hydrazine.model();
        for mean in [0.0, -1.0, f64::NAN] {
            assert_eq!(modulate(mean, &h, &WINDOW, true), Pulse::OFF);
        }
    }
}

//! A set of body-fixed thrusters as the deputy's actuators (DESIGN §6.5):
//! from the flight software's command to each thruster's delivered thrust
//! over the control period, as constant segments whose starts are the
//! integration boundaries of the runner.
//!
//! Per tick:
//!
//! 1. **Mean thrusts** f̄ᵢ ≥ 0 over the period. `coupled`: the command is
//!    one signed level per opposed pair ([`super::layout`]): u > 0 fires the
//!    pair's first thruster with u, u < 0 the second with −u. `allocated`:
//!    the command is the body wrench [F; τ], turned into thrusts by the
//!    minimum-propellant allocation within bounds ([`super::allocation`]),
//!    on the flight software's model of the geometry (nominal directions,
//!    its centre of mass).
//! 2. **Saturation**, direction-preserving: a command beyond authority
//!    (some f̄ᵢ above δ f_max,ᵢ) is scaled down as a whole, f̄ ← s f̄ with the
//!    largest s ≤ 1 within bounds, so the wrench keeps its direction. Such a
//!    tick counts in `thrust_saturation_fraction`.
//! 3. **Modulation** of each thruster inside the period ([`super::modulation`]):
//!    duty cycle, throttling or pulse width, minimum thrust, resolution,
//!    minimum on-time, Schmitt trigger. Every valve opening is at the tick,
//!    every closing an edge; edges closer than `MERGE_FRACTION` × P are one.
//! 4. **The hardware** over each segment [a, b): the commanded level cᵢ
//!    (level while open, else 0) passes the first-order lag τ ḟ = c − f,
//!    represented by its exact mean over the segment,
//!    `f̄_seg = c + (f_a − c)(τ/h)(1 − e^{−h/τ})`, h = b − a, with the lag's
//!    state carried exactly to b (the impulse is exact; the shape inside a
//!    segment is its mean); then the static scale-factor error (1 + εᵢ),
//!    and, while open, white noise at the period (one normal deviate of σᵢ
//!    per thruster per period, held while it is open, so that a thruster's
//!    noise does not depend on the others' edges), clipped at zero. The truth applies `F = Σ fᵢ dᵢ'` and
//!    `τ = Σ fᵢ (rᵢ − r_cm) × dᵢ'` with dᵢ' the misaligned directions about
//!    the true centre of mass, and `ṁ = −Σ fᵢ / (Ispᵢ g₀)`.
//!
//! With a tank position the true centre of mass moves as propellant is
//! spent ([`Tank::centre_of_mass`]) and the arms follow it at every tick;
//! the flight software keeps the centre of mass it was given.
//!
//! Dispersions (misalignment, scale) are drawn once from the seed's stream
//! 0, the noise from its stream 1: the same seed, the same hardware and
//! noise.

use super::allocation::{AllocationError, Allocator};
use super::layout::{opposed_pairs, wrench_matrix, LayoutKind, OpposedPair};
use super::modulation::{modulate, Pulse, Window};
use super::thruster::Thruster;
use super::usage::ThrusterUsage;
use super::{Actuators, Schedule, Segment};
use crate::gnc::command::Command;
use crate::random::SeededRng;
use nalgebra::{Vector3, Vector6};

/// Edges closer than this fraction of the period are merged.
pub const MERGE_FRACTION: f64 = 1e-9;

/// `control`: how the flight software's inputs map to the thrusters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlMode {
    /// One signed input per opposed pair, in the SDRE's B (the thesis's coupled OACS).
    Coupled,
    /// A body wrench, allocated to the thrusters.
    Allocated,
}

impl ControlMode {
    pub fn name(self) -> &'static str {
        match self {
            Self::Coupled => "coupled",
            Self::Allocated => "allocated",
        }
    }
}

/// A deputy's thruster set as configured.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrusterSet {
    /// The thrusters, nominal geometry.
    pub thrusters: Vec<Thruster>,
    /// The true centre of mass in body axes from the layout origin, m.
    pub centre_of_mass_body_m: Vector3<f64>,
    /// The centre of mass the allocation assumes (the flight software's), m.
    pub model_centre_of_mass_body_m: Vector3<f64>,
    /// Where the propellant is (body axes, m) and the mass at the epoch
    /// (kg): the true centre of mass moves as it is spent,
    /// `r_cm = (m₀ r_cm,0 − Δm r_tank)/(m₀ − Δm)` (none: it does not).
    pub tank: Option<Tank>,
    pub control: ControlMode,
    /// δ ∈ (0, 1].
    pub duty_cycle: f64,
    pub schmitt_trigger: bool,
    /// Seed of the dispersions and the noise.
    pub seed: u64,
    /// For the summary: the preset named (`custom` if none) and the layout.
    pub preset: &'static str,
    pub layout: LayoutKind,
}

/// The propellant tank: its position and the mass at the epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tank {
    pub position_body_m: Vector3<f64>,
    pub epoch_mass_kg: f64,
}

impl Tank {
    /// The centre of mass after `spent_kg` of propellant, from `initial`
    /// (the centre of mass at the epoch).
    pub fn centre_of_mass(&self, initial: &Vector3<f64>, spent_kg: f64) -> Vector3<f64> {
        let m = self.epoch_mass_kg - spent_kg;
        if m.is_nan() || m <= 0.0 {
            return *initial;
        }
        (initial * self.epoch_mass_kg - self.position_body_m * spent_kg) / m
    }
}

/// The set cannot be flown.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ThrusterSetupError {
    #[error("control = \"coupled\" needs opposed pairs: thruster {0} has no thruster pushing the opposite way (use control = \"allocated\")")]
    Unpaired(usize),
    #[error("the allocation: {0}")]
    Allocation(#[from] AllocationError),
}

/// How the commands reach the thrusters.
#[derive(Debug, Clone)]
enum Mapping {
    Pairs(Vec<OpposedPair>),
    Allocation(Box<Allocator>),
}

/// The thrusters in the loop (module documentation).
#[derive(Debug, Clone)]
pub struct Thrusters {
    set: ThrusterSet,
    mapping: Mapping,
    /// The hardware: misaligned directions, torque arms about the true
    /// centre of mass, 1 + scale error, 1/(Isp g₀).
    directions: Vec<Vector3<f64>>,
    arms: Vec<Vector3<f64>>,
    scales: Vec<f64>,
    flows: Vec<f64>,
    noise: SeededRng,
    /// This period's noise deviate per thruster, N.
    noise_now: Vec<f64>,
    /// Each thruster's lagged level now, N, and whether it fired last period.
    lagged: Vec<f64>,
    fired: Vec<bool>,
    /// Work buffers.
    mean: Vec<f64>,
    pulses: Vec<Pulse>,
    bounds: Vec<f64>,
    usage: ThrusterUsage,
}

impl Thrusters {
    /// The set, its allocation about the flight software's centre of mass.
    pub fn new(set: ThrusterSet) -> Result<Self, ThrusterSetupError> {
        let n = set.thrusters.len();
        let mapping = match set.control {
            ControlMode::Coupled => {
                Mapping::Pairs(opposed_pairs(&set.thrusters).map_err(ThrusterSetupError::Unpaired)?)
            }
            ControlMode::Allocated => {
                let w = wrench_matrix(&set.thrusters, &set.model_centre_of_mass_body_m);
                let bounds = set.thrusters.iter().map(|t| set.duty_cycle * t.model.max_thrust_n).collect();
                let costs = set.thrusters.iter().map(Thruster::flow_per_newton).collect();
                Mapping::Allocation(Box::new(Allocator::new(w, bounds, costs)?))
            }
        };
        let mut dispersions = SeededRng::stream(set.seed, 0);
        let (mut directions, mut scales) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for t in &set.thrusters {
            directions.push(misaligned(&t.direction_body, t.model.misalignment_deg.to_radians(), &mut dispersions));
            scales.push(1.0 + t.model.scale_error * dispersions.normal());
        }
        let mut thrusters = Self {
            flows: set.thrusters.iter().map(Thruster::flow_per_newton).collect(),
            noise: SeededRng::stream(set.seed, 1),
            noise_now: vec![0.0; n],
            mapping,
            directions,
            arms: vec![Vector3::zeros(); n],
            scales,
            lagged: vec![0.0; n],
            fired: vec![false; n],
            mean: vec![0.0; n],
            pulses: vec![Pulse::OFF; n],
            bounds: Vec::with_capacity(n + 2),
            usage: ThrusterUsage::new(n),
            set,
        };
        let centre_of_mass = thrusters.set.centre_of_mass_body_m;
        thrusters.place_arms(&centre_of_mass);
        Ok(thrusters)
    }

    /// The hardware's torque arms about `centre_of_mass_body_m`.
    fn place_arms(&mut self, centre_of_mass_body_m: &Vector3<f64>) {
        for ((arm, t), d) in self.arms.iter_mut().zip(&self.set.thrusters).zip(&self.directions) {
            *arm = (t.position_body_m - centre_of_mass_body_m).cross(d);
        }
    }

    /// Thruster i's true torque arm now (per newton, body axes, m).
    pub fn arm(&self, i: usize) -> Vector3<f64> {
        self.arms[i]
    }

    /// The set as configured.
    pub fn set(&self) -> &ThrusterSet {
        &self.set
    }

    /// The command inputs it takes: the pairs, or the 6 wrench components.
    pub fn inputs(&self) -> usize {
        match &self.mapping {
            Mapping::Pairs(p) => p.len(),
            Mapping::Allocation(_) => 6,
        }
    }

    /// How many times the thrusters' authority `inputs` asks for (≤ 1:
    /// within it): the largest pair level over its thruster's δ f_max, or
    /// the inverse of the allocation's scale (infinite for a direction the
    /// set cannot produce).
    pub fn overdrive(&mut self, inputs: &[f64]) -> f64 {
        match &mut self.mapping {
            Mapping::Pairs(pairs) => {
                pairs.iter().zip(inputs).map(|(p, u)| u.abs() / bound(&self.set, p.firing(*u))).fold(0.0, f64::max)
            }
            Mapping::Allocation(allocator) => match allocator.allocate(&wrench(inputs), &mut self.mean) {
                Ok(a) if a.scale > 0.0 => 1.0 / a.scale,
                _ => f64::INFINITY,
            },
        }
    }

    /// Thruster i's true direction and 1 + scale error.
    pub fn hardware(&self, i: usize) -> (Vector3<f64>, f64) {
        (self.directions[i], self.scales[i])
    }

    /// Step 1 and 2: the mean thrusts; whether the command was scaled down.
    fn mean_thrusts(&mut self, inputs: &[f64]) -> bool {
        self.mean.iter_mut().for_each(|m| *m = 0.0);
        match &mut self.mapping {
            Mapping::Pairs(pairs) => {
                for (p, u) in pairs.iter().zip(inputs) {
                    if u.is_finite() {
                        self.mean[p.firing(*u)] = u.abs();
                    }
                }
                let s = (0..self.mean.len())
                    .filter(|&i| self.mean[i] > 0.0)
                    .map(|i| bound(&self.set, i) / self.mean[i])
                    .fold(1.0f64, f64::min);
                if s < 1.0 {
                    self.mean.iter_mut().for_each(|m| *m *= s);
                }
                s < 1.0
            }
            Mapping::Allocation(allocator) => match allocator.allocate(&wrench(inputs), &mut self.mean) {
                Ok(a) => a.scale < 1.0,
                Err(_) => {
                    // Not expected for finite inputs; nothing fires.
                    self.mean.iter_mut().for_each(|m| *m = 0.0);
                    true
                }
            },
        }
    }

    /// Step 3: the firings, and the segment bounds (from 0 to P).
    fn modulate_all(&mut self, period_s: f64) {
        let window = Window { period_s, duty_cycle: self.set.duty_cycle, schmitt_trigger: self.set.schmitt_trigger };
        for i in 0..self.mean.len() {
            self.pulses[i] = modulate(self.mean[i], &self.set.thrusters[i].model, &window, self.fired[i]);
        }
        let merge = MERGE_FRACTION * period_s;
        self.bounds.clear();
        self.bounds.push(0.0);
        self.bounds.push(period_s);
        for p in &self.pulses {
            if p.on_s > 0.0 && p.on_s < period_s - merge {
                self.bounds.push(p.on_s);
            }
        }
        self.bounds.sort_by(f64::total_cmp);
        self.bounds.dedup_by(|b, a| *b - *a <= merge);
        // A closing merged with a bound closes there exactly.
        for (p, fired) in self.pulses.iter_mut().zip(&mut self.fired) {
            if p.on_s > 0.0 {
                let at = self.bounds.partition_point(|b| *b < p.on_s - merge);
                p.on_s = self.bounds[at.min(self.bounds.len() - 1)];
                if p.on_s == 0.0 {
                    *p = Pulse::OFF;
                }
            }
            *fired = p.on_s > 0.0;
        }
    }
}

/// Thruster i's largest mean thrust over a period, δ f_max, N.
fn bound(set: &ThrusterSet, i: usize) -> f64 {
    set.duty_cycle * set.thrusters[i].model.max_thrust_n
}

/// The body wrench [F; τ] of an allocated command: its first six inputs,
/// a missing or non-finite one taken as 0.
fn wrench(inputs: &[f64]) -> Vector6<f64> {
    Vector6::from_fn(|i, _| inputs.get(i).copied().filter(|u| u.is_finite()).unwrap_or(0.0))
}

impl Thrusters {
    /// Step 4 over [a, b) from the tick `tick_s`: each thruster's delivered
    /// thrust (pushed onto `out`), the segment's wrench and mass rate.
    fn fly(&mut self, a: f64, b: f64, tick_s: f64, out: &mut Schedule) -> Segment {
        let mut segment = Segment {
            start_s: tick_s + a,
            force_body: Vector3::zeros(),
            torque_body: Vector3::zeros(),
            mass_rate_kg_s: 0.0,
        };
        for i in 0..self.set.thrusters.len() {
            let open = self.pulses[i].on_s > a;
            let c = if open { self.pulses[i].level_n } else { 0.0 };
            let (mean, end) = lag(self.lagged[i], c, self.set.thrusters[i].model.time_constant_s, b - a);
            self.lagged[i] = end;
            let noise = if open { self.noise_now[i] } else { 0.0 };
            let f = (self.scales[i] * mean + noise).max(0.0);
            segment.force_body += self.directions[i] * f;
            segment.torque_body += self.arms[i] * f;
            segment.mass_rate_kg_s -= f * self.flows[i];
            out.thrusts.push(f);
            out.open.push(open);
        }
        segment
    }
}

/// `nominal` turned by a normal deviate of `sigma_rad` about each of two
/// axes perpendicular to it (an exact rotation by the combined angle).
fn misaligned(nominal: &Vector3<f64>, sigma_rad: f64, rng: &mut SeededRng) -> Vector3<f64> {
    let d = nominal.normalize();
    let helper = if d.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let e1 = d.cross(&helper).normalize();
    let e2 = d.cross(&e1);
    let (a1, a2) = (sigma_rad * rng.normal(), sigma_rad * rng.normal());
    let angle = a1.hypot(a2);
    if angle == 0.0 {
        return d;
    }
    let towards = (e1 * a1 + e2 * a2) / angle;
    d * angle.cos() + towards * angle.sin()
}

/// The exact mean of `f` under τ ḟ = c − f over h from `f0`, and its end:
/// `mean = f0 + (c − f0) g(h/τ)`, `g(x) = 1 − (1 − e^{−x})/x`.
pub fn lag(f0: f64, c: f64, tau_s: f64, h_s: f64) -> (f64, f64) {
    if tau_s <= 0.0 {
        return (c, c);
    }
    let x = h_s / tau_s;
    (f0 + (c - f0) * lag_fraction(x), c + (f0 - c) * (-x).exp())
}

/// g(x) = 1 − (1 − e^{−x})/x = Σ_{k≥1} (−1)^{k+1} x^k/(k+1)!, the fraction
/// of the step to the command made on average: its series below 1 (no
/// cancellation), the closed form above.
fn lag_fraction(x: f64) -> f64 {
    if x >= 1.0 {
        return 1.0 + (-x).exp_m1() / x;
    }
    let (mut sum, mut term) = (0.0, 1.0);
    for k in 1..=20 {
        term *= -x / (k + 1) as f64;
        sum -= term;
        if term.abs() <= f64::EPSILON * sum.abs() {
            break;
        }
    }
    sum
}

impl Actuators for Thrusters {
    fn actuation(&self) -> &'static str {
        "thrusters"
    }

    fn schedule(&mut self, command: &Command, period_s: f64, out: &mut Schedule) {
        let n = self.set.thrusters.len();
        let saturated = self.mean_thrusts(command.inputs.as_slice());
        self.usage.record_tick(saturated);
        self.modulate_all(period_s);
        out.clear(n);
        out.commanded_propellant_kg = self.pulses.iter().zip(&self.flows).map(|(p, k)| p.impulse() * k).sum();
        // Step 4: one noise deviate per thruster per period (white at the
        // period), held while it is open.
        for (noise, t) in self.noise_now.iter_mut().zip(&self.set.thrusters) {
            *noise = t.model.noise_n * self.noise.normal();
        }
        for s in 0..self.bounds.len() - 1 {
            let segment = self.fly(self.bounds[s], self.bounds[s + 1], command.time_s, out);
            out.segments.push(segment);
        }
    }

    fn spent(&mut self, propellant_kg: f64) {
        if let Some(tank) = self.set.tank {
            let com = tank.centre_of_mass(&self.set.centre_of_mass_body_m, propellant_kg);
            self.place_arms(&com);
        }
    }

    fn record(&mut self, schedule: &Schedule, segment: usize, duration_s: f64, mass_kg: f64) {
        let n = schedule.thrusters;
        if n == 0 || n != self.flows.len() {
            return;
        }
        let range = segment * n..(segment + 1) * n;
        self.usage.record(&schedule.thrusts[range.clone()], &schedule.open[range], &self.flows, duration_s, mass_kg);
    }

    fn usage(&self) -> Option<&ThrusterUsage> {
        Some(&self.usage)
    }
}

#[cfg(test)]
mod tests;

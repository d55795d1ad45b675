//! The space environment: forces and torques acting on a spacecraft.
//!
//! Every perturbation implements one trait, [`ForceModel`], [`TorqueModel`]
//! or, for the surface forces whose force and torque come from one
//! computation, [`WrenchModel`]; the equations of motion sum them and know nothing about
//! the physics inside (the Orekit `ForceModel` pattern, CONVENTIONS.md). A
//! model also declares its own discontinuities (eclipse entry and exit, a
//! manoeuvre's edges: [`ForceModel::switching_times`], which the runner makes
//! integration boundaries, so no step straddles one) and, for a force that
//! uses propellant, its mass flow ([`ForceModel::mass_rate`]).

pub mod atmosphere;
pub mod drag;
pub mod gravity;
pub mod magnetic;
pub mod shadow;
pub mod srp;
pub mod surface;
pub mod third_body;
pub mod torque;

use crate::astro::earth_orientation::EarthOrientation;
use crate::astro::rotation::Quaternion;
use nalgebra::{Matrix3, Vector3};
use std::fmt::Debug;

/// What the models of one evaluation need of the instant's geometry.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Needs {
    /// The Earth's orientation (Earth-fixed models).
    pub earth: bool,
    /// The Sun's position.
    pub sun: bool,
    /// The Moon's position.
    pub moon: bool,
}

impl Needs {
    /// Both sets of needs.
    pub fn or(self, other: Self) -> Self {
        Self { earth: self.earth || other.earth, sun: self.sun || other.sun, moon: self.moon || other.moon }
    }
}

/// The geometry of one instant that every model of an evaluation shares:
/// computed once per derivative evaluation (all spacecraft of a formation
/// are at the same time), not once per model and spacecraft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ephemerides {
    /// GCRF → ITRF, r_itrf = M r_eci (identity without an Earth orientation:
    /// Earth-fixed axes taken as the ECI axes).
    pub gcrf_to_itrf: Matrix3<f64>,
    /// The Sun's and the Moon's geocentric positions, ECI, m (zero when no
    /// model asked for them).
    pub sun_eci: Vector3<f64>,
    pub moon_eci: Vector3<f64>,
}

impl Ephemerides {
    /// Identity orientation, no Sun or Moon.
    pub const NONE: Self = Self {
        gcrf_to_itrf: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        sun_eci: Vector3::new(0.0, 0.0, 0.0),
        moon_eci: Vector3::new(0.0, 0.0, 0.0),
    };

    /// What `needs` asks for at `tt_s` (TT seconds past J2000), with `earth`'s orientation.
    pub fn at(tt_s: f64, earth: Option<&EarthOrientation>, needs: Needs) -> Self {
        if needs == Needs::default() {
            return Self::NONE;
        }
        Self {
            gcrf_to_itrf: match earth {
                Some(e) if needs.earth => e.gcrf_to_itrf(tt_s),
                _ => Matrix3::identity(),
            },
            sun_eci: if needs.sun { crate::astro::sun::sun_position(tt_s) } else { Vector3::zeros() },
            moon_eci: if needs.moon { crate::astro::moon::moon_position(tt_s) } else { Vector3::zeros() },
        }
    }
}

/// What a model may know about one spacecraft at one instant.
#[derive(Debug, Clone, Copy)]
pub struct SpacecraftState {
    /// Which spacecraft of the formation (0 the chief, then the deputies in
    /// scenario order): for models with per-spacecraft properties (panels).
    pub spacecraft: usize,
    /// Simulation time, s since the scenario epoch.
    pub time_s: f64,
    /// TT seconds past J2000 at `time_s` (for models tied to the calendar).
    pub tt_seconds_past_j2000: f64,
    /// Position, ECI, m.
    pub position_eci: Vector3<f64>,
    /// Velocity, ECI, m/s.
    pub velocity_eci: Vector3<f64>,
    /// Attitude `[BN]` as a unit quaternion.
    pub attitude: Quaternion,
    /// ω_{B/N}, body components, rad/s.
    pub angular_velocity_body: Vector3<f64>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Inertia about the centre of mass, body axes, kg·m².
    pub inertia_body: Matrix3<f64>,
    /// The instant's Earth orientation, Sun and Moon.
    pub ephemerides: Ephemerides,
}

/// A force per unit mass (an acceleration) acting on a spacecraft.
pub trait ForceModel: Debug + Send + Sync {
    /// Human-readable name, used in error reports ("gravity: J2").
    fn name(&self) -> &str;

    /// Acceleration on the spacecraft, ECI, m/s².
    fn acceleration_eci(&self, state: &SpacecraftState) -> Vector3<f64>;

    /// What the model reads from [`SpacecraftState::ephemerides`]. Default: nothing.
    fn needs(&self) -> Needs {
        Needs::default()
    }

    /// The part of [`Self::differential_acceleration_eci`] that disturbs the
    /// formation, for the summary: all of it, except for a model whose
    /// central term every controller models (gravity: beyond μ/r²).
    fn differential_perturbation_eci(
        &self,
        chief: &SpacecraftState,
        deputy: &SpacecraftState,
        relative_position_eci: &Vector3<f64>,
    ) -> Vector3<f64> {
        self.differential_acceleration_eci(chief, deputy, relative_position_eci)
    }

    /// The rate of change of the spacecraft's mass this model causes, kg/s
    /// (negative when propellant is spent). Default: none.
    fn mass_rate(&self, state: &SpacecraftState) -> f64 {
        let _ = state;
        0.0
    }

    /// Push onto `out` the times in (`t0_s`, `t1_s`] (s since the epoch) at
    /// which this model's acceleration is discontinuous. Default: none.
    fn switching_times(&self, t0_s: f64, t1_s: f64, out: &mut Vec<f64>) {
        let _ = (t0_s, t1_s, out);
    }

    /// `a(deputy) − a(chief)`, ECI, m/s², with `relative_position_eci` the
    /// exact `r_deputy − r_chief` (the deputy's absolute position is rounded
    /// to the chief's magnitude). Models whose difference cancels badly (the
    /// central term of gravity) override this with an algebraically identical
    /// well-conditioned form.
    fn differential_acceleration_eci(
        &self,
        chief: &SpacecraftState,
        deputy: &SpacecraftState,
        relative_position_eci: &Vector3<f64>,
    ) -> Vector3<f64> {
        let _ = relative_position_eci;
        self.acceleration_eci(deputy) - self.acceleration_eci(chief)
    }
}

/// A force and a torque that come from one computation (the surface forces:
/// radiation pressure and drag on the panels), evaluated once per
/// spacecraft and stage for both.
pub trait WrenchModel: Debug + Send + Sync {
    /// Human-readable name, used in error reports and the summary.
    fn name(&self) -> &str;

    /// Force (N) and torque about the centre of mass (N·m), body axes.
    fn wrench_body(&self, state: &SpacecraftState) -> (Vector3<f64>, Vector3<f64>);

    /// What the model reads from [`SpacecraftState::ephemerides`]. Default: nothing.
    fn needs(&self) -> Needs {
        Needs::default()
    }

    /// The force as an acceleration, ECI, m/s².
    fn acceleration_eci(&self, state: &SpacecraftState) -> Vector3<f64> {
        let (force, _) = self.wrench_body(state);
        state.attitude.to_dcm().transpose().apply(&force) / state.mass_kg
    }
}

/// A torque acting on a spacecraft about its centre of mass.
pub trait TorqueModel: Debug + Send + Sync {
    /// Human-readable name, used in error reports.
    fn name(&self) -> &str;

    /// Torque, body axes, N·m.
    fn torque_body(&self, state: &SpacecraftState) -> Vector3<f64>;

    /// What the model reads from [`SpacecraftState::ephemerides`]. Default: nothing.
    fn needs(&self) -> Needs {
        Needs::default()
    }

    /// As [`ForceModel::switching_times`]: the torque's discontinuities in
    /// (`t0_s`, `t1_s`]. Default: none.
    fn switching_times(&self, t0_s: f64, t1_s: f64, out: &mut Vec<f64>) {
        let _ = (t0_s, t1_s, out);
    }
}

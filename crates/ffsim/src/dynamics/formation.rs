//! Equations of motion of a formation: one chief and N deputies (DESIGN §4).
//!
//! - Chief, absolute in ECI: `r̈_c = Σ a_k(chief)`.
//! - Deputy j, relative to the chief in ECI axes (Encke-like, exact):
//!   `δr̈_j = Σ [a_k(deputy j) − a_k(chief)]`, each difference taken by the
//!   model itself ([`ForceModel::differential_acceleration_eci`]) so the
//!   central term loses no digits.
//! - Every spacecraft: quaternion kinematics and Euler's equation with the
//!   sum of the torque models; mass as a state, ṁ the sum of the force
//!   models' mass rates ([`ForceModel::mass_rate`]; none yet) and of the
//!   thrusters' propellant flow ([`FormationDynamics::set_mass_rate`]).
//! - Control: a wrench (force and torque in body axes, held constant between
//!   control ticks, [`FormationDynamics::set_wrench`]) on any spacecraft. The
//!   force turns with the spacecraft's own attitude within a step,
//!   `a_u = [NB] F / m`; a deputy's relative equation gets `a_u,d − a_u,c`.
//!
//! State layout: [`STATE_SIZE`] numbers per spacecraft, chief first:
//! `[r or δr (3), v or δv (3), q_BN (4), ω_body (3), m₀ (1), Δm (1)]`: the
//! mass is `m₀ − Δm` with m₀ the mass at the epoch (constant) and Δm the
//! propellant spent, integrated from zero so that small flows keep their
//! digits (added to a 100 kg mass, a 1e-9 kg step would keep five).

use super::integrator::{DerivativeError, OdeSystem};
use super::rigid_body::angular_acceleration;
use crate::astro::earth_orientation::EarthOrientation;
use crate::astro::rotation::Quaternion;
use crate::env::{Ephemerides, ForceModel, Needs, SpacecraftState, TorqueModel, WrenchModel};
use nalgebra::{Matrix3, Vector3, Vector4};
use std::sync::Arc;

/// Numbers per spacecraft in the flat state vector.
pub const STATE_SIZE: usize = 15;
const POS: usize = 0;
const VEL: usize = 3;
const QUAT: usize = 6;
const RATE: usize = 10;
const MASS: usize = 13;
const SPENT: usize = 14;

/// Quaternions are renormalised after a step when their norm is off by more than this.
const QUATERNION_NORM_TOLERANCE: f64 = 1e-12;

/// Constant properties of one spacecraft.
#[derive(Debug, Clone, PartialEq)]
pub struct SpacecraftBody {
    /// Name, for reports.
    pub name: String,
    /// Inertia about the centre of mass, body axes, kg·m².
    pub inertia_body: Matrix3<f64>,
    /// Its inverse.
    pub inertia_inverse: Matrix3<f64>,
}

/// The full state of one spacecraft, unpacked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpacecraftTruth {
    /// Chief: position ECI (m); deputy: `r_d − r_c` in ECI axes (m).
    pub position: Vector3<f64>,
    /// Chief: velocity ECI (m/s); deputy: `v_d − v_c` in ECI axes (m/s).
    pub velocity: Vector3<f64>,
    /// `[BN]`.
    pub attitude: Quaternion,
    /// ω_{B/N}, body axes, rad/s.
    pub angular_velocity_body: Vector3<f64>,
    /// kg.
    pub mass_kg: f64,
    /// Propellant spent since the epoch, kg (`mass_kg` is net of it).
    pub propellant_kg: f64,
}

impl SpacecraftTruth {
    /// Read spacecraft `index` from the flat state.
    pub fn read(y: &[f64], index: usize) -> Self {
        let s = &y[index * STATE_SIZE..(index + 1) * STATE_SIZE];
        Self {
            position: Vector3::new(s[POS], s[POS + 1], s[POS + 2]),
            velocity: Vector3::new(s[VEL], s[VEL + 1], s[VEL + 2]),
            attitude: Quaternion::from_vector(Vector4::new(s[QUAT], s[QUAT + 1], s[QUAT + 2], s[QUAT + 3])),
            angular_velocity_body: Vector3::new(s[RATE], s[RATE + 1], s[RATE + 2]),
            mass_kg: s[MASS] - s[SPENT],
            propellant_kg: s[SPENT],
        }
    }

    /// Write into spacecraft slot `index` of the flat state.
    pub fn write(&self, y: &mut [f64], index: usize) {
        let s = &mut y[index * STATE_SIZE..(index + 1) * STATE_SIZE];
        s[POS..POS + 3].copy_from_slice(self.position.as_slice());
        s[VEL..VEL + 3].copy_from_slice(self.velocity.as_slice());
        s[QUAT..QUAT + 4].copy_from_slice(self.attitude.vector().as_slice());
        s[RATE..RATE + 3].copy_from_slice(self.angular_velocity_body.as_slice());
        s[MASS] = self.mass_kg + self.propellant_kg;
        s[SPENT] = self.propellant_kg;
    }
}

/// The formation's equations of motion, an [`OdeSystem`].
#[derive(Debug)]
pub struct FormationDynamics {
    bodies: Vec<SpacecraftBody>,
    forces: Vec<Box<dyn ForceModel>>,
    torques: Vec<Box<dyn TorqueModel>>,
    /// TT seconds past J2000 at t = 0.
    epoch_tt_seconds: f64,
    /// Applied wrench per spacecraft: body force (N), body torque (N·m).
    wrenches: Vec<[Vector3<f64>; 2]>,
    /// The thrusters' mass rate per spacecraft, kg/s.
    mass_rates: Vec<f64>,
    /// The Earth's orientation for the Earth-fixed models (none: identity).
    earth: Option<Arc<EarthOrientation>>,
    /// What the models read of the instant's geometry.
    needs: Needs,
    /// Models of a force and a torque together (the surface forces).
    surfaces: Vec<Box<dyn WrenchModel>>,
}

impl FormationDynamics {
    /// `bodies[0]` is the chief, the rest are deputies.
    pub fn new(
        bodies: Vec<SpacecraftBody>,
        forces: Vec<Box<dyn ForceModel>>,
        torques: Vec<Box<dyn TorqueModel>>,
        epoch_tt_seconds: f64,
    ) -> Self {
        let wrenches = vec![[Vector3::zeros(); 2]; bodies.len()];
        let mass_rates = vec![0.0; bodies.len()];
        let needs =
            forces.iter().map(|f| f.needs()).chain(torques.iter().map(|t| t.needs())).fold(Needs::default(), Needs::or);
        Self {
            bodies,
            forces,
            torques,
            epoch_tt_seconds,
            wrenches,
            mass_rates,
            earth: None,
            needs,
            surfaces: Vec::new(),
        }
    }

    /// The same dynamics with the Earth oriented by `earth` (for the
    /// Earth-fixed models; without it their Earth-fixed axes are the ECI axes).
    pub fn with_earth_orientation(mut self, earth: Arc<EarthOrientation>) -> Self {
        self.earth = Some(earth);
        self
    }

    /// What the models read of the instant's geometry.
    pub fn needs(&self) -> Needs {
        self.needs
    }

    /// The instant's Earth orientation, Sun and Moon, as far as the models need them.
    pub fn ephemerides(&self, t: f64) -> Ephemerides {
        Ephemerides::at(self.epoch_tt_seconds + t, self.earth.as_deref(), self.needs)
    }

    /// The force models' names, in order, the surface models last (for the summary).
    pub fn force_names(&self) -> Vec<String> {
        self.forces.iter().map(|f| f.name().to_string()).chain(self.surface_names()).collect()
    }

    /// The torque models' names, in order, the surface models last (for the summary).
    pub fn torque_names(&self) -> Vec<String> {
        self.torques.iter().map(|t| t.name().to_string()).chain(self.surface_names()).collect()
    }

    fn surface_names(&self) -> impl Iterator<Item = String> + '_ {
        self.surfaces.iter().map(|w| w.name().to_string())
    }

    /// Add a model of a force and a torque together (evaluated once for both).
    pub fn add_wrench_model(&mut self, model: Box<dyn WrenchModel>) {
        self.needs = self.needs.or(model.needs());
        self.surfaces.push(model);
    }

    /// Add a force model (summed with the others from now on).
    pub fn add_force(&mut self, force: Box<dyn ForceModel>) {
        self.needs = self.needs.or(force.needs());
        self.forces.push(force);
    }

    /// Add a torque model.
    pub fn add_torque(&mut self, torque: Box<dyn TorqueModel>) {
        self.needs = self.needs.or(torque.needs());
        self.torques.push(torque);
    }

    /// Apply a body-axes force (N) and torque (N·m) to spacecraft `index`
    /// from now on (until the next call).
    pub fn set_wrench(&mut self, index: usize, force_body: Vector3<f64>, torque_body: Vector3<f64>) {
        self.wrenches[index] = [force_body, torque_body];
    }

    /// The mass rate of spacecraft `index`'s thrusters (kg/s, ≤ 0 when
    /// spending propellant) from now on (until the next call).
    pub fn set_mass_rate(&mut self, index: usize, mass_rate_kg_s: f64) {
        self.mass_rates[index] = mass_rate_kg_s;
    }

    /// The control acceleration of spacecraft `index`, ECI: `[NB] F / m`.
    fn control_acceleration(&self, own: &SpacecraftTruth, index: usize) -> Vector3<f64> {
        let force = &self.wrenches[index][0];
        if force.iter().all(|f| *f == 0.0) {
            return Vector3::zeros();
        }
        own.attitude.to_dcm().transpose().apply(force) / own.mass_kg
    }

    /// Number of spacecraft (chief included).
    pub fn spacecraft_count(&self) -> usize {
        self.bodies.len()
    }

    /// The spacecraft properties, chief first.
    pub fn bodies(&self) -> &[SpacecraftBody] {
        &self.bodies
    }

    /// Absolute state of spacecraft `index` as the models see it.
    pub fn spacecraft_state(&self, t: f64, y: &[f64], index: usize) -> SpacecraftState {
        self.state_with(t, y, index, self.ephemerides(t))
    }

    /// As [`Self::spacecraft_state`] with the instant's ephemerides given.
    fn state_with(&self, t: f64, y: &[f64], index: usize, ephemerides: Ephemerides) -> SpacecraftState {
        let chief = SpacecraftTruth::read(y, 0);
        let own = SpacecraftTruth::read(y, index);
        let (position_eci, velocity_eci) = if index == 0 {
            (own.position, own.velocity)
        } else {
            (chief.position + own.position, chief.velocity + own.velocity)
        };
        SpacecraftState {
            spacecraft: index,
            time_s: t,
            tt_seconds_past_j2000: self.epoch_tt_seconds + t,
            position_eci,
            velocity_eci,
            attitude: own.attitude,
            angular_velocity_body: own.angular_velocity_body,
            mass_kg: own.mass_kg,
            inertia_body: self.bodies[index].inertia_body,
            ephemerides,
        }
    }

    /// Push onto `out` every force and torque model's discontinuities in
    /// (`t0_s`, `t1_s`] (the runner's integration boundaries).
    pub fn switching_times(&self, t0_s: f64, t1_s: f64, out: &mut Vec<f64>) {
        for force in &self.forces {
            force.switching_times(t0_s, t1_s, out);
        }
        for torque in &self.torques {
            torque.switching_times(t0_s, t1_s, out);
        }
    }

    /// Total acceleration of the chief, ECI, m/s².
    pub fn chief_acceleration(&self, t: f64, y: &[f64]) -> Result<Vector3<f64>, DerivativeError> {
        let state = self.spacecraft_state(t, y, 0);
        let mut total = Vector3::zeros();
        for force in &self.forces {
            total += checked(force.name(), t, force.acceleration_eci(&state))?;
        }
        Ok(total + self.surface_wrench(t, &state)?.0)
    }

    /// The surface models' acceleration (ECI) and torque (body) on one spacecraft.
    fn surface_wrench(&self, t: f64, state: &SpacecraftState) -> Result<(Vector3<f64>, Vector3<f64>), DerivativeError> {
        let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
        for model in &self.surfaces {
            let (f, tau) = model.wrench_body(state);
            force += checked(model.name(), t, f)?;
            torque += checked(model.name(), t, tau)?;
        }
        let acceleration = if force == Vector3::zeros() {
            force
        } else {
            state.attitude.to_dcm().transpose().apply(&force) / state.mass_kg
        };
        Ok((acceleration, torque))
    }

    /// Each model's share of deputy `index`'s environment (index ≥ 1): the
    /// differential acceleration `a(deputy) − a(chief)` of every force model
    /// (ECI, m/s²) into `forces`, and the torque of every torque model on the
    /// deputy (body, N·m) into `torques`, in model order (for the summary's
    /// disturbance statistics; the buffers are reused, not reallocated).
    pub fn disturbances(
        &self,
        t: f64,
        y: &[f64],
        index: usize,
        forces: &mut Vec<Vector3<f64>>,
        torques: &mut Vec<Vector3<f64>>,
    ) {
        let ephemerides = self.ephemerides(t);
        let chief = self.state_with(t, y, 0, ephemerides);
        let state = self.state_with(t, y, index, ephemerides);
        let relative = SpacecraftTruth::read(y, index).position;
        forces.clear();
        forces.extend(self.forces.iter().map(|f| f.differential_perturbation_eci(&chief, &state, &relative)));
        torques.clear();
        torques.extend(self.torques.iter().map(|m| m.torque_body(&state)));
        for surface in &self.surfaces {
            let (force, torque) = surface.wrench_body(&state);
            forces.push(
                state.attitude.to_dcm().transpose().apply(&force) / state.mass_kg - surface.acceleration_eci(&chief),
            );
            torques.push(torque);
        }
    }

    fn torque(&self, t: f64, state: &SpacecraftState) -> Result<Vector3<f64>, DerivativeError> {
        let mut total = Vector3::zeros();
        for torque in &self.torques {
            total += checked(torque.name(), t, torque.torque_body(state))?;
        }
        Ok(total)
    }
}

fn checked(model: &str, t: f64, value: Vector3<f64>) -> Result<Vector3<f64>, DerivativeError> {
    if value.iter().all(|x| x.is_finite()) {
        Ok(value)
    } else {
        Err(DerivativeError { model: model.to_string(), t, detail: format!("non-finite output {value:?}") })
    }
}

impl OdeSystem for FormationDynamics {
    fn dimension(&self) -> usize {
        self.bodies.len() * STATE_SIZE
    }

    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), DerivativeError> {
        let ephemerides = self.ephemerides(t);
        let chief_state = self.state_with(t, y, 0, ephemerides);
        let chief_control = self.control_acceleration(&SpacecraftTruth::read(y, 0), 0);
        let chief_surface = self.surface_wrench(t, &chief_state)?;
        for index in 0..self.bodies.len() {
            let own = SpacecraftTruth::read(y, index);
            if own.mass_kg.is_nan() || own.mass_kg <= 0.0 {
                return Err(DerivativeError {
                    model: "propellant".to_string(),
                    t,
                    detail: format!(
                        "{}'s mass is {:e} kg after {:e} kg of propellant: it has spent more than it had (no tank limit is modelled)",
                        self.bodies[index].name, own.mass_kg, own.propellant_kg
                    ),
                });
            }
            let state = if index == 0 { chief_state } else { self.state_with(t, y, index, ephemerides) };
            let mut acceleration = Vector3::zeros();
            let mut mass_rate = self.mass_rates[index];
            for force in &self.forces {
                let rate = force.mass_rate(&state);
                if !rate.is_finite() {
                    return Err(DerivativeError {
                        model: force.name().to_string(),
                        t,
                        detail: format!("non-finite mass rate {rate}"),
                    });
                }
                mass_rate += rate;
                let a = if index == 0 {
                    force.acceleration_eci(&state)
                } else {
                    force.differential_acceleration_eci(&chief_state, &state, &own.position)
                };
                acceleration += checked(force.name(), t, a)?;
            }
            acceleration +=
                if index == 0 { chief_control } else { self.control_acceleration(&own, index) - chief_control };
            let surface = if index == 0 { chief_surface } else { self.surface_wrench(t, &state)? };
            acceleration += if index == 0 { surface.0 } else { surface.0 - chief_surface.0 };
            let body = &self.bodies[index];
            let torque = self.torque(t, &state)? + surface.1 + self.wrenches[index][1];
            let omega_dot =
                angular_acceleration(&body.inertia_body, &body.inertia_inverse, &own.angular_velocity_body, &torque);
            let q_dot = own.attitude.derivative(&own.angular_velocity_body);
            let d = &mut dydt[index * STATE_SIZE..(index + 1) * STATE_SIZE];
            d[POS..POS + 3].copy_from_slice(own.velocity.as_slice());
            d[VEL..VEL + 3].copy_from_slice(acceleration.as_slice());
            d[QUAT..QUAT + 4].copy_from_slice(q_dot.as_slice());
            d[RATE..RATE + 3].copy_from_slice(omega_dot.as_slice());
            d[MASS] = 0.0;
            d[SPENT] = -mass_rate;
        }
        Ok(())
    }

    fn after_step(&mut self, _t: f64, y: &mut [f64]) -> bool {
        let mut changed = false;
        for index in 0..self.bodies.len() {
            let q = &mut y[index * STATE_SIZE + QUAT..index * STATE_SIZE + QUAT + 4];
            let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
                q.iter_mut().for_each(|x| *x /= norm);
                changed = true;
            }
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::GM_EARTH;
    use crate::env::gravity::Gravity;

    /// The wrench adds `[NB]F/m` (minus the chief's, for a deputy) and
    /// `J⁻¹τ` to the derivative, with the force turning with the attitude.
    #[test]
    fn a_wrench_accelerates_through_the_attitude() {
        let inertia = Matrix3::from_diagonal(&Vector3::new(10.0, 20.0, 30.0));
        let body = |name: &str| SpacecraftBody {
            name: name.into(),
            inertia_body: inertia,
            inertia_inverse: inertia.try_inverse().unwrap(),
        };
        let mut dynamics = FormationDynamics::new(
            vec![body("chief"), body("deputy")],
            vec![Box::new(Gravity::point_mass(GM_EARTH))],
            vec![],
            0.0,
        );
        let mut y = vec![0.0; 2 * STATE_SIZE];
        let q = Quaternion::from_axis_angle(&Vector3::z(), std::f64::consts::FRAC_PI_2);
        let chief = SpacecraftTruth {
            position: Vector3::new(7e6, 0.0, 0.0),
            velocity: Vector3::new(0.0, 7.5e3, 0.0),
            attitude: Quaternion::identity(),
            angular_velocity_body: Vector3::zeros(),
            mass_kg: 500.0,
            propellant_kg: 0.0,
        };
        let deputy = SpacecraftTruth {
            position: Vector3::new(0.0, -100.0, 0.0),
            velocity: Vector3::zeros(),
            attitude: q,
            angular_velocity_body: Vector3::zeros(),
            mass_kg: 100.0,
            propellant_kg: 0.0,
        };
        chief.write(&mut y, 0);
        deputy.write(&mut y, 1);
        let mut free = vec![0.0; y.len()];
        dynamics.derivative(0.0, &y, &mut free).unwrap();
        dynamics.set_wrench(1, Vector3::new(0.5, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.3));
        let mut pushed = vec![0.0; y.len()];
        dynamics.derivative(0.0, &y, &mut pushed).unwrap();
        let dv = |d: &[f64]| Vector3::new(d[STATE_SIZE + VEL], d[STATE_SIZE + VEL + 1], d[STATE_SIZE + VEL + 2]);
        // Body x after +90° about z is ECI +y: 0.5 N / 100 kg.
        assert!((dv(&pushed) - dv(&free) - Vector3::new(0.0, 5e-3, 0.0)).norm() < 1e-15);
        assert!((pushed[STATE_SIZE + RATE + 2] - free[STATE_SIZE + RATE + 2] - 0.01).abs() < 1e-15);
        // The chief's thrust moves the chief and, relatively, the deputy back.
        dynamics.set_wrench(1, Vector3::zeros(), Vector3::zeros());
        dynamics.set_wrench(0, Vector3::new(0.0, 0.0, 1.0), Vector3::zeros());
        dynamics.derivative(0.0, &y, &mut pushed).unwrap();
        let chief_dv = Vector3::new(pushed[VEL], pushed[VEL + 1], pushed[VEL + 2])
            - Vector3::new(free[VEL], free[VEL + 1], free[VEL + 2]);
        assert!((chief_dv - Vector3::new(0.0, 0.0, 2e-3)).norm() < 1e-15);
        assert!((dv(&pushed) - dv(&free) + Vector3::new(0.0, 0.0, 2e-3)).norm() < 1e-15);
        // A deputy that spent more than its mass: an error naming the
        // propellant, not an infinite acceleration.
        SpacecraftTruth { mass_kg: -1e-3, propellant_kg: 100.001, ..deputy }.write(&mut y, 1);
        let e = dynamics.derivative(0.0, &y, &mut pushed).unwrap_err();
        assert_eq!(e.model, "propellant");
        assert!(
            e.detail.contains("deputy's mass is -1.0") && e.detail.contains("spent more than it had"),
            "{}",
            e.detail
        );
    }
}

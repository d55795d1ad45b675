//! Thruster layouts (DESIGN §6.5): the presets, the wrench matrix of a set,
//! its opposed pairs, and the signed pair inputs of the coupled control.
//!
//! The wrench matrix `W = [D; G]` (6×N, body axes) has for thruster i the
//! column `[dᵢ; (rᵢ − r_cm) × dᵢ]`: the force and torque per newton. A set
//! can produce every wrench with non-negative thrusts iff its columns
//! positively span R⁶ ([`super::allocation::missing_direction`]).
//!
//! **Opposed pairs** (the coupled control's inputs): two thrusters whose
//! directions are opposite. The pair's signed input u (N) fires the first
//! with u when u > 0 and the second with −u when u < 0. The flight
//! software's model of the pair is the column `[(d₊ − d₋)/2; (g₊ − g₋)/2]`,
//! exact when the two are collocated (then g₋ = −g₊); otherwise the truth
//! applies the exact torque of the thruster that fires and the model's
//! torque column is their mean, an error of `|g₊ + g₋|/2` per newton.

use super::thruster::{Thruster, ThrusterModel};
use crate::gnc::model::{ActuationError, ActuationModel};
use nalgebra::{Matrix3xX, Matrix6xX, Vector3};

/// `layout` of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayoutKind {
    /// 6 collocated opposed pairs: two per force axis, at ±arm on another axis.
    Pairs12,
    /// 8 thrusters at the corners of a cube, canted.
    Corners8,
    /// One entry per thruster.
    Custom,
}

impl LayoutKind {
    pub fn name(self) -> &'static str {
        match self {
            Self::Pairs12 => "pairs12",
            Self::Corners8 => "corners8",
            Self::Custom => "custom",
        }
    }
}

/// Half the size of the preset layouts: their thrusters are this far from
/// the layout origin, m.
pub const PRESET_ARM_M: f64 = 0.5;

/// `pairs12`: pair k is thrusters 2k (+) and 2k+1 (−). Pairs 0, 1 at
/// (0, ±a, 0) push along ±x (their sum a force on x, their difference a
/// torque on z); pairs 2, 3 at (0, 0, ±a) along ±y (torque x); pairs 4, 5
/// at (±a, 0, 0) along ±z (torque y); a = [`PRESET_ARM_M`].
pub fn pairs12(model: ThrusterModel) -> Vec<Thruster> {
    let a = PRESET_ARM_M;
    let places = [
        (Vector3::new(0.0, a, 0.0), Vector3::x()),
        (Vector3::new(0.0, -a, 0.0), Vector3::x()),
        (Vector3::new(0.0, 0.0, a), Vector3::y()),
        (Vector3::new(0.0, 0.0, -a), Vector3::y()),
        (Vector3::new(a, 0.0, 0.0), Vector3::z()),
        (Vector3::new(-a, 0.0, 0.0), Vector3::z()),
    ];
    places
        .iter()
        .flat_map(|(r, d)| {
            [
                Thruster { position_body_m: *r, direction_body: *d, model },
                Thruster { position_body_m: *r, direction_body: -d, model },
            ]
        })
        .collect()
}

/// `corners8`: one thruster at each corner r = a(sx, sy, sz) of the cube of
/// half side a = [`PRESET_ARM_M`], canted so that the eight positively span
/// all six axes (the fewest one-way thrusters can is seven): the top
/// corners (sz = +1) push along (sx, −2sy, −2)/3, the bottom ones along
/// (−2sx, sy, 2)/3. Every plume points away from the cube (d·r = −a), no
/// two are opposed, and removing any one leaves a force direction
/// unreachable (tested). Authority per newton of each thruster's maximum:
/// force 4/3 on x and y, 8/3 on z; torque 2a on x and y, 4a on z (N·m).
pub fn corners8(model: ThrusterModel) -> Vec<Thruster> {
    let a = PRESET_ARM_M;
    let mut out = Vec::with_capacity(8);
    for sz in [1.0f64, -1.0] {
        for (sx, sy) in [(1.0f64, 1.0f64), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
            let d = if sz > 0.0 { Vector3::new(sx, -2.0 * sy, -2.0) } else { Vector3::new(-2.0 * sx, sy, 2.0) } / 3.0;
            out.push(Thruster { position_body_m: Vector3::new(sx * a, sy * a, sz * a), direction_body: d, model });
        }
    }
    out
}

/// The wrench matrix W (6×N) of `thrusters` about `centre_of_mass_body_m`.
pub fn wrench_matrix(thrusters: &[Thruster], centre_of_mass_body_m: &Vector3<f64>) -> Matrix6xX<f64> {
    let mut w = Matrix6xX::zeros(thrusters.len());
    for (i, t) in thrusters.iter().enumerate() {
        w.fixed_view_mut::<3, 1>(0, i).copy_from(&t.direction_body);
        w.fixed_view_mut::<3, 1>(3, i).copy_from(&t.arm(centre_of_mass_body_m));
    }
    w
}

/// Two thrusters pushing opposite ways: `plus` fires for a positive input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OpposedPair {
    pub plus: usize,
    pub minus: usize,
}

impl OpposedPair {
    /// The thruster a signed input `u` fires: `plus` for u > 0, else `minus`.
    pub fn firing(&self, u: f64) -> usize {
        if u > 0.0 {
            self.plus
        } else {
            self.minus
        }
    }
}

/// Directions whose dot product is below this are opposite.
const OPPOSED_DOT: f64 = -1.0 + 1e-9;

/// The set as opposed pairs: each thruster with the nearest unpaired one
/// pushing the opposite way (the first of a pair is the `plus` one), or the
/// first thruster with no opposite partner.
pub fn opposed_pairs(thrusters: &[Thruster]) -> Result<Vec<OpposedPair>, usize> {
    let mut paired = vec![false; thrusters.len()];
    let mut pairs = Vec::with_capacity(thrusters.len() / 2);
    for i in 0..thrusters.len() {
        if paired[i] {
            continue;
        }
        let ti = &thrusters[i];
        let partner = (i + 1..thrusters.len())
            .filter(|&j| !paired[j] && ti.direction_body.dot(&thrusters[j].direction_body) <= OPPOSED_DOT)
            .min_by(|&a, &b| {
                let da = (thrusters[a].position_body_m - ti.position_body_m).norm();
                let db = (thrusters[b].position_body_m - ti.position_body_m).norm();
                da.total_cmp(&db)
            })
            .ok_or(i)?;
        paired[i] = true;
        paired[partner] = true;
        pairs.push(OpposedPair { plus: i, minus: partner });
    }
    Ok(pairs)
}

/// The flight software's model of the signed pair inputs (module
/// documentation): column j `[(d₊ − d₋)/2; (g₊ − g₋)/2]`, arms about
/// `centre_of_mass_body_m` (its own estimate).
pub fn pair_actuation(
    thrusters: &[Thruster],
    pairs: &[OpposedPair],
    centre_of_mass_body_m: &Vector3<f64>,
) -> Result<ActuationModel, ActuationError> {
    let (mut force, mut torque) = (Matrix3xX::zeros(pairs.len()), Matrix3xX::zeros(pairs.len()));
    for (j, p) in pairs.iter().enumerate() {
        let (a, b) = (&thrusters[p.plus], &thrusters[p.minus]);
        force.set_column(j, &((a.direction_body - b.direction_body) / 2.0));
        torque.set_column(j, &((a.arm(centre_of_mass_body_m) - b.arm(centre_of_mass_body_m)) / 2.0));
    }
    ActuationModel::new(force, torque)
}

#[cfg(test)]
mod tests {
    use super::super::allocation::missing_direction;
    use super::super::thruster::ThrusterPreset;
    use super::*;

    #[test]
    fn the_presets_positively_span_the_six_axes() {
        let model = ThrusterPreset::Feep.model();
        for set in [pairs12(model), corners8(model)] {
            for t in &set {
                assert!((t.direction_body.norm() - 1.0).abs() < 1e-15);
            }
            assert_eq!(missing_direction(&wrench_matrix(&set, &Vector3::zeros())), None);
        }
    }

    #[test]
    fn pairs12_is_six_collocated_pairs_giving_the_wrench_exactly() {
        let set = pairs12(ThrusterPreset::Feep.model());
        let pairs = opposed_pairs(&set).unwrap();
        assert_eq!(pairs, (0..6).map(|k| OpposedPair { plus: 2 * k, minus: 2 * k + 1 }).collect::<Vec<_>>());
        let model = pair_actuation(&set, &pairs, &Vector3::zeros()).unwrap();
        // Collocated: the pair's model column is the firing thruster's own,
        // either way.
        for (j, p) in pairs.iter().enumerate() {
            let w = wrench_matrix(&set, &Vector3::zeros());
            assert_eq!(model.wrench_matrix().column(j), w.column(p.plus));
            assert_eq!(model.wrench_matrix().column(j), -w.column(p.minus));
        }
        // Six independent inputs.
        assert_eq!(model.wrench_matrix().rank(1e-12), 6);
    }

    #[test]
    fn corners8_needs_all_eight_and_has_no_opposed_pairs() {
        let set = corners8(ThrusterPreset::Feep.model());
        assert!(opposed_pairs(&set).is_err());
        for t in &set {
            assert!((t.direction_body.dot(&t.position_body_m) + PRESET_ARM_M).abs() < 1e-15, "plume outward");
        }
        for skip in 0..8 {
            let fewer: Vec<Thruster> = set.iter().enumerate().filter(|(i, _)| *i != skip).map(|(_, t)| *t).collect();
            let missing = missing_direction(&wrench_matrix(&fewer, &Vector3::zeros())).expect("seven do not span");
            assert!(missing.to_string().contains("force x"), "{missing}");
        }
    }
}

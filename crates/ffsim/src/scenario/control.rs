//! Validation of a deputy's `[deputy.guidance]` and `[deputy.control]`
//! sections into [`DeputyControl`]: the flight software's configuration,
//! its own constants (`[deputy.control.model]`, defaulting to the truth's),
//! and how its run is judged. Every rejection names the key, the value and
//! what was expected.

use super::checker::Checker;
use super::schema::{
    AttitudeTargetKind, ControlSection, DesignKind, GuidanceSection, IntegralKind, ModelGravityKind, ModelSection,
    TranslationKind, TranslationSection, WeightsSection,
};
use super::{DeputyControl, MetricsSettings, ScenarioError, Spacecraft};
use crate::astro::constants::R_EARTH;
use crate::astro::rotation::Mrp;
use crate::env::gravity::EGM96_ZONALS;
use crate::gnc::config::{FlightSoftwareConfig, ModelConstants};
use crate::gnc::control::{Design, SdreSettings, SdreWeights};
use crate::gnc::guidance::{
    axis_onto_x, AttitudeTarget, BodyAxis, GuidanceConfig, J2FreeTarget, RelativeOrbit, TranslationTarget,
};
use crate::gnc::model::sdc::{IntegralStates, SdcOptions};
use crate::gnc::model::{ActuationModel, ChiefGravity};

/// What the flight software's settings default to: the truth's values and
/// the run's.
pub(super) struct Defaults<'a> {
    /// The run's epoch, TT seconds past J2000 (for Sun pointing).
    pub epoch_tt_s: f64,
    /// The truth's gravitational parameter, m³/s².
    pub mu_m3_s2: f64,
    /// The deputy as built.
    pub spacecraft: &'a Spacecraft,
    /// The flight software's model of its actuators.
    pub actuation: &'a ActuationModel,
    /// Whether its inputs are thruster-pair levels (`thrust_n` weights).
    pub coupled: bool,
    /// The tick period, s.
    pub period_s: f64,
}

/// `control.scaling_time_s` accepted, s: a millisecond to eleven days, the
/// range of the loops' own time constants, which the unit is meant to be
/// near (far from them the scaled matrices' entries spread over more
/// orders of magnitude than the unscaled ones).
pub const SCALING_TIME_RANGE_S: (f64, f64) = (1e-3, 1e6);
/// Default of `control.scaling_time_s`, s.
pub const DEFAULT_SCALING_TIME_S: f64 = 100.0;
/// Default of `control.weights.integral_time_s`, s.
pub const DEFAULT_INTEGRAL_TIME_S: f64 = 600.0;
/// Default settling bands: 1 cm and 0.01°.
pub const DEFAULT_SETTLE_POSITION_M: f64 = 0.01;
pub const DEFAULT_SETTLE_ATTITUDE_DEG: f64 = 0.01;

/// The field of the J2-free targets: the flight software's J2 if it assumes
/// one, else EGM96's (the target is still the J2 natural motion).
#[derive(Clone, Copy)]
struct J2Field {
    j2: f64,
    radius_m: f64,
}

fn translation(
    c: &Checker,
    key: &str,
    t: &TranslationSection,
    field: J2Field,
) -> Result<TranslationTarget, ScenarioError> {
    let k = |field: &str| format!("{key}.{field}");
    let orbit_fields =
        [("along_track_m", t.along_track_m), ("ex_m", t.ex_m), ("ey_m", t.ey_m), ("ix_m", t.ix_m), ("iy_m", t.iy_m)];
    match t.kind {
        TranslationKind::Hold => {
            if let Some((field, _)) = orbit_fields.iter().find(|(_, v)| v.is_some()) {
                return Err(
                    c.error(&k(field), "applies only to kind = \"relative_orbit\" or \"j2_free\", not to \"hold\"")
                );
            }
            let p = t.position_hill_m.as_ref().ok_or_else(|| {
                c.error(&k("position_hill_m"), "missing: kind = \"hold\" needs a Hill-frame position in m")
            })?;
            Ok(TranslationTarget::HoldPoint(c.vector(&k("position_hill_m"), p)?))
        }
        TranslationKind::RelativeOrbit | TranslationKind::J2Free => {
            if t.position_hill_m.is_some() {
                return Err(c.error(
                    &k("position_hill_m"),
                    "applies only to kind = \"hold\", not to \"relative_orbit\" or \"j2_free\"",
                ));
            }
            let mut v = [0.0; 5];
            for (slot, (field, value)) in v.iter_mut().zip(orbit_fields) {
                *slot = c.finite(&k(field), value.unwrap_or(0.0))?;
            }
            let orbit = RelativeOrbit { along_track_m: v[0], ex_m: v[1], ey_m: v[2], ix_m: v[3], iy_m: v[4] };
            Ok(if t.kind == TranslationKind::J2Free {
                TranslationTarget::J2Free(J2FreeTarget::new(orbit, field.j2, field.radius_m))
            } else {
                TranslationTarget::RelativeOrbit(orbit)
            })
        }
    }
}

/// An attitude target from its kind and MRP (`key` is the table).
fn attitude_target(
    c: &Checker,
    key: &str,
    kind: AttitudeTargetKind,
    inertial_mrp: Option<&Vec<f64>>,
    pointing_axis: Option<&str>,
    epoch_tt_s: f64,
) -> Result<AttitudeTarget, ScenarioError> {
    let k = |field: &str| format!("{key}.{field}");
    let pointing = matches!(kind, AttitudeTargetKind::PointAtChief | AttitudeTargetKind::PointAtSun);
    let axis = match pointing_axis {
        None => BodyAxis::PlusX,
        Some(_) if !pointing => {
            return Err(
                c.error(&k("pointing_axis"), "applies only to attitude = \"point_at_chief\" or \"point_at_sun\"")
            );
        }
        Some(a) => match a {
            "+x" => BodyAxis::PlusX,
            "-x" => BodyAxis::MinusX,
            "+y" => BodyAxis::PlusY,
            "-y" => BodyAxis::MinusY,
            "+z" => BodyAxis::PlusZ,
            "-z" => BodyAxis::MinusZ,
            other => {
                return Err(c.error(
                    &k("pointing_axis"),
                    format!("got {other:?}, expected one of \"+x\", \"-x\", \"+y\", \"-y\", \"+z\", \"-z\""),
                ));
            }
        },
    };
    let target = base_attitude_target(c, key, kind, inertial_mrp, epoch_tt_s)?;
    Ok(if axis == BodyAxis::PlusX {
        target
    } else {
        AttitudeTarget::Offset { base: Box::new(target), target_from_base: axis_onto_x(axis) }
    })
}

fn base_attitude_target(
    c: &Checker,
    key: &str,
    kind: AttitudeTargetKind,
    inertial_mrp: Option<&Vec<f64>>,
    epoch_tt_s: f64,
) -> Result<AttitudeTarget, ScenarioError> {
    let k = |field: &str| format!("{key}.{field}");
    Ok(match kind {
        AttitudeTargetKind::Hill | AttitudeTargetKind::PointAtChief | AttitudeTargetKind::PointAtSun
            if inertial_mrp.is_some() =>
        {
            return Err(c.error(&k("inertial_mrp"), "applies only to attitude = \"inertial\""));
        }
        AttitudeTargetKind::Hill => AttitudeTarget::HillAligned,
        AttitudeTargetKind::PointAtChief => AttitudeTarget::PointAtChief,
        AttitudeTargetKind::PointAtSun => AttitudeTarget::PointAtSun { epoch_tt_s },
        AttitudeTargetKind::Inertial => {
            let m = inertial_mrp.ok_or_else(|| {
                c.error(
                    &k("inertial_mrp"),
                    "missing: attitude = \"inertial\" needs the MRP of the target frame relative to ECI",
                )
            })?;
            AttitudeTarget::Inertial(Mrp::from_vector(c.vector(&k("inertial_mrp"), m)?).shadow_switched().to_dcm())
        }
    })
}

fn guidance(
    c: &Checker,
    key: &str,
    g: &GuidanceSection,
    epoch_tt_s: f64,
    field: J2Field,
) -> Result<GuidanceConfig, ScenarioError> {
    let k = |field: &str| format!("{key}.{field}");
    let mut attitude =
        attitude_target(c, key, g.attitude, g.inertial_mrp.as_ref(), g.pointing_axis.as_deref(), epoch_tt_s)?;
    if let Some(slew) = &g.slew {
        let sk = |field: &str| format!("{key}.slew.{field}");
        let start_s = c.non_negative(&sk("start_s"), slew.start_s, "a start time in s")?;
        let duration_s = c.non_negative(&sk("duration_s"), slew.duration_s, "a duration in s (0 for a step)")?;
        let to = attitude_target(
            c,
            &format!("{key}.slew"),
            slew.attitude,
            slew.inertial_mrp.as_ref(),
            slew.pointing_axis.as_deref(),
            epoch_tt_s,
        )?;
        attitude = AttitudeTarget::Slew { from: Box::new(attitude), to: Box::new(to), start_s, duration_s };
    }
    let mut target = translation(c, &k("translation"), &g.translation, field)?;
    if let Some(r) = &g.reconfiguration {
        let rk = |field: &str| format!("{key}.reconfiguration.{field}");
        let start_s = c.non_negative(&rk("start_s"), r.start_s, "a start time in s")?;
        let duration_s = c.non_negative(&rk("duration_s"), r.duration_s, "a duration in s (0 for a step)")?;
        let to = translation(c, &rk("translation"), &r.translation, field)?;
        target = TranslationTarget::Transfer { from: Box::new(target), to: Box::new(to), start_s, duration_s };
    }
    Ok(GuidanceConfig { translation: target, attitude })
}

/// `[deputy.guidance]` + `[deputy.control]` of deputy `key` (e.g. `deputy[0]`).
pub(super) fn deputy_control(
    c: &Checker,
    key: &str,
    guidance_section: Option<&GuidanceSection>,
    control: &ControlSection,
    defaults: &Defaults,
) -> Result<DeputyControl, ScenarioError> {
    let g = guidance_section.ok_or_else(|| {
        c.error(&format!("{key}.guidance"), "missing: a controlled deputy needs [deputy.guidance] (its targets)")
    })?;
    let constants =
        model_constants(c, &format!("{key}.control.model"), control.model_gravity, &control.model, defaults)?;
    let field = match constants.gravity {
        ChiefGravity::J2 { j2, radius } => J2Field { j2, radius_m: radius },
        ChiefGravity::Keplerian => J2Field { j2: EGM96_ZONALS[0], radius_m: R_EARTH },
    };
    let guidance = guidance(c, &format!("{key}.guidance"), g, defaults.epoch_tt_s, field)?;
    let k = |field: &str| format!("{key}.control.{field}");
    let unit_interval = |field: &str, v: Option<f64>| -> Result<f64, ScenarioError> {
        let v = c.finite(&k(field), v.unwrap_or(1.0))?;
        if (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(c.error(&k(field), format!("got {v}, expected a weight in [0, 1]")))
        }
    };
    let mut integrals = IntegralStates::default();
    for (i, kind) in control.integrals.iter().enumerate() {
        let flag = match kind {
            IntegralKind::Position => &mut integrals.position,
            IntegralKind::Attitude => &mut integrals.attitude,
            IntegralKind::PositionTwice => &mut integrals.position_twice,
            IntegralKind::AttitudeTwice => &mut integrals.attitude_twice,
        };
        if *flag {
            return Err(c.error(&format!("{key}.control.integrals[{i}]"), format!("{kind:?} is listed twice")));
        }
        *flag = true;
    }
    if !integrals.is_consistent() {
        return Err(c.error(
            &k("integrals"),
            "a double integral (position_twice, attitude_twice) needs its single one (position, attitude)",
        ));
    }
    let options = SdcOptions {
        orbit_alpha: unit_interval("orbit_alpha", control.orbit_alpha)?,
        attitude_beta: unit_interval("attitude_beta", control.attitude_beta)?,
        integrals,
    };
    let w = &control.weights;
    let wk = |field: &str| format!("{key}.control.weights.{field}");
    let (force_n, torque_n_m, thrust_n) = input_sizes(c, key, w, defaults.coupled)?;
    let mut weights = SdreWeights::for_wrench(
        c.positive(&wk("position_m"), w.position_m, "a position error size in m")?,
        c.positive(&wk("velocity_m_s"), w.velocity_m_s, "a velocity error size in m/s")?,
        attitude_size(c, &wk("attitude_deg"), w.attitude_deg)?,
        c.positive(&wk("rate_deg_s"), w.rate_deg_s, "a rate error size in deg/s")?.to_radians(),
        c.positive(&wk("integral_time_s"), w.integral_time_s.unwrap_or(DEFAULT_INTEGRAL_TIME_S), "a time in s")?,
        force_n,
        torque_n_m,
    );
    if let Some(size) = thrust_n {
        weights.input_sizes = nalgebra::DVector::from_element(defaults.actuation.inputs(), size);
    }
    let update_every = control.update_every.unwrap_or(1);
    if update_every == 0 {
        return Err(c.error(&k("update_every"), "got 0, expected a number of ticks ≥ 1"));
    }
    let settings = SdreSettings {
        design: match control.design {
            DesignKind::Sdre => Design::Sdre,
            DesignKind::Lqr => Design::Lqr,
            DesignKind::LqrScheduled => Design::LqrScheduled,
        },
        weights,
        update_every,
        delay: control.delay,
        scaling_time_s: c.within(
            &k("scaling_time_s"),
            control.scaling_time_s.unwrap_or(DEFAULT_SCALING_TIME_S),
            SCALING_TIME_RANGE_S.0,
            SCALING_TIME_RANGE_S.1,
            "a time unit in s",
        )?,
        controllability_tolerance: c.positive(
            &k("controllability_tolerance"),
            control.controllability_tolerance.unwrap_or(1e-9),
            "a margin",
        )?,
    };
    let metrics = MetricsSettings {
        settling_time_s: c.non_negative(
            &k("settling_time_s"),
            control.settling_time_s.unwrap_or(0.0),
            "a time in s",
        )?,
        settle_position_m: c.positive(
            &k("settle_position_m"),
            control.settle_position_m.unwrap_or(DEFAULT_SETTLE_POSITION_M),
            "a position band in m",
        )?,
        settle_attitude_rad: c
            .positive(
                &k("settle_attitude_deg"),
                control.settle_attitude_deg.unwrap_or(DEFAULT_SETTLE_ATTITUDE_DEG),
                "an attitude band in deg",
            )?
            .to_radians(),
    };
    Ok(DeputyControl {
        flight_software: FlightSoftwareConfig {
            constants,
            actuation: defaults.actuation.clone(),
            guidance,
            sdc: options,
            controller: settings,
            period_s: defaults.period_s,
        },
        metrics,
        allow_fast_loop: control.allow_fast_loop,
        fail_on_gain_failure: control.fail_on_gain_failure,
    })
}

/// The input sizes: `force_n` and `torque_n_m` for a wrench input (ideal
/// or allocated actuators), `thrust_n` for thruster pairs (coupled);
/// the other keys refused.
fn input_sizes(
    c: &Checker,
    key: &str,
    w: &WeightsSection,
    coupled: bool,
) -> Result<(f64, f64, Option<f64>), ScenarioError> {
    let wk = |field: &str| format!("{key}.control.weights.{field}");
    if coupled {
        for (field, value) in [("force_n", w.force_n), ("torque_n_m", w.torque_n_m)] {
            if value.is_some() {
                return Err(c.error(
                    &wk(field),
                    "applies to a wrench input (ideal or allocated actuators); coupled thrusters take thrust_n",
                ));
            }
        }
        let size = w.thrust_n.ok_or_else(|| {
            c.error(&wk("thrust_n"), "missing: coupled thrusters need the size of a thruster input, N")
        })?;
        Ok((0.0, 0.0, Some(c.positive(&wk("thrust_n"), size, "a thrust size in N")?)))
    } else {
        if w.thrust_n.is_some() {
            return Err(c.error(
                &wk("thrust_n"),
                "applies to coupled thrusters ([deputy.actuators] kind = \"thrusters\", control = \"coupled\")",
            ));
        }
        let size = |field: &str, value: Option<f64>, what: &str| -> Result<f64, ScenarioError> {
            let v = value.ok_or_else(|| c.error(&wk(field), format!("missing: {what}")))?;
            c.non_negative(&wk(field), v, what)
        };
        Ok((
            size("force_n", w.force_n, "a force size in N (0: no force authority)")?,
            size("torque_n_m", w.torque_n_m, "a torque size in N·m (0: no torque authority)")?,
            None,
        ))
    }
}

/// An attitude error size, deg → rad, in (0°, 360°) (its MRP size is
/// tan(angle/4): 0 or infinite at the ends).
fn attitude_size(c: &Checker, key: &str, deg: f64) -> Result<f64, ScenarioError> {
    let deg = c.positive(key, deg, "an attitude error size in deg")?;
    if deg >= 360.0 {
        return Err(c.error(key, format!("got {deg}, expected an attitude error size below 360 deg")));
    }
    Ok(deg.to_radians())
}

/// `[deputy.control.model]` with `model_gravity`: the flight software's
/// constants, each defaulting to the truth's.
fn model_constants(
    c: &Checker,
    key: &str,
    gravity: ModelGravityKind,
    m: &ModelSection,
    defaults: &Defaults,
) -> Result<ModelConstants, ScenarioError> {
    let k = |field: &str| format!("{key}.{field}");
    let gravity = match gravity {
        ModelGravityKind::Keplerian => {
            for (field, value) in [("j2", m.j2), ("radius_m", m.radius_m)] {
                if value.is_some() {
                    return Err(c.error(&k(field), "applies only with model_gravity = \"j2\""));
                }
            }
            ChiefGravity::Keplerian
        }
        ModelGravityKind::J2 => ChiefGravity::J2 {
            j2: c.finite(&k("j2"), m.j2.unwrap_or(EGM96_ZONALS[0]))?,
            radius: c.positive(&k("radius_m"), m.radius_m.unwrap_or(R_EARTH), "a reference radius in m")?,
        },
    };
    Ok(ModelConstants {
        mu_m3_s2: c.positive(&k("mu_m3_s2"), m.mu_m3_s2.unwrap_or(defaults.mu_m3_s2), "a gravitational parameter")?,
        gravity,
        mass_kg: c.positive(&k("mass_kg"), m.mass_kg.unwrap_or(defaults.spacecraft.mass_kg), "a mass in kg")?,
        inertia_kg_m2: match &m.inertia_kg_m2 {
            Some(rows) => c.inertia(&k("inertia_kg_m2"), rows)?,
            None => defaults.spacecraft.inertia_kg_m2,
        },
        gravity_gradient: m.gravity_gradient,
    })
}

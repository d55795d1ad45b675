//! From the file as written ([`super::schema`]) to a checked, SI
//! [`Scenario`]. Every rejection names the key path, the value and what was
//! expected.

use super::checker::Checker;
use super::schema::{
    AttitudeReferenceKind, AttitudeSection, IntegratorSection, MethodKind, OrbitSection, SafetySection, ScenarioFile,
    SpacecraftSection,
};
use super::{AttitudeReference, Chief, Deputy, InitialAttitude, Safety, Scenario, ScenarioError, Spacecraft};
use crate::astro::constants::{GM_EARTH, R_EARTH};
use crate::astro::elements::ClassicalElements;
use crate::astro::ellipsoid::radial_height;
use crate::astro::hill::HillFrame;
use crate::astro::rotation::Mrp;
use crate::astro::time::parse_utc;
use crate::dynamics::integrator::{Method, Tolerances};
use crate::env::surface::{Panel, DEFAULT_DRAG_COEFFICIENT};

/// The largest residual dipole accepted, A·m² (a magnetorquer's full dipole
/// is a few hundred).
const MAX_RESIDUAL_DIPOLE_A_M2: f64 = 1000.0;
use nalgebra::Vector3;

/// Default relative tolerance of the adaptive integrators.
pub const DEFAULT_RELATIVE_TOLERANCE: f64 = 1e-11;
/// Default absolute tolerance of the adaptive integrators (m, m/s, rad/s, kg).
pub const DEFAULT_ABSOLUTE_TOLERANCE: f64 = 1e-10;
/// Tolerances accepted: relative in [1e-15, 1e-3], absolute in [1e-15, 1e-3]
/// (tighter is below rounding; looser controls nothing).
const TOLERANCE_RANGE: (f64, f64) = (1e-15, 1e-3);
/// The smallest integration step accepted, s (below it, a run of a day
/// takes 10¹¹ steps).
pub const MIN_STEP_S: f64 = 1e-6;
/// Default `safety.keep_out_radius_m`, m.
pub const DEFAULT_KEEP_OUT_RADIUS_M: f64 = 5.0;
/// Default `safety.max_angular_rate_rad_s`, rad/s (57°/s).
pub const DEFAULT_MAX_ANGULAR_RATE_RAD_S: f64 = 1.0;
/// Default `safety.max_range_m`, m (100 km).
pub const DEFAULT_MAX_RANGE_M: f64 = 1e5;
/// Default `safety.max_steps_per_output`.
pub const DEFAULT_MAX_STEPS_PER_OUTPUT: u64 = 10_000_000;
/// Default `safety.max_output_rows` (a row is about 200 bytes per spacecraft).
pub const DEFAULT_MAX_OUTPUT_ROWS: u64 = 1_000_000;
/// Default `safety.max_ticks` (per controlled deputy).
pub const DEFAULT_MAX_TICKS: u64 = 10_000_000;
/// The chief's apoapsis must be inside the Earth's Hill sphere (about
/// 1.5 million km): beyond it the Sun, not the Earth, holds the orbit.
const MAX_APOAPSIS_M: f64 = 1.5e9;

/// The largest initial relative speed of a deputy, m/s: formations drift
/// at mm/s to m/s; 10 km/s is another orbit crossing the chief's.
pub const MAX_RELATIVE_SPEED_M_S: f64 = 1e4;

/// The chief's initial position and two-body Hill frame (to place the
/// deputies against the ground; none if the elements have no state).
fn initial_hill_frame(elements: &ClassicalElements) -> Option<(Vector3<f64>, HillFrame)> {
    let (r, v) = elements.to_cartesian(GM_EARTH).ok()?;
    let gravity = -GM_EARTH / r.norm().powi(3) * r;
    Some((r, HillFrame::new(&r, &v, &gravity, &Vector3::zeros())?))
}

/// Check a parsed file; `source` names it in error messages.
pub fn validate(file: ScenarioFile, source: &str) -> Result<Scenario, ScenarioError> {
    let c = Checker { source };
    let name = c.name("name", file.name.as_deref().unwrap_or("scenario"))?;
    let epoch = parse_utc(&file.epoch_utc)
        .map_err(|e| c.error("epoch_utc", format!("got {:?}, expected an ISO 8601 UTC epoch ({e})", file.epoch_utc)))?;
    let duration_s = c.positive("duration_s", file.duration_s, "a positive duration in s")?;
    let output_interval_s = c.positive("output_interval_s", file.output_interval_s, "a positive interval in s")?;
    let safety = safety(&c, &file.safety)?;
    let rows = (duration_s / output_interval_s).ceil() + 1.0;
    if rows > safety.max_output_rows as f64 {
        return Err(c.error(
            "output_interval_s",
            format!(
                "got {output_interval_s} s over {duration_s} s: {rows:.3e} output rows, above safety.max_output_rows = {} (raise it to write them)",
                safety.max_output_rows
            ),
        ));
    }
    let gravity = super::environment::gravity(&c, &file.gravity)?;
    let integrator = integrator(&c, &file.integrator)?;
    let fixed = match &integrator {
        Method::Rk4 { step } => Some(("integrator.step_s", *step)),
        Method::DormandPrince54(t) | Method::PrinceDormand87(t) => t.max_step.map(|h| ("integrator.max_step_s", h)),
    };
    if let Some((step_key, step)) = fixed {
        let steps = output_interval_s.min(duration_s) / step;
        if steps > safety.max_steps_per_output as f64 {
            return Err(c.error(
                step_key,
                format!(
                    "got {step} s: {steps:.3e} steps per output interval, above safety.max_steps_per_output = {}",
                    safety.max_steps_per_output
                ),
            ));
        }
    }

    let control_period_s =
        c.positive("control_period_s", file.control_period_s.unwrap_or(1.0), "a tick period in s")?;
    let chief_spacecraft = spacecraft(&c, "chief.spacecraft", &file.chief.spacecraft)?;
    let chief = Chief {
        elements: orbit(&c, &file.chief.orbit)?,
        spacecraft: chief_spacecraft.clone(),
        attitude: attitude(&c, "chief.attitude", &file.chief.attitude)?,
    };
    rate_within(&c, "chief.attitude.angular_velocity_deg_s", &chief.attitude, &safety)?;

    let mut deputies: Vec<Deputy> = Vec::with_capacity(file.deputies.len());
    for (index, raw) in file.deputies.iter().enumerate() {
        let key = |field: &str| format!("deputy[{index}].{field}");
        let name = match &raw.name {
            Some(n) => c.name(&key("name"), n)?,
            None => format!("deputy{}", index + 1),
        };
        if name == "chief" || deputies.iter().any(|d| d.name == name) {
            return Err(c.error(&key("name"), format!("got {name:?}, expected a name not used by another spacecraft")));
        }
        let spacecraft = match &raw.spacecraft {
            Some(s) => spacecraft(&c, &key("spacecraft"), s)?,
            None => chief_spacecraft.clone(),
        };
        let attitude = attitude(&c, &key("attitude"), &raw.attitude)?;
        rate_within(&c, &key("attitude.angular_velocity_deg_s"), &attitude, &safety)?;
        let setup = super::actuators::actuators(
            &c,
            &format!("deputy[{index}]"),
            raw.actuators.as_ref(),
            raw.control.as_ref().and_then(|control| control.model.centre_of_mass_body_m.as_ref()),
            control_period_s,
            spacecraft.mass_kg,
        )?;
        if raw.control.is_none() && setup.actuators.thrusters().is_some() {
            return Err(c.error(
                &key("actuators"),
                "thrusters on a deputy without [deputy.control]: nothing would fire them (an uncontrolled deputy flies free)",
            ));
        }
        let control = match &raw.control {
            Some(control) => Some(super::control::deputy_control(
                &c,
                &format!("deputy[{index}]"),
                raw.guidance.as_ref(),
                control,
                &super::control::Defaults {
                    epoch_tt_s: crate::astro::time::tt_seconds_past_j2000(&epoch),
                    mu_m3_s2: GM_EARTH,
                    spacecraft: &spacecraft,
                    actuation: &setup.model_actuation,
                    coupled: setup.actuators.coupled(),
                    period_s: control_period_s,
                },
            )?),
            None if raw.guidance.is_some() => {
                return Err(c.error(&key("guidance"), "given without [deputy.control]: guidance needs a controller"));
            }
            None => None,
        };
        deputies.push(Deputy {
            name,
            position_hill_m: c.vector(&key("position_hill_m"), &raw.position_hill_m)?,
            velocity_hill_m_s: c.vector(&key("velocity_hill_m_s"), &raw.velocity_hill_m_s)?,
            spacecraft,
            attitude,
            actuators: setup.actuators,
            actuation: setup.truth_actuation,
            control,
        });
    }
    // The initial separations against the keep-out and the range limit,
    // the deputies above the ground and at formation speeds.
    let chief_frame = initial_hill_frame(&chief.elements);
    for (i, d) in deputies.iter().enumerate() {
        let key = format!("deputy[{i}].position_hill_m");
        let range = d.position_hill_m.norm();
        if let Some((r, hill)) = &chief_frame {
            let (dr, _) = hill.relative_from_hill(&d.position_hill_m, &Vector3::zeros());
            let height = radial_height(&(r + dr));
            if height <= 0.0 {
                return Err(
                    c.error(&key, format!("the deputy starts {:.3} km below the Earth's surface", -height / 1e3))
                );
            }
        }
        let speed = d.velocity_hill_m_s.norm();
        if speed > MAX_RELATIVE_SPEED_M_S {
            return Err(c.error(
                &format!("deputy[{i}].velocity_hill_m_s"),
                format!(
                    "got {speed:.3e} m/s, expected a relative speed of at most {MAX_RELATIVE_SPEED_M_S} m/s (a formation, not a crossing orbit)"
                ),
            ));
        }
        if range > safety.max_range_m {
            return Err(c.error(
                &key,
                format!(
                    "the deputy starts {range:.3} m from the chief, beyond safety.max_range_m ({} m)",
                    safety.max_range_m
                ),
            ));
        }
        let closest = std::iter::once(("the chief".to_string(), range))
            .chain(deputies[..i].iter().map(|o| (o.name.clone(), (o.position_hill_m - d.position_hill_m).norm())))
            .find(|(_, r)| *r < safety.keep_out_radius_m);
        if let Some((other, r)) = closest {
            return Err(c.error(
                &key,
                format!(
                    "the deputy starts {r:.3} m from {other}, inside safety.keep_out_radius_m ({} m)",
                    safety.keep_out_radius_m
                ),
            ));
        }
    }
    if deputies.iter().any(|d| d.control.is_some()) {
        let ticks = (duration_s / control_period_s).ceil();
        if ticks > safety.max_ticks as f64 {
            return Err(c.error(
                "control_period_s",
                format!(
                    "got {control_period_s} s over {duration_s} s: {ticks:.3e} ticks, above safety.max_ticks = {} (raise it to run them)",
                    safety.max_ticks
                ),
            ));
        }
    }

    let environment = super::environment::environment(&c, &file.environment, gravity, &epoch, duration_s)?;
    let spacecraft: Vec<&Spacecraft> =
        std::iter::once(&chief.spacecraft).chain(deputies.iter().map(|d| &d.spacecraft)).collect();
    let no_surface = spacecraft.iter().all(|s| s.panels.is_empty());
    for (on, key) in [(environment.srp, "environment.srp"), (environment.drag.is_some(), "environment.drag")] {
        if on && no_surface {
            return Err(c.error(
                key,
                "no spacecraft has a surface: give [[chief.spacecraft.panel]] or [[deputy.spacecraft.panel]] tables",
            ));
        }
    }
    if environment.magnetic.is_some() && spacecraft.iter().all(|s| s.residual_dipole_a_m2 == Vector3::zeros()) {
        return Err(c.error(
            "environment.magnetic",
            "no spacecraft has a residual dipole: give chief.spacecraft.residual_dipole_a_m2 or a deputy's (A·m²)",
        ));
    }
    Ok(Scenario {
        name,
        source: source.to_string(),
        epoch,
        duration_s,
        output_interval_s,
        gravity,
        integrator,
        chief,
        deputies,
        control_period_s,
        safety,
        environment,
    })
}

/// An initial rate within `safety.max_angular_rate_rad_s` (the rate given,
/// against the reference frame: the orbit's rate, 10⁻³ rad/s, is left out).
fn rate_within(c: &Checker, key: &str, attitude: &InitialAttitude, safety: &Safety) -> Result<(), ScenarioError> {
    let rate = attitude.angular_velocity_body.norm();
    if rate > safety.max_angular_rate_rad_s {
        return Err(c.error(
            key,
            format!(
                "{:.3} deg/s is above safety.max_angular_rate_rad_s ({} rad/s): the run would stop at once",
                rate.to_degrees(),
                safety.max_angular_rate_rad_s
            ),
        ));
    }
    Ok(())
}

fn safety(c: &Checker, s: &SafetySection) -> Result<Safety, ScenarioError> {
    let key = |field: &str| format!("safety.{field}");
    let count = |field: &str, value: Option<u64>, default: u64| -> Result<u64, ScenarioError> {
        match value {
            Some(0) => Err(c.error(&key(field), "got 0, expected a count ≥ 1")),
            Some(v) => Ok(v),
            None => Ok(default),
        }
    };
    Ok(Safety {
        keep_out_radius_m: c.non_negative(
            &key("keep_out_radius_m"),
            s.keep_out_radius_m.unwrap_or(DEFAULT_KEEP_OUT_RADIUS_M),
            "a distance in m (0: no keep-out)",
        )?,
        max_angular_rate_rad_s: c.positive(
            &key("max_angular_rate_rad_s"),
            s.max_angular_rate_rad_s.unwrap_or(DEFAULT_MAX_ANGULAR_RATE_RAD_S),
            "a rate in rad/s",
        )?,
        max_range_m: c.positive(&key("max_range_m"), s.max_range_m.unwrap_or(DEFAULT_MAX_RANGE_M), "a range in m")?,
        max_steps_per_output: count("max_steps_per_output", s.max_steps_per_output, DEFAULT_MAX_STEPS_PER_OUTPUT)?,
        max_output_rows: count("max_output_rows", s.max_output_rows, DEFAULT_MAX_OUTPUT_ROWS)?,
        max_ticks: count("max_ticks", s.max_ticks, DEFAULT_MAX_TICKS)?,
        max_wall_s: s.max_wall_s.map(|v| c.positive(&key("max_wall_s"), v, "a time in s")).transpose()?,
    })
}

/// An integration step of at least [`MIN_STEP_S`].
fn step_size(c: &Checker, key: &str, value: f64) -> Result<f64, ScenarioError> {
    if c.finite(key, value)? >= MIN_STEP_S {
        Ok(value)
    } else {
        Err(c.error(key, format!("got {value}, expected a step of at least {MIN_STEP_S:e} s")))
    }
}

fn integrator(c: &Checker, s: &IntegratorSection) -> Result<Method, ScenarioError> {
    let key = |field: &str| format!("integrator.{field}");
    if s.method == MethodKind::Rk4 {
        for (field, value) in [
            ("relative_tolerance", s.relative_tolerance),
            ("absolute_tolerance", s.absolute_tolerance),
            ("initial_step_s", s.initial_step_s),
            ("max_step_s", s.max_step_s),
        ] {
            if value.is_some() {
                return Err(c.error(&key(field), "applies only to the adaptive methods (dp54, dp87), not to rk4"));
            }
        }
        let step = s.step_s.ok_or_else(|| c.error(&key("step_s"), "missing: method = \"rk4\" needs a step in s"))?;
        return Ok(Method::Rk4 { step: step_size(c, &key("step_s"), step)? });
    }
    if s.step_s.is_some() {
        return Err(c.error(&key("step_s"), "applies only to rk4; adaptive methods take initial_step_s / max_step_s"));
    }
    let optional = |field: &str, value: Option<f64>| -> Result<Option<f64>, ScenarioError> {
        value.map(|v| step_size(c, &key(field), v)).transpose()
    };
    let (lo, hi) = TOLERANCE_RANGE;
    let tolerance = |field: &str, value: Option<f64>, default: f64| -> Result<f64, ScenarioError> {
        value.map_or(Ok(default), |v| c.within(&key(field), v, lo, hi, "a tolerance"))
    };
    let tolerances = Tolerances {
        relative: tolerance("relative_tolerance", s.relative_tolerance, DEFAULT_RELATIVE_TOLERANCE)?,
        absolute: tolerance("absolute_tolerance", s.absolute_tolerance, DEFAULT_ABSOLUTE_TOLERANCE)?,
        initial_step: optional("initial_step_s", s.initial_step_s)?,
        max_step: optional("max_step_s", s.max_step_s)?,
    };
    Ok(match s.method {
        MethodKind::Dp54 => Method::DormandPrince54(tolerances),
        _ => Method::PrinceDormand87(tolerances),
    })
}

fn orbit(c: &Checker, o: &OrbitSection) -> Result<ClassicalElements, ScenarioError> {
    let key = |field: &str| format!("chief.orbit.{field}");
    let (a, e) =
        match (o.semi_major_axis_km, o.eccentricity, o.perigee_altitude_km, o.apogee_altitude_km) {
            (Some(a_km), Some(e), None, None) => {
                let e = c.finite(&key("eccentricity"), e)?;
                if !(0.0..1.0).contains(&e) {
                    return Err(c.error(
                        &key("eccentricity"),
                        format!("got {e}, expected 0 <= e < 1 (the chief orbit must be closed)"),
                    ));
                }
                (c.positive(&key("semi_major_axis_km"), a_km, "a positive semi-major axis in km")? * 1e3, e)
            }
            (None, None, Some(hp_km), Some(ha_km)) => {
                let rp = R_EARTH + c.finite(&key("perigee_altitude_km"), hp_km)? * 1e3;
                let ra = R_EARTH + c.finite(&key("apogee_altitude_km"), ha_km)? * 1e3;
                if ra < rp {
                    return Err(c.error(
                        &key("apogee_altitude_km"),
                        format!("got {ha_km}, expected an apogee altitude >= the perigee altitude ({hp_km} km)"),
                    ));
                }
                ((rp + ra) / 2.0, (ra - rp) / (ra + rp))
            }
            _ => return Err(c.error(
                "chief.orbit",
                "expected either semi_major_axis_km and eccentricity, or perigee_altitude_km and apogee_altitude_km",
            )),
        };
    let apoapsis = a * (1.0 + e);
    if apoapsis.is_nan() || apoapsis > MAX_APOAPSIS_M {
        let field = if o.semi_major_axis_km.is_some() { "semi_major_axis_km" } else { "apogee_altitude_km" };
        return Err(c.error(
            &key(field),
            format!(
                "the apoapsis radius is {:.4e} km, expected one inside the Earth's Hill sphere ({:.1e} km): beyond it the chief does not orbit the Earth",
                apoapsis / 1e3,
                MAX_APOAPSIS_M / 1e3
            ),
        ));
    }
    let perigee_altitude_km = (a * (1.0 - e) - R_EARTH) / 1e3;
    if perigee_altitude_km <= 0.0 {
        return Err(c.error(
            "chief.orbit",
            format!("perigee altitude is {perigee_altitude_km:.3} km, expected a perigee above the Earth's surface"),
        ));
    }
    let inclination = c.finite(&key("inclination_deg"), o.inclination_deg)?;
    if !(0.0..=180.0).contains(&inclination) {
        return Err(c.error(&key("inclination_deg"), format!("got {inclination}, expected 0 <= i <= 180 deg")));
    }
    Ok(ClassicalElements {
        p: a * (1.0 - e * e),
        e,
        i: inclination.to_radians(),
        raan: c.finite(&key("raan_deg"), o.raan_deg)?.to_radians(),
        argp: c.finite(&key("arg_perigee_deg"), o.arg_perigee_deg)?.to_radians(),
        nu: c.finite(&key("true_anomaly_deg"), o.true_anomaly_deg)?.to_radians(),
    })
}

fn spacecraft(c: &Checker, key: &str, s: &SpacecraftSection) -> Result<Spacecraft, ScenarioError> {
    let mass_kg = c.positive(&format!("{key}.mass_kg"), s.mass_kg, "a positive mass in kg")?;
    let inertia_kg_m2 = c.inertia(&format!("{key}.inertia_kg_m2"), &s.inertia_kg_m2)?;
    let mut panels = Vec::with_capacity(s.panels.len());
    if s.panels.len() > MAX_PANELS {
        return Err(
            c.error(&format!("{key}.panel"), format!("{} panels, expected at most {MAX_PANELS}", s.panels.len()))
        );
    }
    for (i, p) in s.panels.iter().enumerate() {
        let k = |field: &str| format!("{key}.panel[{i}].{field}");
        let specular = c.within(&k("specular"), p.specular.unwrap_or(0.0), 0.0, 1.0, "a reflectivity")?;
        let diffuse = c.within(&k("diffuse"), p.diffuse.unwrap_or(0.0), 0.0, 1.0, "a reflectivity")?;
        if specular + diffuse > 1.0 {
            return Err(c.error(
                &k("diffuse"),
                format!("specular + diffuse = {}, expected at most 1 (the rest is absorbed)", specular + diffuse),
            ));
        }
        let centroid = c.vector_or_zero(&k("centroid_body_m"), p.centroid_body_m.as_ref())?;
        let drag_coefficient = c.within(
            &k("drag_coefficient"),
            p.drag_coefficient.unwrap_or(DEFAULT_DRAG_COEFFICIENT),
            0.0,
            10.0,
            "a drag coefficient",
        )?;
        if centroid.norm() > MAX_PANEL_DISTANCE_M {
            return Err(c.error(
                &k("centroid_body_m"),
                format!("{:.3} m from the centre of mass, expected at most {MAX_PANEL_DISTANCE_M} m", centroid.norm()),
            ));
        }
        panels.push(Panel {
            area_m2: panel_area(c, &k("area_m2"), p.area_m2)?,
            normal_body: c.direction(&k("normal_body"), &p.normal_body)?,
            centroid_body_m: centroid,
            specular,
            diffuse,
            drag_coefficient,
        });
    }
    let residual_dipole_a_m2 =
        c.vector_or_zero(&format!("{key}.residual_dipole_a_m2"), s.residual_dipole_a_m2.as_ref())?;
    if residual_dipole_a_m2.norm() > MAX_RESIDUAL_DIPOLE_A_M2 {
        return Err(c.error(
            &format!("{key}.residual_dipole_a_m2"),
            format!(
                "{:.3} A·m², expected at most {MAX_RESIDUAL_DIPOLE_A_M2} A·m² (a residual dipole is 0.01–10 A·m²)",
                residual_dipole_a_m2.norm()
            ),
        ));
    }
    Ok(Spacecraft { mass_kg, inertia_kg_m2, panels, residual_dipole_a_m2 })
}

/// A panel area, m², in (0, [`MAX_PANEL_AREA_M2`]].
fn panel_area(c: &Checker, key: &str, area: f64) -> Result<f64, ScenarioError> {
    let area = c.positive(key, area, "an area in m²")?;
    if area > MAX_PANEL_AREA_M2 {
        return Err(c.error(key, format!("got {area} m², expected at most {MAX_PANEL_AREA_M2} m²")));
    }
    Ok(area)
}

/// The most panels a spacecraft may have.
pub const MAX_PANELS: usize = 64;
/// The largest panel accepted, m².
pub const MAX_PANEL_AREA_M2: f64 = 1e4;
/// The farthest panel centroid from the centre of mass accepted, m.
pub const MAX_PANEL_DISTANCE_M: f64 = 100.0;

fn attitude(c: &Checker, key: &str, s: &AttitudeSection) -> Result<InitialAttitude, ScenarioError> {
    let sigma = c.vector_or_zero(&format!("{key}.mrp"), s.mrp.as_ref())?;
    let rate = c.vector_or_zero(&format!("{key}.angular_velocity_deg_s"), s.angular_velocity_deg_s.as_ref())?;
    Ok(InitialAttitude {
        reference: match s.reference {
            AttitudeReferenceKind::Eci => AttitudeReference::Eci,
            AttitudeReferenceKind::Hill => AttitudeReference::Hill,
        },
        mrp: Mrp::from_vector(sigma).shadow_switched(),
        angular_velocity_body: rate.map(f64::to_radians),
    })
}

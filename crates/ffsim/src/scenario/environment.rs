//! `[gravity]` and `[environment]`: which truth models run, checked.

use super::checker::Checker;
use super::schema::{
    AtmosphereName, BodyName, EnvironmentSection, EopKind, GravityFieldName, GravityKind, GravitySection,
    MagneticModelName, SpaceWeatherKind,
};
use super::{EopSetting, GravityModel, ScenarioError};
use crate::astro::earth_orientation::eop::EopTable;
use crate::astro::time::{epoch_from_tt_seconds_past_j2000, format_utc, tt_seconds_past_j2000, TT_MINUS_TAI_S};
use crate::env::atmosphere::nrlmsise::{UtcClock, Weather};
use crate::env::atmosphere::space_weather::{SpaceWeather, SpaceWeatherTable};
use crate::env::atmosphere::Atmosphere;
use crate::env::gravity::gfc::ShippedField;
use crate::env::gravity::MAX_ZONAL_DEGREE;
use crate::env::magnetic::igrf::Igrf;
use crate::env::magnetic::MagneticModel;
use hifitime::Epoch;

/// Arcseconds to radians.
const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
/// The largest |UT1 − UTC| the IERS keeps, s.
const MAX_UT1_UTC_S: f64 = 0.9;
/// The largest polar-motion component accepted, arcsec (observed ≤ 0.6″).
const MAX_POLAR_MOTION_ARCSEC: f64 = 2.0;

/// `[gravity]`.
pub(super) fn gravity(c: &Checker, g: &GravitySection) -> Result<GravityModel, ScenarioError> {
    let only_harmonics =
        |key: &str| Err(c.error(&format!("gravity.{key}"), "applies only to model = \"spherical_harmonics\""));
    if g.model != GravityKind::SphericalHarmonics {
        if g.order.is_some() {
            return only_harmonics("order");
        }
        if g.field.is_some() {
            return only_harmonics("field");
        }
    }
    match (g.model, g.degree) {
        (GravityKind::PointMass, None) => Ok(GravityModel::PointMass),
        (GravityKind::J2, None) => Ok(GravityModel::Zonal { degree: 2 }),
        (GravityKind::Zonal, None) => Ok(GravityModel::Zonal { degree: MAX_ZONAL_DEGREE }),
        (GravityKind::Zonal, Some(d)) if (2..=MAX_ZONAL_DEGREE).contains(&d) => Ok(GravityModel::Zonal { degree: d }),
        (GravityKind::Zonal, Some(d)) => {
            Err(c.error("gravity.degree", format!("got {d}, expected a zonal degree from 2 to {MAX_ZONAL_DEGREE}")))
        }
        (GravityKind::SphericalHarmonics, None) => Err(c.error(
            "gravity.degree",
            "missing: model = \"spherical_harmonics\" needs a degree (20 is usual for formation flying in LEO)",
        )),
        (GravityKind::SphericalHarmonics, Some(degree)) => {
            let field = match g.field.unwrap_or(GravityFieldName::Egm96) {
                GravityFieldName::Egm96 => ShippedField::Egm96,
                GravityFieldName::Jgm3 => ShippedField::Jgm3,
            };
            let most = field.coefficients().max_degree;
            if !(2..=most).contains(&degree) {
                return Err(c.error(
                    "gravity.degree",
                    format!("got {degree}, expected 2 to {most} (the shipped {} field)", field.key()),
                ));
            }
            let order = g.order.unwrap_or(degree);
            if order > degree {
                return Err(c.error("gravity.order", format!("got {order}, expected at most the degree {degree}")));
            }
            Ok(GravityModel::Harmonics { field, degree, order })
        }
        (_, Some(d)) => Err(c.error(
            "gravity.degree",
            format!("got {d}, but `degree` applies only to model = \"zonal\" or \"spherical_harmonics\""),
        )),
    }
}

/// `[environment]`: each model off unless its table is given. The run
/// (`epoch`, `duration_s`) must lie inside the date-bound models' data.
pub(super) fn environment(
    c: &Checker,
    e: &EnvironmentSection,
    gravity: GravityModel,
    epoch: &Epoch,
    duration_s: f64,
) -> Result<super::Environment, ScenarioError> {
    let (mut sun, mut moon) = (false, false);
    if let Some(t) = e.third_body.as_ref().filter(|t| t.enabled.unwrap_or(true)) {
        let bodies = t.bodies.clone().unwrap_or_else(|| vec![BodyName::Sun, BodyName::Moon]);
        if bodies.is_empty() {
            return Err(c.error(
                "environment.third_body.bodies",
                "empty: list \"sun\", \"moon\" or both, or set enabled = false",
            ));
        }
        for (i, b) in bodies.iter().enumerate() {
            let flag = if *b == BodyName::Sun { &mut sun } else { &mut moon };
            if *flag {
                return Err(c.error(&format!("environment.third_body.bodies[{i}]"), format!("{b:?} is listed twice")));
            }
            *flag = true;
        }
    }
    let start_tt = tt_seconds_past_j2000(epoch);
    let end_tt = start_tt + duration_s;
    let magnetic = match e.magnetic.as_ref().filter(|m| m.enabled.unwrap_or(true)) {
        None => None,
        Some(m) => {
            let model = match m.model.unwrap_or(MagneticModelName::Igrf14) {
                MagneticModelName::Igrf14 => MagneticModel::Igrf14,
                MagneticModelName::Dipole => MagneticModel::Dipole,
            };
            for tt in [start_tt, end_tt] {
                if let Err(outside) = Igrf::shipped().covers(tt) {
                    return Err(c.error("environment.magnetic", format!("{outside}: the run is outside the model")));
                }
            }
            Some(model)
        }
    };
    let drag =
        e.drag.as_ref().filter(|d| d.enabled.unwrap_or(true)).map(|d| drag(c, d, epoch, duration_s)).transpose()?;
    let needs_earth = matches!(gravity, GravityModel::Harmonics { .. }) || magnetic.is_some() || drag.is_some();
    let earth_rotation = match &e.earth_rotation {
        None => needs_earth.then_some(EopSetting::None),
        Some(r) => Some(eop(c, r, start_tt, end_tt)?),
    };
    Ok(super::Environment {
        gravity_gradient: e.gravity_gradient.as_ref().is_some_and(|m| m.enabled.unwrap_or(true)),
        sun,
        moon,
        srp: e.srp.as_ref().is_some_and(|m| m.enabled.unwrap_or(true)),
        earth_rotation,
        magnetic,
        drag,
    })
}

/// `[environment.earth_rotation]`.
fn eop(
    c: &Checker,
    r: &super::schema::EarthRotationSection,
    start_tt: f64,
    end_tt: f64,
) -> Result<EopSetting, ScenarioError> {
    let kind = r.eop.unwrap_or(EopKind::None);
    let constants = [("ut1_utc_s", r.ut1_utc_s), ("xp_arcsec", r.xp_arcsec), ("yp_arcsec", r.yp_arcsec)];
    if kind != EopKind::Constant {
        if let Some((key, _)) = constants.iter().find(|(_, v)| v.is_some()) {
            return Err(c.error(&format!("environment.earth_rotation.{key}"), "applies only to eop = \"constant\""));
        }
    }
    match kind {
        EopKind::None => Ok(EopSetting::None),
        EopKind::Table => {
            let table = EopTable::shipped();
            for tt in [start_tt, end_tt] {
                if let Err(outside) = table.at(tt - TT_MINUS_TAI_S) {
                    let when = format_utc(&epoch_from_tt_seconds_past_j2000(tt));
                    return Err(c.error(
                        "environment.earth_rotation.eop",
                        format!("{outside} ({when}): use eop = \"constant\" or \"none\" outside it"),
                    ));
                }
            }
            Ok(EopSetting::Table)
        }
        EopKind::Constant => {
            let key = |k: &str| format!("environment.earth_rotation.{k}");
            let ut1 = c.within(
                &key("ut1_utc_s"),
                r.ut1_utc_s.unwrap_or(0.0),
                -MAX_UT1_UTC_S,
                MAX_UT1_UTC_S,
                "UT1 − UTC in s",
            )?;
            let polar = |k: &str, v: Option<f64>| {
                c.within(
                    &key(k),
                    v.unwrap_or(0.0),
                    -MAX_POLAR_MOTION_ARCSEC,
                    MAX_POLAR_MOTION_ARCSEC,
                    "a polar motion in arcsec",
                )
            };
            Ok(EopSetting::Constant {
                ut1_minus_utc_s: ut1,
                xp_rad: polar("xp_arcsec", r.xp_arcsec)? * ARCSEC,
                yp_rad: polar("yp_arcsec", r.yp_arcsec)? * ARCSEC,
            })
        }
    }
}

/// NRLMSISE-00's activity when none is given: F10.7 = F10.7a = 150 sfu
/// (moderate), Ap = 15.
const DEFAULT_F107: f64 = 150.0;
const DEFAULT_AP: f64 = 15.0;

/// `[environment.drag]`.
fn drag(
    c: &Checker,
    d: &super::schema::DragSection,
    epoch: &Epoch,
    duration_s: f64,
) -> Result<Atmosphere, ScenarioError> {
    let key = |k: &str| format!("environment.drag.{k}");
    let atmosphere = d.atmosphere.unwrap_or(AtmosphereName::HarrisPriester);
    let weather = [("f107", d.f107), ("f107a", d.f107a), ("ap", d.ap)];
    if atmosphere != AtmosphereName::Nrlmsise00 {
        if let Some((k, _)) = weather.iter().find(|(_, v)| v.is_some()) {
            return Err(c.error(&key(k), "applies only to atmosphere = \"nrlmsise00\""));
        }
        if d.space_weather.is_some() {
            return Err(c.error(&key("space_weather"), "applies only to atmosphere = \"nrlmsise00\""));
        }
    }
    if atmosphere != AtmosphereName::HarrisPriester && d.cosine_exponent.is_some() {
        return Err(c.error(&key("cosine_exponent"), "applies only to atmosphere = \"harris_priester\""));
    }
    match atmosphere {
        AtmosphereName::Exponential => Ok(Atmosphere::Exponential),
        AtmosphereName::HarrisPriester => Ok(Atmosphere::HarrisPriester {
            cosine_exponent: c.within(
                &key("cosine_exponent"),
                d.cosine_exponent.unwrap_or(4.0),
                2.0,
                12.0,
                "an exponent",
            )?,
        }),
        AtmosphereName::Nrlmsise00 => {
            let clock = UtcClock::starting(epoch);
            let weather = match d.space_weather.unwrap_or(SpaceWeatherKind::Constant) {
                SpaceWeatherKind::Constant => {
                    let flux = |k: &str, v: Option<f64>| {
                        c.within(&key(k), v.unwrap_or(DEFAULT_F107), 50.0, 400.0, "a flux in sfu")
                    };
                    Weather::Constant(SpaceWeather {
                        f107: flux("f107", d.f107)?,
                        f107a: flux("f107a", d.f107a)?,
                        ap: c.within(&key("ap"), d.ap.unwrap_or(DEFAULT_AP), 0.0, 400.0, "a daily Ap")?,
                    })
                }
                SpaceWeatherKind::Table => {
                    if let Some((k, _)) = weather.iter().find(|(_, v)| v.is_some()) {
                        return Err(c.error(&key(k), "applies only to space_weather = \"constant\""));
                    }
                    let start_tt = tt_seconds_past_j2000(epoch);
                    let (first, _, _) = clock.at(start_tt);
                    let (last, _, _) = clock.at(start_tt + duration_s);
                    for mjd in first..=last {
                        if let Err(outside) = SpaceWeatherTable::shipped().day(mjd) {
                            return Err(
                                c.error(&key("space_weather"), format!("{outside}: give f107, f107a and ap instead"))
                            );
                        }
                    }
                    Weather::Table
                }
            };
            Ok(Atmosphere::Nrlmsise00 { weather, clock })
        }
    }
}

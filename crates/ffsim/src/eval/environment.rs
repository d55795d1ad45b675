//! The environment models of `ffsim eval`: gravity, Earth rotation,
//! atmospheric density, the geomagnetic field. SI units, radians.

use super::input::Input;
use super::output::{epoch_tt, Output};
use crate::astro::earth_orientation::gcrf_to_itrf;
use crate::astro::time::{parse_utc, tai_minus_utc_s, tt_seconds_past_j2000, TT_MINUS_TAI_S};
use crate::env::atmosphere::nrlmsise::{self, UtcClock};
use crate::env::atmosphere::space_weather::SpaceWeather;
use crate::env::atmosphere::{exponential, harris_priester};
use crate::env::gravity::gfc::ShippedField;
use crate::env::gravity::harmonics::HarmonicField;
use crate::env::gravity::point_mass_acceleration;
use crate::env::magnetic::igrf::to_spherical;
use crate::env::magnetic::MagneticModel;
use nalgebra::{DMatrix, Vector3};
use serde_json::{Map, Value};

/// `{"field": "egm96" | "jgm3", "degree", "order", "r_ecef"}` → `{"a_ecef"}`
/// (m/s², Earth-fixed, the central term included; [`crate::env::gravity`]).
pub(super) fn gravity(input: &Input) -> Result<Map<String, Value>, String> {
    let name = input.string("field")?;
    let field = ShippedField::from_key(name)
        .ok_or_else(|| format!("\"field\": got {name:?}, expected \"egm96\" or \"jgm3\""))?;
    let coefficients = field.coefficients();
    let degree = input.count("degree", coefficients.max_degree)?;
    let order = input.count("order", degree)?;
    let r = input.vector3("r_ecef")?;
    if r.norm() < 0.5 * coefficients.radius {
        return Err(format!("\"r_ecef\": {:.0} m from the centre; the field is valid outside the Earth", r.norm()));
    }
    let harmonic = HarmonicField::new(coefficients, degree, order).map_err(|e| e.to_string())?;
    let a = point_mass_acceleration(coefficients.gm, &r) + harmonic.acceleration(&r);
    Ok(Output::new("gravity").vector("a_ecef", &a)?.done())
}

/// `{"epoch_utc", "ut1_utc"?, "xp"?, "yp"?}` → `{"gcrf_to_itrf"}` (rows,
/// r_itrf = M r_gcrf; IAU 2006/2000A CIO based, absent EOP keys zero;
/// [`crate::astro::earth_orientation`]).
pub(super) fn earth_rotation(input: &Input) -> Result<Map<String, Value>, String> {
    let epoch = parse_utc(input.string("epoch_utc")?).map_err(|e| format!("\"epoch_utc\": {e}"))?;
    let tt = tt_seconds_past_j2000(&epoch);
    let dut1 = input.optional_number("ut1_utc")?.unwrap_or(0.0);
    if dut1.abs() > 1.0 {
        return Err(format!("\"ut1_utc\": got {dut1} s, expected |UT1 − UTC| ≤ 1 s"));
    }
    let (xp, yp) = (input.optional_number("xp")?.unwrap_or(0.0), input.optional_number("yp")?.unwrap_or(0.0));
    if xp.abs().max(yp.abs()) > 1e-4 {
        return Err("\"xp\", \"yp\": polar motion in rad, expected below 1e-4 (20″)".to_string());
    }
    let ut1 = tt - TT_MINUS_TAI_S - tai_minus_utc_s(&epoch) + dut1;
    let m = gcrf_to_itrf(tt, ut1, xp, yp);
    Ok(Output::new("earth_rotation").matrix("gcrf_to_itrf", &DMatrix::from_fn(3, 3, |i, j| m[(i, j)]))?.done())
}

/// `{"atmosphere": "exponential", "altitude"}`, `{"atmosphere":
/// "harris_priester", "r_ecef", "sun_ecef", "cosine_exponent"}`,
/// `{"atmosphere": "nrlmsise00", "epoch_utc", "latitude", "longitude",
/// "altitude", "f107", "f107a", "ap"}` → `{"rho"}` (kg/m³;
/// [`crate::env::atmosphere`]).
pub(super) fn density(input: &Input) -> Result<Map<String, Value>, String> {
    let rho = match input.string("atmosphere")? {
        "exponential" => {
            let h = input.number("altitude")?;
            if !(-1e3..=1e7).contains(&h) {
                return Err(format!("\"altitude\": got {h} m, expected −1 km to 10 000 km"));
            }
            exponential::density_at_altitude(h)
        }
        "harris_priester" => {
            let (r, sun) = (input.vector3("r_ecef")?, input.vector3("sun_ecef")?);
            let n = input.number("cosine_exponent")?;
            if !(0.0..=20.0).contains(&n) {
                return Err(format!("\"cosine_exponent\": got {n}, expected 0 to 20 (2 low inclination … 6 polar)"));
            }
            if r.norm() < 6.3e6 || sun.norm() == 0.0 {
                return Err("\"r_ecef\" must be above the Earth and \"sun_ecef\" non-zero".to_string());
            }
            harris_priester::density(&r, &sun, n)
        }
        "nrlmsise00" => {
            let epoch = parse_utc(input.string("epoch_utc")?).map_err(|e| format!("\"epoch_utc\": {e}"))?;
            let (_, doy, seconds) = UtcClock::starting(&epoch).at(tt_seconds_past_j2000(&epoch));
            let (latitude, longitude, altitude) =
                (input.number("latitude")?, input.number("longitude")?, input.number("altitude")?);
            if latitude.abs() > std::f64::consts::FRAC_PI_2 {
                return Err(format!("\"latitude\": got {latitude}, expected −π/2 to π/2 rad (geodetic)"));
            }
            if !(0.0..=2.0e6).contains(&altitude) {
                return Err(format!("\"altitude\": got {altitude} m, expected 0 to 2 000 km (geodetic)"));
            }
            let weather =
                SpaceWeather { f107: input.number("f107")?, f107a: input.number("f107a")?, ap: input.number("ap")? };
            if weather.f107 <= 0.0 || weather.f107a <= 0.0 || weather.ap < 0.0 {
                return Err("\"f107\", \"f107a\" must be > 0 and \"ap\" ≥ 0".to_string());
            }
            nrlmsise::density_at(doy, seconds, latitude, longitude, altitude, &weather)
        }
        other => {
            return Err(format!(
                "\"atmosphere\": got {other:?}, expected \"exponential\", \"harris_priester\" or \"nrlmsise00\""
            ))
        }
    };
    Ok(Output::new("density").number("rho", rho)?.done())
}

/// `{"field": "igrf14" | "dipole", "epoch_utc", "r", "colatitude", "longitude"}`
/// → `{"b_r", "b_theta", "b_phi"}` (T, geocentric up, south, east;
/// [`crate::env::magnetic`]).
pub(super) fn magnetic(input: &Input) -> Result<Map<String, Value>, String> {
    let name = input.string("field")?;
    let model = MagneticModel::from_key(name)
        .ok_or_else(|| format!("\"field\": got {name:?}, expected \"igrf14\" or \"dipole\""))?;
    let tt = epoch_tt(input)?;
    let (r, theta, phi) = (input.number("r")?, input.number("colatitude")?, input.number("longitude")?);
    if r < 1e6 {
        return Err(format!("\"r\": got {r} m, expected a geocentric radius in m (the model holds above the surface)"));
    }
    if !(0.0..=std::f64::consts::PI).contains(&theta) {
        return Err(format!("\"colatitude\": got {theta}, expected 0 to π rad"));
    }
    let position = r * Vector3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
    let b = model.field_ecef(&position, tt).map_err(|e| e.to_string())?;
    let [up, south, east] = to_spherical(&b, theta, phi);
    Ok(Output::new("magnetic").number("b_r", up)?.number("b_theta", south)?.number("b_phi", east)?.done())
}

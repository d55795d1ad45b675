//! The models `ffsim eval` answers, one function each. SI units, radians.
//!
//! Every output number goes through `Output`, which refuses a NaN or an
//! infinity (JSON has neither, and serde_json would print `null`): such a
//! result is an error line `model "…" produced a non-finite "<key>" (…)`,
//! never a success with a `null` in it. `null` appears only where it is the
//! answer (`a` of a parabola).

use super::input::Input;
use super::output::{epoch_tt, Output};
use crate::astro::elements::ClassicalElements;
use crate::astro::kepler;
use crate::astro::moon::moon_position;
use crate::astro::propagation::propagate_two_body;
use crate::astro::sun::sun_position;
use crate::env::shadow::ShadowModel;
use riccati::care::{solve_care_with, CareOptions};
use serde_json::{Map, Value};

/// A model: reads its keys from the input, returns its output keys.
pub type Model = fn(&Input) -> Result<Map<String, Value>, String>;

/// The model called `name`, if there is one.
pub fn find(name: &str) -> Option<Model> {
    MODELS.iter().find(|(n, _)| *n == name).map(|(_, m)| *m)
}

/// Every model by name (later issues add to this table).
pub const MODELS: &[(&str, Model)] = &[
    ("kepler", kepler),
    ("coe2rv", coe2rv),
    ("rv2coe", rv2coe),
    ("propagate", propagate),
    ("care", care),
    ("sun", sun),
    ("moon", moon),
    ("shadow", shadow),
    ("gravity", super::environment::gravity),
    ("earth_rotation", super::environment::earth_rotation),
    ("density", super::environment::density),
    ("magnetic", super::environment::magnetic),
];

/// `{"e", "M"}` → `{"E", "nu"}` (e < 1), `{"F", "nu"}` (e > 1) or `{"D", "nu"}`
/// (e = 1, Barker: M = D + D³/3, D = tan(ν/2)). ν is in the revolution of M.
/// Every finite M has an answer ([`crate::astro::kepler`]: up to |M| =
/// `f64::MAX`, where F ≈ ln(2|M|/e)).
fn kepler(input: &Input) -> Result<Map<String, Value>, String> {
    let e = input.number("e")?;
    let m = input.number("M")?;
    if e < 0.0 {
        return Err(format!("\"e\": expected e >= 0, got {e}"));
    }
    let output = Output::new("kepler");
    let output = if e < 1.0 {
        let big_e = kepler::try_eccentric_from_mean(e, m).map_err(|err| err.to_string())?;
        output.number("E", big_e)?.number("nu", kepler::true_from_eccentric(e, big_e))?
    } else if e > 1.0 {
        let f = kepler::try_hyperbolic_from_mean(e, m).map_err(|err| err.to_string())?;
        output.number("F", f)?.number("nu", kepler::true_from_hyperbolic(e, f))?
    } else {
        let d = kepler::try_parabolic_from_mean(m).map_err(|err| err.to_string())?;
        output.number("D", d)?.number("nu", kepler::true_from_parabolic(d))?
    };
    Ok(output.done())
}

fn elements(input: &Input) -> Result<ClassicalElements, String> {
    Ok(ClassicalElements {
        p: input.number("p")?,
        e: input.number("e")?,
        i: input.number("i")?,
        raan: input.number("raan")?,
        argp: input.number("argp")?,
        nu: input.number("nu")?,
    })
}

/// `{"mu", "p", "e", "i", "raan", "argp", "nu"}` → `{"r", "v"}`.
fn coe2rv(input: &Input) -> Result<Map<String, Value>, String> {
    let mu = input.number("mu")?;
    let (r, v) = elements(input)?.to_cartesian(mu).map_err(|e| e.to_string())?;
    Ok(Output::new("coe2rv").vector("r", &r)?.vector("v", &v)?.done())
}

/// `{"mu", "r", "v"}` → `{"p", "a", "e", "i", "raan", "argp", "nu"}`, `a` null
/// for a parabola (conventions of [`crate::astro::elements`]).
fn rv2coe(input: &Input) -> Result<Map<String, Value>, String> {
    let mu = input.number("mu")?;
    let (r, v) = (input.vector3("r")?, input.vector3("v")?);
    let el = ClassicalElements::from_cartesian(mu, &r, &v).map_err(|e| e.to_string())?;
    let output = Output::new("rv2coe").number("p", el.p)?.optional("a", el.semi_major_axis())?;
    let output = output.number("e", el.e)?.number("i", el.i)?.number("raan", el.raan)?;
    Ok(output.number("argp", el.argp)?.number("nu", el.nu)?.done())
}

/// `{"mu", "r", "v", "dt"}` → `{"r", "v"}`: two-body, any conic, dt of either sign.
fn propagate(input: &Input) -> Result<Map<String, Value>, String> {
    let mu = input.number("mu")?;
    let (r0, v0) = (input.vector3("r")?, input.vector3("v")?);
    let dt = input.number("dt")?;
    let (r, v) = propagate_two_body(mu, &r0, &v0, dt).map_err(|e| e.to_string())?;
    Ok(Output::new("propagate").vector("r", &r)?.vector("v", &v)?.done())
}

/// `{"epoch_utc"}` → `{"r_gcrf"}`: the analytic geocentric Sun, m
/// ([`crate::astro::sun`]; geometric, J2000 axes ≈ GCRF).
fn sun(input: &Input) -> Result<Map<String, Value>, String> {
    Ok(Output::new("sun").vector("r_gcrf", &sun_position(epoch_tt(input)?))?.done())
}

/// `{"epoch_utc"}` → `{"r_gcrf"}`: the analytic geocentric Moon, m
/// ([`crate::astro::moon`]).
fn moon(input: &Input) -> Result<Map<String, Value>, String> {
    Ok(Output::new("moon").vector("r_gcrf", &moon_position(epoch_tt(input)?))?.done())
}

/// `{"shadow_model": "conical" | "cylindrical", "r_gcrf", "sun_gcrf",
/// "earth_radius", "sun_radius"}` → `{"nu"}` ([`crate::env::shadow`]: 1
/// sunlit, 0 umbra).
fn shadow(input: &Input) -> Result<Map<String, Value>, String> {
    let model = match input.string("shadow_model")? {
        "conical" => ShadowModel::Conical,
        "cylindrical" => ShadowModel::Cylindrical,
        other => return Err(format!("\"shadow_model\": got {other:?}, expected \"conical\" or \"cylindrical\"")),
    };
    let (r, s) = (input.vector3("r_gcrf")?, input.vector3("sun_gcrf")?);
    let (re, rs) = (input.number("earth_radius")?, input.number("sun_radius")?);
    if !(re > 0.0 && rs > 0.0) {
        return Err("\"earth_radius\", \"sun_radius\": expected radii > 0".to_string());
    }
    if r.norm() <= re || (s - r).norm() <= rs {
        return Err("\"r_gcrf\": the spacecraft must be outside both the Earth and the Sun".to_string());
    }
    Ok(Output::new("shadow").number("nu", crate::env::shadow::shadow(model, &r, &s, re, rs))?.done())
}

/// The largest state and input counts `care` takes.
pub const MAX_CARE_ORDER: usize = 1000;

/// `{"A", "B", "Q", "R"}` (rows as inner arrays) → `{"X", "residual"}`: the
/// stabilising solution of `AᵀX + XA − XBR⁻¹BᵀX + Q = 0` ([`riccati::care`])
/// and its normalised residual; no stabilising solution is an error.
///
/// Q must be symmetric and R symmetric positive definite, but Q need not be
/// positive semidefinite: the solver runs with `require_semidefinite_q: false`
/// (its default rejects an indefinite Q, which LQR weights never are), so
/// problems such as CAREX 2.5 (Laub's H∞ example, Q indefinite) are answered
/// whenever a stabilising solution exists, and are an error line
/// (`no stabilising solution: …`) when none does.
fn care(input: &Input) -> Result<Map<String, Value>, String> {
    let (a, b, q, r) = (input.matrix("A")?, input.matrix("B")?, input.matrix("Q")?, input.matrix("R")?);
    if a.nrows().max(b.ncols()) > MAX_CARE_ORDER {
        return Err(format!(
            "A is {}×{} and B {}×{}: at most {MAX_CARE_ORDER} states and inputs (the solve is O(n³) on a 2n Hamiltonian; CAREX goes to n = 421)",
            a.nrows(),
            a.ncols(),
            b.nrows(),
            b.ncols()
        ));
    }
    let options = CareOptions { require_semidefinite_q: false, ..CareOptions::default() };
    let solution = solve_care_with(&a, &b, &q, &r, &options).map_err(|e| e.to_string())?;
    let output = Output::new("care").matrix("X", &solution.x)?;
    Ok(output.number("residual", solution.diagnostics.residual)?.done())
}

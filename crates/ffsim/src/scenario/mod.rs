//! Scenarios: the TOML file a user writes, checked and converted to SI.
//!
//! [`Scenario::from_toml`] parses with unknown keys rejected, then
//! [`validate`] checks every value. All failures are a [`ScenarioError`]
//! naming the file, the key path, the value and what was expected. The key
//! reference is in `docs/user-guide.md`. The same validation serves a
//! scenario written in code ([`builder`]), and the shipped scenarios are
//! [`presets`] to start from.
//!
//! Checks that need the models — the bandwidth of each loop against its
//! control period, the keep-out of the target path — run just before a run
//! starts (`crate::sim::preflight`).

pub mod actuators;
pub mod builder;
mod checker;
mod control;
mod environment;
mod error;
pub mod presets;
pub mod schema;
mod validate;

pub use actuators::DeputyActuators;
pub use builder::ScenarioBuilder;
pub use error::ScenarioError;
pub use validate::{
    validate, DEFAULT_ABSOLUTE_TOLERANCE, DEFAULT_KEEP_OUT_RADIUS_M, DEFAULT_MAX_ANGULAR_RATE_RAD_S,
    DEFAULT_MAX_OUTPUT_ROWS, DEFAULT_MAX_RANGE_M, DEFAULT_MAX_STEPS_PER_OUTPUT, DEFAULT_MAX_TICKS,
    DEFAULT_RELATIVE_TOLERANCE,
};

use crate::astro::elements::ClassicalElements;
use crate::astro::rotation::Mrp;
use crate::dynamics::integrator::Method;
use crate::gnc::config::FlightSoftwareConfig;
use crate::gnc::model::ActuationModel;
use hifitime::Epoch;
use nalgebra::{Matrix3, Vector3};
use std::path::Path;

/// The scenario run by `ffsim run` when no file is given.
pub const DEFAULT_SCENARIO_TOML: &str = include_str!("../../../../scenarios/leo-formation-keeping.toml");
/// How the embedded default scenario is named in messages.
pub const DEFAULT_SCENARIO_SOURCE: &str = "<embedded default scenario>";
/// The largest scenario file read, bytes (16 MiB).
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// A validated scenario, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name, for outputs.
    pub name: String,
    /// Where it came from (file path or the embedded default).
    pub source: String,
    /// Start of the run.
    pub epoch: Epoch,
    /// Length of the run, s.
    pub duration_s: f64,
    /// Output spacing, s.
    pub output_interval_s: f64,
    /// Gravity model.
    pub gravity: GravityModel,
    /// Integration method and settings.
    pub integrator: Method,
    /// The chief.
    pub chief: Chief,
    /// The deputies.
    pub deputies: Vec<Deputy>,
    /// Flight-software tick period of the controlled deputies, s.
    pub control_period_s: f64,
    /// Limits, keep-out and budgets.
    pub safety: Safety,
    /// The truth's perturbations beyond gravity.
    pub environment: Environment,
}

/// The truth's environment models beyond `gravity` (`[environment]`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Environment {
    /// The gravity-gradient torque on every spacecraft.
    pub gravity_gradient: bool,
    /// The Sun's and the Moon's third-body pull.
    pub sun: bool,
    pub moon: bool,
    /// Solar radiation pressure on the panels.
    pub srp: bool,
    /// The Earth's orientation for the Earth-fixed models (`None`: Earth-fixed
    /// axes taken as the ECI axes, allowed only when no model needs the
    /// real Earth, i.e. zonal gravity alone).
    pub earth_rotation: Option<EopSetting>,
    /// The geomagnetic field acting on the residual dipoles.
    pub magnetic: Option<crate::env::magnetic::MagneticModel>,
    /// Drag on the panels, with this atmosphere.
    pub drag: Option<crate::env::atmosphere::Atmosphere>,
}

/// Where the Earth orientation parameters come from (`earth_rotation.eop`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub enum EopSetting {
    /// UT1 = UTC, no polar motion.
    #[default]
    None,
    /// The shipped daily table.
    Table,
    /// Constants.
    Constant {
        /// UT1 − UTC, s.
        ut1_minus_utc_s: f64,
        /// x_p, y_p, rad.
        xp_rad: f64,
        yp_rad: f64,
    },
}

/// What stops a run, what it must keep clear of, what it may cost
/// (`[safety]`, SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Safety {
    /// Minimum separation between spacecraft and of a target from the chief, m.
    pub keep_out_radius_m: f64,
    /// Largest angular rate of any spacecraft before the run stops, rad/s.
    pub max_angular_rate_rad_s: f64,
    /// Largest range of a deputy from the chief before the run stops, m.
    pub max_range_m: f64,
    /// Integrator steps allowed between two outputs.
    pub max_steps_per_output: u64,
    /// Output rows allowed.
    pub max_output_rows: u64,
    /// Ticks allowed per controlled deputy.
    pub max_ticks: u64,
    /// Wall-clock limit, s.
    pub max_wall_s: Option<f64>,
}

/// Which gravity field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GravityModel {
    /// μ/r².
    PointMass,
    /// Point mass + EGM96 J2..J`degree`.
    Zonal {
        /// Highest degree, 2..=6.
        degree: usize,
    },
    /// A shipped spherical-harmonic field, Earth-fixed.
    Harmonics {
        /// Which field.
        field: crate::env::gravity::gfc::ShippedField,
        /// Degree and order of the truncation.
        degree: usize,
        order: usize,
    },
}

impl GravityModel {
    /// Its gravitational parameter, m³/s².
    pub fn mu(&self) -> f64 {
        match self {
            Self::PointMass | Self::Zonal { .. } => crate::astro::constants::GM_EARTH,
            Self::Harmonics { field, .. } => field.coefficients().gm,
        }
    }
}

/// Constant properties of a spacecraft.
#[derive(Debug, Clone, PartialEq)]
pub struct Spacecraft {
    /// Mass at the epoch, kg.
    pub mass_kg: f64,
    /// Inertia, body axes, kg·m² (symmetric positive definite, checked).
    pub inertia_kg_m2: Matrix3<f64>,
    /// The outer surface (none: no surface forces).
    pub panels: Vec<crate::env::surface::Panel>,
    /// Residual magnetic dipole, body axes, A·m².
    pub residual_dipole_a_m2: Vector3<f64>,
}

/// The frame an initial attitude is given against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AttitudeReference {
    /// Inertial (ECI) axes.
    Eci,
    /// The chief's Hill frame.
    Hill,
}

/// Initial attitude of a spacecraft relative to a reference frame R.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialAttitude {
    /// Reference frame R.
    pub reference: AttitudeReference,
    /// σ_{B/R} (short set).
    pub mrp: Mrp,
    /// ω_{B/R} in body axes, rad/s.
    pub angular_velocity_body: Vector3<f64>,
}

/// The chief.
#[derive(Debug, Clone, PartialEq)]
pub struct Chief {
    /// Osculating elements at the epoch (ECI, μ of the gravity model).
    pub elements: ClassicalElements,
    /// Spacecraft.
    pub spacecraft: Spacecraft,
    /// Initial attitude.
    pub attitude: InitialAttitude,
}

/// One deputy.
#[derive(Debug, Clone, PartialEq)]
pub struct Deputy {
    /// Unique name.
    pub name: String,
    /// ρ in the chief's Hill frame, m.
    pub position_hill_m: Vector3<f64>,
    /// ρ̇ in the rotating Hill frame, m/s.
    pub velocity_hill_m_s: Vector3<f64>,
    /// Spacecraft.
    pub spacecraft: Spacecraft,
    /// Initial attitude.
    pub attitude: InitialAttitude,
    /// The actuators on board.
    pub actuators: DeputyActuators,
    /// How the controller's inputs act on the true body (the ideal wrench,
    /// or the thruster pairs' columns about the true centre of mass): the
    /// plant of the checks before the run, and of ideal actuators.
    pub actuation: ActuationModel,
    /// Guidance and controller, if the deputy is controlled.
    pub control: Option<DeputyControl>,
}

/// A controlled deputy: its flight software, and how its run is judged.
#[derive(Debug, Clone, PartialEq)]
pub struct DeputyControl {
    /// The flight software's whole configuration (its own constants included).
    pub flight_software: FlightSoftwareConfig,
    /// How the control metrics are taken.
    pub metrics: MetricsSettings,
    /// Run even if the initial closed loop is too fast for the tick.
    pub allow_fast_loop: bool,
    /// A failed gain update fails the run.
    pub fail_on_gain_failure: bool,
}

/// How the control metrics are taken (`crate::sim::metrics`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricsSettings {
    /// Errors are summarised after this time, s.
    pub settling_time_s: f64,
    /// Bands of the settling time: position (m) and attitude (rad) errors.
    pub settle_position_m: f64,
    pub settle_attitude_rad: f64,
}

impl Scenario {
    /// Parse and validate TOML text; `source` names it in error messages.
    pub fn from_toml(text: &str, source: &str) -> Result<Self, ScenarioError> {
        validate(schema::ScenarioFile::parse(text, source)?, source)
    }

    /// Read, parse and validate a file.
    /// The file must be a regular file (or a link to one) of at most
    /// [`MAX_FILE_BYTES`]: a scenario is a few kB, and a device or a huge
    /// file given by mistake is refused rather than read.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let source = path.display().to_string();
        let refuse = |detail: String| ScenarioError::new(&source, "", detail);
        let meta = std::fs::metadata(path).map_err(|e| refuse(format!("cannot read the file: {e}")))?;
        if !meta.is_file() {
            return Err(refuse("not a regular file (a scenario is a TOML file)".to_string()));
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(refuse(format!(
                "{} bytes, above the {MAX_FILE_BYTES} bytes a scenario file may have",
                meta.len()
            )));
        }
        let text = std::fs::read_to_string(path).map_err(|e| refuse(format!("cannot read the file: {e}")))?;
        Self::from_toml(&text, &source)
    }

    /// The embedded default scenario.
    pub fn default_scenario() -> Self {
        Self::from_toml(DEFAULT_SCENARIO_TOML, DEFAULT_SCENARIO_SOURCE)
            .unwrap_or_else(|e| unreachable!("the embedded default scenario is checked by a test: {e}"))
    }
}

#[cfg(test)]
mod tests;

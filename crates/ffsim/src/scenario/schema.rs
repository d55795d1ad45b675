//! The scenario file as written (TOML), before validation.
//!
//! Every table rejects unknown keys. Units are SI unless the key name says
//! otherwise (`_km`, `_deg`, `_deg_s`). The user guide documents each key;
//! [`super::validate`] turns this into a [`super::Scenario`].
//!
//! These types are also the programmatic way to write a scenario
//! ([`super::builder`]): fill them in code (every table has a `Default` or
//! a constructor), then validate exactly as a file is validated. Arrays are
//! read as lists and their lengths checked in validation, so `[1, 2, 3, 4]`
//! for a 3-vector is an error naming the key, never a truncation.

use serde::{Deserialize, Serialize};

/// Top level of a scenario file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name used for the output folder and reports (default: `scenario`).
    pub name: Option<String>,
    /// Start of the run, UTC, ISO 8601.
    pub epoch_utc: String,
    /// Length of the run, s.
    pub duration_s: f64,
    /// Spacing of the output rows, s.
    pub output_interval_s: f64,
    /// Gravity model (default: zonal J2..J6).
    #[serde(default)]
    pub gravity: GravitySection,
    /// Integrator (default: Prince–Dormand 8(7)).
    #[serde(default)]
    pub integrator: IntegratorSection,
    /// The chief.
    pub chief: ChiefSection,
    /// The deputies, `[[deputy]]` tables.
    #[serde(default, rename = "deputy")]
    pub deputies: Vec<DeputySection>,
    /// Period of the flight-software ticks of every controlled deputy, s
    /// (default 1).
    pub control_period_s: Option<f64>,
    /// `[safety]`: limits that stop a run, keep-out, budgets.
    #[serde(default)]
    pub safety: SafetySection,
    /// `[environment]`: the truth's perturbations beyond `[gravity]`, one
    /// table per model (each off unless its table is given).
    #[serde(default)]
    pub environment: EnvironmentSection,
}

/// `[environment]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSection {
    /// `[environment.gravity_gradient]`: the gravity-gradient torque on
    /// every spacecraft.
    pub gravity_gradient: Option<ModelSwitch>,
    /// `[environment.third_body]`: the Sun's and the Moon's pull.
    pub third_body: Option<ThirdBodySection>,
    /// `[environment.srp]`: solar radiation pressure on the panels, with
    /// the Earth's conical shadow.
    pub srp: Option<ModelSwitch>,
    /// `[environment.earth_rotation]`: the Earth's orientation (GCRF → ITRF,
    /// IAU 2006/2000A) for the Earth-fixed models; on whenever one needs it.
    pub earth_rotation: Option<EarthRotationSection>,
    /// `[environment.magnetic]`: the geomagnetic field and the torque on each
    /// spacecraft's residual dipole.
    pub magnetic: Option<MagneticSection>,
    /// `[environment.drag]`: atmospheric drag on the panels.
    pub drag: Option<DragSection>,
}

/// `[environment.earth_rotation]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EarthRotationSection {
    /// Earth orientation parameters: `"none"` (default: UT1 = UTC, no polar
    /// motion), `"table"` (the shipped IERS/CelesTrak daily table) or
    /// `"constant"` (the three keys below).
    pub eop: Option<EopKind>,
    /// UT1 − UTC, s (with `eop = "constant"`).
    pub ut1_utc_s: Option<f64>,
    /// Polar motion x_p, y_p, arcsec (with `eop = "constant"`).
    pub xp_arcsec: Option<f64>,
    pub yp_arcsec: Option<f64>,
}

/// `earth_rotation.eop`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EopKind {
    #[default]
    None,
    Table,
    Constant,
}

/// `[environment.magnetic]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MagneticSection {
    /// On (default, once the table is given) or off.
    pub enabled: Option<bool>,
    /// `"igrf14"` (default) or `"dipole"` (IGRF-14's tilted dipole).
    pub model: Option<MagneticModelName>,
}

/// `magnetic.model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MagneticModelName {
    Igrf14,
    Dipole,
}

/// `[environment.drag]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DragSection {
    /// On (default, once the table is given) or off.
    pub enabled: Option<bool>,
    /// `"exponential"`, `"harris_priester"` (default) or `"nrlmsise00"`.
    pub atmosphere: Option<AtmosphereName>,
    /// Harris–Priester cosine exponent (default 4; 2 for low, 6 for polar orbits).
    pub cosine_exponent: Option<f64>,
    /// NRLMSISE-00 solar and geomagnetic activity: `"constant"` (default,
    /// the three keys below) or `"table"` (the shipped daily space weather).
    pub space_weather: Option<SpaceWeatherKind>,
    /// F10.7 of the previous day, 81-day mean F10.7 (sfu), daily Ap.
    pub f107: Option<f64>,
    pub f107a: Option<f64>,
    pub ap: Option<f64>,
}

/// `drag.atmosphere`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AtmosphereName {
    Exponential,
    HarrisPriester,
    Nrlmsise00,
}

/// `drag.space_weather`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpaceWeatherKind {
    #[default]
    Constant,
    Table,
}

/// `[environment.third_body]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ThirdBodySection {
    /// On (default, once the table is given) or off.
    pub enabled: Option<bool>,
    /// Which bodies (default both): `"sun"`, `"moon"`.
    pub bodies: Option<Vec<BodyName>>,
}

/// An entry of `third_body.bodies`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyName {
    Sun,
    Moon,
}

/// The table of an environment model without settings.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSwitch {
    /// On (default, once the table is given) or off.
    pub enabled: Option<bool>,
}

impl ScenarioFile {
    /// Parse TOML text (unknown keys rejected); `source` names it in errors.
    /// The result is not validated yet ([`super::validate`]).
    pub fn parse(text: &str, source: &str) -> Result<Self, super::ScenarioError> {
        let deserializer = toml::Deserializer::new(text);
        serde_path_to_error::deserialize(deserializer).map_err(|e| {
            let key = e.path().to_string();
            let key = if key == "." { String::new() } else { key };
            super::ScenarioError::new(source, key, e.into_inner().to_string().trim_end().replace('\n', "\n  "))
        })
    }

    /// As TOML (for a scenario written in code: the file that reproduces it).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_else(|e| format!("# cannot be written as TOML: {e}\n"))
    }
}

/// `[safety]`: what stops a run and what it may cost (each key optional;
/// defaults in `super::validate`, documented in the user guide).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SafetySection {
    /// Minimum distance between any two spacecraft, and between a deputy's
    /// target and the chief, m.
    pub keep_out_radius_m: Option<f64>,
    /// A spacecraft spinning faster than this stops the run, rad/s.
    pub max_angular_rate_rad_s: Option<f64>,
    /// A deputy farther than this from the chief stops the run, m.
    pub max_range_m: Option<f64>,
    /// Integrator steps allowed between two output times.
    pub max_steps_per_output: Option<u64>,
    /// Output rows a run may write.
    pub max_output_rows: Option<u64>,
    /// Flight-software ticks a run may make (per deputy).
    pub max_ticks: Option<u64>,
    /// Wall-clock time after which the run stops as `"timeout"`, s.
    pub max_wall_s: Option<f64>,
}

/// `[gravity]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GravitySection {
    /// Which model.
    #[serde(default)]
    pub model: GravityKind,
    /// Highest degree: for `zonal` 2..=6 (default 6); for
    /// `spherical_harmonics` 2..=the field's maximum (required).
    pub degree: Option<usize>,
    /// Highest order for `spherical_harmonics` (default: the degree).
    pub order: Option<usize>,
    /// The field for `spherical_harmonics`: `"egm96"` (default, to 120) or `"jgm3"` (to 70).
    pub field: Option<GravityFieldName>,
}

/// `gravity.field`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GravityFieldName {
    Egm96,
    Jgm3,
}

/// `gravity.model`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GravityKind {
    /// μ/r² only.
    PointMass,
    /// Point mass + J2.
    J2,
    /// Point mass + J2..J`degree`.
    #[default]
    Zonal,
    /// A full spherical-harmonic field (`field`, `degree`, `order`), Earth-fixed.
    SphericalHarmonics,
}

/// `[integrator]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSection {
    /// Which method.
    #[serde(default)]
    pub method: MethodKind,
    /// RK4 step, s.
    pub step_s: Option<f64>,
    /// Adaptive methods: relative tolerance.
    pub relative_tolerance: Option<f64>,
    /// Adaptive methods: absolute tolerance (state units: m, m/s, rad/s, kg).
    pub absolute_tolerance: Option<f64>,
    /// Adaptive methods: first trial step, s.
    pub initial_step_s: Option<f64>,
    /// Adaptive methods: largest step, s.
    pub max_step_s: Option<f64>,
}

/// `integrator.method`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MethodKind {
    /// Fixed-step classical Runge–Kutta 4.
    Rk4,
    /// Adaptive Dormand–Prince 5(4).
    Dp54,
    /// Adaptive Prince–Dormand 8(7).
    #[default]
    Dp87,
}

/// `[chief]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ChiefSection {
    /// `[chief.orbit]`.
    pub orbit: OrbitSection,
    /// `[chief.spacecraft]`.
    pub spacecraft: SpacecraftSection,
    /// `[chief.attitude]` (default: aligned with the Hill frame, no rate relative to it).
    #[serde(default)]
    pub attitude: AttitudeSection,
}

/// `[chief.orbit]`: classical elements. Give either `semi_major_axis_km` and
/// `eccentricity`, or `perigee_altitude_km` and `apogee_altitude_km`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitSection {
    /// Semi-major axis, km.
    pub semi_major_axis_km: Option<f64>,
    /// Eccentricity, in [0, 1).
    pub eccentricity: Option<f64>,
    /// Perigee altitude above the equatorial radius, km.
    pub perigee_altitude_km: Option<f64>,
    /// Apogee altitude above the equatorial radius, km.
    pub apogee_altitude_km: Option<f64>,
    /// Inclination, deg, in [0, 180].
    pub inclination_deg: f64,
    /// Right ascension of the ascending node, deg (default 0).
    #[serde(default)]
    pub raan_deg: f64,
    /// Argument of perigee, deg (default 0).
    #[serde(default)]
    pub arg_perigee_deg: f64,
    /// True anomaly at the epoch, deg (default 0).
    #[serde(default)]
    pub true_anomaly_deg: f64,
}

/// `[*.spacecraft]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SpacecraftSection {
    /// Wet mass at the epoch, kg.
    pub mass_kg: f64,
    /// Inertia about the centre of mass in body axes, kg·m², three rows of three.
    pub inertia_kg_m2: Vec<Vec<f64>>,
    /// `[[*.spacecraft.panel]]`: the outer surface as flat panels (for the
    /// surface forces of `[environment]`; none: no surface).
    #[serde(default, rename = "panel", skip_serializing_if = "Vec::is_empty")]
    pub panels: Vec<PanelSection>,
    /// Residual magnetic dipole, body axes, A·m² (default 0; for
    /// `[environment.magnetic]`).
    pub residual_dipole_a_m2: Option<Vec<f64>>,
}

/// `[[*.spacecraft.panel]]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PanelSection {
    /// Area, m².
    pub area_m2: f64,
    /// Outward normal, body axes (normalised).
    pub normal_body: Vec<f64>,
    /// Centroid from the centre of mass, body axes, m (default 0).
    pub centroid_body_m: Option<Vec<f64>>,
    /// Specular and diffuse reflectivities (default 0, 0: black).
    pub specular: Option<f64>,
    pub diffuse: Option<f64>,
    /// Drag coefficient C_D of the panel (default 2.2).
    pub drag_coefficient: Option<f64>,
}

/// `[*.attitude]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeSection {
    /// The frame the attitude is given against (default `hill`).
    #[serde(default)]
    pub reference: AttitudeReferenceKind,
    /// MRP of the body frame relative to the reference frame (default 0).
    pub mrp: Option<Vec<f64>>,
    /// Body rate relative to the reference frame, body axes, deg/s (default 0).
    pub angular_velocity_deg_s: Option<Vec<f64>>,
}

/// `attitude.reference`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AttitudeReferenceKind {
    /// Inertial axes.
    Eci,
    /// The chief's Hill frame.
    #[default]
    Hill,
}

/// `[[deputy]]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DeputySection {
    /// Name (default `deputy1`, `deputy2`, …): letters, digits, `_`, `-`.
    pub name: Option<String>,
    /// Position relative to the chief in the chief's Hill frame, m.
    pub position_hill_m: Vec<f64>,
    /// Velocity relative to the chief, taken in the rotating Hill frame, m/s.
    pub velocity_hill_m_s: Vec<f64>,
    /// Spacecraft properties (default: the chief's).
    pub spacecraft: Option<SpacecraftSection>,
    /// Initial attitude (reference `hill` is the chief's Hill frame).
    #[serde(default)]
    pub attitude: AttitudeSection,
    /// `[deputy.guidance]`: the targets (needed with `control`).
    pub guidance: Option<GuidanceSection>,
    /// `[deputy.control]`: the controller (none: the deputy flies free).
    pub control: Option<ControlSection>,
    /// `[deputy.actuators]` (default: the ideal wrench).
    pub actuators: Option<ActuatorsSection>,
}

/// `[deputy.actuators]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorsSection {
    /// `ideal` (default) or `thrusters`.
    #[serde(default)]
    pub kind: ActuatorKind,
    /// `feep`, `hall`, `cold_gas`, `hydrazine` (required with thrusters:
    /// the values every key below overrides).
    pub preset: Option<String>,
    /// `pairs12` (default), `corners8` or `custom`.
    #[serde(default)]
    pub layout: LayoutName,
    /// `coupled` (default) or `allocated`.
    #[serde(default)]
    pub control: ControlModeName,
    /// Fraction of each control period in which thrust is allowed (default 1).
    pub duty_cycle: Option<f64>,
    /// Hysteresis on the minimum on-time (default false).
    #[serde(default)]
    pub schmitt_trigger: bool,
    /// Seed of the noise and dispersions (default 1).
    pub seed: Option<u64>,
    /// Centre of mass from the layout origin, body axes, m (default 0).
    pub centre_of_mass_body_m: Option<Vec<f64>>,
    /// Where the propellant's mass is, body axes from the layout origin, m
    /// (default: none, the centre of mass does not move).
    pub tank_position_body_m: Option<Vec<f64>>,
    // Overrides of the preset for every thruster (the keys of [`ThrusterValues`]).
    /// `true`: on/off at the maximum thrust (chemical); `false`: throttled.
    pub pulsed: Option<bool>,
    pub max_thrust_n: Option<f64>,
    pub min_thrust_n: Option<f64>,
    pub isp_s: Option<f64>,
    pub time_constant_s: Option<f64>,
    pub noise_n: Option<f64>,
    pub resolution_n: Option<f64>,
    pub min_on_time_s: Option<f64>,
    pub misalignment_deg: Option<f64>,
    pub scale_error: Option<f64>,
    /// `[[deputy.actuators.thruster]]`: the thrusters of `layout = "custom"`.
    #[serde(default, rename = "thruster")]
    pub thrusters: Vec<ThrusterSection>,
}

/// A thruster's values (each optional: the preset's, or the set's), as
/// written in `[deputy.actuators]` and in each `[[deputy.actuators.thruster]]`
/// (the keys are repeated there: serde's `flatten` cannot reject unknown
/// keys).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThrusterValues {
    /// `true`: on/off at the maximum thrust (chemical); `false`: throttled.
    pub pulsed: Option<bool>,
    pub max_thrust_n: Option<f64>,
    pub min_thrust_n: Option<f64>,
    pub isp_s: Option<f64>,
    pub time_constant_s: Option<f64>,
    pub noise_n: Option<f64>,
    pub resolution_n: Option<f64>,
    pub min_on_time_s: Option<f64>,
    pub misalignment_deg: Option<f64>,
    pub scale_error: Option<f64>,
}

/// `[[deputy.actuators.thruster]]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ThrusterSection {
    /// Nozzle position from the layout origin, body axes, m.
    pub position_body_m: Vec<f64>,
    /// Direction of the force on the spacecraft, body axes (normalised).
    pub direction_body: Vec<f64>,
    // Overrides for this thruster (the keys of [`ThrusterValues`]).
    /// `true`: on/off at the maximum thrust (chemical); `false`: throttled.
    pub pulsed: Option<bool>,
    pub max_thrust_n: Option<f64>,
    pub min_thrust_n: Option<f64>,
    pub isp_s: Option<f64>,
    pub time_constant_s: Option<f64>,
    pub noise_n: Option<f64>,
    pub resolution_n: Option<f64>,
    pub min_on_time_s: Option<f64>,
    pub misalignment_deg: Option<f64>,
    pub scale_error: Option<f64>,
}

impl ThrusterValues {
    /// The name of the first key given, if any.
    pub fn first_given(&self) -> Option<&'static str> {
        [
            ("pulsed", self.pulsed.is_some()),
            ("max_thrust_n", self.max_thrust_n.is_some()),
            ("min_thrust_n", self.min_thrust_n.is_some()),
            ("isp_s", self.isp_s.is_some()),
            ("time_constant_s", self.time_constant_s.is_some()),
            ("noise_n", self.noise_n.is_some()),
            ("resolution_n", self.resolution_n.is_some()),
            ("min_on_time_s", self.min_on_time_s.is_some()),
            ("misalignment_deg", self.misalignment_deg.is_some()),
            ("scale_error", self.scale_error.is_some()),
        ]
        .into_iter()
        .find_map(|(name, given)| given.then_some(name))
    }
}

macro_rules! thruster_values {
    ($t:ty) => {
        impl $t {
            /// Its thruster values.
            pub fn values(&self) -> ThrusterValues {
                ThrusterValues {
                    pulsed: self.pulsed,
                    max_thrust_n: self.max_thrust_n,
                    min_thrust_n: self.min_thrust_n,
                    isp_s: self.isp_s,
                    time_constant_s: self.time_constant_s,
                    noise_n: self.noise_n,
                    resolution_n: self.resolution_n,
                    min_on_time_s: self.min_on_time_s,
                    misalignment_deg: self.misalignment_deg,
                    scale_error: self.scale_error,
                }
            }
        }
    };
}
thruster_values!(ActuatorsSection);
thruster_values!(ThrusterSection);

/// `actuators.kind`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorKind {
    /// The commanded body force and torque, exactly.
    #[default]
    Ideal,
    Thrusters,
}

/// `actuators.layout`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LayoutName {
    #[default]
    Pairs12,
    Corners8,
    Custom,
}

/// `actuators.control`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlModeName {
    #[default]
    Coupled,
    Allocated,
}

/// `[deputy.guidance]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GuidanceSection {
    /// Attitude target (default `hill`).
    #[serde(default)]
    pub attitude: AttitudeTargetKind,
    /// For `attitude = "inertial"`: MRP of the target frame relative to ECI.
    pub inertial_mrp: Option<Vec<f64>>,
    /// For the pointing targets: the body axis that points (`"+x"` default,
    /// `"-x"`, `"+y"`, `"-y"`, `"+z"`, `"-z"`).
    pub pointing_axis: Option<String>,
    /// `[deputy.guidance.translation]`: where the deputy should be.
    pub translation: TranslationSection,
    /// `[deputy.guidance.reconfiguration]`: a transfer to another target.
    pub reconfiguration: Option<ReconfigurationSection>,
    /// `[deputy.guidance.slew]`: a slew to another attitude target.
    pub slew: Option<SlewSection>,
}

/// `[deputy.guidance.slew]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SlewSection {
    /// Start of the slew, s after the epoch.
    pub start_s: f64,
    /// Its length, s (0: a step).
    pub duration_s: f64,
    /// The new attitude target.
    pub attitude: AttitudeTargetKind,
    /// For `attitude = "inertial"`.
    pub inertial_mrp: Option<Vec<f64>>,
    /// For the pointing targets (default `"+x"`).
    pub pointing_axis: Option<String>,
}

/// `guidance.attitude`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AttitudeTargetKind {
    /// Body axes on the Hill axes.
    #[default]
    Hill,
    /// A fixed attitude in ECI (`inertial_mrp`).
    Inertial,
    /// Body +x toward the chief, +z toward the orbit normal.
    PointAtChief,
    /// Body +x toward the Sun, +z toward the orbit normal.
    PointAtSun,
}

/// A translation target.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TranslationSection {
    /// `hold`, `relative_orbit` or `j2_free`.
    pub kind: TranslationKind,
    /// `hold`: the Hill-frame position, m.
    pub position_hill_m: Option<Vec<f64>>,
    /// `relative_orbit`: relative orbital elements × a, m (default 0 each).
    pub along_track_m: Option<f64>,
    pub ex_m: Option<f64>,
    pub ey_m: Option<f64>,
    pub ix_m: Option<f64>,
    pub iy_m: Option<f64>,
}

/// `translation.kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TranslationKind {
    Hold,
    RelativeOrbit,
    J2Free,
}

/// `[deputy.guidance.reconfiguration]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReconfigurationSection {
    /// Start of the transfer, s after the epoch.
    pub start_s: f64,
    /// Its length, s (0: a step).
    pub duration_s: f64,
    /// The new target.
    pub translation: TranslationSection,
}

/// `[deputy.control]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSection {
    /// `sdre` (default) or the linear baseline `lqr`.
    #[serde(default)]
    pub design: DesignKind,
    /// Gain recomputed every this many ticks (default 1).
    pub update_every: Option<u32>,
    /// A gain computed at one tick is applied from the next (default false).
    #[serde(default)]
    pub delay: bool,
    /// Errors are summarised (RMS, max) after this time, s (default 0).
    pub settling_time_s: Option<f64>,
    /// Time unit of the CARE's scaling, s (default 100).
    pub scaling_time_s: Option<f64>,
    /// Weight of the DESIGN orbital SDC form, in [0, 1] (default 1).
    pub orbit_alpha: Option<f64>,
    /// Weight of the DESIGN gyroscopic SDC form, in [0, 1] (default 1).
    pub attitude_beta: Option<f64>,
    /// Integral states (default none).
    #[serde(default)]
    pub integrals: Vec<IntegralKind>,
    /// Smallest actuation margin accepted (default 1e-9).
    pub controllability_tolerance: Option<f64>,
    /// The gravity the flight software assumes: `keplerian` (default) or
    /// `j2` (its Hill frame rates, the differential J2 in the feed-forward).
    #[serde(default)]
    pub model_gravity: ModelGravityKind,
    /// Error bands of the settling time (defaults 1 cm, 0.01°).
    pub settle_position_m: Option<f64>,
    pub settle_attitude_deg: Option<f64>,
    /// Run even if the initial closed loop is too fast for the control
    /// period (default false: refused before the run).
    #[serde(default)]
    pub allow_fast_loop: bool,
    /// A gain update that fails ends the run as failed (default false: the
    /// last good gain flies on and the failure is an event).
    #[serde(default)]
    pub fail_on_gain_failure: bool,
    /// `[deputy.control.weights]`.
    pub weights: WeightsSection,
    /// `[deputy.control.model]`: the flight software's own constants
    /// (default: the truth's).
    #[serde(default)]
    pub model: ModelSection,
}

/// `[deputy.control.model]`: what the flight software assumes, each
/// defaulting to the truth's value.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSection {
    /// The Earth's gravitational parameter, m³/s².
    pub mu_m3_s2: Option<f64>,
    /// Unnormalised J2 (with `model_gravity = "j2"`).
    pub j2: Option<f64>,
    /// Reference radius of J2, m (with `model_gravity = "j2"`).
    pub radius_m: Option<f64>,
    /// The deputy's mass, kg.
    pub mass_kg: Option<f64>,
    /// The deputy's inertia, body axes, kg·m², rows.
    pub inertia_kg_m2: Option<Vec<Vec<f64>>>,
    /// The centre of mass its thruster model assumes, body axes from the
    /// layout origin, m (default: the actuators' `centre_of_mass_body_m`).
    pub centre_of_mass_body_m: Option<Vec<f64>>,
    /// It models the gravity-gradient torque in its feed-forward (default false).
    #[serde(default)]
    pub gravity_gradient: bool,
}

/// `control.design`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignKind {
    /// The gain from the SDC model at the current state.
    #[default]
    Sdre,
    /// The textbook linear baseline: one constant gain on the model
    /// linearised at the reference, and that model's feed-forward.
    Lqr,
    /// A gain re-designed at each update on the model linearised at the
    /// chief, with the SDRE's nonlinear feed-forward.
    LqrScheduled,
}

/// `control.model_gravity`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelGravityKind {
    #[default]
    Keplerian,
    J2,
}

/// An entry of `control.integrals`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegralKind {
    Position,
    Attitude,
    PositionTwice,
    AttitudeTwice,
}

/// `[deputy.control.weights]`: characteristic sizes (Bryson's rule).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WeightsSection {
    pub position_m: f64,
    pub velocity_m_s: f64,
    pub attitude_deg: f64,
    pub rate_deg_s: f64,
    /// Size of ∫x = size(x) × this, s (default 600).
    pub integral_time_s: Option<f64>,
    /// Ideal and allocated actuation: force per axis, N (0: no force authority).
    pub force_n: Option<f64>,
    /// Ideal and allocated actuation: torque per axis, N·m (0: no torque authority).
    pub torque_n_m: Option<f64>,
    /// Coupled thrusters: the size of every thruster input, N.
    pub thrust_n: Option<f64>,
}

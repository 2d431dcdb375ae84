//! The scenario file (SPEC §9): TOML, unknown keys rejected, every field validated.
//!
//! Names at the boundary carry their unit. [`Scenario::load`] parses and validates a file;
//! [`Scenario::from_toml_str`] does the same for text (the `path` is only used in messages).
//!
//! * `validate`: every field checked; errors name the file, the dotted TOML field path, the value
//!   and what is allowed ([`ScenarioError::Invalid`]). Parse errors (unknown keys, missing fields,
//!   wrong types, bad TOML) carry the dotted path too when it can be recovered (`location`).
//! * [`Scenario::packing_spec`], [`Scenario::plate_specs`]: the packing generator's input.
//! * `derived`: steel area, second moment, τ_max, contact moduli and unit conversions.
//! * [`Scenario::describe`]: the summary printed by `rcdem check`.

mod derived;
mod describe;
mod location;
mod packing_spec;
mod validate;

pub use derived::{content_to_area_fraction, mean_disc_area, DEFAULT_AGGREGATE_DENSITY_KG_PER_M3};
pub use validate::MAX_AGGREGATE_AREA_FRACTION;
pub(crate) use validate::{short, toml_number};

use crate::error::ScenarioError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A whole scenario: specimen, packing, concrete, reinforcement, loading, solver.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Used for the default output folder `out/<name>/`.
    pub name: String,
    /// Seed of the packing generator (ChaCha8).
    #[serde(default = "default_seed")]
    pub seed: u64,
    pub specimen: Specimen,
    pub packing: PackingParams,
    pub concrete: Concrete,
    #[serde(default)]
    pub reinforcement: Vec<Reinforcement>,
    pub loading: Loading,
    #[serde(default)]
    pub solver: SolverParams,
}

fn default_seed() -> u64 {
    1
}

/// A rectangular block or beam, lower-left corner at the origin.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Specimen {
    pub length_mm: f64,
    pub depth_mm: f64,
    pub thickness_mm: f64,
    /// Optional notch at mid-length on the bottom face (0 = none).
    #[serde(default)]
    pub notch_depth_mm: f64,
    #[serde(default = "default_notch_width")]
    pub notch_width_mm: f64,
}

fn default_notch_width() -> f64 {
    2.0
}

/// Packing generation parameters (SPEC §4).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PackingParams {
    pub filler_diameter_mm: f64,
    /// Triangulation neighbours are in contact where gap ≤ factor · R_min.
    #[serde(default = "default_gap_factor")]
    pub contact_gap_factor: f64,
    /// Void elimination to this total area fraction of aggregates and fillers (0.80–0.92),
    /// overlaps tolerated as the relaxation leaves them; absent: as compact as the relaxation
    /// allows with overlaps ≤ 2 % (φ ≈ 0.83–0.84). The paper's Bosco beams (500 aggregates and
    /// 3500 fillers of 4 mm in 100 × 700 mm) are at φ ≈ 0.91.
    #[serde(default)]
    pub area_fraction: Option<f64>,
    #[serde(default)]
    pub aggregate: Vec<AggregateClass>,
}

fn default_gap_factor() -> f64 {
    1.0
}

/// One aggregate class: a diameter range and either an area fraction or a content in kg/m³.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AggregateClass {
    pub min_diameter_mm: f64,
    pub max_diameter_mm: f64,
    #[serde(default)]
    pub area_fraction: Option<f64>,
    #[serde(default)]
    pub content_kg_per_m3: Option<f64>,
    #[serde(default)]
    pub density_kg_per_m3: Option<f64>,
}

/// Contact micro-properties (paper Table 1a / 3a).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Concrete {
    pub e_gpa: f64,
    pub poisson: f64,
    pub tensile_strength_mpa: f64,
    pub cohesion_mpa: f64,
    pub friction: f64,
    pub gf_tension_n_per_m: f64,
    pub gf_shear_n_per_m: f64,
}

/// One (equivalent) reinforcement bar.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reinforcement {
    /// Bar axis height above the bottom face.
    pub y_mm: f64,
    pub x_start_mm: f64,
    pub x_end_mm: f64,
    /// Number of real bars lumped into this one.
    pub bars: u32,
    pub diameter_mm: f64,
    pub e_gpa: f64,
    pub yield_mpa: f64,
    pub segment_length_mm: f64,
    /// The paper's K: axial interface stiffness = K · E_s A_s / L_segment.
    pub bond_stiffness_factor: f64,
    /// For τ_max = 2.5 √f_ck (CEB-FIP 1990, confined concrete).
    pub fck_mpa: f64,
}

/// How the specimen is loaded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LoadingKind {
    ThreePoint,
    FourPoint,
    UniaxialTension,
    UniaxialCompression,
}

/// Loading arrangement.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Loading {
    pub kind: LoadingKind,
    #[serde(default)]
    pub span_mm: Option<f64>,
    #[serde(default)]
    pub plate_width_mm: Option<f64>,
    /// four_point: distance between the two loading plates.
    #[serde(default)]
    pub load_spacing_mm: Option<f64>,
    /// uniaxial_compression: Coulomb friction coefficient μ_p of the platens on the block
    /// (`law::PlatenFriction`; 0 = lubricated platens). Absent: ties bonded in shear (SPEC §3.4).
    #[serde(default)]
    pub platen_friction: Option<f64>,
}

/// Solver kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverKind {
    Implicit,
    Explicit,
}

/// Path-following constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Control {
    Auto,
    LoadPoint,
    Cmod,
    Local,
    Dissipation,
}

/// Solver parameters; every field has a documented default.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverParams {
    /// implicit (default) or explicit.
    #[serde(default = "default_kind")]
    pub kind: SolverKind,
    /// Path-following constraint (default auto).
    #[serde(default = "default_control")]
    pub control: Control,
    /// CMOD gauge length across mid-span on the bottom face (default 20 mm).
    #[serde(default = "default_gauge")]
    pub cmod_gauge_mm: f64,
    /// Stop when the load-point deflection exceeds this (default 2 mm).
    #[serde(default = "default_max_deflection")]
    pub max_deflection_mm: f64,
    /// Stop when the load falls below this fraction of the peak after it (default 0.05).
    #[serde(default = "default_min_load_fraction")]
    pub min_load_fraction: f64,
    /// The stop of `min_load_fraction` is armed only once the load has reached this (kN;
    /// default 0: armed from the first step). For beams whose load drops at flexural cracks
    /// before their peak (the Bažant–Kazemi shear beams fall 21–27 % below running maxima of
    /// 30–70 % of their peak).
    #[serde(default)]
    pub min_load_fraction_after_kn: f64,
    /// Step cap (default 2000).
    #[serde(default = "default_max_steps")]
    pub max_steps: usize,
    /// Iteration cap per step (default 300).
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    /// Relative force tolerance (default 1e-6).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Target iterations per step for step control (default 10): a step grows by 1.5 while it
    /// converges within this many iterations and shrinks by (n_opt/n)^½ above it.
    #[serde(default = "default_n_opt")]
    pub n_opt: usize,
    /// Reject a step in which more contacts than this newly damage (default 10).
    #[serde(default = "default_max_new_damaged")]
    pub max_new_damaged: usize,
    /// Reject a step in which any damage grows by more than this (default 0.25).
    #[serde(default = "default_max_damage_increment")]
    pub max_damage_increment: f64,
    /// Write ParaView files every N steps (default 50; 0 = only peak and end).
    #[serde(default = "default_vtk_every")]
    pub vtk_every: usize,
    /// Explicit solver: Cundall local damping α (default 0.8).
    #[serde(default = "default_damping")]
    pub damping: f64,
    /// Explicit solver: rotational inertia safety factor on Eq. 8 (default 1.2).
    #[serde(default = "default_rotational_factor")]
    pub rotational_inertia_factor: f64,
    /// Explicit solver: unbalanced-force ratio tolerance (default 1e-4).
    #[serde(default = "default_explicit_tolerance")]
    pub explicit_tolerance: f64,
    /// Explicit solver: cycle cap per increment (default 200000).
    #[serde(default = "default_max_cycles")]
    pub max_cycles: usize,
    /// Explicit solver: adaptive dynamic relaxation (Underwood) instead of local damping.
    #[serde(default)]
    pub adaptive_damping: bool,
    /// Implicit solver: finish each step's secant iteration with Newton on the consistent
    /// tangent of the loading contacts (a Woodbury correction of the secant factor) once the
    /// active set has settled, and try Newton where the secant iteration fails (default false:
    /// Newton converges in a few iterations but also onto unstable branches where several cracks
    /// soften together, which the secant iteration avoids).
    #[serde(default)]
    pub consistent_tangent: bool,
}

fn default_kind() -> SolverKind {
    SolverKind::Implicit
}
fn default_control() -> Control {
    Control::Auto
}
fn default_gauge() -> f64 {
    20.0
}
fn default_max_deflection() -> f64 {
    2.0
}
fn default_min_load_fraction() -> f64 {
    0.05
}
fn default_max_steps() -> usize {
    2000
}
fn default_max_iterations() -> usize {
    300
}
fn default_tolerance() -> f64 {
    1e-6
}
fn default_n_opt() -> usize {
    10
}
fn default_max_new_damaged() -> usize {
    10
}
fn default_max_damage_increment() -> f64 {
    0.25
}
fn default_vtk_every() -> usize {
    50
}
fn default_damping() -> f64 {
    0.8
}
fn default_rotational_factor() -> f64 {
    1.2
}
fn default_explicit_tolerance() -> f64 {
    1e-4
}
fn default_max_cycles() -> usize {
    200_000
}

impl Default for SolverParams {
    fn default() -> Self {
        toml::from_str("").expect("all solver fields have defaults")
    }
}

impl Scenario {
    /// Read, parse and validate a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Parse and validate scenario text; `path` names the file in messages.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            path: path.to_path_buf(),
            message: parse_message(&e, text),
        })?;
        validate::validate(&scenario, path)?;
        Ok(scenario)
    }

    /// Path used in messages when a scenario did not come from a file.
    pub fn unnamed() -> PathBuf {
        PathBuf::from("<scenario>")
    }
}

/// The parser's message, prefixed by the dotted path of the offending key when it can be found
/// (`at `concrete.colour`: TOML parse error at line 12, …`), so that unknown keys, missing fields
/// and wrong types name their field like the validation messages do.
fn parse_message(e: &toml::de::Error, text: &str) -> String {
    let message = e.to_string();
    let message = message.trim_end();
    match e
        .span()
        .and_then(|span| location::dotted_path_at(text, span.start))
    {
        Some(field) => format!("at `{field}`: {message}"),
        None => message.to_string(),
    }
}

//! Packing generation (paper §2.2, SPEC §4): aggregates, filler void elimination, compaction,
//! contact network, reinforcement segments with their interfaces, plates with their ties.
//!
//! Input is a [`PackingSpec`] (built from a scenario by `Scenario::packing_spec`); output a
//! [`Packing`], a purely geometric description that `model` turns into bodies and interactions.
//! Deterministic: the same spec (seed included) gives the same packing bit for bit.

use serde::Serialize;

/// What to generate. Lengths in mm; the specimen's lower-left corner is the origin.
#[derive(Debug, Clone, PartialEq)]
pub struct PackingSpec {
    pub length_mm: f64,
    pub depth_mm: f64,
    pub thickness_mm: f64,
    /// Notch at mid-length on the bottom face, left empty of particle centres.
    pub notch: Option<Notch>,
    pub filler_diameter_mm: f64,
    /// Triangulation neighbours are in contact where gap ≤ factor · R_min.
    pub contact_gap_factor: f64,
    /// Aggregate classes, largest first or in any order (generation sorts them).
    pub aggregates: Vec<AggregateSpec>,
    pub bars: Vec<BarSpec>,
    pub plates: Vec<PlateSpec>,
    pub seed: u64,
}

/// A notch: `depth_mm` deep, `width_mm` wide, centred at mid-length on the bottom face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Notch {
    pub depth_mm: f64,
    pub width_mm: f64,
}

/// One aggregate class with its target area fraction of the specimen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AggregateSpec {
    pub min_diameter_mm: f64,
    pub max_diameter_mm: f64,
    pub area_fraction: f64,
}

/// A straight reinforcement bar (horizontal in the paper's beams, but any direction works).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarSpec {
    pub x_start_mm: f64,
    pub y_start_mm: f64,
    pub x_end_mm: f64,
    pub y_end_mm: f64,
    /// Bar diameter φ (of each real bar lumped into this one).
    pub diameter_mm: f64,
    /// Wanted segment length; the bar is cut into equal segments of about this length.
    pub segment_length_mm: f64,
}

/// Which face of the specimen a plate sits on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Face {
    Bottom,
    Top,
}

/// Role of a plate in the loading arrangement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlateRole {
    /// Fixed support (all DOFs prescribed).
    Support,
    /// Support that may slide along the face (roller).
    Roller,
    /// Free loading plate carrying a share of the load.
    Load,
}

/// A rigid plate on a face of the specimen, centred at `x_centre_mm`, `width_mm` wide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateSpec {
    pub face: Face,
    pub role: PlateRole,
    pub x_centre_mm: f64,
    pub width_mm: f64,
}

/// Kind of particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParticleKind {
    Aggregate,
    Filler,
}

/// A rigid disc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Particle {
    pub x: f64,
    pub y: f64,
    pub r: f64,
    pub kind: ParticleKind,
}

/// A rigid bar segment: centre, unit axis, half-length; `bar` indexes `PackingSpec::bars`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BarSegment {
    pub x: f64,
    pub y: f64,
    pub axis_x: f64,
    pub axis_y: f64,
    pub half_length: f64,
    pub bar: usize,
}

/// A rigid plate: centre of its face contact line at (`x`, `y_face`), half width; `spec` indexes
/// `PackingSpec::plates`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Plate {
    pub x: f64,
    pub y_face: f64,
    pub half_width: f64,
    pub face: Face,
    pub role: PlateRole,
}

/// The generated assembly (indices refer to the vectors of this struct).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Packing {
    pub particles: Vec<Particle>,
    /// Particle–particle contacts `(i, j)`, `i < j`, sorted.
    pub contacts: Vec<(usize, usize)>,
    pub segments: Vec<BarSegment>,
    /// Joints between consecutive segments `(a, b)` of one bar.
    pub joints: Vec<(usize, usize)>,
    /// Bar–particle interfaces `(segment, particle)`.
    pub interfaces: Vec<(usize, usize)>,
    pub plates: Vec<Plate>,
    /// Plate–particle ties `(plate, particle)`.
    pub ties: Vec<(usize, usize)>,
}
pub fn generate(_spec: &PackingSpec) -> Result<Packing, crate::error::PackingError> { Err(crate::error::PackingError::Impossible("not yet".into())) }

//! Packing generation (paper §2.2, SPEC §4): aggregates, filler void elimination, compaction,
//! contact network, reinforcement segments with their interfaces, plates with their ties.
//!
//! Input is a [`PackingSpec`] (built from a scenario by `Scenario::packing_spec`); output a
//! [`Packing`], a purely geometric description that `model` turns into bodies and interactions.
//! Deterministic: the same spec (seed included) gives the same packing bit for bit.
//!
//! One stage per file:
//!
//! | file | stage | source |
//! |---|---|---|
//! | `validate.rs` | reject impossible specs with a message naming the field | — |
//! | `aggregate.rs` | random sequential insertion, largest class first | paper §2.2, SPEC §4.1 |
//! | `filler.rs` | fillers at `(1 − b) R_f`, lowest feasible tangent position first | SPEC §4.2 |
//! | `compact.rs` | choice of `b`, inflation, relaxation, jam handling | SPEC §4.2 |
//! | `relax.rs` | FIRE minimisation of the overlap energy | SPEC §4.2 |
//! | `contacts.rs`, `triangulation.rs` | Delaunay contacts and their clean-up rules | SPEC §4.3 |
//! | [`reinforcement`] | bar segments, joints, bar–particle interfaces | SPEC §2, §3.3, §4.4 |
//! | [`plates`] | plates and plate–particle ties | SPEC §3.4 |
//! | [`summary`] | counts, fractions, coordination, overlap | SPEC §4, §8 |
//! | `geometry.rs`, `grid.rs`, `pairs.rs` | specimen and notch, cell grid, near pairs | — |
//! | `tuning.rs` | every numerical knob with the reason for its default | — |
//!
//! Choices beyond SPEC §4 (each documented in its file):
//! * area fractions are of the net area (specimen minus notch);
//! * the filler shrink 0.085 is lowered when the area fraction predicted after inflation exceeds
//!   0.838, or when a relaxation stalls (`compact.rs`): disordered discs jam near 0.84 and a
//!   crystalline (filler-only) fill has no room to inflate;
//! * `area_fraction` (optional): void elimination to a prescribed area fraction, the overlaps it
//!   needs spread by the relaxation and accepted up to 30 % (`compact.rs`); the scenarios ask
//!   for the paper's 0.90, the generator's default stays the jam-limited ≈ 0.84;
//! * the relaxation is FIRE with the faces and the notch as hard walls (every disc stays fully
//!   inside), stopping at 1.8 % overlap (`relax.rs`);
//! * the seed enters a filler-only fill through the first filler's position, not through an
//!   ordering jitter, which would let disorder grow from grain boundaries (`filler.rs`);
//! * boundary slivers: an edge is no contact when the disc of an opposite vertex crosses it, or
//!   when it crosses the notch (`contacts.rs`);
//! * plate ties: SPEC §3.4's set, plus grains touching the face and the first layer where it
//!   stands off the face (`plates.rs`);
//! * a bar segment whose foot points all fall in neighbouring segments has no interface and is
//!   held by its joints ([`reinforcement`]).
//!
//! Measured (seed 1, release build, 2-core machine): the Bosco beam (700 × 100 mm) gives
//! 497 aggregates + 3084 fillers at φ = 0.834 in about 0.2 s; the Bazant–Kazemi d = 81.28 mm
//! beam 2360 aggregates of 15 549 particles at φ = 0.838 in about 0.6 s.

mod aggregate;
mod compact;
mod contacts;
mod filler;
mod geometry;
mod grid;
mod pairs;
pub mod plates;
pub mod reinforcement;
mod relax;
pub mod summary;
mod triangulation;
mod tuning;
mod validate;

pub use reinforcement::{segment_count, unattached_segments, UnattachedSegment};
pub use summary::{coordination, max_overlap_ratio, summarize, PackingSummary};
pub use tuning::PackingTuning;

use crate::error::PackingError;
use rand::rngs::ChaCha8Rng;

/// Most segments a bar may be cut into (`len / segment_length_mm`; a guard against a typing
/// error such as `segment_length_mm = 1e-9`).
pub const MAX_SEGMENTS_PER_BAR: f64 = 1e6;
use rand::SeedableRng;
use serde::Serialize;
use std::time::Instant;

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
    /// Void elimination to this total area fraction (aggregates and fillers), the overlaps
    /// being what the relaxation leaves; `None`: as compact as the relaxation allows within the
    /// overlap tolerance (SPEC §4.2, φ ≈ 0.83–0.84). See `compact.rs`.
    pub area_fraction: Option<f64>,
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

/// Generate the assembly of a spec with the default [`PackingTuning`] (SPEC §4).
///
/// Stages, one module each: aggregates by random sequential insertion (`aggregate`), fillers
/// placed at a reduced radius (`filler`) and compacted (`compact`, `relax`), the contact
/// network (`contacts`), bar segments and interfaces ([`reinforcement`]), plates and ties
/// ([`plates`]). Particles are numbered aggregates first (largest class first, in insertion
/// order), then fillers in placement order.
///
/// Deterministic: the seed drives one `ChaCha8Rng`, every loop runs in a fixed order and no
/// hash map is iterated, so the same spec gives the same `Packing` bit for bit.
pub fn generate(spec: &PackingSpec) -> Result<Packing, PackingError> {
    generate_with(spec, &PackingTuning::default()).map(|(p, _)| p)
}

/// How a generation went: the choices made on the way and the time per stage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GenerationReport {
    /// Shrink `b` of the filler placement radius finally used (0.085 unless lowered for a
    /// crystalline fill).
    pub filler_shrink: f64,
    /// Filler placements run (more than 1 when the shrink was lowered).
    pub fills: usize,
    pub relax_iterations: usize,
    /// Verlet-list builds of the relaxation.
    pub relax_rebuilds: usize,
    /// Largest pair overlap ratio when the relaxation ended.
    pub relaxed_max_overlap: f64,
    /// Fillers taken out because they stayed jammed above the overlap tolerance.
    pub removed_jammed: usize,
    /// Fillers removed for having fewer than 3 contacts.
    pub removed_rattlers: usize,
    /// Fillers removed as islands not connected to the main network.
    pub removed_islands: usize,
    /// Contacts added to aggregates with fewer than 3.
    pub aggregate_top_ups: usize,
    /// Contacts added to join islands holding aggregates.
    pub bridges: usize,
    /// Triangulation rounds of the contact stage.
    pub contact_rounds: usize,
    pub aggregates_s: f64,
    /// Filler placement and compaction together; `fill_s` of it is placement.
    pub fillers_s: f64,
    pub fill_s: f64,
    pub contacts_s: f64,
    pub bars_and_plates_s: f64,
}

/// [`generate`] with explicit knobs; also returns a [`GenerationReport`].
pub fn generate_with(
    spec: &PackingSpec,
    tuning: &PackingTuning,
) -> Result<(Packing, GenerationReport), PackingError> {
    validate::check(spec, tuning)?;
    let domain = geometry::Domain::new(spec);
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let r_f = 0.5 * spec.filler_diameter_mm;
    let t0 = Instant::now();
    let estimate = (domain.area() / (std::f64::consts::PI * r_f * r_f)) as usize + 16;
    let mut aggs = grid::DiscSet::new(domain.length, domain.depth, 2.0 * r_f, estimate);
    aggregate::insert_aggregates(&spec.aggregates, &domain, tuning, &mut rng, &mut aggs)?;
    let t1 = Instant::now();
    let packed = compact::compact(&domain, &aggs, r_f, spec.area_fraction, tuning, &mut rng)?;
    let t2 = Instant::now();
    let is_aggregate: Vec<bool> = (0..packed.x.len())
        .map(|k| k < packed.n_aggregates)
        .collect();
    let net = contacts::build_network(
        &contacts::ContactInput {
            x: &packed.x,
            y: &packed.y,
            r: &packed.r,
            is_aggregate: &is_aggregate,
            gap_factor: spec.contact_gap_factor,
            min_contacts: tuning.min_contacts,
        },
        &domain,
    )?;
    let particles: Vec<Particle> = net
        .kept
        .iter()
        .map(|&k| Particle {
            x: packed.x[k],
            y: packed.y[k],
            r: packed.r[k],
            kind: if is_aggregate[k] {
                ParticleKind::Aggregate
            } else {
                ParticleKind::Filler
            },
        })
        .collect();
    let t3 = Instant::now();
    let (segments, joints) = reinforcement::segments_and_joints(&spec.bars);
    let interfaces = reinforcement::interfaces(&spec.bars, &particles)?;
    let plates = plates::plates(&spec.plates, spec.depth_mm);
    let ties = plates::ties(&plates, &particles, spec.filler_diameter_mm)?;
    let t4 = Instant::now();
    let report = GenerationReport {
        filler_shrink: packed.shrink,
        fills: packed.fills,
        relax_iterations: packed.relax_iterations,
        relaxed_max_overlap: packed.max_overlap,
        relax_rebuilds: packed.relax_rebuilds,
        removed_jammed: packed.removed_jammed,
        removed_rattlers: net.removed_rattlers,
        removed_islands: net.removed_islands,
        aggregate_top_ups: net.aggregate_top_ups,
        bridges: net.bridges,
        contact_rounds: net.rounds,
        aggregates_s: (t1 - t0).as_secs_f64(),
        fillers_s: (t2 - t1).as_secs_f64(),
        fill_s: packed.fill_s,
        contacts_s: (t3 - t2).as_secs_f64(),
        bars_and_plates_s: (t4 - t3).as_secs_f64(),
    };
    let packing = Packing {
        particles,
        contacts: net.contacts,
        segments,
        joints,
        interfaces,
        plates,
        ties,
    };
    Ok((packing, report))
}

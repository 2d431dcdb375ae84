//! Scenario → packing generator input (SPEC §4, §3.4).

use super::{AggregateClass, Loading, LoadingKind, Reinforcement, Scenario};
use crate::packing::{AggregateSpec, BarSpec, Face, Notch, PackingSpec, PlateRole, PlateSpec};

impl Scenario {
    /// The input of the packing generator.
    ///
    /// * Aggregate classes keep their diameter range; a class given as a content in kg/m³ gets the
    ///   area fraction `content / density` (density default 2650 kg/m³): the volume fraction of the
    ///   aggregate in the concrete, taken as its area fraction in the 2D section by Delesse's
    ///   principle of stereology (area fraction on a random plane section = volume fraction); see
    ///   [`AggregateClass::target_area_fraction`].
    /// * No notch when `notch_depth_mm` is 0.
    /// * Each bar is horizontal at its `y_mm`, from `x_start_mm` to `x_end_mm`.
    /// * Plates from [`Scenario::plate_specs`].
    ///
    /// Meant for a validated scenario; it never panics on others (a class with neither or both
    /// fractions gets fraction 0, a missing bending field width 0).
    pub fn packing_spec(&self) -> PackingSpec {
        let sp = &self.specimen;
        PackingSpec {
            length_mm: sp.length_mm,
            depth_mm: sp.depth_mm,
            thickness_mm: sp.thickness_mm,
            notch: notch(sp.notch_depth_mm, sp.notch_width_mm),
            filler_diameter_mm: self.packing.filler_diameter_mm,
            contact_gap_factor: self.packing.contact_gap_factor,
            area_fraction: self.packing.area_fraction,
            aggregates: self.packing.aggregate.iter().map(aggregate_spec).collect(),
            bars: self.reinforcement.iter().map(bar_spec).collect(),
            plates: self.plate_specs(),
            seed: self.seed,
        }
    }

    /// Support and loading plates of the loading arrangement (SPEC §3.4, §9), in this order:
    ///
    /// * `three_point`: Support (bottom) at `L/2 − span/2`, Roller (bottom) at `L/2 + span/2`,
    ///   Load (top) at `L/2`; all `plate_width_mm` wide.
    /// * `four_point`: the same two supports, then two Load plates (top) at `L/2 ∓ spacing/2`.
    /// * `uniaxial_tension`, `uniaxial_compression`: a Support plate on the bottom face and a Load
    ///   plate on the top face, each over the whole length (`x = L/2`, width `L`).
    pub fn plate_specs(&self) -> Vec<PlateSpec> {
        plates(&self.loading, self.specimen.length_mm)
    }
}

/// The notch, or `None` for depth 0.
fn notch(depth_mm: f64, width_mm: f64) -> Option<Notch> {
    (depth_mm > 0.0).then_some(Notch { depth_mm, width_mm })
}

fn aggregate_spec(a: &AggregateClass) -> AggregateSpec {
    AggregateSpec {
        min_diameter_mm: a.min_diameter_mm,
        max_diameter_mm: a.max_diameter_mm,
        area_fraction: a.target_area_fraction().unwrap_or(0.0),
    }
}

fn bar_spec(r: &Reinforcement) -> BarSpec {
    BarSpec {
        x_start_mm: r.x_start_mm,
        y_start_mm: r.y_mm,
        x_end_mm: r.x_end_mm,
        y_end_mm: r.y_mm,
        diameter_mm: r.diameter_mm,
        segment_length_mm: r.segment_length_mm,
    }
}

fn plate(face: Face, role: PlateRole, x_centre_mm: f64, width_mm: f64) -> PlateSpec {
    PlateSpec {
        face,
        role,
        x_centre_mm,
        width_mm,
    }
}

/// Plates of a loading arrangement on a specimen of length `length` (see [`Scenario::plate_specs`]).
fn plates(l: &Loading, length: f64) -> Vec<PlateSpec> {
    let mid = length / 2.0;
    let w = l.plate_width_mm.unwrap_or(0.0);
    let half_span = l.span_mm.unwrap_or(0.0) / 2.0;
    let supports = [
        plate(Face::Bottom, PlateRole::Support, mid - half_span, w),
        plate(Face::Bottom, PlateRole::Roller, mid + half_span, w),
    ];
    match l.kind {
        LoadingKind::ThreePoint => {
            let mut v = supports.to_vec();
            v.push(plate(Face::Top, PlateRole::Load, mid, w));
            v
        }
        LoadingKind::FourPoint => {
            let half_spacing = l.load_spacing_mm.unwrap_or(0.0) / 2.0;
            let mut v = supports.to_vec();
            v.push(plate(Face::Top, PlateRole::Load, mid - half_spacing, w));
            v.push(plate(Face::Top, PlateRole::Load, mid + half_spacing, w));
            v
        }
        LoadingKind::UniaxialTension | LoadingKind::UniaxialCompression => vec![
            plate(Face::Bottom, PlateRole::Support, mid, length),
            plate(Face::Top, PlateRole::Load, mid, length),
        ],
    }
}

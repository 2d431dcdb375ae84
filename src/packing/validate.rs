//! Checks of a [`PackingSpec`] before anything is generated: every request that cannot be met
//! fails here with a message naming the field and its value, never with a panic later.

use super::tuning::PackingTuning;
use super::{Face, PackingSpec, MAX_SEGMENTS_PER_BAR};
use crate::error::PackingError;
use std::f64::consts::PI;

fn fail(msg: String) -> Result<(), PackingError> {
    Err(PackingError::Impossible(msg))
}

/// A positive finite length.
fn positive(name: &str, v: f64) -> Result<(), PackingError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        fail(format!("{name} = {v}: must be a positive finite length"))
    }
}

/// Range of a prescribed area fraction (`PackingSpec::area_fraction`).
pub(crate) const MIN_AREA_FRACTION: f64 = 0.80;
pub(crate) const MAX_AREA_FRACTION: f64 = 0.92;

/// Specimen, notch and filler.
fn check_specimen(s: &PackingSpec, t: &PackingTuning) -> Result<(), PackingError> {
    positive("specimen length_mm", s.length_mm)?;
    positive("specimen depth_mm", s.depth_mm)?;
    positive("specimen thickness_mm", s.thickness_mm)?;
    positive("filler_diameter_mm", s.filler_diameter_mm)?;
    let side = s.length_mm.min(s.depth_mm);
    if s.filler_diameter_mm * 3.0 > side {
        return fail(format!(
            "filler_diameter_mm = {} does not fit three times across the specimen \
             ({} × {} mm)",
            s.filler_diameter_mm, s.length_mm, s.depth_mm
        ));
    }
    if s.contact_gap_factor.is_nan() || s.contact_gap_factor < 0.0 {
        return fail(format!(
            "contact_gap_factor = {}: must be ≥ 0",
            s.contact_gap_factor
        ));
    }
    if let Some(phi) = s.area_fraction {
        if !(MIN_AREA_FRACTION..=MAX_AREA_FRACTION).contains(&phi) {
            return fail(format!(
                "area_fraction = {phi}: must be in [{MIN_AREA_FRACTION}, {MAX_AREA_FRACTION}] \
                 (below, the default void elimination is more compact; above, discs overlap by \
                 up to 30 % of the smaller radius and more)"
            ));
        }
    }
    let estimate = s.length_mm * s.depth_mm / (PI * 0.25 * s.filler_diameter_mm.powi(2));
    if estimate > t.max_particles as f64 {
        return fail(format!(
            "filler_diameter_mm = {} in a {} × {} mm specimen means about {:.0} particles, \
             more than the limit of {}",
            s.filler_diameter_mm, s.length_mm, s.depth_mm, estimate, t.max_particles
        ));
    }
    if let Some(n) = s.notch {
        if !(n.depth_mm.is_finite() && n.depth_mm >= 0.0) {
            return fail(format!("notch depth_mm = {}: must be ≥ 0", n.depth_mm));
        }
        if n.depth_mm > 0.0 {
            positive("notch width_mm", n.width_mm)?;
            let d_max = s
                .aggregates
                .iter()
                .map(|a| a.max_diameter_mm)
                .fold(s.filler_diameter_mm, f64::max);
            if n.depth_mm + d_max >= s.depth_mm {
                return fail(format!(
                    "notch depth_mm = {} leaves less than the largest particle ({d_max} mm) \
                     above it in a specimen {} mm deep",
                    n.depth_mm, s.depth_mm
                ));
            }
            if 0.5 * (s.length_mm - n.width_mm) < d_max {
                return fail(format!(
                    "notch width_mm = {} leaves less than the largest particle ({d_max} mm) \
                     beside it in a specimen {} mm long",
                    n.width_mm, s.length_mm
                ));
            }
        }
    }
    Ok(())
}

/// Aggregate classes.
fn check_aggregates(s: &PackingSpec) -> Result<(), PackingError> {
    let side = s.length_mm.min(s.depth_mm);
    let mut total = 0.0;
    for (k, a) in s.aggregates.iter().enumerate() {
        positive(
            &format!("aggregate class {k}: min_diameter_mm"),
            a.min_diameter_mm,
        )?;
        positive(
            &format!("aggregate class {k}: max_diameter_mm"),
            a.max_diameter_mm,
        )?;
        if a.min_diameter_mm > a.max_diameter_mm {
            return fail(format!(
                "aggregate class {k}: min_diameter_mm = {} exceeds max_diameter_mm = {}",
                a.min_diameter_mm, a.max_diameter_mm
            ));
        }
        if a.max_diameter_mm >= side {
            return fail(format!(
                "aggregate class {k}: max_diameter_mm = {} does not fit in the specimen \
                 ({} × {} mm)",
                a.max_diameter_mm, s.length_mm, s.depth_mm
            ));
        }
        if !(a.area_fraction.is_finite() && a.area_fraction >= 0.0) {
            return fail(format!(
                "aggregate class {k}: area_fraction = {}: must be in [0, 0.9]",
                a.area_fraction
            ));
        }
        total += a.area_fraction;
    }
    if total > 0.9 {
        return fail(format!(
            "aggregate area fractions sum to {total}, more than 0.9: they cannot fit"
        ));
    }
    Ok(())
}

/// Bars: inside the specimen, positive sizes, a sane segment count.
fn check_bars(s: &PackingSpec) -> Result<(), PackingError> {
    let tol = 1e-9 * s.length_mm.max(s.depth_mm);
    for (k, b) in s.bars.iter().enumerate() {
        positive(&format!("bar {k}: diameter_mm"), b.diameter_mm)?;
        positive(&format!("bar {k}: segment_length_mm"), b.segment_length_mm)?;
        for (name, v, hi) in [
            ("x_start_mm", b.x_start_mm, s.length_mm),
            ("x_end_mm", b.x_end_mm, s.length_mm),
            ("y_start_mm", b.y_start_mm, s.depth_mm),
            ("y_end_mm", b.y_end_mm, s.depth_mm),
        ] {
            if !(v.is_finite() && v >= -tol && v <= hi + tol) {
                return fail(format!(
                    "bar {k}: {name} = {v} lies outside the specimen (0 to {hi} mm)"
                ));
            }
        }
        let len = (b.x_end_mm - b.x_start_mm).hypot(b.y_end_mm - b.y_start_mm);
        if len <= tol {
            return fail(format!(
                "bar {k}: its start and end coincide (length {len} mm)"
            ));
        }
        if len / b.segment_length_mm > MAX_SEGMENTS_PER_BAR {
            return fail(format!(
                "bar {k}: segment_length_mm = {} gives more than a million segments",
                b.segment_length_mm
            ));
        }
    }
    Ok(())
}

/// Plates: positive width, on their face.
fn check_plates(s: &PackingSpec) -> Result<(), PackingError> {
    let tol = 1e-9 * s.length_mm;
    for (k, p) in s.plates.iter().enumerate() {
        positive(&format!("plate {k}: width_mm"), p.width_mm)?;
        let (lo, hi) = (
            p.x_centre_mm - 0.5 * p.width_mm,
            p.x_centre_mm + 0.5 * p.width_mm,
        );
        if !(lo.is_finite() && lo >= -tol && hi <= s.length_mm + tol) {
            let face = match p.face {
                Face::Bottom => "bottom",
                Face::Top => "top",
            };
            return fail(format!(
                "plate {k}: x_centre_mm = {} with width_mm = {} spans {lo} to {hi} mm, off the \
                 {face} face (0 to {} mm)",
                p.x_centre_mm, p.width_mm, s.length_mm
            ));
        }
    }
    Ok(())
}

/// All checks.
pub(crate) fn check(spec: &PackingSpec, tuning: &PackingTuning) -> Result<(), PackingError> {
    check_specimen(spec, tuning)?;
    check_aggregates(spec)?;
    check_bars(spec)?;
    check_plates(spec)
}

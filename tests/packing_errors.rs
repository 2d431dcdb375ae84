//! Requests the generator cannot meet fail with `PackingError::Impossible` and a message naming
//! the field and value, never with a panic.

use rcdem::error::PackingError;
use rcdem::packing::{
    generate, AggregateSpec, BarSpec, Face, Notch, PackingSpec, PlateRole, PlateSpec,
};

fn base() -> PackingSpec {
    PackingSpec {
        length_mm: 100.0,
        depth_mm: 40.0,
        thickness_mm: 40.0,
        notch: None,
        filler_diameter_mm: 2.0,
        contact_gap_factor: 1.0,
        area_fraction: None,
        aggregates: vec![AggregateSpec {
            min_diameter_mm: 4.0,
            max_diameter_mm: 8.0,
            area_fraction: 0.2,
        }],
        bars: vec![BarSpec {
            x_start_mm: 5.0,
            y_start_mm: 8.0,
            x_end_mm: 95.0,
            y_end_mm: 8.0,
            diameter_mm: 4.0,
            segment_length_mm: 4.0,
        }],
        plates: vec![PlateSpec {
            face: Face::Top,
            role: PlateRole::Load,
            x_centre_mm: 50.0,
            width_mm: 10.0,
        }],
        seed: 1,
    }
}

/// Generate, expect an error whose message contains every one of `words`.
fn fails_with(s: &PackingSpec, words: &[&str]) {
    match generate(s) {
        Ok(p) => panic!(
            "expected an error mentioning {words:?}, got {} particles",
            p.particles.len()
        ),
        Err(PackingError::Impossible(msg)) => {
            for w in words {
                assert!(msg.contains(w), "message {msg:?} does not mention {w:?}");
            }
        }
    }
}

#[test]
fn the_base_case_is_feasible() {
    assert!(generate(&base()).is_ok());
}

#[test]
fn aggregate_larger_than_the_specimen() {
    let mut s = base();
    s.aggregates[0].max_diameter_mm = 45.0;
    fails_with(&s, &["max_diameter_mm", "45"]);
}

#[test]
fn area_fractions_that_cannot_fit() {
    let mut s = base();
    s.aggregates.push(AggregateSpec {
        min_diameter_mm: 2.0,
        max_diameter_mm: 3.0,
        area_fraction: 0.75,
    });
    fails_with(&s, &["sum", "0.9"]);
}

#[test]
fn insertion_attempts_exhausted_well_short() {
    // One size at 0.7: random sequential insertion of equal discs jams near 0.55.
    let mut s = base();
    s.aggregates = vec![AggregateSpec {
        min_diameter_mm: 6.0,
        max_diameter_mm: 6.0,
        area_fraction: 0.7,
    }];
    fails_with(&s, &["packing.aggregate[0]", "area_fraction = 0.7"]);
}

#[test]
fn inverted_or_invalid_diameters() {
    let mut s = base();
    s.aggregates[0].min_diameter_mm = 9.0;
    fails_with(&s, &["min_diameter_mm", "max_diameter_mm"]);
    let mut s = base();
    s.filler_diameter_mm = -1.0;
    fails_with(&s, &["filler_diameter_mm", "-1"]);
    let mut s = base();
    s.filler_diameter_mm = f64::NAN;
    fails_with(&s, &["filler_diameter_mm"]);
    let mut s = base();
    s.filler_diameter_mm = 20.0;
    fails_with(&s, &["filler_diameter_mm", "20"]);
    let mut s = base();
    s.contact_gap_factor = -0.5;
    fails_with(&s, &["contact_gap_factor"]);
    let mut s = base();
    s.depth_mm = 0.0;
    fails_with(&s, &["depth_mm"]);
}

#[test]
fn too_many_particles_requested() {
    let mut s = base();
    s.aggregates.clear();
    s.bars.clear();
    s.plates.clear();
    s.length_mm = 1e6;
    s.depth_mm = 1e6;
    fails_with(&s, &["particles", "limit"]);
}

#[test]
fn bar_outside_the_specimen() {
    let mut s = base();
    s.bars[0].y_end_mm = 41.0;
    fails_with(&s, &["bar 0", "y_end_mm", "41"]);
    let mut s = base();
    s.bars[0].x_start_mm = -3.0;
    fails_with(&s, &["bar 0", "x_start_mm"]);
    let mut s = base();
    s.bars[0].x_end_mm = s.bars[0].x_start_mm;
    s.bars[0].y_end_mm = s.bars[0].y_start_mm;
    fails_with(&s, &["bar 0", "coincide"]);
    let mut s = base();
    s.bars[0].segment_length_mm = 0.0;
    fails_with(&s, &["bar 0", "segment_length_mm"]);
}

#[test]
fn plate_not_fitting_on_its_face() {
    let mut s = base();
    s.plates[0].x_centre_mm = 97.0;
    fails_with(&s, &["plate 0", "x_centre_mm = 97", "top face"]);
    let mut s = base();
    s.plates[0].width_mm = 0.0;
    fails_with(&s, &["plate 0", "width_mm"]);
}

#[test]
fn plate_without_ties() {
    // A plate far narrower than a particle holds no centre within its width.
    let mut s = base();
    s.plates[0].width_mm = 1e-9;
    fails_with(&s, &["plate 0", "no particle"]);
}

#[test]
fn notch_leaving_no_room() {
    let mut s = base();
    s.notch = Some(Notch {
        depth_mm: 35.0,
        width_mm: 2.0,
    });
    fails_with(&s, &["notch depth_mm = 35"]);
    let mut s = base();
    s.notch = Some(Notch {
        depth_mm: 10.0,
        width_mm: 95.0,
    });
    fails_with(&s, &["notch width_mm = 95"]);
}

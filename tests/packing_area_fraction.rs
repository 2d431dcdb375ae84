//! Void elimination to a prescribed area fraction (`packing.area_fraction`): the paper's Bosco
//! assemblies (500 aggregates and 3500 fillers of 4 mm in 100 × 700 mm) are at φ ≈ 0.91, above
//! the jamming of disordered discs (≈ 0.84) at which the default void elimination stops with
//! overlaps ≤ 2 %. Checked independently of the generator's bookkeeping: the area fraction from
//! the discs, the overlaps by brute force, the contacts per particle from the contact list.

use rcdem::packing::{generate, AggregateSpec, Packing, PackingSpec};
use std::f64::consts::PI;

fn block(area_fraction: Option<f64>, seed: u64) -> PackingSpec {
    let class = |lo: f64, hi: f64, f: f64| AggregateSpec {
        min_diameter_mm: lo,
        max_diameter_mm: hi,
        area_fraction: f,
    };
    PackingSpec {
        length_mm: 160.0,
        depth_mm: 80.0,
        thickness_mm: 100.0,
        notch: None,
        filler_diameter_mm: 4.0,
        contact_gap_factor: 1.0,
        area_fraction,
        aggregates: vec![class(10.0, 12.0, 0.12), class(4.0, 8.0, 0.16)],
        bars: vec![],
        plates: vec![],
        seed,
    }
}

fn phi(p: &Packing, s: &PackingSpec) -> f64 {
    p.particles.iter().map(|q| PI * q.r * q.r).sum::<f64>() / (s.length_mm * s.depth_mm)
}

/// Largest `(R_A + R_B − L) / min(R_A, R_B)` over all pairs, by brute force.
fn max_overlap(p: &Packing) -> f64 {
    let q = &p.particles;
    let mut worst: f64 = 0.0;
    for i in 0..q.len() {
        for j in i + 1..q.len() {
            let l = (q[i].x - q[j].x).hypot(q[i].y - q[j].y);
            worst = worst.max((q[i].r + q[j].r - l) / q[i].r.min(q[j].r));
        }
    }
    worst
}

#[test]
fn a_prescribed_area_fraction_is_reached_with_bounded_overlaps() {
    let default = block(None, 3);
    let dense = block(Some(0.90), 3);
    let (p0, p1) = (generate(&default).unwrap(), generate(&dense).unwrap());
    let (phi0, phi1) = (phi(&p0, &default), phi(&p1, &dense));
    // the default stops at jamming; the prescribed fraction is met (rattler removal may take a
    // few fillers out after the fill)
    assert!(phi0 < 0.86, "default {phi0}");
    assert!((phi1 - 0.90).abs() < 0.01, "prescribed 0.90, got {phi1}");
    assert!(p1.particles.len() as f64 > 1.05 * p0.particles.len() as f64);
    // the overlaps it needs, within the bound; the default's within 2 %
    let (o0, o1) = (max_overlap(&p0), max_overlap(&p1));
    assert!(o0 <= 0.02 + 1e-9, "default overlap {o0}");
    assert!(o1 > 0.05 && o1 <= 0.30, "prescribed overlap {o1}");
    // a connected network of at least three contacts each
    let mut z = vec![0usize; p1.particles.len()];
    for c in &p1.contacts {
        z[c.0] += 1;
        z[c.1] += 1;
    }
    assert!(z.iter().all(|&k| k >= 3));
    assert!(2.0 * p1.contacts.len() as f64 / p1.particles.len() as f64 >= 5.0);
    // deterministic
    assert_eq!(generate(&dense).unwrap(), p1);
}

/// A filler wedged between aggregates can keep an overlap above the bound after the
/// relaxation (the Bažant–Kazemi d = 40.64 mm beam at 0.90, seed 1: one pair at 30.9 %); it is
/// taken out and the assembly relaxed again, instead of the packing failing.
#[test]
fn a_filler_wedged_above_the_bound_is_taken_out() {
    let s = rcdem::scenario::Scenario::load(std::path::Path::new(
        "scenarios/bazant_kazemi_1991/d40.toml",
    ))
    .unwrap();
    let spec = s.packing_spec();
    assert_eq!(spec.area_fraction, Some(0.90));
    let (p, report) = rcdem::packing::generate_with(&spec, &Default::default()).unwrap();
    assert!(report.removed_jammed >= 1, "{report:?}");
    assert!(max_overlap(&p) <= 0.30 + 1e-9);
    assert!((phi(&p, &spec) - 0.90).abs() < 0.01);
}

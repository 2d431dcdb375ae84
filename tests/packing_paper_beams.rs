//! Particle counts of the paper's beams (paper §3.1, §3.2; SPEC §4 targets).
//!
//! * Bosco et al. (1990) three-point beam, 700 × 100 mm: "an average of 500 aggregate particles
//!   and 3500 filling particles". With the compact recipe the fillers are ≈ 3100
//!   (`notes/compact-packing.md`: φ jams near 0.84; 3500 would need φ ≈ 0.9). Accepted: within
//!   20 % of the paper for both counts.
//! * Bazant & Kazemi (1991), d = 40.64 mm (365.8 × 50.8 mm): "on average 600 aggregate particles
//!   of a total of 4000"; d = 81.28 mm (731.5 × 101.6 mm): "2500 aggregate particles of a total
//!   of 15000". Accepted: within 20 %.

use rcdem::packing::{generate, summarize, AggregateSpec, PackingSpec, PackingSummary};

fn beam(l: f64, d: f64, filler: f64, classes: &[(f64, f64, f64)], seed: u64) -> PackingSpec {
    PackingSpec {
        length_mm: l,
        depth_mm: d,
        thickness_mm: 100.0,
        notch: None,
        filler_diameter_mm: filler,
        contact_gap_factor: 1.0,
        area_fraction: None,
        aggregates: classes
            .iter()
            .map(|&(lo, hi, f)| AggregateSpec {
                min_diameter_mm: lo,
                max_diameter_mm: hi,
                area_fraction: f,
            })
            .collect(),
        bars: vec![],
        plates: vec![],
        seed,
    }
}

fn within(value: usize, target: f64, tol: f64) -> bool {
    (value as f64 - target).abs() <= tol * target
}

fn common_targets(s: &PackingSummary) {
    assert!(s.area_fraction >= 0.8, "{s}");
    assert!(s.max_overlap_ratio <= 0.02, "{s}");
    assert!(s.min_contacts >= 3, "{s}");
    assert!(s.interior_mean_coordination >= 5.0, "{s}");
    assert_eq!(s.components, 1, "{s}");
}

#[test]
fn bosco_beam_counts() {
    for seed in [1, 2] {
        let spec = beam(
            700.0,
            100.0,
            4.0,
            &[(10.0, 12.0, 0.12), (4.0, 8.0, 0.16)],
            seed,
        );
        let s = summarize(&spec, &generate(&spec).unwrap());
        println!("Bosco seed {seed}:\n{s}");
        common_targets(&s);
        assert!(within(s.aggregates, 500.0, 0.2), "{s}");
        assert!(within(s.fillers, 3500.0, 0.2), "{s}");
        // The compact recipe's own measurement (notes/compact-packing.md): 3075–3145.
        assert!(within(s.fillers, 3100.0, 0.05), "{s}");
    }
}

#[test]
fn bazant_kazemi_d40_counts() {
    let spec = beam(365.76, 50.8, 2.0, &[(2.0, 4.8, 0.28)], 1);
    let s = summarize(&spec, &generate(&spec).unwrap());
    println!("Bazant–Kazemi d = 40.64 mm:\n{s}");
    common_targets(&s);
    assert!(within(s.aggregates, 600.0, 0.2), "{s}");
    assert!(within(s.particles, 4000.0, 0.2), "{s}");
}

#[test]
fn bazant_kazemi_d81_counts() {
    let spec = beam(731.52, 101.6, 2.0, &[(2.0, 4.8, 0.28)], 1);
    let s = summarize(&spec, &generate(&spec).unwrap());
    println!("Bazant–Kazemi d = 81.28 mm:\n{s}");
    common_targets(&s);
    assert!(within(s.aggregates, 2500.0, 0.2), "{s}");
    assert!(within(s.particles, 15000.0, 0.2), "{s}");
}

//! SPEC §4.5: the same scenario and seed give the same assembly bit for bit; another seed gives
//! another assembly (also for a filler-only block, where the seed only chooses where the first
//! filler goes).

use rcdem::packing::{generate, AggregateSpec, BarSpec, Face, PackingSpec, PlateRole, PlateSpec};

fn beam(seed: u64, with_aggregates: bool) -> PackingSpec {
    PackingSpec {
        length_mm: 150.0,
        depth_mm: 40.0,
        thickness_mm: 40.0,
        notch: None,
        filler_diameter_mm: 2.0,
        contact_gap_factor: 1.0,
        area_fraction: None,
        aggregates: if with_aggregates {
            vec![AggregateSpec {
                min_diameter_mm: 2.0,
                max_diameter_mm: 4.8,
                area_fraction: 0.28,
            }]
        } else {
            vec![]
        },
        bars: vec![BarSpec {
            x_start_mm: 5.0,
            y_start_mm: 8.0,
            x_end_mm: 145.0,
            y_end_mm: 8.0,
            diameter_mm: 4.0,
            segment_length_mm: 3.0,
        }],
        plates: vec![
            PlateSpec {
                face: Face::Bottom,
                role: PlateRole::Support,
                x_centre_mm: 15.0,
                width_mm: 10.0,
            },
            PlateSpec {
                face: Face::Top,
                role: PlateRole::Load,
                x_centre_mm: 75.0,
                width_mm: 10.0,
            },
        ],
        seed,
    }
}

/// Bitwise equality of every coordinate (stronger than `==` only for signed zeros and NaN).
fn same_bits(a: &rcdem::packing::Packing, b: &rcdem::packing::Packing) -> bool {
    a.particles.len() == b.particles.len()
        && a.particles.iter().zip(&b.particles).all(|(p, q)| {
            p.x.to_bits() == q.x.to_bits()
                && p.y.to_bits() == q.y.to_bits()
                && p.r.to_bits() == q.r.to_bits()
                && p.kind == q.kind
        })
}

#[test]
fn same_seed_same_packing_bit_for_bit() {
    for with_aggregates in [true, false] {
        let a = generate(&beam(7, with_aggregates)).unwrap();
        let b = generate(&beam(7, with_aggregates)).unwrap();
        assert_eq!(a, b);
        assert!(same_bits(&a, &b));
    }
}

#[test]
fn another_seed_another_packing() {
    for with_aggregates in [true, false] {
        let a = generate(&beam(1, with_aggregates)).unwrap();
        let b = generate(&beam(2, with_aggregates)).unwrap();
        assert_ne!(a.particles, b.particles, "aggregates: {with_aggregates}");
    }
}

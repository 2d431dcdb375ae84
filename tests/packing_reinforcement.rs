//! Bars and plates of the packing (SPEC §2, §3.3, §3.4, §4.4), checked against the rules
//! recomputed by brute force.
//!
//! * Segments: `n = max(1, round(len / segment_length))` equal segments end to end; joints between
//!   consecutive segments of one bar.
//! * Interfaces: particle B with one segment of a bar iff the axis passes within `R_B + φ/2` of
//!   its centre and the foot of the perpendicular lies on the bar; the segment is the one
//!   holding the foot [paper §2.4, SPEC §3.3]. At most one interface per (bar, particle).
//! * Segments without an interface are spanned by a grain interfaced with the same bar.
//! * Ties: particles whose centre x is within the plate: every one whose centre is within one
//!   filler diameter of the face [SPEC §3.4] or whose edge is within half a filler diameter of it
//!   (large grains touching the face), and the first layer where it stands off the face; never
//!   one with its edge farther than a filler diameter [decided in `packing::plates`].

use rcdem::packing::{
    generate, plates::tied_particles, segment_count, summarize, unattached_segments, AggregateSpec,
    BarSpec, Face, Packing, PackingSpec, PlateRole, PlateSpec,
};
use std::collections::BTreeSet;

fn plate(face: Face, role: PlateRole, x: f64, w: f64) -> PlateSpec {
    PlateSpec {
        face,
        role,
        x_centre_mm: x,
        width_mm: w,
    }
}

/// A 300 × 60 mm reinforced beam in four-point bending, micro-concrete, one horizontal bar and
/// one inclined bar.
fn reinforced_beam() -> PackingSpec {
    PackingSpec {
        length_mm: 300.0,
        depth_mm: 60.0,
        thickness_mm: 38.1,
        notch: None,
        filler_diameter_mm: 2.0,
        contact_gap_factor: 1.0,
        area_fraction: None,
        aggregates: vec![AggregateSpec {
            min_diameter_mm: 2.0,
            max_diameter_mm: 4.8,
            area_fraction: 0.28,
        }],
        bars: vec![
            BarSpec {
                x_start_mm: 10.0,
                y_start_mm: 10.0,
                x_end_mm: 290.0,
                y_end_mm: 10.0,
                diameter_mm: 6.0,
                segment_length_mm: 2.0,
            },
            BarSpec {
                x_start_mm: 20.0,
                y_start_mm: 50.0,
                x_end_mm: 280.0,
                y_end_mm: 30.0,
                diameter_mm: 4.0,
                segment_length_mm: 7.0,
            },
        ],
        plates: vec![
            plate(Face::Bottom, PlateRole::Support, 20.0, 12.0),
            plate(Face::Bottom, PlateRole::Roller, 280.0, 12.0),
            plate(Face::Top, PlateRole::Load, 130.0, 12.0),
            plate(Face::Top, PlateRole::Load, 170.0, 12.0),
        ],
        seed: 11,
    }
}

fn generated() -> (PackingSpec, Packing) {
    let s = reinforced_beam();
    let p = generate(&s).expect("feasible");
    (s, p)
}

#[test]
fn bars_become_equal_segments_end_to_end() {
    let (s, p) = generated();
    let mut first = 0;
    for (b, bar) in s.bars.iter().enumerate() {
        let len = (bar.x_end_mm - bar.x_start_mm).hypot(bar.y_end_mm - bar.y_start_mm);
        let n = segment_count(len, bar.segment_length_mm);
        assert_eq!(n, (len / bar.segment_length_mm).round() as usize);
        let segs = &p.segments[first..first + n];
        assert!(segs.iter().all(|g| g.bar == b));
        let mut x = (bar.x_start_mm, bar.y_start_mm);
        for g in segs {
            assert!((g.half_length - 0.5 * len / n as f64).abs() < 1e-12);
            assert!((g.axis_x.hypot(g.axis_y) - 1.0).abs() < 1e-12);
            let start = (
                g.x - g.axis_x * g.half_length,
                g.y - g.axis_y * g.half_length,
            );
            assert!((start.0 - x.0).abs() < 1e-9 && (start.1 - x.1).abs() < 1e-9);
            x = (
                g.x + g.axis_x * g.half_length,
                g.y + g.axis_y * g.half_length,
            );
        }
        assert!((x.0 - bar.x_end_mm).abs() < 1e-9 && (x.1 - bar.y_end_mm).abs() < 1e-9);
        first += n;
    }
    assert_eq!(first, p.segments.len());
    let expected_joints: Vec<(usize, usize)> = (1..p.segments.len())
        .filter(|&k| p.segments[k].bar == p.segments[k - 1].bar)
        .map(|k| (k - 1, k))
        .collect();
    assert_eq!(p.joints, expected_joints);
}

#[test]
fn interfaces_follow_the_foot_point_rule() {
    let (s, p) = generated();
    let mut expected = BTreeSet::new();
    let mut first = 0;
    for bar in &s.bars {
        let (dx, dy) = (bar.x_end_mm - bar.x_start_mm, bar.y_end_mm - bar.y_start_mm);
        let len = dx.hypot(dy);
        let (ax, ay) = (dx / len, dy / len);
        let n = segment_count(len, bar.segment_length_mm);
        for (k, q) in p.particles.iter().enumerate() {
            let (rx, ry) = (q.x - bar.x_start_mm, q.y - bar.y_start_mm);
            let along = rx * ax + ry * ay;
            let across = -rx * ay + ry * ax;
            if across.abs() <= q.r + 0.5 * bar.diameter_mm && (0.0..=len).contains(&along) {
                let seg = ((along / (len / n as f64)).floor() as usize).min(n - 1);
                expected.insert((first + seg, k));
            }
        }
        first += n;
    }
    let got: BTreeSet<(usize, usize)> = p.interfaces.iter().copied().collect();
    assert_eq!(got.len(), p.interfaces.len(), "duplicate interfaces");
    assert_eq!(got, expected);
    // The foot point lies on the chosen segment.
    for &(g, k) in &p.interfaces {
        let (seg, q) = (&p.segments[g], &p.particles[k]);
        let d_a = (q.x - seg.x) * seg.axis_x + (q.y - seg.y) * seg.axis_y;
        assert!(
            d_a.abs() <= seg.half_length + 1e-9,
            "interface ({g}, {k}): d_A = {d_a}"
        );
    }
    // One interface per (bar, particle).
    let mut per_bar = BTreeSet::new();
    for &(g, k) in &p.interfaces {
        assert!(
            per_bar.insert((p.segments[g].bar, k)),
            "particle {k} twice on a bar"
        );
    }
    // Particles are not removed where the bar passes: many discs straddle the axis.
    let straddling = p
        .interfaces
        .iter()
        .filter(|&&(g, k)| {
            let (seg, q) = (&p.segments[g], &p.particles[k]);
            let d_b = -(q.x - seg.x) * seg.axis_y + (q.y - seg.y) * seg.axis_x;
            d_b.abs() < q.r
        })
        .count();
    assert!(
        straddling > 100,
        "only {straddling} particles straddle a bar axis"
    );
}

#[test]
fn segments_without_interface_are_spanned_by_a_grain() {
    let (s, p) = generated();
    let unattached = unattached_segments(&s.bars, &p);
    let sum = summarize(&s, &p);
    assert_eq!(sum.segments_without_interface, unattached.len());
    assert_eq!(sum.segments_unspanned, 0);
    for u in &unattached {
        let k = u.spanned_by.expect("spanned");
        let (seg, q) = (&p.segments[u.segment], &p.particles[k]);
        let phi = s.bars[seg.bar].diameter_mm;
        assert!((q.x - seg.x).hypot(q.y - seg.y) <= q.r + 0.5 * phi);
        assert!(p
            .interfaces
            .iter()
            .any(|&(g, m)| m == k && p.segments[g].bar == seg.bar));
    }
    // With 2 mm segments under grains of up to 4.8 mm, some segments are spanned; most are not.
    assert!(unattached.len() < p.segments.len() / 4, "{sum}");
}

#[test]
fn plates_tie_the_particles_beneath_them() {
    let (s, p) = generated();
    assert_eq!(p.plates.len(), s.plates.len());
    for (k, (pl, ps)) in p.plates.iter().zip(&s.plates).enumerate() {
        assert_eq!(pl.x, ps.x_centre_mm);
        assert_eq!(pl.half_width, 0.5 * ps.width_mm);
        assert_eq!(pl.role, ps.role);
        let face_y = match ps.face {
            Face::Bottom => 0.0,
            Face::Top => s.depth_mm,
        };
        assert_eq!(pl.y_face, face_y);
        let tied: BTreeSet<usize> = p.ties.iter().filter(|t| t.0 == k).map(|t| t.1).collect();
        assert!(tied.len() >= 3, "plate {k} ties {} particles", tied.len());
        let d_f = s.filler_diameter_mm;
        for (m, q) in p.particles.iter().enumerate() {
            let inside = (q.x - pl.x).abs() <= pl.half_width;
            let to_face = (q.y - face_y).abs();
            // SPEC §3.4's set, and the grains touching the face, are tied.
            if inside && (to_face <= d_f || to_face - q.r <= 0.5 * d_f) {
                assert!(
                    tied.contains(&m),
                    "plate {k}: particle {m} next to the face not tied"
                );
            }
            // Nothing outside the plate or farther than a filler diameter is.
            if tied.contains(&m) {
                assert!(
                    inside && to_face - q.r <= d_f,
                    "plate {k}: particle {m} tied"
                );
            }
        }
        // About one layer: at most one tie per half filler diameter of plate width, plus the
        // particles straddling the sampling lines.
        assert!(
            (tied.len() as f64) <= 2.0 * pl.half_width / (0.5 * d_f) + 2.0,
            "plate {k}: {} ties over {} mm",
            tied.len(),
            2.0 * pl.half_width
        );
        assert_eq!(
            tied_particles(pl, &p.particles, d_f),
            tied.iter().copied().collect::<Vec<_>>()
        );
    }
    assert!(p.ties.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn full_width_plates_of_a_uniaxial_test() {
    let mut s = reinforced_beam();
    s.bars.clear();
    s.plates = vec![
        plate(Face::Bottom, PlateRole::Support, 150.0, 300.0),
        plate(Face::Top, PlateRole::Load, 150.0, 300.0),
    ];
    let p = generate(&s).unwrap();
    let sum = summarize(&s, &p);
    // One layer: about one particle per filler diameter along each face (300 mm, d_f = 2 mm),
    // not two.
    assert!(
        sum.ties_per_plate.iter().all(|&t| (130..=220).contains(&t)),
        "{sum}"
    );
    assert_eq!(sum.bar_segments, 0);
}

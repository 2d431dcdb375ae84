//! SPEC §4 targets of the packing generator, checked independently of the generator's own
//! bookkeeping (brute-force overlaps, breadth-first connectivity, coordination recomputed).
//!
//! Specimens: the 160 × 160 mm calibration block with the Table 1 aggregates (10–12 mm at 0.12,
//! 4–8 mm at 0.16, filler 4 mm; paper §3.1), a 200 × 50 mm beam with the Bazant–Kazemi
//! micro-concrete (2.0–4.8 mm at 0.28, filler 2 mm; paper §3.2) and a notched beam.
//! Targets [SPEC §4.3, decided]: area fraction ≥ 0.8, overlap ≤ 2 % of the smaller radius,
//! interior coordination ≥ 5, no particle with fewer than 3 contacts, one connected network.

use rcdem::packing::{
    generate, summarize, AggregateSpec, Notch, Packing, PackingSpec, ParticleKind,
};
use std::collections::VecDeque;
use std::f64::consts::PI;

fn class(lo: f64, hi: f64, f: f64) -> AggregateSpec {
    AggregateSpec {
        min_diameter_mm: lo,
        max_diameter_mm: hi,
        area_fraction: f,
    }
}

fn spec(l: f64, d: f64, filler: f64, aggregates: Vec<AggregateSpec>, seed: u64) -> PackingSpec {
    PackingSpec {
        length_mm: l,
        depth_mm: d,
        thickness_mm: 100.0,
        notch: None,
        filler_diameter_mm: filler,
        contact_gap_factor: 1.0,
        area_fraction: None,
        aggregates,
        bars: vec![],
        plates: vec![],
        seed,
    }
}

fn calibration_block(seed: u64) -> PackingSpec {
    spec(
        160.0,
        160.0,
        4.0,
        vec![class(10.0, 12.0, 0.12), class(4.0, 8.0, 0.16)],
        seed,
    )
}

fn micro_concrete_beam(seed: u64) -> PackingSpec {
    spec(200.0, 50.0, 2.0, vec![class(2.0, 4.8, 0.28)], seed)
}

fn notched_beam() -> PackingSpec {
    let mut s = spec(
        240.0,
        60.0,
        2.0,
        vec![class(5.0, 6.0, 0.1), class(2.0, 4.8, 0.18)],
        5,
    );
    s.notch = Some(Notch {
        depth_mm: 15.0,
        width_mm: 2.0,
    });
    s
}

/// Distance from a point to the notch rectangle of `s` (infinite without a notch).
fn notch_distance(s: &PackingSpec, x: f64, y: f64) -> f64 {
    match s.notch {
        Some(n) if n.depth_mm > 0.0 => {
            let (x0, x1) = (
                0.5 * (s.length_mm - n.width_mm),
                0.5 * (s.length_mm + n.width_mm),
            );
            let dx = (x0 - x).max(x - x1).max(0.0);
            let dy = (y - n.depth_mm).max(0.0);
            dx.hypot(dy)
        }
        _ => f64::INFINITY,
    }
}

/// Every target, with failures naming the particle or contact.
fn check_targets(s: &PackingSpec, p: &Packing) {
    let n = p.particles.len();
    let d_f = s.filler_diameter_mm;
    // Inside the specimen, off the notch.
    for (k, q) in p.particles.iter().enumerate() {
        let tol = 1e-9 * s.length_mm;
        assert!(
            q.x - q.r >= -tol
                && q.y - q.r >= -tol
                && q.x + q.r <= s.length_mm + tol
                && q.y + q.r <= s.depth_mm + tol,
            "particle {k} at ({}, {}) r {} leaves the specimen",
            q.x,
            q.y,
            q.r
        );
        assert!(
            notch_distance(s, q.x, q.y) >= q.r * (1.0 - 1e-9),
            "particle {k} overlaps the notch"
        );
        if q.kind == ParticleKind::Filler {
            assert_eq!(q.r, 0.5 * d_f, "filler {k} has radius {}", q.r);
        }
    }
    // Overlaps, brute force.
    let mut worst = 0.0f64;
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (&p.particles[i], &p.particles[j]);
            let d = (a.x - b.x).hypot(a.y - b.y);
            worst = worst.max((a.r + b.r - d) / a.r.min(b.r));
        }
    }
    assert!(
        worst <= 0.02,
        "largest overlap {:.3} % > 2 %",
        100.0 * worst
    );
    // Area fraction of the net specimen area.
    let notch_area = s.notch.map_or(0.0, |n| n.depth_mm * n.width_mm);
    let area: f64 = p.particles.iter().map(|q| PI * q.r * q.r).sum();
    let phi = area / (s.length_mm * s.depth_mm - notch_area);
    assert!(phi >= 0.8, "area fraction {phi:.3} < 0.8");
    // Contacts: sorted, unique, i < j, in range.
    assert!(
        p.contacts.windows(2).all(|w| w[0] < w[1]),
        "contacts not sorted/unique"
    );
    assert!(p.contacts.iter().all(|&(i, j)| i < j && j < n));
    // Contacts satisfy the gap rule unless they top up an aggregate.
    for &(i, j) in &p.contacts {
        let (a, b) = (&p.particles[i], &p.particles[j]);
        let gap = (a.x - b.x).hypot(a.y - b.y) - a.r - b.r;
        let aggregate = a.kind == ParticleKind::Aggregate || b.kind == ParticleKind::Aggregate;
        assert!(
            gap <= s.contact_gap_factor * a.r.min(b.r) + 1e-9 || aggregate,
            "contact ({i}, {j}) has gap {gap} beyond the rule"
        );
    }
    // Coordination.
    let mut z = vec![0usize; n];
    let mut adj = vec![Vec::new(); n];
    for &(i, j) in &p.contacts {
        z[i] += 1;
        z[j] += 1;
        adj[i].push(j);
        adj[j].push(i);
    }
    let (k_min, z_min) = z.iter().enumerate().min_by_key(|&(_, z)| *z).unwrap();
    assert!(*z_min >= 3, "particle {k_min} has {z_min} contacts");
    let interior: Vec<usize> = (0..n)
        .filter(|&k| {
            let q = &p.particles[k];
            let dist =
                q.x.min(s.length_mm - q.x)
                    .min(q.y)
                    .min(s.depth_mm - q.y)
                    .min(notch_distance(s, q.x, q.y));
            dist >= 2.0 * d_f
        })
        .collect();
    let z_int = interior.iter().map(|&k| z[k]).sum::<usize>() as f64 / interior.len() as f64;
    assert!(z_int >= 5.0, "interior coordination {z_int:.2} < 5");
    // One connected network (breadth-first search from particle 0).
    let mut seen = vec![false; n];
    let mut queue = VecDeque::from([0usize]);
    seen[0] = true;
    while let Some(k) = queue.pop_front() {
        for &m in &adj[k] {
            if !seen[m] {
                seen[m] = true;
                queue.push_back(m);
            }
        }
    }
    let unreached = seen.iter().filter(|&&b| !b).count();
    assert_eq!(
        unreached, 0,
        "{unreached} particles not connected to particle 0"
    );
    // The summary reports the same numbers.
    let sum = summarize(s, p);
    assert_eq!(sum.particles, n);
    assert_eq!(sum.contacts, p.contacts.len());
    assert_eq!(sum.min_contacts, *z_min);
    assert_eq!(sum.components, 1);
    assert!((sum.area_fraction - phi).abs() < 1e-12);
    assert!((sum.interior_mean_coordination - z_int).abs() < 1e-12);
    assert!((sum.max_overlap_ratio - worst.max(0.0)).abs() < 1e-9);
}

#[test]
fn calibration_block_meets_the_targets() {
    let s = calibration_block(1);
    let p = generate(&s).expect("the calibration block is feasible");
    check_targets(&s, &p);
    let sum = summarize(&s, &p);
    println!("{sum}");
    // notes/compact-elastic.md: 170–177 aggregates and ≈ 1140 fillers with this recipe.
    assert!(
        (150..=200).contains(&sum.aggregates),
        "{} aggregates",
        sum.aggregates
    );
    assert!(
        (1000..=1300).contains(&sum.fillers),
        "{} fillers",
        sum.fillers
    );
    // Per-class fractions reach their targets (random sequential insertion stops on reaching).
    assert!(sum.area_fraction_per_class[0] >= 0.12 && sum.area_fraction_per_class[0] < 0.13);
    assert!(sum.area_fraction_per_class[1] >= 0.16 && sum.area_fraction_per_class[1] < 0.165);
    // SPEC §4.3 table, gap ≤ 1.0 R_min: mean coordination 5.6.
    assert!(sum.mean_coordination > 5.3, "{}", sum.mean_coordination);
}

#[test]
fn micro_concrete_beam_meets_the_targets() {
    for seed in [1, 2] {
        let s = micro_concrete_beam(seed);
        let p = generate(&s).expect("feasible");
        check_targets(&s, &p);
    }
}

#[test]
fn notched_beam_meets_the_targets_and_no_contact_bridges_the_notch() {
    let s = notched_beam();
    let p = generate(&s).expect("feasible");
    check_targets(&s, &p);
    let n = s.notch.unwrap();
    let (x0, x1) = (
        0.5 * (s.length_mm - n.width_mm),
        0.5 * (s.length_mm + n.width_mm),
    );
    for &(i, j) in &p.contacts {
        let (a, b) = (&p.particles[i], &p.particles[j]);
        let (left, right) = if a.x < b.x { (a, b) } else { (b, a) };
        if left.x < x0 && right.x > x1 {
            // The segment crosses the notch's vertical band: it must pass above the notch.
            let t = (0.5 * (x0 + x1) - left.x) / (right.x - left.x);
            let y = left.y + t * (right.y - left.y);
            assert!(
                y > n.depth_mm,
                "contact ({i}, {j}) crosses the notch at y = {y}"
            );
        }
    }
}

#[test]
fn filler_only_block_is_dense_and_fully_connected() {
    let s = spec(80.0, 60.0, 2.0, vec![], 3);
    let p = generate(&s).expect("feasible");
    check_targets(&s, &p);
    let sum = summarize(&s, &p);
    assert_eq!(sum.aggregates, 0);
    // Tangent placement of equal discs builds a nearly hexagonal packing (0.9069 at most).
    assert!(
        sum.area_fraction > 0.85 && sum.area_fraction < 0.907,
        "{sum}"
    );
    assert!(sum.interior_mean_coordination > 5.8, "{sum}");
}

#[test]
fn a_larger_gap_factor_gives_more_contacts() {
    let mut s = calibration_block(2);
    s.contact_gap_factor = 0.1;
    let p = generate(&s).unwrap();
    let tight = summarize(&s, &p);
    // At gap ≤ 0.1 R_min many fillers are rattlers (removed) and some aggregates need their
    // smallest-gap Delaunay edges to reach 3 contacts.
    let beyond_rule = p
        .contacts
        .iter()
        .filter(|&&(i, j)| {
            let (a, b) = (&p.particles[i], &p.particles[j]);
            (a.x - b.x).hypot(a.y - b.y) - a.r - b.r > 0.1 * a.r.min(b.r)
        })
        .count();
    assert!(beyond_rule > 0, "no aggregate was topped up");
    s.contact_gap_factor = 3.0;
    let wide = summarize(&s, &generate(&s).unwrap());
    // SPEC §4.3 table: 4.4 at 0.1, 5.8 at 3.0.
    assert!(
        tight.mean_coordination < wide.mean_coordination - 1.0,
        "{} vs {}",
        tight.mean_coordination,
        wide.mean_coordination
    );
    assert!(tight.min_contacts >= 3 && wide.min_contacts >= 3);
    assert!(tight.fillers < wide.fillers, "rattlers were not removed");
}

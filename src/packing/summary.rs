//! What a packing is, in numbers (SPEC §4 targets, §8 `packing.json`): counts, area fractions,
//! coordination, overlap, reinforcement and plate attachment.

use super::aggregate::largest_first;
use super::geometry::Domain;
use super::pairs::max_pair_overlap;
use super::reinforcement::unattached_segments;
use super::{Packing, PackingSpec, ParticleKind};
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt;

/// Summary of a packing. Area fractions are of the net specimen area (notch excluded).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PackingSummary {
    pub length_mm: f64,
    pub depth_mm: f64,
    pub filler_diameter_mm: f64,
    pub contact_gap_factor: f64,
    pub seed: u64,
    pub particles: usize,
    pub aggregates: usize,
    pub fillers: usize,
    /// Aggregates per class, in `PackingSpec::aggregates` order. A grain is counted in the
    /// first class, largest first, whose diameter range holds it.
    pub particles_per_class: Vec<usize>,
    /// Area fraction of all particles.
    pub area_fraction: f64,
    /// The area fraction the void elimination was asked for (`packing.area_fraction`), if any.
    pub target_area_fraction: Option<f64>,
    pub aggregate_area_fraction: f64,
    pub filler_area_fraction: f64,
    /// Area fraction per aggregate class, in spec order.
    pub area_fraction_per_class: Vec<f64>,
    pub contacts: usize,
    /// Mean contacts per particle, `2 · contacts / particles`.
    pub mean_coordination: f64,
    /// Mean contacts of the particles whose centres are at least two filler diameters from
    /// every face and the notch.
    pub interior_mean_coordination: f64,
    pub interior_particles: usize,
    pub min_contacts: usize,
    /// Particles with fewer than 3 contacts (0 is the target).
    pub particles_below_3_contacts: usize,
    /// Connected components of the contact graph (1 is the target).
    pub components: usize,
    /// Largest `(R_A + R_B − L) / min(R_A, R_B)` over all pairs, and of wall penetration over
    /// the disc's radius.
    pub max_overlap_ratio: f64,
    pub bar_segments: usize,
    pub joints: usize,
    pub bar_interfaces: usize,
    /// Segments with no interface of their own (held by their joints).
    pub segments_without_interface: usize,
    /// Of those, the ones not spanned by a grain interfaced with the same bar.
    pub segments_unspanned: usize,
    pub plates: usize,
    pub plate_ties: usize,
    /// Ties per plate, in plate order.
    pub ties_per_plate: Vec<usize>,
}

/// Number of connected components of the graph `contacts` on `n` vertices.
fn components(n: usize, contacts: &[(usize, usize)]) -> usize {
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut a: usize) -> usize {
        while p[a] != a {
            p[a] = p[p[a]];
            a = p[a];
        }
        a
    }
    let mut count = n;
    for &(i, j) in contacts {
        if i >= n || j >= n {
            continue;
        }
        let (a, b) = (find(&mut parent, i), find(&mut parent, j));
        if a != b {
            parent[a.max(b)] = a.min(b);
            count -= 1;
        }
    }
    count
}

/// Largest overlap ratio of a packing, pairs and walls (SPEC §4.2 measure).
pub fn max_overlap_ratio(spec: &PackingSpec, packing: &Packing) -> f64 {
    let domain = Domain::new(spec);
    let p = &packing.particles;
    let x: Vec<f64> = p.iter().map(|q| q.x).collect();
    let y: Vec<f64> = p.iter().map(|q| q.y).collect();
    let r: Vec<f64> = p.iter().map(|q| q.r).collect();
    let walls = p
        .iter()
        .map(|q| domain.wall_penetration(q.x, q.y, q.r) / q.r)
        .fold(0.0, f64::max);
    max_pair_overlap(&x, &y, &r).max(walls)
}

/// Contacts per particle.
pub fn coordination(packing: &Packing) -> Vec<usize> {
    let mut z = vec![0usize; packing.particles.len()];
    for &(i, j) in &packing.contacts {
        if let (Some(_), Some(_)) = (z.get(i), z.get(j)) {
            z[i] += 1;
            z[j] += 1;
        }
    }
    z
}

/// Summarise a packing generated from `spec`.
pub fn summarize(spec: &PackingSpec, packing: &Packing) -> PackingSummary {
    let domain = Domain::new(spec);
    let area = domain.area();
    let parts = &packing.particles;
    let n = parts.len();
    let order = largest_first(&spec.aggregates);
    let mut per_class = vec![0usize; spec.aggregates.len()];
    let mut per_class_area = vec![0.0; spec.aggregates.len()];
    let (mut agg_area, mut fill_area, mut aggregates) = (0.0, 0.0, 0);
    for q in parts {
        let a = PI * q.r * q.r;
        match q.kind {
            ParticleKind::Filler => fill_area += a,
            ParticleKind::Aggregate => {
                aggregates += 1;
                agg_area += a;
                let d = 2.0 * q.r;
                let tol = 1e-9 * d;
                if let Some(&c) = order.iter().find(|&&c| {
                    let s = &spec.aggregates[c];
                    d >= s.min_diameter_mm - tol && d <= s.max_diameter_mm + tol
                }) {
                    per_class[c] += 1;
                    per_class_area[c] += a;
                }
            }
        }
    }
    let z = coordination(packing);
    let band = 2.0 * spec.filler_diameter_mm;
    let interior: Vec<usize> = (0..n)
        .filter(|&k| domain.distance_to_boundary(parts[k].x, parts[k].y) >= band)
        .collect();
    let interior_mean = if interior.is_empty() {
        0.0
    } else {
        interior.iter().map(|&k| z[k]).sum::<usize>() as f64 / interior.len() as f64
    };
    let unattached = unattached_segments(&spec.bars, packing);
    let ties_per_plate = (0..packing.plates.len())
        .map(|k| packing.ties.iter().filter(|t| t.0 == k).count())
        .collect();
    PackingSummary {
        length_mm: spec.length_mm,
        depth_mm: spec.depth_mm,
        filler_diameter_mm: spec.filler_diameter_mm,
        contact_gap_factor: spec.contact_gap_factor,
        seed: spec.seed,
        particles: n,
        aggregates,
        fillers: n - aggregates,
        particles_per_class: per_class,
        area_fraction: (agg_area + fill_area) / area,
        target_area_fraction: spec.area_fraction,
        aggregate_area_fraction: agg_area / area,
        filler_area_fraction: fill_area / area,
        area_fraction_per_class: per_class_area.iter().map(|a| a / area).collect(),
        contacts: packing.contacts.len(),
        mean_coordination: if n > 0 {
            2.0 * packing.contacts.len() as f64 / n as f64
        } else {
            0.0
        },
        interior_mean_coordination: interior_mean,
        interior_particles: interior.len(),
        min_contacts: z.iter().copied().min().unwrap_or(0),
        particles_below_3_contacts: z.iter().filter(|&&c| c < 3).count(),
        components: components(n, &packing.contacts),
        max_overlap_ratio: max_overlap_ratio(spec, packing),
        bar_segments: packing.segments.len(),
        joints: packing.joints.len(),
        bar_interfaces: packing.interfaces.len(),
        segments_without_interface: unattached.len(),
        segments_unspanned: unattached.iter().filter(|u| u.spanned_by.is_none()).count(),
        plates: packing.plates.len(),
        plate_ties: packing.ties.len(),
        ties_per_plate,
    }
}

impl fmt::Display for PackingSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "packing {} × {} mm, filler {} mm, seed {}",
            self.length_mm, self.depth_mm, self.filler_diameter_mm, self.seed
        )?;
        writeln!(
            f,
            "  particles      {} = {} aggregates + {} fillers",
            self.particles, self.aggregates, self.fillers
        )?;
        for (k, (c, a)) in self
            .particles_per_class
            .iter()
            .zip(&self.area_fraction_per_class)
            .enumerate()
        {
            writeln!(f, "    class {k}: {c} aggregates, area fraction {a:.3}")?;
        }
        writeln!(
            f,
            "  area fraction  {:.3} (aggregates {:.3}, fillers {:.3}){}",
            self.area_fraction,
            self.aggregate_area_fraction,
            self.filler_area_fraction,
            match self.target_area_fraction {
                Some(t) => format!(", void elimination to {t}"),
                None => String::new(),
            }
        )?;
        writeln!(
            f,
            "  contacts       {} (gap ≤ {:?} R_min), coordination {:.2}, interior {:.2} ({} particles)",
            self.contacts,
            self.contact_gap_factor,
            self.mean_coordination,
            self.interior_mean_coordination,
            self.interior_particles
        )?;
        writeln!(
            f,
            "  min contacts   {} ({} particles below 3), {} connected component(s)",
            self.min_contacts, self.particles_below_3_contacts, self.components
        )?;
        writeln!(
            f,
            "  max overlap    {:.2} % of the smaller radius",
            100.0 * self.max_overlap_ratio
        )?;
        writeln!(
            f,
            "  bars           {} segments, {} joints, {} interfaces, {} segments without interface ({} not spanned by a grain)",
            self.bar_segments,
            self.joints,
            self.bar_interfaces,
            self.segments_without_interface,
            self.segments_unspanned
        )?;
        write!(
            f,
            "  plates         {} plates, {} ties {:?}",
            self.plates, self.plate_ties, self.ties_per_plate
        )
    }
}

//! Reinforcement (paper §3, SPEC §2, §3.3, §4.4): each bar becomes equal rigid segments with
//! joints between consecutive ones, and bar–particle interfaces.
//!
//! **Interfaces.** A particle B interacts with a bar if the bar axis passes within `R_B + φ/2`
//! of its centre [SPEC §3.3: all particles the bar intersects, over its thickness too], and with
//! one segment of that bar only: the one holding the foot of the perpendicular from the centre
//! (`|d_A| ≤ ℓ_A`) [paper: "only one contact is accepted between a given reinforcement bar … and
//! a given particle"]. A centre whose foot falls beyond the bar's ends does not interact.
//! Particles are not removed where the bar passes \[paper\].
//!
//! **Segments without an interface.** Because each particle attaches to one segment only, a
//! segment lying under a large grain whose foot point is in a neighbouring segment gets no
//! interface of its own. It is still held: the joints (SPEC §3.2) tie it to its neighbours with
//! the full axial, transverse and rotational bar stiffness, so the bar stays one beam. The count
//! is reported ([`PackingSummary::segments_without_interface`](super::PackingSummary)), and
//! [`unattached_segments`] tells which grain spans each one.

use super::{BarSegment, BarSpec, Packing, Particle};
use crate::error::PackingError;

/// Number of equal segments of a bar: `max(1, round(length / segment_length))` (SPEC §4.4).
pub fn segment_count(length: f64, segment_length: f64) -> usize {
    ((length / segment_length).round() as usize).max(1)
}

/// Unit axis, length and segment count of a bar.
fn bar_geometry(b: &BarSpec) -> ((f64, f64), f64, usize) {
    let (dx, dy) = (b.x_end_mm - b.x_start_mm, b.y_end_mm - b.y_start_mm);
    let len = dx.hypot(dy);
    (
        (dx / len, dy / len),
        len,
        segment_count(len, b.segment_length_mm),
    )
}

/// Segments of all bars (bar by bar, from start to end) and the joints between consecutive
/// segments of one bar.
pub(crate) fn segments_and_joints(bars: &[BarSpec]) -> (Vec<BarSegment>, Vec<(usize, usize)>) {
    let mut segs = Vec::new();
    let mut joints = Vec::new();
    for (bar, b) in bars.iter().enumerate() {
        let ((ax, ay), len, n) = bar_geometry(b);
        let half = 0.5 * len / n as f64;
        for k in 0..n {
            let s = (2 * k + 1) as f64 * half;
            if k > 0 {
                joints.push((segs.len() - 1, segs.len()));
            }
            segs.push(BarSegment {
                x: b.x_start_mm + s * ax,
                y: b.y_start_mm + s * ay,
                axis_x: ax,
                axis_y: ay,
                half_length: half,
                bar,
            });
        }
    }
    (segs, joints)
}

/// Bar–particle interfaces `(segment, particle)`, sorted. Errors if a bar touches no particle
/// (it would be held by nothing).
pub(crate) fn interfaces(
    bars: &[BarSpec],
    particles: &[Particle],
) -> Result<Vec<(usize, usize)>, PackingError> {
    let mut out = Vec::new();
    let mut first_segment = 0;
    for (bar, b) in bars.iter().enumerate() {
        let ((ax, ay), len, n) = bar_geometry(b);
        let seg_len = len / n as f64;
        let before = out.len();
        for (p, q) in particles.iter().enumerate() {
            let (rx, ry) = (q.x - b.x_start_mm, q.y - b.y_start_mm);
            let along = rx * ax + ry * ay;
            let across = -rx * ay + ry * ax;
            if across.abs() > q.r + 0.5 * b.diameter_mm || !(0.0..=len).contains(&along) {
                continue;
            }
            let k = ((along / seg_len).floor() as usize).min(n - 1);
            out.push((first_segment + k, p));
        }
        if out.len() == before {
            return Err(PackingError::Impossible(format!(
                "reinforcement[{bar}] (from ({}, {}) to ({}, {}) mm) passes through no particle",
                b.x_start_mm, b.y_start_mm, b.x_end_mm, b.y_end_mm
            )));
        }
        first_segment += n;
    }
    out.sort_unstable();
    Ok(out)
}

/// A segment with no interface of its own and the particle (interfaced with the same bar)
/// whose disc, widened by φ/2, covers the segment's centre, if any.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnattachedSegment {
    pub segment: usize,
    pub spanned_by: Option<usize>,
}

/// Segments without an interface (see the module documentation); `bars` gives the diameters.
pub fn unattached_segments(bars: &[BarSpec], packing: &Packing) -> Vec<UnattachedSegment> {
    let n_seg = packing.segments.len();
    let mut count = vec![0usize; n_seg];
    for &(s, _) in &packing.interfaces {
        if s < n_seg {
            count[s] += 1;
        }
    }
    (0..n_seg)
        .filter(|&s| count[s] == 0)
        .map(|s| {
            let seg = &packing.segments[s];
            let phi = bars.get(seg.bar).map_or(0.0, |b| b.diameter_mm);
            let spanned_by = packing
                .interfaces
                .iter()
                .filter(|&&(t, _)| packing.segments.get(t).is_some_and(|o| o.bar == seg.bar))
                .map(|&(_, p)| p)
                .find(|&p| {
                    packing
                        .particles
                        .get(p)
                        .is_some_and(|q| (q.x - seg.x).hypot(q.y - seg.y) <= q.r + 0.5 * phi)
                });
            UnattachedSegment {
                segment: s,
                spanned_by,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::packing::ParticleKind;

    fn bar() -> BarSpec {
        BarSpec {
            x_start_mm: 10.0,
            y_start_mm: 5.0,
            x_end_mm: 30.0,
            y_end_mm: 5.0,
            diameter_mm: 2.0,
            segment_length_mm: 6.0,
        }
    }

    #[test]
    fn equal_segments_cover_the_bar() {
        let (s, j) = segments_and_joints(&[bar()]);
        assert_eq!(s.len(), 3); // round(20 / 6) = 3
        assert_eq!(j, vec![(0, 1), (1, 2)]);
        let h = s[0].half_length;
        assert!((h - 20.0 / 6.0).abs() < 1e-12);
        assert!((s[0].x - h - 10.0).abs() < 1e-12);
        assert!((s[2].x + h - 30.0).abs() < 1e-12);
    }

    #[test]
    fn one_segment_per_particle_and_bar() {
        let p = |x, y, r| Particle {
            x,
            y,
            r,
            kind: ParticleKind::Filler,
        };
        // A grain spanning all three segments, one beside the bar, one beyond its end.
        let parts = [p(20.0, 6.0, 8.0), p(15.0, 9.5, 2.0), p(32.0, 5.0, 2.5)];
        let i = interfaces(&[bar()], &parts).unwrap();
        assert_eq!(i, vec![(1, 0)]);
    }
}

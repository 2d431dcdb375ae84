//! Aggregate insertion (paper §2.2, SPEC §4.1): random sequential insertion of non-overlapping
//! discs, largest class first, diameters uniform in each class, until the class's area fraction
//! is reached or the attempts run out.

use super::geometry::Domain;
use super::grid::DiscSet;
use super::tuning::PackingTuning;
use super::AggregateSpec;
use crate::error::PackingError;
use rand::rngs::ChaCha8Rng;
use rand::RngExt;
use std::f64::consts::PI;

/// What one class reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ClassFill {
    /// Index of the class in `PackingSpec::aggregates`.
    pub class: usize,
    pub count: usize,
    /// Disc area placed, mm².
    pub area: f64,
}

/// Class indices from the largest to the smallest (by maximum, then minimum diameter; ties
/// keep the spec order).
pub(crate) fn largest_first(classes: &[AggregateSpec]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..classes.len()).collect();
    order.sort_by(|&a, &b| {
        let (ca, cb) = (&classes[a], &classes[b]);
        cb.max_diameter_mm
            .total_cmp(&ca.max_diameter_mm)
            .then(cb.min_diameter_mm.total_cmp(&ca.min_diameter_mm))
            .then(a.cmp(&b))
    });
    order
}

/// A diameter drawn uniformly in `[min, max]` (exactly `min` for a single-size class).
fn draw_diameter(c: &AggregateSpec, rng: &mut ChaCha8Rng) -> f64 {
    if c.max_diameter_mm > c.min_diameter_mm {
        rng.random_range(c.min_diameter_mm..c.max_diameter_mm)
    } else {
        c.min_diameter_mm
    }
}

/// Insert every class into `discs` (which must be empty); discs of class `order[0]` come
/// first. Errors when a class stops well short of its target (`tuning.min_class_fill`).
pub(crate) fn insert_aggregates(
    classes: &[AggregateSpec],
    domain: &Domain,
    tuning: &PackingTuning,
    rng: &mut ChaCha8Rng,
    discs: &mut DiscSet,
) -> Result<Vec<ClassFill>, PackingError> {
    let area = domain.area();
    let mut fills = Vec::with_capacity(classes.len());
    for class in largest_first(classes) {
        let c = &classes[class];
        let target = c.area_fraction * area;
        let mut placed = 0.0;
        let mut count = 0;
        let mut fails = 0;
        while placed < target && fails < tuning.aggregate_attempts {
            let r = 0.5 * draw_diameter(c, rng);
            // Validation guarantees 2r < min(length, depth), so both ranges are non-empty.
            let x = rng.random_range(r..domain.length - r);
            let y = rng.random_range(r..domain.depth - r);
            if domain.fits(x, y, r, 0.0) && discs.is_free(x, y, r, 0.0) {
                discs.push(x, y, r);
                placed += PI * r * r;
                count += 1;
                fails = 0;
            } else {
                fails += 1;
            }
        }
        if placed < tuning.min_class_fill * target {
            return Err(PackingError::Impossible(format!(
                "packing.aggregate[{class}] ({:.3}–{:.3} mm, area_fraction = {}): only {:.4} of the \
                 specimen area could be filled after {} consecutive failed insertion attempts; \
                 lower area_fraction or the diameters of this or the larger classes",
                c.min_diameter_mm,
                c.max_diameter_mm,
                c.area_fraction,
                placed / area,
                tuning.aggregate_attempts
            )));
        }
        fills.push(ClassFill {
            class,
            count,
            area: placed,
        });
    }
    Ok(fills)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_sorted_largest_first() {
        let c = |lo, hi| AggregateSpec {
            min_diameter_mm: lo,
            max_diameter_mm: hi,
            area_fraction: 0.1,
        };
        assert_eq!(
            largest_first(&[c(4.0, 8.0), c(10.0, 12.0), c(2.0, 8.0)]),
            vec![1, 0, 2]
        );
    }
}

//! Void elimination, placement stage (paper §2.2 "insertion of smaller particles in order to fill
//! the empty space", SPEC §4.2): filler discs of a placement radius `ρ`, each at the lowest
//! feasible position tangent to two discs, to a disc and a face, or to two faces.
//!
//! Candidate positions live in a heap ordered by height; a cell grid answers the overlap
//! checks. Each placed disc adds its own tangent candidates, so the fill is O(N log N).

use super::geometry::{circle_intersections, Domain};
use super::grid::DiscSet;
use rand::rngs::ChaCha8Rng;
use rand::RngExt;
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// A feasible centre with its ordering key (height plus a seeded jitter).
#[derive(Debug, Clone, Copy)]
struct Candidate {
    key: f64,
    x: f64,
    y: f64,
}

impl PartialEq for Candidate {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Candidate {}
impl PartialOrd for Candidate {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Candidate {
    /// Lowest key first, then leftmost: a total order, so the fill never depends on ties.
    fn cmp(&self, other: &Self) -> Ordering {
        self.key
            .total_cmp(&other.key)
            .then(self.x.total_cmp(&other.x))
            .then(self.y.total_cmp(&other.y))
    }
}

/// Settings of one fill.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FillParams {
    /// Placement radius ρ.
    pub rho: f64,
    /// Ordering jitter, as a fraction of ρ.
    pub jitter: f64,
    /// Stop after this many fillers (a safety cap; the fill normally ends when the heap does).
    pub max_count: usize,
}

/// State of the fill: the discs, the heap, a scratch buffer.
struct Filler<'a> {
    domain: &'a Domain,
    discs: &'a mut DiscSet,
    heap: BinaryHeap<Reverse<Candidate>>,
    buf: Vec<(f64, f64)>,
    p: FillParams,
    /// Absolute tolerance of the tangency checks (round-off of the intersections).
    tol: f64,
}

impl Filler<'_> {
    /// Push a candidate if it is feasible now (it is re-checked when popped).
    fn offer(&mut self, x: f64, y: f64, rng: &mut ChaCha8Rng) {
        let rho = self.p.rho;
        if self.domain.fits(x, y, rho, self.tol) && self.discs.is_free(x, y, rho, self.tol) {
            let key = if self.p.jitter > 0.0 {
                let u: f64 = rng.random();
                y + self.p.jitter * rho * u
            } else {
                y
            };
            self.heap.push(Reverse(Candidate { key, x, y }));
        }
    }

    /// Candidates tangent to disc `k` and to a face or to each disc near it.
    fn offer_around(&mut self, k: usize, rng: &mut ChaCha8Rng) {
        let rho = self.p.rho;
        let (xk, yk) = (self.discs.x[k], self.discs.y[k]);
        let s = self.discs.r[k] + rho;
        let mut buf = std::mem::take(&mut self.buf);
        buf.clear();
        self.domain.tangent_points(xk, yk, s, rho, &mut buf);
        let reach = s + rho + self.discs.grid.r_max();
        let discs = &*self.discs;
        discs.grid.for_each_near(xk, yk, reach, |m| {
            if m == k {
                return;
            }
            let sm = discs.r[m] + rho;
            let (dx, dy) = (discs.x[m] - xk, discs.y[m] - yk);
            if dx * dx + dy * dy <= (s + sm) * (s + sm) {
                circle_intersections((xk, yk, s), (discs.x[m], discs.y[m], sm), &mut buf);
            }
        });
        for &(x, y) in &buf {
            self.offer(x, y, rng);
        }
        self.buf = buf;
    }
}

/// A feasible position on the bottom face at a seeded random x (a few tries).
fn seed_point(f: &Filler<'_>, rng: &mut ChaCha8Rng) -> Option<(f64, f64)> {
    let rho = f.p.rho;
    if f.domain.length <= 2.0 * rho {
        return None;
    }
    (0..64)
        .map(|_| rng.random_range(rho..f.domain.length - rho))
        .find(|&x| f.domain.fits(x, rho, rho, f.tol) && f.discs.is_free(x, rho, rho, f.tol))
        .map(|x| (x, rho))
}

/// Fill the free space of `discs` (aggregates, possibly nothing) with discs of radius `p.rho`,
/// appended to `discs`. The first filler goes on the bottom face at a seeded random x, so that
/// even a filler-only fill depends on the seed. Returns the number placed.
pub(crate) fn tangent_fill(
    domain: &Domain,
    discs: &mut DiscSet,
    p: FillParams,
    rng: &mut ChaCha8Rng,
) -> usize {
    let rho = p.rho;
    let existing = discs.len();
    let mut f = Filler {
        domain,
        discs,
        heap: BinaryHeap::new(),
        buf: Vec::new(),
        p,
        tol: 1e-7 * rho,
    };
    if let Some((x, y)) = seed_point(&f, rng) {
        // Placed first: every position on the bottom face is equally low, and this seeded
        // choice sets where the first row starts (a filler-only fill is otherwise the same
        // for every seed).
        f.heap.push(Reverse(Candidate {
            key: f64::NEG_INFINITY,
            x,
            y,
        }));
    } else if existing == 0 {
        for (x, y) in domain.corner_points(rho) {
            f.offer(x, y, rng);
        }
    }
    for k in 0..existing {
        f.offer_around(k, rng);
    }
    let mut placed = 0;
    while let Some(Reverse(c)) = f.heap.pop() {
        if placed >= p.max_count {
            break;
        }
        if !f.discs.is_free(c.x, c.y, rho, f.tol) {
            continue;
        }
        let k = f.discs.push(c.x, c.y, rho);
        placed += 1;
        f.offer_around(k, rng);
    }
    placed
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn filler_only_fill_is_dense_and_overlap_free() {
        let domain = Domain {
            length: 60.0,
            depth: 40.0,
            notch: None,
        };
        let mut discs = DiscSet::new(60.0, 40.0, 2.0, 0);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let p = FillParams {
            rho: 1.0,
            jitter: 0.02,
            max_count: usize::MAX,
        };
        let n = tangent_fill(&domain, &mut discs, p, &mut rng);
        let phi = n as f64 * std::f64::consts::PI / 2400.0;
        // Hexagonal packing is 0.9069; walls cost a little.
        assert!(phi > 0.84 && phi < 0.907, "phi = {phi}");
        for i in 0..n {
            assert!(domain.fits(discs.x[i], discs.y[i], 1.0, 1e-6));
            for j in 0..i {
                let d = (discs.x[i] - discs.x[j]).hypot(discs.y[i] - discs.y[j]);
                assert!(d > 2.0 - 1e-6, "{i} {j} {d}");
            }
        }
    }
}

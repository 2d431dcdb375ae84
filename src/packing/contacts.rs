//! The contact network (SPEC §4.3): Delaunay neighbours of the centres whose gap
//! `g = L − R_A − R_B` is at most `contact_gap_factor · R_min`, then the clean-up rules:
//!
//! 1. **Slivers and occluded edges.** An edge is not a contact if the disc of the vertex
//!    opposite to it (in one of its two triangles) crosses the segment between the two centres:
//!    the pair is then separated by a third particle. Along the free boundary these are the
//!    long, flat sliver triangles between particles lying on a face; in the interior the rule
//!    stands in for the power (Laguerre) diagram, which would not join two small discs across a
//!    large one. Three mutually touching discs never trigger it (the distance from the third
//!    centre to the segment is `√(R² + 2Rr) > R`). Edges crossing the notch are dropped too.
//! 2. **Rattlers.** Fillers with fewer than `min_contacts` contacts are removed, repeatedly.
//! 3. **Aggregates** (never removed) with fewer than `min_contacts` get their smallest-gap
//!    Delaunay edges (unoccluded ones first).
//! 4. **One connected graph.** Islands made only of fillers are removed; islands holding an
//!    aggregate are joined to the rest by their smallest-gap Delaunay edges (Kruskal order).
//!
//! Removing particles changes the triangulation, so the stages run again on the remaining
//! centres until nothing more is removed (two rounds in practice: taking a vertex out of a
//! Delaunay triangulation only adds edges among its former neighbours).

use super::geometry::Domain;
use super::triangulation::{delaunay_edges, DelaunayEdge, NO_VERTEX};
use crate::error::PackingError;

/// Rounds of "triangulate, clean up" before the last result is taken as it is.
const MAX_ROUNDS: usize = 10;

/// Input discs and rule parameters.
pub(crate) struct ContactInput<'a> {
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub r: &'a [f64],
    /// Aggregates are never removed.
    pub is_aggregate: &'a [bool],
    pub gap_factor: f64,
    pub min_contacts: usize,
}

/// The kept particles (indices into the input, increasing) and the contacts between them in
/// the numbering of `kept`, sorted, `i < j`.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Network {
    pub kept: Vec<usize>,
    pub contacts: Vec<(usize, usize)>,
    /// Fillers removed as rattlers (fewer than `min_contacts`).
    pub removed_rattlers: usize,
    /// Fillers removed as disconnected islands.
    pub removed_islands: usize,
    /// Contacts added to aggregates with too few (rule 3).
    pub aggregate_top_ups: usize,
    /// Contacts added to join islands holding aggregates (rule 4).
    pub bridges: usize,
    pub rounds: usize,
}

/// An edge with its gap and whether it may be a contact at all.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    i: usize,
    j: usize,
    gap: f64,
    /// Separated by a third disc or by the notch.
    blocked: bool,
}

/// Distance from `(px, py)` to the segment from `a` to `b`.
fn segment_distance((px, py): (f64, f64), (ax, ay): (f64, f64), (bx, by): (f64, f64)) -> f64 {
    let (dx, dy) = (bx - ax, by - ay);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((px - ax) * dx + (py - ay) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (px - ax - t * dx).hypot(py - ay - t * dy)
}

/// Rule 1 for one edge.
fn is_blocked(e: &DelaunayEdge, x: &[f64], y: &[f64], r: &[f64], domain: &Domain) -> bool {
    let (i, j) = (e.i as usize, e.j as usize);
    let (a, b) = ((x[i], y[i]), (x[j], y[j]));
    if domain.notch.is_some_and(|n| n.crosses_segment(a, b)) {
        return true;
    }
    e.opposite.iter().any(|&k| {
        k != NO_VERTEX && {
            let k = k as usize;
            segment_distance((x[k], y[k]), a, b) < r[k]
        }
    })
}

/// Union–find with path halving; the root of a set is its smallest member.
struct Components(Vec<usize>);

impl Components {
    fn new(n: usize) -> Self {
        Components((0..n).collect())
    }
    fn find(&mut self, mut a: usize) -> usize {
        while self.0[a] != a {
            self.0[a] = self.0[self.0[a]];
            a = self.0[a];
        }
        a
    }
    fn union(&mut self, a: usize, b: usize) -> bool {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return false;
        }
        let (lo, hi) = (ra.min(rb), ra.max(rb));
        self.0[hi] = lo;
        true
    }
}

/// One round on the current discs: returns the contact flags per candidate and the fillers
/// to remove (empty when the round is final).
struct Round {
    cands: Vec<Candidate>,
    contact: Vec<bool>,
    remove: Vec<bool>,
    rattlers: usize,
    islands: usize,
    top_ups: usize,
    bridges: usize,
}

fn one_round(
    x: &[f64],
    y: &[f64],
    r: &[f64],
    is_agg: &[bool],
    input: &ContactInput<'_>,
    domain: &Domain,
) -> Result<Round, PackingError> {
    let n = x.len();
    let cands: Vec<Candidate> = delaunay_edges(x, y)?
        .iter()
        .map(|e| {
            let (i, j) = (e.i as usize, e.j as usize);
            let gap = (x[j] - x[i]).hypot(y[j] - y[i]) - r[i] - r[j];
            Candidate {
                i,
                j,
                gap,
                blocked: is_blocked(e, x, y, r, domain),
            }
        })
        .collect();
    let mut contact: Vec<bool> = cands
        .iter()
        .map(|c| !c.blocked && c.gap <= input.gap_factor * r[c.i].min(r[c.j]))
        .collect();
    // Adjacency (candidate indices per particle), CSR.
    let mut start = vec![0usize; n + 1];
    for c in &cands {
        start[c.i + 1] += 1;
        start[c.j + 1] += 1;
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut adj = vec![0usize; start[n]];
    for (e, c) in cands.iter().enumerate() {
        adj[fill[c.i]] = e;
        fill[c.i] += 1;
        adj[fill[c.j]] = e;
        fill[c.j] += 1;
    }
    let mut degree = vec![0usize; n];
    for (e, c) in cands.iter().enumerate() {
        if contact[e] {
            degree[c.i] += 1;
            degree[c.j] += 1;
        }
    }
    // Rule 2: rattlers, repeatedly (a work list in increasing index order).
    let mut remove = vec![false; n];
    let mut stack: Vec<usize> = (0..n)
        .rev()
        .filter(|&k| !is_agg[k] && degree[k] < input.min_contacts)
        .collect();
    let mut rattlers = 0;
    while let Some(k) = stack.pop() {
        if remove[k] {
            continue;
        }
        remove[k] = true;
        rattlers += 1;
        for &e in &adj[start[k]..start[k + 1]] {
            if !contact[e] {
                continue;
            }
            contact[e] = false;
            let c = &cands[e];
            let other = if c.i == k { c.j } else { c.i };
            degree[k] -= 1;
            degree[other] -= 1;
            if !is_agg[other] && !remove[other] && degree[other] < input.min_contacts {
                stack.push(other);
            }
        }
    }
    if rattlers > 0 {
        return Ok(Round {
            cands,
            contact,
            remove,
            rattlers,
            islands: 0,
            top_ups: 0,
            bridges: 0,
        });
    }
    // Rule 3: aggregates with too few contacts take their smallest-gap edges.
    let mut top_ups = 0;
    for k in (0..n).filter(|&k| is_agg[k]) {
        if degree[k] >= input.min_contacts {
            continue;
        }
        let mut extra: Vec<usize> = adj[start[k]..start[k + 1]]
            .iter()
            .copied()
            .filter(|&e| !contact[e])
            .collect();
        extra.sort_by(|&a, &b| {
            let (ca, cb) = (&cands[a], &cands[b]);
            ca.blocked
                .cmp(&cb.blocked)
                .then(ca.gap.total_cmp(&cb.gap))
                .then(a.cmp(&b))
        });
        for e in extra {
            if degree[k] >= input.min_contacts {
                break;
            }
            contact[e] = true;
            degree[cands[e].i] += 1;
            degree[cands[e].j] += 1;
            top_ups += 1;
        }
    }
    // Rule 4: connectivity.
    let mut comps = Components::new(n);
    for (e, c) in cands.iter().enumerate() {
        if contact[e] {
            comps.union(c.i, c.j);
        }
    }
    let mut size = vec![0usize; n];
    let mut has_agg = vec![false; n];
    for (k, &agg) in is_agg.iter().enumerate() {
        let root = comps.find(k);
        size[root] += 1;
        has_agg[root] |= agg;
    }
    // Main component: the largest (smallest root on ties).
    let main = (0..n)
        .filter(|&k| size[k] > 0)
        .max_by(|&a, &b| size[a].cmp(&size[b]).then(b.cmp(&a)))
        .unwrap_or(0);
    let mut islands = 0;
    for (k, flag) in remove.iter_mut().enumerate() {
        let root = comps.find(k);
        if root != main && !has_agg[root] {
            *flag = true;
            islands += 1;
        }
    }
    if islands > 0 {
        return Ok(Round {
            cands,
            contact,
            remove,
            rattlers: 0,
            islands,
            top_ups,
            bridges: 0,
        });
    }
    let mut bridges = 0;
    let mut order: Vec<usize> = (0..cands.len()).filter(|&e| !contact[e]).collect();
    order.sort_by(|&a, &b| {
        let (ca, cb) = (&cands[a], &cands[b]);
        ca.blocked
            .cmp(&cb.blocked)
            .then(ca.gap.total_cmp(&cb.gap))
            .then(a.cmp(&b))
    });
    for e in order {
        if comps.union(cands[e].i, cands[e].j) {
            contact[e] = true;
            bridges += 1;
        }
    }
    Ok(Round {
        cands,
        contact,
        remove,
        rattlers: 0,
        islands: 0,
        top_ups,
        bridges,
    })
}

/// Build the network; see the module documentation for the rules.
pub(crate) fn build_network(
    input: &ContactInput<'_>,
    domain: &Domain,
) -> Result<Network, PackingError> {
    let mut kept: Vec<usize> = (0..input.x.len()).collect();
    let mut net = Network::default();
    loop {
        net.rounds += 1;
        let x: Vec<f64> = kept.iter().map(|&k| input.x[k]).collect();
        let y: Vec<f64> = kept.iter().map(|&k| input.y[k]).collect();
        let r: Vec<f64> = kept.iter().map(|&k| input.r[k]).collect();
        let agg: Vec<bool> = kept.iter().map(|&k| input.is_aggregate[k]).collect();
        if kept.len() < 3 {
            return Err(PackingError::Impossible(format!(
                "contact network: only {} particles left after removing those with fewer than \
                 {} contacts; the specimen is too small for its filler_diameter_mm, or \
                 contact_gap_factor = {} too small",
                kept.len(),
                input.min_contacts,
                input.gap_factor
            )));
        }
        let round = one_round(&x, &y, &r, &agg, input, domain)?;
        net.removed_rattlers += round.rattlers;
        net.removed_islands += round.islands;
        let removing = round.remove.iter().any(|&b| b);
        if !removing || net.rounds >= MAX_ROUNDS {
            // Final: renumber the surviving particles and their contacts.
            let mut new_index = vec![usize::MAX; kept.len()];
            let mut survivors = Vec::with_capacity(kept.len());
            for (local, &orig) in kept.iter().enumerate() {
                if !round.remove[local] {
                    new_index[local] = survivors.len();
                    survivors.push(orig);
                }
            }
            let mut contacts: Vec<(usize, usize)> = round
                .cands
                .iter()
                .zip(&round.contact)
                .filter(|(c, &on)| on && !round.remove[c.i] && !round.remove[c.j])
                .map(|(c, _)| {
                    let (a, b) = (new_index[c.i], new_index[c.j]);
                    (a.min(b), a.max(b))
                })
                .collect();
            contacts.sort_unstable();
            net.kept = survivors;
            net.contacts = contacts;
            net.aggregate_top_ups = round.top_ups;
            net.bridges = round.bridges;
            return Ok(net);
        }
        kept = kept
            .iter()
            .enumerate()
            .filter(|(local, _)| !round.remove[*local])
            .map(|(_, &orig)| orig)
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_to_segment() {
        assert!((segment_distance((0.5, 1.0), (0.0, 0.0), (1.0, 0.0)) - 1.0).abs() < 1e-15);
        assert!((segment_distance((2.0, 0.0), (0.0, 0.0), (1.0, 0.0)) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn touching_triple_is_not_blocked() {
        let domain = Domain {
            length: 100.0,
            depth: 100.0,
            notch: None,
        };
        // Two aggregates (R = 6) touching, a filler (r = 2) in their cusp.
        let h = (64.0f64 - 36.0).sqrt();
        let x = [50.0, 62.0, 56.0];
        let y = [50.0, 50.0, 50.0 + h];
        let r = [6.0, 6.0, 2.0];
        let e = DelaunayEdge {
            i: 0,
            j: 1,
            opposite: [2, NO_VERTEX],
        };
        assert!(!is_blocked(&e, &x, &y, &r, &domain));
        // A filler sitting between two fillers blocks them.
        let x = [0.0 + 10.0, 8.0 + 10.0, 4.0 + 10.0];
        let y = [10.0, 10.0, 10.5];
        let r = [2.0, 2.0, 2.0];
        assert!(is_blocked(&e, &x, &y, &r, &domain));
    }
}

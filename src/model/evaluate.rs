//! Evaluation of every interaction at a displacement state: internal forces, stored energy,
//! status counts.

use super::{Model, FIXED};
use rayon::prelude::*;

/// Below this many interactions the law updates stay serial (the threads cost more than they
/// save).
const PARALLEL_MIN_INTERACTIONS: usize = 1000;

/// Buffers of the parallel law pass, kept by the model between evaluations: every
/// interaction's six generalized forces and its totals, and for every equation the force slots
/// that act on it in interaction order (a CSR list: `from[start[e]..start[e + 1]]`).
#[derive(Debug, Clone, Default)]
pub(crate) struct Parallel {
    forces: Vec<f64>,
    totals: Vec<(f64, bool, bool, f64)>,
    start: Vec<usize>,
    from: Vec<u32>,
}

impl Parallel {
    fn new(interactions: &[crate::interaction::Interaction], dofs: &super::Dofs, n: usize) -> Self {
        let mut count = vec![0usize; n + 1];
        let eqs = |i: &crate::interaction::Interaction| {
            let (ea, eb) = (dofs.eq[i.a], dofs.eq[i.b]);
            [ea[0], ea[1], ea[2], eb[0], eb[1], eb[2]]
        };
        for i in interactions {
            for e in eqs(i) {
                if e != FIXED {
                    count[e + 1] += 1;
                }
            }
        }
        for e in 0..n {
            count[e + 1] += count[e];
        }
        let start = count.clone();
        let mut from = vec![0u32; start[n]];
        for (k, i) in interactions.iter().enumerate() {
            for (j, e) in eqs(i).into_iter().enumerate() {
                if e != FIXED {
                    from[count[e]] = (6 * k + j) as u32;
                    count[e] += 1;
                }
            }
        }
        Parallel {
            forces: vec![0.0; 6 * interactions.len()],
            totals: vec![(0.0, false, false, 0.0); interactions.len()],
            start,
            from,
        }
    }

    fn stale(&self, interactions: usize, n: usize) -> bool {
        self.totals.len() != interactions || self.start.len() != n + 1
    }
}

/// Totals of one evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Evaluation {
    /// Elastic energy stored in all interactions (N·mm).
    pub stored: f64,
    /// Interactions whose damage grew in this evaluation.
    pub damaging: usize,
    /// Interactions whose friction or plastic slip changed.
    pub slipping: usize,
    /// Largest growth of an interaction's damage over its committed value (0 when none grew).
    pub damage_growth: f64,
}

impl Model {
    /// Whether the last evaluation, with totals `ev`, left the elastic range in a way that
    /// bounds a path's first step: some damage grew, or an interaction slipped or yielded — but
    /// not a frictional platen tie, whose limit `μ_p |F_n|` grows with the load as its shear
    /// does (along a proportional path from rest it slips from λ = 0⁺ or never; counted, the
    /// first step would have size 0).
    pub fn leaves_elastic(&self, ev: &Evaluation) -> bool {
        ev.damaging > 0
            || (ev.slipping > 0
                && self.interactions.iter().any(|i| {
                    i.response.status.slipping
                        && !matches!(i.law, crate::law::Law::PlatenFriction(_))
                }))
    }

    /// Evaluate every interaction at `u` (over the equations) from the converged history, with
    /// the step's damage lock when `lock`; writes the internal force vector into `f_int`.
    ///
    /// With `threads > 1` the laws are updated in parallel chunks; the forces are then summed
    /// in interaction order on one thread, so `f_int` and the totals are the same bit for bit.
    pub fn evaluate(&mut self, u: &[f64], lock: bool, f_int: &mut [f64]) -> Evaluation {
        let Model {
            interactions,
            dofs,
            prescribed,
            threads,
            hold_flicker,
            parallel_out,
            body_u,
            body_f,
            ..
        } = self;
        let hold_flicker = *hold_flicker;
        // every body's displacement once (fixed DOFs at their prescribed values): each
        // interaction then reads two entries instead of looking up six equations
        body_u.resize(dofs.eq.len(), [0.0; 3]);
        for ((ub, e), p) in body_u.iter_mut().zip(&dofs.eq).zip(prescribed.iter()) {
            for k in 0..3 {
                ub[k] = if e[k] == FIXED { p[k] } else { u[e[k]] };
            }
        }
        let body_u = &*body_u;
        let update = |i: &mut crate::interaction::Interaction| {
            let (da, db) = (body_u[i.a], body_u[i.b]);
            let d = [da[0], da[1], da[2], db[0], db[1], db[2]];
            i.evaluate(&d, lock, hold_flicker);
        };
        let mut ev = Evaluation::default();
        f_int.fill(0.0);
        if *threads > 1 && interactions.len() >= PARALLEL_MIN_INTERACTIONS {
            // the laws in parallel chunks, each interaction's forces into its six slots of a
            // buffer kept by the model; then every equation gathers its contributions in
            // interaction order (the order of the serial scatter below, so the sums are the
            // same bit for bit), the equations again in parallel chunks
            let p = parallel_out;
            if p.stale(interactions.len(), f_int.len()) {
                *p = Parallel::new(interactions, dofs, f_int.len());
            }
            let chunk = interactions.len().div_ceil(*threads);
            interactions
                .par_chunks_mut(chunk)
                .zip(p.forces.par_chunks_mut(6 * chunk))
                .zip(p.totals.par_chunks_mut(chunk))
                .for_each(|((c, f), t)| {
                    for ((i, fi), ti) in c.iter_mut().zip(f.chunks_exact_mut(6)).zip(t.iter_mut()) {
                        update(i);
                        fi.copy_from_slice(&i.forces());
                        let r = &i.response;
                        *ti = (
                            r.stored,
                            r.status.damaging,
                            r.status.slipping,
                            i.trial.damage - i.committed.damage,
                        );
                    }
                });
            let eq_chunk = f_int.len().div_ceil(*threads).max(1);
            let (forces, start, from) = (&p.forces, &p.start, &p.from);
            f_int
                .par_chunks_mut(eq_chunk)
                .enumerate()
                .for_each(|(c, fc)| {
                    for (j, fe) in fc.iter_mut().enumerate() {
                        let e = c * eq_chunk + j;
                        for &slot in &from[start[e]..start[e + 1]] {
                            *fe += forces[slot as usize];
                        }
                    }
                });
            for &(stored, damaging, slipping, growth) in &p.totals {
                ev.stored += stored;
                ev.damaging += damaging as usize;
                ev.slipping += slipping as usize;
                ev.damage_growth = ev.damage_growth.max(growth);
            }
        } else {
            // one pass: each interaction is updated and its forces summed per body while it is
            // in cache; then every body's sums go to its equations (each equation belongs to
            // one body DOF, so its contributions are added in interaction order, as in the
            // parallel gather)
            body_f.clear();
            body_f.resize(dofs.eq.len(), [0.0; 3]);
            for i in interactions.iter_mut() {
                update(i);
                let r = &i.response;
                ev.stored += r.stored;
                ev.damaging += r.status.damaging as usize;
                ev.slipping += r.status.slipping as usize;
                ev.damage_growth = ev.damage_growth.max(i.trial.damage - i.committed.damage);
                let f = i.forces();
                let fa = &mut body_f[i.a];
                for k in 0..3 {
                    fa[k] += f[k];
                }
                let fb = &mut body_f[i.b];
                for k in 0..3 {
                    fb[k] += f[k + 3];
                }
            }
            for (e, bf) in dofs.eq.iter().zip(body_f.iter()) {
                for k in 0..3 {
                    if e[k] != FIXED {
                        f_int[e[k]] = bf[k];
                    }
                }
            }
        }
        ev
    }

    /// Forget every interaction's flicker record (the start of an attempt).
    pub fn reset_flicker(&mut self) {
        self.interactions.iter_mut().for_each(|i| i.reset_flicker());
    }

    /// End every flicker hold of the current attempt (the flicker counts stay).
    pub fn release_holds(&mut self) {
        self.interactions.iter_mut().for_each(|i| i.held = 0.0);
    }

    /// Interactions whose damage is held after flickering in the current attempt.
    pub fn held(&self) -> usize {
        self.interactions.iter().filter(|i| i.held > 0.0).count()
    }

    /// Commit every interaction's trial state.
    pub fn commit(&mut self) {
        self.interactions.iter_mut().for_each(|i| i.commit());
    }

    /// Roll every interaction back to its converged state.
    pub fn rollback(&mut self) {
        self.interactions.iter_mut().for_each(|i| i.rollback());
    }

    /// Energy dissipated by all interactions in their committed states (N·mm), split into
    /// damage, friction and plastic (steel and bond) work.
    pub fn dissipated(&self) -> [f64; 3] {
        let mut d = [0.0; 3];
        for i in &self.interactions {
            let h = &i.committed;
            d[0] += h.dissipated_damage;
            d[1] += h.dissipated_friction;
            d[2] += h.dissipated_plastic;
        }
        d
    }
}

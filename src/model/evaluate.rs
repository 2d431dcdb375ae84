//! Evaluation of every interaction at a displacement state: internal forces, stored energy,
//! status counts.

use super::{Model, FIXED};
use rayon::prelude::*;

/// Below this many interactions the law updates stay serial (the threads cost more than they
/// save).
const PARALLEL_MIN_INTERACTIONS: usize = 1000;

/// Totals of one evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Evaluation {
    /// Elastic energy stored in all interactions (N·mm).
    pub stored: f64,
    /// Interactions whose damage grew in this evaluation.
    pub damaging: usize,
    /// Interactions whose friction or plastic slip changed.
    pub slipping: usize,
}

impl Model {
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
            ..
        } = self;
        let hold_flicker = *hold_flicker;
        let update = |i: &mut crate::interaction::Interaction| {
            let (ea, eb) = (dofs.eq[i.a], dofs.eq[i.b]);
            let (pa, pb) = (prescribed[i.a], prescribed[i.b]);
            let mut d = [0.0; 6];
            for k in 0..3 {
                d[k] = if ea[k] == FIXED { pa[k] } else { u[ea[k]] };
                d[k + 3] = if eb[k] == FIXED { pb[k] } else { u[eb[k]] };
            }
            i.evaluate(&d, lock, hold_flicker);
        };
        let mut ev = Evaluation::default();
        f_int.fill(0.0);
        let mut add = |f: &[f64; 6], eqs: &[usize; 6], r: (f64, bool, bool)| {
            ev.stored += r.0;
            ev.damaging += r.1 as usize;
            ev.slipping += r.2 as usize;
            for k in 0..6 {
                if eqs[k] != FIXED {
                    f_int[eqs[k]] += f[k];
                }
            }
        };
        let eqs_of = |i: &crate::interaction::Interaction| {
            let (ea, eb) = (dofs.eq[i.a], dofs.eq[i.b]);
            [ea[0], ea[1], ea[2], eb[0], eb[1], eb[2]]
        };
        if *threads > 1 && interactions.len() >= PARALLEL_MIN_INTERACTIONS {
            // the parallel pass leaves each interaction's forces, equations and totals in a
            // compact buffer, which the serial sum reads in interaction order
            let chunk = interactions.len().div_ceil(*threads);
            let mut out = vec![([0.0; 6], [0usize; 6], (0.0, false, false)); interactions.len()];
            interactions
                .par_chunks_mut(chunk)
                .zip(out.par_chunks_mut(chunk))
                .for_each(|(c, o)| {
                    for (i, slot) in c.iter_mut().zip(o.iter_mut()) {
                        update(i);
                        let r = &i.response;
                        *slot = (
                            i.forces(),
                            eqs_of(i),
                            (r.stored, r.status.damaging, r.status.slipping),
                        );
                    }
                });
            for (f, eqs, r) in &out {
                add(f, eqs, *r);
            }
        } else {
            // one pass: each interaction is updated and summed while it is in cache
            for i in interactions.iter_mut() {
                update(i);
                let r = &i.response;
                let totals = (r.stored, r.status.damaging, r.status.slipping);
                add(&i.forces(), &eqs_of(i), totals);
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

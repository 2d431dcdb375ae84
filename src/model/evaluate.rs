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
            ..
        } = self;
        let update = |i: &mut crate::interaction::Interaction| {
            let (ea, eb) = (dofs.eq[i.a], dofs.eq[i.b]);
            let (pa, pb) = (prescribed[i.a], prescribed[i.b]);
            let mut d = [0.0; 6];
            for k in 0..3 {
                d[k] = if ea[k] == FIXED { pa[k] } else { u[ea[k]] };
                d[k + 3] = if eb[k] == FIXED { pb[k] } else { u[eb[k]] };
            }
            i.evaluate(&d, lock);
        };
        if *threads > 1 && interactions.len() >= PARALLEL_MIN_INTERACTIONS {
            let chunk = interactions.len().div_ceil(*threads);
            interactions
                .par_chunks_mut(chunk)
                .for_each(|c| c.iter_mut().for_each(update));
        } else {
            interactions.iter_mut().for_each(update);
        }
        f_int.fill(0.0);
        let mut ev = Evaluation::default();
        for i in interactions.iter() {
            let r = &i.response;
            ev.stored += r.stored;
            ev.damaging += r.status.damaging as usize;
            ev.slipping += r.status.slipping as usize;
            let (ea, eb) = (dofs.eq[i.a], dofs.eq[i.b]);
            let f = i.forces();
            for k in 0..3 {
                if ea[k] != FIXED {
                    f_int[ea[k]] += f[k];
                }
                if eb[k] != FIXED {
                    f_int[eb[k]] += f[k + 3];
                }
            }
        }
        ev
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

//! A checkpoint of the path follower between two steps: everything the next step reads, so
//! that a run continued from it ([`super::resume`]) follows the path of the uninterrupted run bit
//! for bit.
//!
//! What is kept: the state of every interaction ([`InteractionState`]: committed and trial
//! histories, the step's damage lock and flicker record), the current iterate and the solver's
//! work vectors, the per-interaction stiffnesses of the last factor, the step control and
//! switching state of the loop ([`Walk`]), the energy audit, the records so far and the counters
//! of [`Timings`]. What is not kept: the factor itself. Every step refactors the secant of its
//! committed state before its first iteration (`iteration.rs`: the factor of step `k` is never
//! used by step `k + 1`), so the continued run factors exactly the matrix the uninterrupted run
//! factored; the elastic response to the reference load and the first-damage load of the run's
//! start are recomputed from the virgin model as the uninterrupted run computed them.

use super::{Audit, State, Timings};
use crate::error::SolverError;
use crate::implicit::constraint::ControlKind;
use crate::interaction::InteractionState;
use crate::record::StepRecord;
use serde::{Deserialize, Serialize};

/// The loop's state between two steps (the locals of [`super::run`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct Walk {
    /// Control of the next step.
    pub current: ControlKind,
    /// Size of the next step in its control quantity.
    pub dtau: f64,
    /// The next step is the run's first (elastic) step.
    pub first: bool,
    pub records: Vec<StepRecord>,
    /// External work so far (N·mm).
    pub w_ext: f64,
    pub audit: Audit,
    /// Energy taken by the damping of the dynamic jumps so far (N·mm).
    pub damped: f64,
    /// (load, deflection, dissipation) after each accepted step since the last jump.
    pub history: Vec<(f64, f64, f64)>,
    /// Deflection, CMOD, dissipation and local opening increments of the last step.
    pub last_incr: [f64; 4],
    pub hysteresis: bool,
    pub rising: usize,
    pub back_to_base: usize,
    pub deflection_peak: f64,
    pub last_control: Option<(ControlKind, bool, f64)>,
    pub n_target: f64,
    pub after_last_resort: bool,
}

/// The solver state carried between steps, besides the model's interactions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Carried {
    u: Vec<f64>,
    f_int: Vec<f64>,
    r: Vec<f64>,
    h: Vec<f64>,
    du_i: Vec<f64>,
    du_ii: Vec<f64>,
    du_t: Vec<f64>,
    factored: Vec<[f64; 3]>,
    factored_at: Option<usize>,
    lam: f64,
    peak: f64,
    monotone_cmod: bool,
    localize_misses: usize,
    settle_first: bool,
    last_resort: bool,
    factorizations: usize,
    lu_fallbacks: usize,
}

/// A run's state before step [`PathCheckpoint::next_step`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathCheckpoint {
    /// The step the continued run takes first.
    pub next_step: usize,
    /// Seconds per phase and attempt counters of the run so far.
    pub timings: Timings,
    interactions: Vec<InteractionState>,
    carried: Carried,
    walk: Walk,
}

impl PathCheckpoint {
    /// The state of `st` and the loop's `walk` before step `next_step`.
    pub(super) fn capture(st: &State, next_step: usize, walk: Walk) -> PathCheckpoint {
        PathCheckpoint {
            next_step,
            timings: st.timings,
            interactions: st.model.interactions.iter().map(|i| i.state()).collect(),
            carried: Carried {
                u: st.u.clone(),
                f_int: st.f_int.clone(),
                r: st.r.clone(),
                h: st.h.clone(),
                du_i: st.du_i.clone(),
                du_ii: st.du_ii.clone(),
                du_t: st.du_t.clone(),
                factored: st.factored.clone(),
                factored_at: st.factored_at,
                lam: st.lam,
                peak: st.peak,
                monotone_cmod: st.monotone_cmod,
                localize_misses: st.localize_misses,
                settle_first: st.settle_first,
                last_resort: st.last_resort,
                factorizations: st.system.factorizations,
                lu_fallbacks: st.system.lu_fallbacks,
            },
            walk,
        }
    }

    /// Take `records` as the records of the steps before the checkpoint (they are not copied at
    /// every capture).
    pub(super) fn set_records(&mut self, records: &[StepRecord]) {
        self.walk.records.clear();
        self.walk.records.extend_from_slice(records);
    }

    /// The records of the steps before the checkpoint.
    pub fn records(&self) -> &[StepRecord] {
        &self.walk.records
    }

    /// Number of interactions and of equations of the model the checkpoint was taken of.
    pub fn sizes(&self) -> (usize, usize) {
        (self.interactions.len(), self.carried.u.len())
    }

    /// Put the checkpoint's state into `st` (started on the same model as the checkpointed
    /// run) and return the loop's state. A model of other sizes is an error.
    pub(super) fn restore(self, st: &mut State) -> Result<Walk, SolverError> {
        let (ni, n) = self.sizes();
        if ni != st.model.interactions.len() || n != st.n {
            return Err(SolverError::Checkpoint(format!(
                "the checkpoint holds {ni} interactions and {n} equations, the model has {} and {}",
                st.model.interactions.len(),
                st.n
            )));
        }
        for (i, s) in st.model.interactions.iter_mut().zip(&self.interactions) {
            i.set_state(s);
        }
        let c = self.carried;
        st.u = c.u;
        st.f_int = c.f_int;
        st.r = c.r;
        st.h = c.h;
        st.du_i = c.du_i;
        st.du_ii = c.du_ii;
        st.du_t = c.du_t;
        st.factored = c.factored;
        st.factored_at = c.factored_at;
        st.lam = c.lam;
        st.peak = c.peak;
        st.monotone_cmod = c.monotone_cmod;
        st.localize_misses = c.localize_misses;
        st.settle_first = c.settle_first;
        st.last_resort = c.last_resort;
        st.system.factorizations = c.factorizations;
        st.system.lu_fallbacks = c.lu_fallbacks;
        st.timings = self.timings;
        Ok(self.walk)
    }
}

//! One load increment: the predicted start state, the relaxation (restarted with doubled masses
//! if it diverges), and the damage limits that decide whether the increment is accepted, halved,
//! or relaxed as a dynamic jump.

use super::integrate::Dynamics;
use super::loading::Loading;
use super::masses::MassScaling;
use super::relax::{relax, Relaxed, Stop};
use super::Damping;
use crate::model::Model;

/// The converged states a prediction starts from.
#[derive(Debug, Clone, Copy)]
pub struct Base<'a> {
    /// Last converged state.
    pub u_prev: &'a [f64],
    /// The one before it.
    pub u_prev2: &'a [f64],
    /// Elastic response per unit deflection (for the first increment).
    pub elastic: Option<&'a [f64]>,
    /// Ratio of this increment to the last one.
    pub ratio: f64,
}

/// How an increment starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Prediction {
    /// The last converged state, only the plate moved.
    Last,
    /// The last state plus the elastic response to the increment.
    Elastic,
    /// Linear extrapolation of the last two converged states.
    Extrapolate,
}

/// Start state `u` of an increment of size `increment` (the plate is set afterwards).
pub fn predict(u: &mut [f64], base: &Base, how: Prediction, increment: f64) {
    match (how, base.elastic) {
        (Prediction::Elastic, Some(e)) => {
            for ((x, a), e) in u.iter_mut().zip(base.u_prev).zip(e) {
                *x = a + increment * e;
            }
        }
        (Prediction::Extrapolate, _) => {
            for ((x, a), b) in u.iter_mut().zip(base.u_prev).zip(base.u_prev2) {
                *x = a + base.ratio * (a - b);
            }
        }
        _ => u.copy_from_slice(base.u_prev),
    }
}

/// A relaxed increment.
#[derive(Debug, Clone, Copy, Default)]
pub struct Attempt {
    pub relaxed: Relaxed,
    /// Restarts with doubled masses.
    pub restarts: usize,
    /// Final mass multiplier.
    pub extra: f64,
    /// Cycles over all restarts.
    pub cycles: usize,
    /// Seconds in mass updates.
    pub masses_s: f64,
}

/// What an attempt needs besides the model and the state.
#[derive(Debug, Clone, Copy)]
pub struct Setup<'a> {
    pub loading: &'a Loading,
    pub damping: &'a Damping,
    pub masses: &'a MassScaling,
    pub restarts: usize,
}

/// Relax an increment to the deflection `target` from the start state `start`: masses from the
/// current secants, plate set, at rest; on divergence roll back and restart with doubled masses.
pub fn attempt(
    model: &mut Model,
    dynamics: &mut Dynamics,
    setup: &Setup,
    start: &[f64],
    target: f64,
    stop: &Stop,
) -> Attempt {
    let mut out = Attempt {
        extra: 1.0,
        ..Attempt::default()
    };
    // sub-commits of a dynamic relaxation must be undone before a restart
    let saved: Vec<_> = match stop.sub_commit {
        Some(_) => model
            .interactions
            .iter()
            .map(|i| (i.committed, i.committed_stored))
            .collect(),
        None => Vec::new(),
    };
    for k in 0..=setup.restarts {
        dynamics.u.copy_from_slice(start);
        setup.loading.apply(target, &mut dynamics.u);
        let t = std::time::Instant::now();
        dynamics.set_masses(model, setup.masses, out.extra);
        out.masses_s += t.elapsed().as_secs_f64();
        dynamics.rest();
        out.relaxed = relax(model, dynamics, setup.damping, Some(setup.loading), stop);
        out.cycles += out.relaxed.cycles;
        if !out.relaxed.diverged {
            break;
        }
        for (i, &(h, e)) in model.interactions.iter_mut().zip(&saved) {
            i.committed = h;
            i.committed_stored = e;
        }
        model.rollback();
        if k < setup.restarts {
            out.restarts += 1;
            out.extra *= 2.0;
        }
    }
    out
}

//! The starting state of an explicit run: equilibrium under the dead load, the elastic response
//! to the load pattern, and the deflection increment.

use super::damping::Damping;
use super::integrate::Dynamics;
use super::loading::Loading;
use super::masses::MassScaling;
use super::relax::{relax, Relaxed, Stop};
use crate::error::SolverError;
use crate::implicit::linear::solve_linear;
use crate::model::Model;

/// Displacement of the linear (virgin secant) response to the unit load `f̂`, leaving the model's
/// trial state at its committed state evaluated at `u = 0`.
pub fn unit_response(model: &mut Model) -> Result<Vec<f64>, SolverError> {
    let u1 = solve_linear(model, 1.0)?;
    reset(model, &vec![0.0; u1.len()]);
    Ok(u1)
}

/// Drop the trial state and evaluate the committed history at `u`.
pub fn reset(model: &mut Model, u: &[f64]) {
    let mut f = vec![0.0; u.len()];
    model.rollback();
    model.evaluate(u, false, &mut f);
}

/// Whether `model.dead_load` has any non-zero entry.
pub fn has_dead_load(model: &Model) -> bool {
    model.dead_load.iter().any(|&v| v != 0.0)
}

/// Relax the model under its dead load alone with the loading plate free (the proportional load
/// is zero, as at the implicit solver's start) and commit that state. Returns the relaxation and
/// the displacement.
pub fn settle_dead_load(
    model: &mut Model,
    loading: &Loading,
    damping: &Damping,
    masses: &MassScaling,
    stop: &Stop,
) -> (Relaxed, Vec<f64>) {
    let mut d = Dynamics::new(model, &[]);
    d.f_ext.copy_from_slice(&model.dead_load);
    d.set_masses(model, masses, 1.0);
    d.rest();
    let r = relax(model, &mut d, damping, Some(loading), stop);
    model.commit();
    (r, d.u)
}

/// Load multiplier `λ` at which some interaction first leaves its elastic range (damage, slip or
/// yield, as the laws report it through `Model::evaluate`; [`Model::leaves_elastic`]) along
/// `u_base + λ u1`, by bisection;
/// infinite when none does up to `λ = 2^200 λ_0`. The model is left evaluated at `u_base`.
pub fn first_limit_multiplier(model: &mut Model, u_base: &[f64], u1: &[f64], lambda0: f64) -> f64 {
    let mut trial = vec![0.0; u1.len()];
    let mut f = vec![0.0; u1.len()];
    let mut leaves_elastic = |model: &mut Model, lam: f64| {
        for ((t, b), d) in trial.iter_mut().zip(u_base).zip(u1) {
            *t = b + lam * d;
        }
        let ev = model.evaluate(&trial, false, &mut f);
        model.leaves_elastic(&ev)
    };
    let (mut lo, mut hi) = (0.0, lambda0);
    let mut found = false;
    for _ in 0..200 {
        if leaves_elastic(model, hi) {
            found = true;
            break;
        }
        lo = hi;
        hi *= 2.0;
    }
    let lam = if found {
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if leaves_elastic(model, mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        lo
    } else {
        f64::INFINITY
    };
    reset(model, u_base);
    lam
}

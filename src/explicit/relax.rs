//! Relax one increment: centred-difference cycles until the unbalanced-force ratio is below the
//! tolerance, or a cycle cap.
//!
//! The ratio is measured like the implicit solver's residual (SPEC §5 "Convergence"):
//! `max(‖F‖, ‖M‖/R̄) / F_ref` over the free equations, translations and rotations separately
//! (moments over the mean particle radius `R̄`), with `F_ref = max(|P|, ‖f_ext‖, peak)` — `P` the
//! current load, `peak` the largest load so far — never the current load alone, which goes to
//! zero after the peak (a contact-force scale only when all three are zero). An increment has converged when the ratio is at
//! most the tolerance *and* the kinetic energy is at most the tolerance times the stored energy
//! (a state that crosses equilibrium at speed is not at rest).
//!
//! Divergence: the ratio grows far beyond its start, or is not finite, or the scheme creates
//! energy — no energy enters during a relaxation (the plate is held) except the dead load's
//! work, so the kinetic energy can never exceed the stored energy at the start plus that work;
//! twice that is taken as numerical instability (masses too small for the current stiffness,
//! e.g. cracks that re-close).

use super::damping::Damping;
use super::integrate::Dynamics;
use super::loading::Loading;
use crate::model::Model;
use std::time::Instant;

/// When to stop relaxing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stop {
    /// Unbalanced-force ratio to reach.
    pub tolerance: f64,
    /// Cycle cap.
    pub max_cycles: usize,
    /// Peak load so far (N), a floor of the reference force.
    pub peak: f64,
    /// Reference force when the load, the external force and the peak are all zero (N).
    pub force_scale: f64,
    /// Moments are divided by this length (mm) before they are compared with forces.
    pub moment_arm: f64,
    /// Growth of the ratio over its start value (and over 1) taken as divergence.
    pub divergence: f64,
    /// Dynamic mode: commit the laws whenever an interaction's damage has grown by more than
    /// this over its committed value, so that the history follows the dynamic path (as in an
    /// explicit dynamic analysis) and no law evaluation books a large damage increase at once.
    pub sub_commit: Option<f64>,
    /// A relaxation whose best ratio has not improved by 1 % for this many cycles has stalled
    /// (it creeps toward a state that does not exist, past a turning point of the static path).
    pub stall_cycles: usize,
    /// End the relaxation as soon as the trial state breaks the step limits of
    /// [`damage_limits`] (with this damage increment) at two checks [`LIMIT_CHECK_CYCLES`] apart:
    /// such an increment is halved whatever the rest of its relaxation does, so relaxing it on
    /// (to convergence, or for `stall_cycles` past a turning point) is wasted work. `None` in a
    /// dynamic jump, which is accepted whatever breaks.
    pub abort_on_limits: Option<f64>,
}

/// Cycles between two checks of the step limits during a relaxation (the check is one pass
/// over the interactions, against this many passes of the cycle itself).
pub const LIMIT_CHECK_CYCLES: usize = 250;

/// Cycles between two looks at a requested stop ([`crate::interrupt`]).
const INTERRUPT_CHECK_CYCLES: usize = 256;

/// How a relaxation ended.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Relaxed {
    /// Cycles done.
    pub cycles: usize,
    /// Final unbalanced-force ratio.
    pub ratio: f64,
    pub converged: bool,
    /// The ratio grew without bound (unstable masses) or became non-finite.
    pub diverged: bool,
    /// Largest kinetic energy of the relaxation (N·mm).
    pub peak_kinetic: f64,
    /// Final kinetic energy (N·mm).
    pub kinetic: f64,
    /// Stored energy at the final state (N·mm).
    pub stored: f64,
    /// Load at the final state (N), 0 without a loading.
    pub load: f64,
    /// Seconds in law evaluations (`Model::evaluate`) and in the integration.
    pub laws_s: f64,
    pub integrate_s: f64,
    /// Commits within the relaxation (dynamic mode).
    pub sub_commits: usize,
    /// Stopped because the ratio stopped improving (see [`Stop::stall_cycles`]).
    pub stalled: bool,
    /// Stopped because the trial state broke the step limits (see [`Stop::abort_on_limits`]).
    pub limits_broken: bool,
}

/// `F_ref = max(|P|, ‖f_ext‖, peak)`, or the contact-force scale when all three are zero.
pub fn reference(load: f64, f_ext: f64, stop: &Stop) -> f64 {
    let r = load.abs().max(f_ext).max(stop.peak);
    if r > 0.0 {
        r
    } else {
        stop.force_scale
    }
}

/// Unbalanced-force ratio of an evaluation (module documentation).
pub fn ratio(force: f64, moment: f64, moment_arm: f64, f_ref: f64) -> f64 {
    force.max(moment / moment_arm) / f_ref
}

/// Whether the kinetic energy exceeds twice the energy available since the relaxation started
/// (the stored energy then plus the dead load's work since).
fn creates_energy(dynamics: &Dynamics, kinetic: f64, first_stored: f64) -> bool {
    // cheap test first: the dead-load work is only summed when the kinetic energy is large
    kinetic > 2.0 * first_stored.abs()
        && kinetic > 2.0 * (first_stored + dynamics.external_work_since_rest()).abs()
}

/// The implicit solver's step limits on the trial state (SPEC §5 "Step control"): no damage
/// grows by more than `max_increment` over its committed value and no contact goes from intact
/// to broken. Returns what was violated.
pub fn damage_limits(model: &Model, max_increment: f64) -> Option<String> {
    for (k, i) in model.interactions.iter().enumerate() {
        let (d0, d1) = (i.committed.damage, i.trial.damage);
        if d1 - d0 > max_increment {
            return Some(format!("damage of interaction {k} grew by {:.3}", d1 - d0));
        }
        if d0 == 0.0 && d1 >= 0.999 {
            return Some(format!("interaction {k} went from intact to broken"));
        }
    }
    None
}

/// Relax the current increment from the state in `dynamics` (the caller sets the prescribed
/// displacements and the start state). The model is left evaluated at the final `u^n`, whose
/// forces are in `dynamics.f_int`.
pub fn relax(
    model: &mut Model,
    dynamics: &mut Dynamics,
    damping: &Damping,
    loading: Option<&Loading>,
    stop: &Stop,
) -> Relaxed {
    let f_ext = dynamics.f_ext.iter().map(|f| f * f).sum::<f64>().sqrt();
    let mut out = Relaxed::default();
    let mut kinetic = dynamics.kinetic();
    let mut first_ratio = f64::NAN;
    let mut first_stored = f64::NAN;
    let (mut laws_s, mut integrate_s) = (0.0, 0.0);
    let mut sub_commits = 0;
    let (mut best, mut best_cycle) = (f64::INFINITY, 0usize);
    let mut strikes = 0usize;
    for cycle in 0..=stop.max_cycles {
        let t = Instant::now();
        let unb = dynamics.forces(model);
        laws_s += t.elapsed().as_secs_f64();
        if let Some(step) = stop.sub_commit {
            if unb.damage_growth > step {
                model.commit();
                sub_commits += 1;
            }
        }
        let load = loading.map(|l| l.load(&dynamics.f_int)).unwrap_or(0.0);
        let f_ref = reference(load, f_ext, stop);
        let r = ratio(unb.force, unb.moment, stop.moment_arm, f_ref);
        out = Relaxed {
            cycles: cycle,
            ratio: r,
            converged: false,
            diverged: false,
            peak_kinetic: out.peak_kinetic.max(kinetic),
            kinetic,
            stored: unb.stored,
            load,
            laws_s,
            integrate_s,
            sub_commits,
            stalled: false,
            limits_broken: false,
        };
        if first_ratio.is_nan() {
            first_ratio = r;
            first_stored = unb.stored;
        }
        if !r.is_finite()
            || r > stop.divergence * first_ratio.max(1.0)
            || creates_energy(dynamics, kinetic, first_stored)
        {
            out.diverged = true;
            return out;
        }
        if r <= stop.tolerance && kinetic <= stop.tolerance * unb.stored.abs() {
            out.converged = true;
            return out;
        }
        if let Some(max_increment) = stop.abort_on_limits {
            if cycle > 0 && cycle % LIMIT_CHECK_CYCLES == 0 {
                strikes = match damage_limits(model, max_increment) {
                    Some(_) => strikes + 1,
                    None => 0,
                };
                if strikes >= 2 {
                    out.limits_broken = true;
                    break;
                }
            }
        }
        if r < 0.99 * best {
            best = r;
            best_cycle = cycle;
        }
        if cycle - best_cycle > stop.stall_cycles {
            out.stalled = true;
            break;
        }
        if cycle == stop.max_cycles {
            break;
        }
        // a stop requested by the user (SIGINT/SIGTERM) ends a long relaxation within a
        // fraction of a second; the caller sees an unconverged relaxation and ends the run
        if cycle % INTERRUPT_CHECK_CYCLES == 0 && crate::interrupt::requested() {
            break;
        }
        let t = Instant::now();
        kinetic = dynamics.advance(damping);
        integrate_s += t.elapsed().as_secs_f64();
    }
    out
}

//! The attempts of one step (SPEC §5 step control): the step's own control at its size, then
//! every other usable control at its own size, all of them halved together; and the last
//! resort of a run whose every attempt and dynamic jump failed.

use super::iteration::LOOSE_FACTOR;
use super::{Audit, Converged, Settings, State, StepFailure};
use crate::error::SolverError;
use crate::implicit::constraint::{most_damaged_opening, Constraint, ControlKind};

/// One attempt: a control, its step size before halving, and the halving level.
pub(super) type Attempt = (ControlKind, f64, usize);

/// The accepted attempt: the converged step, its control and its size.
pub(super) type Accepted = (Converged, ControlKind, f64);

/// Where the attempts of a step start: the step, the settings, whether it is the run's first
/// step, the energy audit so far and the committed state `(u0, lam0)`.
pub(super) struct StepStart<'a> {
    pub step: usize,
    pub settings: &'a Settings,
    pub first: bool,
    pub audit: &'a Audit,
    pub u0: &'a [f64],
    pub lam0: f64,
}

/// The loose bound of the last resort, in multiples of the loose bound of a step
/// ([`LOOSE_FACTOR`] × tolerance). Decision: a run whose every control and dynamic jump failed
/// goes on at a step whose residual stagnated within twice the loose bound, without the
/// progress a loose step from a loose state must make, rather than ending there. Seen on AE10
/// with K = 5, seed 1, at 40.84 kN (1.37 mm): the step's best residual 1.04e-4 F_ref from a
/// start at 8.7e-5, the loose bound 1e-4, and the run ended at its running maximum. Such steps
/// are recorded as loose (when their residual is above the tolerance) and counted
/// (`last_resort_steps`). Everything an attempt checks with the loose bound uses the wider one
/// within the last resort: the stagnated residual, the unlocked equilibrium of a damage-locked
/// step, the attempts of the branch selection.
pub(super) const LAST_RESORT_FACTOR: f64 = 2.0;

/// The residual bound below which a stagnated step is accepted as loose, in F_ref: the loose
/// bound, twice that in the last resort.
pub(super) fn loose_bound(tolerance: f64, last_resort: bool) -> f64 {
    let factor = if last_resort {
        LAST_RESORT_FACTOR * LOOSE_FACTOR
    } else {
        LOOSE_FACTOR
    };
    factor * tolerance
}

impl State<'_> {
    /// Try the attempts in order from the committed state `(u0, lam0)`; the first that
    /// converges (and keeps the step limits) is accepted. `Ok(None)` when none did (the state is
    /// back at the start, `last_reason` says why the last one failed); `Err` on a fatal error of
    /// the linear algebra.
    pub(super) fn climb(
        &mut self,
        start: &StepStart<'_>,
        attempts: &[Attempt],
        last_reason: &mut String,
    ) -> Result<Option<Accepted>, SolverError> {
        let StepStart {
            step,
            settings,
            first,
            audit,
            u0,
            lam0,
        } = *start;
        let n = self.n;
        for &(kind, size0, level) in attempts {
            let size = size0 * 0.5f64.powi(level as i32);
            let con = match kind {
                ControlKind::LoadPoint => Constraint::gauge(kind, &self.model.deflection, n),
                ControlKind::Cmod => match &self.model.cmod {
                    Some(g) => Constraint::gauge(kind, g, n),
                    None => continue,
                },
                ControlKind::Local => match most_damaged_opening(self.model) {
                    Some(i) => Constraint::local(self.model, i),
                    None => continue,
                },
                ControlKind::Dissipation => Constraint::Dissipation,
            };
            let mut attempt = self.try_step(step, &con, size, u0, lam0, settings.lock_damage);
            if matches!(attempt, Err(StepFailure::NoConvergence(_)))
                && !settings.lock_damage
                && settings.lock_retry
            {
                // competing softening contacts can make the secant iteration cycle: retry
                // with damage locked at its running maximum over the iterations (SPEC §5)
                self.model.rollback();
                self.timings.lock_retries += 1;
                attempt = self
                    .try_step(step, &con, size, u0, lam0, true)
                    .and_then(|c| self.unlocked_equilibrium(c));
                if attempt.is_ok() {
                    self.timings.lock_rescues += 1;
                }
            }
            let attempt = match attempt {
                Ok(c) if level < settings.max_halvings && !first => {
                    self.check_limits(audit, u0, lam0).map(|_| c)
                }
                Ok(c) if !first => self.check_unloading(u0, lam0).map(|_| c),
                other => other,
            };
            match attempt {
                Ok(c) => {
                    // competing cracks: prefer the branch on which only the leading crack
                    // softens and the others unload, when it exists
                    let c = match self.localize(step, &con, size, u0, lam0, audit) {
                        Some(c2) => c2,
                        None => c,
                    };
                    return Ok(Some((c, kind, size)));
                }
                Err(StepFailure::Fatal(e)) => {
                    self.restart_from(u0, lam0);
                    return Err(e);
                }
                Err(StepFailure::NoConvergence(m)) | Err(StepFailure::Limits(m)) => {
                    self.timings.rejected_attempts += 1;
                    *last_reason = format!("{} step of size {size:.4e}: {m}", kind.name());
                    if std::env::var_os("RCDEM_TRACE").is_some() {
                        eprintln!("step {step}: rejected {last_reason}");
                    }
                    self.restart_from(u0, lam0);
                }
            }
        }
        Ok(None)
    }

    /// The last resort of a step that no control and no dynamic jump could take: the same
    /// attempts again, a stagnated residual accepted within [`LAST_RESORT_FACTOR`] times the loose
    /// bound and without the progress asked of a loose step from a loose state.
    pub(super) fn last_resort(
        &mut self,
        start: &StepStart<'_>,
        attempts: &[Attempt],
        last_reason: &mut String,
    ) -> Result<Option<Accepted>, SolverError> {
        if !start.settings.last_resort {
            return Ok(None);
        }
        self.last_resort = true;
        let mut reason = String::new();
        let taken = self.climb(start, attempts, &mut reason);
        self.last_resort = false;
        match &taken {
            Ok(Some((c, kind, size))) => {
                self.timings.last_resort_steps += 1;
                if std::env::var_os("RCDEM_TRACE").is_some() {
                    eprintln!(
                        "step {}: last resort: {} step of size {size:.4e} at residual {:.3e} F_ref",
                        start.step,
                        kind.name(),
                        c.residual
                    );
                }
            }
            Ok(None) => *last_reason = format!("{last_reason}; the last resort: {reason}"),
            Err(_) => {}
        }
        taken
    }

    /// Back at the committed state `(u0, lam0)` after a rejected attempt.
    pub(super) fn restart_from(&mut self, u0: &[f64], lam0: f64) {
        self.model.rollback();
        self.u.copy_from_slice(u0);
        self.lam = lam0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_resort_widens_the_loose_bound_and_nothing_else() {
        assert_eq!(loose_bound(1e-6, false), LOOSE_FACTOR * 1e-6);
        assert_eq!(loose_bound(1e-6, true), 2.0 * LOOSE_FACTOR * 1e-6);
    }
}

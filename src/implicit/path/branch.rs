//! Branch selection at competing cracks: hold the far damaging contacts and keep the localized
//! solution when it is consistent.

use super::{Audit, Converged, State};
use crate::implicit::constraint::Constraint;

/// Contacts farther than this many mean particle diameters from the leading one belong to
/// another crack (branch selection, `State::localize`).
const LOCALIZATION_RADIUS: f64 = 4.0;

/// After this many branch-selection re-solves in a row that were not taken, only every this
/// many-th eligible step re-solves (until one is taken). On AE8 to 1.49 mm none of 909
/// re-solves was taken and they cost 11,347 of the 57,436 iterations; on the notched beam and
/// AE0 none was taken either. A re-solve that is not taken leaves the step as it was, so
/// skipping it changes no path.
const LOCALIZE_BACKOFF: usize = 20;

impl State<'_> {
    /// Branch selection at competing cracks. When the converged step has damage growing in
    /// contacts far apart, the secant iteration may have followed the unstable branch on which
    /// several cracks soften together (like the uniform branch of a chain of equal springs). The
    /// step is solved again with the damage of every contact farther than `LOCALIZATION_RADIUS`
    /// mean diameters from the leading one (largest damage growth) held at its converged value.
    /// That solution is taken when it is consistent — the held contacts unload (their unheld law
    /// gives no damage growth at the new state) and it is an equilibrium of the unheld laws —
    /// and passes the step limits; otherwise the first solution stands.
    pub(super) fn localize(
        &mut self,
        step: usize,
        con: &Constraint,
        dtau: f64,
        u0: &[f64],
        lam0: f64,
        audit: &Audit,
    ) -> Option<Converged> {
        let growth = |i: &crate::interaction::Interaction| i.trial.damage - i.committed.damage;
        let damaging: Vec<usize> = (0..self.model.interactions.len())
            .filter(|&k| growth(&self.model.interactions[k]) > 0.0)
            .collect();
        if damaging.len() < 2 {
            return None;
        }
        let leader = *damaging.iter().max_by(|&&a, &&b| {
            growth(&self.model.interactions[a]).total_cmp(&growth(&self.model.interactions[b]))
        })?;
        let centre = |k: usize| {
            let i = &self.model.interactions[k];
            let (a, b) = (&self.model.bodies[i.a], &self.model.bodies[i.b]);
            [0.5 * (a.x[0] + b.x[0]), 0.5 * (a.x[1] + b.x[1])]
        };
        let lc = centre(leader);
        let radius = LOCALIZATION_RADIUS * 2.0 * self.model.mean_radius;
        let far: Vec<usize> = damaging
            .iter()
            .copied()
            .filter(|&k| {
                let c = centre(k);
                (c[0] - lc[0]).hypot(c[1] - lc[1]) > radius
            })
            .collect();
        if far.is_empty() {
            return None;
        }
        self.localize_misses += 1;
        if self.localize_misses > LOCALIZE_BACKOFF
            && !self.localize_misses.is_multiple_of(LOCALIZE_BACKOFF)
        {
            return None;
        }
        let (u_sol, lam_sol) = (self.u.clone(), self.lam);
        let holds: Vec<f64> = self.model.interactions.iter().map(|i| i.held).collect();
        self.model.rollback();
        for &k in &far {
            self.model.interactions[k].frozen = true;
        }
        let held = self.try_step(step, con, dtau, u0, lam0, false);
        for &k in &far {
            self.model.interactions[k].frozen = false;
        }
        let accepted = held.ok().and_then(|c| {
            let c = self.unlocked_equilibrium(c).ok()?;
            let unloads = far
                .iter()
                .all(|&k| !self.model.interactions[k].response.status.damaging);
            (unloads && self.check_limits(audit, u0, lam0).is_ok()).then_some(c)
        });
        if accepted.is_some() {
            self.localize_misses = 0;
        }
        if accepted.is_none() {
            // back to the solution found first, with the damages its attempt held
            self.model.rollback();
            for (i, h) in self.model.interactions.iter_mut().zip(&holds) {
                i.held = *h;
            }
            self.u.copy_from_slice(&u_sol);
            self.lam = lam_sol;
            self.evaluate_current(false);
        } else if self.trace_iterations || std::env::var_os("RCDEM_TRACE").is_some() {
            eprintln!(
                "step {step}: localized on interaction {leader}, {} competing contacts unload",
                far.len()
            );
        }
        accepted
    }
}

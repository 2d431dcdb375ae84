//! One step attempt: the secant modified-Newton iteration with Anderson acceleration, the
//! optional Newton tail on the consistent tangent, convergence, stagnation and loose acceptance
//! (SPEC §5 "Iteration", "Convergence", "Acceleration").

use super::ladder::loose_bound;
use super::{Converged, State, StepFailure};
use crate::implicit::anderson::Anderson;
use crate::implicit::constraint::{Constraint, ControlKind};
use std::time::Instant;

/// A Newton iteration that does not reduce the residual below this fraction of the last one
/// is a miss; after `NEWTON_MISSES` misses the attempt continues with the secant iteration.
const NEWTON_CONTRACTION: f64 = 0.9;
const NEWTON_MISSES: usize = 2;

/// The secant iteration hands over to Newton below this residual (in F_ref) with a settled
/// active set.
const TAIL_RESIDUAL: f64 = 1e-2;

/// Newton iterations before the attempt falls back to the secant iteration.
const NEWTON_ITERATIONS: usize = 12;

/// A loose step from a loose starting state must bring the residual below this fraction of the
/// starting residual.
const LOOSE_PROGRESS: f64 = 0.5;

/// A step whose residual stagnates below this multiple of the tolerance is accepted as loose
/// (contacts sitting on their envelope make the secant iteration cycle with a residual floor near
/// 1e-5 F_ref on the paper's beams; every loose step is counted in the records).
pub(super) const LOOSE_FACTOR: f64 = 100.0;

/// A step is abandoned when its residual has not improved for this many iterations. Measured over
/// AE8 seeds 1 and 2 and AE0 to the end of their paths (rejected attempts are about 70 % of all
/// iterations): 20 → 102,800 iterations in all, 44 dynamic jumps; 16 → 80,900, 51; 12 → 73,600,
/// 54 (seed 2 alone −45 %). The jumps cost about a second each, the iterations saved a minute.
/// 16, not 12: with 12 the small notched beam at half the step size followed another branch
/// (`tests/path_following_notched_beam.rs`, loads 14 % of the peak apart at one CMOD).
/// (Earlier, AE8 to 0.4 mm: 20 instead of 40 with the same path quality.)
const STAGNATION_ITERATIONS: usize = 16;

/// Round-off floor of the constraint residual: `1e-14 Σ|hₑ uₑ|` (the constraint is a sum of
/// such products; below this its value is noise).
pub(super) fn constraint_round_off(h: &[f64], u: &[f64]) -> f64 {
    1e-14 * h.iter().zip(u).map(|(a, b)| (a * b).abs()).sum::<f64>()
}

/// The load increment of the bordered solve: with `δu_I = K⁻¹f̂` and `δu_II = K⁻¹r`, the
/// linearised constraint `g + hᵀ(δu_II + δλ δu_I) = 0` gives `δλ = −(g + hᵀδu_II) / hᵀδu_I`
/// (the displacement-controlled arc-length method). `Err(hᵀδu_I)` when the denominator vanishes
/// against `max|h| · max|δu_I|` (the constraint cannot control the load).
pub(super) fn bordered_load_increment(
    h: &[f64],
    du_i: &[f64],
    du_ii: &[f64],
    g: f64,
) -> Result<f64, f64> {
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let den = dot(h, du_i);
    let num = g + dot(h, du_ii);
    let hnorm = h.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let dnorm = du_i.iter().map(|v| v.abs()).fold(0.0, f64::max);
    if !den.is_finite() || den.abs() <= 1e-14 * hnorm * dnorm || hnorm == 0.0 {
        return Err(den);
    }
    Ok(-num / den)
}

impl State<'_> {
    /// One step with constraint `con` of size `dtau` from the committed state `(u0, lam0)`: the
    /// secant iteration with Anderson acceleration; where it does not converge (and the tangent
    /// is enabled, unlocked), Newton on the consistent tangent from the start again.
    pub(super) fn try_step(
        &mut self,
        step: usize,
        con: &Constraint,
        dtau: f64,
        u0: &[f64],
        lam0: f64,
        lock: bool,
    ) -> Result<Converged, StepFailure> {
        // the flicker hold of the bonds is on for the attempt's own evaluations only
        self.model.hold_flicker = self.s.hold_flicker;
        let secant = self.iterate(step, con, dtau, u0, lam0, lock, false);
        let result = if self.tangent.is_none()
            || lock
            || !matches!(secant, Err(StepFailure::NoConvergence(_)))
        {
            secant
        } else {
            self.timings.newton_rescues += 1;
            match self.iterate(step, con, dtau, u0, lam0, false, true) {
                Err(StepFailure::NoConvergence(_)) => secant,
                newton => newton,
            }
        };
        self.model.hold_flicker = false;
        result
    }

    /// The iteration of [`State::try_step`]: Newton on the tangent (`newton`), or the secant
    /// modified Newton with Anderson acceleration.
    #[allow(clippy::too_many_arguments)]
    fn iterate(
        &mut self,
        step: usize,
        con: &Constraint,
        dtau: f64,
        u0: &[f64],
        lam0: f64,
        lock: bool,
        newton: bool,
    ) -> Result<Converged, StepFailure> {
        let n = self.n;
        if self.factored_at != Some(step) {
            self.evaluate(u0, false);
            self.factor_current().map_err(StepFailure::Fatal)?;
            self.factored_at = Some(step);
        }
        self.u.copy_from_slice(u0);
        self.lam = lam0;
        // a new attempt: no bond has flickered yet, none is held
        self.model.reset_flicker();
        let mut aa = Anderson::new(self.s.anderson);
        // Newton fails fast: a contact switching between loading and unloading makes it cycle
        // on the piecewise-linear laws, where the secant iteration still converges
        let mut newton_misses = 0usize;
        // the secant iteration hands over to Newton once its active set has settled (`tail`),
        // and takes over again for good at the first Newton iteration that does not contract
        let (mut tail, mut tail_allowed) = (false, self.tangent.is_some() && !lock);
        let scale_l = {
            let nrm = self.du_i.iter().map(|v| v * v).sum::<f64>().sqrt();
            if nrm > 0.0 {
                nrm
            } else {
                1.0
            }
        };
        let gtol_rel = match con.kind() {
            ControlKind::Dissipation => 1e-5,
            _ => 1e-10,
        };
        let mut last_active = (usize::MAX, usize::MAX);
        let (mut last_res, mut last_g) = (f64::NAN, f64::NAN);
        let (mut best_res, mut best_it) = (f64::INFINITY, 0usize);
        // residual of the starting state (above the tolerance after a loose step or a jump)
        let mut start_res = 0.0;
        let mut balanced_count = 0usize;
        let mut best_u = vec![0.0; n];
        let mut best_lam = lam0;
        let mut refactored = false;
        // the flicker holds were released at a converged state (see below)
        let mut released = false;
        let mut x = vec![0.0; n + 1];
        let mut f = vec![0.0; n + 1];
        let mut next = vec![0.0; n + 1];
        for it in 0..=self.s.max_iterations {
            if it > 0 {
                self.timings.all_iterations += 1;
            }
            let ev = self.evaluate_current(lock);
            for e in 0..n {
                self.r[e] = self.lam * self.model.load[e] + self.model.dead_load[e] - self.f_int[e];
            }
            let c = con.value_and_gradient(self.model, &self.u, u0, &mut self.h);
            let g = c - dtau;
            // constraint tolerance: relative to the step, with the round-off floor of hᵀu
            let round_off = constraint_round_off(&self.h, &self.u);
            let gtol = (gtol_rel * dtau.abs())
                .max(round_off)
                .max(f64::MIN_POSITIVE);
            let (rt, rr) = self.residual_norms();
            let fref = self.f_ref();
            let res = rt.max(rr / self.model.mean_radius) / fref;
            if !res.is_finite() || !g.is_finite() {
                return Err(StepFailure::NoConvergence(format!(
                    "non-finite residual at iteration {it}"
                )));
            }
            let active = (ev.damaging, ev.slipping);
            if self.trace_iterations {
                eprintln!(
                    "    it {it}: res {res:.3e} (rot {:.3e}) g/Δτ {:.3e} active {active:?}",
                    rr / self.model.mean_radius / fref,
                    g / dtau
                );
            }
            if newton {
                if it >= 2 && res > NEWTON_CONTRACTION * last_res {
                    newton_misses += 1;
                }
                if newton_misses >= NEWTON_MISSES || it >= NEWTON_ITERATIONS {
                    return Err(StepFailure::NoConvergence(format!(
                        "Newton on the tangent stalled at iteration {it} (residual {res:.3e} F_ref)"
                    )));
                }
            }
            if tail && res > NEWTON_CONTRACTION * last_res {
                tail = false;
                tail_allowed = false;
                aa.reset();
            } else if !newton
                && !tail
                && tail_allowed
                && it >= 2
                && active == last_active
                && res < TAIL_RESIDUAL
            {
                tail = true;
            }
            if it == 0 {
                start_res = res;
            }
            last_res = res;
            last_g = g;
            let balanced = it > 0
                && rt <= self.s.tolerance * fref
                && rr <= self.s.tolerance * fref * self.model.mean_radius
                && g.abs() <= gtol;
            balanced_count = if balanced { balanced_count + 1 } else { 0 };
            // the active set must be unchanged, unless a contact sitting exactly on its envelope
            // flickers between loading and unloading while the residual stays converged
            if balanced && (active == last_active || balanced_count >= 3) {
                if !released && self.model.held() > 0 {
                    // converged with held damages: release them and go on with the laws as
                    // they are, from this state next to the kinks, so that the accepted state is
                    // an equilibrium of the unheld laws (the hold only guides the iteration)
                    released = true;
                    self.timings.held_bonds += self.model.held();
                    self.model.release_holds();
                    self.model.hold_flicker = false;
                    aa.reset();
                    best_res = f64::INFINITY;
                    best_it = it;
                    balanced_count = 0;
                    last_active = (usize::MAX, usize::MAX);
                    continue;
                }
                return Ok(Converged {
                    iterations: it,
                    residual: res,
                    loose: false,
                });
            }
            last_active = active;
            if it == self.s.max_iterations {
                break;
            }
            if it == 0 {
                // the start of the step is the converged state, not a measure of progress
            } else if res < best_res && g.abs() <= gtol * LOOSE_FACTOR {
                best_res = res;
                best_it = it;
                best_u.copy_from_slice(&self.u);
                best_lam = self.lam;
            } else if it > best_it + STAGNATION_ITERATIONS {
                break;
            }
            if res > 1e8 {
                return Err(StepFailure::NoConvergence(format!(
                    "residual diverged ({res:.3e} F_ref) at iteration {it}"
                )));
            }
            if it > 0 && it % self.s.refactor_every == 0 && !refactored {
                // poor contraction: refactor with the secant of the current iterate
                self.factor_current().map_err(StepFailure::Fatal)?;
                self.factored_at = None;
                refactored = true;
                aa.reset();
            }
            let t = Instant::now();
            let factor_id = self.system.factorizations;
            let corrected = match self.tangent.as_mut().filter(|_| newton || tail) {
                Some(tc) => tc
                    .prepare(
                        self.model,
                        &mut self.system,
                        &self.factored,
                        factor_id,
                        lock,
                    )
                    .map_err(StepFailure::Fatal)?,
                None => false,
            };
            self.du_ii.copy_from_slice(&self.r);
            self.system
                .solve_in_place(&mut self.du_ii, 1)
                .map_err(|e| StepFailure::Fatal(e.into()))?;
            self.du_t.copy_from_slice(&self.du_i);
            if let (true, Some(tc)) = (corrected, self.tangent.as_ref()) {
                tc.apply(self.model, &mut self.du_ii);
                tc.apply(self.model, &mut self.du_t);
            }
            self.timings.solve += t.elapsed().as_secs_f64();
            let dl =
                bordered_load_increment(&self.h, &self.du_t, &self.du_ii, g).map_err(|den| {
                    StepFailure::NoConvergence(format!(
                        "{} constraint is singular (h·K⁻¹f̂ = {den:.3e}) at iteration {it}",
                        con.kind().name()
                    ))
                })?;
            for e in 0..n {
                x[e] = self.u[e];
                f[e] = self.du_ii[e] + dl * self.du_t[e];
            }
            x[n] = self.lam * scale_l;
            f[n] = dl * scale_l;
            if newton || tail {
                for ((o, a), b) in next.iter_mut().zip(&x).zip(&f) {
                    *o = a + b;
                }
            } else {
                aa.next(&x, &f, &mut next);
            }
            self.u.copy_from_slice(&next[..n]);
            self.lam = next[n] / scale_l;
        }
        // a step whose residual stagnated within LOOSE_FACTOR of the tolerance is accepted at its
        // best iterate and counted as loose (a contact on its envelope can make the iteration
        // cycle just above the tolerance) — provided it improved on a loose starting state:
        // otherwise loose steps pile up, the residual creeping to the bound, and every later step
        // of this control fails (seen on AE8 under CMOD control after cracks spread)
        // (the last resort of a run asks no progress, within a wider bound: `ladder.rs`)
        let improved = start_res <= self.s.tolerance
            || best_res < LOOSE_PROGRESS * start_res
            || self.last_resort;
        if best_res <= loose_bound(self.s.tolerance, self.last_resort) && improved {
            // (a loose step keeps the damages its attempt held: an admissible irreversible state
            // whose residual is within the loose bound; they are counted with the released ones)
            self.timings.held_bonds += self.model.held();
            self.u.copy_from_slice(&best_u);
            self.lam = best_lam;
            self.evaluate_current(lock);
            return Ok(Converged {
                iterations: best_it,
                residual: best_res,
                loose: true,
            });
        }
        Err(StepFailure::NoConvergence(format!(
            "no convergence within {} iterations (best residual {best_res:.3e} F_ref, last {:.3e}, constraint residual {:.3e}, {} damaging / {} slipping contacts)",
            self.s.max_iterations.min(best_it + STAGNATION_ITERATIONS), last_res, last_g, last_active.0, last_active.1
        )))
    }

    /// A step converged with the damage lock is accepted only if the state is an equilibrium of
    /// the unlocked laws too (the lock may not leave damage that the final displacements do not
    /// produce): re-evaluated without the lock, the residual must stay within the loose bound.
    pub(super) fn unlocked_equilibrium(&mut self, c: Converged) -> Result<Converged, StepFailure> {
        self.evaluate_current(false);
        for e in 0..self.n {
            self.r[e] = self.lam * self.model.load[e] + self.model.dead_load[e] - self.f_int[e];
        }
        let (rt, rr) = self.residual_norms();
        let res = rt.max(rr / self.model.mean_radius) / self.f_ref();
        if res <= loose_bound(self.s.tolerance, self.last_resort) {
            Ok(Converged {
                residual: res,
                loose: c.loose || res > self.s.tolerance,
                ..c
            })
        } else {
            Err(StepFailure::NoConvergence(format!(
                "the damage-locked solution is not an equilibrium of the unlocked laws (residual {res:.3e} F_ref)"
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bordered_increment_satisfies_the_linearised_constraint() {
        let h = [0.5, -1.0, 2.0];
        let (du_i, du_ii) = ([1.0, 0.25, 0.75], [0.1, -0.3, 0.05]);
        let g = 0.02;
        let dl = bordered_load_increment(&h, &du_i, &du_ii, g).unwrap();
        let lin: f64 = g + h
            .iter()
            .zip(du_ii.iter().zip(&du_i))
            .map(|(a, (b, c))| a * (b + dl * c))
            .sum::<f64>();
        assert!(lin.abs() < 1e-15, "{lin}");
        // a constraint orthogonal to K⁻¹f̂ cannot control the load
        assert!(bordered_load_increment(&[1.0, -1.0], &[1.0, 1.0], &[0.0, 0.0], 0.0).is_err());
        assert!(bordered_load_increment(&[0.0, 0.0], &[1.0, 1.0], &[0.0, 0.0], 0.0).is_err());
    }
}

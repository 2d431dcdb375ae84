//! Snap-through by a preconditioned relaxation: the pseudo-dynamics of a dynamic jump with a
//! stiffness matrix as its mass, `M v̇ = r`, integrated with momentum (heavy ball) and restarts,
//! the loading plate held by the bordered solve of the step iteration.
//!
//! `M` is assembled from the stiffnesses the explicit masses are made of
//! ([`mass_stiffness`]: every bond's secant but at least a tenth of its elastic value, the elastic
//! value of a plastic law, [`crate::law::Law::is_plastic`]) and refactored every [`REFACTOR_CYCLES`] cycles or when the
//! residual grows three cycles running. With the diagonal masses of Eq. 8 the slowest mode of a
//! cracked beam takes thousands of cycles (tens of thousands with the stiff bond K = 5); with
//! `M` every mode that kept its stiffness relaxes within a cycle and only the contacts that
//! changed since the factorization are slow. The floor bounds how much stiffer than its mass a
//! contact can become (a crack that closes, a yielded bar that unloads), which the explicit
//! update could not take. A cycle: `v ← β v + M⁻¹ r` (with the plate's `δλ`), `u ← u + v`; the
//! momentum is dropped (`β = 0`) when the motion runs against the unbalanced force. The laws are
//! committed whenever a damage has grown by [`SUB_COMMIT`] (as in the explicit relaxation), so
//! that the history follows the motion.
//!
//! Decision: it is the second choice of a jump, after the explicit relaxation has taken
//! [`super::Settings::jump_cycles`] cycles. On AE10 with K = 5 (seed 1) it took the run to
//! 2 mm in 367 s against 4,293 s to 1.05 mm, on the same curve within 1.3 % of load where both
//! went (to 0.66 mm); on AE8 (K = 0.001) its jumps end with more contacts damaged (77 against
//! 49 after the first jump: its larger steps damage the neighbours of the running crack before
//! they unload), and the path after them took 1.25–1.9 times the steps and iterations (seeds 1
//! and 2).

use super::iteration::{bordered_load_increment, constraint_round_off, LOOSE_FACTOR};
use super::{Converged, State};
use crate::explicit::masses::{mass_stiffness, MassScaling};
use crate::implicit::constraint::Constraint;
use std::time::Instant;

/// Damage growth over the committed state at which the laws are committed within the motion.
const SUB_COMMIT: f64 = 0.05;

/// Momentum of the heavy-ball update.
const MOMENTUM: f64 = 0.8;

/// Cycles between refactorizations of the mass (the current secant).
const REFACTOR_CYCLES: usize = 25;

/// Cycles without a 1 % improvement of the residual after which the relaxation has stalled.
const STALL_CYCLES: usize = 300;

/// A relaxation still gaining at its cycle cap may go on to this multiple of the cap.
const EXTENSION: usize = 4;

impl State<'_> {
    /// Factor the mass of the relaxation: the stiffnesses of the explicit masses (Eq. 8 and
    /// [`mass_stiffness`]: the secant, at least a tenth of the elastic value; the elastic value
    /// of a plastic law, which unloads with it), and `K₀⁻¹ f̂` into `du_i`.
    fn factor_mass(&mut self) -> Result<(), crate::error::SolverError> {
        let t = Instant::now();
        let floor = MassScaling::default().stiffness_floor;
        self.system
            .assemble_with(self.model, |i| mass_stiffness(i, floor));
        self.timings.assembly += t.elapsed().as_secs_f64();
        self.factor_assembled()
    }

    /// Relax from `(u0, λ0)` with the plate moved by `dtau` under `con` to an equilibrium of
    /// the unlocked laws (residual below the step tolerance). Returns the cycles and the final
    /// residual; the model is left at the new state (committed by the caller).
    pub(super) fn settle(
        &mut self,
        step: usize,
        con: &Constraint,
        dtau: f64,
        u0: &[f64],
        lam0: f64,
    ) -> Result<Converged, String> {
        let n = self.n;
        self.u.copy_from_slice(u0);
        self.lam = lam0;
        let mut v = vec![0.0; n];
        let mut v_lam = 0.0;
        let mut since_factor = usize::MAX;
        let mut last_res = f64::INFINITY;
        let mut growing = 0usize;
        let (mut best_res, mut best_it) = (f64::INFINITY, 0usize);
        let max_cycles = self.s.jump.settle_cycles;
        let hard_cap = max_cycles.saturating_mul(EXTENSION);
        for it in 0..=hard_cap {
            let ev = self.evaluate_current(false);
            if ev.damage_growth > SUB_COMMIT {
                self.model.commit();
            }
            for e in 0..n {
                self.r[e] = self.lam * self.model.load[e] + self.model.dead_load[e] - self.f_int[e];
            }
            let g = con.value_and_gradient(self.model, &self.u, u0, &mut self.h) - dtau;
            let (rt, rr) = self.residual_norms();
            let fref = self.f_ref();
            let res = rt.max(rr / self.model.mean_radius) / fref;
            if !res.is_finite() || res > 1e6 {
                return Err(format!(
                    "the relaxation diverged at cycle {it} (residual {res:.3e})"
                ));
            }
            if self.trace_iterations {
                eprintln!(
                    "    settle {step} cycle {it}: res {res:.3e} damaging {}",
                    ev.damaging
                );
            }
            // the plate constraint as in the step iteration: relative to the push, with the
            // round-off floor of hᵀu
            let round_off = constraint_round_off(&self.h, &self.u);
            let gtol = (1e-10 * dtau.abs()).max(round_off);
            let balanced = rt <= self.s.tolerance * fref
                && rr <= self.s.tolerance * fref * self.model.mean_radius
                && g.abs() <= gtol;
            if res < 0.99 * best_res {
                (best_res, best_it) = (res, it);
            }
            // a residual that stopped falling within the loose bound of the step iteration is
            // accepted as loose (contacts sliding on their friction envelope make it creep);
            // above that bound the relaxation goes on (it can stall for a while and then fall)
            // past its cycle cap a relaxation that still gains goes on, to its first stall
            // (Bažant–Kazemi d = 60.96 mm seed 2 at its maximum: 2.6e-4 at the cap, the best at
            // cycle 2,976 of 3,000, and the run ended)
            let past_cap = it >= max_cycles && (it > best_it + STALL_CYCLES || it >= hard_cap);
            let stalled = past_cap || it > best_it + STALL_CYCLES;
            let loose = stalled && res <= LOOSE_FACTOR * self.s.tolerance && g.abs() <= gtol;
            if it > 0 && (balanced || loose) {
                self.factored_at = None;
                return Ok(Converged {
                    iterations: it,
                    residual: res,
                    loose: !balanced,
                });
            }
            if past_cap {
                break;
            }
            if crate::interrupt::requested() {
                return Err("interrupted".to_string());
            }
            growing = if res > last_res { growing + 1 } else { 0 };
            last_res = res;
            if since_factor >= REFACTOR_CYCLES || growing >= 3 {
                self.factor_mass().map_err(|e| e.to_string())?;
                since_factor = 0;
                growing = 0;
            }
            since_factor += 1;
            let t = Instant::now();
            self.du_ii.copy_from_slice(&self.r);
            self.system
                .solve_in_place(&mut self.du_ii, 1)
                .map_err(|e| e.to_string())?;
            self.timings.solve += t.elapsed().as_secs_f64();
            let dl = bordered_load_increment(&self.h, &self.du_i, &self.du_ii, g)
                .map_err(|_| format!("the plate constraint is singular at cycle {it}"))?;
            // restart when the motion goes against the unbalanced force (uphill)
            let uphill: f64 = v.iter().zip(&self.r).map(|(a, b)| a * b).sum();
            let beta = if uphill < 0.0 { 0.0 } else { MOMENTUM };
            let step_of = self.du_ii.iter().zip(&self.du_i);
            for ((ve, ue), (a, b)) in v.iter_mut().zip(self.u.iter_mut()).zip(step_of) {
                *ve = beta * *ve + a + dl * b;
                *ue += *ve;
            }
            v_lam = beta * v_lam + dl;
            self.lam += v_lam;
        }
        Err(format!(
            "the relaxation did not settle (residual {last_res:.3e}, the best {best_res:.3e} at cycle {best_it})"
        ))
    }
}

//! Snap-through by a dynamic jump: explicit relaxation (Eq. 8 masses, Underwood's adaptive
//! damping) from a pushed loading plate to the next static equilibrium, where no control follows
//! the path.

use super::{State, Timings};
use crate::implicit::constraint::{Constraint, ControlKind};

/// Unbalanced-force ratio (in F_ref) at which the dynamic relaxation of a jump stops; the
/// secant iteration at the reached plate position removes the rest (1e-5 took four times the
/// cycles on AE8, most of them in the slow tail of the damped relaxation).
pub const JUMP_TOLERANCE: f64 = 1e-3;

/// The limits of a jump's explicit relaxation ([`super::Settings::jump`]); the defaults are the
/// production values, a test may tighten them to reach the branches a large model reaches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JumpLimits {
    /// Unbalanced-force ratio at which the relaxation stops ([`JUMP_TOLERANCE`]).
    pub tolerance: f64,
    /// A relaxation that stalls below this multiple of the tolerance is handed to the static
    /// completion (further off, it gives way to the preconditioned relaxation unless it is the
    /// jump's last resort), and stands as a loose step when that does not converge (10).
    pub near_miss: f64,
    /// A relaxed state the static completion could not finish is relaxed on to
    /// `tolerance / tighter` before it stands (10).
    pub tighter: f64,
    /// Cycle cap of one stage of the explicit relaxation (400,000).
    pub max_cycles: usize,
    /// Cycle cap of the preconditioned relaxation (`settle.rs`; 3,000); one still gaining at the
    /// cap goes on to its first stall, at most four times the cap.
    pub settle_cycles: usize,
    /// Cycles without a 1 % better ratio after which the relaxation has stalled (50,000).
    pub stall_cycles: usize,
    /// The same for the adaptive damping, after which the local damping takes the motion on
    /// (2,000). On AE10 with K = 5 (seed 1) the adaptive damping of the later jumps reached 1e-2
    /// in about 550 cycles, then rose to 0.08–0.29 as the crack ran and stayed there to its cap
    /// of 10,000 cycles, where the local damping brought it to 1e-2 within 4–60 cycles. The
    /// jump's last relaxation (after the preconditioned one failed) keeps the full
    /// `stall_cycles` window: on the small notched beam with a one-cycle hand-over every such
    /// jump failed (32 of 32), with the full window they go through.
    pub adaptive_stall_cycles: usize,
    /// The same for the relaxation on of a state whose static completion failed (5,000): it
    /// only tidies a state that stands anyway. With the full window, the relaxations on of
    /// Bažant–Kazemi d = 40.64 mm seed 2 on its re-hardening tied arch (steps 1,717–1,722, 0.94
    /// mm) crept at 7e-4 – 1e-3 for 50,000 cycles each, 52,000–54,000 cycles per jump, and
    /// stood at about the ratio they started from.
    pub relax_on_stall_cycles: usize,
    /// The relaxation is first taken to this multiple of the tolerance (with the kinetic energy
    /// at that multiple of the stored energy), and its static completion tried from there; the
    /// relaxation goes on to the tolerance only when that fails (10; at most 1 = off). The
    /// static completion takes a few secant iterations where the slow tail of the damped
    /// relaxation takes thousands of cycles (AE10 with K = 5, seed 1: most jumps took 10,000
    /// cycles of adaptive and 10,000 of local damping before a completion that converged).
    pub early_completion: f64,
    /// Masses of the first relaxation (Eq. 8 from the secants, at least a tenth of the elastic
    /// stiffness); one that diverges restarts with the elastic masses, then twice those.
    pub masses: crate::explicit::masses::MassScaling,
}

impl Default for JumpLimits {
    fn default() -> Self {
        JumpLimits {
            tolerance: JUMP_TOLERANCE,
            near_miss: 10.0,
            tighter: 10.0,
            max_cycles: 400_000,
            settle_cycles: 3_000,
            stall_cycles: 50_000,
            adaptive_stall_cycles: 2_000,
            relax_on_stall_cycles: 5_000,
            early_completion: 10.0,
            masses: crate::explicit::masses::MassScaling::default(),
        }
    }
}

/// The state a jump starts from: the committed histories (the relaxations commit as they go)
/// and the iterate.
struct Start {
    committed: Vec<(crate::law::History, f64)>,
    u: Vec<f64>,
    lam: f64,
}

impl Start {
    fn take(st: &State<'_>) -> Start {
        Start {
            committed: st
                .model
                .interactions
                .iter()
                .map(|i| (i.committed, i.committed_stored))
                .collect(),
            u: st.u.clone(),
            lam: st.lam,
        }
    }

    /// The committed histories of the start, the trial state rolled back to them.
    fn restore_histories(&self, st: &mut State<'_>) {
        for (i, &(h, stored)) in st.model.interactions.iter_mut().zip(&self.committed) {
            i.committed = h;
            i.committed_stored = stored;
        }
        st.model.rollback();
    }

    fn restore(&self, st: &mut State<'_>) {
        self.restore_histories(st);
        st.stand_at(&self.u, self.lam);
    }
}

impl State<'_> {
    /// The iterate `(u, λ)` becomes the current state, evaluated from the committed histories
    /// (the next solve refactors).
    fn stand_at(&mut self, u: &[f64], lam: f64) {
        self.u.copy_from_slice(u);
        self.lam = lam;
        self.evaluate_current(false);
        self.factored_at = None;
    }

    /// Dynamic jump: the loading plate is pushed by `push` beyond its current position and the
    /// model relaxed by the explicit scheme (Eq. 8 masses, adaptive damping; SPEC §6), the laws
    /// committed whenever a damage has grown by 0.05, to the next static equilibrium, which the
    /// secant iteration then completes at the plate position reached (so that the next step starts
    /// from equilibrium: from the relaxation's residual, the energy balance of that step was off
    /// by up to 1.9e-3 W on AE0, where the limits of the last halving level are waived). Returns
    /// the cycles plus iterations and the final residual; the model is left at the new state
    /// (committed by the caller).
    ///
    /// The explicit relaxation may take [`super::Settings::jump_cycles`] cycles per stage; a jump it has
    /// not finished by then (or that fails) is done again from its start by the preconditioned
    /// relaxation ([`State::settle`]), and if that fails too, by the explicit relaxation without
    /// that limit. After the first jump done by the preconditioned relaxation, the later jumps of
    /// the run start with it.
    pub(super) fn snap_through(
        &mut self,
        step: usize,
        push: f64,
        peak: f64,
    ) -> Result<(usize, f64), String> {
        // a model whose relaxation outlasted the limit once (the stiff bond) does so at every
        // jump: the later jumps skip the explicit relaxation
        let budget = if self.settle_first {
            0
        } else {
            self.s.jump_cycles
        };
        let start = Start::take(self);
        let max_cycles = self.s.jump.max_cycles;
        let explicit = if budget > 0 {
            self.relax_explicitly(step, push, peak, budget.min(max_cycles), false, false)
        } else {
            Err("no explicit relaxation".to_string())
        };
        let slow = match explicit {
            Ok(done) => return Ok(done),
            Err(e) => e,
        };
        start.restore(self);
        let hold = Constraint::gauge(ControlKind::LoadPoint, &self.model.deflection, self.n);
        let trace = std::env::var_os("RCDEM_TRACE").is_some();
        // the jump's time is one phase: the laws, solves and factorizations of the relaxation
        // are not booked in theirs (as those of the explicit relaxation are not)
        let phases = self.timings;
        let settled = self.settle(step, &hold, push, &start.u, start.lam);
        self.timings = Timings {
            assembly: phases.assembly,
            factorization: phases.factorization,
            solve: phases.solve,
            laws: phases.laws,
            ..self.timings
        };
        match settled {
            Ok(c) => {
                self.timings.settled_jumps += 1;
                self.settle_first = true;
                if trace {
                    eprintln!("jump {step}: settled in {} cycles ({slow})", c.iterations);
                }
                self.factored_at = None;
                Ok((budget.min(max_cycles) + c.iterations, c.residual))
            }
            Err(e) if budget < max_cycles => {
                if trace {
                    eprintln!("jump {step}: {e}; relaxed explicitly without a cycle limit");
                }
                start.restore(self);
                let restarts = self.timings.jump_restarts;
                // once a last relaxation of the run needed the elastic masses, the later ones
                // start with them: after AE10 K = 5 seed 2's step 1,377 the beam collapses by
                // jumps whose secant-mass relaxations ring the same way, 100,000 cycles each
                let elastic = self.timings.elastic_mass_retries > 0;
                let mut last = self.relax_explicitly(step, push, peak, max_cycles, true, elastic);
                if let Err(first) = &last {
                    if !elastic
                        && self.timings.jump_restarts == restarts
                        && !crate::interrupt::requested()
                    {
                        // it did not diverge, so it never left the secant masses: once more with
                        // the elastic masses, which bound every stiffness a contact can regain
                        // (AE10 with K = 5, seed 2, step 1,377: with the secant masses the
                        // adaptive damping stalled at a ratio of 1.19 after 50,008 cycles, the
                        // bar segments at 1e4 N each, and the local damping ended at 1.95e-2
                        // with the load fallen from 35.3 to 24.3 kN; with the elastic masses the
                        // relaxation converged in 586 cycles at 35.9 kN)
                        start.restore(self);
                        self.timings.elastic_mass_retries += 1;
                        if trace {
                            eprintln!("jump {step}: {first}; again with the elastic masses");
                        }
                        last = self
                            .relax_explicitly(step, push, peak, max_cycles, true, true)
                            .map_err(|again| {
                                format!("{first}; again with the elastic masses: {again}")
                            });
                    }
                }
                if last.is_err() {
                    // the run ends at the start of the jump: its histories as they were
                    start.restore(self);
                }
                last.map_err(|e2| format!("{e2} (the preconditioned relaxation: {e})"))
            }
            Err(e) => {
                start.restore(self);
                Err(format!("{slow}; the preconditioned relaxation: {e}"))
            }
        }
    }

    /// The jump by the explicit relaxation with at most `max_cycles` cycles per stage;
    /// `last_resort`: the jump's last relaxation, nothing of the jump is tried after it (if it
    /// fails, the step goes to the run's last resort, `ladder.rs`, or the run ends) but its
    /// repetition with the elastic masses; `elastic_masses`: the masses start at the elastic
    /// stiffnesses (the second rung of the restart ladder below) instead of the secants.
    fn relax_explicitly(
        &mut self,
        step: usize,
        push: f64,
        peak: f64,
        max_cycles: usize,
        last_resort: bool,
        elastic_masses: bool,
    ) -> Result<(usize, f64), String> {
        use crate::explicit::{loading::Loading, masses::MassScaling, relax, Damping, Dynamics};
        let loading = Loading::from_model(self.model).map_err(|e| e.to_string())?;
        let mut dy = Dynamics::loaded(self.model, &loading);
        let start = Start::take(self);
        let limits = self.s.jump;
        let stop = relax::Stop {
            tolerance: limits.tolerance,
            max_cycles,
            peak,
            force_scale: self.f_scale,
            moment_arm: self.model.mean_radius,
            divergence: 1e6,
            sub_commit: Some(0.05),
            stall_cycles: limits.stall_cycles.min(max_cycles),
            abort_on_limits: None,
        };
        // Decision: Underwood's adaptive viscous damping, not Cundall's local damping. Measured
        // on AE8 to 0.4 mm: 540–640 cycles per jump instead of 6,000–50,000, and the energy the
        // damping takes 0.002 J instead of hundreds of mJ (local damping brakes in proportion to
        // the force, so it dissipates through every cycle of the slow approach to equilibrium).
        // masses from the secants (at least a tenth of the elastic stiffness); a relaxation that
        // diverges is started again with the elastic masses, then with twice those (as the
        // explicit solver's own dynamic increments): cracks that close during the jump bring
        // their elastic stiffness back at once
        let masses = [
            limits.masses,
            MassScaling {
                stiffness_floor: 1.0,
                ..MassScaling::default()
            },
            MassScaling {
                stiffness_floor: 1.0,
                mass_factor: 2.0,
                ..MassScaling::default()
            },
        ];
        let mut r = relax::Relaxed::default();
        // where the standing relaxation is held up: the body with the largest unbalanced force
        let mut held = String::new();
        let first = usize::from(elastic_masses);
        for (k, m) in masses.iter().enumerate().skip(first) {
            if k > first {
                start.restore(self);
                self.timings.jump_restarts += 1;
            }
            dy.u.copy_from_slice(&self.u);
            let defl = self.model.deflection.value(&self.u);
            loading.apply(defl + push, &mut dy.u);
            dy.f_ext.copy_from_slice(&self.model.dead_load);
            self.evaluate_current(false);
            dy.set_masses(self.model, m, 1.0);
            dy.rest();
            // the adaptive damping hands the motion to the local damping after
            // `adaptive_stall_cycles` without progress; the jump's last relaxation keeps it to
            // the full stall window (AE10 seed 1 at f2630af, step 1,269, 41.38 kN: the local
            // damping ended at 2.3e-2 after 52,139 cycles, the completion failed and the run
            // ended there, where the build before the early hand-over had completed the run)
            let adaptive_stall = if last_resort {
                stop.stall_cycles
            } else {
                limits.adaptive_stall_cycles.min(stop.stall_cycles)
            };
            let adaptive_stop = relax::Stop {
                stall_cycles: adaptive_stall,
                ..stop
            };
            r = match self.relax_stage(
                step,
                &mut dy,
                &Damping::Adaptive,
                &loading,
                &adaptive_stop,
                r.cycles,
            ) {
                Stage::Completed(done) => return Ok(done),
                Stage::Relaxed(r) => r,
            };
            trace_stage(step, "adaptive damping", &r);
            trace_worst_bodies(step, self.model, &dy, &r);
            if !r.converged {
                held = held_up_at(self.model, &dy);
            }
            if !r.diverged {
                break;
            }
        }
        if !r.converged && !r.diverged {
            // the adaptive damping can stall (seen once, AE8 with K = 5 at 0.22 mm: ratio 0.5
            // after 50,000 cycles): the motion goes on from where it is under local damping
            let local = Damping::Local {
                alpha: 0.8,
                sign: crate::explicit::DampingSign::Trial,
            };
            // where the adaptive damping ended: the histories it committed, the state, the ratio
            let adaptive = (Start::take(self), dy.u.clone(), r, held.clone());
            r = match self.relax_stage(step, &mut dy, &local, &loading, &stop, r.cycles) {
                Stage::Completed(done) => return Ok(done),
                Stage::Relaxed(r) => r,
            };
            trace_stage(step, "local damping", &r);
            trace_worst_bodies(step, self.model, &dy, &r);
            if !r.converged {
                held = held_up_at(self.model, &dy);
            }
            if !r.converged && (r.diverged || r.ratio > adaptive.2.ratio) {
                // the local damping ended further from equilibrium than the adaptive damping
                // (Bažant–Kazemi d = 40.64 mm seed 2 at its running maximum: 5.9e-3 after the
                // adaptive damping, 2.1e-2 after the local damping, and the run ended there): the
                // relaxation goes on from where the adaptive damping ended, its sub-commits undone
                let (histories, u, ended, held_then) = adaptive;
                held = held_then;
                self.timings.local_reverts += 1;
                histories.restore_histories(self);
                dy.u.copy_from_slice(&u);
                dy.rest();
                r = relax::Relaxed {
                    cycles: r.cycles,
                    ..ended
                };
            }
        }
        if crate::interrupt::requested() && !r.converged {
            return Err("the relaxation was interrupted".to_string());
        }
        if r.diverged {
            return Err(format!(
                "the relaxation diverged (unbalanced-force ratio {:.2e} after {} cycles)",
                r.ratio, r.cycles
            ));
        }
        // a relaxation that stalled within `near_miss` of its tolerance is handed to the static
        // completion (AE10 with K = 5, seed 2, at 36.7 kN: the relaxation ended at 1.66e-3 after
        // 100,213 cycles and the run failed there), and may stand without it. A relaxation that
        // ended further off is handed to it too when it was the jump's last resort (the run would
        // end here; Bažant–Kazemi d = 40.64 mm seed 2 at its running maximum: 2.1e-2 after
        // 100,075 cycles) — the state then stands only in static equilibrium. Earlier, such a
        // relaxation gives way to the preconditioned one, as it always has.
        let near = r.converged || r.ratio <= limits.near_miss * limits.tolerance;
        if !near && !last_resort {
            return Err(format!(
                "the relaxation ended at an unbalanced-force ratio {:.2e} after {} cycles ({held})",
                r.ratio, r.cycles
            ));
        }
        match self.complete_statically(step, &dy.u, r.load) {
            Ok(c) => {
                if !r.converged {
                    self.timings.completed_stalls += 1;
                    if std::env::var_os("RCDEM_TRACE").is_some() {
                        eprintln!(
                            "jump {step}: completed statically from a relaxation at {:.2e}",
                            r.ratio
                        );
                    }
                }
                Ok((r.cycles + c.iterations, c.residual))
            }
            Err(e) if !near => Err(format!(
                "the relaxation ended at an unbalanced-force ratio {:.2e} after {} cycles \
                 ({held}), and its static completion failed: {}",
                r.ratio,
                r.cycles,
                e.describe()
            )),
            Err(_) => {
                // the relaxed state stands, relaxed on to a tenth of the tolerance first: the
                // next step removes what residual is left, and the energy balance of that step is
                // off by the work of it (AE0 seed 1 at 5.2 kN: 3.6e-3 W from a state left at 1e-3).
                // A relaxation that stalled within `near_miss` of the tolerance stands too, as a
                // loose step with its ratio recorded (Bažant–Kazemi d = 40.64 mm, seed 1, at
                // 5.91 kN: 3.1e-3 after 112,778 cycles, where the static path had ended under every
                // control and the run stopped at its running maximum)
                let (du, dlam) = (dy.u.clone(), r.load);
                // the histories of the relaxed state: the relaxation on commits as it goes
                let relaxed = Start::take(self);
                let tight = relax::Stop {
                    tolerance: limits.tolerance / limits.tighter,
                    stall_cycles: limits.relax_on_stall_cycles.min(stop.stall_cycles),
                    ..stop
                };
                let more = relax::relax(
                    self.model,
                    &mut dy,
                    &Damping::Adaptive,
                    Some(&loading),
                    &tight,
                );
                let cycles = r.cycles + more.cycles;
                if !more.diverged && (more.converged || more.ratio < r.ratio) {
                    // converged, or moved on without reaching the tighter tolerance (a crack
                    // still running): its end state stands, with the histories it committed
                    self.stand_at(&dy.u, more.load);
                    self.timings.stood_relaxed_on += 1;
                    if std::env::var_os("RCDEM_TRACE").is_some() {
                        eprintln!(
                            "jump {step}: stands at the end of its relaxation on (ratio {:.2e})",
                            more.ratio
                        );
                    }
                    return Ok((cycles, more.ratio));
                }
                // the relaxed state stands with its own histories: the damage that the relaxation
                // on committed must be undone with it (else the state's stored energy and the
                // dissipation of a later one add up to more than the work: Bažant–Kazemi
                // d = 40.64 mm seed 1, jump 673, the damping's share of the balance −0.137 J)
                relaxed.restore_histories(self);
                self.stand_at(&du, dlam);
                self.timings.stood_relaxed += 1;
                if std::env::var_os("RCDEM_TRACE").is_some() {
                    eprintln!(
                        "jump {step}: stands at its relaxed state (ratio {:.2e}; relaxed on: {:.2e})",
                        r.ratio, more.ratio
                    );
                }
                Ok((cycles, r.ratio))
            }
        }
    }
}

/// How one damping stage of a jump's relaxation ended: completed statically from the completion
/// bound (cycles plus iterations, residual), or relaxed (to its tolerance or not).
enum Stage {
    Completed((usize, f64)),
    Relaxed(crate::explicit::relax::Relaxed),
}

impl State<'_> {
    /// One damping stage of a jump's relaxation under `stop`, after `before` cycles of the
    /// jump: first to the completion bound ([`JumpLimits::early_completion`]) and the static
    /// completion tried there, then on to the tolerance within the stage's cycle cap. The
    /// relaxation to the bound is the start of the one to the tolerance (the same motion, from
    /// where it is: only its stall and divergence counts start again after the failed
    /// completion), so the stage ends much as it would without the bound unless the completion
    /// converges.
    fn relax_stage(
        &mut self,
        step: usize,
        dy: &mut crate::explicit::Dynamics,
        damping: &crate::explicit::Damping,
        loading: &crate::explicit::loading::Loading,
        stop: &crate::explicit::relax::Stop,
        before: usize,
    ) -> Stage {
        use crate::explicit::relax::{relax, Relaxed, Stop};
        let bound = self.s.jump.early_completion;
        let with_before = |r: Relaxed| Relaxed {
            cycles: before + r.cycles,
            ..r
        };
        if bound <= 1.0 {
            return Stage::Relaxed(with_before(relax(
                self.model,
                dy,
                damping,
                Some(loading),
                stop,
            )));
        }
        let coarse = Stop {
            tolerance: bound * stop.tolerance,
            ..*stop
        };
        let r = with_before(relax(self.model, dy, damping, Some(loading), &coarse));
        if !r.converged {
            return Stage::Relaxed(r);
        }
        trace_stage(step, "to the completion bound", &r);
        if let Some(done) = self.complete_early(step, dy, &r) {
            return Stage::Completed(done);
        }
        let rest = Stop {
            max_cycles: stop.max_cycles.saturating_sub(r.cycles - before),
            ..*stop
        };
        let more = relax(self.model, dy, damping, Some(loading), &rest);
        Stage::Relaxed(Relaxed {
            cycles: r.cycles + more.cycles,
            peak_kinetic: r.peak_kinetic.max(more.peak_kinetic),
            sub_commits: r.sub_commits + more.sub_commits,
            laws_s: r.laws_s + more.laws_s,
            integrate_s: r.integrate_s + more.integrate_s,
            ..more
        })
    }

    /// The static completion of a relaxed state `(u, λ)`: it stands (evaluated from the
    /// committed histories) and the secant iteration under the held plate (a load-point step of
    /// size 0 from it) finishes it. The attempt's factorization is dropped either way: it is
    /// not that of the next step, nor of a later attempt from the jump's start.
    fn complete_statically(
        &mut self,
        step: usize,
        u: &[f64],
        lam: f64,
    ) -> Result<super::Converged, super::StepFailure> {
        self.stand_at(u, lam);
        let hold = Constraint::gauge(ControlKind::LoadPoint, &self.model.deflection, self.n);
        let done = self.try_step(step, &hold, 0.0, u, lam, false);
        self.factored_at = None;
        done
    }

    /// The static completion of a relaxation that reached the completion bound
    /// ([`JumpLimits::early_completion`]): the secant iteration under the held plate from the
    /// relaxed state. `Some((cycles + iterations, residual))` when it converged to the step
    /// tolerance (a loose completion is not taken here: the relaxation goes on); otherwise the
    /// trial state is rolled back to the histories the relaxation committed, and the relaxation
    /// goes on from where it is (`dy` is untouched).
    fn complete_early(
        &mut self,
        step: usize,
        dy: &crate::explicit::Dynamics,
        r: &crate::explicit::relax::Relaxed,
    ) -> Option<(usize, f64)> {
        match self.complete_statically(step, &dy.u, r.load) {
            Ok(c) if !c.loose => {
                self.timings.early_completions += 1;
                if std::env::var_os("RCDEM_TRACE").is_some() {
                    eprintln!(
                        "jump {step}: completed statically from {:.2e} after {} cycles ({} iterations)",
                        r.ratio, r.cycles, c.iterations
                    );
                }
                Some((r.cycles + c.iterations, c.residual))
            }
            _ => {
                self.model.rollback();
                None
            }
        }
    }
}

/// One stage of a jump's relaxation, under `RCDEM_TRACE`.
fn trace_stage(step: usize, stage: &str, r: &crate::explicit::relax::Relaxed) {
    if std::env::var_os("RCDEM_TRACE").is_some() {
        eprintln!(
            "jump {step}: {stage}: {} after {} cycles, ratio {:.2e}, load {:.4} kN, kinetic {:.3e} of stored {:.3e} N·mm",
            if r.converged {
                "converged"
            } else if r.diverged {
                "diverged"
            } else if r.stalled {
                "stalled"
            } else {
                "stopped"
            },
            r.cycles,
            r.ratio,
            r.load * 1e-3,
            r.kinetic,
            r.stored
        );
    }
}

/// `|f_ext − f_int|` over the free translational equations of body `b`.
fn unbalanced_force(model: &crate::model::Model, dy: &crate::explicit::Dynamics, b: usize) -> f64 {
    model.dofs.eq[b][..2]
        .iter()
        .filter(|&&e| e != crate::model::FIXED)
        .map(|&e| (dy.f_ext[e] - dy.f_int[e]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Size of the unbalanced force `|f_ext − f_int|` on every particle and bar segment (their free
/// translational equations; the plates' rows hold the loading's reaction), largest first.
fn unbalanced_by_body(
    model: &crate::model::Model,
    dy: &crate::explicit::Dynamics,
) -> Vec<(f64, usize)> {
    let mut rows: Vec<(f64, usize)> = (0..model.particles + model.segments)
        .map(|b| (unbalanced_force(model, dy, b), b))
        .collect();
    rows.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    rows
}

/// Where a relaxation that did not settle is held up, for its error message: the body with the
/// largest unbalanced force, its kind and centre (AE10 with K = 5, seed 2, step 1,377: bar
/// segments, 140–220 N each, where the chain did not settle).
fn held_up_at(model: &crate::model::Model, dy: &crate::explicit::Dynamics) -> String {
    let worst = (0..model.particles + model.segments)
        .map(|b| (unbalanced_force(model, dy, b), b))
        .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
    match worst.as_ref() {
        Some(&(f, b)) => {
            let body = &model.bodies[b];
            format!(
                "largest unbalanced force {f:.3e} N on {} body {b} at ({:.1}, {:.1}) mm",
                body.kind.name(),
                body.x[0],
                body.x[1]
            )
        }
        None => "no free body".to_string(),
    }
}

/// Under `RCDEM_TRACE`, after a stage that did not converge: the five particles or bar
/// segments with the largest unbalanced force, with their kind, centre, speed and how many of
/// their interactions are not broken — where a relaxation that stalls is held up.
fn trace_worst_bodies(
    step: usize,
    model: &crate::model::Model,
    dy: &crate::explicit::Dynamics,
    r: &crate::explicit::relax::Relaxed,
) {
    if r.converged || std::env::var_os("RCDEM_TRACE").is_none() {
        return;
    }
    let eq_of = |b: usize| model.dofs.eq[b];
    let free = |e: usize| e != crate::model::FIXED;
    let rows = unbalanced_by_body(model, dy);
    let mut carrying = vec![0usize; model.bodies.len()];
    let mut total = vec![0usize; model.bodies.len()];
    for i in &model.interactions {
        for b in [i.a, i.b] {
            total[b] += 1;
            carrying[b] += (i.committed.damage < 0.999) as usize;
        }
    }
    for &(f, b) in rows.iter().take(5) {
        let body = &model.bodies[b];
        let e = eq_of(b);
        let speed: f64 = e[..2]
            .iter()
            .filter(|&&e| free(e))
            .map(|&e| dy.v[e].powi(2))
            .sum::<f64>()
            .sqrt();
        let m = if free(e[2]) {
            (dy.f_ext[e[2]] - dy.f_int[e[2]]).abs()
        } else {
            0.0
        };
        eprintln!(
            "jump {step}:   body {b} ({}, radius or half-length {:.2} mm) at ({:.1}, {:.1}) mm: |F| {f:.3e} N, |M| {m:.3e} N·mm, speed {speed:.3e}, {} of {} interactions not broken (D < 0.999)",
            body.kind.name(),
            body.size,
            body.x[0],
            body.x[1],
            carrying[b],
            total[b]
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::explicit::Dynamics;
    use crate::model::{BodyKind, FIXED};
    use crate::scenario::{Reinforcement, Scenario};

    /// The small notched beam with one bar: the message names the bar segment that carries the
    /// largest unbalanced force, its kind, centre and the force; the plates' rows do not count.
    #[test]
    fn the_message_names_the_body_that_holds_up_a_relaxation() {
        let mut s = Scenario::load(std::path::Path::new("tests/data/notched_beam_small.toml"))
            .expect("test scenario");
        s.specimen.notch_depth_mm = 0.0;
        s.reinforcement = vec![Reinforcement {
            y_mm: 5.0,
            x_start_mm: 5.0,
            x_end_mm: 215.0,
            bars: 1,
            diameter_mm: 6.0,
            e_gpa: 200.0,
            yield_mpa: 500.0,
            segment_length_mm: 5.0,
            bond_stiffness_factor: 5.0,
            fck_mpa: 40.0,
        }];
        let (_, _, model) = crate::job::prepare(&s).expect("model");
        let mut dy = Dynamics::new(&model, &[]);
        let eq = |b: usize| model.dofs.eq[b];
        // a particle with 30 N, a bar segment with (120, −160) N: 200 N
        let particle = (0..model.particles)
            .find(|&b| eq(b)[0] != FIXED && eq(b)[1] != FIXED)
            .expect("a free particle");
        let segment = (model.particles..model.particles + model.segments)
            .find(|&b| eq(b)[0] != FIXED && eq(b)[1] != FIXED)
            .expect("a free bar segment");
        assert_eq!(model.bodies[segment].kind, BodyKind::BarSegment);
        dy.f_ext[eq(particle)[0]] = 30.0;
        dy.f_ext[eq(segment)[0]] = 120.0;
        dy.f_int[eq(segment)[1]] = 160.0;
        // a plate row, larger still, is the loading's reaction: not counted
        let plate = model.particles + model.segments;
        if let Some(&e) = eq(plate).iter().find(|&&e| e != FIXED) {
            dy.f_ext[e] = 1e6;
        }
        let x = model.bodies[segment].x;
        let held = held_up_at(&model, &dy);
        assert_eq!(
            held,
            format!(
                "largest unbalanced force 2.000e2 N on bar body {segment} at ({:.1}, {:.1}) mm",
                x[0], x[1]
            )
        );
        let rows = unbalanced_by_body(&model, &dy);
        assert_eq!(rows[1], (30.0, particle), "the particle comes second");
    }
}

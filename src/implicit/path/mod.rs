//! The path-following loop (SPEC §5): steps of secant modified Newton with a constraint, two
//! solves per iteration with one factor, Anderson acceleration, step control with rejection and
//! halving, control switching, the energy audit and per-step records.

use super::constraint::{most_damaged_opening, ControlKind};
use super::tangent::Correction;
use crate::error::SolverError;
use crate::interaction::Kind;
use crate::law::Law;
use crate::model::Model;
use crate::record::StepRecord;
use crate::scenario::{Control, LoadingKind, Scenario};
use crate::system::System;
use faer::Par;
use ladder::{Attempt, StepStart};
use std::time::Instant;

mod branch;
mod checkpoint;
mod iteration;
mod jump;
mod ladder;
mod limits;
mod settle;

pub use checkpoint::PathCheckpoint;
use checkpoint::Walk;
pub use jump::{JumpLimits, JUMP_TOLERANCE};

/// Solver settings (defaults documented on [`crate::scenario::SolverParams`]).
#[derive(Debug, Clone)]
pub struct Settings {
    /// Requested control (`Auto` switches, SPEC §5).
    pub control: Control,
    /// The displacement-type control of `auto`: CMOD for three-point bending, else load point.
    pub base: ControlKind,
    pub tolerance: f64,
    pub max_iterations: usize,
    pub n_opt: usize,
    pub max_new_damaged: usize,
    pub max_damage_increment: f64,
    pub max_steps: usize,
    pub max_deflection: f64,
    pub min_load_fraction: f64,
    /// Load (N) the peak must have reached before `min_load_fraction` can stop the run.
    pub min_load_fraction_after: f64,
    /// Halvings of a failing step before the control is switched (SPEC: 6).
    pub max_halvings: usize,
    /// Anderson memory (0 = plain secant iteration).
    pub anderson: usize,
    /// Lock damage at its running maximum within a step (SPEC §5) from the first attempt.
    pub lock_damage: bool,
    /// When `lock_damage` is off, retry a step that did not converge with the lock (default
    /// off: with Anderson acceleration the retry rescued none of 251 failed attempts on AE0 and
    /// none of 13 on the notched beam, at the cost of a second failed iteration each).
    pub lock_retry: bool,
    /// Refactor the secant matrix every this many iterations within a step.
    pub refactor_every: usize,
    /// The first step goes elastically to this fraction of the first-damage load.
    pub first_step_fraction: f64,
    /// Size of the second step relative to the first.
    pub second_step_ratio: f64,
    /// Optional cap on the step of the displacement-type controls (mm of the controlled gauge).
    pub step_cap: Option<f64>,
    /// Steps a fallback control is kept before the base control (CMOD) is tried again.
    pub fallback_steps: usize,
    /// Under `auto`, cross a snap-through that no control can follow by a dynamic jump.
    pub snap_through: bool,
    /// Cycles each stage of the explicit relaxation of a dynamic jump (adaptive damping, local
    /// damping after a stall, the relaxation on to a tighter tolerance) may take before the jump
    /// is done again from its start by the preconditioned relaxation (`settle.rs`); 0 = that one
    /// at once.
    pub jump_cycles: usize,
    /// Limits of the jump's explicit relaxation.
    pub jump: JumpLimits,
    /// Newton with the consistent tangent of the loading contacts as a Woodbury correction of
    /// the secant factor (`tangent`); off = secant modified Newton.
    pub consistent_tangent: bool,
    /// Hold the damage of a bond that flickers between loading and unloading within an attempt
    /// ([`crate::interaction::Interaction::evaluate`]).
    pub hold_flicker: bool,
    /// A step that no control and no dynamic jump could take is tried once more, as the last
    /// resort of the run, with a wider loose bound (`ladder.rs`); off = the run ends there.
    pub last_resort: bool,
    /// Parallelism of the factorization.
    pub par: Par,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            control: Control::Auto,
            base: ControlKind::LoadPoint,
            tolerance: 1e-6,
            max_iterations: 300,
            n_opt: 10,
            max_new_damaged: 10,
            max_damage_increment: 0.25,
            max_steps: 2000,
            max_deflection: f64::INFINITY,
            min_load_fraction: 0.05,
            min_load_fraction_after: 0.0,
            max_halvings: 6,
            anderson: 5,
            lock_damage: false,
            lock_retry: false,
            refactor_every: 25,
            first_step_fraction: 0.9,
            second_step_ratio: 0.05,
            step_cap: None,
            fallback_steps: 5,
            snap_through: true,
            jump_cycles: JUMP_CYCLES,
            jump: JumpLimits::default(),
            consistent_tangent: false,
            hold_flicker: true,
            last_resort: true,
            par: Par::Seq,
        }
    }
}

impl Settings {
    /// Settings of a scenario's `[solver]` table.
    pub fn from_scenario(s: &Scenario, model: &Model) -> Settings {
        let p = &s.solver;
        let base = if s.loading.kind == LoadingKind::ThreePoint && model.cmod.is_some() {
            ControlKind::Cmod
        } else {
            ControlKind::LoadPoint
        };
        Settings {
            control: p.control,
            base,
            tolerance: p.tolerance,
            max_iterations: p.max_iterations,
            n_opt: p.n_opt,
            max_new_damaged: p.max_new_damaged,
            max_damage_increment: p.max_damage_increment,
            max_steps: p.max_steps,
            max_deflection: p.max_deflection_mm,
            min_load_fraction: p.min_load_fraction,
            min_load_fraction_after: p.min_load_fraction_after_kn * 1e3,
            consistent_tangent: p.consistent_tangent,
            ..Settings::default()
        }
    }
}

/// Receives every converged step as it is accepted (writes files as the run goes).
pub trait Observer {
    /// Called after each accepted step; `u` is the converged displacement vector.
    fn on_step(
        &mut self,
        model: &Model,
        u: &[f64],
        record: &StepRecord,
        new_peak: bool,
    ) -> Result<(), SolverError>;

    /// Whether this observer takes checkpoints at all. If so, the implicit solver captures the
    /// state before every step (and keeps it through the step, for a stop inside it).
    fn keeps_checkpoints(&self) -> bool {
        false
    }

    /// Whether a checkpoint of the state before `next_step` is wanted now (`stopping`: the run
    /// was asked to stop and ends before that step); asked before every step when
    /// [`Observer::keeps_checkpoints`].
    fn wants_checkpoint(&mut self, _next_step: usize, _stopping: bool) -> bool {
        false
    }

    /// A checkpoint asked for by [`Observer::wants_checkpoint`], or the one before a step that a
    /// stop request ended inside (a dynamic jump).
    fn on_checkpoint(&mut self, _checkpoint: &PathCheckpoint) -> Result<(), SolverError> {
        Ok(())
    }
}

/// An observer that keeps nothing (tests keep the records of [`Outcome`]).
pub struct NoObserver;

impl Observer for NoObserver {
    fn on_step(
        &mut self,
        _: &Model,
        _: &[f64],
        _: &StepRecord,
        _: bool,
    ) -> Result<(), SolverError> {
        Ok(())
    }
}

/// The iteration count steps are sized for rises above n_opt at most to this multiple of it.
const MAX_TARGET_FACTOR: f64 = 3.0;

/// The target rises only above this multiple of n_opt (a count that alternates about n_opt,
/// 9 and 11, is step-size control at work, not a floor).
const INSENSITIVE_FACTOR: f64 = 1.3;

/// Seconds per phase, and the work spent on attempts that were rejected.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Timings {
    pub assembly: f64,
    pub factorization: f64,
    pub solve: f64,
    pub laws: f64,
    /// Seconds in dynamic jumps (explicit relaxation across snap-throughs).
    pub jumps: f64,
    /// Step attempts rejected (no convergence or step limits), retries included.
    pub rejected_attempts: usize,
    /// Newton iterations of all attempts, accepted and rejected.
    pub all_iterations: usize,
    /// Attempts where the secant iteration did not converge and Newton on the tangent was tried.
    pub newton_rescues: usize,
    /// Attempts retried with the damage lock, and those the lock made converge.
    pub lock_retries: usize,
    pub lock_rescues: usize,
    /// Bonds whose damage was held after flickering: released at convergence or kept by a loose
    /// step, summed over the attempts.
    pub held_bonds: usize,
    /// Dynamic jumps done by the preconditioned relaxation (`settle.rs`).
    pub settled_jumps: usize,
    /// Jumps whose explicit relaxation ended short of its tolerance (stalled or at its cycle
    /// cap) and whose static completion converged.
    pub completed_stalls: usize,
    /// Jumps whose static completion converged from the completion bound of their relaxation
    /// ([`JumpLimits::early_completion`]), before the relaxation reached its tolerance.
    pub early_completions: usize,
    /// Explicit jump relaxations started again with heavier masses after one diverged.
    pub jump_restarts: usize,
    /// Jump relaxations whose local-damping stage ended further from equilibrium than the
    /// adaptive damping before it, and went back to the adaptive damping's end.
    pub local_reverts: usize,
    /// Jumps whose static completion failed that stood at the end of their relaxation on to a
    /// tighter tolerance (with its histories), and those that stood at the relaxed state (with
    /// the relaxed state's histories).
    pub stood_relaxed_on: usize,
    pub stood_relaxed: usize,
    /// Steps taken by the last resort (`ladder.rs`) after every control and the dynamic jump
    /// had failed.
    pub last_resort_steps: usize,
    /// Dynamic jumps that failed (the step then went to the last resort, or the run ended).
    pub failed_jumps: usize,
    /// Last relaxations of a jump done once more with the elastic masses after they had failed,
    /// without diverging, with the secant masses (from the first, the run's later last
    /// relaxations start with the elastic masses).
    pub elastic_mass_retries: usize,
}

/// Result of a run: the records, the final state, and how it ended.
#[derive(Debug)]
pub struct Outcome {
    pub records: Vec<StepRecord>,
    pub u: Vec<f64>,
    pub load: f64,
    /// True when a stop criterion of the scenario ended the run (deflection or load drop).
    pub completed: bool,
    pub stop_reason: String,
    /// A solver failure, with everything before it kept.
    pub failure: Option<SolverError>,
    pub timings: Timings,
    pub factorizations: usize,
}

impl Outcome {
    /// The stop reason of a run: the scenario's criterion, or "solver failure" when one ended it.
    pub fn stop_reason_of(failure: &Option<SolverError>, criterion: String) -> String {
        if failure.is_some() {
            "solver failure".into()
        } else {
            criterion
        }
    }
}

/// Why a step attempt failed.
#[derive(Debug)]
enum StepFailure {
    NoConvergence(String),
    Limits(String),
    Fatal(SolverError),
}

impl StepFailure {
    /// What went wrong, in words.
    fn describe(&self) -> String {
        match self {
            StepFailure::NoConvergence(m) | StepFailure::Limits(m) => m.clone(),
            StepFailure::Fatal(e) => e.to_string(),
        }
    }
}

/// A converged (not yet committed) step.
struct Converged {
    iterations: usize,
    residual: f64,
    /// Accepted at a stagnated residual within `LOOSE_FACTOR` of the tolerance.
    loose: bool,
}

/// The state carried between steps.
struct State<'a> {
    model: &'a mut Model,
    system: System,
    s: Settings,
    n: usize,
    u: Vec<f64>,
    lam: f64,
    f_int: Vec<f64>,
    r: Vec<f64>,
    h: Vec<f64>,
    du_i: Vec<f64>,
    du_ii: Vec<f64>,
    /// `K_t⁻¹ f̂` of the current iterate.
    du_t: Vec<f64>,
    /// Per-component stiffnesses of every interaction in the factored matrix.
    factored: Vec<[f64; 3]>,
    /// The consistent-tangent correction of the factor (when enabled).
    tangent: Option<Correction>,
    /// The factor holds the secant of the committed state of step `factored_at`.
    factored_at: Option<usize>,
    f_scale: f64,
    peak: f64,
    timings: Timings,
    trace_iterations: bool,
    /// Reject steps that close the crack mouth (auto control with CMOD as the base).
    monotone_cmod: bool,
    /// Size of the assembly (largest extent of the body centres), mm.
    size: f64,
    /// Branch-selection re-solves that failed since the last one that was taken.
    localize_misses: usize,
    /// A jump of this run outlasted the explicit relaxation's cycle limit: the later jumps go
    /// to the preconditioned relaxation at once.
    settle_first: bool,
    /// The step is the last resort of the run (`ladder.rs`): a wider loose bound, no progress
    /// asked of a loose step.
    last_resort: bool,
}

impl<'a> State<'a> {
    fn evaluate(&mut self, u: &[f64], lock: bool) -> crate::model::Evaluation {
        let t = Instant::now();
        let ev = self.model.evaluate(u, lock, &mut self.f_int);
        self.timings.laws += t.elapsed().as_secs_f64();
        ev
    }

    /// Evaluate the laws at the current iterate `self.u`.
    fn evaluate_current(&mut self, lock: bool) -> crate::model::Evaluation {
        let u = std::mem::take(&mut self.u);
        let ev = self.evaluate(&u, lock);
        self.u = u;
        ev
    }

    fn factor_current(&mut self) -> Result<(), SolverError> {
        let t = Instant::now();
        self.system.assemble(self.model, MATRIX_FLOOR);
        for (f, i) in self.factored.iter_mut().zip(&self.model.interactions) {
            *f = i.matrix_stiffness(MATRIX_FLOOR);
        }
        self.timings.assembly += t.elapsed().as_secs_f64();
        self.factor_assembled()
    }

    /// Factor the assembled matrix and solve `K⁻¹ f̂` into `du_i`, each timed in its phase.
    fn factor_assembled(&mut self) -> Result<(), SolverError> {
        let t = Instant::now();
        self.system.factorize()?;
        self.timings.factorization += t.elapsed().as_secs_f64();
        let t = Instant::now();
        self.du_i.copy_from_slice(&self.model.load);
        self.system.solve_in_place(&mut self.du_i, 1)?;
        self.timings.solve += t.elapsed().as_secs_f64();
        Ok(())
    }

    fn residual_norms(&self) -> (f64, f64) {
        let (mut t, mut r) = (0.0, 0.0);
        for (e, v) in self.r.iter().enumerate() {
            if self.model.dofs.is_rotation(e) {
                r += v * v;
            } else {
                t += v * v;
            }
        }
        (t.sqrt(), r.sqrt())
    }

    fn f_ref(&self) -> f64 {
        self.lam.abs().max(self.peak).max(self.f_scale)
    }

    /// Equilibrium under the dead load alone (λ = 0), committed as the starting state.
    fn settle_dead_load(&mut self) -> Result<(), SolverError> {
        let n = self.n;
        for it in 0..self.s.max_iterations {
            self.evaluate_current(false);
            for e in 0..n {
                self.r[e] = self.model.dead_load[e] - self.f_int[e];
            }
            let (rt, rr) = self.residual_norms();
            let fref = self
                .model
                .dead_load
                .iter()
                .map(|v| v * v)
                .sum::<f64>()
                .sqrt()
                .max(self.f_scale);
            if it > 0
                && rt <= self.s.tolerance * fref
                && rr <= self.s.tolerance * fref * self.model.mean_radius
            {
                self.model.commit();
                return Ok(());
            }
            self.du_ii.copy_from_slice(&self.r);
            self.system.solve_in_place(&mut self.du_ii, 1)?;
            for e in 0..n {
                self.u[e] += self.du_ii[e];
            }
        }
        Err(SolverError::NoConvergence {
            step: 0,
            load_kn: 0.0,
            deflection_mm: 0.0,
            reason: "no equilibrium under the dead load".into(),
        })
    }
}

/// Smallest stiffness fraction kept in the matrix (SPEC §5: damage clamped at 1 − 1e−6).
const MATRIX_FLOOR: f64 = 1e-6;

/// Default of [`Settings::jump_cycles`]. The explicit relaxations of AE8 and AE0 (bond
/// K = 0.001) take 340–7,300 cycles and stay as they were; those of the beams with the stiff
/// bond K = 5 took 30,000–130,000 cycles (30–60 s each, 90 % of the run), where the
/// preconditioned relaxation takes 60–400 cycles of a solve and a law update each.
pub const JUMP_CYCLES: usize = 10_000;

/// Halvings of a step's own control before other controls are tried (auto).
const OWN_HALVINGS: usize = 3;

/// Steps over which a path that has not moved counts as crawling (then a dynamic jump is taken).
const CRAWL_STEPS: usize = 10;

/// ... and has dissipated less than this fraction of the mean contact fracture energy 𝒢_I.
const CRAWL_DISSIPATION: f64 = 0.1;

/// Energy audit carried between steps (N·mm).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct Audit {
    /// External work so far.
    work: f64,
    /// `W − E − D − L` so far.
    error: f64,
    /// Energy taken by the damping of dynamic jumps so far, L.
    damped: f64,
}

/// Load per unit `f̂` at which the first interaction starts to damage, slip or yield along
/// `u_base + λ u1` (the linear response `u1` to `f̂`), by bisection on λ; ∞ if none does
/// ([`Model::leaves_elastic`]: the slip of a frictional platen tie does not count).
fn first_damage_load(st: &mut State, u_base: &[f64], u1: &[f64]) -> f64 {
    let mut trial = vec![0.0; u1.len()];
    let mut leaves_elastic = |st: &mut State, lam: f64| {
        for ((t, b), d) in trial.iter_mut().zip(u_base).zip(u1) {
            *t = b + lam * d;
        }
        let ev = st.evaluate(&trial, false);
        st.model.leaves_elastic(&ev)
    };
    let (mut lo, mut hi) = (0.0, st.f_scale.max(1e-9));
    let mut found = false;
    for _ in 0..200 {
        if leaves_elastic(st, hi) {
            found = true;
            break;
        }
        lo = hi;
        hi *= 2.0;
    }
    if !found {
        return f64::INFINITY;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if leaves_elastic(st, mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    lo
}

/// Follow the load path of `model` (SPEC §5). Everything is reported to `obs` as it converges;
/// a failure is returned inside the [`Outcome`] with all records before it.
pub fn run(
    model: &mut Model,
    settings: &Settings,
    obs: &mut dyn Observer,
) -> Result<Outcome, SolverError> {
    follow(model, settings, obs, None)
}

/// Continue the path of a run from its checkpoint: `model` is built as for the run (same
/// scenario and seed, virgin), `settings` are the run's. The steps from
/// [`PathCheckpoint::next_step`] on are those the run would have taken, bit for bit; the
/// [`Outcome`] holds the records of the whole path, the checkpoint's included.
pub fn resume(
    model: &mut Model,
    settings: &Settings,
    obs: &mut dyn Observer,
    checkpoint: PathCheckpoint,
) -> Result<Outcome, SolverError> {
    follow(model, settings, obs, Some(checkpoint))
}

fn follow(
    model: &mut Model,
    settings: &Settings,
    obs: &mut dyn Observer,
    checkpoint: Option<PathCheckpoint>,
) -> Result<Outcome, SolverError> {
    model.check_support()?;
    let n = model.n_eq();
    let n_interactions = model.interactions.len();
    let system = System::new(model, settings.par)?;
    let size = extent(&model.bodies);
    let mut st = State {
        model,
        system,
        s: settings.clone(),
        n,
        u: vec![0.0; n],
        lam: 0.0,
        f_int: vec![0.0; n],
        r: vec![0.0; n],
        h: vec![0.0; n],
        du_i: vec![0.0; n],
        du_ii: vec![0.0; n],
        du_t: vec![0.0; n],
        factored: vec![[0.0; 3]; n_interactions],
        tangent: settings.consistent_tangent.then(|| Correction::new(n)),
        factored_at: None,
        f_scale: 0.0,
        peak: 0.0,
        timings: Timings::default(),
        trace_iterations: std::env::var("RCDEM_TRACE")
            .map(|v| v == "2")
            .unwrap_or(false),
        monotone_cmod: false,
        size,
        localize_misses: 0,
        settle_first: false,
        last_resort: false,
    };
    // force scale: a thousandth of the mean contact strength
    st.f_scale = 1e-3 * st.model.mean_contact_strength().unwrap_or(1.0);
    let mean_g = st.model.mean_fracture_energy().unwrap_or(1.0);
    // equilibrium under the dead load alone (λ = 0), then the elastic response to f̂
    let zero = vec![0.0; n];
    st.evaluate(&zero, false);
    st.factor_current()?;
    st.factored_at = Some(0);
    let u1 = st.du_i.clone();
    if st.model.dead_load.iter().any(|&v| v != 0.0) {
        st.settle_dead_load()?;
    }
    let u_base = st.u.clone();
    let lam_crit = first_damage_load(&mut st, &u_base, &u1);
    st.evaluate(&u_base, false);
    let lam1 = if lam_crit.is_finite() {
        settings.first_step_fraction * lam_crit
    } else {
        1.0
    };
    let gauge_rate = |kind: ControlKind, model: &Model| -> f64 {
        match kind {
            ControlKind::LoadPoint => model.deflection.value(&u1),
            ControlKind::Cmod => model.cmod.as_ref().map(|g| g.value(&u1)).unwrap_or(0.0),
            _ => 0.0,
        }
    };
    let max_disp_step = |kind: ControlKind, model: &Model| (gauge_rate(kind, model) * lam1).abs();

    let auto = settings.control == Control::Auto;
    let start_control = match settings.control {
        Control::Auto => settings.base,
        Control::LoadPoint => ControlKind::LoadPoint,
        Control::Cmod => ControlKind::Cmod,
        Control::Local => ControlKind::Local,
        Control::Dissipation => ControlKind::Dissipation,
    };
    if start_control == ControlKind::Cmod && st.model.cmod.is_none() {
        return Err(SolverError::Model(crate::error::ModelError::Invalid(
            "cmod control needs a beam with a CMOD gauge".into(),
        )));
    }
    // the first step is elastic: always a displacement-type control
    let first_kind = if matches!(start_control, ControlKind::Cmod) {
        ControlKind::Cmod
    } else {
        ControlKind::LoadPoint
    };
    // a dead load is taken as applied gradually before the path starts: its work so far equals
    // the energy stored under it
    let w_dead: f64 = st
        .model
        .interactions
        .iter()
        .map(|i| i.committed_stored)
        .sum();
    let start_walk = Walk {
        current: start_control,
        dtau: max_disp_step(first_kind, st.model),
        first: true,
        records: Vec::new(),
        w_ext: w_dead,
        audit: Audit {
            work: w_dead,
            error: 0.0,
            damped: 0.0,
        },
        damped: 0.0,
        history: Vec::new(),
        last_incr: [0.0; 4],
        hysteresis: false,
        rising: 0,
        back_to_base: 0,
        deflection_peak: 0.0,
        last_control: None,
        n_target: settings.n_opt as f64,
        after_last_resort: false,
    };
    let (first_step, walk) = match checkpoint {
        None => (1, start_walk),
        Some(cp) => (cp.next_step, cp.restore(&mut st)?),
    };
    let Walk {
        mut current,
        mut dtau,
        mut first,
        mut records,
        mut w_ext,
        mut audit,
        mut damped,
        // (load, deflection, dissipation) after each accepted step since the last jump
        mut history,
        // deflection, cmod, dissipation, local opening
        mut last_incr,
        // after leaving dissipation control, wait for the load to fall
        mut hysteresis,
        mut rising,
        mut back_to_base,
        mut deflection_peak,
        // control, whether the step was shrunk, and the iteration count of the last step
        mut last_control,
        // the iteration count the steps are sized for: n_opt, raised to the count a shrink
        // failed to lower (a floor set by a slowly contracting mode, not by the step size)
        mut n_target,
        // the last step was taken by the last resort (`ladder.rs`)
        mut after_last_resort,
    } = walk;
    let mut completed = false;
    let mut stop_reason = String::from("max_steps reached");
    let mut failure = None;

    let keeps_checkpoints = obs.keeps_checkpoints();
    'steps: for step in first_step..=settings.max_steps {
        let stopping = crate::interrupt::requested();
        // the state before this step, kept through the step for a stop inside it (a dynamic
        // jump ends at the stop request, and the step is then not taken); its records are added
        // when it is written
        let mut before = keeps_checkpoints.then(|| {
            let walk = Walk {
                current,
                dtau,
                first,
                records: Vec::new(),
                w_ext,
                audit,
                damped,
                history: history.clone(),
                last_incr,
                hysteresis,
                rising,
                back_to_base,
                deflection_peak,
                last_control,
                n_target,
                after_last_resort,
            };
            PathCheckpoint::capture(&st, step, walk)
        });
        if let Some(cp) = before
            .as_mut()
            .filter(|_| obs.wants_checkpoint(step, stopping))
        {
            cp.set_records(&records);
            obs.on_checkpoint(cp)?;
        }
        if stopping {
            stop_reason = crate::interrupt::STOP_REASON.to_string();
            break;
        }
        let u0 = st.u.clone();
        let lam0 = st.lam;
        let damaged_now = st
            .model
            .interactions
            .iter()
            .any(|i| i.committed.damage > 0.0);
        // dissipation control cannot start before damage exists (SPEC §5)
        let kind_this = if first {
            first_kind
        } else if current == ControlKind::Dissipation && !damaged_now {
            settings.base
        } else {
            current
        };
        // Attempts: the step's control at Δτ, then (auto) every other usable control at its own
        // size; all of them halved together, up to `max_halvings` times (SPEC §5 step control).
        let damaged = st
            .model
            .interactions
            .iter()
            .any(|i| i.committed.damage > 0.0);
        let mut candidates = vec![(kind_this, dtau)];
        if auto && !first {
            for k in [
                ControlKind::Local,
                ControlKind::Dissipation,
                settings.base,
                ControlKind::LoadPoint,
                ControlKind::Cmod,
            ] {
                let usable = match k {
                    ControlKind::Dissipation => damaged,
                    ControlKind::Cmod => st.model.cmod.is_some(),
                    _ => true,
                };
                if usable && !candidates.iter().any(|c| c.0 == k) {
                    let size = match k {
                        ControlKind::LoadPoint => {
                            positive(last_incr[0], max_disp_step(k, st.model) * 0.02)
                        }
                        ControlKind::Cmod => {
                            positive(last_incr[1], max_disp_step(k, st.model) * 0.02)
                        }
                        ControlKind::Dissipation => positive(last_incr[2], 1e-3 * mean_g),
                        ControlKind::Local => local_size(st.model),
                    };
                    candidates.push((k, size));
                }
            }
        }
        let mut last_reason = String::new();
        // crawling: the path has not moved, nor dissipated a tenth of a contact's fracture energy,
        // over the last CRAWL_STEPS steps (the steps collapsed at an instability no control
        // follows): take the dynamic jump at once
        let crawling = auto && settings.snap_through && history.len() >= CRAWL_STEPS && {
            let (l_old, d_old, w_old) = history[history.len() - CRAWL_STEPS];
            let w_now: f64 = st.model.dissipated().iter().sum();
            (st.lam - l_old).abs() < 2e-3 * st.peak
                && (st.model.deflection.value(&u0) - d_old).abs() < 2e-3 * deflection_peak.abs()
                && w_now - w_old < CRAWL_DISSIPATION * mean_g
        };
        if crawling {
            last_reason = format!("the path crawled over the last {CRAWL_STEPS} steps");
            history.clear();
        }
        // the step's own control is halved twice before the others are tried (a crawling path
        // tries none of them before its jump; its last resort tries them all)
        let mut ladder: Vec<Attempt> = (0..OWN_HALVINGS.min(settings.max_halvings + 1))
            .map(|l| (kind_this, dtau, l))
            .collect();
        for level in 0..=settings.max_halvings {
            for &(kind, size0) in &candidates {
                if kind == kind_this && level < OWN_HALVINGS {
                    continue;
                }
                ladder.push((kind, size0, level));
            }
        }
        let attempts: &[Attempt] = if crawling { &[] } else { &ladder };
        if crawling {
            candidates.clear();
        }
        let start = StepStart {
            step,
            settings,
            first,
            audit: &audit,
            u0: &u0,
            lam0,
        };
        let accepted = match st.climb(&start, attempts, &mut last_reason) {
            Ok(a) => a,
            Err(e) => {
                failure = Some(e);
                break 'steps;
            }
        };
        let mut jumped = false;
        let mut why = last_reason.clone();
        // after a step of the last resort, a step that no control takes goes to the last resort
        // before the dynamic jump, which has just failed from the state before (and a failing
        // jump costs minutes: Bažant–Kazemi d = 60.96 mm seed 2, step 3,154, about 4 min)
        let mut accepted = accepted;
        let mut by_last_resort = false;
        // (not a crawling step: it asked for the jump, and the last resort would take no-progress
        // steps in its place)
        let resorted_first = accepted.is_none() && after_last_resort && !crawling;
        if resorted_first {
            match st.last_resort(&start, &ladder, &mut why) {
                Ok(a) => {
                    by_last_resort = a.is_some();
                    accepted = a;
                }
                Err(e) => {
                    failure = Some(e);
                    break 'steps;
                }
            }
        }
        let (conv, used_kind, used_size) = match accepted {
            Some(a) => a,
            None => {
                let mut taken = None;
                if auto && settings.snap_through {
                    // every control failed: the structure snaps through under all of them. Push
                    // the loading plate and relax dynamically to the next equilibrium (SPEC §5:
                    // "fail or jump"); the energy the damping takes is booked separately.
                    let push = positive(last_incr[0], 0.0)
                        .max(0.02 * max_disp_step(ControlKind::LoadPoint, st.model));
                    let peak = st.peak;
                    let t_jump = Instant::now();
                    let jump = st.snap_through(step, push, peak);
                    st.timings.jumps += t_jump.elapsed().as_secs_f64();
                    match jump {
                        Ok((cycles, ratio)) => {
                            jumped = true;
                            if std::env::var_os("RCDEM_TRACE").is_some() {
                                eprintln!("step {step}: snap-through by a dynamic jump of {push:.3e} mm ({cycles} cycles)");
                            }
                            taken = Some((
                                Converged {
                                    iterations: cycles,
                                    residual: ratio,
                                    // a relaxed state that stands above the jump's tolerance
                                    loose: ratio > settings.jump.tolerance,
                                },
                                ControlKind::LoadPoint,
                                push,
                            ));
                        }
                        Err(reason) => {
                            st.restart_from(&u0, lam0);
                            if crate::interrupt::requested() {
                                // the user stopped the run during the jump: it ends at the last
                                // converged step, not as a failure, and keeps the checkpoint
                                // before this step
                                stop_reason = crate::interrupt::STOP_REASON.to_string();
                                if let Some(cp) = before.as_mut() {
                                    cp.set_records(&records);
                                    obs.on_checkpoint(cp)?;
                                }
                                break 'steps;
                            }
                            st.timings.failed_jumps += 1;
                            why = format!("{why}; dynamic jump failed: {reason}");
                        }
                    }
                }
                if taken.is_none() && !resorted_first {
                    match st.last_resort(&start, &ladder, &mut why) {
                        Ok(a) => {
                            by_last_resort = a.is_some();
                            taken = a;
                        }
                        Err(e) => {
                            failure = Some(e);
                            break 'steps;
                        }
                    }
                }
                match taken {
                    Some(a) => a,
                    None => {
                        let tried: Vec<ControlKind> = candidates.iter().map(|c| c.0).collect();
                        failure = Some(no_convergence(step, lam0, &st, &u0, &why, &tried));
                        break 'steps;
                    }
                }
            }
        };
        after_last_resort = by_last_resort;
        // accept
        let d_before: f64 = st.model.dissipated().iter().sum();
        st.model.commit();
        let dissipated: f64 = st.model.dissipated().iter().sum();
        let d_step = dissipated - d_before;
        w_ext += step_work(st.model, &st.u, &u0, lam0, st.lam);
        let stored: f64 = st
            .model
            .interactions
            .iter()
            .map(|i| i.committed_stored)
            .sum();
        let defl = st.model.deflection.value(&st.u);
        let defl0 = st.model.deflection.value(&u0);
        let cmod = st
            .model
            .cmod
            .as_ref()
            .map(|g| g.value(&st.u))
            .unwrap_or(0.0);
        let cmod0 = st.model.cmod.as_ref().map(|g| g.value(&u0)).unwrap_or(0.0);
        last_incr = [
            (defl - defl0).abs(),
            (cmod - cmod0).abs(),
            d_step.max(0.0),
            0.0,
        ];
        if jumped {
            history.clear();
        } else {
            history.push((st.lam, defl, dissipated));
        }
        let new_peak = st.lam > st.peak;
        if new_peak {
            st.peak = st.lam;
            deflection_peak = defl;
        }
        let (damaged, broken, yielded) = counts(st.model);
        let control_grew = match used_kind {
            ControlKind::Dissipation => d_step > 0.0,
            _ => used_size > 0.0,
        };
        let snap = defl < defl0 && st.lam < lam0 && control_grew;
        if jumped {
            // the work of the jump not found as stored or dissipated energy went into the
            // damping: L grows by ΔW − ΔE − ΔD of the jump, and the balance error of the steps
            // before it stays in the error (booking L = W − E − D had reset it to zero at every
            // jump, and a negative error then showed as the damping giving energy back:
            // Bažant–Kazemi d = 40.64 mm seed 2, −2.2e-3 W after the loose jump 840, then L fell
            // by 3.1 mJ at jump 851)
            damped = w_ext - stored - dissipated - audit.error;
        }
        let energy_error = if w_ext.abs() > 0.0 {
            (w_ext - stored - dissipated - damped) / w_ext
        } else {
            0.0
        };
        audit = Audit {
            work: w_ext,
            error: w_ext - stored - dissipated - damped,
            damped,
        };
        let rec = StepRecord {
            step,
            control: if jumped {
                "jump".to_string()
            } else {
                used_kind.name().to_string()
            },
            load_kn: st.lam * 1e-3,
            deflection_mm: defl,
            cmod_mm: cmod,
            external_work_j: w_ext * 1e-3,
            stored_j: stored * 1e-3,
            dissipated_j: dissipated * 1e-3,
            energy_error,
            damaged_contacts: damaged,
            broken_contacts: broken,
            yielded_joints: yielded,
            iterations: conv.iterations,
            factorizations: st.system.factorizations,
            residual: conv.residual,
            snap_back: snap as u8,
            kinetic_j: 0.0,
            step_size: used_size,
            loose: conv.loose as u8,
            damped_j: damped * 1e-3,
        };
        if std::env::var_os("RCDEM_TRACE").is_some() {
            eprintln!(
                "step {step} {} size {used_size:.3e}: P {:.4} kN defl {defl:.5} cmod {cmod:.5} it {} dD {:.4e} damaged {damaged} eerr {:.2e}",
                used_kind.name(),
                rec.load_kn,
                conv.iterations,
                d_step,
                energy_error
            );
        }
        if std::env::var("RCDEM_TRACE")
            .map(|v| v == "3")
            .unwrap_or(false)
        {
            trace_damaging(st.model, &u0);
        }
        obs.on_step(st.model, &st.u, &rec, new_peak)?;
        records.push(rec);
        // step control
        // grow while the iteration count stays at or below the target, shrink by
        // (target/n)^½ above it. The target starts at n_opt; when a shrink of this control did
        // not lower the count, the count is set by a slowly contracting mode, not by the step
        // size, and the target rises to it (at most MAX_TARGET_FACTOR · n_opt): with n_opt alone
        // AE8 after yield alternated one growth and one shrink at 14–25 iterations per step and
        // crept at 3e-5 mm per step to the step cap. The secant iteration contracts linearly, so
        // its count grows only with the logarithm of the step. The target falls back to n_opt
        // after a jump or a change of control.
        let it = conv.iterations.max(1) as f64;
        let same_control = matches!(last_control, Some((k, ..)) if k == used_kind);
        let insensitive =
            matches!(last_control, Some((_, shrunk, n)) if same_control && shrunk && it >= n);
        if jumped || !same_control {
            n_target = settings.n_opt as f64;
        } else if insensitive && it > INSENSITIVE_FACTOR * settings.n_opt as f64 {
            n_target = n_target
                .max(it)
                .min(MAX_TARGET_FACTOR * settings.n_opt as f64);
        }
        let factor = if it <= n_target || (insensitive && !jumped) {
            1.5
        } else {
            (n_target / it).sqrt().clamp(0.5, 1.0)
        };
        last_control = Some((used_kind, factor < 1.0, it));
        if first {
            first = false;
            dtau = used_size * settings.second_step_ratio;
        } else {
            dtau = used_size * factor;
        }
        // a fallback control that worked is kept for the next steps; under CMOD as the base
        // control (three-point bending) CMOD is tried again after `fallback_steps` — except
        // while load-point control climbs a hardening branch (a reinforced beam after cracking,
        // where CMOD steps collapse as the cracks spread; CMOD stays a candidate when it fails)
        let hardening = used_kind == ControlKind::LoadPoint && st.lam > lam0 && !jumped;
        if used_kind != kind_this {
            current = used_kind;
            back_to_base = settings.fallback_steps;
        } else if auto
            && settings.base == ControlKind::Cmod
            && current != ControlKind::Cmod
            && !hardening
        {
            back_to_base = back_to_base.saturating_sub(1);
            if back_to_base == 0 {
                current = ControlKind::Cmod;
                dtau = positive(last_incr[1], max_disp_step(current, st.model) * 0.02);
            }
        }
        // switching (auto)
        if auto {
            match current {
                ControlKind::LoadPoint | ControlKind::Local
                    if settings.base == ControlKind::LoadPoint =>
                {
                    if hysteresis && st.lam < lam0 {
                        hysteresis = false;
                    }
                    // the step dissipated, and some contact is damaged: dissipation control
                    // cannot start before damage exists (SPEC §5; the friction of sliding
                    // platen ties dissipates from the first step)
                    let damaged_after = st
                        .model
                        .interactions
                        .iter()
                        .any(|i| i.committed.damage > 0.0);
                    if !hysteresis
                        && damaged_after
                        && d_step > 1e-6 * w_ext.max(f64::MIN_POSITIVE)
                        && d_step > 0.0
                    {
                        current = ControlKind::Dissipation;
                        dtau = d_step;
                        rising = 0;
                    }
                }
                ControlKind::Dissipation => {
                    rising = if st.lam > lam0 { rising + 1 } else { 0 };
                    if rising >= 3 {
                        current = settings.base;
                        hysteresis = true;
                        dtau = positive(
                            last_incr[if current == ControlKind::Cmod { 1 } else { 0 }],
                            max_disp_step(current, st.model) * 0.02,
                        );
                    }
                }
                _ => {}
            }
        }
        let cap = match current {
            ControlKind::LoadPoint | ControlKind::Cmod => {
                max_disp_step(current, st.model).max(f64::MIN_POSITIVE)
            }
            ControlKind::Dissipation => 50.0 * mean_g,
            ControlKind::Local => f64::INFINITY,
        };
        dtau = dtau.min(cap);
        if let (Some(c), ControlKind::LoadPoint | ControlKind::Cmod) = (settings.step_cap, current)
        {
            dtau = dtau.min(c);
        }
        // stop criteria
        if defl.abs() >= settings.max_deflection {
            completed = true;
            stop_reason = format!("deflection reached {:.4} mm", settings.max_deflection);
            break;
        }
        if st.peak > 0.0
            && st.peak >= settings.min_load_fraction_after
            && st.lam < settings.min_load_fraction * st.peak
            && defl > deflection_peak
        {
            completed = true;
            stop_reason = format!("load fell below {} of the peak", settings.min_load_fraction);
            break;
        }
    }
    let factorizations = st.system.factorizations;
    Ok(Outcome {
        records,
        u: st.u.clone(),
        load: st.lam,
        completed,
        stop_reason: Outcome::stop_reason_of(&failure, stop_reason),
        failure,
        timings: st.timings,
        factorizations,
    })
}

/// External work of a step: trapezoidal on the proportional load, exact on the dead load.
fn step_work(model: &Model, u: &[f64], u0: &[f64], lam0: f64, lam: f64) -> f64 {
    let mut w = 0.0;
    for e in 0..u.len() {
        let du = u[e] - u0[e];
        w += (0.5 * (lam0 + lam) * model.load[e] + model.dead_load[e]) * du;
    }
    w
}

/// Largest extent of the body centres (mm), at least 1.
fn extent(bodies: &[crate::model::Body]) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for b in bodies {
        for k in 0..2 {
            lo[k] = lo[k].min(b.x[k] - b.size);
            hi[k] = hi[k].max(b.x[k] + b.size);
        }
    }
    (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1.0)
}

/// Debug trace: the interactions whose damage or slip changed in the step just committed.
fn trace_damaging(model: &Model, _u0: &[f64]) {
    for (k, i) in model.interactions.iter().enumerate() {
        if i.response.status.damaging || i.response.status.slipping {
            let (a, b) = (&model.bodies[i.a], &model.bodies[i.b]);
            eprintln!(
                "    {k} {:?} at ({:.1}, {:.1})-({:.1}, {:.1}): D {:.4} rel [{:.3e}, {:.3e}] F [{:.1}, {:.1}] κ [{:.3e}, {:.3e}]",
                i.kind, a.x[0], a.x[1], b.x[0], b.x[1], i.committed.damage, i.committed.rel[0], i.committed.rel[1],
                i.committed.force[0], i.committed.force[1], i.committed.kappa_n, i.committed.kappa_s
            );
        }
    }
}

fn positive(v: f64, fallback: f64) -> f64 {
    if v > 0.0 && v.is_finite() {
        v
    } else {
        fallback
    }
}

/// Local-control step: for an intact contact the opening still left to its tensile limit plus a
/// fiftieth of its first softening branch (so that the step just crosses the limit and the
/// iteration does not overshoot into other contacts' strengths); for a damaged one a twentieth of
/// the first softening branch.
fn local_size(model: &Model) -> f64 {
    most_damaged_opening(model)
        .and_then(|i| {
            let inter = &model.interactions[i];
            match &inter.law {
                Law::MohrCoulomb(l) if inter.committed.damage > 0.0 => Some(0.05 * l.tension.w1()),
                Law::MohrCoulomb(l) => {
                    Some((l.un() - inter.committed.rel[0]).max(0.0) + 0.02 * l.tension.w1())
                }
                _ => None,
            }
        })
        .unwrap_or(1e-5)
}

fn counts(model: &Model) -> (usize, usize, usize) {
    let (mut d, mut b, mut y) = (0, 0, 0);
    for i in &model.interactions {
        let h = &i.committed;
        match i.kind {
            Kind::ParticleParticle => {
                d += (h.damage > 0.0) as usize;
                b += (h.damage >= 0.999) as usize;
            }
            Kind::BarBar => y += (h.slip != 0.0) as usize,
            _ => {}
        }
    }
    (d, b, y)
}

fn no_convergence(
    step: usize,
    lam0: f64,
    st: &State,
    u0: &[f64],
    reason: &str,
    tried: &[ControlKind],
) -> SolverError {
    let names: Vec<&str> = tried.iter().map(|k| k.name()).collect();
    SolverError::NoConvergence {
        step,
        load_kn: lam0 * 1e-3,
        deflection_mm: st.model.deflection.value(u0),
        reason: format!("{reason} (controls tried: {})", names.join(", ")),
    }
}

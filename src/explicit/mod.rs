//! Explicit centred-difference solver with density scaling (paper §2.1, Eq. 8; SPEC §6): the
//! cross-check of the implicit solver on the same model, interactions and laws.
//!
//! The loading plate moves in small displacement increments ([`loading`]). After each increment
//! the assembly is relaxed by centred differences at the fictitious time step Δt = 1 with masses
//! `m = 0.25 k_t` and inertias `I = f_rot · 0.25 k_θ` from the current secant stiffnesses
//! ([`masses`]), damped by Cundall's local damping or Underwood's adaptive dynamic relaxation
//! ([`damping`], [`integrate`]), until the unbalanced-force ratio reaches the tolerance or a cycle
//! cap ([`relax`]). Every cycle evaluates every law through [`Model::evaluate`] from the
//! converged history — the implicit solver's code, not a copy — so a converged increment solves
//! the same equations as an implicit load-point step. Then the laws are committed and the step is
//! recorded with the implicit solver's columns ([`audit`]); `iterations` are the cycles of the
//! increment, `kinetic_j` its largest kinetic energy, `loose` = 1 when it reached the cycle cap.
//!
//! Increments are halved when they break the implicit solver's step limits (a damage growing by
//! more than 0.25, a contact going from intact to broken) or do not converge; one that still does
//! at 1/64 of the increment is a turning point of the static path that displacement loading
//! cannot follow: it is relaxed as a *dynamic jump* (`control = dynamic`), the history following
//! the dynamic path, and the energy it releases shows as a positive `energy_error`.
//!
//! - [`masses`]: density scaling (Eqs. 4–5, 8, 14–15, 17–18).
//! - [`damping`]: Cundall local damping, Underwood adaptive damping.
//! - [`integrate`]: the state and one centred-difference cycle.
//! - [`relax`]: relax one increment to the tolerance.
//! - [`increment`]: one increment: prediction, relaxation with restarts, damage limits.
//! - [`loading`]: prescribed plate displacement, load read-out.
//! - [`start`]: dead-load equilibrium, unit-load response, increment size.
//! - [`audit`]: energy audit and status counts.
//!
//! # Findings (tests `tests/explicit_*.rs`, bench `benches/explicit.rs`)
//!
//! - **Rotation.** With Eq. 8 verbatim (`f_rot = 1`) the largest eigenvalue of `M⁻¹K` of a free
//!   8 × 8 disc patch is 4.11 (regular) / 4.12 (jittered), above the limit 4 of Δt = 1; an
//!   undamped patch started in pure co-rotation grows without bound. With 1.2 it is 3.46 and the
//!   same start stays bounded undamped and dies out damped.
//! - **Cundall damping.** In its textbook form (direction of motion from `v^{n−½}`) it pushes
//!   instead of braking when the motion reverses within a cycle: at Eq. 8 masses it diverges for
//!   α = 0.3 and 0.8 and needs the masses scaled by about `1 + α` (1.8 at α = 0.8). Taking the
//!   direction from the undamped trial velocity `v^{n−½} + F/m` ([`DampingSign::Trial`], the
//!   default) is stable at Eq. 8 masses for every α (scalar oscillator at α = 0.8: stable up to
//!   `k/m ≈ 8`, twice the undamped limit).
//! - **Underwood damping** needs 3–4× fewer cycles on elastic problems, but is not robust: it
//!   creeps near a peak (the Rayleigh quotient does not see the softening mode) and, being
//!   viscous, has no margin beyond `λ = 4` (it created energy in a dynamic jump with masses from
//!   damaged secants, caught by the energy check and the restart with doubled masses).
//! - **Speed** (10 561 bonds, Table 1 law, one core): ≈ 20 M contact updates per second, 95 % of
//!   it in `Model::evaluate`; two persistent worker threads gained only 10 % on this shared
//!   2-core machine, so the loop stays serial.

pub mod audit;
pub mod damping;
pub mod increment;
pub mod integrate;
pub mod loading;
pub mod masses;
pub mod relax;
pub mod start;

pub use damping::{Damping, DampingSign};
pub use integrate::Dynamics;
pub use loading::Loading;
pub use masses::MassScaling;

use crate::error::SolverError;
use crate::implicit::path::{Observer, Outcome, Timings};
use crate::model::Model;
use crate::record::StepRecord;
use crate::scenario::Scenario;
use increment::{attempt, predict, Base, Prediction, Setup};
use relax::Stop;
use std::time::Instant;

/// Settings of the explicit solver, each with its default.
#[derive(Debug, Clone, PartialEq)]
pub struct ExplicitSettings {
    /// Damping of the relaxation (default Cundall local damping, α = 0.8, sign of the trial velocity).
    pub damping: Damping,
    /// Density scaling (default Eq. 8, rotational factor 1.2, secants floored at 0.1 of elastic).
    pub masses: MassScaling,
    /// Unbalanced-force ratio that ends an increment (default 1e-4).
    pub tolerance: f64,
    /// Cycle cap per relaxation (default 200 000). An increment that reaches it is halved (see
    /// `stall_cycles`); a dynamic jump that reaches it is committed, counted, and recorded with
    /// `loose = 1` and its ratio in `residual`.
    pub max_cycles: usize,
    /// Deflection increment (mm) (default None: `increment_fraction` × the deflection at which the
    /// first interaction reaches its elastic limit in a linear solve).
    pub increment: Option<f64>,
    /// (default 0.1) See `increment`.
    pub increment_fraction: f64,
    /// Stop at this deflection (mm) (default ∞).
    pub max_deflection: f64,
    /// Stop when the load falls below this fraction of the peak after it (default 0.05).
    pub min_load_fraction: f64,
    /// Load (N) the peak must have reached before `min_load_fraction` can stop the run
    /// (default 0).
    pub min_load_fraction_after: f64,
    /// Increment cap (default 2000).
    pub max_steps: usize,
    /// Start each increment from a prediction (default true): the linear solution for the first, the
    /// extrapolation of the last increment for the others. Off, an increment starts from the
    /// last converged state with only the plate moved.
    pub predictor: bool,
    /// An increment is not quasi-static when its largest kinetic energy exceeds this fraction of
    /// the energy stored at its end (default 0.05).
    pub quasi_static_ratio: f64,
    /// A diverging increment is restarted with all masses doubled, at most this often (default 4).
    pub divergence_restarts: usize,
    /// An increment in which a damage grows by more than this, or a contact goes from intact to
    /// broken, is halved (the implicit solver's step limits) (default 0.25). The next increment doubles
    /// again, up to `increment`.
    pub max_damage_increment: f64,
    /// An increment that still breaks the limits at `increment / 2^max_halvings` is accepted as
    /// a dynamic jump (default 6). A jump is relaxed again with the laws committed whenever a damage has grown by
    /// `dynamic_damage_step` (the history follows the dynamic path): a law booking a large damage
    /// increase in one evaluation overestimates its damage work (by 8× for a contact that breaks
    /// while sliding, measured on a lattice beam). Its masses come from the elastic stiffnesses
    /// (cracks open and re-close during a jump). Its record has `control = dynamic`.
    pub max_halvings: usize,
    /// (default 0.05) See `max_halvings`.
    pub dynamic_damage_step: f64,
    /// A relaxation whose best unbalanced-force ratio has not improved by 1 % for this many
    /// cycles has stalled (default 20 000). A stalled or capped increment is halved like one that breaks
    /// the damage limits (the implicit solver rejects a step that does not converge), and at the
    /// smallest size relaxed as a dynamic jump.
    pub stall_cycles: usize,
    /// End a relaxation as soon as its trial state breaks the step limits (two checks 250
    /// cycles apart) instead of relaxing it to the end and halving then (default true): the
    /// same increments are accepted, for about half the cycles on the small notched beam.
    pub abort_on_limits: bool,
}

impl Default for ExplicitSettings {
    fn default() -> Self {
        ExplicitSettings {
            damping: Damping::default(),
            masses: MassScaling::default(),
            tolerance: 1e-4,
            max_cycles: 200_000,
            increment: None,
            increment_fraction: 0.1,
            max_deflection: f64::INFINITY,
            min_load_fraction: 0.05,
            min_load_fraction_after: 0.0,
            max_steps: 2000,
            predictor: true,
            quasi_static_ratio: 0.05,
            divergence_restarts: 4,
            max_damage_increment: 0.25,
            max_halvings: 6,
            dynamic_damage_step: 0.05,
            stall_cycles: 20_000,
            abort_on_limits: true,
        }
    }
}

impl ExplicitSettings {
    /// Settings of a scenario's `[solver]` table: `damping` (α), `rotational_inertia_factor`,
    /// `explicit_tolerance`, `max_cycles`, `adaptive_damping`, `max_deflection_mm`,
    /// `min_load_fraction`, `min_load_fraction_after_kn`, `max_steps`; everything else at its
    /// default.
    pub fn from_scenario(s: &Scenario, _model: &Model) -> ExplicitSettings {
        let p = &s.solver;
        let damping = if p.adaptive_damping {
            Damping::Adaptive
        } else {
            Damping::Local {
                alpha: p.damping,
                sign: DampingSign::Trial,
            }
        };
        ExplicitSettings {
            damping,
            masses: MassScaling {
                rotational_factor: p.rotational_inertia_factor,
                ..MassScaling::default()
            },
            tolerance: p.explicit_tolerance,
            max_cycles: p.max_cycles,
            max_deflection: p.max_deflection_mm,
            min_load_fraction: p.min_load_fraction,
            min_load_fraction_after: p.min_load_fraction_after_kn * 1e3,
            max_steps: p.max_steps,
            ..ExplicitSettings::default()
        }
    }
}

/// What the records do not show: totals and flags of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Report {
    /// Cycles of all increments.
    pub cycles: u64,
    /// Law evaluations (interactions × cycles).
    pub contact_updates: u64,
    /// Increments that reached the cycle cap.
    pub capped: usize,
    /// Increments whose kinetic energy was not small against the stored energy.
    pub not_quasi_static: usize,
    /// Increments restarted with doubled masses after diverging.
    pub restarts: usize,
    /// Increment halvings on the damage limits.
    pub halvings: usize,
    /// Increments accepted as dynamic jumps.
    pub dynamic: usize,
    /// Free equations without any stiffness (held in place), at the last mass update.
    pub massless: usize,
    /// Deflection increment used (mm).
    pub increment: f64,
}

impl Report {
    /// One line for the stop reason.
    pub fn summary(&self) -> String {
        format!(
            "{} cycles, {} increment(s) at the cycle cap, {} not quasi-static ({} dynamic jumps), {} halving(s), {} restart(s) with doubled masses",
            self.cycles, self.capped, self.not_quasi_static, self.dynamic, self.halvings, self.restarts
        )
    }
}

/// Follow the load path of `model` by explicit relaxation (SPEC §6). Records go to `obs` as
/// they are committed; the counts of [`Report`] are appended to the stop reason.
pub fn run(
    model: &mut Model,
    settings: &ExplicitSettings,
    obs: &mut dyn Observer,
) -> Result<Outcome, SolverError> {
    let (mut out, report) = run_with_report(model, settings, obs)?;
    out.stop_reason = format!("{} ({})", out.stop_reason, report.summary());
    Ok(out)
}

/// A contact-force scale: a thousandth of the mean tensile strength (as the implicit solver).
fn force_scale(model: &Model) -> f64 {
    1e-3 * model.mean_contact_strength().unwrap_or(1.0)
}

/// As [`run`], also returning the [`Report`]. Timings: `laws` = law evaluations, `solve` =
/// integration, `assembly` = mass updates, `factorization` = the linear solve that sizes the
/// increments and predicts the first one.
///
/// Start: the unit-load linear response `u1` (when the increment or the predictor needs it);
/// with a dead load, equilibrium under it alone with the plate free (committed, as the implicit
/// solver does; its work is the energy stored under it); the increment from the load at which an
/// interaction first leaves its elastic range along `u_base + λ u1`. Then increments
/// `δ_k = δ_base + k Δ` until a stop criterion.
pub fn run_with_report(
    model: &mut Model,
    settings: &ExplicitSettings,
    obs: &mut dyn Observer,
) -> Result<(Outcome, Report), SolverError> {
    model.check_support()?;
    let loading = Loading::from_model(model)?;
    let n = model.n_eq();
    let n_inter = model.interactions.len() as u64;
    let f_scale = force_scale(model);
    let mut timings = Timings::default();
    let mut report = Report::default();
    let t = Instant::now();
    let u1 = if settings.increment.is_none() || settings.predictor {
        Some(start::unit_response(model)?)
    } else {
        None
    };
    timings.factorization += t.elapsed().as_secs_f64();
    let factorizations = u1.is_some() as usize;
    let moment_arm = model.mean_radius;
    let stop = |peak: f64| Stop {
        tolerance: settings.tolerance,
        max_cycles: settings.max_cycles,
        peak,
        force_scale: f_scale,
        moment_arm,
        divergence: 1e4,
        sub_commit: None,
        stall_cycles: settings.stall_cycles,
        abort_on_limits: settings
            .abort_on_limits
            .then_some(settings.max_damage_increment),
    };
    // equilibrium under the dead load alone
    let (u_base, mut work) = if start::has_dead_load(model) {
        let (r, u) = start::settle_dead_load(
            model,
            &loading,
            &settings.damping,
            &settings.masses,
            &Stop {
                abort_on_limits: None,
                ..stop(0.0)
            },
        );
        report.cycles += r.cycles as u64;
        report.contact_updates += (r.cycles as u64 + 1) * n_inter;
        if r.diverged || !r.converged {
            return Err(SolverError::NoConvergence {
                step: 0,
                load_kn: 0.0,
                deflection_mm: 0.0,
                reason: format!(
                    "no equilibrium under the dead load (unbalanced-force ratio {:.3e} after {} cycles)",
                    r.ratio, r.cycles
                ),
            });
        }
        let stored: f64 = model.interactions.iter().map(|i| i.committed_stored).sum();
        (u, stored)
    } else {
        (vec![0.0; n], 0.0)
    };
    let delta_base = model.deflection.value(&u_base);
    let d1 = u1
        .as_ref()
        .map(|u| model.deflection.value(u))
        .unwrap_or(0.0);
    let increment = match settings.increment {
        Some(d) => d,
        None => {
            let u1 = u1.as_deref().unwrap_or(&[]);
            let lam = start::first_limit_multiplier(model, &u_base, u1, f_scale.max(1e-9));
            if lam.is_finite() {
                settings.increment_fraction * lam * d1.abs()
            } else if settings.max_deflection.is_finite() {
                (settings.max_deflection - delta_base).abs() / 100.0
            } else {
                return Err(SolverError::Model(crate::error::ModelError::Invalid(
                    "explicit solver: nothing can leave its elastic range and there is no max_deflection: set the increment".into(),
                )));
            }
        }
    };
    if !(increment > 0.0 && increment.is_finite()) {
        return Err(SolverError::Model(crate::error::ModelError::Invalid(
            format!(
            "explicit solver: the deflection increment must be positive and finite, not {increment}"
        ),
        )));
    }
    report.increment = increment;
    // the elastic response per unit deflection, for the first prediction
    let elastic: Option<Vec<f64>> = match &u1 {
        Some(u) if d1 != 0.0 && d1.is_finite() => Some(u.iter().map(|x| x / d1).collect()),
        _ => None,
    };

    let mut dynamics = Dynamics::loaded(model, &loading);
    dynamics.f_ext.copy_from_slice(&model.dead_load);
    let mut f_base = vec![0.0; n];
    model.evaluate(&u_base, false, &mut f_base);
    let setup = Setup {
        loading: &loading,
        damping: &settings.damping,
        masses: &settings.masses,
        restarts: settings.divergence_restarts,
    };
    let elastic_masses = MassScaling {
        stiffness_floor: 1.0,
        ..settings.masses
    };
    let mut records: Vec<StepRecord> = Vec::new();
    let (mut u_prev, mut u_prev2, mut u_start) = (u_base.clone(), u_base.clone(), u_base.clone());
    let mut load = loading.load(&f_base);
    let (mut peak, mut peak_deflection) = (0.0f64, delta_base);
    let (mut delta0, mut size, mut last_size) = (delta_base, increment, increment);
    // smallest increment: `increment / 2^max_halvings` (halving below it is a Zeno approach to a
    // turning point of the static path, where only a dynamic jump goes on)
    let min_size = increment * 0.5f64.powi(settings.max_halvings as i32);
    let mut last_dynamic = false;
    let mut completed = false;
    let mut stop_reason = String::from("max_steps reached");
    let mut failure = None;

    for step in 1..=settings.max_steps {
        if crate::interrupt::requested() {
            stop_reason = crate::interrupt::STOP_REASON.to_string();
            break;
        }
        if settings.max_deflection.is_finite() && settings.max_deflection > delta0 {
            size = size.min(settings.max_deflection - delta0);
        }
        let mut dynamic = false;
        let att = loop {
            let how = match (settings.predictor, step) {
                (false, _) => Prediction::Last,
                (true, 1) => Prediction::Elastic,
                (true, _) if last_dynamic => Prediction::Last,
                (true, _) => Prediction::Extrapolate,
            };
            let base = Base {
                u_prev: &u_prev,
                u_prev2: &u_prev2,
                elastic: elastic.as_deref(),
                ratio: size / last_size,
            };
            predict(&mut u_start, &base, how, size);
            // a dynamic jump: the history follows the dynamic path, and the masses are those of the
            // elastic stiffnesses (cracks open and re-close during the jump)
            let (sub_commit, this) = if dynamic {
                (
                    Some(settings.dynamic_damage_step),
                    Setup {
                        masses: &elastic_masses,
                        ..setup
                    },
                )
            } else {
                (None, setup)
            };
            let stop_here = Stop {
                sub_commit,
                abort_on_limits: match dynamic {
                    true => None,
                    false => stop(peak).abort_on_limits,
                },
                ..stop(peak)
            };
            let att = attempt(
                model,
                &mut dynamics,
                &this,
                &u_start,
                delta0 + size,
                &stop_here,
            );
            timings.laws += att.relaxed.laws_s;
            timings.solve += att.relaxed.integrate_s;
            timings.assembly += att.masses_s;
            report.cycles += att.cycles as u64;
            report.contact_updates += (att.cycles as u64 + 1 + att.restarts as u64) * n_inter;
            report.restarts += att.restarts;
            report.massless = dynamics.massless();
            if att.relaxed.diverged || dynamic {
                break att;
            }
            let limits = match (att.relaxed.limits_broken, att.relaxed.converged) {
                (true, _) => Some("limits broken during the relaxation".to_string()),
                (false, true) => relax::damage_limits(model, settings.max_damage_increment),
                (false, false) => Some("no convergence".to_string()),
            };
            match limits {
                None => break att,
                Some(_) if size > min_size => {
                    model.rollback();
                    size = (0.5 * size).max(min_size);
                    report.halvings += 1;
                }
                Some(_) => {
                    model.rollback();
                    dynamic = true;
                }
            }
        };
        let relaxed = att.relaxed;
        let delta = delta0 + size;
        if relaxed.diverged {
            failure = Some(SolverError::NoConvergence {
                step,
                load_kn: load * 1e-3,
                deflection_mm: delta0,
                reason: format!(
                    "explicit relaxation diverged (unbalanced-force ratio {:.3e}) even with the masses multiplied by {}",
                    relaxed.ratio, att.extra
                ),
            });
            dynamics.u.copy_from_slice(&u_prev);
            break;
        }
        // commit and record
        model.commit();
        let p = relaxed.load;
        work += audit::work_increment(load, p, &model.load, &model.dead_load, &u_prev, &dynamics.u);
        load = p;
        let new_peak = p > peak;
        if new_peak {
            peak = p;
            peak_deflection = delta;
        }
        report.capped += (!relaxed.converged) as usize;
        report.dynamic += dynamic as usize;
        let quasi = !dynamic
            && audit::quasi_static(
                relaxed.peak_kinetic,
                relaxed.stored,
                settings.quasi_static_ratio,
            );
        report.not_quasi_static += (!quasi) as usize;
        let stored: f64 = model.interactions.iter().map(|i| i.committed_stored).sum();
        let dissipated: f64 = model.dissipated().iter().sum();
        let (damaged, broken, yielded) = audit::counts(model);
        let deflection = model.deflection.value(&dynamics.u);
        let rec = StepRecord {
            step,
            control: if dynamic { "dynamic" } else { "displacement" }.into(),
            load_kn: p * 1e-3,
            deflection_mm: deflection,
            cmod_mm: model
                .cmod
                .as_ref()
                .map(|g| g.value(&dynamics.u))
                .unwrap_or(0.0),
            external_work_j: work * 1e-3,
            stored_j: stored * 1e-3,
            dissipated_j: dissipated * 1e-3,
            energy_error: audit::energy_error(work, stored, dissipated),
            damaged_contacts: damaged,
            broken_contacts: broken,
            yielded_joints: yielded,
            iterations: relaxed.cycles,
            factorizations,
            residual: relaxed.ratio,
            snap_back: 0,
            kinetic_j: relaxed.peak_kinetic * 1e-3,
            step_size: size,
            loose: (!relaxed.converged) as u8,
            damped_j: 0.0,
        };
        if std::env::var_os("RCDEM_TRACE").is_some() {
            eprintln!(
                "explicit increment {step} ({}, size {size:.3e}): P {:.4} kN defl {deflection:.5} cycles {} ratio {:.2e} KE {:.2e} J damaged {damaged} eerr {:.2e}",
                rec.control, rec.load_kn, relaxed.cycles, relaxed.ratio, rec.kinetic_j, rec.energy_error
            );
        }
        obs.on_step(model, &dynamics.u, &rec, new_peak)?;
        records.push(rec);
        u_prev2.copy_from_slice(&u_prev);
        u_prev.copy_from_slice(&dynamics.u);
        last_dynamic = dynamic;
        last_size = size;
        delta0 = delta;
        size = (2.0 * size).min(increment);
        if settings.max_deflection.is_finite()
            && deflection.abs() >= settings.max_deflection * (1.0 - 1e-12)
        {
            completed = true;
            stop_reason = format!("deflection reached {:.4} mm", settings.max_deflection);
            break;
        }
        if peak > 0.0
            && peak >= settings.min_load_fraction_after
            && p < settings.min_load_fraction * peak
            && delta > peak_deflection
        {
            completed = true;
            stop_reason = format!("load fell below {} of the peak", settings.min_load_fraction);
            break;
        }
    }
    let outcome = Outcome {
        records,
        u: dynamics.u.clone(),
        load,
        completed,
        stop_reason: Outcome::stop_reason_of(&failure, stop_reason),
        failure,
        timings,
        factorizations,
    };
    Ok((outcome, report))
}

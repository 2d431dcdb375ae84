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
//! increment and `kinetic_j` its largest kinetic energy.
//!
//! - [`masses`]: density scaling (Eqs. 4–5, 8, 14–15, 17–18).
//! - [`damping`]: Cundall local damping, Underwood adaptive damping.
//! - [`integrate`]: the state and one centred-difference cycle.
//! - [`relax`]: relax one increment to the tolerance.
//! - [`loading`]: prescribed plate displacement, load read-out, first-limit estimate.
//! - [`audit`]: energy audit and status counts.

pub mod audit;
pub mod damping;
pub mod integrate;
pub mod loading;
pub mod masses;
pub mod relax;

pub use damping::{Damping, DampingSign};
pub use integrate::Dynamics;
pub use loading::Loading;
pub use masses::MassScaling;

use crate::error::SolverError;
use crate::implicit::linear::solve_linear;
use crate::implicit::path::{Observer, Outcome, Timings};
use crate::law::Law;
use crate::model::Model;
use crate::record::StepRecord;
use crate::scenario::Scenario;
use relax::{relax, Relaxed, Stop};
use std::time::Instant;

/// Settings of the explicit solver. Defaults in brackets.
#[derive(Debug, Clone, PartialEq)]
pub struct ExplicitSettings {
    /// Damping of the relaxation [Cundall local damping, α = 0.8, sign of the trial velocity].
    pub damping: Damping,
    /// Density scaling [Eq. 8, rotational factor 1.2, secants floored at 0.1 of elastic].
    pub masses: MassScaling,
    /// Unbalanced-force ratio that ends an increment [1e-4].
    pub tolerance: f64,
    /// Cycle cap per increment [200 000]; an increment that reaches it is committed, counted
    /// and recorded with its ratio in `residual`.
    pub max_cycles: usize,
    /// Deflection increment (mm) [None: `increment_fraction` × the deflection at which the
    /// first interaction reaches its elastic limit in a linear solve].
    pub increment: Option<f64>,
    /// [0.1] See `increment`.
    pub increment_fraction: f64,
    /// Stop at this deflection (mm) [∞].
    pub max_deflection: f64,
    /// Stop when the load falls below this fraction of the peak after it [0.05].
    pub min_load_fraction: f64,
    /// Increment cap [2000].
    pub max_steps: usize,
    /// Start each increment from a prediction [true]: the linear solution for the first, the
    /// extrapolation of the last increment for the others. Off, an increment starts from the
    /// last converged state with only the plate moved.
    pub predictor: bool,
    /// An increment is not quasi-static when its largest kinetic energy exceeds this fraction of
    /// the energy stored at its end [0.05].
    pub quasi_static_ratio: f64,
    /// A diverging increment is restarted with all masses doubled, at most this often [4].
    pub divergence_restarts: usize,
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
            max_steps: 2000,
            predictor: true,
            quasi_static_ratio: 0.05,
            divergence_restarts: 4,
        }
    }
}

impl ExplicitSettings {
    /// Settings of a scenario's `[solver]` table: `damping` (α), `rotational_inertia_factor`,
    /// `explicit_tolerance`, `max_cycles`, `adaptive_damping`, `max_deflection_mm`,
    /// `min_load_fraction`, `max_steps`; everything else at its default.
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
    /// Free equations without any stiffness (held in place), at the last mass update.
    pub massless: usize,
    /// Deflection increment used (mm).
    pub increment: f64,
}

impl Report {
    /// One line for the stop reason.
    pub fn summary(&self) -> String {
        format!(
            "{} cycles, {} increment(s) at the cycle cap, {} not quasi-static, {} restart(s) with doubled masses",
            self.cycles, self.capped, self.not_quasi_static, self.restarts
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
    let s: Vec<f64> = model
        .interactions
        .iter()
        .filter_map(|i| match &i.law {
            Law::MohrCoulomb(l) => Some(l.tension.s0),
            _ => None,
        })
        .collect();
    if s.is_empty() {
        1e-3
    } else {
        1e-3 * s.iter().sum::<f64>() / s.len() as f64
    }
}

/// The deflection increment and the linear response to a unit load (when computed).
fn increment_and_elastic(
    model: &mut Model,
    settings: &ExplicitSettings,
) -> Result<(f64, Option<Vec<f64>>), SolverError> {
    if settings.increment.is_some() && !settings.predictor {
        return Ok((settings.increment.unwrap_or(0.0), None));
    }
    let u1 = solve_linear(model, 1.0)?;
    let lam = loading::first_limit_multiplier(model);
    let zero = vec![0.0; model.n_eq()];
    let mut f = vec![0.0; model.n_eq()];
    model.rollback();
    model.evaluate(&zero, false, &mut f);
    let d1 = model.deflection.value(&u1);
    let inc = match settings.increment {
        Some(d) => d,
        None if lam.is_finite() => settings.increment_fraction * lam * d1.abs(),
        None if settings.max_deflection.is_finite() => settings.max_deflection / 100.0,
        None => return Err(SolverError::Model(crate::error::ModelError::Invalid(
            "explicit solver: nothing can yield and there is no max_deflection: set the increment"
                .into(),
        ))),
    };
    let elastic = if d1 != 0.0 && d1.is_finite() {
        Some(u1.iter().map(|x| x / d1).collect())
    } else {
        None
    };
    Ok((inc, elastic))
}

/// As [`run`], also returning the [`Report`]. Timings: `laws` = law evaluations, `solve` =
/// integration, `assembly` = mass updates, `factorization` = the linear solve that sizes the
/// increments.
pub fn run_with_report(
    model: &mut Model,
    settings: &ExplicitSettings,
    obs: &mut dyn Observer,
) -> Result<(Outcome, Report), SolverError> {
    model.check_support()?;
    let loading = Loading::from_model(model)?;
    let n = model.n_eq();
    let mut timings = Timings::default();
    let t0 = Instant::now();
    let (increment, elastic) = increment_and_elastic(model, settings)?;
    timings.factorization += t0.elapsed().as_secs_f64();
    let factorizations = elastic.is_some() as usize;
    if !(increment > 0.0 && increment.is_finite()) {
        return Err(SolverError::Model(crate::error::ModelError::Invalid(
            format!(
            "explicit solver: the deflection increment must be positive and finite, not {increment}"
        ),
        )));
    }
    let mut report = Report {
        increment,
        ..Report::default()
    };
    let mut dynamics = Dynamics::new(model, &loading.equations());
    let f_scale = force_scale(model);
    let mut records: Vec<StepRecord> = Vec::new();
    let (mut u_prev, mut u_prev2) = (vec![0.0; n], vec![0.0; n]);
    let (mut load, mut peak, mut peak_deflection, mut work) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut completed = false;
    let mut stop_reason = String::from("max_steps reached");
    let mut failure = None;
    let n_inter = model.interactions.len() as u64;

    for step in 1..=settings.max_steps {
        let delta = increment * step as f64;
        let mut relaxed = Relaxed::default();
        let mut extra = 1.0;
        for attempt in 0..=settings.divergence_restarts {
            predict(
                &mut dynamics.u,
                &u_prev,
                &u_prev2,
                elastic.as_deref(),
                step,
                delta,
                settings.predictor,
            );
            loading.apply(delta, &mut dynamics.u);
            let t = Instant::now();
            dynamics.set_masses(model, &settings.masses, extra);
            report.massless = dynamics.massless();
            timings.assembly += t.elapsed().as_secs_f64();
            dynamics.rest();
            let stop = Stop {
                tolerance: settings.tolerance,
                max_cycles: settings.max_cycles,
                peak,
                force_scale: f_scale,
                moment_arm: model.mean_radius,
                divergence: 1e4,
            };
            relaxed = relax(
                model,
                &mut dynamics,
                &settings.damping,
                Some(&loading),
                &stop,
            );
            timings.laws += relaxed.laws_s;
            timings.solve += relaxed.integrate_s;
            report.cycles += relaxed.cycles as u64;
            report.contact_updates += (relaxed.cycles as u64 + 1) * n_inter;
            if !relaxed.diverged {
                break;
            }
            model.rollback();
            if attempt < settings.divergence_restarts {
                report.restarts += 1;
                extra *= 2.0;
            }
        }
        if relaxed.diverged {
            failure = Some(SolverError::NoConvergence {
                step,
                load_kn: load * 1e-3,
                deflection_mm: delta - increment,
                reason: format!(
                    "explicit relaxation diverged (unbalanced-force ratio {:.3e}) even with the masses multiplied by {extra}",
                    relaxed.ratio
                ),
            });
            dynamics.u.copy_from_slice(&u_prev);
            break;
        }
        // commit and record
        model.commit();
        let p = relaxed.load;
        work += audit::work_increment(load, p, &model.load, &u_prev, &dynamics.u);
        load = p;
        let new_peak = p > peak;
        if new_peak {
            peak = p;
            peak_deflection = delta;
        }
        report.capped += (!relaxed.converged) as usize;
        let quasi = audit::quasi_static(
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
            control: "displacement".into(),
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
            step_size: increment,
        };
        if std::env::var_os("RCDEM_TRACE").is_some() {
            eprintln!(
                "explicit increment {step}: P {:.4} kN defl {deflection:.5} cycles {} ratio {:.2e} KE {:.2e} J damaged {damaged} eerr {:.2e}",
                rec.load_kn, relaxed.cycles, relaxed.ratio, rec.kinetic_j, rec.energy_error
            );
        }
        obs.on_step(model, &dynamics.u, &rec, new_peak)?;
        records.push(rec);
        u_prev2.copy_from_slice(&u_prev);
        u_prev.copy_from_slice(&dynamics.u);
        if deflection.abs() >= settings.max_deflection * (1.0 - 1e-12) {
            completed = true;
            stop_reason = format!("deflection reached {:.4} mm", settings.max_deflection);
            break;
        }
        if peak > 0.0 && p < settings.min_load_fraction * peak && delta > peak_deflection {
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
        stop_reason: if failure.is_some() {
            "solver failure".into()
        } else {
            stop_reason
        },
        failure,
        timings,
        factorizations,
    };
    Ok((outcome, report))
}

/// Start state of increment `step` at deflection `delta` (the plate is set afterwards): the
/// scaled unit-deflection elastic solution for the first increment, the linear extrapolation of
/// the last two converged states for the others, or the last state without a predictor.
fn predict(
    u: &mut [f64],
    u_prev: &[f64],
    u_prev2: &[f64],
    elastic: Option<&[f64]>,
    step: usize,
    delta: f64,
    on: bool,
) {
    match (on, step, elastic) {
        (true, 1, Some(e)) => u.iter_mut().zip(e).for_each(|(x, e)| *x = delta * e),
        (true, s, _) if s > 1 => {
            for ((x, a), b) in u.iter_mut().zip(u_prev).zip(u_prev2) {
                *x = 2.0 * a - b;
            }
        }
        _ => u.copy_from_slice(u_prev),
    }
}

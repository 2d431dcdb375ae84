//! The explicit solver against the implicit one on the same assembly (SPEC §6): the elastic
//! stiffness within 0.5 % and the peak load within 3 %, seed by seed (the same seed is the same
//! packing), and where a peak misses, where the two load paths part.
//!
//! The implicit solver follows the static path through every snap-back; the explicit plate
//! (the paper's method) only moves forward and crosses a snap-back in a dynamic jump. Before
//! the peak such a jump is the only place where the two histories can differ, so the note names
//! the first snap-back of the implicit path before its peak and the first dynamic jump of the
//! explicit one, and compares the two curves where both stand again.

use super::check::{aggregate, meets, Check, Target};
use super::metrics;
use super::runs::SeedRun;
use super::Why;
use crate::record::StepRecord;

/// SPEC §6: the explicit elastic stiffness within this fraction of the implicit one.
pub const TOL_STIFFNESS: f64 = 0.005;
/// SPEC §6: the explicit peak load within this fraction of the implicit one.
pub const TOL_PEAK: f64 = 0.03;

/// The `control` of an explicit record relaxed as a dynamic jump.
const DYNAMIC: &str = "dynamic";

/// Initial stiffness `P/δ` (kN/mm) of the first step with a deflection.
fn initial_stiffness(records: &[StepRecord]) -> Option<f64> {
    records
        .iter()
        .find(|r| r.deflection_mm.abs() > 0.0)
        .map(|r| r.load_kn / r.deflection_mm)
}

/// Per seed `f(explicit) / f(implicit)`, or why there is none.
fn ratios(
    implicit: &[&SeedRun],
    explicit: &[&SeedRun],
    f: &dyn Fn(&SeedRun) -> Result<f64, String>,
) -> Vec<(u64, Result<f64, String>)> {
    explicit
        .iter()
        .map(|e| {
            let r = match implicit.iter().find(|i| i.seed == e.seed) {
                None => Err(format!("no implicit run of seed {}", e.seed)),
                Some(i) => f(e).and_then(|x| f(i).map(|y| x / y)),
            };
            (e.seed, r)
        })
        .collect()
}

/// The largest load of a run that went through it (see [`super::calibration::peak_reached`]).
fn peak_load(run: &SeedRun) -> Result<f64, String> {
    let (p, _) =
        metrics::peak(&run.records).ok_or_else(|| format!("no steps; {}", run.status()))?;
    if super::calibration::peak_reached(run) {
        Ok(p)
    } else {
        Err(format!(
            "the load never fell after its maximum {p:.2} kN ({})",
            run.status()
        ))
    }
}

/// The cross-check rows of one explicit case against the implicit case of the same scenario,
/// in report section `section`, named by `subject` (e.g. `tension block`), with a note where the
/// peaks part by more than [`TOL_PEAK`].
pub fn solver_checks(
    section: &str,
    subject: &str,
    implicit: &[&SeedRun],
    explicit: &[&SeedRun],
) -> (Vec<Check>, Vec<Why>) {
    let commands: Vec<String> = implicit
        .iter()
        .chain(explicit)
        .map(|r| r.command.clone())
        .collect();
    let stiffness = |r: &SeedRun| {
        initial_stiffness(&r.records).ok_or_else(|| format!("no steps; {}", r.status()))
    };
    let k = ratios(implicit, explicit, &stiffness);
    let (m, d) = aggregate(&k, "", 4);
    let k_check = Check::new(
        section,
        &format!("{subject}: explicit / implicit initial stiffness (first step), same packing"),
        "",
        Target::Within {
            reference: 1.0,
            tolerance: TOL_STIFFNESS,
        },
        "SPEC §6: within 0.5 %, every seed",
        m,
    )
    .with_detail(d)
    .for_every_seed(&k)
    .with_commands(commands.clone());
    let p = ratios(implicit, explicit, &peak_load);
    let (m, d) = aggregate(&p, "", 4);
    let p_check = Check::new(
        section,
        &format!("{subject}: explicit / implicit peak load, same packing"),
        "",
        Target::Within {
            reference: 1.0,
            tolerance: TOL_PEAK,
        },
        "SPEC §6: within 3 %, every seed",
        m,
    )
    .with_detail(d)
    .for_every_seed(&p)
    .with_commands(commands);
    let mut whys = Vec::new();
    if p_check.verdict == super::check::Verdict::Miss {
        // the seeds outside the target
        let outside = |seed: u64| {
            p.iter().any(|(s, r)| {
                *s == seed
                    && r.as_ref()
                        .is_ok_and(|x| meets(&p_check.target, *x) == Some(false))
            })
        };
        let notes: Vec<String> = explicit
            .iter()
            .filter(|e| outside(e.seed))
            .filter_map(|e| {
                let i = implicit.iter().find(|i| i.seed == e.seed)?;
                Some(format!(
                    "seed {}: {}",
                    e.seed,
                    parting(&i.records, &e.records)?
                ))
            })
            .collect();
        let same_network = if k_check.verdict == super::check::Verdict::Pass {
            " the stiffness row shows the same elastic network."
        } else {
            ""
        };
        whys.push(Why::new(
            &p_check,
            &format!(
                "The two solvers share the model, the laws and the packing;{same_network} Before the peak the histories can only differ where the implicit \
                 path snaps back: the explicit plate cannot go back, so it crosses that branch in a \
                 dynamic jump whose damage (the contacts that break in the transient) is not the static \
                 path's, and the two blocks carry the rest of the loading with different cracks. On seed 1 \
                 of the Table 1 tension block the explicit peak is a property of that path, not of the explicit \
                 solver's settings: a five times finer increment, ten halvings, a tolerance of 1e-5, local \
                 damping 0.95 or adaptive damping move it by less than 0.5 % (tests/explicit_tension_block.rs). {}",
                notes.join("; ")
            ),
        ));
    }
    (vec![k_check, p_check], whys)
}

/// Where the implicit path (`imp`) and the explicit one (`exp`) part before their peaks: the
/// first snap-back of the implicit path and the first dynamic jump of the explicit one, the
/// loads of both where the explicit path peaks, and the two peaks. `None` without peaks.
pub fn parting(imp: &[StepRecord], exp: &[StepRecord]) -> Option<String> {
    let (p_i, d_i) = metrics::peak(imp)?;
    let (p_e, d_e) = metrics::peak(exp)?;
    let k_i = imp.iter().position(|r| r.load_kn == p_i)?;
    let k_e = exp.iter().position(|r| r.load_kn == p_e)?;
    // deflections of a block in μm, of a beam in mm
    let block = d_i.max(d_e) < 0.1;
    let at = |d: f64| {
        if block {
            format!("{:.2} μm", 1e3 * d)
        } else {
            format!("{d:.4} mm")
        }
    };
    let snap = match imp[..k_i].iter().position(|r| r.snap_back == 1) {
        None => "the implicit path does not snap back before its peak".to_string(),
        Some(s) => {
            let before = if s > 0 { &imp[s - 1] } else { &imp[s] };
            // the snap-back branch: the first snap-back step to the first step whose
            // deflection grows again
            let end = imp[s..k_i]
                .iter()
                .position(|r| r.snap_back == 0)
                .map_or(k_i, |k| s + k);
            let back = imp[s..end]
                .iter()
                .min_by(|a, b| a.deflection_mm.total_cmp(&b.deflection_mm))
                .unwrap_or(before);
            format!(
                "the implicit path snaps back before its peak from {:.2} kN at δ = {} (step {}) to \
                 {:.2} kN at {}, then re-hardens",
                before.load_kn,
                at(before.deflection_mm),
                before.step,
                back.load_kn,
                at(back.deflection_mm)
            )
        }
    };
    let jump = match exp[..=k_e].iter().position(|r| r.control == DYNAMIC) {
        None => "the explicit path has no dynamic jump before its peak".to_string(),
        Some(j) => {
            let after = &exp[j];
            let (p0, d0, n0, w0) = if j > 0 {
                let b = &exp[j - 1];
                (
                    b.load_kn,
                    b.deflection_mm,
                    b.damaged_contacts,
                    b.dissipated_j,
                )
            } else {
                (0.0, 0.0, 0, 0.0)
            };
            format!(
                "the explicit plate jumps at δ = {} → {} (step {}: {:.2} → {:.2} kN, damaged contacts \
                 {} → {}, dissipated +{:.4} J in the jump), then re-hardens",
                at(d0),
                at(after.deflection_mm),
                after.step,
                p0,
                after.load_kn,
                n0,
                after.damaged_contacts,
                after.dissipated_j - w0
            )
        }
    };
    // on the implicit path up to its peak (after it the path snaps back)
    let beside = match metrics::load_at_deflection(&imp[..=k_i], d_e) {
        Some(p) => format!(
            "where the explicit path peaks, δ = {}, the two carry {:.2} kN (explicit) and {:.2} kN \
             (implicit; explicit {:+.2} %)",
            at(d_e),
            p_e,
            p,
            100.0 * (p_e / p - 1.0)
        ),
        None => format!(
            "the implicit path peaks before the explicit peak's δ = {}",
            at(d_e)
        ),
    };
    let after = exp[k_e + 1..]
        .iter()
        .position(|r| r.control == DYNAMIC)
        .map(|j| {
            let r = &exp[k_e + 1 + j];
            let b = &exp[k_e + j];
            format!(
                "; after its peak the explicit plate jumps again at δ = {} ({:.2} → {:.2} kN)",
                at(r.deflection_mm),
                b.load_kn,
                r.load_kn
            )
        })
        .unwrap_or_default();
    Some(format!(
        "{snap}; {jump}; {beside}{after}; peaks {:.2} kN at {} (explicit) against {:.2} kN at {} \
         (implicit, {:+.1} %)",
        p_e,
        at(d_e),
        p_i,
        at(d_i),
        100.0 * (p_e / p_i - 1.0)
    ))
}

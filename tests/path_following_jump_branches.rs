//! The fallbacks of a dynamic jump whose explicit relaxation does not reach its tolerance
//! (`jump.rs`), reached on the small notched beam by tight limits: the relaxation stalls after a
//! few cycles, its static completion has too few iterations to converge, and the relaxed state
//! stands as a loose step — after a relaxation on to a tenth of the tolerance, at its end state
//! when that got further, else at the relaxed state with the relaxed state's own histories.
//! Also the restarts of a diverging relaxation, and the static completion of a last-resort
//! relaxation that stalled far from its tolerance.
//!
//! Whatever stands, the energy the damping took can only grow: at a jump ΔW − ΔE − ΔD of the
//! jump is booked as damping, and a state standing with another state's damage made it fall
//! (Bažant–Kazemi d = 40.64 mm seed 1, jump 673, −0.137 J before 9bdc080); the balance error of
//! the steps before a jump stays in the error.

mod common;

use rcdem::implicit::path::{JumpLimits, NoObserver};
use rcdem::implicit::{run, Outcome, Settings};
use rcdem::scenario::Scenario;
use std::path::Path;

fn solve(limits: JumpLimits, max_iterations: usize, jump_cycles: usize) -> Outcome {
    solve_with(limits, max_iterations, jump_cycles, |_| {})
}

/// [`solve`] with further settings.
fn solve_with(
    limits: JumpLimits,
    max_iterations: usize,
    jump_cycles: usize,
    set: impl Fn(&mut Settings),
) -> Outcome {
    let s = Scenario::load(Path::new("tests/data/notched_beam_small.toml")).unwrap();
    let (_, _, mut model) = rcdem::job::prepare(&s).unwrap();
    let mut settings = Settings::from_scenario(&s, &model);
    // few enough that the attempts on the softening branch fail, and so the static completions
    settings.max_iterations = max_iterations;
    settings.jump_cycles = jump_cycles;
    settings.jump = limits;
    set(&mut settings);
    let out = run(&mut model, &settings, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    out
}

fn assert_energy(out: &Outcome) {
    common::assert_energy_with_jumps(&out.records);
}

fn jump_records(out: &Outcome) -> impl Iterator<Item = &rcdem::record::StepRecord> {
    out.records.iter().filter(|r| r.control == "jump")
}

fn jumps(out: &Outcome) -> usize {
    jump_records(out).count()
}

/// Every jump ended in static equilibrium (its residual at the step tolerance's order), not
/// standing loose at its relaxation's ratio.
fn assert_jumps_end_in_equilibrium(out: &Outcome) {
    for r in jump_records(out) {
        assert!(
            r.residual <= 1e-5,
            "jump {} stood at {:.2e}",
            r.step,
            r.residual
        );
    }
}

#[test]
fn stalled_jumps_stand_loose_and_the_damping_only_takes_energy() {
    let out = solve(
        JumpLimits {
            tolerance: 1e-6,
            stall_cycles: 40,
            near_miss: 1e6,
            ..JumpLimits::default()
        },
        2,
        usize::MAX,
    );
    eprintln!("{} jumps; {:?}", jumps(&out), out.timings);
    assert_energy(&out);
    assert!(
        out.timings.stood_relaxed > 0,
        "no jump stood at its relaxed state: the branch under test was not reached"
    );
    assert!(out.timings.stood_relaxed_on > 0);
    // the local damping ended further off than the adaptive damping before it, and the
    // relaxation went back to the adaptive damping's end (its sub-commits undone)
    assert!(out.timings.local_reverts > 0);
}

/// A last-resort relaxation (after the preconditioned relaxation failed: here it has no
/// cycles) that stalls far above its tolerance is completed statically: the run crosses its
/// snap-throughs, every jump ending in static equilibrium. Before, such a jump ended the run
/// (Bažant–Kazemi d = 40.64 mm seed 2 at its running maximum: 2.1e-2 after 100,075 cycles).
#[test]
fn last_resort_stalls_are_completed_statically() {
    let out = solve(
        JumpLimits {
            tolerance: 1e-9,
            stall_cycles: 300,
            near_miss: 1.0,
            settle_cycles: 0,
            // the relaxation runs to its stall (from ten times this tolerance, the completion
            // would finish the jumps before they stall)
            early_completion: 1.0,
            ..JumpLimits::default()
        },
        6,
        1_000,
    );
    eprintln!("{} jumps; {:?}", jumps(&out), out.timings);
    assert!(out.completed, "{}", out.stop_reason);
    assert!(jumps(&out) > 0);
    assert!(
        out.timings.completed_stalls > 0,
        "no stalled relaxation was completed statically: the branch under test was not reached"
    );
    assert_eq!(out.timings.settled_jumps, 0);
    assert_jumps_end_in_equilibrium(&out);
    assert_energy(&out);
}

/// A jump relaxation that diverges (here: masses a twentieth of Eq. 8's, far below the
/// stability limit of the centred differences) starts again from the jump's start with the
/// elastic masses; the run crosses its snap-throughs as with the production masses.
#[test]
fn a_diverging_jump_restarts_with_the_elastic_masses() {
    let out = solve(
        JumpLimits {
            masses: rcdem::explicit::masses::MassScaling {
                mass_factor: 0.05,
                ..Default::default()
            },
            ..JumpLimits::default()
        },
        6,
        usize::MAX,
    );
    eprintln!("{} jumps; {:?}", jumps(&out), out.timings);
    assert!(out.completed, "{}", out.stop_reason);
    let n = jumps(&out);
    assert!(n > 0);
    assert!(
        out.timings.jump_restarts >= n,
        "{} restarts for {n} jumps: the light masses did not diverge",
        out.timings.jump_restarts
    );
    assert_eq!(out.timings.settled_jumps, 0);
    assert_energy(&out);
}

/// A preconditioned relaxation still gaining at its cycle cap goes on to its first stall (at
/// most four times the cap): with a cap of 30 cycles, below what these jumps take (50–90), every
/// jump is still done by it, none by the explicit relaxation after it. Before, such a
/// relaxation failed at its cap (Bažant–Kazemi d = 60.96 mm seed 2 at its maximum: 2.6e-4 at
/// cycle 3,000, the best at cycle 2,976).
#[test]
fn a_gaining_preconditioned_relaxation_goes_past_its_cap() {
    let out = solve(
        JumpLimits {
            settle_cycles: 30,
            ..JumpLimits::default()
        },
        6,
        0,
    );
    eprintln!("{} jumps; {:?}", jumps(&out), out.timings);
    assert!(out.completed, "{}", out.stop_reason);
    let n = jumps(&out);
    assert!(n > 0);
    assert_eq!(
        out.timings.settled_jumps, n,
        "a jump fell back to the explicit relaxation"
    );
    assert!(
        jump_records(&out).any(|r| r.iterations > 30),
        "no jump went past the cap: the branch under test was not reached"
    );
    assert_energy(&out);
}

/// A jump's relaxation is first taken to ten times its tolerance and completed statically from
/// there (`JumpLimits::early_completion`): on the small notched beam (24 iterations per attempt:
/// one jump on its softening branch) the jump ends in static equilibrium after 206 cycles and
/// iterations instead of 682 by a relaxation to the tolerance, and the beam carries the same
/// peak.
#[test]
fn jumps_are_completed_statically_from_the_completion_bound() {
    let early = solve(JumpLimits::default(), 24, usize::MAX);
    let late = solve(
        JumpLimits {
            early_completion: 1.0,
            ..JumpLimits::default()
        },
        24,
        usize::MAX,
    );
    let cycles = |out: &Outcome| -> usize { jump_records(out).map(|r| r.iterations).sum() };
    eprintln!(
        "early: {} jumps, {} cycles; {:?}",
        jumps(&early),
        cycles(&early),
        early.timings
    );
    eprintln!(
        "late: {} jumps, {} cycles; {:?}",
        jumps(&late),
        cycles(&late),
        late.timings
    );
    assert!(early.completed && late.completed);
    assert!(
        early.timings.early_completions > 0,
        "no jump was completed from the completion bound: the branch under test was not reached"
    );
    assert_eq!(late.timings.early_completions, 0);
    assert_jumps_end_in_equilibrium(&early);
    let per_jump = |out: &Outcome| cycles(out) as f64 / jumps(out).max(1) as f64;
    // measured 206 against 682: the completion from 1e-2 must save at least half the cycles
    assert!(
        per_jump(&early) < 0.5 * per_jump(&late),
        "{:.0} cycles per jump from the completion bound, {:.0} from the tolerance",
        per_jump(&early),
        per_jump(&late)
    );
    let peak = |out: &Outcome| out.records.iter().map(|r| r.load_kn).fold(0.0, f64::max);
    let (p1, p2) = (peak(&early), peak(&late));
    assert!((p1 - p2).abs() <= 0.01 * p2, "peaks {p1} and {p2}");
    assert_energy(&early);
}

/// The jump's last relaxation (here every jump's: the first relaxation has one cycle and the
/// preconditioned one none) keeps the adaptive damping to the full stall window, whatever
/// `adaptive_stall_cycles` says: the early hand-over to the local damping is a speed-up of the
/// first relaxation only. Before, a last relaxation handed over after 2,000 cycles and ended the
/// run where the full window had gone through (AE10 seed 1 at f2630af, 1.86 mm: the local
/// damping ended at 2.3e-2 after 52,139 cycles). Both runs take the same path to the last bit.
#[test]
fn the_last_relaxation_keeps_the_adaptive_damping_to_its_stall() {
    let limits = |adaptive_stall_cycles| JumpLimits {
        tolerance: 1e-9,
        stall_cycles: 300,
        near_miss: 1.0,
        settle_cycles: 0,
        early_completion: 1.0,
        adaptive_stall_cycles,
        ..JumpLimits::default()
    };
    let early = solve(limits(1), 6, 1);
    let full = solve(limits(300), 6, 1);
    eprintln!("{} jumps; {:?}", jumps(&early), early.timings);
    assert!(
        jumps(&early) > 0,
        "no jump: the branch under test was not reached"
    );
    assert_eq!(early.timings.settled_jumps, 0);
    assert_eq!(early.records.len(), full.records.len());
    for (a, b) in early.records.iter().zip(&full.records) {
        assert_eq!(
            (a.load_kn, a.deflection_mm, a.iterations),
            (b.load_kn, b.deflection_mm, b.iterations),
            "step {}",
            a.step
        );
    }
}

/// A jump's last relaxation that fails without diverging (here: masses a thousand times Eq. 8's,
/// so slow that it stops at its cycle cap far from equilibrium, and a static completion with too
/// few iterations to finish from there) is done once more from the jump's start with the
/// elastic masses, which take it to equilibrium: the run crosses its snap-throughs with no
/// failed jump and ends on the branch the run with Eq. 8's masses ends on. Before, such a jump failed (AE10 with K = 5, seed 2, step 1,377: the secant
/// masses let the bar segments ring at 1e4 N for 100,000 cycles; the elastic masses converged in
/// 586 cycles).
#[test]
fn a_last_relaxation_that_fails_is_done_again_with_the_elastic_masses() {
    let limits = |mass_factor: f64| JumpLimits {
        masses: rcdem::explicit::masses::MassScaling {
            mass_factor,
            ..Default::default()
        },
        max_cycles: 3_000,
        stall_cycles: 3_000,
        settle_cycles: 0,
        early_completion: 1.0,
        ..JumpLimits::default()
    };
    let no_last_resort = |s: &mut Settings| s.last_resort = false;
    let out = solve_with(limits(1e3), 6, 5, no_last_resort);
    eprintln!("{} jumps; {:?}", jumps(&out), out.timings);
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert!(out.completed, "{}", out.stop_reason);
    assert!(
        out.timings.elastic_mass_retries > 0,
        "no last relaxation was done again: the branch under test was not reached"
    );
    assert_eq!(out.timings.failed_jumps, 0);
    assert_eq!(out.timings.jump_restarts, 0, "no relaxation diverged");
    assert_energy(&out);
    // the same beam with Eq. 8's masses: no retry, and the same peak and end
    let production = solve_with(limits(1.0), 6, 5, no_last_resort);
    let ends = |o: &Outcome| {
        let peak = o.records.iter().map(|r| r.load_kn).fold(0.0, f64::max);
        let last = o.records.last().unwrap();
        (peak, last.deflection_mm, last.load_kn)
    };
    assert_eq!(production.timings.elastic_mass_retries, 0);
    let ((p_h, d_h, l_h), (p_p, d_p, l_p)) = (ends(&out), ends(&production));
    // the peak comes before the first jump: the same path
    assert_eq!(p_h.to_bits(), p_p.to_bits());
    // after the jumps, the same branch (measured: 0.49974 and 0.49970 kN at 0.0517 mm)
    assert!(
        (d_h - d_p).abs() < 1e-3 * d_p,
        "end deflection {d_h} against {d_p}"
    );
    assert!(
        (l_h - l_p).abs() < 1e-3 * l_p,
        "end load {l_h} against {l_p}"
    );
}

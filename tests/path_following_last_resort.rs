//! The last resort of a step that no control could take (`ladder.rs`): on the small notched
//! beam with six iterations per attempt and no dynamic jump, the run without it ends at step 90
//! (every control and halving failed); with it, the same path up to there, bit for bit, one
//! step taken loose within twice the loose bound, and the run goes on to its step cap in energy
//! balance. Before the last resort existed, such a step ended the run (AE10 with K = 5, seed 1,
//! at 40.84 kN: the best residual 1.04e-4 F_ref against the loose bound 1e-4). Also the
//! production order, where the last resort follows a failed dynamic jump.

mod common;

use rcdem::implicit::path::{JumpLimits, NoObserver};
use rcdem::implicit::{run, Outcome, Settings};
use rcdem::scenario::Scenario;
use std::path::Path;

fn solve(last_resort: bool) -> Outcome {
    solve_with(last_resort, |s| s.snap_through = false)
}

fn solve_with(last_resort: bool, set: impl Fn(&mut Settings)) -> Outcome {
    let s = Scenario::load(Path::new("tests/data/notched_beam_small.toml")).unwrap();
    let (_, _, mut model) = rcdem::job::prepare(&s).unwrap();
    let mut settings = Settings::from_scenario(&s, &model);
    settings.max_iterations = 6;
    settings.max_steps = 120;
    settings.last_resort = last_resort;
    set(&mut settings);
    run(&mut model, &settings, &mut NoObserver).unwrap()
}

#[test]
fn a_step_no_control_takes_goes_on_as_a_loose_last_resort_on_the_same_path() {
    let without = solve(false);
    let failed = without.failure.as_ref().map(|e| e.to_string());
    assert!(
        failed.is_some(),
        "the run without the last resort did not fail: the branch under test was not reached"
    );
    let ended = without.records.len();
    let with = solve(true);
    assert!(with.failure.is_none(), "{:?}", with.failure);
    assert!(with.timings.last_resort_steps >= 1);
    assert!(
        with.records.len() > ended + 1,
        "the last resort took the run from {ended} to {} steps",
        with.records.len()
    );
    // the same path up to the failure, bit for bit
    for (a, b) in without.records.iter().zip(&with.records) {
        assert_eq!(a.load_kn.to_bits(), b.load_kn.to_bits(), "step {}", a.step);
        assert_eq!(a.deflection_mm.to_bits(), b.deflection_mm.to_bits());
    }
    // the step the run without it could not take is loose, within twice the loose bound
    let taken = &with.records[ended];
    assert_eq!(taken.loose, 1, "{taken:?}");
    assert!(
        taken.residual > 0.0 && taken.residual <= 2.0 * 100.0 * 1e-6,
        "{}",
        taken.residual
    );
    common::assert_energy_with_jumps(&with.records);
    eprintln!(
        "without: {ended} steps ({}); with: {} steps, {} last-resort steps",
        failed.unwrap_or_default(),
        with.records.len(),
        with.timings.last_resort_steps
    );
}

/// The production order: the dynamic jump first, the last resort when it fails. Jumps made to
/// fail (five cycles, no preconditioned relaxation, a tolerance of 1e-9) end the run without
/// the last resort; with it, every failed jump is followed by a step of the last resort and
/// the run reaches its step cap in energy balance.
#[test]
fn a_failed_jump_is_followed_by_the_last_resort() {
    let failing = |s: &mut Settings| {
        s.jump_cycles = 5;
        s.jump = JumpLimits {
            tolerance: 1e-9,
            near_miss: 1.0,
            max_cycles: 5,
            settle_cycles: 0,
            stall_cycles: 5,
            ..JumpLimits::default()
        };
    };
    let without = solve_with(false, failing);
    assert!(
        without.failure.is_some(),
        "the jumps did not fail: branch not reached"
    );
    assert_eq!(without.timings.failed_jumps, 1);
    let with = solve_with(true, failing);
    assert!(with.failure.is_none(), "{:?}", with.failure);
    assert_eq!(with.records.len(), 120);
    assert!(with.timings.failed_jumps >= 1);
    // every failed jump is followed by a last-resort step (a step after one may take the last
    // resort before its jump, without a failed jump: at least as many last-resort steps)
    assert!(with.timings.last_resort_steps >= with.timings.failed_jumps);
    assert!(with.records.iter().all(|r| r.control != "jump"));
    let ended = without.records.len();
    for (a, b) in without.records.iter().zip(&with.records) {
        assert_eq!(a.load_kn.to_bits(), b.load_kn.to_bits(), "step {}", a.step);
    }
    assert_eq!(with.records[ended].loose, 1);
    common::assert_energy_with_jumps(&with.records);
}

//! A run stopped inside a dynamic jump (the relaxation ends at the stop request, the step is not
//! taken) keeps the checkpoint of the state before that step, and the run continued from it
//! follows the uninterrupted path bit for bit. Its own test binary: the stop request is
//! process-wide.

mod common;

use common::Checkpoints;
use rcdem::implicit::{path::NoObserver, resume, run};

/// Few enough iterations that the attempts on the softening branch fail and jumps cross it.
fn setup() -> (rcdem::model::Model, rcdem::implicit::Settings) {
    common::notched_beam(Some(6), None)
}

#[test]
fn a_stop_inside_a_jump_keeps_the_checkpoint_before_its_step() {
    let (mut model, settings) = setup();
    let plain = run(&mut model, &settings, &mut NoObserver).unwrap();
    assert!(plain.completed, "{}", plain.stop_reason);
    // a jump whose relaxation outlasts the stop check (every 256 cycles)
    let jump = plain
        .records
        .iter()
        .find(|r| r.control == "jump" && r.iterations > 600)
        .expect("a long jump")
        .step;
    let (mut model, settings) = setup();
    let mut obs = Checkpoints {
        stop_in: Some(jump),
        ..Default::default()
    };
    let stopped = run(&mut model, &settings, &mut obs).unwrap();
    rcdem::interrupt::clear();
    assert_eq!(stopped.stop_reason, rcdem::interrupt::STOP_REASON);
    assert_eq!(
        stopped.records.len(),
        jump - 1,
        "the jump's step is not taken"
    );
    assert_eq!(obs.taken.len(), 1);
    let cp = obs.taken.pop().unwrap();
    assert_eq!(cp.next_step, jump);
    let (mut model, settings) = setup();
    let resumed = resume(&mut model, &settings, &mut NoObserver, cp).unwrap();
    assert_eq!(resumed.records, plain.records);
    assert!(resumed
        .u
        .iter()
        .zip(&plain.u)
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    assert_eq!(resumed.timings.all_iterations, plain.timings.all_iterations);
}

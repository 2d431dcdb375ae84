//! A run continued from a checkpoint (`rcdem::implicit::resume`) follows the path of the
//! uninterrupted run bit for bit: the same records (every float equal), the same final
//! displacements and the same attempt counters, from checkpoints taken at the first step, on
//! the pre-peak branch, after dynamic jumps (explicit and preconditioned relaxations) and near
//! the end; and taking checkpoints does not change the path.

mod common;

use common::{notched_beam as setup, Checkpoints};
use rcdem::implicit::{path::NoObserver, resume, run, Outcome};
use rcdem::record::StepRecord;

/// The attempt counters of a run (its seconds differ from run to run).
fn counters(o: &Outcome) -> Vec<usize> {
    let t = &o.timings;
    vec![
        t.rejected_attempts,
        t.all_iterations,
        t.newton_rescues,
        t.lock_retries,
        t.lock_rescues,
        t.held_bonds,
        t.settled_jumps,
        t.completed_stalls,
        t.early_completions,
        t.jump_restarts,
        t.local_reverts,
        t.stood_relaxed_on,
        t.stood_relaxed,
        t.last_resort_steps,
        t.failed_jumps,
        t.elastic_mass_retries,
        o.factorizations,
    ]
}

fn same_path(a: &Outcome, b: &Outcome, what: &str) {
    assert_eq!(a.records.len(), b.records.len(), "{what}: steps");
    for (x, y) in a.records.iter().zip(&b.records) {
        assert_eq!(x, y, "{what}: step {}", x.step);
    }
    assert!(
        a.u.iter()
            .zip(&b.u)
            .all(|(x, y)| x.to_bits() == y.to_bits()),
        "{what}: final displacements"
    );
    assert_eq!(a.load.to_bits(), b.load.to_bits(), "{what}: final load");
    assert_eq!(a.stop_reason, b.stop_reason, "{what}");
    assert_eq!(a.completed, b.completed, "{what}");
    assert_eq!(counters(a), counters(b), "{what}: counters");
}

/// Run once with checkpoints before the steps `at` (chosen by `pick` from the plain run's
/// records) and continue from each.
fn check(
    max_iterations: Option<usize>,
    jump_cycles: Option<usize>,
    pick: impl Fn(&[StepRecord]) -> Vec<usize>,
) -> Outcome {
    let (mut model, settings) = setup(max_iterations, jump_cycles);
    let plain = run(&mut model, &settings, &mut NoObserver).unwrap();
    assert!(
        plain.failure.is_none() && plain.completed,
        "{}",
        plain.stop_reason
    );
    let mut at = pick(&plain.records);
    at.sort_unstable();
    at.dedup();
    assert!(!at.is_empty());
    let (mut model, settings) = setup(max_iterations, jump_cycles);
    let mut keep = Checkpoints {
        at: at.clone(),
        ..Default::default()
    };
    let kept = run(&mut model, &settings, &mut keep).unwrap();
    same_path(&plain, &kept, "with checkpoints taken");
    assert_eq!(keep.taken.len(), at.len());
    for cp in keep.taken {
        let next = cp.next_step;
        assert_eq!(
            cp.records(),
            &plain.records[..next - 1],
            "records before step {next}"
        );
        let (mut model, settings) = setup(max_iterations, jump_cycles);
        let resumed = resume(&mut model, &settings, &mut NoObserver, cp).unwrap();
        same_path(&plain, &resumed, &format!("continued before step {next}"));
    }
    plain
}

#[test]
fn a_run_continued_from_a_checkpoint_follows_the_same_path() {
    let plain = check(None, None, |r| {
        let peak = r
            .iter()
            .max_by(|a, b| a.load_kn.total_cmp(&b.load_kn))
            .unwrap()
            .step;
        vec![1, 2, peak / 2, peak + 1, r.len()]
    });
    eprintln!("plain: {} steps", plain.records.len());
}

#[test]
fn a_run_continued_after_dynamic_jumps_follows_the_same_path() {
    for jump_cycles in [None, Some(0)] {
        let plain = check(Some(6), jump_cycles, |r| {
            let jumps: Vec<usize> = r
                .iter()
                .filter(|x| x.control == "jump")
                .map(|x| x.step)
                .collect();
            assert!(jumps.len() >= 2, "{} jumps", jumps.len());
            // right after the first jump, after the last one (unless the run ended with it), and
            // just before a later jump
            let last = (jumps[jumps.len() - 1] + 1).min(r.len());
            vec![jumps[0] + 1, last, jumps[1]]
        });
        eprintln!(
            "jump_cycles {jump_cycles:?}: {} steps, {} settled jumps",
            plain.records.len(),
            plain.timings.settled_jumps
        );
        if jump_cycles == Some(0) {
            assert!(plain.timings.settled_jumps > 0);
        }
    }
}

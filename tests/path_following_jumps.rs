//! Dynamic jumps across snap-throughs on a small notched beam, by the explicit relaxation and by
//! the preconditioned relaxation (`settle.rs`): with so few iterations per attempt that the
//! controls fail wherever contacts soften, the path is crossed by jumps; both kinds reach the
//! same post-peak branch with the energy balance closed (W = E + D + L, L the energy the damping
//! took) at every step.

mod common;

use rcdem::implicit::{path::NoObserver, run, Outcome};

fn solve(jump_cycles: usize) -> Outcome {
    let (mut model, settings) = common::notched_beam(Some(MAX_ITERATIONS), Some(jump_cycles));
    let out = run(&mut model, &settings, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    out
}

/// Few enough that the attempts on the softening branch fail.
const MAX_ITERATIONS: usize = 6;

fn peak(o: &Outcome) -> f64 {
    o.records.iter().map(|r| r.load_kn).fold(0.0, f64::max)
}

fn jumps(o: &Outcome) -> usize {
    o.records.iter().filter(|r| r.control == "jump").count()
}

#[test]
fn preconditioned_and_explicit_jumps_reach_the_same_branch() {
    let explicit = solve(usize::MAX);
    let settled = solve(0);
    eprintln!(
        "explicit: {} steps, {} jumps, peak {:.4} kN, D {:.5} J, {:?}; preconditioned: {} steps, {} jumps ({} settled), peak {:.4} kN, D {:.5} J, {:?}",
        explicit.records.len(),
        jumps(&explicit),
        peak(&explicit),
        explicit.records.last().unwrap().dissipated_j,
        explicit.timings,
        settled.records.len(),
        jumps(&settled),
        settled.timings.settled_jumps,
        peak(&settled),
        settled.records.last().unwrap().dissipated_j,
        settled.timings
    );
    assert!(jumps(&explicit) > 0 && jumps(&settled) > 0);
    assert_eq!(explicit.timings.settled_jumps, 0);
    assert_eq!(settled.timings.settled_jumps, jumps(&settled));
    for o in [&explicit, &settled] {
        assert!(o.completed, "{}", o.stop_reason);
        common::assert_energy_with_jumps(&o.records);
    }
    let (pe, ps) = (peak(&explicit), peak(&settled));
    assert!((pe - ps).abs() < 0.02 * pe, "peaks {pe} vs {ps}");
    let dissipated = |o: &Outcome| o.records.last().unwrap().dissipated_j;
    let (de, ds) = (dissipated(&explicit), dissipated(&settled));
    assert!((de - ds).abs() < 0.05 * de, "dissipation {de} vs {ds} J");
}

//! A stop requested by the user (SIGINT/SIGTERM, [`rcdem::interrupt`]) ends a relaxation that
//! would otherwise run for a million cycles at its next check (every 256 cycles), so that a run
//! stopped during a long dynamic jump ends at once with its results written. Its own test binary:
//! the request is process-wide.

#[path = "explicit_models.rs"]
mod models;

use rcdem::explicit::{relax, Damping, Dynamics, Loading};

#[test]
fn a_requested_stop_ends_a_relaxation() {
    let mut m = models::beam(10, 3, 0.1, 1, &models::table1);
    let loading = Loading::from_model(&m).unwrap();
    let mut d = Dynamics::loaded(&m, &loading);
    loading.apply(1e-3, &mut d.u);
    d.set_masses(&m, &Default::default(), 1.0);
    d.rest();
    let stop = relax::Stop {
        tolerance: 0.0, // never met
        max_cycles: 1_000_000,
        peak: 0.0,
        force_scale: 1.0,
        moment_arm: 1.0,
        divergence: 1e12,
        sub_commit: None,
        stall_cycles: 1_000_000,
        abort_on_limits: None,
    };
    // without a request it runs on
    let short = relax::Stop {
        max_cycles: 600,
        ..stop
    };
    let r = relax::relax(&mut m, &mut d, &Damping::Adaptive, Some(&loading), &short);
    assert_eq!(r.cycles, 600, "{r:?}");
    rcdem::interrupt::request();
    let r = relax::relax(&mut m, &mut d, &Damping::Adaptive, Some(&loading), &stop);
    assert!(!r.converged && !r.diverged, "{r:?}");
    assert!(r.cycles < 256, "{r:?}");
}

//! Path following on a small notched beam (1,700 DOFs): energy balance every step, load–CMOD
//! single-valued, the same curve under another control and with half the step size, the same
//! curve bit for bit for the same seed.

use rcdem::implicit::{path::NoObserver, run, Outcome, Settings};
use rcdem::record::StepRecord;
use rcdem::scenario::{Control, Scenario};
use std::path::Path;

fn scenario() -> Scenario {
    Scenario::load(Path::new("tests/data/notched_beam_small.toml")).unwrap()
}

fn solve(control: Control, step_cap: Option<f64>) -> Outcome {
    let s = scenario();
    let (_, _, mut model) = rcdem::job::prepare(&s).unwrap();
    let mut settings = Settings::from_scenario(&s, &model);
    settings.control = control;
    settings.step_cap = step_cap;
    let out = run(&mut model, &settings, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    out
}

/// Load at a given CMOD by linear interpolation at the first crossing of the load–CMOD curve.
fn load_at_cmod(r: &[StepRecord], cmod: f64) -> Option<f64> {
    let lo = |w: &[StepRecord]| w[0].cmod_mm.min(w[1].cmod_mm);
    let hi = |w: &[StepRecord]| w[0].cmod_mm.max(w[1].cmod_mm);
    let with_origin: Vec<StepRecord> = std::iter::once(StepRecord::default())
        .chain(r.iter().cloned())
        .collect();
    with_origin
        .windows(2)
        .find(|w| lo(w) <= cmod && cmod <= hi(w) && hi(w) > lo(w))
        .map(|w| {
            let t = (cmod - w[0].cmod_mm) / (w[1].cmod_mm - w[0].cmod_mm);
            w[0].load_kn + t * (w[1].load_kn - w[0].load_kn)
        })
}

fn peak(r: &[StepRecord]) -> f64 {
    r.iter().map(|x| x.load_kn).fold(0.0, f64::max)
}

#[test]
fn energy_balance_every_step_and_single_valued_load_cmod() {
    let out = solve(Control::Auto, None);
    assert!(out.completed, "{}", out.stop_reason);
    let p = peak(&out.records);
    let last = out.records.last().unwrap();
    assert!(
        last.load_kn < 0.4 * p,
        "softened to {} of the peak",
        last.load_kn / p
    );
    // Load–CMOD single-valued: on this small ligament (about eight contacts across) a contact
    // failing drops the load at an almost constant CMOD, where CMOD may recede by a few
    // micrometres (a local CMOD snap-back at the event); it never recedes by more than 2 % of its
    // value, and it grows over the run.
    let mut cmod = 0.0f64;
    for r in &out.records {
        assert!(
            r.energy_error.abs() <= 1e-3,
            "step {}: |W − E − D|/W = {}",
            r.step,
            r.energy_error
        );
        assert!(
            r.cmod_mm > 0.98 * cmod,
            "step {}: CMOD {} after {}",
            r.step,
            r.cmod_mm,
            cmod
        );
        cmod = cmod.max(r.cmod_mm);
    }
    assert!(last.dissipated_j > 0.0);
}

/// Two runs follow the same curve: peaks within 2 % and loads at equal CMOD within `tol` of the
/// peak at 19 points (at least 10 of which both curves reach).
fn assert_same_curve(a: &Outcome, b: &Outcome, tol: f64) {
    let (pa, pb) = (peak(&a.records), peak(&b.records));
    assert!((pa - pb).abs() < 0.02 * pa, "peaks {pa} vs {pb}");
    let end = a
        .records
        .last()
        .unwrap()
        .cmod_mm
        .min(b.records.last().unwrap().cmod_mm);
    let mut compared = 0;
    for k in 1..20 {
        let c = end * k as f64 / 20.0;
        if let (Some(la), Some(lb)) = (load_at_cmod(&a.records, c), load_at_cmod(&b.records, c)) {
            assert!((la - lb).abs() < tol * pa, "CMOD {c}: {la} vs {lb}");
            compared += 1;
        }
    }
    assert!(compared >= 10, "only {compared} points compared");
}

#[test]
fn half_the_step_size_gives_the_same_curve() {
    let a = solve(Control::Auto, Some(4e-4));
    let b = solve(Control::Auto, Some(2e-4));
    assert_same_curve(&a, &b, 0.03);
}

#[test]
fn cmod_based_and_dissipation_control_give_the_same_curve() {
    let a = solve(Control::Auto, None);
    let b = solve(Control::Dissipation, None);
    assert!(b.records.iter().any(|r| r.control == "dissipation"));
    assert_same_curve(&a, &b, 0.05);
}

#[test]
fn same_seed_same_curve_bit_for_bit() {
    let a = solve(Control::Auto, None);
    let b = solve(Control::Auto, None);
    assert_eq!(a.records, b.records);
    assert_eq!(a.u, b.u);
}

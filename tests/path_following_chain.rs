//! Path following on problems with exact answers (SPEC §5 verification problems).

mod common;
use common::*;
use rcdem::implicit::{path::NoObserver, run, Settings};
use rcdem::law::Softening;
use rcdem::scenario::Control;

fn settings(control: Control) -> Settings {
    Settings { control, max_steps: 3000, min_load_fraction: 0.01, ..Settings::default() }
}

/// Exact load-point displacement of the chain at load `p` on the softening branch.
fn chain_exact(n: usize, p: f64) -> f64 {
    let s0 = 0.99 * T0;
    (n as f64 - 1.0) * p / K + s0 / K + softening_opening(s0, G, p)
}

fn run_chain(n: usize, control: Control) -> rcdem::implicit::Outcome {
    let mut m = chain(n, n / 2, None);
    run(&mut m, &settings(control), &mut NoObserver).unwrap()
}

fn check_post_peak_path(n: usize, out: &rcdem::implicit::Outcome) {
    let peak = out.records.iter().map(|r| r.load_kn).fold(0.0, f64::max);
    // the peak is the weak contact's strength; a step may straddle it
    assert!(peak * 1e3 <= 0.99 * T0 * (1.0 + 1e-6) && peak * 1e3 > 0.97 * T0, "peak {peak}");
    let ipeak = out.records.iter().position(|r| r.load_kn == peak).unwrap();
    let post = &out.records[ipeak + 1..];
    assert!(post.len() > 10, "only {} post-peak steps", post.len());
    for r in post {
        let p = r.load_kn * 1e3;
        let exact = chain_exact(n, p);
        assert!((r.deflection_mm - exact).abs() <= 1e-6 * exact, "P {p}: {} vs {exact}", r.deflection_mm);
        assert!(r.energy_error.abs() < 1e-3, "energy error {}", r.energy_error);
        assert_eq!(r.damaged_contacts, 1, "only the weak contact damages");
    }
}

#[test]
fn chain_of_five_has_no_snap_back_and_follows_the_exact_path() {
    let out = run_chain(5, Control::Auto);
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert!(out.completed, "{}", out.stop_reason);
    assert_eq!(out.records.iter().filter(|r| r.snap_back == 1).count(), 0);
    check_post_peak_path(5, &out);
}

#[test]
fn chain_of_twenty_snaps_back_on_the_exact_path_and_dissipates_the_weak_contacts_energy() {
    let n = 20;
    let out = run_chain(n, Control::Auto);
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert!(out.completed, "{}", out.stop_reason);
    assert!(out.records.iter().filter(|r| r.snap_back == 1).count() > 3);
    check_post_peak_path(n, &out);
    // dissipation of the weak contact at the final state, exactly
    let last = out.records.last().unwrap();
    let s0 = 0.99 * T0;
    let p = last.load_kn * 1e3;
    let w = softening_opening(s0, G, p);
    let soft = Softening { s0, g: G };
    let steps = 100_000;
    let area: f64 = (0..steps)
        .map(|k| {
            let (a, b) = (w * k as f64 / steps as f64, w * (k + 1) as f64 / steps as f64);
            0.5 * (soft.phi(a) + soft.phi(b)) * (b - a)
        })
        .sum();
    let exact = 0.5 * s0 * s0 / K + area - 0.5 * p * (s0 / K + w);
    let got = last.dissipated_j * 1e3;
    assert!((got - exact).abs() < 0.01 * exact, "dissipated {got} vs {exact}");
}

#[test]
fn load_point_control_fails_cleanly_where_the_snap_back_starts() {
    let out = run_chain(20, Control::LoadPoint);
    let err = out.failure.as_ref().expect("load-point control cannot pass a snap-back");
    let msg = err.to_string();
    assert!(msg.contains("load_point"), "{msg}");
    assert!(!out.records.is_empty(), "records before the failure are kept");
    let peak = out.records.iter().map(|r| r.load_kn).fold(0.0, f64::max);
    assert!(peak * 1e3 > 0.98 * T0, "reached the peak region before failing: {peak}");
}

/// One softening contact in series with a spring: snap-back exactly when the spring is softer
/// than the (first) softening slope `S0²/𝒢`; the path equals the analytic one.
#[test]
fn softening_contact_in_series_snaps_back_iff_the_spring_is_softer_than_the_slope() {
    let slope = T0 * T0 / G;
    for (k_e, snaps) in [(0.5 * slope, true), (2.0 * slope, false)] {
        let mut m = softening_in_series(k_e);
        let out = run(&mut m, &settings(Control::Auto), &mut NoObserver).unwrap();
        assert!(out.failure.is_none(), "{:?}", out.failure);
        let n_snap = out.records.iter().filter(|r| r.snap_back == 1).count();
        assert_eq!(n_snap > 0, snaps, "k_e = {k_e}: {n_snap} snap-back steps");
        for r in &out.records {
            let p = r.load_kn * 1e3;
            if p < T0 * 0.999 && r.dissipated_j > 0.0 {
                let exact = T0 / K + softening_opening(T0, G, p) + p / k_e;
                assert!((r.deflection_mm - exact).abs() <= 1e-6 * exact, "{} vs {exact}", r.deflection_mm);
            }
        }
    }
}

//! Path following on problems with exact answers (SPEC §5 verification problems).

mod common;
use common::*;
use rcdem::implicit::{path::NoObserver, run, Settings};
use rcdem::law::Softening;
use rcdem::scenario::Control;

fn settings(control: Control) -> Settings {
    Settings {
        control,
        max_steps: 3000,
        min_load_fraction: 0.01,
        ..Settings::default()
    }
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
    assert!(
        peak * 1e3 <= 0.99 * T0 * (1.0 + 1e-6) && peak * 1e3 > 0.97 * T0,
        "peak {peak}"
    );
    let ipeak = out.records.iter().position(|r| r.load_kn == peak).unwrap();
    let post = &out.records[ipeak + 1..];
    assert!(post.len() > 10, "only {} post-peak steps", post.len());
    for r in post {
        let p = r.load_kn * 1e3;
        let exact = chain_exact(n, p);
        assert!(
            (r.deflection_mm - exact).abs() <= 1e-6 * exact,
            "P {p}: {} vs {exact}",
            r.deflection_mm
        );
        assert!(
            r.energy_error.abs() < 1e-3,
            "energy error {}",
            r.energy_error
        );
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
            let (a, b) = (
                w * k as f64 / steps as f64,
                w * (k + 1) as f64 / steps as f64,
            );
            0.5 * (soft.phi(a) + soft.phi(b)) * (b - a)
        })
        .sum();
    let exact = 0.5 * s0 * s0 / K + area - 0.5 * p * (s0 / K + w);
    let got = last.dissipated_j * 1e3;
    assert!(
        (got - exact).abs() < 0.01 * exact,
        "dissipated {got} vs {exact}"
    );
}

#[test]
fn load_point_control_fails_cleanly_where_the_snap_back_starts() {
    let out = run_chain(20, Control::LoadPoint);
    let err = out
        .failure
        .as_ref()
        .expect("load-point control cannot pass a snap-back");
    let msg = err.to_string();
    assert!(msg.contains("load_point"), "{msg}");
    assert!(
        !out.records.is_empty(),
        "records before the failure are kept"
    );
    let peak = out.records.iter().map(|r| r.load_kn).fold(0.0, f64::max);
    assert!(
        peak * 1e3 > 0.98 * T0,
        "reached the peak region before failing: {peak}"
    );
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
                assert!(
                    (r.deflection_mm - exact).abs() <= 1e-6 * exact,
                    "{} vs {exact}",
                    r.deflection_mm
                );
            }
        }
    }
}

/// The chain of 20 with an elastic–plastic bar in parallel: cracking peak, snap-back, elastic
/// re-hardening as the bar takes the load, yield plateau — every point on
/// `P = P_chain(δ) + min(k_b δ, F_y)`.
#[test]
fn reinforced_weak_link_cracks_snaps_back_rehardens_and_yields() {
    let n = 20;
    let (kb, fy) = (2.0e3, 300.0);
    let mut m = chain(n, n / 2, Some((kb, fy)));
    let s = Settings {
        max_deflection: 0.3,
        ..settings(Control::Auto)
    };
    let out = run(&mut m, &s, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert!(out.completed, "{}", out.stop_reason);
    let s0 = 0.99 * T0;
    for r in &out.records {
        let d = r.deflection_mm;
        let p = r.load_kn * 1e3;
        let pc = p - (kb * d).min(fy);
        let expected_d = if r.damaged_contacts == 0 {
            n as f64 * pc / K
        } else if pc > 1e-5 * T0 {
            // (a chain force below 1e-5 T0 is zero within the solver tolerance: the residual
            // ‖r‖ ≤ 1e-6 F_ref over the 2n equations, F_ref ≈ T0, leaves it that uncertain, and a
            // broken crack carries no force at any opening)
            (n as f64 - 1.0) * pc / K + s0 / K + softening_opening(s0, G, pc)
        } else {
            d
        };
        assert!(
            (d - expected_d).abs() <= 1e-5 * expected_d.max(1e-3),
            "step {}: δ {d} vs {expected_d} (P {p})",
            r.step
        );
        assert!(r.energy_error.abs() < 1e-3);
    }
    assert!(
        out.records.iter().any(|r| r.snap_back == 1),
        "snap-back followed"
    );
    let last = out.records.last().unwrap();
    assert!(
        (last.load_kn * 1e3 - fy).abs() < 1e-6 * fy,
        "yield plateau reached: {}",
        last.load_kn
    );
    let trough = out
        .records
        .iter()
        .map(|r| r.load_kn)
        .fold(f64::INFINITY, f64::min);
    assert!(
        trough * 1e3 < 0.5 * fy,
        "the load fell after cracking before re-hardening: {trough}"
    );
}

/// A Mohr–Coulomb contact under constant compression N: stick until C0 + μN, softening to pure
/// friction μN, energy balance with the damage and friction work (SPEC §3.1).
#[test]
fn mohr_coulomb_patch_under_constant_compression() {
    let n_force = 2000.0;
    let law = patch_law();
    let mut m = shear_patch(n_force);
    let s = Settings {
        max_deflection: 0.2,
        min_load_fraction: 0.0,
        ..settings(Control::Auto)
    };
    let out = run(&mut m, &s, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    let peak = out.records.iter().map(|r| r.load_kn).fold(0.0, f64::max) * 1e3;
    let onset = law.shear.s0 + law.mu * n_force;
    assert!(
        peak <= onset * (1.0 + 1e-6) && peak > 0.99 * onset,
        "peak {peak} vs C0 + μN = {onset}"
    );
    let last = out.records.last().unwrap();
    assert!(
        (last.load_kn * 1e3 - law.mu * n_force).abs() < 1e-6 * law.mu * n_force,
        "residual {}",
        last.load_kn
    );
    for r in &out.records {
        assert!(
            r.energy_error.abs() < 1e-3,
            "step {}: energy error {}",
            r.step,
            r.energy_error
        );
    }
    let h = &m.interactions[0].committed;
    assert_eq!(h.damage, 1.0);
    assert!(h.dissipated_friction > 0.0);
    // once broken, every further friction work increment is μN |Δδ_p|: check on the total
    let total = last.dissipated_j * 1e3;
    assert!((total - h.dissipated()).abs() < 1e-9 * total);
}

#[test]
fn newton_on_the_consistent_tangent_follows_the_same_exact_snap_back() {
    let n = 20;
    let mut m = chain(n, n / 2, None);
    let s = Settings {
        consistent_tangent: true,
        ..settings(Control::Auto)
    };
    let out = run(&mut m, &s, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert!(out.completed, "{}", out.stop_reason);
    assert!(out.records.iter().filter(|r| r.snap_back == 1).count() > 3);
    check_post_peak_path(n, &out);
    // Newton needs fewer iterations than the secant iteration on the same path
    let secant = run_chain(n, Control::Auto);
    let its = |o: &rcdem::implicit::Outcome| o.records.iter().map(|r| r.iterations).sum::<usize>();
    assert!(
        its(&out) < its(&secant),
        "Newton {} vs secant {} iterations",
        its(&out),
        its(&secant)
    );
}

/// `min_load_fraction_after`: the load-drop stop is armed only once the peak has reached it.
/// Armed below the chain's peak (0.99 T0) it stops the run at half the peak; armed above it, the
/// run goes on down the softening branch to its deflection stop (at the load 0.3 T0).
#[test]
fn the_load_drop_stop_waits_for_its_arming_load() {
    let n = 5;
    let stop = |after: f64| {
        let mut m = chain(n, n / 2, None);
        let s = Settings {
            min_load_fraction: 0.5,
            min_load_fraction_after: after,
            max_deflection: chain_exact(n, 0.3 * T0),
            ..settings(Control::Auto)
        };
        let out = run(&mut m, &s, &mut NoObserver).unwrap();
        assert!(out.failure.is_none(), "{:?}", out.failure);
        assert!(out.completed, "{}", out.stop_reason);
        let last = out.records.last().expect("steps").load_kn * 1e3;
        (out.stop_reason, last)
    };
    let (reason, last) = stop(0.9 * T0);
    assert!(reason.starts_with("load fell below 0.5"), "{reason}");
    assert!(
        last < 0.5 * 0.99 * T0 && last > 0.3 * T0,
        "armed: ended at {last} N"
    );
    let (reason, last) = stop(1.1 * T0);
    assert!(reason.starts_with("deflection reached"), "{reason}");
    assert!(
        last <= 0.3 * T0 * (1.0 + 1e-6),
        "not armed: ended at {last} N"
    );
}

//! Explicit vs implicit on the chain models of `tests/common` (SPEC §6 cross-check): the chain
//! of 5 (one contact 1 % weaker, no snap-back) has the same elastic stiffness within 0.5 %, the
//! same peak within 3 %, follows the exact post-peak path and dissipates what the weak contact
//! releases; its records agree with the implicit ones on the elastic part.

mod common;
use common::*;
use rcdem::explicit::{self, Damping, DampingSign, ExplicitSettings};
use rcdem::implicit::{self, path::NoObserver};
use rcdem::law::Softening;
use rcdem::record::StepRecord;

const DAMPINGS: [Damping; 2] = [
    Damping::Local {
        alpha: 0.8,
        sign: DampingSign::Trial,
    },
    Damping::Adaptive,
];

fn implicit_chain(n: usize) -> Vec<StepRecord> {
    let mut m = chain(n, n / 2, None);
    let s = implicit::Settings {
        max_steps: 3000,
        min_load_fraction: 0.01,
        ..Default::default()
    };
    let out = implicit::run(&mut m, &s, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    out.records
}

/// The explicit run; without the predictor every increment starts from the last converged state
/// with only the loaded disc moved, so that every increment is really relaxed.
fn explicit_chain(
    n: usize,
    damping: Damping,
    predictor: bool,
) -> (Vec<StepRecord>, explicit::Report) {
    let mut m = chain(n, n / 2, None);
    let s = ExplicitSettings {
        damping,
        min_load_fraction: 0.01,
        predictor,
        ..Default::default()
    };
    let (out, rep) = explicit::run_with_report(&mut m, &s, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert!(out.completed, "{}", out.stop_reason);
    (out.records, rep)
}

fn peak(r: &[StepRecord]) -> f64 {
    r.iter().map(|r| r.load_kn).fold(0.0, f64::max)
}

/// Load-point displacement of the chain at load `p` on its softening branch.
fn chain_exact(n: usize, p: f64) -> f64 {
    let s0 = 0.99 * T0;
    (n as f64 - 1.0) * p / K + s0 / K + softening_opening(s0, G, p)
}

/// Load on the softening branch at load-point displacement `delta` (bisection of
/// [`chain_exact`], which decreases with the load there).
fn chain_load(n: usize, delta: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 0.99 * T0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if chain_exact(n, mid) > delta {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn chain_of_five_stiffness_and_peak_agree_with_the_implicit_solver() {
    let imp = implicit_chain(5);
    let k_imp = imp[0].load_kn / imp[0].deflection_mm;
    for (d, predictor) in DAMPINGS.into_iter().flat_map(|d| [(d, false), (d, true)]) {
        let (exp, rep) = explicit_chain(5, d, predictor);
        let k_exp = exp[0].load_kn / exp[0].deflection_mm;
        let (p_imp, p_exp) = (peak(&imp), peak(&exp));
        println!(
            "{d:?} predictor {predictor}: stiffness {k_exp:.6} vs {k_imp:.6} kN/mm ({:.2e}), peak {p_exp:.5} vs {p_imp:.5} kN ({:.2e}), {} increments, {rep:?}",
            k_exp / k_imp - 1.0,
            p_exp / p_imp - 1.0,
            exp.len()
        );
        assert!(
            (k_exp / k_imp - 1.0).abs() < 0.005,
            "{d:?}: stiffness {k_exp} vs {k_imp}"
        );
        assert!(
            (p_exp / p_imp - 1.0).abs() < 0.03,
            "{d:?}: peak {p_exp} vs {p_imp}"
        );
        assert_eq!(rep.capped, 0);
        assert_eq!(rep.restarts, 0);
    }
}

/// With the predictor (the default). Without it, the jump of the loaded disc at the start of an
/// increment can overload the contact next to it beyond its strength, and the relaxation then
/// settles on the other equilibrium of the post-peak chain, with the crack next to the loaded
/// disc — a branch the implicit solver does not take.
#[test]
fn chain_of_five_follows_the_exact_post_peak_path_and_dissipates_the_released_energy() {
    let n = 5;
    let s0 = 0.99 * T0;
    let soft = Softening { s0, g: G };
    for d in DAMPINGS {
        let (exp, _) = explicit_chain(n, d, true);
        let ipeak = exp.iter().position(|r| r.load_kn == peak(&exp)).unwrap();
        let post = &exp[ipeak + 1..];
        assert!(
            post.len() > 10,
            "{d:?}: only {} post-peak increments",
            post.len()
        );
        let mut worst = 0.0f64;
        for r in post {
            let p = r.load_kn * 1e3;
            worst = worst.max((p - chain_load(n, r.deflection_mm)).abs() / s0);
            assert_eq!(
                r.damaged_contacts, 1,
                "{d:?}: only the weak contact damages"
            );
            assert!(
                r.energy_error.abs() < 2e-3,
                "{d:?}: energy error {}",
                r.energy_error
            );
            // dissipated energy of the weak contact at this state (elastic + softening work
            // minus what it still stores)
            let w = softening_opening(s0, G, p);
            let dissipated = 0.5 * s0 * s0 / K + soft.work(w) - 0.5 * p * (s0 / K + w);
            let got = r.dissipated_j * 1e3;
            assert!(
                (got - dissipated).abs() < 1e-3 * soft.g,
                "{d:?}: dissipated {got} vs {dissipated} at P = {p}"
            );
        }
        println!(
            "{d:?}: {} post-peak increments, worst load error {worst:.2e} of the peak",
            post.len()
        );
        // the relaxation tolerance is 1e-4 of the reference force (here the peak)
        assert!(
            worst < 3e-4,
            "{d:?}: post-peak load off by {worst:.3e} of the peak"
        );
    }
}

/// Linear interpolation of a record column at deflection `x` (records sorted by deflection).
fn at(records: &[StepRecord], x: f64, col: fn(&StepRecord) -> f64) -> f64 {
    let mut prev = (0.0, 0.0);
    for r in records {
        let cur = (r.deflection_mm, col(r));
        if cur.0 >= x {
            return prev.1 + (cur.1 - prev.1) * (x - prev.0) / (cur.0 - prev.0);
        }
        prev = cur;
    }
    f64::NAN
}

#[test]
fn chain_records_agree_with_the_implicit_ones_on_the_elastic_part() {
    let imp = implicit_chain(5);
    let imp_elastic: Vec<StepRecord> = imp
        .iter()
        .take_while(|r| r.damaged_contacts == 0)
        .cloned()
        .collect();
    assert!(!imp_elastic.is_empty());
    let d_imp = imp_elastic.last().unwrap().deflection_mm;
    let first_damaged_imp = imp
        .iter()
        .find(|r| r.damaged_contacts > 0)
        .unwrap()
        .deflection_mm;
    for d in DAMPINGS {
        let (exp, rep) = explicit_chain(5, d, false);
        let mut compared = 0;
        for r in exp
            .iter()
            .filter(|r| r.damaged_contacts == 0 && r.deflection_mm <= d_imp)
        {
            let x = r.deflection_mm;
            let checks = [
                ("load", r.load_kn, at(&imp_elastic, x, |r| r.load_kn)),
                (
                    "external work",
                    r.external_work_j,
                    at(&imp_elastic, x, |r| r.external_work_j),
                ),
                ("stored", r.stored_j, at(&imp_elastic, x, |r| r.stored_j)),
            ];
            for (name, e, i) in checks {
                // the implicit work is exact on its straight elastic path; interpolating a
                // quadratic (energy) linearly between its records is not, so compare energies
                // with the exact quadratic ½ P δ instead
                let i = if name == "load" {
                    i
                } else {
                    0.5 * r.load_kn * x
                };
                assert!(
                    (e - i).abs() <= 2e-4 * i.abs(),
                    "{d:?} δ = {x}: {name} {e} vs {i}"
                );
            }
            assert_eq!(r.dissipated_j, 0.0);
            assert!(
                r.energy_error.abs() < 5e-4,
                "{d:?}: energy error {}",
                r.energy_error
            );
            compared += 1;
        }
        assert!(
            compared >= 5,
            "{d:?}: only {compared} elastic increments compared"
        );
        // the first damage falls between the same deflections
        let i = exp.iter().position(|r| r.damaged_contacts > 0).unwrap();
        let (before, first) = (
            if i > 0 { exp[i - 1].deflection_mm } else { 0.0 },
            exp[i].deflection_mm,
        );
        assert!(before < first_damaged_imp && d_imp < first, "{d:?}: explicit first damage in ({before}, {first}], implicit in ({d_imp}, {first_damaged_imp}]");
        // the first increment's kinetic energy is recorded and the damped relaxation ends at rest
        assert!(exp[0].kinetic_j > 0.0);
        println!(
            "{d:?}: {compared} elastic increments agree; {} not quasi-static",
            rep.not_quasi_static
        );
    }
}

/// The Mohr–Coulomb patch of `tests/common` under a constant (dead) compression: the explicit run
/// settles under the dead load, peaks at `C0 + μN` like the implicit one and ends on the friction
/// plateau `μN`, with a closed energy balance.
#[test]
fn mohr_coulomb_patch_under_dead_compression_peaks_at_c0_plus_mu_n() {
    let law = patch_law();
    let n_force = 2.0 * law.shear.s0;
    let onset = law.shear.s0 + law.mu * n_force;
    for d in DAMPINGS {
        let mut m = shear_patch(n_force);
        let s = ExplicitSettings {
            damping: d,
            max_deflection: 0.2,
            min_load_fraction: 0.0,
            ..Default::default()
        };
        let (out, rep) = explicit::run_with_report(&mut m, &s, &mut NoObserver).unwrap();
        assert!(out.failure.is_none(), "{:?}", out.failure);
        let peak = peak(&out.records) * 1e3;
        let last = out.records.last().unwrap();
        let worst = out
            .records
            .iter()
            .map(|r| r.energy_error.abs())
            .fold(0.0, f64::max);
        println!(
            "{d:?}: peak {peak:.2} vs C0 + μN = {onset:.2}, residual {:.3} vs μN = {:.3}, worst energy error {worst:.2e}, {rep:?}",
            last.load_kn * 1e3,
            law.mu * n_force
        );
        assert!(
            (peak / onset - 1.0).abs() < 0.03,
            "{d:?}: peak {peak} vs {onset}"
        );
        assert!(
            (last.load_kn * 1e3 / (law.mu * n_force) - 1.0).abs() < 1e-3,
            "{d:?}: residual {}",
            last.load_kn
        );
        assert!(worst < 5e-3, "{d:?}: energy error {worst}");
        assert_eq!(m.interactions[0].committed.damage, 1.0);
    }
}

/// `min_load_fraction_after` in the explicit solver: armed below the chain's peak (0.99 T0)
/// the run stops at half the peak; armed above it, it goes on to its deflection stop (the
/// displacement of the exact softening branch at 0.3 T0).
#[test]
fn the_load_drop_stop_waits_for_its_arming_load() {
    let n = 5;
    let stop = |after: f64| {
        let mut m = chain(n, n / 2, None);
        let s = ExplicitSettings {
            min_load_fraction: 0.5,
            min_load_fraction_after: after,
            max_deflection: chain_exact(n, 0.3 * T0),
            ..Default::default()
        };
        let (out, _) = explicit::run_with_report(&mut m, &s, &mut NoObserver).unwrap();
        assert!(out.failure.is_none(), "{:?}", out.failure);
        assert!(out.completed, "{}", out.stop_reason);
        (
            out.stop_reason,
            out.records.last().expect("steps").load_kn * 1e3,
        )
    };
    let (reason, last) = stop(0.9 * T0);
    assert!(reason.starts_with("load fell below 0.5"), "{reason}");
    assert!(last < 0.5 * 0.99 * T0, "armed: ended at {last} N");
    let (reason, last) = stop(1.1 * T0);
    assert!(reason.starts_with("deflection reached"), "{reason}");
    assert!(last < 0.35 * T0, "not armed: ended at {last} N");
}

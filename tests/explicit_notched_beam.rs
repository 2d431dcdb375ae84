//! Explicit vs implicit on a model built from a scenario (the small notched beam of `tests/data`,
//! 1,735 equations: packing, plates, ties, CMOD gauge), with `ExplicitSettings::from_scenario`:
//! the same elastic stiffness within 0.5 % and the same peak load within 3 % (SPEC §6).

use rcdem::explicit::{self, Damping, DampingSign, ExplicitSettings};
use rcdem::implicit::{self, path::NoObserver};
use rcdem::record::StepRecord;
use rcdem::scenario::Scenario;
use std::path::Path;

fn scenario() -> Scenario {
    Scenario::load(Path::new("tests/data/notched_beam_small.toml")).unwrap()
}

fn peak(r: &[StepRecord]) -> f64 {
    r.iter().map(|r| r.load_kn).fold(0.0, f64::max)
}

fn implicit_records() -> Vec<StepRecord> {
    let s = scenario();
    let (_, _, mut m) = rcdem::job::prepare(&s).unwrap();
    let settings = implicit::Settings::from_scenario(&s, &m);
    let out = implicit::run(&mut m, &settings, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    out.records
}

fn explicit_records(change: impl Fn(&mut ExplicitSettings)) -> (Vec<StepRecord>, explicit::Report) {
    let s = scenario();
    let (_, _, mut m) = rcdem::job::prepare(&s).unwrap();
    let mut settings = ExplicitSettings::from_scenario(&s, &m);
    change(&mut settings);
    let (out, rep) = explicit::run_with_report(&mut m, &settings, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    (out.records, rep)
}

#[test]
fn settings_come_from_the_solver_table() {
    let text = std::fs::read_to_string("tests/data/notched_beam_small.toml").unwrap();
    let text = text.replace(
        "[solver]\n",
        "[solver]\ndamping = 0.7\nrotational_inertia_factor = 1.3\nexplicit_tolerance = 2e-5\nmax_cycles = 12345\n",
    );
    let s = Scenario::from_toml_str(&text, Path::new("inline.toml")).unwrap();
    let (_, _, m) = rcdem::job::prepare(&s).unwrap();
    let e = ExplicitSettings::from_scenario(&s, &m);
    assert_eq!(
        e.damping,
        Damping::Local {
            alpha: 0.7,
            sign: DampingSign::Trial
        }
    );
    assert_eq!(e.masses.rotational_factor, 1.3);
    assert_eq!(e.tolerance, 2e-5);
    assert_eq!(e.max_cycles, 12345);
    assert_eq!(e.max_deflection, 0.5);
    assert_eq!(e.min_load_fraction, 0.35);
    assert_eq!(e.max_steps, 400);
    let text = text.replace("[solver]\n", "[solver]\nadaptive_damping = true\n");
    let s = Scenario::from_toml_str(&text, Path::new("inline.toml")).unwrap();
    assert_eq!(
        ExplicitSettings::from_scenario(&s, &m).damping,
        Damping::Adaptive
    );
    // the documented defaults of an empty table
    let d = ExplicitSettings::from_scenario(&scenario(), &m);
    assert_eq!(d.damping, Damping::default());
    assert_eq!(
        (d.masses.rotational_factor, d.tolerance, d.max_cycles),
        (1.2, 1e-4, 200_000)
    );
}

#[test]
fn notched_beam_stiffness_agrees_with_the_implicit_solver() {
    let imp = implicit_records();
    let k_imp = imp[0].load_kn / imp[0].deflection_mm;
    for d in [Damping::default(), Damping::Adaptive] {
        // relaxed from rest: no predictor, the elastic increments only
        let (exp, _) = explicit_records(|s| {
            s.damping = d;
            s.predictor = false;
            s.max_steps = 3;
        });
        let k_exp = exp[0].load_kn / exp[0].deflection_mm;
        println!(
            "{d:?}: stiffness {k_exp:.5} vs {k_imp:.5} kN/mm ({:+.2e})",
            k_exp / k_imp - 1.0
        );
        assert!(
            (k_exp / k_imp - 1.0).abs() < 0.005,
            "{d:?}: {k_exp} vs {k_imp}"
        );
        assert!(exp.iter().all(|r| r.damaged_contacts == 0 && r.loose == 0));
    }
}

fn check_peak(d: Damping) {
    let p_imp = peak(&implicit_records());
    let (exp, rep) = explicit_records(|s| s.damping = d);
    let p_exp = peak(&exp);
    println!(
        "{d:?}: peak {p_exp:.4} vs {p_imp:.4} kN ({:+.2} %), {rep:?}",
        100.0 * (p_exp / p_imp - 1.0)
    );
    assert!(
        (p_exp / p_imp - 1.0).abs() < 0.03,
        "{d:?}: peak {p_exp} vs {p_imp}"
    );
    assert_eq!(rep.capped, 0);
    assert!(exp.iter().all(|r| r.energy_error > -1e-3), "energy created");
}

/// About 12 s in release with the default damping.
#[test]
fn notched_beam_peak_agrees_with_the_implicit_solver() {
    check_peak(Damping::default());
}

#[test]
#[ignore = "the adaptive variant of the peak check, about 7 s in release"]
fn notched_beam_peak_agrees_with_the_implicit_solver_adaptive_damping() {
    check_peak(Damping::Adaptive);
}

/// Ending a relaxation once its trial state breaks the step limits changes no accepted
/// increment: the same increments, halvings and jumps, the same peak and dissipation (within
/// the relaxation tolerance: the masses of an increment come from the secants where the
/// previous attempt stopped), for fewer cycles.
#[test]
fn aborting_on_the_limits_keeps_the_path_and_saves_cycles() {
    let settle = |abort: bool| {
        explicit_records(|s| {
            s.abort_on_limits = abort;
            s.max_deflection = 0.06;
        })
    };
    let (full, rep_full) = settle(false);
    let (cut, rep_cut) = settle(true);
    println!("full relaxations: {rep_full:?}\naborted: {rep_cut:?}");
    assert!(rep_full.halvings > 5, "the case must halve: {rep_full:?}");
    assert_eq!(
        (full.len(), rep_full.halvings, rep_full.dynamic),
        (cut.len(), rep_cut.halvings, rep_cut.dynamic)
    );
    for (a, b) in full.iter().zip(&cut) {
        assert_eq!(a.step_size, b.step_size);
    }
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(rel(peak(&cut), peak(&full)) < 2e-3);
    let d = |r: &[StepRecord]| r.last().unwrap().dissipated_j;
    assert!(rel(d(&cut), d(&full)) < 1e-2);
    assert!(
        (rep_cut.cycles as f64) < 0.7 * rep_full.cycles as f64,
        "{} vs {} cycles",
        rep_cut.cycles,
        rep_full.cycles
    );
}

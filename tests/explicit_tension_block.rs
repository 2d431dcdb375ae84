//! Why the explicit peak of the Table 1 tension block (seed 1) is 4–5 % below the implicit one
//! (the validation report's "explicit / implicit peak load" row, SPEC §6's 3 %): the implicit
//! path snaps back before its peak and the explicit plate crosses that branch in a dynamic jump,
//! which leaves another crack. The explicit peak is a property of that path, not of the
//! explicit solver's numerical settings: a finer increment, more halvings, a tighter tolerance,
//! more damping or adaptive damping all give the same peak within 0.5 %.
//!
//! The full 160 × 160 mm block of `scenarios/calibration/table1_tension.toml` (about 10 s for
//! the implicit run and 1–2 s for each explicit one in release).

use rcdem::explicit::{self, Damping, DampingSign, ExplicitSettings};
use rcdem::implicit::{self, path::NoObserver};
use rcdem::model::Model;
use rcdem::record::StepRecord;
use rcdem::scenario::Scenario;
use rcdem::validate::metrics::peak;
use std::path::Path;

/// A change of the explicit settings.
type Change = dyn Fn(&mut ExplicitSettings);

fn block() -> (Scenario, Model) {
    let s = Scenario::load(Path::new("scenarios/calibration/table1_tension.toml")).unwrap();
    assert_eq!(s.seed, 1);
    let (_, _, m) = rcdem::job::prepare(&s).unwrap();
    (s, m)
}

fn explicit_peak(
    s: &Scenario,
    m: &Model,
    change: impl Fn(&mut ExplicitSettings),
) -> (f64, Vec<StepRecord>) {
    let mut m = m.clone();
    let mut settings = ExplicitSettings::from_scenario(s, &m);
    change(&mut settings);
    let (out, _) = explicit::run_with_report(&mut m, &settings, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    (peak(&out.records).unwrap().0, out.records)
}

#[test]
fn the_explicit_peak_is_set_by_the_jump_over_the_implicit_snap_back_not_by_the_settings() {
    let (s, m) = block();
    let mut mi = m.clone();
    let settings = implicit::Settings::from_scenario(&s, &mi);
    let imp = implicit::run(&mut mi, &settings, &mut NoObserver).unwrap();
    assert!(imp.failure.is_none(), "{:?}", imp.failure);
    let (p_imp, _) = peak(&imp.records).unwrap();
    let k_imp = imp.records.iter().position(|r| r.load_kn == p_imp).unwrap();
    // the implicit path snaps back before its peak
    assert!(
        imp.records[..k_imp].iter().any(|r| r.snap_back == 1),
        "no snap-back before the implicit peak {p_imp} kN"
    );

    let (p0, exp) = explicit_peak(&s, &m, |_| {});
    let k_exp = exp.iter().position(|r| r.load_kn == p0).unwrap();
    // the explicit plate jumps before its peak
    assert!(
        exp[..k_exp].iter().any(|r| r.control == "dynamic"),
        "no dynamic jump before the explicit peak {p0} kN"
    );
    let gap = p0 / p_imp - 1.0;
    assert!(
        (-0.06..-0.03).contains(&gap),
        "explicit {p0} against implicit {p_imp} kN: {gap}"
    );

    let variants: [(&str, Box<Change>); 5] = [
        (
            "increment 0.02 of the first-yield deflection",
            Box::new(|e| e.increment_fraction = 0.02),
        ),
        ("10 halvings", Box::new(|e| e.max_halvings = 10)),
        ("tolerance 1e-5", Box::new(|e| e.tolerance = 1e-5)),
        (
            "local damping 0.95",
            Box::new(|e| {
                e.damping = Damping::Local {
                    alpha: 0.95,
                    sign: DampingSign::Trial,
                }
            }),
        ),
        (
            "adaptive damping",
            Box::new(|e| e.damping = Damping::Adaptive),
        ),
    ];
    for (name, change) in variants {
        let (p, _) = explicit_peak(&s, &m, change);
        assert!(
            (p / p0 - 1.0).abs() < 0.005,
            "{name}: explicit peak {p} kN against {p0} kN with the defaults"
        );
        eprintln!("{name}: {p:.3} kN (defaults {p0:.3}, implicit {p_imp:.3})");
    }
}

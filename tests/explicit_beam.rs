//! Explicit vs implicit on a small lattice beam in three-point bending (30 × 6 jittered discs,
//! Table 1 bonds, support and loading plates with ties): the same elastic stiffness and records
//! on the elastic part, the first damage between the same deflections, the peak load within 3 %
//! (SPEC §6), and a closed energy balance (a dynamic jump loses energy to the damping, it never
//! creates any).

#[path = "explicit_models.rs"]
mod models;

use models::*;
use rcdem::explicit::{self, Damping, DampingSign, ExplicitSettings};
use rcdem::implicit::{self, path::NoObserver};
use rcdem::model::Model;
use rcdem::record::StepRecord;

const DAMPINGS: [Damping; 2] = [
    Damping::Local {
        alpha: 0.8,
        sign: DampingSign::Trial,
    },
    Damping::Adaptive,
];

fn model() -> Model {
    beam(30, 6, 0.1, 1, &table1)
}

fn implicit_records() -> Vec<StepRecord> {
    let mut m = model();
    let s = implicit::Settings {
        max_steps: 4000,
        min_load_fraction: 0.7,
        ..Default::default()
    };
    let out = implicit::run(&mut m, &s, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    out.records
}

fn explicit_records(s: ExplicitSettings) -> (Vec<StepRecord>, explicit::Report) {
    let mut m = model();
    let (out, rep) = explicit::run_with_report(&mut m, &s, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    (out.records, rep)
}

fn peak(r: &[StepRecord]) -> f64 {
    r.iter().map(|r| r.load_kn).fold(0.0, f64::max)
}

/// Deflections between which the first damage appears: (last undamaged, first damaged).
fn first_damage(r: &[StepRecord]) -> (f64, f64) {
    let i = r
        .iter()
        .position(|r| r.damaged_contacts > 0)
        .expect("something damages");
    (
        if i > 0 { r[i - 1].deflection_mm } else { 0.0 },
        r[i].deflection_mm,
    )
}

#[test]
fn beam_elastic_records_and_first_damage_agree_with_the_implicit_solver() {
    let imp = implicit_records();
    let k_imp = imp[0].load_kn / imp[0].deflection_mm;
    let (i0, i1) = first_damage(&imp);
    for d in DAMPINGS {
        // every increment relaxed from the last state, only the plate moved
        let s = ExplicitSettings {
            damping: d,
            predictor: false,
            max_steps: 12,
            ..Default::default()
        };
        let (exp, rep) = explicit_records(s);
        let k_exp = exp[0].load_kn / exp[0].deflection_mm;
        println!(
            "{d:?}: stiffness {k_exp:.6} vs {k_imp:.6} kN/mm ({:.2e}), {rep:?}",
            k_exp / k_imp - 1.0
        );
        assert!(
            (k_exp / k_imp - 1.0).abs() < 0.005,
            "{d:?}: stiffness {k_exp} vs {k_imp}"
        );
        let mut elastic = 0;
        for r in exp.iter().filter(|r| r.damaged_contacts == 0) {
            let half_p_delta = 0.5 * r.load_kn * r.deflection_mm;
            assert!(
                (r.load_kn / r.deflection_mm / k_imp - 1.0).abs() < 1e-3,
                "{d:?}: secant stiffness at δ = {}",
                r.deflection_mm
            );
            assert!(
                (r.stored_j / half_p_delta - 1.0).abs() < 1e-3,
                "{d:?}: stored {} vs ½Pδ {half_p_delta}",
                r.stored_j
            );
            assert!(
                (r.external_work_j / half_p_delta - 1.0).abs() < 1e-3,
                "{d:?}: work {} vs ½Pδ",
                r.external_work_j
            );
            assert_eq!(r.dissipated_j, 0.0);
            elastic += 1;
        }
        assert!(elastic >= 8, "{d:?}: only {elastic} elastic increments");
        let (e0, e1) = first_damage(&exp);
        assert!(
            e0 < i1 && i0 < e1,
            "{d:?}: first damage in ({e0}, {e1}] explicit, ({i0}, {i1}] implicit"
        );
    }
}

#[test]
fn beam_peak_load_agrees_with_the_implicit_solver_within_3_percent() {
    let imp = implicit_records();
    let p_imp = peak(&imp);
    for d in DAMPINGS {
        let s = ExplicitSettings {
            damping: d,
            min_load_fraction: 0.7,
            ..Default::default()
        };
        let (exp, rep) = explicit_records(s);
        let p_exp = peak(&exp);
        let worst_static = exp
            .iter()
            .filter(|r| r.control != "dynamic")
            .map(|r| r.energy_error.abs())
            .fold(0.0, f64::max);
        let most_negative = exp.iter().map(|r| r.energy_error).fold(0.0, f64::min);
        println!(
            "{d:?}: peak {p_exp:.4} vs {p_imp:.4} kN ({:+.2} %), {} increments, worst energy error off jumps {worst_static:.1e}, {rep:?}",
            100.0 * (p_exp / p_imp - 1.0),
            exp.len()
        );
        assert!(
            (p_exp / p_imp - 1.0).abs() < 0.03,
            "{d:?}: peak {p_exp} vs {p_imp}"
        );
        assert_eq!(rep.capped, 0, "{d:?}: increments at the cycle cap");
        assert!(
            worst_static < 1e-3,
            "{d:?}: energy error {worst_static} on a quasi-static increment"
        );
        assert!(
            most_negative > -1e-3,
            "{d:?}: energy created ({most_negative})"
        );
    }
}

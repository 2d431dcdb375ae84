//! The explicit relaxation reaches the static solution of the linear solve (SPEC §6): a two-disc
//! problem, a short disc cantilever, a bar cantilever; both dampings.

#[path = "explicit_models.rs"]
mod models;

use models::*;
use rcdem::explicit::{self, Damping, DampingSign, ExplicitSettings};
use rcdem::implicit::{linear::solve_linear, path::NoObserver};
use rcdem::model::Model;

/// Largest relative error of the translations and of the rotations against `exact`, the load
/// error, and the cycles.
struct Agreement {
    translation: f64,
    rotation: f64,
    load: f64,
    cycles: usize,
}

fn relax_one_increment(model: &Model, damping: Damping, tolerance: f64) -> Agreement {
    let p = 1000.0;
    let mut lin = model.clone();
    let exact = solve_linear(&mut lin, p).unwrap();
    let delta = model.deflection.value(&exact);
    let s = ExplicitSettings {
        damping,
        tolerance,
        max_cycles: 2_000_000,
        increment: Some(delta),
        max_steps: 1,
        predictor: false,
        ..ExplicitSettings::default()
    };
    let mut m = model.clone();
    let (out, rep) = explicit::run_with_report(&mut m, &s, &mut NoObserver).unwrap();
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert_eq!(rep.capped, 0, "hit the cycle cap: {rep:?}");
    let rec = &out.records[0];
    let (mut et, mut er, mut st, mut sr) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (e, (x, ex)) in out.u.iter().zip(&exact).enumerate() {
        let d = (x - ex).abs();
        if m.dofs.is_rotation(e) {
            er = er.max(d);
            sr = sr.max(ex.abs());
        } else {
            et = et.max(d);
            st = st.max(ex.abs());
        }
    }
    Agreement {
        translation: et / st,
        rotation: if sr > 0.0 { er / sr } else { 0.0 },
        load: (rec.load_kn * 1e3 - p).abs() / p,
        cycles: rec.iterations,
    }
}

const DAMPINGS: [Damping; 2] = [
    Damping::Local {
        alpha: 0.8,
        sign: DampingSign::Trial,
    },
    Damping::Adaptive,
];

fn check(name: &str, model: &Model, tolerance: f64) {
    for d in DAMPINGS {
        let a = relax_one_increment(model, d, tolerance);
        println!(
            "{name} {d:?}: translation {:.2e} rotation {:.2e} load {:.2e} in {} cycles",
            a.translation, a.rotation, a.load, a.cycles
        );
        assert!(
            a.translation < 1e-6,
            "{name} {d:?}: translation error {:.3e}",
            a.translation
        );
        assert!(
            a.rotation < 1e-6,
            "{name} {d:?}: rotation error {:.3e}",
            a.rotation
        );
        assert!(a.load < 1e-6, "{name} {d:?}: load error {:.3e}", a.load);
    }
}

#[test]
fn two_discs_relax_to_the_linear_solution() {
    check("two discs", &two_discs(0.7), 1e-9);
}

#[test]
fn disc_cantilever_relaxes_to_the_linear_solution() {
    check("strip cantilever", &strip_cantilever(6), 1e-9);
}

#[test]
fn bar_cantilever_relaxes_to_the_linear_solution() {
    check("bar cantilever", &bar_cantilever(8), 1e-9);
}

#[test]
fn lattice_beam_relaxes_to_the_linear_solution() {
    check("lattice beam", &beam(20, 5, 0.1, 1, &strong), 1e-9);
}

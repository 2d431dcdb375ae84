//! The consistent tangent as a Woodbury correction of the secant factor (SPEC §5,
//! `implicit::tangent`): checked against the tangent matrix assembled element by element and
//! against finite differences of the internal forces along the loading path.

use rcdem::implicit::tangent::Correction;
use rcdem::model::{Model, FIXED};
use rcdem::system::System;

const FLOOR: f64 = 1e-6;

/// The small notched beam, loaded elastically past its first-damage load (so that several
/// contacts soften, from their virgin history), with the factor of the virgin secant matrix.
fn damaged_beam() -> (Model, System, Vec<[f64; 3]>, Vec<f64>) {
    let s =
        rcdem::scenario::Scenario::load(std::path::Path::new("tests/data/notched_beam_small.toml"))
            .unwrap();
    let (_, _, mut model) = rcdem::job::prepare(&s).unwrap();
    let n = model.n_eq();
    let mut system = System::new(&model, faer::Par::Seq).unwrap();
    let mut f = vec![0.0; n];
    model.evaluate(&vec![0.0; n], false, &mut f);
    system.assemble(&model, FLOOR);
    system.factorize().unwrap();
    let factored: Vec<[f64; 3]> = model
        .interactions
        .iter()
        .map(|i| i.matrix_stiffness(FLOOR))
        .collect();
    let u1 = system.solve(&model.load).unwrap();
    // scale up until a handful of contacts damage
    let mut scale = 1.0;
    loop {
        let u: Vec<f64> = u1.iter().map(|v| v * scale).collect();
        let ev = model.evaluate(&u, false, &mut f);
        if ev.damaging >= 5 {
            return (model, system, factored, u);
        }
        scale *= 1.05;
        assert!(scale < 1e9, "no contact damages");
    }
}

/// `K_t v = Σ_c B_cᵀ J_c B_c v`, element by element.
fn tangent_times(model: &Model, v: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; v.len()];
    for i in &model.interactions {
        let eqs = model.eqs(i);
        let d: [f64; 6] = std::array::from_fn(|k| if eqs[k] == FIXED { 0.0 } else { v[eqs[k]] });
        let rel = i.kin.relative(&d);
        let j = i.tangent(false);
        let force: [f64; 3] = std::array::from_fn(|a| (0..3).map(|b| j[a][b] * rel[b]).sum());
        let f = i.kin.forces(&force);
        for k in 0..6 {
            if eqs[k] != FIXED {
                out[eqs[k]] += f[k];
            }
        }
    }
    out
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

#[test]
fn woodbury_solve_inverts_the_element_by_element_tangent() {
    let (model, mut system, factored, u) = damaged_beam();
    let mut c = Correction::new(model.n_eq());
    assert!(c.prepare(&model, &mut system, &factored, 1, false).unwrap());
    assert!(c.rank() >= 10, "rank {}", c.rank());
    // an arbitrary vector (deterministic), not the loading direction
    let v: Vec<f64> = (0..u.len())
        .map(|e| ((e * 7919 % 1000) as f64 / 500.0 - 1.0) * max_abs(&u))
        .collect();
    let mut y = system.solve(&tangent_times(&model, &v)).unwrap();
    c.apply(&model, &mut y);
    let err: Vec<f64> = y.iter().zip(&v).map(|(a, b)| a - b).collect();
    assert!(
        max_abs(&err) <= 1e-8 * max_abs(&v),
        "K_t⁻¹ K_t v differs from v by {:.3e} (|v| {:.3e})",
        max_abs(&err),
        max_abs(&v)
    );
    // and the plain secant solve does not (the correction matters)
    let y0 = system.solve(&tangent_times(&model, &v)).unwrap();
    let err0: Vec<f64> = y0.iter().zip(&v).map(|(a, b)| a - b).collect();
    assert!(max_abs(&err0) > 1e-3 * max_abs(&v));
}

#[test]
fn tangent_is_the_derivative_of_the_internal_forces_along_the_path() {
    let (mut model, mut system, factored, u) = damaged_beam();
    let n = u.len();
    let mut f0 = vec![0.0; n];
    model.evaluate(&u, false, &mut f0);
    let mut c = Correction::new(n);
    assert!(c.prepare(&model, &mut system, &factored, 1, false).unwrap());
    // directional derivative along the loading direction (every contact keeps its status)
    let eps = 1e-6;
    let up: Vec<f64> = u.iter().map(|v| v * (1.0 + eps)).collect();
    let mut f1 = vec![0.0; n];
    model.evaluate(&up, false, &mut f1);
    let df: Vec<f64> = f1.iter().zip(&f0).map(|(a, b)| (a - b) / eps).collect();
    let mut y = system.solve(&df).unwrap();
    c.apply(&model, &mut y);
    let err: Vec<f64> = y.iter().zip(&u).map(|(a, b)| a - b).collect();
    assert!(
        max_abs(&err) <= 1e-4 * max_abs(&u),
        "K_t⁻¹ ∂f/∂u·u differs from u by {:.3e} (|u| {:.3e})",
        max_abs(&err),
        max_abs(&u)
    );
}

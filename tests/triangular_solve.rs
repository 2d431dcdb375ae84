//! The triangular solves with the supernodal Cholesky factor (`system::triangular`, plain loops
//! over the supernodes) against faer's own supernodal solve, and against the matrix itself
//! (`A x = b`), on the small notched beam: once with the virgin secant matrix and once with a
//! softened one (damaged contacts at the matrix floor), for one and for two right-hand sides.

use rcdem::model::Model;
use rcdem::system::System;

const FLOOR: f64 = 1e-6;

fn beam() -> Model {
    let s =
        rcdem::scenario::Scenario::load(std::path::Path::new("tests/data/notched_beam_small.toml"))
            .unwrap();
    rcdem::job::prepare(&s).unwrap().2
}

/// A reproducible right-hand side with entries in [-1, 1).
fn rhs(n: usize, seed: u64) -> Vec<f64> {
    let mut x = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|_| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
        .collect()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn check(model: &Model, system: &mut System) {
    let n = model.n_eq();
    // two right-hand sides, column-major
    let mut b = rhs(n, 1);
    b.extend(rhs(n, 2));
    let mut ours = b.clone();
    system.faer_solves = false;
    system.solve_in_place(&mut ours, 2).unwrap();
    let mut faer = b.clone();
    system.faer_solves = true;
    system.solve_in_place(&mut faer, 2).unwrap();
    system.faer_solves = false;
    for c in 0..2 {
        let (x, y) = (&ours[c * n..(c + 1) * n], &faer[c * n..(c + 1) * n]);
        let diff: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
        assert!(
            max_abs(&diff) <= 1e-9 * max_abs(y),
            "column {c}: max difference {:.3e} against max |x| {:.3e}",
            max_abs(&diff),
            max_abs(y)
        );
        // and the residual of the system itself
        let ax = system.multiply(x);
        let r: Vec<f64> = ax
            .iter()
            .zip(&b[c * n..(c + 1) * n])
            .map(|(a, b)| a - b)
            .collect();
        assert!(
            max_abs(&r) <= 1e-8 * max_abs(&b[c * n..(c + 1) * n]),
            "residual {:.3e}",
            max_abs(&r)
        );
    }
    // one right-hand side: the same as the first column
    let mut one = b[..n].to_vec();
    system.solve_in_place(&mut one, 1).unwrap();
    assert!(one
        .iter()
        .zip(&ours[..n])
        .all(|(a, b)| a.to_bits() == b.to_bits()));
}

/// The beam's system with the secant matrix of the model as evaluated at `u`, factored.
fn factored_at(model: &mut Model, system: Option<System>, u: &[f64]) -> (System, usize) {
    let n = model.n_eq();
    let mut system = system.unwrap_or_else(|| System::new(model, faer::Par::Seq).unwrap());
    let mut f = vec![0.0; n];
    let ev = model.evaluate(u, false, &mut f);
    system.assemble(model, FLOOR);
    system.factorize().unwrap();
    (system, ev.damaging)
}

#[test]
fn supernodal_loops_equal_faer_on_the_virgin_matrix() {
    let mut model = beam();
    let zero = vec![0.0; model.n_eq()];
    let (mut system, _) = factored_at(&mut model, None, &zero);
    check(&model, &mut system);
}

#[test]
fn supernodal_loops_equal_faer_on_a_softened_matrix() {
    let mut model = beam();
    let zero = vec![0.0; model.n_eq()];
    let (mut system, _) = factored_at(&mut model, None, &zero);
    let u1 = system.solve(&model.load).unwrap();
    // load far past cracking: many contacts damaged, the secant matrix softened
    let u: Vec<f64> = u1.iter().map(|v| v * 5000.0).collect();
    let (mut system, damaging) = factored_at(&mut model, Some(system), &u);
    assert!(damaging > 10, "{damaging} damaging contacts");
    check(&model, &mut system);
}

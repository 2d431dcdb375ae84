//! The law updates run in parallel chunks with `Model::threads > 1`, and the forces are summed in
//! interaction order: the internal forces, the totals, every trial state and a whole implicit
//! path are the same bit for bit as on one thread (determinism, not only agreement).

use rcdem::implicit::{self, linear::solve_linear, path::NoObserver};
use rcdem::model::Model;
use rcdem::scenario::Scenario;
use std::path::Path;

fn notched_beam() -> (Scenario, Model) {
    let s = Scenario::load(Path::new("tests/data/notched_beam_small.toml")).unwrap();
    let (_, _, m) = rcdem::job::prepare(&s).unwrap();
    (s, m)
}

#[test]
fn one_evaluation_is_the_same_on_two_threads() {
    let (_, mut serial) = notched_beam();
    assert!(
        serial.interactions.len() >= 1000,
        "must take the parallel branch"
    );
    // five times the elastic response to the cracking load: many contacts damage and slip
    let u: Vec<f64> = solve_linear(&mut serial.clone(), 1.0)
        .unwrap()
        .iter()
        .map(|x| x * 5.0 * 1750.0)
        .collect();
    let mut parallel = serial.clone();
    parallel.threads = 2;
    let n = serial.n_eq();
    let (mut f1, mut f2) = (vec![0.0; n], vec![0.0; n]);
    let e1 = serial.evaluate(&u, false, &mut f1);
    let e2 = parallel.evaluate(&u, false, &mut f2);
    assert!(e1.damaging > 10, "{e1:?}");
    assert_eq!(e1, e2);
    assert!(f1.iter().zip(&f2).all(|(a, b)| a.to_bits() == b.to_bits()));
    for (a, b) in serial.interactions.iter().zip(&parallel.interactions) {
        assert_eq!(a.trial, b.trial);
        assert_eq!(a.forces(), b.forces());
    }
}

#[test]
fn an_implicit_path_is_the_same_on_two_threads() {
    let run = |threads: usize| {
        let (s, mut m) = notched_beam();
        m.threads = threads;
        let settings = implicit::Settings::from_scenario(&s, &m);
        implicit::run(&mut m, &settings, &mut NoObserver).unwrap()
    };
    let (a, b) = (run(1), run(2));
    assert!(a.records.len() > 20);
    assert_eq!(a.records.len(), b.records.len());
    for (x, y) in a.records.iter().zip(&b.records) {
        assert_eq!(x.load_kn.to_bits(), y.load_kn.to_bits(), "step {}", x.step);
        assert_eq!(x.deflection_mm.to_bits(), y.deflection_mm.to_bits());
        assert_eq!(x.dissipated_j.to_bits(), y.dissipated_j.to_bits());
    }
}

//! A model that cannot stand is refused before any factorization, naming the body at fault.

use rcdem::interaction::{particle_particle::DiscPair, Interaction, Kind};
use rcdem::law::{Elastic, Law};
use rcdem::model::{Body, BodyKind, Model};

fn disc(x: f64) -> Body {
    Body {
        kind: BodyKind::Filler,
        x: [x, 0.0],
        size: 2.0,
        axis: [1.0, 0.0],
    }
}

fn spring(a: usize, b: usize, xa: f64, xb: f64) -> Interaction {
    let pair = DiscPair::new([xa, 0.0], 2.0, [xb, 0.0], 2.0);
    Interaction::new(
        Kind::ParticleParticle,
        a,
        b,
        pair.kinematics(),
        Law::Elastic(Elastic { k: [1e5, 4e4, 0.0] }),
    )
}

#[test]
fn a_body_without_a_path_to_a_support_is_named() {
    let bodies = vec![disc(0.0), disc(4.0), disc(20.0)];
    let fixed = vec![[true; 3], [false; 3], [false; 3]];
    let m = Model::from_parts(
        bodies,
        &fixed,
        vec![spring(0, 1, 0.0, 4.0)],
        &[],
        &[],
        None,
        1.0,
    )
    .unwrap();
    let err = m.check_support().unwrap_err().to_string();
    assert!(err.contains("body 2"), "{err}");
    assert!(err.contains("no path"), "{err}");
}

#[test]
fn a_model_with_no_fixed_dof_is_refused() {
    let bodies = vec![disc(0.0), disc(4.0)];
    let fixed = vec![[false; 3]; 2];
    let m = Model::from_parts(
        bodies,
        &fixed,
        vec![spring(0, 1, 0.0, 4.0)],
        &[],
        &[],
        None,
        1.0,
    )
    .unwrap();
    assert!(m
        .check_support()
        .unwrap_err()
        .to_string()
        .contains("floats"));
}

/// A supported chain of discs with only normal and shear springs leaves the free disc's rotation
/// without stiffness: the factorization reports it (through LU fallback failure or Cholesky) as an
/// error or the solve is refused — never a silent garbage solution.
#[test]
fn a_free_rotation_is_not_a_silent_garbage_solution() {
    let bodies = vec![disc(0.0), disc(4.0)];
    let fixed = vec![[true; 3], [false; 3]];
    // only a normal spring: disc 1 is free in uy and θ
    let pair = DiscPair::new([0.0, 0.0], 2.0, [4.0, 0.0], 2.0);
    let i = Interaction::new(
        Kind::ParticleParticle,
        0,
        1,
        pair.kinematics(),
        Law::Elastic(Elastic { k: [1e5, 0.0, 0.0] }),
    );
    let mut m = Model::from_parts(
        bodies,
        &fixed,
        vec![i],
        &[(1, 0, 1.0)],
        &[(1, 0, 1.0)],
        None,
        1.0,
    )
    .unwrap();
    match rcdem::implicit::linear::solve_linear(&mut m, 10.0) {
        Err(e) => {
            let s = e.to_string();
            assert!(s.contains("body 1"), "{s}");
        }
        Ok(u) => panic!("singular system solved: {u:?}"),
    }
}

/// The CMOD gauge's two points must be carried by two different particles: a gauge narrower
/// than a particle (the scenario check asks for one filler diameter; here the check is
/// bypassed) would make the CMOD zero for the whole run, and CMOD control would do nothing.
#[test]
fn a_gauge_on_one_particle_is_refused_by_the_model() {
    let path = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/notched_beam_small.toml"
    ));
    let mut s = rcdem::scenario::Scenario::load(path).expect("the small notched beam is valid");
    rcdem::job::prepare(&s).expect("the file's own gauge is fine");
    s.solver.cmod_gauge_mm = 1e-9;
    let msg = match rcdem::job::prepare(&s) {
        Ok(_) => panic!("a gauge on one particle is an error"),
        Err(e) => e.to_string(),
    };
    assert!(msg.contains("solver.cmod_gauge_mm = 1e-9"), "{msg}");
    assert!(msg.contains("wider than that particle"), "{msg}");
    assert!(msg.contains("same particle"), "{msg}");
}

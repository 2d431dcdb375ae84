//! Two loading plates share one load pattern, half each (SPEC §5, four-point bending): the
//! explicit solver moves them as a spreader (their mean deflection prescribed, equal forces), the
//! model the implicit solver solves. Closed form: two plates on springs `k₁ ≠ k₂` under a
//! spreader at mean deflection `δ` carry `P = 4 k₁ k₂ / (k₁ + k₂) · δ` with `u₁ = 2 k₂ δ / (k₁ + k₂)`
//! (equal plate displacements would give `(k₁ + k₂) δ`, 12.5 % more at `k₂ = 2 k₁`).

use approx::assert_relative_eq;
use rcdem::explicit::{self, Damping, DampingSign, Dynamics, ExplicitSettings, Loading};
use rcdem::implicit::{self, path::NoObserver};
use rcdem::interaction::{particle_particle::DiscPair, Interaction, Kind};
use rcdem::law::{Elastic, Law};
use rcdem::model::{Body, BodyKind, Model};

const R: f64 = 2.0;
const K1: f64 = 1.0e5;
const K2: f64 = 2.0e5;

fn disc(x: f64, y: f64) -> Body {
    Body {
        kind: BodyKind::Filler,
        x: [x, y],
        size: R,
        axis: [1.0, 0.0],
    }
}

/// Bodies 0 and 1 fixed at y = 0; plates 2 and 3 above them (free in uy only), each on one
/// spring along y; load −½ on each plate's uy, the deflection gauge their mean downward motion.
fn two_plates() -> Model {
    let bodies = vec![
        disc(0.0, 0.0),
        disc(20.0, 0.0),
        disc(0.0, 2.0 * R),
        disc(20.0, 2.0 * R),
    ];
    let fixed = vec![
        [true; 3],
        [true; 3],
        [true, false, true],
        [true, false, true],
    ];
    let spring = |a: usize, b: usize, k: f64| {
        let pair = DiscPair::new(bodies[a].x, R, bodies[b].x, R);
        Interaction::new(
            Kind::ParticleParticle,
            a,
            b,
            pair.kinematics(),
            Law::Elastic(Elastic { k: [k, 0.0, 0.0] }),
        )
    };
    let inter = vec![spring(0, 2, K1), spring(1, 3, K2)];
    let gauge = [(2, 1, -0.5), (3, 1, -0.5)];
    Model::from_parts(bodies.clone(), &fixed, inter, &gauge, &gauge, None, 1.0).unwrap()
}

fn spreader_stiffness() -> f64 {
    4.0 * K1 * K2 / (K1 + K2)
}

#[test]
fn explicit_plates_carry_equal_forces_under_the_spreader() {
    for damping in [
        Damping::Adaptive,
        Damping::Local {
            alpha: 0.8,
            sign: DampingSign::Trial,
        },
    ] {
        let mut m = two_plates();
        let s = ExplicitSettings {
            damping,
            increment: Some(1e-3),
            max_deflection: 3e-3,
            tolerance: 1e-8,
            predictor: false,
            ..Default::default()
        };
        let (out, _) = explicit::run_with_report(&mut m, &s, &mut NoObserver).unwrap();
        assert!(out.failure.is_none(), "{:?}", out.failure);
        let last = out.records.last().unwrap();
        let k = last.load_kn * 1e3 / last.deflection_mm;
        println!(
            "{damping:?}: P/δ = {k:.6e} against {:.6e}",
            spreader_stiffness()
        );
        assert_relative_eq!(last.deflection_mm, 3e-3, max_relative = 1e-9);
        assert_relative_eq!(k, spreader_stiffness(), max_relative = 1e-5);
    }
}

#[test]
fn implicit_solver_gives_the_same_spreader_stiffness() {
    let mut m = two_plates();
    let s = implicit::Settings {
        max_steps: 2,
        ..Default::default()
    };
    let out = implicit::run(&mut m, &s, &mut NoObserver).unwrap();
    let r = &out.records[0];
    assert_relative_eq!(
        r.load_kn * 1e3 / r.deflection_mm,
        spreader_stiffness(),
        max_relative = 1e-9
    );
}

/// A relaxation that starts from plates at different positions (the state of an implicit step,
/// where a dynamic jump begins) keeps their mean, moves them to equal forces, and reads the load.
#[test]
fn a_relaxation_from_unequal_plates_keeps_the_gauge() {
    let mut m = two_plates();
    let loading = Loading::from_model(&m).unwrap();
    let mut d = Dynamics::loaded(&m, &loading);
    // equations: plate 2 uy = 0, plate 3 uy = 1 (the only free DOFs)
    d.u[0] = -1.0e-3;
    d.u[1] = -3.0e-3;
    let delta = m.deflection.value(&d.u);
    assert_relative_eq!(delta, 2.0e-3, max_relative = 1e-12);
    loading.apply(delta + 1.0e-3, &mut d.u);
    assert_relative_eq!(d.u[1] - d.u[0], -2.0e-3, max_relative = 1e-12);
    d.set_masses(&m, &Default::default(), 1.0);
    d.rest();
    let stop = explicit::relax::Stop {
        tolerance: 1e-10,
        max_cycles: 100_000,
        peak: 0.0,
        force_scale: 1.0,
        moment_arm: R,
        divergence: 1e6,
        sub_commit: None,
        stall_cycles: 100_000,
        abort_on_limits: None,
    };
    let r = explicit::relax::relax(&mut m, &mut d, &Damping::Adaptive, Some(&loading), &stop);
    assert!(r.converged, "{r:?}");
    assert_relative_eq!(m.deflection.value(&d.u), 3.0e-3, max_relative = 1e-12);
    assert_relative_eq!(-d.u[0], 2.0 * K2 * 3.0e-3 / (K1 + K2), max_relative = 1e-8);
    assert_relative_eq!(r.load, spreader_stiffness() * 3.0e-3, max_relative = 1e-8);
}

//! Stability of the density-scaled centred differences (SPEC §6, mechanics.md §5.3): with the
//! rotational factor 1 the uniform-rotation mode sits at the stability limit `λ(M⁻¹K) = 4` and an
//! undamped patch started in pure co-rotation does not decay; with 1.2 the scheme is stable and
//! the damped motion dies out. Also: the sign convention of Cundall's damping decides whether
//! the masses of Eq. 8 are enough.

#[path = "explicit_models.rs"]
mod models;

use models::*;
use rcdem::explicit::{
    self, masses::dof_masses, Damping, DampingSign, Dynamics, ExplicitSettings, MassScaling,
};
use rcdem::implicit::path::NoObserver;
use rcdem::model::Model;

/// A free lattice patch (no support at all): `n × n` discs, jittered by `jitter`.
fn free_patch(n: usize, jitter: f64) -> Model {
    let (bodies, inter) = lattice(n, n, 2.0, jitter, 3, &strong);
    let fixed = vec![[false; 3]; bodies.len()];
    Model::from_parts(bodies, &fixed, inter, &[], &[], None, T).unwrap()
}

fn scaling(rotational_factor: f64) -> MassScaling {
    MassScaling {
        rotational_factor,
        ..MassScaling::default()
    }
}

/// Largest eigenvalue of `M⁻¹K` by power iteration on `M^{-½} K M^{-½}`, `K x` evaluated by the
/// model's own laws (linear: the bonds cannot break).
fn lambda_max(model: &Model, s: &MassScaling) -> f64 {
    let mut m = model.clone();
    let n = m.n_eq();
    let mut mass = vec![0.0; n];
    dof_masses(&m, s, &mut mass);
    let mut x: Vec<f64> = (0..n)
        .map(|e| 1.0 + ((e * 7919) % 101) as f64 / 101.0)
        .collect();
    let mut f = vec![0.0; n];
    let mut lam = 0.0;
    for _ in 0..4000 {
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let u: Vec<f64> = x
            .iter()
            .zip(&mass)
            .map(|(v, m)| 1e-6 * v / norm / m.sqrt())
            .collect();
        m.evaluate(&u, false, &mut f);
        let y: Vec<f64> = f
            .iter()
            .zip(&mass)
            .map(|(f, m)| f / m.sqrt() / 1e-6 * norm)
            .collect();
        lam = x.iter().zip(&y).map(|(a, b)| a * b).sum::<f64>() / (norm * norm);
        let ny = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        x = y.iter().map(|v| v / ny).collect();
    }
    lam
}

#[test]
fn uniform_rotation_mode_is_at_the_limit_with_eq_8_and_below_it_with_1_2() {
    for (name, jitter) in [("regular", 0.0), ("jittered", 0.15)] {
        let patch = free_patch(8, jitter);
        let (l1, l12) = (
            lambda_max(&patch, &scaling(1.0)),
            lambda_max(&patch, &scaling(1.2)),
        );
        println!("{name} patch: λ_max = {l1:.4} (f_rot 1.0), {l12:.4} (f_rot 1.2)");
        assert!(l1 >= 4.0 - 1e-6, "{name}: λ_max {l1} with Eq. 8 verbatim");
        assert!(l12 < 3.9, "{name}: λ_max {l12} with f_rot = 1.2");
    }
}

#[test]
fn bar_joint_masses_of_eq_15_are_stable() {
    let l = lambda_max(&bar_cantilever(10), &MassScaling::default());
    println!("bar cantilever: λ_max = {l:.4}");
    assert!(l < 3.9, "λ_max {l}");
}

/// Cycles of a free patch started at rest in pure co-rotation `θ = θ0` of every disc; returns
/// the stored energy at the start and its largest value over the last `window` cycles.
fn co_rotation(
    patch: &Model,
    rotational_factor: f64,
    damping: Damping,
    cycles: usize,
    window: usize,
) -> (f64, f64) {
    let mut m = patch.clone();
    let mut d = Dynamics::new(&m, &[]);
    d.set_masses(&m, &scaling(rotational_factor), 1.0);
    for (e, u) in d.u.iter_mut().enumerate() {
        if m.dofs.is_rotation(e) {
            *u = 1e-5;
        }
    }
    d.rest();
    let e0 = d.forces(&mut m).stored;
    let mut last = 0.0f64;
    for c in 0..cycles {
        d.advance(&damping);
        let e = d.forces(&mut m).stored;
        if c + window >= cycles {
            last = last.max(e);
        }
    }
    (e0, last)
}

#[test]
fn undamped_co_rotation_does_not_decay_with_eq_8_and_decays_with_damping_at_1_2() {
    let patch = free_patch(8, 0.0);
    let (e0, e_end) = co_rotation(&patch, 1.0, Damping::None, 3000, 200);
    println!(
        "f_rot 1.0 undamped: stored energy {e0:.3e} → {e_end:.3e} (max of the last 200 cycles)"
    );
    assert!(
        e_end >= e0,
        "the co-rotation mode decayed without damping ({e0} → {e_end})"
    );
    let (e0, e_end) = co_rotation(&patch, 1.2, Damping::None, 3000, 200);
    println!("f_rot 1.2 undamped: stored energy {e0:.3e} → {e_end:.3e}");
    assert!(
        e_end <= 1.5 * e0,
        "bounded without damping at 1.2 ({e0} → {e_end})"
    );
    for damping in [Damping::default(), Damping::Adaptive] {
        let (e0, e_end) = co_rotation(&patch, 1.2, damping, 3000, 200);
        println!("f_rot 1.2 {damping:?}: stored energy {e0:.3e} → {e_end:.3e}");
        assert!(e_end < 1e-12 * e0, "{damping:?}: {e0} → {e_end}");
    }
}

/// Relax the lattice beam with a damping and mass factor, without restarts.
fn beam_increment(damping: Damping, mass_factor: f64) -> (bool, usize, Option<String>) {
    let mut m = beam(20, 5, 0.1, 1, &strong);
    let s = ExplicitSettings {
        damping,
        masses: MassScaling {
            mass_factor,
            ..MassScaling::default()
        },
        increment: Some(0.01),
        max_steps: 1,
        predictor: false,
        tolerance: 1e-6,
        max_cycles: 100_000,
        divergence_restarts: 0,
        ..ExplicitSettings::default()
    };
    let (out, rep) = explicit::run_with_report(&mut m, &s, &mut NoObserver).unwrap();
    let converged = out.failure.is_none() && rep.capped == 0;
    let cycles = out.records.first().map(|r| r.iterations).unwrap_or(0);
    (converged, cycles, out.failure.map(|f| f.to_string()))
}

#[test]
fn cundall_damping_with_the_previous_velocity_needs_about_twice_the_masses() {
    for alpha in [0.3, 0.8] {
        for (sign, factor) in [
            (DampingSign::Trial, 1.0),
            (DampingSign::Previous, 1.0),
            (DampingSign::Previous, 1.0 + alpha),
            (DampingSign::Previous, 1.2 * (1.0 + alpha)),
        ] {
            let r = beam_increment(Damping::Local { alpha, sign }, factor);
            println!("α {alpha} {sign:?} mass ×{factor:.2}: {r:?}");
        }
    }
    let alpha = 0.8;
    let trial = beam_increment(
        Damping::Local {
            alpha,
            sign: DampingSign::Trial,
        },
        1.0,
    );
    assert!(trial.0, "trial-velocity sign with Eq. 8 masses: {trial:?}");
    let prev = beam_increment(
        Damping::Local {
            alpha,
            sign: DampingSign::Previous,
        },
        1.0,
    );
    assert!(
        !prev.0,
        "previous-velocity sign with Eq. 8 masses should not converge: {prev:?}"
    );
    let prev2 = beam_increment(
        Damping::Local {
            alpha,
            sign: DampingSign::Previous,
        },
        2.0,
    );
    assert!(
        prev2.0,
        "previous-velocity sign with doubled masses: {prev2:?}"
    );
}

//! Rigid-bar chains against closed forms (mechanics.md §10.3–10.4): a cantilever of N equal
//! segments is nodally exact Euler–Bernoulli; a bar pulled out of fixed particles with linear
//! bond follows the discrete cosh solution.

use rcdem::interaction::{bar_bar::Joint, bar_particle::Interface, Interaction, Kind};
use rcdem::law::{ElastoPlastic, Law};
use rcdem::model::{Body, BodyKind, Model};

const E: f64 = 200_000.0;
const AREA: f64 = 100.5;
const INERTIA: f64 = 804.0;
const SEG: f64 = 5.0;

fn segments(n: usize) -> Vec<Body> {
    (0..n)
        .map(|k| Body {
            kind: BodyKind::BarSegment,
            x: [SEG * k as f64, 10.0],
            size: 0.5 * SEG,
            axis: [1.0, 0.0],
        })
        .collect()
}

fn joints(n: usize, offset: usize) -> Vec<Interaction> {
    (0..n - 1)
        .map(|k| {
            let j = Joint::new([1.0, 0.0], 0.5 * SEG, [1.0, 0.0], 0.5 * SEG);
            let law = ElastoPlastic {
                k: j.stiffness(E, AREA, INERTIA),
                f_max: f64::INFINITY,
            };
            Interaction::new(
                Kind::BarBar,
                offset + k,
                offset + k + 1,
                j.kinematics(),
                Law::ElastoPlastic(law),
            )
        })
        .collect()
}

fn cantilever(n: usize, dof: usize) -> (Model, usize) {
    let bodies = segments(n);
    let mut fixed = vec![[false; 3]; n];
    fixed[0] = [true; 3];
    let m = Model::from_parts(
        bodies,
        &fixed,
        joints(n, 0),
        &[(n - 1, dof, 1.0)],
        &[(n - 1, dof, 1.0)],
        None,
        1.0,
    )
    .unwrap();
    (m, n - 1)
}

#[test]
fn cantilever_tip_deflection_and_rotation_are_euler_bernoulli() {
    let n = 12;
    let p = 250.0;
    let (mut m, tip) = cantilever(n, 1);
    let u = rcdem::implicit::linear::solve_linear(&mut m, p).unwrap();
    let l = SEG * (n - 1) as f64;
    let d = m.body_displacement(tip, &u);
    let v = p * l.powi(3) / (3.0 * E * INERTIA);
    let th = p * l * l / (2.0 * E * INERTIA);
    assert!((d[1] - v).abs() < 1e-10 * v, "{} vs {}", d[1], v);
    assert!((d[2] - th).abs() < 1e-10 * th, "{} vs {}", d[2], th);
}

#[test]
fn cantilever_axial_extension_is_pl_over_ea() {
    let n = 12;
    let p = 1000.0;
    let (mut m, tip) = cantilever(n, 0);
    let u = rcdem::implicit::linear::solve_linear(&mut m, p).unwrap();
    let l = SEG * (n - 1) as f64;
    let d = m.body_displacement(tip, &u);
    let ex = p * l / (E * AREA);
    assert!((d[0] - ex).abs() < 1e-10 * ex);
}

#[test]
fn pull_out_with_linear_bond_is_the_discrete_cosh() {
    let n = 20;
    let g = 2.0e4; // axial interface stiffness per segment (N/mm)
    let mut bodies = Vec::new();
    for k in 0..n {
        bodies.push(Body {
            kind: BodyKind::Filler,
            x: [SEG * k as f64, 10.0],
            size: 2.0,
            axis: [1.0, 0.0],
        });
    }
    bodies.extend(segments(n));
    let mut fixed = vec![[true; 3]; n];
    fixed.extend(vec![[false; 3]; n]);
    let mut inter = joints(n, n);
    for k in 0..n {
        let iface = Interface::new(bodies[n + k].x, [1.0, 0.0], bodies[k].x);
        let law = ElastoPlastic {
            k: [g, 1e7, 1e7],
            f_max: f64::INFINITY,
        };
        inter.push(Interaction::new(
            Kind::BarParticle,
            n + k,
            k,
            iface.kinematics(),
            Law::ElastoPlastic(law),
        ));
    }
    let p = 500.0;
    let load = [(2 * n - 1, 0, 1.0)];
    let mut m = Model::from_parts(bodies, &fixed, inter, &load, &load, None, 1.0).unwrap();
    let u = rcdem::implicit::linear::solve_linear(&mut m, p).unwrap();
    let k = E * AREA / SEG;
    let mu = (1.0 + g / (2.0 * k)).acosh();
    let mut bond_sum = 0.0;
    for j in 1..=n {
        let exact = p * (mu * (j as f64 - 0.5)).cosh()
            / (2.0 * k * (mu * n as f64).sinh() * (mu / 2.0).sinh());
        let got = m.body_displacement(n + j - 1, &u)[0];
        assert!(
            (got - exact).abs() < 1e-9 * exact,
            "segment {j}: {got} vs {exact}"
        );
        bond_sum += g * got;
    }
    assert!((bond_sum - p).abs() < 1e-9 * p);
}

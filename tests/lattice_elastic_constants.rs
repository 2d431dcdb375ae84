//! A regular triangular lattice of equal discs under a homogeneous strain, its interior solved
//! through the global sparse system, gives the closed-form moduli of mechanics.md §10.1:
//! `E = 2√3 k_n(k_n+k_s)/[t(3k_n+k_s)]`, `ν = (k_n−k_s)/(3k_n+k_s)`, `G = √3(k_n+k_s)/(4t)`.

use rcdem::interaction::{particle_particle::DiscPair, Interaction, Kind};
use rcdem::law::{Law, MohrCoulomb, Softening};
use rcdem::model::{Body, BodyKind, Model};

const R: f64 = 2.0;
const T: f64 = 150.0;
const N: usize = 21;

/// Lattice with strain `eps` = [[exx, exy], [exy, eyy]] prescribed on the outer ring.
fn lattice(kn: f64, ks: f64, eps: [[f64; 2]; 2]) -> (Model, Vec<usize>) {
    let l = 2.0 * R;
    let mut bodies = Vec::new();
    let mut index = vec![vec![0usize; N]; N];
    for (j, row) in index.iter_mut().enumerate() {
        for (i, slot) in row.iter_mut().enumerate() {
            let x = l * (i as f64 + 0.5 * (j % 2) as f64);
            let y = l * (3f64.sqrt() / 2.0) * j as f64;
            *slot = bodies.len();
            bodies.push(Body {
                kind: BodyKind::Filler,
                x: [x, y],
                size: R,
                axis: [1.0, 0.0],
            });
        }
    }
    let strong = Softening { s0: 1e30, g: 1e30 };
    let law = MohrCoulomb {
        kn,
        ks,
        tension: strong,
        shear: strong,
        mu: 0.0,
    };
    let mut inter = Vec::new();
    for a in 0..bodies.len() {
        for b in a + 1..bodies.len() {
            let (xa, xb) = (bodies[a].x, bodies[b].x);
            if ((xb[0] - xa[0]).hypot(xb[1] - xa[1]) - l).abs() < 1e-9 {
                let pair = DiscPair::new(xa, R, xb, R);
                inter.push(Interaction::new(
                    Kind::ParticleParticle,
                    a,
                    b,
                    pair.kinematics(),
                    Law::MohrCoulomb(law),
                ));
            }
        }
    }
    let mut fixed = vec![[false; 3]; bodies.len()];
    let mut prescribed = vec![[0.0; 3]; bodies.len()];
    for (j, row) in index.iter().enumerate() {
        for (i, &b) in row.iter().enumerate() {
            if i == 0 || j == 0 || i == N - 1 || j == N - 1 {
                let x = bodies[b].x;
                fixed[b] = [true; 3];
                prescribed[b] = [
                    eps[0][0] * x[0] + eps[0][1] * x[1],
                    eps[1][0] * x[0] + eps[1][1] * x[1],
                    0.0,
                ];
            }
        }
    }
    let mut m = Model::from_parts(bodies, &fixed, inter, &[], &[], None, T).unwrap();
    m.prescribed = prescribed;
    let interior: Vec<usize> = (0..N * N)
        .filter(|&b| {
            let (i, j) = (b % N, b / N);
            (6..N - 6).contains(&i) && (6..N - 6).contains(&j)
        })
        .collect();
    (m, interior)
}

/// Love–Weber stress of the Voronoi cells of `cells` (each (√3/2)L²·t).
fn stress(m: &Model, cells: &[usize]) -> [[f64; 2]; 2] {
    let l = 2.0 * R;
    let mut s = [[0.0; 2]; 2];
    let inside = |b: usize| cells.contains(&b);
    for i in &m.interactions {
        let n = i.kin.rows[0][3..5].to_vec();
        let sv = [-n[1], n[0]];
        let f = i.response.force;
        // force exerted on A: F_n n + F_s s; on B its opposite; lever A→C = +L/2 n, B→C = −L/2 n
        let fa = [f[0] * n[0] + f[1] * sv[0], f[0] * n[1] + f[1] * sv[1]];
        // r ⊗ f is the same for both bodies: (L/2 n) ⊗ fa and (−L/2 n) ⊗ (−fa)
        for body in [i.a, i.b] {
            if inside(body) {
                for a in 0..2 {
                    for b in 0..2 {
                        s[a][b] += 0.5 * l * n[a] * fa[b];
                    }
                }
            }
        }
    }
    let area = cells.len() as f64 * 3f64.sqrt() / 2.0 * l * l * T;
    for row in s.iter_mut() {
        for v in row.iter_mut() {
            *v /= area;
        }
    }
    s
}

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol * b.abs(), "{a} vs {b}");
}

#[test]
fn young_modulus_and_poisson_ratio_of_the_triangular_lattice() {
    let (kn, ks) = (4.29e6, 1.6e6);
    let e = 1e-4;
    let (mut m, cells) = lattice(kn, ks, [[e, 0.0], [0.0, 0.0]]);
    let u = rcdem::implicit::linear::solve_linear(&mut m, 0.0).unwrap();
    assert!(u.iter().any(|x| x.abs() > 0.0));
    let s = stress(&m, &cells);
    // uniaxial strain: σxx = (λ+2μ) e, σyy = λ e
    let (c11, c12) = (s[0][0] / e, s[1][1] / e);
    let lam = c12;
    let mu = 0.5 * (c11 - c12);
    let e_mod = 4.0 * mu * (lam + mu) / (lam + 2.0 * mu);
    let nu = lam / (lam + 2.0 * mu);
    close(
        e_mod,
        2.0 * 3f64.sqrt() * kn * (kn + ks) / (T * (3.0 * kn + ks)),
        1e-6,
    );
    close(nu, (kn - ks) / (3.0 * kn + ks), 1e-6);
}

#[test]
fn shear_modulus_of_the_triangular_lattice() {
    let (kn, ks) = (4.29e6, 1.6e6);
    let g = 1e-4;
    let (mut m, cells) = lattice(kn, ks, [[0.0, g], [g, 0.0]]);
    rcdem::implicit::linear::solve_linear(&mut m, 0.0).unwrap();
    let s = stress(&m, &cells);
    close(
        s[0][1] / (2.0 * g),
        3f64.sqrt() * (kn + ks) / (4.0 * T),
        1e-6,
    );
    close(s[1][0], s[0][1], 1e-9);
}

//! Small hand-built models for the explicit-solver tests and bench (included by path from
//! `tests/explicit_*.rs` and `benches/explicit.rs`; this file has no tests of its own).
#![allow(dead_code)]

use rcdem::interaction::{
    bar_bar::Joint, particle_particle::DiscPair, point_contact, Interaction, Kind,
};
use rcdem::law::{Elastic, ElastoPlastic, Law, MohrCoulomb, Softening};
use rcdem::model::{Body, BodyKind, Model};

/// Thickness (mm) and the contact micro-properties of paper Table 1 (MPa, N/mm).
pub const T: f64 = 150.0;
pub const E_C: f64 = 26_800.0;
pub const NU: f64 = 0.25;

/// Table 1 bond between discs of radii `ra`, `rb` at centre distance `l`.
pub fn table1(ra: f64, rb: f64, l: f64) -> Law {
    Law::MohrCoulomb(MohrCoulomb::for_discs(
        ra, rb, l, T, E_C, NU, 5.5, 70.0, 0.2, 0.016, 0.75,
    ))
}

/// A Table 1 bond made unbreakable (elastic Mohr–Coulomb).
pub fn strong(ra: f64, rb: f64, l: f64) -> Law {
    match table1(ra, rb, l) {
        Law::MohrCoulomb(mut m) => {
            let s = Softening { s0: 1e30, g: 1e30 };
            m.tension = s;
            m.shear = s;
            Law::MohrCoulomb(m)
        }
        other => other,
    }
}

fn disc(x: [f64; 2], r: f64) -> Body {
    Body {
        kind: BodyKind::Filler,
        x,
        size: r,
        axis: [1.0, 0.0],
    }
}

fn bond(bodies: &[Body], a: usize, b: usize, law: &dyn Fn(f64, f64, f64) -> Law) -> Interaction {
    let (p, q) = (&bodies[a], &bodies[b]);
    let pair = DiscPair::new(p.x, p.size, q.x, q.size);
    Interaction::new(
        Kind::ParticleParticle,
        a,
        b,
        pair.kinematics(),
        law(p.size, q.size, pair.l),
    )
}

/// Small deterministic generator (xorshift) for jitter.
pub struct Jitter(u64);

impl Jitter {
    pub fn new(seed: u64) -> Self {
        Jitter(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// A triangular lattice of `nx × ny` discs of radius `r` (rows offset by `r`), positions and
/// radii jittered by the fraction `jitter` of `r`, bonded along the lattice edges by `law`.
/// Returns the bodies (row-major, index `j * nx + i`) and the bonds.
pub fn lattice(
    nx: usize,
    ny: usize,
    r: f64,
    jitter: f64,
    seed: u64,
    law: &dyn Fn(f64, f64, f64) -> Law,
) -> (Vec<Body>, Vec<Interaction>) {
    let mut g = Jitter::new(seed);
    let h = r * 3f64.sqrt();
    let mut bodies = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let x = 2.0 * r * i as f64 + r * (j % 2) as f64 + jitter * r * g.uniform();
            let y = h * j as f64 + jitter * r * g.uniform();
            let rad = r * (1.0 - 0.5 * jitter * (g.uniform() + 1.0));
            bodies.push(disc([x, y], rad));
        }
    }
    let id = |i: usize, j: usize| j * nx + i;
    let mut inter = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            if i + 1 < nx {
                inter.push(bond(&bodies, id(i, j), id(i + 1, j), law));
            }
            if j + 1 < ny {
                // the row above is shifted right on odd rows, left on even ones
                let (left, right) = if j % 2 == 0 {
                    (i.checked_sub(1), Some(i))
                } else {
                    (Some(i), Some(i + 1))
                };
                for k in [left, right].into_iter().flatten() {
                    if k < nx {
                        inter.push(bond(&bodies, id(i, j), id(k, j + 1), law));
                    }
                }
            }
        }
    }
    (bodies, inter)
}

/// Two discs with an inclined contact: disc 0 fixed, disc 1 free in `ux, uy` (rotations held);
/// the deflection gauge and the load are disc 1's `uy`.
pub fn two_discs(angle: f64) -> Model {
    let bodies = vec![
        disc([0.0, 0.0], 2.0),
        disc([4.6 * angle.cos(), 4.6 * angle.sin()], 2.5),
    ];
    let inter = vec![bond(&bodies, 0, 1, &strong)];
    let fixed = [[true; 3], [false, false, true]];
    let g = [(1, 1, 1.0)];
    Model::from_parts(bodies, &fixed, inter, &g, &g, None, T).unwrap()
}

/// A two-row triangular strip of `n` discs per row clamped at its left end (both left discs
/// fixed), loaded at the top-right disc's `uy`: a short cantilever in which every free disc
/// translates and rotates.
pub fn strip_cantilever(n: usize) -> Model {
    let (bodies, inter) = lattice(n, 2, 2.0, 0.0, 1, &strong);
    let mut fixed = vec![[false; 3]; bodies.len()];
    fixed[0] = [true; 3];
    fixed[n] = [true; 3];
    let g = [(2 * n - 1, 1, 1.0)];
    Model::from_parts(bodies, &fixed, inter, &g, &g, None, T).unwrap()
}

/// A cantilever of `n` equal rigid bar segments (Eqs. 10–13: 2Φ8 steel, 5 mm segments, elastic)
/// clamped at segment 0, loaded at the last segment's `uy`.
pub fn bar_cantilever(n: usize) -> Model {
    let (e, area, inertia) = (
        200_000.0,
        2.0 * std::f64::consts::PI * 16.0,
        2.0 * std::f64::consts::PI * 4096.0 / 64.0,
    );
    let half = 2.5;
    let bodies: Vec<Body> = (0..n)
        .map(|k| Body {
            kind: BodyKind::BarSegment,
            x: [2.0 * half * k as f64, 0.0],
            size: half,
            axis: [1.0, 0.0],
        })
        .collect();
    let inter = (0..n - 1)
        .map(|k| {
            let j = Joint::new([1.0, 0.0], half, [1.0, 0.0], half);
            let law = ElastoPlastic {
                k: j.stiffness(e, area, inertia),
                f_max: f64::INFINITY,
            };
            Interaction::new(
                Kind::BarBar,
                k,
                k + 1,
                j.kinematics(),
                Law::ElastoPlastic(law),
            )
        })
        .collect();
    let mut fixed = vec![[false; 3]; n];
    fixed[0] = [true; 3];
    let g = [(n - 1, 1, 1.0)];
    Model::from_parts(bodies, &fixed, inter, &g, &g, None, T).unwrap()
}

/// A tie between plate `p` (face at its centre height) and disc `q` (SPEC §3.4, as the model
/// builder makes it).
fn tie(bodies: &[Body], p: usize, q: usize, normal_y: f64) -> Interaction {
    let (pl, d) = (&bodies[p], &bodies[q]);
    let dist = (d.x[1] - pl.x[1]).abs().max(0.5 * d.size);
    let (l, h) = (2.0 * dist, 2.0 * d.size);
    let e1 = E_C / (1.0 - NU * NU);
    let e2 = E_C / (2.0 * (1.0 + NU));
    let kin = point_contact::kinematics(pl.x, d.x, [d.x[0], pl.x[1]], [0.0, normal_y]);
    Interaction::new(
        Kind::PlateTie,
        p,
        q,
        kin,
        Law::Elastic(Elastic {
            k: [e1 * h * t_over(l), e2 * h * t_over(l), 0.0],
        }),
    )
}

fn t_over(l: f64) -> f64 {
    T / l
}

/// A simply supported lattice beam in three-point bending: `nx × ny` discs (Table 1 bonds,
/// optionally jittered), two support plates under the end discs of the bottom row (the left one
/// fixed, the right one a roller free along x) and a free loading plate on the `2 k + 1` top discs at mid-span; load and gauge = the loading
/// plate's `uy`, downwards. Bodies: the discs, then the supports, then the loading plate.
pub fn beam(
    nx: usize,
    ny: usize,
    jitter: f64,
    k: usize,
    law: &dyn Fn(f64, f64, f64) -> Law,
) -> Model {
    let r = 2.0;
    let (mut bodies, mut inter) = lattice(nx, ny, r, jitter, 7, law);
    let nd = bodies.len();
    let ymin = bodies[..nx]
        .iter()
        .map(|b| b.x[1] - b.size)
        .fold(f64::INFINITY, f64::min);
    let top = &bodies[(ny - 1) * nx..nd];
    let ymax = top
        .iter()
        .map(|b| b.x[1] + b.size)
        .fold(f64::NEG_INFINITY, f64::max);
    let plate = |x: f64, y: f64| Body {
        kind: BodyKind::Plate,
        x: [x, y],
        size: 4.0 * r,
        axis: [1.0, 0.0],
    };
    bodies.push(plate(bodies[0].x[0], ymin));
    bodies.push(plate(bodies[nx - 1].x[0], ymin));
    let mid = (ny - 1) * nx + nx / 2;
    bodies.push(plate(bodies[mid].x[0], ymax));
    for (p, q) in [(nd, 0), (nd, 1), (nd + 1, nx - 1), (nd + 1, nx - 2)] {
        inter.push(tie(&bodies, p, q, 1.0));
    }
    for q in mid - k..=mid + k {
        inter.push(tie(&bodies, nd + 2, q, -1.0));
    }
    let mut fixed = vec![[false; 3]; bodies.len()];
    fixed[nd] = [true; 3];
    fixed[nd + 1] = [false, true, true];
    let g = [(nd + 2, 1, -1.0)];
    Model::from_parts(bodies, &fixed, inter, &g, &g, None, T).unwrap()
}

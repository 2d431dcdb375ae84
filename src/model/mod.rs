//! The model: bodies (particles, bar segments, plates; SPEC §2), their DOF numbering with fixed
//! DOFs, the interactions between them, the load pattern `f̂` and the gauges (deflection, CMOD).
//!
//! Built from a [`Packing`](crate::packing::Packing) and a [`Scenario`](crate::scenario::Scenario)
//! by [`Model::build`]; solvers only read its geometry and update its interaction histories.

mod build;
mod dofs;
mod evaluate;

pub use build::{steel_area, steel_inertia};
pub use evaluate::Evaluation;

pub use dofs::{Dofs, DOF_NAMES, FIXED};

use crate::error::ModelError;
use crate::interaction::{Interaction, Kind};

/// Kind of rigid body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyKind {
    Aggregate,
    Filler,
    BarSegment,
    Plate,
}

impl BodyKind {
    /// Lower-case name used in files and messages.
    pub fn name(&self) -> &'static str {
        match self {
            BodyKind::Aggregate => "aggregate",
            BodyKind::Filler => "filler",
            BodyKind::BarSegment => "bar",
            BodyKind::Plate => "plate",
        }
    }
}

/// A rigid body with 3 DOFs `ux, uy, θ` at its centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    pub kind: BodyKind,
    /// Centre (mm).
    pub x: [f64; 2],
    /// Radius (particles), half-length (bar segments) or half-width (plates), mm.
    pub size: f64,
    /// Unit axis (bar segments and plates), else `[1, 0]`.
    pub axis: [f64; 2],
}

/// A linear functional of the free DOFs: `Σ w_k u[eq_k]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Gauge {
    pub terms: Vec<(usize, f64)>,
}

impl Gauge {
    /// Value for the displacement vector `u` over the equations.
    pub fn value(&self, u: &[f64]) -> f64 {
        self.terms.iter().map(|&(e, w)| w * u[e]).sum()
    }

    /// Dense gradient over `n` equations.
    pub fn dense(&self, n: usize) -> Vec<f64> {
        let mut v = vec![0.0; n];
        for &(e, w) in &self.terms {
            v[e] += w;
        }
        v
    }
}

/// The whole discrete model.
#[derive(Debug, Clone)]
pub struct Model {
    pub bodies: Vec<Body>,
    pub dofs: Dofs,
    pub interactions: Vec<Interaction>,
    /// Unit load pattern `f̂` over the equations (total 1 N along the load direction).
    pub load: Vec<f64>,
    /// Load-point deflection (average loading-plate displacement along the load).
    pub deflection: Gauge,
    /// Crack mouth opening across mid-span on the tension face, where it applies.
    pub cmod: Option<Gauge>,
    /// Specimen thickness (mm).
    pub thickness: f64,
    /// Mean particle radius (for the reference moment).
    pub mean_radius: f64,
    /// Number of particles (bodies `0..particles` are the particles).
    pub particles: usize,
    /// Number of bar segments (the bodies after the particles).
    pub segments: usize,
    /// Values of the fixed DOFs per body (zero unless a test prescribes a displacement).
    pub prescribed: Vec<[f64; 3]>,
    /// Constant (dead) load over the equations, applied in full from the start (N, N·mm).
    pub dead_load: Vec<f64>,
    /// Threads for the law updates of [`Model::evaluate`] (1 = serial; the result is the same
    /// bit for bit at any count).
    pub threads: usize,
    /// Hold the damage of bonds that flicker between loading and unloading within an attempt
    /// (set by the implicit iteration; see [`crate::interaction::Interaction::evaluate`]).
    pub hold_flicker: bool,
    /// Per-interaction results of the parallel law pass, kept between evaluations (allocating
    /// them anew each time cost more than the second thread gained).
    pub(crate) parallel_out: evaluate::Parallel,
    /// Every body's displacement `[ux, uy, θ]` at the last evaluation (work space).
    pub(crate) body_u: Vec<[f64; 3]>,
    /// Every body's summed interaction forces at the last serial evaluation (work space).
    pub(crate) body_f: Vec<[f64; 3]>,
}

impl Model {
    /// Number of free DOFs (equations).
    pub fn n_eq(&self) -> usize {
        self.dofs.n_eq
    }

    /// Equation numbers of the 6 DOFs of an interaction (`FIXED` for prescribed DOFs).
    pub fn eqs(&self, i: &Interaction) -> [usize; 6] {
        let (a, b) = (self.dofs.eq[i.a], self.dofs.eq[i.b]);
        [a[0], a[1], a[2], b[0], b[1], b[2]]
    }

    /// Displacement `[ux, uy, θ]` of body `b` from the vector over the equations (fixed DOFs
    /// take their prescribed values).
    pub fn body_displacement(&self, b: usize, u: &[f64]) -> [f64; 3] {
        let e = self.dofs.eq[b];
        let p = self.prescribed[b];
        [0, 1, 2].map(|k| if e[k] == FIXED { p[k] } else { u[e[k]] })
    }

    /// Mean tensile strength T0 of the particle bonds (N), if there are any.
    pub fn mean_contact_strength(&self) -> Option<f64> {
        self.mean_of_bonds(|l| l.tension.s0)
    }

    /// Mean fracture energy 𝒢_I of the particle bonds (N·mm), if there are any.
    pub fn mean_fracture_energy(&self) -> Option<f64> {
        self.mean_of_bonds(|l| l.tension.g)
    }

    fn mean_of_bonds(&self, f: impl Fn(&crate::law::MohrCoulomb) -> f64) -> Option<f64> {
        let (mut sum, mut n) = (0.0, 0usize);
        for i in &self.interactions {
            if let crate::law::Law::MohrCoulomb(l) = &i.law {
                sum += f(l);
                n += 1;
            }
        }
        (n > 0).then(|| sum / n as f64)
    }

    /// Bodies whose every interaction can soften and is fully damaged (D ≥ 0.999): they are held
    /// only by the damage clamp of the matrix (`1 − 1e−6`, SPEC §5 regularization).
    pub fn regularized_bodies(&self) -> usize {
        let mut live = vec![false; self.bodies.len()];
        let mut any = vec![false; self.bodies.len()];
        for i in &self.interactions {
            let alive = !i.law.can_damage() || i.committed.damage < 0.999;
            for b in [i.a, i.b] {
                any[b] = true;
                live[b] |= alive;
            }
        }
        (0..self.bodies.len())
            .filter(|&b| any[b] && !live[b])
            .count()
    }

    /// Count interactions of a kind.
    pub fn count(&self, kind: Kind) -> usize {
        self.interactions.iter().filter(|i| i.kind == kind).count()
    }

    /// Every body must be connected through interactions to a body with fixed DOFs, and every
    /// free rigid-body mode of the whole must be held (SPEC §5: faer does not reliably detect a
    /// free mode, so this is checked before any factorization).
    pub fn check_support(&self) -> Result<(), ModelError> {
        let n = self.bodies.len();
        let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
        for i in &self.interactions {
            adj[i.a].push(i.b);
            adj[i.b].push(i.a);
        }
        let mut seen = vec![false; n];
        let mut stack: Vec<usize> = (0..n).filter(|&b| self.dofs.fixed_count(b) > 0).collect();
        if stack.is_empty() {
            return Err(ModelError::Invalid(
                "no body has a fixed DOF: the model floats".into(),
            ));
        }
        let fixed_total: usize = (0..n).map(|b| self.dofs.fixed_count(b)).sum();
        if fixed_total < 3 {
            return Err(ModelError::Invalid(format!(
                "only {fixed_total} fixed DOF(s): at least 3 are needed to hold a plane body"
            )));
        }
        for &s in &stack {
            seen[s] = true;
        }
        while let Some(b) = stack.pop() {
            for &c in &adj[b] {
                if !seen[c] {
                    seen[c] = true;
                    stack.push(c);
                }
            }
        }
        if let Some(b) = seen.iter().position(|s| !s) {
            let body = &self.bodies[b];
            return Err(ModelError::Unsupported {
                body: b,
                kind: body.kind.name().into(),
                reason: format!(
                    "at ({:.3}, {:.3}) mm it has {} interaction(s) and no path of interactions to a support",
                    body.x[0],
                    body.x[1],
                    adj[b].len()
                ),
            });
        }
        Ok(())
    }
}

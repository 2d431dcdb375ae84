//! One centred-difference cycle with damping (paper §2.1, Eq. 8; fictitious time step Δt = 1):
//!
//! ```text
//! F^n      = f_ext − f_int(u^n)                  (every law through Model::evaluate)
//! v^{n+½}  = v^{n−½} + F_d^n / m                 (F_d: damped force, see damping.rs)
//! u^{n+1}  = u^n + v^{n+½}
//! ```
//!
//! All vectors are over the model's equations and allocated once. Prescribed equations (the
//! loading plate) get a zero inverse mass, so they never move; the loop over the equations has
//! no branches on the DOF kind.
//!
//! The plates of a spreader (four-point bending, [`super::loading`]) are held in that loop too and
//! moved after it by their own update: each plate's acceleration `a = F/m` is projected (in the
//! metric of the masses) onto the motions that keep the gauge `Σ w_e u_e`, `a ← a − M⁻¹ w μ`,
//! `μ = wᵀa / wᵀM⁻¹w` (the equal plate forces' multiplier, whose work on those motions is zero),
//! the cycle's damping acts on it, and the velocity is projected the same way again (the local
//! damping is not linear).

use super::damping::{self, Damping, DampingSign};
use super::masses::{dof_masses, MassScaling};
use crate::model::Model;

/// Unbalanced forces after one evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Unbalanced {
    /// `‖F‖₂` over the free translational equations (N).
    pub force: f64,
    /// `‖F‖₂` over the free rotational equations (N·mm).
    pub moment: f64,
    /// Elastic energy stored in all interactions at `u^n` (N·mm).
    pub stored: f64,
    /// Interactions whose damage grew in this evaluation (from the converged history).
    pub damaging: usize,
    /// Largest growth of an interaction's damage over its committed value.
    pub damage_growth: f64,
}

/// The state of the explicit scheme: displacement, velocity, forces, masses.
#[derive(Debug, Clone)]
pub struct Dynamics {
    /// Displacement `u^n` over the equations.
    pub u: Vec<f64>,
    /// Velocity `v^{n−½}` over the equations.
    pub v: Vec<f64>,
    /// Internal force `f_int(u^n)` of the last evaluation.
    pub f_int: Vec<f64>,
    /// External force held constant during the relaxation (zero under displacement loading).
    pub f_ext: Vec<f64>,
    /// Fictitious masses (Eq. 8).
    pub mass: Vec<f64>,
    /// `1/m` on free equations, 0 on prescribed ones (and where the mass is 0).
    inv_mass: Vec<f64>,
    /// 1 on free translational equations, else 0.
    w_force: Vec<f64>,
    /// 1 on free rotational equations, else 0.
    w_moment: Vec<f64>,
    /// Internal force of the previous cycle (adaptive damping only).
    f_prev: Vec<f64>,
    /// Displacement when the motion was last stopped ([`Dynamics::rest`]).
    u_rest: Vec<f64>,
    /// The next step starts from rest (half step, Underwood).
    from_rest: bool,
    /// Cycles since the model was built.
    pub cycles: u64,
    /// The plates of a spreader: `(equation, w_e)` and their velocities (see the module
    /// documentation); empty without one.
    spread: Vec<(usize, f64)>,
    spread_v: Vec<f64>,
}

impl Dynamics {
    /// State at rest at `u = 0` for `model`; the equations in `prescribed` are held.
    pub fn new(model: &Model, prescribed: &[usize]) -> Dynamics {
        let n = model.n_eq();
        let mut w_force = vec![0.0; n];
        let mut w_moment = vec![0.0; n];
        for e in 0..n {
            if model.dofs.is_rotation(e) {
                w_moment[e] = 1.0;
            } else {
                w_force[e] = 1.0;
            }
        }
        for &e in prescribed {
            w_force[e] = 0.0;
            w_moment[e] = 0.0;
        }
        Dynamics {
            u: vec![0.0; n],
            v: vec![0.0; n],
            f_int: vec![0.0; n],
            f_ext: vec![0.0; n],
            mass: vec![0.0; n],
            inv_mass: vec![0.0; n],
            w_force,
            w_moment,
            f_prev: vec![0.0; n],
            u_rest: vec![0.0; n],
            from_rest: true,
            cycles: 0,
            spread: Vec::new(),
            spread_v: Vec::new(),
        }
    }

    /// State at rest at `u = 0` under `loading`: its one plate held, or its plates moved as a
    /// spreader (module documentation).
    pub fn loaded(model: &Model, loading: &super::Loading) -> Dynamics {
        let mut d = Dynamics::new(model, &loading.equations());
        if let Some(terms) = loading.spreader() {
            d.spread = terms.to_vec();
            d.spread_v = vec![0.0; terms.len()];
        }
        d
    }

    /// Whether equation `e` is integrated (not prescribed).
    pub fn is_free(&self, e: usize) -> bool {
        self.w_force[e] + self.w_moment[e] > 0.0
    }

    /// Masses from the model's current secant stiffnesses (Eq. 8), times `extra`.
    pub fn set_masses(&mut self, model: &Model, scaling: &MassScaling, extra: f64) {
        let s = MassScaling {
            mass_factor: scaling.mass_factor * extra,
            ..*scaling
        };
        dof_masses(model, &s, &mut self.mass);
        for e in 0..self.mass.len() {
            let m = self.mass[e];
            self.inv_mass[e] = if self.is_free(e) && m > 0.0 {
                1.0 / m
            } else {
                0.0
            };
        }
    }

    /// Free equations that have no mass (no stiffness at all): they are held.
    pub fn massless(&self) -> usize {
        (0..self.mass.len())
            .filter(|&e| self.is_free(e) && self.inv_mass[e] == 0.0)
            .count()
    }

    /// Stop every motion at the current displacement; the next step is a half step from rest.
    pub fn rest(&mut self) {
        self.v.fill(0.0);
        self.spread_v.fill(0.0);
        self.u_rest.copy_from_slice(&self.u);
        self.from_rest = true;
    }

    /// Work of the external (dead) force since the last [`Dynamics::rest`], `f_ext·(u − u_rest)`.
    pub fn external_work_since_rest(&self) -> f64 {
        self.f_ext
            .iter()
            .zip(self.u.iter().zip(&self.u_rest))
            .map(|(f, (u, u0))| f * (u - u0))
            .sum()
    }

    /// Kinetic energy `½ Σ m v²` (N·mm) of the velocities `v^{n−½}`.
    pub fn kinetic(&self) -> f64 {
        let plates: f64 = self
            .spread
            .iter()
            .zip(&self.spread_v)
            .map(|(&(e, _), v)| self.mass[e] * v * v)
            .sum();
        0.5 * (self
            .mass
            .iter()
            .zip(&self.v)
            .map(|(m, v)| m * v * v)
            .sum::<f64>()
            + plates)
    }

    /// Evaluate every interaction at `u^n` (from the converged history, no damage lock) and
    /// the unbalanced forces of the free equations.
    pub fn forces(&mut self, model: &mut Model) -> Unbalanced {
        let ev = model.evaluate(&self.u, false, &mut self.f_int);
        let (mut f2, mut m2) = (0.0, 0.0);
        for (((fe, fi), wf), wm) in self
            .f_ext
            .iter()
            .zip(&self.f_int)
            .zip(&self.w_force)
            .zip(&self.w_moment)
        {
            let r = fe - fi;
            f2 += wf * r * r;
            m2 += wm * r * r;
        }
        // the spreader's plates: what their equal forces do not balance
        if !self.spread.is_empty() {
            let r = |e: usize| self.f_ext[e] - self.f_int[e];
            let w2: f64 = self.spread.iter().map(|&(_, w)| w * w).sum();
            let s = self.spread.iter().map(|&(e, w)| w * r(e)).sum::<f64>() / w2;
            f2 += self
                .spread
                .iter()
                .map(|&(e, w)| (r(e) - s * w).powi(2))
                .sum::<f64>();
        }
        Unbalanced {
            force: f2.sqrt(),
            moment: m2.sqrt(),
            stored: ev.stored,
            damaging: ev.damaging,
            damage_growth: ev.damage_growth,
        }
    }

    /// Advance from `u^n` to `u^{n+1}` with the forces of the last [`Dynamics::forces`];
    /// returns the kinetic energy `½ Σ m (v^{n+½})²` (N·mm).
    pub fn advance(&mut self, damping: &Damping) -> f64 {
        let h = if self.from_rest { 0.5 } else { 1.0 };
        self.from_rest = false;
        self.cycles += 1;
        let (twice_kinetic, c) = match *damping {
            Damping::Local {
                alpha,
                sign: DampingSign::Trial,
            } => (self.advance_local::<true>(alpha, h), 0.0),
            Damping::Local {
                alpha,
                sign: DampingSign::Previous,
            } => (self.advance_local::<false>(alpha, h), 0.0),
            Damping::Adaptive => self.advance_adaptive(h),
            Damping::None => (self.advance_local::<false>(0.0, h), 0.0),
        };
        let plates = if self.spread.is_empty() {
            0.0
        } else {
            self.advance_spreader(damping, c, h)
        };
        0.5 * (twice_kinetic + plates)
    }

    /// The spreader's plates (module documentation): each acceleration by its own mass, projected
    /// (the equal plate forces' multiplier taken out) before the damping of the cycle acts on it
    /// (`c` the viscous coefficient of an adaptive cycle; the local damping's `α |a|` would
    /// otherwise brake with the reaction), then the velocity projected again (the local damping is
    /// not linear). Returns their `Σ m v²`.
    fn advance_spreader(&mut self, damping: &Damping, c: f64, h: f64) -> f64 {
        let mass = |e: usize| self.mass[e].max(0.0);
        let wmw: f64 = self
            .spread
            .iter()
            .filter(|&&(e, _)| mass(e) > 0.0)
            .map(|&(e, w)| w * w / mass(e))
            .sum();
        if wmw <= 0.0 {
            return 0.0;
        }
        let acc = |e: usize| {
            if mass(e) > 0.0 {
                (self.f_ext[e] - self.f_int[e]) / mass(e)
            } else {
                0.0
            }
        };
        let mu_a = self.spread.iter().map(|&(e, w)| w * acc(e)).sum::<f64>() / wmw;
        let mut wv = 0.0;
        for (&(e, w), v) in self.spread.iter().zip(self.spread_v.iter_mut()) {
            if mass(e) <= 0.0 {
                *v = 0.0;
                continue;
            }
            let a = acc(e) - w * mu_a / mass(e);
            *v = match *damping {
                Damping::Local { alpha, sign } => {
                    let trial = match sign {
                        DampingSign::Trial => *v + h * a,
                        DampingSign::Previous => *v,
                    };
                    *v + h * damping::local(a, trial, alpha)
                }
                Damping::Adaptive => damping::viscous(*v, a, c, h),
                Damping::None => *v + h * a,
            };
            wv += w * *v;
        }
        let mu_v = wv / wmw;
        let mut mv2 = 0.0;
        for (&(e, w), v) in self.spread.iter().zip(self.spread_v.iter_mut()) {
            let m = mass(e);
            if m > 0.0 {
                *v -= w * mu_v / m;
                self.u[e] += *v;
                mv2 += m * *v * *v;
            }
        }
        mv2
    }

    /// Cundall-damped step; `TRIAL` selects the sign of the trial velocity. Returns `Σ m v²`.
    fn advance_local<const TRIAL: bool>(&mut self, alpha: f64, h: f64) -> f64 {
        let mut mv2 = 0.0;
        let it = self
            .u
            .iter_mut()
            .zip(self.v.iter_mut())
            .zip(&self.f_ext)
            .zip(&self.f_int)
            .zip(&self.inv_mass)
            .zip(&self.mass);
        for (((((u, v), fe), fi), im), m) in it {
            let a = (fe - fi) * im;
            let w = if TRIAL { *v + h * a } else { *v };
            *v += h * damping::local(a, w, alpha);
            *u += *v;
            mv2 += m * *v * *v;
        }
        mv2
    }

    /// Underwood step. Returns `Σ m v²` and the viscous coefficient.
    fn advance_adaptive(&mut self, h: f64) -> (f64, f64) {
        // Rayleigh quotient of the current displacement with the local diagonal stiffness
        // k̃_e = Δf_int,e / Δu_e of the last cycle (Δu = v^{n−½}); none on a step from rest
        let (mut num, mut den) = (0.0, 0.0);
        if h == 1.0 {
            for e in 0..self.u.len() {
                let (du, u) = (self.v[e], self.u[e]);
                if du != 0.0 && self.inv_mass[e] > 0.0 {
                    num += (self.f_int[e] - self.f_prev[e]) / du * u * u;
                    den += self.mass[e] * u * u;
                }
            }
        }
        // the spreader's plates enter the quotient like the free equations
        if h == 1.0 {
            for (&(e, _), &du) in self.spread.iter().zip(&self.spread_v) {
                if du != 0.0 && self.mass[e] > 0.0 {
                    let u = self.u[e];
                    num += (self.f_int[e] - self.f_prev[e]) / du * u * u;
                    den += self.mass[e] * u * u;
                }
            }
        }
        let c = damping::viscous_coefficient(num, den);
        self.f_prev.copy_from_slice(&self.f_int);
        let mut mv2 = 0.0;
        let it = self
            .u
            .iter_mut()
            .zip(self.v.iter_mut())
            .zip(&self.f_ext)
            .zip(&self.f_int)
            .zip(&self.inv_mass)
            .zip(&self.mass);
        for (((((u, v), fe), fi), im), m) in it {
            let a = (fe - fi) * im;
            *v = damping::viscous(*v, a, c, h);
            *u += *v;
            mv2 += m * *v * *v;
        }
        (mv2, c)
    }
}

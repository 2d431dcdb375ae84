//! Path-following constraints (SPEC §5). Each gives, at the iterate `(u, λ)` of a step that
//! started at `(u_0, λ_0)`, the value `c` of its control quantity's increment and its
//! linearization `h` (over the equations) and `w` (on λ): the constraint is `c − Δτ = 0`.

use crate::interaction::Kind;
use crate::law::Law;
use crate::model::{Gauge, Model, FIXED};

/// Which constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ControlKind {
    /// Δ(loading-plate displacement) = Δτ.
    LoadPoint,
    /// Δ(crack mouth opening) = Δτ (indirect displacement control, de Borst 1987).
    Cmod,
    /// Δ(normal opening of the contact with the largest damaged opening) = Δτ.
    Local,
    /// Energy dissipated in the step, contact by contact, = Δτ (Gutiérrez 2004).
    Dissipation,
}

impl ControlKind {
    /// Name used in `curve.csv`.
    pub fn name(&self) -> &'static str {
        match self {
            ControlKind::LoadPoint => "load_point",
            ControlKind::Cmod => "cmod",
            ControlKind::Local => "local",
            ControlKind::Dissipation => "dissipation",
        }
    }
}

/// A constraint set up for one step.
#[derive(Debug, Clone)]
pub enum Constraint {
    /// `c = hᵀ (u − u_0)` with a fixed `h`.
    Linear { kind: ControlKind, h: Vec<f64> },
    /// `c = Σ_c ΔD_c(u)`, `h = Σ_c B_cᵀ ∂ΔD_c/∂δ_c` (one-sided on the loading envelope).
    Dissipation,
}

impl Constraint {
    /// Kind of the constraint.
    pub fn kind(&self) -> ControlKind {
        match self {
            Constraint::Linear { kind, .. } => *kind,
            Constraint::Dissipation => ControlKind::Dissipation,
        }
    }

    /// A linear constraint on a gauge.
    pub fn gauge(kind: ControlKind, g: &Gauge, n: usize) -> Self {
        Constraint::Linear {
            kind,
            h: g.dense(n),
        }
    }

    /// Local control on interaction `i`'s normal opening.
    pub fn local(model: &Model, i: usize) -> Self {
        let inter = &model.interactions[i];
        let eqs = model.eqs(inter);
        let mut h = vec![0.0; model.n_eq()];
        for (k, &e) in eqs.iter().enumerate() {
            if e != FIXED {
                h[e] += inter.kin.rows[0][k];
            }
        }
        Constraint::Linear {
            kind: ControlKind::Local,
            h,
        }
    }

    /// Value `c` and gradient `h` at `u` (model evaluated at `u`).
    pub fn value_and_gradient(
        &self,
        model: &Model,
        u: &[f64],
        u0: &[f64],
        h_out: &mut [f64],
    ) -> f64 {
        match self {
            Constraint::Linear { h, .. } => {
                h_out.copy_from_slice(h);
                h.iter()
                    .zip(u.iter().zip(u0))
                    .map(|(a, (x, y))| a * (x - y))
                    .sum()
            }
            Constraint::Dissipation => dissipation(model, h_out),
        }
    }
}

/// The contact with the largest damaged opening `D δ_n` that is not broken; if none is damaged,
/// the one closest to its tensile limit (largest `δ_n / u_n`). Particle contacts only.
pub fn most_damaged_opening(model: &Model) -> Option<usize> {
    let mut best: Option<(usize, f64, bool)> = None;
    for (k, i) in model.interactions.iter().enumerate() {
        if i.kind != Kind::ParticleParticle {
            continue;
        }
        let Law::MohrCoulomb(l) = &i.law else {
            continue;
        };
        let h = &i.committed;
        let dn = h.rel[0];
        if h.damage >= 0.999 || dn <= 0.0 {
            continue;
        }
        let damaged = h.damage > 0.0;
        let score = if damaged { h.damage * dn } else { dn / l.un() };
        let better = match best {
            None => true,
            Some((_, s, d)) => (damaged && !d) || (damaged == d && score > s),
        };
        if better {
            best = Some((k, score, damaged));
        }
    }
    best.map(|(k, _, _)| k)
}

/// Contact-level dissipation of the step at `u` and its one-sided gradient (SPEC §5).
///
/// Only interactions that can dissipate and are damaged, damaging or slipping contribute; the
/// gradient of each is a forward difference of `ΔD_c` in its relative displacements, taken in
/// the direction the step is moving (or, at the start of the step, of increasing magnitude).
fn dissipation(model: &Model, h_out: &mut [f64]) -> f64 {
    h_out.fill(0.0);
    let mut total = 0.0;
    for inter in &model.interactions {
        let st = inter.response.status;
        let c = &inter.committed;
        let active = st.damaging
            || st.slipping
            || (inter.law.can_damage() && c.damage > 0.0 && c.damage < 1.0)
            || (inter.law.is_plastic() && c.slip != 0.0);
        if !active {
            continue;
        }
        let eqs = model.eqs(inter);
        let rel = inter.trial.rel;
        let dd = inter.step_dissipation(rel);
        total += dd;
        let scale = inter.law.scale();
        // Gradient point: a contact damaged in tension that the iterate has moved below its
        // envelope would give a zero (elastic) gradient and a singular constraint; its gradient
        // is taken on the envelope instead, where the exact solution of the step lies.
        let mut at = rel;
        let mut envelope = [false; 3];
        if let Law::MohrCoulomb(l) = &inter.law {
            let kappa = c.kappa_n.max(inter.trial.kappa_n);
            if kappa > l.un() && at[0] < kappa {
                at[0] = kappa;
                envelope[0] = true;
            }
        }
        let base = if envelope[0] {
            inter.step_dissipation(at)
        } else {
            dd
        };
        let mut grad = [0.0; 3];
        for k in 0..3 {
            if inter.kin.rows[k].iter().all(|&b| b == 0.0) {
                continue;
            }
            let moving = rel[k] - c.rel[k];
            let dir = if envelope[k] {
                1.0
            } else if moving.abs() > 1e-12 * scale[k] {
                moving.signum()
            } else if rel[k] != 0.0 {
                rel[k].signum()
            } else {
                1.0
            };
            let eps = 1e-7 * scale[k] * dir;
            let mut r2 = at;
            r2[k] += eps;
            grad[k] = (inter.step_dissipation(r2) - base) / eps;
        }
        for (j, &e) in eqs.iter().enumerate() {
            if e == FIXED {
                continue;
            }
            let v: f64 = (0..3).map(|k| grad[k] * inter.kin.rows[k][j]).sum();
            h_out[e] += v;
        }
    }
    total
}

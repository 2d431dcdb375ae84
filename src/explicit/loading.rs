//! Displacement loading of the explicit solver (SPEC §6): the loading plate(s) move along the
//! deflection gauge in prescribed increments, and the load is read from the reaction.
//!
//! The implicit solver loads the plate as a free body carrying `λ f̂` (SPEC §5). Here the
//! deflection gauge `δ = Σ w_e u_e` (each loading plate's `uy`, weight ±1/n for n plates) is
//! prescribed. One plate: its equation is held at `u_e = δ / w_e`. Two plates (four-point
//! bending, "two plates share one `f̂`, half each"): a spreader beam — the plates' mean
//! deflection is prescribed and their difference is free, so that the plates carry equal forces
//! as in the implicit model ([`super::Dynamics::loaded`] integrates that difference).
//! The load is the least-squares projection of the internal force less the dead load on the
//! gauge equations onto the load pattern, `P = Σ_e (f_int,e − f_dead,e) f̂_e / Σ_e f̂_e²`: at
//! equilibrium of the implicit problem `f_int = λ f̂ + f_dead` on those equations, so `P = λ`.
//!
//! Decision: the spreader instead of equal plate displacements (the first version). The
//! implicit solver's dynamic jump relaxes explicitly from its own state, where the two plates of
//! an asymmetrically cracked shear beam had moved by different amounts; forcing them to their
//! mean put twice the load on the beam at the first cycle (Bažant–Kazemi d = 40.64 mm, seed 1,
//! step 979: 11.1 kN against 5.8 kN) and the relaxation diverged.

use crate::error::ModelError;
use crate::model::Model;

/// The prescribed equations and the load read-out.
#[derive(Debug, Clone, PartialEq)]
pub struct Loading {
    /// `(equation, c_e)` with `u_e = δ c_e`, `c_e = w_e / Σ w²`.
    pub prescribed: Vec<(usize, f64)>,
    /// `(equation, f̂_e)` over the prescribed equations.
    fhat: Vec<(usize, f64)>,
    /// `Σ f̂_e²`.
    fhat2: f64,
    /// Dead load on the prescribed equations, aligned with `fhat`.
    dead: Vec<f64>,
    /// Two or more plates: `(equation, w_e)` of the spreader (the gauge's own weights); the
    /// gauge `Σ w_e u_e` is prescribed and the rest of the plates' motion is free.
    spreader: Option<Vec<(usize, f64)>>,
}

impl Loading {
    /// The loading of `model`: its deflection gauge must be non-empty and its load pattern
    /// `f̂` must vanish off the gauge's equations (it does for every built model: both are the
    /// loading plates' `uy`).
    pub fn from_model(model: &Model) -> Result<Loading, ModelError> {
        let mut terms: Vec<(usize, f64)> = Vec::new();
        for &(e, w) in &model.deflection.terms {
            match terms.iter_mut().find(|t| t.0 == e) {
                Some(t) => t.1 += w,
                None => terms.push((e, w)),
            }
        }
        terms.retain(|t| t.1 != 0.0);
        let w2: f64 = terms.iter().map(|t| t.1 * t.1).sum();
        if terms.is_empty() || !w2.is_normal() {
            return Err(ModelError::Invalid(
                "explicit solver: the model has no deflection gauge to prescribe".into(),
            ));
        }
        for (e, &f) in model.load.iter().enumerate() {
            if f != 0.0 && !terms.iter().any(|t| t.0 == e) {
                return Err(ModelError::Invalid(format!(
                    "explicit solver: the load pattern acts on equation {e}, which is not a \
                     deflection-gauge equation; it cannot be applied as a prescribed displacement"
                )));
            }
        }
        let fhat: Vec<(usize, f64)> = terms.iter().map(|&(e, _)| (e, model.load[e])).collect();
        let fhat2: f64 = fhat.iter().map(|t| t.1 * t.1).sum();
        if !fhat2.is_normal() {
            return Err(ModelError::Invalid(
                "explicit solver: the load pattern is zero on the deflection gauge".into(),
            ));
        }
        // the spreader needs equal shares: f̂ proportional to the gauge weights
        let spreader = if terms.len() > 1 {
            let ratio = fhat[0].1 / terms[0].1;
            let equal = terms
                .iter()
                .zip(&fhat)
                .all(|(&(_, w), &(_, f))| (f - ratio * w).abs() <= 1e-12 * f.abs().max(w.abs()));
            if !equal {
                return Err(ModelError::Invalid(
                    "explicit solver: the loading plates do not carry equal shares of the load \
                     pattern along the deflection gauge; a spreader cannot load them"
                        .into(),
                ));
            }
            Some(terms.clone())
        } else {
            None
        };
        let prescribed = terms.iter().map(|&(e, w)| (e, w / w2)).collect();
        let dead = terms
            .iter()
            .map(|&(e, _)| model.dead_load.get(e).copied().unwrap_or(0.0))
            .collect();
        Ok(Loading {
            prescribed,
            fhat,
            fhat2,
            dead,
            spreader,
        })
    }

    /// The spreader's `(equation, w_e)` when the gauge has two or more plates.
    pub fn spreader(&self) -> Option<&[(usize, f64)]> {
        self.spreader.as_deref()
    }

    /// The prescribed equations.
    pub fn equations(&self) -> Vec<usize> {
        self.prescribed.iter().map(|t| t.0).collect()
    }

    /// Move the plates of `u` to the deflection `delta`: one plate is set to `u_e = δ c_e`; the
    /// plates of a spreader are shifted together, `u_e += (δ − Σ w u) c_e`, keeping their
    /// difference.
    pub fn apply(&self, delta: f64, u: &mut [f64]) {
        match &self.spreader {
            None => {
                for &(e, c) in &self.prescribed {
                    u[e] = delta * c;
                }
            }
            Some(terms) => {
                let gauge: f64 = terms.iter().map(|&(e, w)| w * u[e]).sum();
                for &(e, c) in &self.prescribed {
                    u[e] += (delta - gauge) * c;
                }
            }
        }
    }

    /// The load `P = Σ (f_int,e − f_dead,e) f̂_e / Σ f̂_e²` over the prescribed equations (N).
    pub fn load(&self, f_int: &[f64]) -> f64 {
        self.fhat
            .iter()
            .zip(&self.dead)
            .map(|(&(e, f), d)| (f_int[e] - d) * f)
            .sum::<f64>()
            / self.fhat2
    }
}

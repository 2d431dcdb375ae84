//! Frictional platen tie: elastic across the platen face, Coulomb slip along it.
//!
//! The optional alternative to the bonded tie of SPEC §3.4 for the platens of the uniaxial tests
//! (`loading.platen_friction`). A testing machine's steel platen holds the end of a block against
//! lateral expansion only through friction; a tie bonded in shear confines the ends as a glued
//! platen would (session 16: the square Table 1 compression block spalled at its free sides while
//! its core between bonded platens stayed whole). With friction coefficient `μ_p`:
//!
//! * normal: `F_n = k_n δ_n` (the tie never fails; a particle pulled off the platen stays tied, as
//!   for the bonded tie — uniaxial tension needs that),
//! * shear: `F_s = k_s (δ_s − δ_s^p)` with `|F_s| ≤ μ_p max(0, −F_n)`; the slip `δ_s^p` is
//!   returned radially from its converged value, as the contact friction of Fig. 3 (SPEC §3.1, 6),
//! * friction work `½ (|F_s,0| + |F_s|) |Δδ_s^p|` over a step from the converged shear force
//!   `F_s,0` (the slide's work as the solver's energy audit books the work of the step, by the
//!   trapezoidal rule: `W − ΔE = ½ (F_s,0 + F_s) Δδ_s^p` exactly, whether the tie was sticking,
//!   sliding or pressed at the start).
//!
//! `μ_p = 0` is a lubricated (frictionless) platen: the tie carries no shear at all.

use super::{with_state, History, Rel, Response, Status};

/// Shear stiffness of a slipping (or frictionless) tie in the iteration matrix, as a fraction of
/// `k_s` (the matrix only; the forces follow the law). As the bond plateau's
/// [`super::elastoplastic::PLATEAU_MATRIX_FRACTION`]: near the zero tangent of a slipping tie, and
/// non-zero so that a block on frictionless platens keeps a regular matrix.
pub const SLIP_MATRIX_FRACTION: f64 = 1e-3;

/// Tie with elastic normal `k[0]`, Coulomb-limited shear `k[1]` and friction coefficient `mu`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatenFriction {
    /// Stiffnesses `[k_n, k_s, 0]` (N/mm).
    pub k: [f64; 3],
    /// Platen friction coefficient μ_p (≥ 0).
    pub mu: f64,
}

impl PlatenFriction {
    /// Shear capacity `μ_p max(0, −F_n)` at normal force `f_n` (N).
    pub fn capacity(&self, f_n: f64) -> f64 {
        self.mu * (-f_n).max(0.0)
    }

    /// Response at `rel` from the converged history `h` (radial return of the shear slip).
    pub fn respond(&self, h: &History, rel: Rel) -> (Response, History) {
        let [kn, ks, _] = self.k;
        let f_n = kn * rel[0];
        let cap = self.capacity(f_n);
        let trial = ks * (rel[1] - h.slip);
        let slip = if trial.abs() > cap {
            rel[1] - trial.signum() * cap / ks
        } else {
            h.slip
        };
        let f_s = ks * (rel[1] - slip);
        let force = [f_n, f_s, 0.0];
        let elastic_s = rel[1] - slip;
        let stored = 0.5 * kn * rel[0] * rel[0] + 0.5 * ks * elastic_s * elastic_s;
        // the friction work of the step (module documentation); a slip that moves no force
        // (frictionless, or a tie in tension that carried no shear) dissipates nothing: the shear
        // is then a zero spring, not an event of the path
        let work = 0.5 * (h.force[1].abs() + f_s.abs()) * (slip - h.slip).abs();
        let slipping = work > 0.0;
        let sliding =
            self.mu == 0.0 || slip != h.slip || (cap > 0.0 && f_s.abs() >= cap * (1.0 - 1e-9));
        let secant_s = if sliding {
            SLIP_MATRIX_FRACTION * ks
        } else {
            ks
        };
        let new = History {
            slip,
            dissipated_friction: h.dissipated_friction + work,
            ..*h
        };
        let r = Response {
            force,
            secant: [kn, secant_s, 0.0],
            stored,
            status: Status {
                damaging: false,
                slipping,
                open: rel[0] > 0.0,
            },
        };
        (r, with_state(new, rel, force))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn tie(mu: f64) -> PlatenFriction {
        PlatenFriction {
            k: [1.0e5, 4.0e4, 0.0],
            mu,
        }
    }

    /// Under compression a small shear sticks: the tie is the bonded one.
    #[test]
    fn sticks_below_the_coulomb_limit() {
        let law = tie(0.5);
        let (r, h) = law.respond(&History::default(), [-1e-3, 1e-3, 0.0]);
        // F_n = −100 N, capacity 50 N, F_s = 40 N < 50 N
        assert_relative_eq!(r.force[0], -100.0, max_relative = 1e-12);
        assert_relative_eq!(r.force[1], 40.0, max_relative = 1e-12);
        assert_eq!(h.slip, 0.0);
        assert_eq!(r.secant, [1.0e5, 4.0e4, 0.0]);
        assert!(!r.status.slipping);
    }

    /// Past the limit the shear force is μ_p |F_n|, the slip is kept on unloading and reversed
    /// past the limit; the friction work of one step balances the step's trapezoidal work
    /// exactly (W − ΔE = ½ (F_s,0 + F_s) Δδ_s^p), and over many small steps it tends to the
    /// path's work μ_p |F_n| δ_s^p.
    #[test]
    fn slides_at_mu_n_and_balances_energy() {
        let law = tie(0.5);
        let dn = -1e-3; // F_n = −100 N, capacity 50 N, elastic shear limit 1.25e-3 mm
        let (_, pressed) = law.respond(&History::default(), [dn, 0.0, 0.0]);
        let (r, h) = law.respond(&pressed, [dn, 5e-3, 0.0]);
        assert_relative_eq!(r.force[1], 50.0, max_relative = 1e-12);
        assert_relative_eq!(h.slip, 5e-3 - 1.25e-3, max_relative = 1e-12);
        assert!(r.status.slipping);
        assert_relative_eq!(
            r.secant[1],
            SLIP_MATRIX_FRACTION * 4.0e4,
            max_relative = 1e-12
        );
        // one step: W = ½ (0 + 50) · 5e-3, ΔE = ½ · 50² / k_s
        let w_step = 0.5 * 50.0 * 5e-3;
        let de = 0.5 * 50.0 * 50.0 / 4.0e4;
        assert_relative_eq!(w_step, de + h.dissipated_friction, max_relative = 1e-12);
        // 1,000 steps along the same shear: the path's work ½·50·1.25e-3 + 50·3.75e-3
        let mut hk = pressed;
        for k in 1..=1000 {
            hk = law.respond(&hk, [dn, 5e-3 * k as f64 / 1000.0, 0.0]).1;
        }
        assert_relative_eq!(hk.dissipated_friction, 50.0 * 3.75e-3, max_relative = 2e-3);
        // unloading by 1e-3 mm: elastic, the slip stays
        let (r2, h2) = law.respond(&h, [dn, 4e-3, 0.0]);
        assert_relative_eq!(r2.force[1], 50.0 - 40.0, max_relative = 1e-12);
        assert_eq!(h2.slip, h.slip);
        assert!(!r2.status.slipping);
        // reversed past the limit: −μ_p |F_n|
        let (r3, _) = law.respond(&h, [dn, -5e-3, 0.0]);
        assert_relative_eq!(r3.force[1], -50.0, max_relative = 1e-12);
    }

    /// A lubricated platen (μ_p = 0) and a tie in tension carry no shear; the normal stays tied.
    #[test]
    fn frictionless_and_tension_carry_no_shear() {
        let (r, h) = tie(0.0).respond(&History::default(), [-1e-3, 2e-3, 0.0]);
        assert_eq!(r.force[1], 0.0);
        assert_relative_eq!(h.slip, 2e-3, max_relative = 1e-12);
        assert_eq!(h.dissipated_friction, 0.0);
        assert!(
            !r.status.slipping,
            "a frictionless slide is no event of the path"
        );
        assert_relative_eq!(
            r.secant[1],
            SLIP_MATRIX_FRACTION * 4.0e4,
            max_relative = 1e-12
        );
        let (r, _) = tie(0.5).respond(&History::default(), [1e-3, 2e-3, 0.0]);
        assert_relative_eq!(r.force[0], 100.0, max_relative = 1e-12);
        assert_eq!(r.force[1], 0.0);
        assert!(r.status.open);
    }

    /// At rest (δ = 0) a frictional tie sticks (the iteration matrix starts bonded); a frictionless
    /// one does not.
    #[test]
    fn iteration_matrix_at_rest() {
        let (r, _) = tie(0.3).respond(&History::default(), [0.0; 3]);
        assert_eq!(r.secant[1], 4.0e4);
        let (r, _) = tie(0.0).respond(&History::default(), [0.0; 3]);
        assert_relative_eq!(r.secant[1], 40.0, max_relative = 1e-12);
    }
}

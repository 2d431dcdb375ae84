//! Elastic–perfectly plastic axial spring with elastic transverse and rotational springs.
//!
//! Used for the bar–bar joint (axial yield plateau at `N_y = f_y A_s` in tension and compression,
//! plastic elongation kept; SPEC §3.2) and for the bar–particle interface (linear bond up to the
//! CEB-FIP plateau `F_a,max = τ_max π φ n ℓ_trib`; SPEC §3.3).

use super::{with_state, History, Rel, Response, Status};

/// Axial stiffness of a joint on its plateau in the iteration matrix, as a fraction of `k_a`
/// (the matrix only; forces follow the law).
pub const PLATEAU_MATRIX_FRACTION: f64 = 1e-3;

/// Component 0 elastic–perfectly plastic with cap `f_max`; components 1, 2 elastic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElastoPlastic {
    /// Stiffnesses `[k_a, k_t, k_θ]`.
    pub k: [f64; 3],
    /// Plateau force of the axial component (N): `f_y A_s` or `F_a,max`.
    pub f_max: f64,
}

impl ElastoPlastic {
    /// Radial return of the axial component from the converged plastic slip.
    pub fn respond(&self, h: &History, rel: Rel) -> (Response, History) {
        let ka = self.k[0];
        let trial = ka * (rel[0] - h.slip);
        let slip = if trial.abs() > self.f_max {
            rel[0] - trial.signum() * self.f_max / ka
        } else {
            h.slip
        };
        let fa = ka * (rel[0] - slip);
        let force = [fa, self.k[1] * rel[1], self.k[2] * rel[2]];
        let elastic_axial = rel[0] - slip;
        let stored = 0.5 * ka * elastic_axial * elastic_axial
            + 0.5 * self.k[1] * rel[1] * rel[1]
            + 0.5 * self.k[2] * rel[2] * rel[2];
        let flowing = slip != h.slip;
        // On the plateau the iteration matrix takes a small fraction of k_a, close to the zero
        // tangent of a flowing joint: with k_a (or the secant |F|/|δ|, ≈ k_a while the plastic
        // elongation is small) the secant iteration stalls in the mode of the flowing joint —
        // AE8 crept at 5e-5 mm per step, 10–15 iterations each, once a joint yielded. Off the
        // plateau (elastic, or unloading from it) k_a.
        let on_plateau = slip != 0.0 && fa.abs() >= self.f_max * (1.0 - 1e-9);
        let secant_a = if on_plateau {
            PLATEAU_MATRIX_FRACTION * ka
        } else {
            ka
        };
        let new = History {
            slip,
            dissipated_plastic: h.dissipated_plastic + self.f_max * (slip - h.slip).abs(),
            ..*h
        };
        let r = Response {
            force,
            secant: [secant_a, self.k[1], self.k[2]],
            stored,
            status: Status {
                damaging: false,
                slipping: flowing,
                open: false,
            },
        };
        (r, with_state(new, rel, force))
    }

    /// Whether the axial component has yielded at some time.
    pub fn yielded(h: &History) -> bool {
        h.slip != 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Steel joint of 2Φ8, f_y = 441 MPa, 5 mm segments: plateau f_y A_s, plastic elongation
    /// kept on unloading, compression plateau −N_y.
    #[test]
    fn steel_joint_plateau_and_plastic_elongation() {
        let a_s = 2.0 * std::f64::consts::PI * 16.0;
        let ny = 441.0 * a_s;
        let ka = 200_000.0 * a_s / 5.0;
        let law = ElastoPlastic {
            k: [ka, 1.0, 1.0],
            f_max: ny,
        };
        let uy = ny / ka;
        let (r, h) = law.respond(&History::default(), [3.0 * uy, 0.0, 0.0]);
        assert_relative_eq!(r.force[0], ny, max_relative = 1e-12);
        assert_relative_eq!(h.slip, 2.0 * uy, max_relative = 1e-12);
        assert_relative_eq!(h.dissipated_plastic, ny * 2.0 * uy, max_relative = 1e-12);
        let (r, _) = law.respond(&h, [2.0 * uy, 0.0, 0.0]);
        assert_relative_eq!(r.force[0], 0.0, epsilon = 1e-9 * ny);
        let (r, _) = law.respond(&h, [-5.0 * uy, 0.0, 0.0]);
        assert_relative_eq!(r.force[0], -ny, max_relative = 1e-12);
    }

    /// Bond plateau F_a,max = 2.5 √f_ck π φ n ℓ_trib.
    #[test]
    fn bond_plateau() {
        let f_max = 2.5 * 91.2f64.sqrt() * std::f64::consts::PI * 8.0 * 2.0 * 4.0;
        let law = ElastoPlastic {
            k: [4.0e3, 4.0e6, 1.0e7],
            f_max,
        };
        let (r, _) = law.respond(&History::default(), [10.0, 0.0, 0.0]);
        assert_relative_eq!(r.force[0], f_max, max_relative = 1e-12);
        let (r, _) = law.respond(&History::default(), [-10.0, 0.0, 0.0]);
        assert_relative_eq!(r.force[0], -f_max, max_relative = 1e-12);
    }

    #[test]
    fn iteration_matrix_softens_on_the_plateau_only() {
        let law = ElastoPlastic {
            k: [1000.0, 10.0, 1.0],
            f_max: 2.0,
        };
        // elastic: k_a
        let (r, h) = law.respond(&History::default(), [0.001, 0.0, 0.0]);
        assert_eq!(r.secant[0], 1000.0);
        // flowing at δ = 0.01
        let (r, h) = law.respond(&h, [0.01, 0.0, 0.0]);
        assert_relative_eq!(
            r.secant[0],
            PLATEAU_MATRIX_FRACTION * 1000.0,
            max_relative = 1e-12
        );
        // still on the plateau at the converged state (evaluated from its own history)
        let (r, h2) = law.respond(&h, [0.01, 0.0, 0.0]);
        assert_relative_eq!(
            r.secant[0],
            PLATEAU_MATRIX_FRACTION * 1000.0,
            max_relative = 1e-12
        );
        // unloading from the plateau: elastic again
        let (r, _) = law.respond(&h2, [0.009, 0.0, 0.0]);
        assert_eq!(r.secant[0], 1000.0);
        assert_relative_eq!(r.force[0], 2.0 - 1000.0 * 0.001, max_relative = 1e-12);
    }
}

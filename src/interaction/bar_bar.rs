//! Bar–bar joint kinematics (paper Eqs. 10–13, SPEC §3.2).

use super::Kinematics;

/// Joint between consecutive segments A and B at their common node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// Joint axis: normalised mean of the two segment axes (Eq. 12, normalised).
    pub a: [f64; 2],
    /// Lever arms from each centre to the node (half-lengths; the paper's L_A, L_B).
    pub l_a: f64,
    pub l_b: f64,
}

impl Joint {
    /// Joint of segments with axes `axis_a`, `axis_b` and half-lengths `l_a`, `l_b`.
    pub fn new(axis_a: [f64; 2], l_a: f64, axis_b: [f64; 2], l_b: f64) -> Self {
        let m = [axis_a[0] + axis_b[0], axis_a[1] + axis_b[1]];
        let len = m[0].hypot(m[1]);
        Joint {
            a: [m[0] / len, m[1] / len],
            l_a,
            l_b,
        }
    }

    /// Joint length L = ℓ_A + ℓ_B (Eq. 13).
    pub fn length(&self) -> f64 {
        self.l_a + self.l_b
    }

    /// `B_a = [−a, 0, a, 0]`, `B_t = [−t, −ℓ_A, t, −ℓ_B]`, `B_θ = [0, 0, −1, 0, 0, 1]`.
    pub fn kinematics(&self) -> Kinematics {
        let [ax, ay] = self.a;
        let [tx, ty] = [-ay, ax];
        Kinematics {
            rows: [
                [-ax, -ay, 0.0, ax, ay, 0.0],
                [-tx, -ty, -self.l_a, tx, ty, -self.l_b],
                [0.0, 0.0, -1.0, 0.0, 0.0, 1.0],
            ],
        }
    }

    /// Joint stiffnesses `k_a = E A/L`, `k_t = 12 E I/L³`, `k_θ = E I/L` (Eq. 13).
    pub fn stiffness(&self, e: f64, area: f64, inertia: f64) -> [f64; 3] {
        let l = self.length();
        [
            e * area / l,
            12.0 * e * inertia / l.powi(3),
            e * inertia / l,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interaction::testing::check_rigid_and_symmetric;
    use crate::interaction::Matrix6;

    #[test]
    fn symmetric_and_rigid_body_modes() {
        let ang = 0.3f64;
        let axis = [ang.cos(), ang.sin()];
        let j = Joint::new(axis, 2.5, axis, 2.5);
        let xa = [1.0, 1.0];
        let xb = [1.0 + 5.0 * axis[0], 1.0 + 5.0 * axis[1]];
        check_rigid_and_symmetric(&j.kinematics(), [4e6, 3e4, 2e5], xa, xb);
    }

    /// Horizontal joint: the matrix is the printed Eq. 10.
    #[test]
    fn equals_printed_eq10() {
        let j = Joint::new([1.0, 0.0], 2.5, [1.0, 0.0], 2.5);
        let (ka, kt, kq) = (4.0e6, 3.0e4, 2.0e5);
        let (la, lb) = (j.l_a, j.l_b);
        let m = j.kinematics().stiffness(&[ka, kt, kq]);
        #[rustfmt::skip]
        let eq10 = Matrix6::from_row_slice(&[
            ka, 0.0, 0.0, -ka, 0.0, 0.0,
            0.0, kt, la * kt, 0.0, -kt, lb * kt,
            0.0, la * kt, la * la * kt + kq, 0.0, -la * kt, la * lb * kt - kq,
            -ka, 0.0, 0.0, ka, 0.0, 0.0,
            0.0, -kt, -la * kt, 0.0, kt, -lb * kt,
            0.0, lb * kt, la * lb * kt - kq, 0.0, -lb * kt, lb * lb * kt + kq,
        ]);
        assert!((m - eq10).abs().max() < 1e-9 * ka);
    }

    /// With equal arms the transverse/rotation block is the Euler–Bernoulli element between the
    /// two centres: EI/L³ [12, 6L, −12, 6L; 6L, 4L², −6L, 2L²; …] (mechanics.md §2).
    #[test]
    fn equals_euler_bernoulli_element() {
        let j = Joint::new([1.0, 0.0], 2.5, [1.0, 0.0], 2.5);
        let (e, area, inertia) = (200_000.0, 100.0, 800.0);
        let l = j.length();
        let m = j.kinematics().stiffness(&j.stiffness(e, area, inertia));
        let c = e * inertia / l.powi(3);
        let idx = [1, 2, 4, 5];
        #[rustfmt::skip]
        let eb = [
            12.0, 6.0 * l, -12.0, 6.0 * l,
            6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l,
            -12.0, -6.0 * l, 12.0, -6.0 * l,
            6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l,
        ];
        for (r, &i) in idx.iter().enumerate() {
            for (s, &k) in idx.iter().enumerate() {
                approx::assert_relative_eq!(m[(i, k)], c * eb[4 * r + s], max_relative = 1e-12);
            }
        }
    }
}

//! Bar–particle interface kinematics (paper Eqs. 16–18 with the two typos of Eq. 16 corrected,
//! SPEC §3.3).

use super::Kinematics;

/// Geometry of the interface between bar segment A and particle B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interface {
    /// Unit axis of the segment.
    pub a: [f64; 2],
    /// Signed distance along the axis from the segment centre to the foot of the perpendicular
    /// from the particle centre, `d_A = (x_B − x_A)·a`.
    pub d_a: f64,
    /// Signed offset of the particle centre from the axis, `d_B = (x_B − x_A)·t`.
    pub d_b: f64,
}

impl Interface {
    /// Interface of the segment centred at `xa` with unit axis `a` and the particle at `xb`.
    pub fn new(xa: [f64; 2], a: [f64; 2], xb: [f64; 2]) -> Self {
        let t = [-a[1], a[0]];
        let r = [xb[0] - xa[0], xb[1] - xa[1]];
        Interface {
            a,
            d_a: r[0] * a[0] + r[1] * a[1],
            d_b: r[0] * t[0] + r[1] * t[1],
        }
    }

    /// `B_a = [−a, 0, a, d_B]`, `B_t = [−t, −d_A, t, 0]`, `B_θ = [0, 0, −1, 0, 0, 1]`.
    pub fn kinematics(&self) -> Kinematics {
        let [ax, ay] = self.a;
        let [tx, ty] = [-ay, ax];
        Kinematics {
            rows: [
                [-ax, -ay, 0.0, ax, ay, self.d_b],
                [-tx, -ty, -self.d_a, tx, ty, 0.0],
                [0.0, 0.0, -1.0, 0.0, 0.0, 1.0],
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interaction::testing::check_rigid_and_symmetric;
    use crate::interaction::Matrix6;

    #[test]
    fn symmetric_and_rigid_body_modes() {
        let ang = -0.4f64;
        let a = [ang.cos(), ang.sin()];
        let (xa, xb) = ([3.0, 1.0], [4.2, 2.9]);
        let i = Interface::new(xa, a, xb);
        check_rigid_and_symmetric(&i.kinematics(), [4e3, 4e6, 1e7], xa, xb);
    }

    /// The corrected Eq. 16 (mechanics.md §3.3); against the printed one (arms of opposite sign),
    /// entry (3,5) is `+d_A k_t` and (6,6) is `d_B² k_a + k_θ`.
    #[test]
    fn equals_corrected_eq16() {
        let i = Interface::new([0.0, 0.0], [1.0, 0.0], [1.3, 0.7]);
        let (ka, kt, kq) = (4.0e3, 4.0e6, 1.0e7);
        let (da, db) = (i.d_a, i.d_b);
        let m = i.kinematics().stiffness(&[ka, kt, kq]);
        #[rustfmt::skip]
        let eq16 = Matrix6::from_row_slice(&[
            ka, 0.0, 0.0, -ka, 0.0, -db * ka,
            0.0, kt, da * kt, 0.0, -kt, 0.0,
            0.0, da * kt, da * da * kt + kq, 0.0, -da * kt, -kq,
            -ka, 0.0, 0.0, ka, 0.0, db * ka,
            0.0, -kt, -da * kt, 0.0, kt, 0.0,
            -db * ka, 0.0, -kq, db * ka, 0.0, db * db * ka + kq,
        ]);
        assert!((m - eq16).abs().max() < 1e-9 * kt);
        // Printed Eq. 16 uses arms of opposite sign (d_A^p = −d_A): in its convention the
        // corrected entry (3,5) is +d_A^p k_t, where the paper printed −d_A^p k_t (the typo).
        let da_paper = -da;
        approx::assert_relative_eq!(m[(2, 4)], da_paper * kt, max_relative = 1e-12);
        approx::assert_relative_eq!(m[(2, 4)], m[(4, 2)], max_relative = 1e-12);
        approx::assert_relative_eq!(m[(5, 5)], db * db * ka + kq, max_relative = 1e-12);
    }
}

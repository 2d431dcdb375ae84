//! Particle–particle contact kinematics (paper Eq. 3, SPEC §3.1).

use super::Kinematics;

/// Geometry of a contact between discs A and B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscPair {
    /// Unit normal from A to B.
    pub n: [f64; 2],
    /// Centre distance L.
    pub l: f64,
    /// Lever arms from each centre to the contact point, `d_A = R_A + g/2`, `d_B = R_B + g/2`.
    pub d_a: f64,
    pub d_b: f64,
}

impl DiscPair {
    /// Contact point on the line of centres at the middle of the gap `g = L − R_A − R_B`.
    pub fn new(xa: [f64; 2], ra: f64, xb: [f64; 2], rb: f64) -> Self {
        let (dx, dy) = (xb[0] - xa[0], xb[1] - xa[1]);
        let l = dx.hypot(dy);
        let g = l - ra - rb;
        DiscPair {
            n: [dx / l, dy / l],
            l,
            d_a: ra + 0.5 * g,
            d_b: rb + 0.5 * g,
        }
    }

    /// `B_n = [−n_x, −n_y, 0, n_x, n_y, 0]`, `B_s = [n_y, −n_x, −d_A, −n_y, n_x, −d_B]`.
    pub fn kinematics(&self) -> Kinematics {
        let [nx, ny] = self.n;
        Kinematics {
            rows: [
                [-nx, -ny, 0.0, nx, ny, 0.0],
                [ny, -nx, -self.d_a, -ny, nx, -self.d_b],
                [0.0; 6],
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
        let (xa, xb) = ([1.0, 2.0], [4.1, 5.3]);
        let pair = DiscPair::new(xa, 2.0, xb, 2.5);
        check_rigid_and_symmetric(&pair.kinematics(), [3.0e5, 1.1e5, 0.0], xa, xb);
    }

    /// In the local frame (x' = n) the matrix equals Eq. 3 (mechanics.md §1.2).
    #[test]
    fn equals_eq3_in_the_local_frame() {
        let pair = DiscPair::new([0.0, 0.0], 2.0, [4.2, 0.0], 2.1);
        let (kn, ks) = (7.0e5, 2.5e5);
        let (da, db) = (pair.d_a, pair.d_b);
        let m = pair.kinematics().stiffness(&[kn, ks, 0.0]);
        #[rustfmt::skip]
        let eq3 = Matrix6::from_row_slice(&[
            kn, 0.0, 0.0, -kn, 0.0, 0.0,
            0.0, ks, da * ks, 0.0, -ks, db * ks,
            0.0, da * ks, da * da * ks, 0.0, -da * ks, da * db * ks,
            -kn, 0.0, 0.0, kn, 0.0, 0.0,
            0.0, -ks, -da * ks, 0.0, ks, -db * ks,
            0.0, db * ks, da * db * ks, 0.0, -db * ks, db * db * ks,
        ]);
        assert!((m - eq3).abs().max() < 1e-9 * kn);
        approx::assert_relative_eq!(da + db, pair.l, max_relative = 1e-15);
    }

    /// Global components of mechanics.md §1.3 for an inclined contact.
    #[test]
    fn global_components() {
        let a = 0.7f64;
        let pair = DiscPair::new([0.0, 0.0], 2.0, [4.0 * a.cos(), 4.0 * a.sin()], 2.0);
        let (kn, ks) = (5.0, 2.0);
        let (n1, n2) = (a.cos(), a.sin());
        let m = pair.kinematics().stiffness(&[kn, ks, 0.0]);
        approx::assert_relative_eq!(m[(0, 0)], kn * n1 * n1 + ks * n2 * n2, epsilon = 1e-12);
        approx::assert_relative_eq!(m[(0, 1)], (kn - ks) * n1 * n2, epsilon = 1e-12);
        approx::assert_relative_eq!(m[(0, 2)], -ks * pair.d_a * n2, epsilon = 1e-12);
        approx::assert_relative_eq!(m[(1, 2)], ks * pair.d_a * n1, epsilon = 1e-12);
        approx::assert_relative_eq!(m[(2, 5)], ks * pair.d_a * pair.d_b, epsilon = 1e-12);
    }
}

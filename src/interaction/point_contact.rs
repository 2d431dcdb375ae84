//! General point contact between two rigid bodies: relative displacement at a contact point `c`
//! in a frame `(n, s)`. Used for plate–particle ties (SPEC §3.4: the plate stands in for a mirror
//! particle; the contact point is on the plate face).

use super::Kinematics;

/// `B_n = [−n, −(ẑ×r_A)·n, n, (ẑ×r_B)·n]`, `B_s` likewise with `s = ẑ × n`, where
/// `r_A = c − x_A`, `r_B = c − x_B`; the relative displacement is body B's point minus body A's.
pub fn kinematics(xa: [f64; 2], xb: [f64; 2], c: [f64; 2], n: [f64; 2]) -> Kinematics {
    let s = [-n[1], n[0]];
    let perp = |x: [f64; 2]| [-(c[1] - x[1]), c[0] - x[0]];
    let (pa, pb) = (perp(xa), perp(xb));
    let dot = |p: [f64; 2], v: [f64; 2]| p[0] * v[0] + p[1] * v[1];
    Kinematics {
        rows: [
            [-n[0], -n[1], -dot(pa, n), n[0], n[1], dot(pb, n)],
            [-s[0], -s[1], -dot(pa, s), s[0], s[1], dot(pb, s)],
            [0.0; 6],
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interaction::particle_particle::DiscPair;
    use crate::interaction::testing::check_rigid_and_symmetric;

    #[test]
    fn symmetric_and_rigid_body_modes() {
        let (xa, xb) = ([100.0, 105.0], [97.0, 97.5]);
        let kin = kinematics(xa, xb, [97.0, 100.0], [0.0, -1.0]);
        check_rigid_and_symmetric(&kin, [5e5, 2e5, 0.0], xa, xb);
    }

    /// On the line of centres it reduces to Eq. 3.
    #[test]
    fn reduces_to_particle_particle() {
        let (xa, xb) = ([0.0, 0.0], [3.0, 4.0]);
        let pair = DiscPair::new(xa, 2.0, xb, 2.6);
        let c = [pair.n[0] * pair.d_a, pair.n[1] * pair.d_a];
        let k1 = kinematics(xa, xb, c, pair.n);
        let k2 = pair.kinematics();
        for r in 0..2 {
            for j in 0..6 {
                approx::assert_abs_diff_eq!(k1.rows[r][j], k2.rows[r][j], epsilon = 1e-12);
            }
        }
    }
}

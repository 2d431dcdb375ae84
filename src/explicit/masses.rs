//! Density scaling (paper Eq. 8, SPEC §6): fictitious masses `m = 0.25 k_t` and inertias
//! `I = f_rot · 0.25 k_θ` per body, from the current secant stiffnesses of its interactions, for
//! the centred-difference scheme with the fictitious time step Δt = 1.
//!
//! Each interaction adds to each of its two bodies a translational stiffness `k_t` and a
//! rotational stiffness `k_θ`, computed from its kinematic rows `B_i` and its secant stiffnesses
//! `k_i` (the element matrix is `K = Σ_i k_i B_iᵀ B_i`). With `p` the body's own columns and `q`
//! the partner's:
//!
//! * translation, every kind: `k_t = 2 Σ_i k_i (B_i[p_x]² + B_i[p_y]²)`, twice the trace of the
//!   body's own translational block. For a particle contact this is `2(k_n + k_s)` (Eq. 4), for a
//!   bar joint `2(k_a + k_t)` (Eq. 14), for a bar–particle interface `2(k_a + k_t)` (Eq. 17), at
//!   any orientation.
//! * rotation, particle contacts and plate ties: `k_θ = Σ_i k_i (B_i[p_θ]² + |B_i[p_θ] B_i[q_θ]|)`,
//!   the diagonal plus the rotational coupling: `k_s d_p (d_p + d_q)` (Eq. 5).
//! * rotation, bar joints: `k_θ = 2(k_θ,joint + L² k_t,joint)` with the joint length
//!   `L = ℓ_A + ℓ_B` (Eq. 15, read with `L` of Eq. 13). Reading `L` as the lever arm ℓ (which
//!   would make it twice the diagonal) is not stable: on a 10-segment bar cantilever the largest
//!   eigenvalue of `M⁻¹K` is 4.7 (> 4) with it and 3.4 with the joint length, because the
//!   rotation–translation coupling of a joint is strong.
//! * rotation, bar–particle interfaces: `k_θ = 2 Σ_i k_i B_i[p_θ]²`, twice the diagonal:
//!   `2(k_θ + k_a d_B²)` for the particle and `2(k_θ + k_t d_A²)` for the bar (Eq. 18).
//!
//! The stiffnesses are the laws' current secants, each at least `floor` times its elastic value
//! (see [`MassScaling::stiffness_floor`]: a crack that closes brings its elastic stiffness back
//! at once, and a body whose contacts all broke must not become massless).

use crate::interaction::{Interaction, Kind, Kinematics};
use crate::model::{Model, FIXED};

/// How the masses are scaled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassScaling {
    /// Factor on both masses and inertias (1 = Eq. 8 verbatim).
    pub mass_factor: f64,
    /// Extra factor on the rotational inertias, `I = f_rot · 0.25 k_θ` (SPEC §6: 1.2). With 1
    /// the uniform-rotation mode of any particle assembly has `λ(M⁻¹K) = 4` exactly, the
    /// stability limit of centred differences at Δt = 1 (mechanics.md §5.3).
    pub rotational_factor: f64,
    /// Every secant stiffness enters the masses as at least this fraction of its elastic value.
    pub stiffness_floor: f64,
}

impl Default for MassScaling {
    fn default() -> Self {
        MassScaling {
            mass_factor: 1.0,
            rotational_factor: 1.2,
            stiffness_floor: 0.1,
        }
    }
}

/// `[k_t, k_θ]` that one interaction with rows `kin` and stiffnesses `k` adds to its body A
/// (index 0) and body B (index 1), by the rules of the module documentation.
pub fn contribution(kind: Kind, kin: &Kinematics, k: &[f64; 3]) -> [[f64; 2]; 2] {
    let rows = &kin.rows;
    let mut out = [[0.0; 2]; 2];
    for (side, (p, q)) in [(0usize, 3usize), (3, 0)].into_iter().enumerate() {
        let mut kt = 0.0;
        let mut diag = 0.0;
        let mut coupled = 0.0;
        for (ki, b) in k.iter().zip(rows) {
            kt += ki * (b[p] * b[p] + b[p + 1] * b[p + 1]);
            diag += ki * b[p + 2] * b[p + 2];
            coupled += ki * (b[p + 2] * b[q + 2]).abs();
        }
        let k_theta = match kind {
            // Eq. 5
            Kind::ParticleParticle | Kind::PlateTie => diag + coupled,
            // Eq. 15 with the joint length L = ℓ_A + ℓ_B
            Kind::BarBar => {
                let l = rows[1][2].abs() + rows[1][5].abs();
                2.0 * (k[2] + l * l * k[1])
            }
            // Eq. 18
            Kind::BarParticle => 2.0 * diag,
        };
        out[side] = [2.0 * kt, k_theta];
    }
    out
}

/// Stiffnesses entering the masses of one interaction: its current secant, at least `floor`
/// times the elastic value per component; the elastic stiffness itself for a plastic law (bar
/// joint, bond interface, frictional platen tie: [`crate::law::Law::is_plastic`]).
///
/// Decision: plastic flow does not soften a joint or a bond — it unloads with its full elastic
/// stiffness at the next reversal, which in a relaxation comes within a few cycles. Masses from
/// the small plateau secant of the iteration matrix (1e-3 k_a, raised to the floor 0.1 k_a) made
/// the bar bodies ten times too light for that stiffness: the relaxations of the K = 5 beams,
/// whose stiff bonds reach their plateau early, kept chattering at an unbalanced-force ratio of
/// 0.2–0.3 for 100,000 cycles (AE8 and AE10 with K = 5, seed 2: the dynamic jump failed).
pub fn mass_stiffness(i: &Interaction, floor: f64) -> [f64; 3] {
    let e = i.law.elastic_stiffness();
    if i.law.is_plastic() {
        return e;
    }
    let s = i.response.secant;
    [0, 1, 2].map(|c| s[c].max(floor * e[c]))
}

/// `[k_t, k_θ]` per body (Eqs. 4–5, 14–15, 17–18) from the current secant stiffnesses.
pub fn body_stiffness(model: &Model, floor: f64) -> Vec<[f64; 2]> {
    let mut k = vec![[0.0; 2]; model.bodies.len()];
    for i in &model.interactions {
        let c = contribution(i.kind, &i.kin, &mass_stiffness(i, floor));
        for (body, add) in [(i.a, c[0]), (i.b, c[1])] {
            k[body][0] += add[0];
            k[body][1] += add[1];
        }
    }
    k
}

/// Fictitious mass of every equation (Eq. 8 with the factors of `s`) into `mass`.
pub fn dof_masses(model: &Model, s: &MassScaling, mass: &mut [f64]) {
    let k = body_stiffness(model, s.stiffness_floor);
    for (b, eq) in model.dofs.eq.iter().enumerate() {
        for (dof, &e) in eq.iter().enumerate() {
            if e == FIXED {
                continue;
            }
            mass[e] = if dof == 2 {
                s.mass_factor * s.rotational_factor * 0.25 * k[b][1]
            } else {
                s.mass_factor * 0.25 * k[b][0]
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interaction::{
        bar_bar::Joint, bar_particle::Interface, particle_particle::DiscPair, point_contact,
    };
    use crate::law::Law;
    use approx::assert_relative_eq;

    /// An inclined contact of unequal discs: Eq. 4 `2(k_n + k_s)` and Eq. 5
    /// `k_s d_p (d_p + d_q)` for each disc, whatever the orientation.
    #[test]
    fn particle_contact_gives_eqs_4_and_5() {
        let (kn, ks) = (4.3e6, 1.6e6);
        for ang in [0.0f64, 0.4, 1.1, 2.9] {
            let xb = [4.6 * ang.cos(), 4.6 * ang.sin()];
            let pair = DiscPair::new([0.0, 0.0], 2.0, xb, 2.5);
            let c = contribution(Kind::ParticleParticle, &pair.kinematics(), &[kn, ks, 0.0]);
            let (da, db) = (pair.d_a, pair.d_b);
            assert_relative_eq!(c[0][0], 2.0 * (kn + ks), max_relative = 1e-14);
            assert_relative_eq!(c[1][0], 2.0 * (kn + ks), max_relative = 1e-14);
            assert_relative_eq!(c[0][1], ks * da * (da + db), max_relative = 1e-14);
            assert_relative_eq!(c[1][1], ks * db * (db + da), max_relative = 1e-14);
        }
    }

    /// Bar joint: Eq. 14 `2(k_a + k_t)` and Eq. 15 `2(k_θ + L² k_t)` with `L = ℓ_A + ℓ_B`.
    #[test]
    fn bar_joint_gives_eqs_14_and_15() {
        let axis = [0.6, 0.8];
        let j = Joint::new(axis, 2.5, axis, 2.5);
        let k = j.stiffness(200_000.0, 100.0, 800.0);
        let c = contribution(Kind::BarBar, &j.kinematics(), &k);
        let l = j.length();
        for side in c {
            assert_relative_eq!(side[0], 2.0 * (k[0] + k[1]), max_relative = 1e-14);
            assert_relative_eq!(side[1], 2.0 * (k[2] + l * l * k[1]), max_relative = 1e-14);
        }
    }

    /// Bar–particle interface: Eq. 17 `2(k_a + k_t)`, Eq. 18 `2(k_θ + k_a d_B²)` (particle) and
    /// `2(k_θ + k_t d_A²)` (bar).
    #[test]
    fn interface_gives_eqs_17_and_18() {
        let a = [0.8f64.cos(), 0.8f64.sin()];
        let i = Interface::new([1.0, 2.0], a, [2.3, 2.4]);
        let k = [4.0e3, 4.0e6, 1.6e7];
        let c = contribution(Kind::BarParticle, &i.kinematics(), &k);
        assert_relative_eq!(c[0][0], 2.0 * (k[0] + k[1]), max_relative = 1e-14);
        assert_relative_eq!(c[1][0], 2.0 * (k[0] + k[1]), max_relative = 1e-14);
        assert_relative_eq!(
            c[0][1],
            2.0 * (k[2] + k[1] * i.d_a * i.d_a),
            max_relative = 1e-14
        );
        assert_relative_eq!(
            c[1][1],
            2.0 * (k[2] + k[0] * i.d_b * i.d_b),
            max_relative = 1e-14
        );
    }

    /// A bond or joint on its yield plateau (iteration-matrix secant 1e-3 k_a) enters the masses
    /// with its elastic stiffness, the stiffness it unloads with; a damaged bond with its
    /// secant (above the floor).
    #[test]
    fn plastic_flow_keeps_the_elastic_mass() {
        use crate::law::ElastoPlastic;
        let axis = [1.0, 0.0];
        let j = Joint::new(axis, 2.5, axis, 2.5);
        let k = j.stiffness(200_000.0, 100.0, 800.0);
        let law = Law::ElastoPlastic(ElastoPlastic { k, f_max: 1000.0 });
        let mut joint = Interaction::new(Kind::BarBar, 0, 1, j.kinematics(), law);
        // pulled well past yield: on the plateau
        let d = [0.0, 0.0, 0.0, 10.0 * 1000.0 / k[0], 0.0, 0.0];
        joint.evaluate(&d, false, false);
        assert!(joint.response.secant[0] < 1e-2 * k[0], "on the plateau");
        assert_eq!(mass_stiffness(&joint, 0.1), k);

        let (mut bond, mc) = crate::interaction::testing::table1_bond();
        let open = 2.0 * mc.un();
        bond.evaluate(&[0.0, 0.0, 0.0, open, 0.0, 0.0], false, false);
        let s = bond.response.secant;
        assert!(s[0] < mc.kn && s[0] > 0.1 * mc.kn, "damaged: secant {s:?}");
        assert_eq!(mass_stiffness(&bond, 0.1)[0], s[0]);
    }

    /// A plate tie on the line of centres is a particle contact: Eqs. 4–5 again.
    #[test]
    fn plate_tie_is_like_a_particle_contact() {
        let (xa, xb) = ([0.0, 0.0], [0.0, 2.0]);
        let kin = point_contact::kinematics(xa, xb, [0.0, 0.0], [0.0, 1.0]);
        let (kn, ks) = (3.0e6, 1.0e6);
        let c = contribution(Kind::PlateTie, &kin, &[kn, ks, 0.0]);
        assert_relative_eq!(c[1][0], 2.0 * (kn + ks), max_relative = 1e-14);
        // d_plate = 0 (contact point on the face), d_particle = 2
        assert_relative_eq!(c[1][1], ks * 2.0 * 2.0, max_relative = 1e-14);
        assert_eq!(c[0][1], 0.0);
    }
}

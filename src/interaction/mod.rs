//! Interactions: kinematics (the `B` rows of Eqs. 3, 10, 16) plus a law with committed, trial
//! and step-locked history.
//!
//! The element stiffness is `K = Σ_i k_i B_iᵀ B_i` with the secant `k_i` of the law; internal
//! forces are `f = Σ_i F_i B_iᵀ` with the law's forces `F_i`. `f` is the generalized force that
//! must be applied to the two bodies to hold the relative displacement (minus the contact action).

pub mod bar_bar;
pub mod bar_particle;
pub mod particle_particle;
pub mod point_contact;

use crate::law::{History, Law, Rel, Response};
use nalgebra::SMatrix;

/// 6 × 6 element matrix over `[u_Ax, u_Ay, θ_A, u_Bx, u_By, θ_B]`.
pub type Matrix6 = SMatrix<f64, 6, 6>;

/// Which kind of interaction (for records and pictures).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Kind {
    /// Particle–particle bond (Eq. 3).
    ParticleParticle,
    /// Bar–bar joint (Eq. 10).
    BarBar,
    /// Bar–particle interface (Eq. 16, corrected).
    BarParticle,
    /// Plate–particle tie (SPEC §3.4).
    PlateTie,
}

/// The `B` rows of one interaction: relative displacement `δ_i = B_i · d` for the 6 DOFs of its
/// two bodies. Unused rows are zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    pub rows: [[f64; 6]; 3],
}

impl Kinematics {
    /// `δ = B d`.
    #[inline]
    pub fn relative(&self, d: &[f64; 6]) -> Rel {
        let mut rel = [0.0; 3];
        for (r, row) in rel.iter_mut().zip(&self.rows) {
            *r = row.iter().zip(d).map(|(b, x)| b * x).sum();
        }
        rel
    }

    /// `f = Σ_i F_i B_iᵀ`.
    #[inline]
    pub fn forces(&self, force: &[f64; 3]) -> [f64; 6] {
        let mut f = [0.0; 6];
        for (fi, row) in force.iter().zip(&self.rows) {
            if *fi != 0.0 {
                for (x, b) in f.iter_mut().zip(row) {
                    *x += fi * b;
                }
            }
        }
        f
    }

    /// `K = Σ_i k_i B_iᵀ B_i`.
    pub fn stiffness(&self, k: &[f64; 3]) -> Matrix6 {
        let mut m = Matrix6::zeros();
        for (ki, row) in k.iter().zip(&self.rows) {
            if *ki == 0.0 {
                continue;
            }
            for a in 0..6 {
                if row[a] == 0.0 {
                    continue;
                }
                for b in 0..6 {
                    m[(a, b)] += ki * row[a] * row[b];
                }
            }
        }
        m
    }
}

/// One interaction between bodies `a` and `b`.
#[derive(Debug, Clone, PartialEq)]
pub struct Interaction {
    pub kind: Kind,
    pub a: usize,
    pub b: usize,
    pub kin: Kinematics,
    pub law: Law,
    /// Last converged history.
    pub committed: History,
    /// History of the current iterate (not yet converged).
    pub trial: History,
    /// Running maximum of the damage over the iterations of the current step.
    pub damage_lock: f64,
    /// Last response (of the trial state).
    pub response: Response,
    /// Stored energy of the committed state (N·mm).
    pub committed_stored: f64,
    /// Damage held at its converged value in this step (branch selection); reset on commit.
    pub frozen: bool,
    /// Whether the last evaluation of the current attempt was damaging.
    pub was_damaging: bool,
    /// Changes between damaging and not damaging over the evaluations of the current attempt.
    pub flips: u8,
    /// Damage of the last evaluation of the attempt in which the interaction was damaging.
    pub last_damaging: f64,
    /// Damage floor of a bond that flickered between loading and unloading in this attempt
    /// (its damage of the last loading evaluation; 0 = none). See [`Interaction::evaluate`].
    pub held: f64,
}

/// Everything of an [`Interaction`] that changes along a path (its geometry and law do not):
/// what a checkpoint keeps to continue a run bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InteractionState {
    pub committed: History,
    pub trial: History,
    pub damage_lock: f64,
    pub response: Response,
    pub committed_stored: f64,
    pub frozen: bool,
    pub was_damaging: bool,
    pub flips: u8,
    pub last_damaging: f64,
    pub held: f64,
}

/// Changes of the damaging status within one attempt after which a bond's damage is held
/// (loading, unloading, loading, unloading: the bond sits at the kink of its envelope).
pub const FLICKER_FLIPS: u8 = 3;

impl Interaction {
    /// A new interaction with virgin history.
    pub fn new(kind: Kind, a: usize, b: usize, kin: Kinematics, law: Law) -> Self {
        let (response, trial) = law.respond(&History::default(), [0.0; 3]);
        Interaction {
            kind,
            a,
            b,
            kin,
            law,
            committed: History::default(),
            trial,
            damage_lock: 0.0,
            response,
            committed_stored: 0.0,
            frozen: false,
            was_damaging: false,
            flips: 0,
            last_damaging: 0.0,
            held: 0.0,
        }
    }

    /// Evaluate the law at the DOFs `d` from the converged history, with damage locked at its
    /// running maximum over the step (when `lock` is set). Stores the trial state.
    ///
    /// With `hold_flicker` (the implicit iteration) a bond that has changed between damaging and
    /// not damaging [`FLICKER_FLIPS`] times in the attempt keeps, from then on and until the
    /// attempt is committed or rolled back, at least the damage of its last damaging evaluation. Such a bond sits at the kink of its envelope, where the
    /// secant iteration alternates between the loading and the unloading branch and stagnates
    /// with a residual floor (AE8: 1e-4–1e-3 F_ref with 3 of 14 damaging bonds alternating); the
    /// held damage is an admissible irreversible state near the kink, a milder form of the
    /// step's damage lock (SPEC §5) that leaves every other bond free.
    #[inline]
    pub fn evaluate(&mut self, d: &[f64; 6], lock: bool, hold_flicker: bool) -> &Response {
        let rel = self.kin.relative(d);
        // a held damage stays in force until the attempt is committed or rolled back, so that
        // every later evaluation of the accepted state (branch selection, checks) sees it
        let d_min = if lock {
            self.damage_lock.max(self.held)
        } else {
            self.held
        };
        self.law.respond_into(
            &self.committed,
            rel,
            d_min,
            self.frozen,
            &mut self.response,
            &mut self.trial,
        );
        if lock {
            self.damage_lock = self.damage_lock.max(self.trial.damage);
        }
        if hold_flicker {
            let damaging = self.response.status.damaging;
            if damaging {
                self.last_damaging = self.trial.damage;
            }
            if damaging != self.was_damaging {
                self.was_damaging = damaging;
                self.flips = self.flips.saturating_add(1);
                if self.flips >= FLICKER_FLIPS && self.held == 0.0 {
                    self.held = self.last_damaging;
                }
            }
        }
        &self.response
    }

    /// The state that changes along a path.
    pub fn state(&self) -> InteractionState {
        InteractionState {
            committed: self.committed,
            trial: self.trial,
            damage_lock: self.damage_lock,
            response: self.response,
            committed_stored: self.committed_stored,
            frozen: self.frozen,
            was_damaging: self.was_damaging,
            flips: self.flips,
            last_damaging: self.last_damaging,
            held: self.held,
        }
    }

    /// Take the state `s` (of this interaction, saved by [`Interaction::state`]).
    pub fn set_state(&mut self, s: &InteractionState) {
        self.committed = s.committed;
        self.trial = s.trial;
        self.damage_lock = s.damage_lock;
        self.response = s.response;
        self.committed_stored = s.committed_stored;
        self.frozen = s.frozen;
        self.was_damaging = s.was_damaging;
        self.flips = s.flips;
        self.last_damaging = s.last_damaging;
        self.held = s.held;
    }

    /// Forget the flicker record of the last attempt (a new attempt starts at the converged
    /// state, where no bond is damaging).
    pub fn reset_flicker(&mut self) {
        self.was_damaging = false;
        self.flips = 0;
        self.last_damaging = 0.0;
        self.held = 0.0;
    }

    /// Accept the trial state as converged.
    pub fn commit(&mut self) {
        self.committed = self.trial;
        self.committed_stored = self.response.stored;
        self.frozen = false;
        self.damage_lock = self.committed.damage;
        self.reset_flicker();
    }

    /// Discard the trial state (failed step).
    pub fn rollback(&mut self) {
        self.trial = self.committed;
        self.frozen = false;
        self.damage_lock = self.committed.damage;
        self.reset_flicker();
    }

    /// Energy dissipated by this interaction between its committed state and the trial
    /// relative displacement `rel` (contact-level dissipation, SPEC §5), as booked by its law
    /// (damage work, friction and plastic work).
    ///
    /// Decision: SPEC §5 writes the secant form `½(F_0 Δδ − ΔF δ_0)`; it equals the law's booking
    /// on a loading envelope but gives a spurious dissipation where a crack closes (the secant
    /// changes at the closure kink), which dissipation control then "follows" into compression.
    pub fn step_dissipation(&self, rel: crate::law::Rel) -> f64 {
        let (_, t) = self
            .law
            .respond_with(&self.committed, rel, self.damage_lock, self.frozen);
        t.dissipated() - self.committed.dissipated()
    }

    /// Element force vector of the trial state.
    #[inline]
    pub fn forces(&self) -> [f64; 6] {
        self.kin.forces(&self.response.force)
    }

    /// Secant element matrix of the trial state, with damage clamped so that no stiffness falls
    /// below `floor` times its elastic value (SPEC §5: clamp at 1 − 1e−6 in the matrix only).
    pub fn secant_matrix(&self, floor: f64) -> Matrix6 {
        self.kin.stiffness(&self.matrix_stiffness(floor))
    }

    /// The per-component stiffnesses [`Interaction::secant_matrix`] assembles.
    pub fn matrix_stiffness(&self, floor: f64) -> [f64; 3] {
        let e = self.law.elastic_stiffness();
        let s = self.response.secant;
        [
            s[0].max(floor * e[0]),
            s[1].max(floor * e[1]),
            s[2].max(floor * e[2]),
        ]
    }

    /// Consistent tangent `J = ∂F/∂δ` (3 × 3, `J[i][j] = ∂F_i/∂δ_j`) of the law at the trial
    /// relative displacement, from the converged history with the same lock and hold as
    /// [`Interaction::evaluate`]: one-sided differences in the direction the component moved
    /// in the step, so that a contact on its envelope keeps loading. Components whose `B` row is
    /// zero are left out (zero columns).
    pub fn tangent(&self, lock: bool) -> [[f64; 3]; 3] {
        let rel = self.trial.rel;
        let d_min = if lock { self.damage_lock } else { 0.0 };
        let scale = self.law.scale();
        let f0 = self.response.force;
        let mut j = [[0.0; 3]; 3];
        for c in 0..3 {
            if self.kin.rows[c].iter().all(|&b| b == 0.0) {
                continue;
            }
            let sign = if rel[c] >= self.committed.rel[c] {
                1.0
            } else {
                -1.0
            };
            let h = sign * 1e-7 * scale[c].max(rel[c].abs());
            let mut r = rel;
            r[c] += h;
            let (resp, _) = self
                .law
                .respond_with(&self.committed, r, d_min, self.frozen);
            for (row, (fp, f)) in j.iter_mut().zip(resp.force.iter().zip(&f0)) {
                row[c] = (fp - f) / h;
            }
        }
        j
    }
}

#[cfg(test)]
pub(crate) mod testing {
    //! Shared checks for every kinematics: symmetry and rigid-body modes; a test bond.
    use super::*;

    /// A Table 1 bond between two 4 mm fillers touching along x (t = 150 mm), and its law.
    pub fn table1_bond() -> (Interaction, crate::law::MohrCoulomb) {
        let pair = particle_particle::DiscPair::new([0.0, 0.0], 2.0, [4.0, 0.0], 2.0);
        let mc = crate::law::MohrCoulomb::for_discs(
            2.0, 2.0, 4.0, 150.0, 26_800.0, 0.25, 5.5, 70.0, 0.2, 0.016, 0.75,
        );
        let bond = Interaction::new(
            Kind::ParticleParticle,
            0,
            1,
            pair.kinematics(),
            Law::MohrCoulomb(mc),
        );
        (bond, mc)
    }

    /// Rigid motions of the pair with centres `xa`, `xb`: x, y translation, rotation about `p`.
    pub fn rigid_modes(xa: [f64; 2], xb: [f64; 2], p: [f64; 2]) -> [[f64; 6]; 3] {
        let rot = |x: [f64; 2]| [-(x[1] - p[1]), x[0] - p[0]];
        let (ra, rb) = (rot(xa), rot(xb));
        [
            [1.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0, 1.0, 0.0],
            [ra[0], ra[1], 1.0, rb[0], rb[1], 1.0],
        ]
    }

    /// Symmetric matrix, zero forces under the three rigid motions.
    pub fn check_rigid_and_symmetric(kin: &Kinematics, k: [f64; 3], xa: [f64; 2], xb: [f64; 2]) {
        let m = kin.stiffness(&k);
        let scale = m.abs().max();
        assert!(
            (m - m.transpose()).abs().max() <= 1e-14 * scale,
            "not symmetric"
        );
        for p in [[0.0, 0.0], [13.7, -4.2], [-250.0, 80.0]] {
            for mode in rigid_modes(xa, xb, p) {
                let rel = kin.relative(&mode);
                let lever = 1.0 + p[0].abs() + p[1].abs();
                for r in rel {
                    assert!(
                        r.abs() < 1e-12 * lever,
                        "rigid motion strains the contact: {rel:?}"
                    );
                }
                let f = m * nalgebra::SVector::<f64, 6>::from_row_slice(&mode);
                assert!(
                    f.abs().max() <= 1e-12 * scale * lever,
                    "rigid motion gives force {f:?}"
                );
            }
        }
    }
}

#[cfg(test)]
mod flicker_tests {

    /// A bond committed on its softening envelope at κ₀, evaluated alternately just beyond κ₀
    /// (loading, damaging) and just below it (unloading): after `FLICKER_FLIPS` changes its
    /// damage is held at that of the last loading evaluation, so that the unloading evaluation
    /// keeps it (and counts as damaging); without the hold, or after a rollback, it unloads
    /// with its committed damage.
    #[test]
    fn a_flickering_bond_keeps_its_last_loading_damage() {
        let (mut bond, mc) = super::testing::table1_bond();
        let at = |dn: f64| [0.0, 0.0, 0.0, dn, 0.0, 0.0];
        let k0 = 2.0 * mc.un();
        bond.evaluate(&at(k0), false, false);
        bond.commit();
        let d0 = bond.committed.damage;
        assert!(d0 > 0.0);
        let (up, down) = (1.01 * k0, 0.99 * k0);
        // without the hold: the unloading evaluation returns to the committed damage
        for _ in 0..4 {
            bond.evaluate(&at(up), false, false);
            bond.evaluate(&at(down), false, false);
        }
        assert_eq!(bond.trial.damage, d0);
        assert_eq!(bond.held, 0.0);
        // with it: loading (1 change), unloading (2), loading (3 → held)
        bond.evaluate(&at(up), false, true);
        let d_up = bond.trial.damage;
        assert!(d_up > d0);
        bond.evaluate(&at(down), false, true);
        assert_eq!(bond.trial.damage, d0, "two changes: not held yet");
        bond.evaluate(&at(up), false, true);
        assert_eq!(bond.held, d_up);
        let r = bond.evaluate(&at(down), false, true).status;
        assert_eq!(bond.trial.damage, d_up, "held at the last loading damage");
        assert!(r.damaging, "the held bond stays in the active set");
        // the hold lasts until the attempt ends
        bond.evaluate(&at(down), false, false);
        assert_eq!(bond.trial.damage, d_up);
        bond.rollback();
        bond.evaluate(&at(down), false, true);
        assert_eq!(bond.trial.damage, d0, "a rollback ends the hold");
    }
}

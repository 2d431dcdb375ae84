//! Constitutive laws of the interactions (paper Fig. 3, bar yield, bond slip).
//!
//! A law maps the relative displacements of one interaction, in its local frame, to forces,
//! secant stiffnesses and a stored energy, given the *converged* history. It is a pure function:
//! [`Law::respond`] never mutates, so a failed iteration is rolled back by simply keeping the old
//! history (see `interaction::Interaction` for the committed / trial / step-lock bookkeeping).
//!
//! Components: `[normal, shear, —]` for particle contacts, `[axial, transverse, rotation]` for
//! bar joints and bar–particle interfaces.

pub mod elastic;
pub mod elastoplastic;
pub mod mohr_coulomb;
pub mod platen_friction;
pub mod rokugo;

use serde::{Deserialize, Serialize};

pub use elastic::Elastic;
pub use elastoplastic::ElastoPlastic;
pub use mohr_coulomb::MohrCoulomb;
pub use platen_friction::PlatenFriction;
pub use rokugo::Softening;

/// Relative displacements of one interaction in its local frame (mm, mm, rad).
pub type Rel = [f64; 3];

/// History variables of one interaction. Each law uses the fields it needs; the others stay 0.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct History {
    /// Largest normal opening reached, κ_n (mm).
    pub kappa_n: f64,
    /// Largest effective shear displacement reached, κ_s (mm).
    pub kappa_s: f64,
    /// Contact damage D ∈ [0, 1] (never decreases).
    pub damage: f64,
    /// Friction slip δ_s^p (Mohr–Coulomb, platen tie) or plastic elongation / slip
    /// (elasto-plastic), mm.
    pub slip: f64,
    /// Relative displacement at this state.
    pub rel: Rel,
    /// Forces at this state.
    pub force: [f64; 3],
    /// Energy dissipated by damage so far (N·mm).
    pub dissipated_damage: f64,
    /// Energy dissipated by friction so far (N·mm).
    pub dissipated_friction: f64,
    /// Energy dissipated by steel or bond plasticity so far (N·mm).
    pub dissipated_plastic: f64,
    /// Whether tension (mode I) drove the last damage growth (else shear).
    pub mode_one: bool,
}

impl History {
    /// Total energy dissipated (N·mm).
    pub fn dissipated(&self) -> f64 {
        self.dissipated_damage + self.dissipated_friction + self.dissipated_plastic
    }
}

/// Status flags of a response, for the active-set convergence check and the records.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Status {
    /// Damage grew in this response (the contact is on its softening envelope).
    pub damaging: bool,
    /// Friction or plastic slip changed in this response (for a platen tie: a slip that did
    /// work; one under a zero limit moves no force and is no event).
    pub slipping: bool,
    /// Normal opening positive.
    pub open: bool,
}

/// What a law returns for a trial relative displacement.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Response {
    /// Forces conjugate to the relative displacements (N, N, N·mm).
    pub force: [f64; 3],
    /// Secant stiffnesses per component for the iteration matrix (N/mm, N/mm, N·mm/rad).
    pub secant: [f64; 3],
    /// Elastic energy stored at this state (N·mm).
    pub stored: f64,
    pub status: Status,
}

/// The law of one interaction.
#[derive(Debug, Clone, PartialEq)]
pub enum Law {
    /// Particle–particle bond (Fig. 3).
    MohrCoulomb(MohrCoulomb),
    /// Bar–bar joint (axial yield) or bar–particle interface (bond plateau).
    ElastoPlastic(ElastoPlastic),
    /// Linear elastic (plate ties, bonded).
    Elastic(Elastic),
    /// Plate tie with Coulomb friction along the platen (`loading.platen_friction`).
    PlatenFriction(PlatenFriction),
}

impl Law {
    /// Response and new history for relative displacement `rel`, starting from history `h`.
    pub fn respond(&self, h: &History, rel: Rel) -> (Response, History) {
        self.respond_locked(h, rel, 0.0)
    }

    /// As [`Law::respond`] with the damage held at least at `d_min` (the step's damage lock,
    /// SPEC §5); the damage growth from `h` to the result is booked as dissipation.
    pub fn respond_locked(&self, h: &History, rel: Rel, d_min: f64) -> (Response, History) {
        self.respond_with(h, rel, d_min, false)
    }

    /// As [`Law::respond_locked`]; with `frozen` the damage may not grow at all (the contact is
    /// held on its secant: used to select the localized branch, see `implicit::path`).
    #[inline]
    pub fn respond_with(
        &self,
        h: &History,
        rel: Rel,
        d_min: f64,
        frozen: bool,
    ) -> (Response, History) {
        match self {
            Law::MohrCoulomb(l) => l.respond_full(h, rel, d_min, frozen),
            Law::ElastoPlastic(l) => l.respond(h, rel),
            Law::Elastic(l) => l.respond(h, rel),
            Law::PlatenFriction(l) => l.respond(h, rel),
        }
    }

    /// [`Law::respond_with`] written into `response` and `new` (the law pass).
    #[inline]
    pub fn respond_into(
        &self,
        h: &History,
        rel: Rel,
        d_min: f64,
        frozen: bool,
        response: &mut Response,
        new: &mut History,
    ) {
        match self {
            Law::MohrCoulomb(l) => l.respond_into(h, rel, d_min, frozen, response, new),
            _ => (*response, *new) = self.respond_with(h, rel, d_min, frozen),
        }
    }

    /// Elastic (undamaged) stiffnesses per component.
    pub fn elastic_stiffness(&self) -> [f64; 3] {
        match self {
            Law::MohrCoulomb(l) => [l.kn, l.ks, 0.0],
            Law::ElastoPlastic(l) => l.k,
            Law::Elastic(l) => l.k,
            Law::PlatenFriction(l) => l.k,
        }
    }

    /// Displacement scale of each component (elastic limits), for finite differences.
    pub fn scale(&self) -> [f64; 3] {
        match self {
            Law::MohrCoulomb(l) => [l.un(), l.us(), 1.0],
            Law::ElastoPlastic(l) => {
                let a = if l.f_max.is_finite() {
                    l.f_max / l.k[0]
                } else {
                    1.0
                };
                [a, a, a]
            }
            Law::Elastic(_) | Law::PlatenFriction(_) => [1.0; 3],
        }
    }

    /// Whether the law slips plastically without softening (bar yield, bond plateau, platen
    /// friction): such an interaction unloads with its elastic stiffness.
    pub fn is_plastic(&self) -> bool {
        matches!(self, Law::ElastoPlastic(_) | Law::PlatenFriction(_))
    }

    /// Whether the law can soften (damage).
    pub fn can_damage(&self) -> bool {
        matches!(self, Law::MohrCoulomb(_))
    }
}

/// Store `force` and `rel` into a history (shared tail of every law).
pub(crate) fn with_state(mut h: History, rel: Rel, force: [f64; 3]) -> History {
    h.rel = rel;
    h.force = force;
    h
}

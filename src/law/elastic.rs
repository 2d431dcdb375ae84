//! Linear elastic interaction (plate ties: non-failing contacts, SPEC §3.4).
use super::{with_state, History, Rel, Response, Status};

/// Independent linear springs per component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastic {
    /// Stiffness per component.
    pub k: [f64; 3],
}

impl Elastic {
    /// `F_i = k_i δ_i`.
    pub fn respond(&self, h: &History, rel: Rel) -> (Response, History) {
        let force = [self.k[0] * rel[0], self.k[1] * rel[1], self.k[2] * rel[2]];
        let stored = 0.5 * (0..3).map(|i| force[i] * rel[i]).sum::<f64>();
        let r = Response {
            force,
            secant: self.k,
            stored,
            status: Status::default(),
        };
        (r, with_state(*h, rel, force))
    }
}

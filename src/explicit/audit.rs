//! Energy audit and status counts of the explicit increments (the same columns as the implicit
//! steps, SPEC §8).

use crate::interaction::Kind;
use crate::model::Model;

/// External work of an increment, the same rule as the implicit solver: trapezoidal on the
/// proportional load, `½ (P₀ + P₁) f̂·(u₁ − u₀)` (for the prescribed plate `f̂·Δu` is the
/// deflection increment), exact on the dead load, `f_dead·(u₁ − u₀)`.
pub fn work_increment(p0: f64, p1: f64, fhat: &[f64], dead: &[f64], u0: &[f64], u1: &[f64]) -> f64 {
    let mut w = 0.0;
    for (((f, d), a), b) in fhat.iter().zip(dead).zip(u1).zip(u0) {
        w += (0.5 * (p0 + p1) * f + d) * (a - b);
    }
    w
}

/// `(W − E − D)/W`, 0 before any work.
pub fn energy_error(work: f64, stored: f64, dissipated: f64) -> f64 {
    if work.abs() > 0.0 {
        (work - stored - dissipated) / work
    } else {
        0.0
    }
}

/// An increment is quasi-static when its largest kinetic energy stays below `ratio` times the
/// energy stored at its end.
pub fn quasi_static(peak_kinetic: f64, stored: f64, ratio: f64) -> bool {
    peak_kinetic <= ratio * stored.abs()
}

/// Damaged and broken particle contacts, yielded bar joints (committed states).
pub fn counts(model: &Model) -> (usize, usize, usize) {
    let (mut damaged, mut broken, mut yielded) = (0, 0, 0);
    for i in &model.interactions {
        let h = &i.committed;
        match i.kind {
            Kind::ParticleParticle => {
                damaged += (h.damage > 0.0) as usize;
                broken += (h.damage >= 0.999) as usize;
            }
            Kind::BarBar => yielded += (h.slip != 0.0) as usize,
            _ => {}
        }
    }
    (damaged, broken, yielded)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoidal_work_and_error() {
        let w = work_increment(1.0, 3.0, &[0.0, 1.0], &[0.0, 0.0], &[5.0, 1.0], &[7.0, 1.5]);
        assert_eq!(w, 1.0);
        let w = work_increment(1.0, 3.0, &[0.0, 1.0], &[2.0, 0.0], &[5.0, 1.0], &[7.0, 1.5]);
        assert_eq!(w, 5.0);
        assert_eq!(energy_error(2.0, 1.0, 0.5), 0.25);
        assert_eq!(energy_error(0.0, 1.0, 0.5), 0.0);
        assert!(quasi_static(0.01, 1.0, 0.05));
        assert!(!quasi_static(0.1, 1.0, 0.05));
    }
}

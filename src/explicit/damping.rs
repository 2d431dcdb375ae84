//! Damping of the centred-difference relaxation: Cundall's local non-viscous damping and
//! Underwood's adaptive (viscous) dynamic relaxation (mechanics.md §5.4, path-following.md §4.2).
//! Neither is in the paper, which does not say how it damps.

/// Which velocity gives the direction of motion in Cundall's local damping.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DampingSign {
    /// The undamped trial velocity `v^{n−½} + F^n/m` (default). Stable with the masses of
    /// Eq. 8 for every α: on a scalar oscillator with α = 0.8 it is stable up to
    /// `λ = k/m ≈ 8`, twice the undamped limit.
    Trial,
    /// The previous half-step velocity `v^{n−½}` (the textbook form). When the motion reverses
    /// within a cycle the damping force pushes instead of braking: the scheme is then stable only
    /// for `λ(M⁻¹K) (1 + α) ≲ 4`, so it needs the masses of Eq. 8 scaled by about `1 + α`
    /// (at α = 0.8: 1.8 is marginal, 2.0 converges; see `tests/explicit_stability.rs`).
    Previous,
}

/// How the relaxation is damped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    /// Cundall local non-viscous damping: per DOF the unbalanced force `F` is reduced by
    /// `α |F|` against the direction of motion, `F_d = F − α |F| sign(v)`.
    Local { alpha: f64, sign: DampingSign },
    /// Underwood's adaptive dynamic relaxation: viscous damping `c = 2 ω₀` with `ω₀²` the
    /// Rayleigh quotient `Σ k̃_e u_e² / Σ m_e u_e²` of the current displacement, `k̃_e =
    /// Δf_int,e / Δu_e` the local diagonal stiffness of the last cycle; `c` kept in `[0, 1.9]`.
    /// Update `v^{n+½} = ((2 − c) v^{n−½} + 2 F/m)/(2 + c)`.
    Adaptive,
    /// No damping (for stability checks of the bare scheme).
    None,
}

impl Default for Damping {
    fn default() -> Self {
        Damping::Local {
            alpha: 0.8,
            sign: DampingSign::Trial,
        }
    }
}

/// Largest viscous coefficient of the adaptive scheme (`c < 2` keeps `(2 − c)/(2 + c) > 0`).
pub const MAX_VISCOUS: f64 = 1.9;

/// Cundall-damped acceleration of one DOF: `(F − α|F| sign(w))/m` with `a = F/m` and `w` the
/// velocity that gives the direction of motion (`sign(0) = 0`).
#[inline(always)]
pub fn local(a: f64, w: f64, alpha: f64) -> f64 {
    let s = if w > 0.0 {
        1.0
    } else if w < 0.0 {
        -1.0
    } else {
        0.0
    };
    a - alpha * a.abs() * s
}

/// Underwood's coefficient `c = 2 √(num/den)` from the Rayleigh quotient sums, clamped to
/// `[0, MAX_VISCOUS]`; 0 when nothing moved.
pub fn viscous_coefficient(num: f64, den: f64) -> f64 {
    if den > 0.0 && num > 0.0 && num.is_finite() {
        (2.0 * (num / den).sqrt()).min(MAX_VISCOUS)
    } else {
        0.0
    }
}

/// Viscous centred-difference velocity update `((2 − c) v + 2 h a)/(2 + c)`, `h` the fraction
/// of a step (½ for the first step from rest).
#[inline(always)]
pub fn viscous(v: f64, a: f64, c: f64, h: f64) -> f64 {
    ((2.0 - c) * v + 2.0 * h * a) / (2.0 + c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_damping_brakes_the_motion() {
        // force along the motion: reduced by α
        assert_eq!(local(1.0, 2.0, 0.8), 1.0 - 0.8);
        // force against the motion: increased by α (brakes harder)
        assert_eq!(local(1.0, -2.0, 0.8), 1.0 + 0.8);
        assert_eq!(local(-1.0, 0.0, 0.8), -1.0);
    }

    #[test]
    fn viscous_update_is_centred_difference_with_damping() {
        assert_eq!(viscous(1.0, 0.0, 0.0, 1.0), 1.0);
        assert_eq!(viscous(0.0, 3.0, 0.0, 0.5), 1.5);
        assert!(viscous(1.0, 0.0, 1.0, 1.0) < 1.0);
        assert_eq!(viscous_coefficient(4.0, 1.0), MAX_VISCOUS);
        assert_eq!(viscous_coefficient(-1.0, 1.0), 0.0);
        assert!((viscous_coefficient(0.01, 1.0) - 0.2).abs() < 1e-15);
    }
}

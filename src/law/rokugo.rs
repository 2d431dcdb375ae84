//! Bilinear softening after Rokugo (1989) (paper Fig. 3; break point SPEC §3.1).

/// Bilinear softening branch for a strength `s0` and a fracture energy `g` (area of the
/// softening branch only): `φ(w) = S0 (1 − 0.75 w/w1)` for `w ≤ w1`,
/// `0.25 S0 (w_c − w)/(w_c − w1)` for `w1 < w ≤ w_c`, 0 beyond, with `w1 = 0.75 𝒢/S0`,
/// `w_c = 5 𝒢/S0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Softening {
    /// Strength S0 (N).
    pub s0: f64,
    /// Fracture energy 𝒢 (N·mm).
    pub g: f64,
}

impl Softening {
    /// Break-point displacement `w1 = 0.75 𝒢/S0`.
    pub fn w1(&self) -> f64 {
        0.75 * self.g / self.s0
    }

    /// Ultimate softening displacement `w_c = 5 𝒢/S0`.
    pub fn wc(&self) -> f64 {
        5.0 * self.g / self.s0
    }

    /// Envelope force φ(w) at softening displacement `w ≥ 0` beyond the elastic limit.
    pub fn phi(&self, w: f64) -> f64 {
        let (w1, wc) = (self.w1(), self.wc());
        if w <= 0.0 {
            self.s0
        } else if w <= w1 {
            self.s0 * (1.0 - 0.75 * w / w1)
        } else if w < wc {
            0.25 * self.s0 * (wc - w) / (wc - w1)
        } else {
            0.0
        }
    }

    /// Slope dφ/dw (≤ 0).
    pub fn slope(&self, w: f64) -> f64 {
        let (w1, wc) = (self.w1(), self.wc());
        if w < 0.0 || w >= wc {
            0.0
        } else if w <= w1 {
            -0.75 * self.s0 / w1
        } else {
            -0.25 * self.s0 / (wc - w1)
        }
    }

    /// Work of the softening branch up to `w`: `∫₀^w φ`.
    pub fn work(&self, w: f64) -> f64 {
        let (w1, wc) = (self.w1(), self.wc());
        let w = w.clamp(0.0, wc);
        if w <= w1 {
            0.5 * (self.s0 + self.phi(w)) * w
        } else {
            0.5 * (self.s0 + self.phi(w1)) * w1 + 0.5 * (self.phi(w1) + self.phi(w)) * (w - w1)
        }
    }

    /// Energy dissipated by a monotonic path on the envelope to `kappa` (spring `k`):
    /// `½ k u0² + ∫₀^{κ−u0} φ − ½ φ(κ − u0) κ` (path-following.md §1.5.2), 0 while elastic.
    pub fn dissipated(&self, k: f64, kappa: f64) -> f64 {
        let u0 = self.s0 / k;
        if kappa <= u0 {
            0.0
        } else {
            let w = kappa - u0;
            0.5 * self.s0 * u0 + self.work(w) - 0.5 * self.phi(w) * kappa
        }
    }

    /// Secant damage for the largest displacement reached `kappa` on a spring of stiffness `k`
    /// whose elastic limit is `u0 = S0/k`: `D = 1 − φ(κ − u0)/(k κ)` (0 while `κ ≤ u0`).
    pub fn damage(&self, k: f64, kappa: f64) -> f64 {
        let u0 = self.s0 / k;
        if kappa <= u0 {
            0.0
        } else {
            (1.0 - self.phi(kappa - u0) / (k * kappa)).clamp(0.0, 1.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The softening branch encloses exactly 𝒢 (trapezoid on each linear piece is exact).
    #[test]
    fn area_equals_fracture_energy() {
        let s = Softening { s0: 3.3, g: 0.0096 };
        let (w1, wc) = (s.w1(), s.wc());
        let area = 0.5 * (s.phi(0.0) + s.phi(w1)) * w1 + 0.5 * s.phi(w1) * (wc - w1);
        approx::assert_relative_eq!(area, s.g, max_relative = 1e-12);
        approx::assert_relative_eq!(s.phi(w1), 0.25 * s.s0, max_relative = 1e-12);
        assert_eq!(s.phi(wc), 0.0);
        assert_eq!(s.phi(2.0 * wc), 0.0);
    }

    #[test]
    fn damage_is_zero_at_the_limit_and_one_at_the_end() {
        let s = Softening { s0: 2.0, g: 0.01 };
        let k = 1000.0;
        assert_eq!(s.damage(k, 0.5 * s.s0 / k), 0.0);
        assert!(s.damage(k, s.s0 / k * (1.0 + 1e-9)) < 1e-6);
        assert_eq!(s.damage(k, s.s0 / k + s.wc()), 1.0);
    }
}

//! Bažant's size effect law fitted to the nominal strengths of geometrically similar beams:
//! `v = B f_t / √(1 + d/d₀)` (Bažant 1984; Bažant & Kazemi 1991 fit their diagonal-shear tests
//! with it). With `Y = 1/v²` it is the straight line `Y = (1/(B f_t)²) (1 + d/d₀) = A d + C`,
//! fitted by least squares; `d₀ = C/A` and `B f_t = 1/√C`. The brittleness number `β = d/d₀`
//! places each beam between strength theory (`β ≪ 1`, no size effect) and linear elastic
//! fracture mechanics (`β ≫ 1`, `v ∝ d^(−1/2)`).

/// The fitted law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeEffectFit {
    /// `B f_t` (MPa): the strength of a vanishingly small beam.
    pub b_ft_mpa: f64,
    /// Transitional size `d₀` (mm).
    pub d0_mm: f64,
}

impl SizeEffectFit {
    /// The law's nominal strength at depth `d` (mm).
    pub fn v(&self, d_mm: f64) -> f64 {
        self.b_ft_mpa / (1.0 + d_mm / self.d0_mm).sqrt()
    }

    /// Brittleness number `β = d/d₀`.
    pub fn beta(&self, d_mm: f64) -> f64 {
        d_mm / self.d0_mm
    }
}

/// Least-squares fit of `1/v² = A d + C` to the points `(d, v)` (mm, MPa). `None` with fewer than
/// two distinct depths, a non-positive strength, or a line that does not describe a size effect
/// (`A ≤ 0`: v does not fall with d; `C ≤ 0`: a fall steeper than LEFM's).
pub fn fit(points: &[(f64, f64)]) -> Option<SizeEffectFit> {
    if points.len() < 2 || points.iter().any(|&(d, v)| !(d > 0.0 && v > 0.0)) {
        return None;
    }
    let n = points.len() as f64;
    let xy: Vec<(f64, f64)> = points.iter().map(|&(d, v)| (d, 1.0 / (v * v))).collect();
    let mx = xy.iter().map(|p| p.0).sum::<f64>() / n;
    let my = xy.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let a = sxy / sxx;
    let c = my - a * mx;
    if a <= 0.0 || c <= 0.0 {
        return None;
    }
    Some(SizeEffectFit {
        b_ft_mpa: 1.0 / c.sqrt(),
        d0_mm: c / a,
    })
}

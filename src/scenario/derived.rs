//! Quantities derived from scenario fields, in the internal units of SPEC §1 (mm, N, MPa, N·mm).
//!
//! Scenario files carry units in their names (`e_gpa`, `gf_tension_n_per_m`); the helpers here do the
//! conversions once, so that the model code never multiplies by 1000 itself.

use super::{AggregateClass, Concrete, LoadingKind, Reinforcement, Scenario};
use std::f64::consts::PI;

/// Particle density used to convert an aggregate content in kg/m³ to a volume fraction when the
/// class gives no `density_kg_per_m3` (typical of quartz and limestone aggregates) \[decided\].
pub const DEFAULT_AGGREGATE_DENSITY_KG_PER_M3: f64 = 2650.0;

impl Reinforcement {
    /// Total steel area of the real bars lumped into this one, `A_s = n π φ²/4` (mm²) (SPEC §2;
    /// paper §3.1: "the single reinforcement bar had a cross-sectional area equivalent to the total").
    pub fn steel_area_mm2(&self) -> f64 {
        f64::from(self.bars) * PI * self.diameter_mm * self.diameter_mm / 4.0
    }

    /// Second moment of area, the sum over the real bars `I = n π φ⁴/64` (mm⁴) (SPEC §2, decided).
    pub fn second_moment_mm4(&self) -> f64 {
        f64::from(self.bars) * PI * self.diameter_mm.powi(4) / 64.0
    }

    /// Bond perimeter of the real bars, `n π φ` (mm) (used in `F_a,max`, SPEC §3.3).
    pub fn bond_perimeter_mm(&self) -> f64 {
        f64::from(self.bars) * PI * self.diameter_mm
    }

    /// Bond strength plateau `τ_max = 2.5 √f_ck` (MPa) (paper §2.4, CEB-FIP 1990 confined concrete).
    pub fn tau_max_mpa(&self) -> f64 {
        2.5 * self.fck_mpa.max(0.0).sqrt()
    }

    /// Steel Young's modulus `E_s` (MPa).
    pub fn e_mpa(&self) -> f64 {
        self.e_gpa * 1000.0
    }

    /// Axial yield force `N_y = f_y A_s` (N) (SPEC §3.2).
    pub fn yield_force_n(&self) -> f64 {
        self.yield_mpa * self.steel_area_mm2()
    }

    /// Length of the bar along its axis (mm).
    pub fn length_mm(&self) -> f64 {
        self.x_end_mm - self.x_start_mm
    }

    /// Number of equal segments closest to the wanted segment length (at least 1). The packing
    /// generator decides the final count; this is the estimate shown by `rcdem check`.
    pub fn estimated_segments(&self) -> usize {
        let n = (self.length_mm() / self.segment_length_mm).round();
        if n.is_finite() && n >= 1.0 {
            n as usize
        } else {
            1
        }
    }

    /// Axial bar–bar joint stiffness for segments of the wanted length, `E_s A_s / L` (N/mm)
    /// (Eq. 13); the bond interface gets `K` times this (SPEC §3.3).
    pub fn joint_axial_stiffness_n_per_mm(&self) -> f64 {
        self.e_mpa() * self.steel_area_mm2() / self.segment_length_mm
    }
}

impl Concrete {
    /// Contact Young's modulus `E_c` (MPa).
    pub fn e_mpa(&self) -> f64 {
        self.e_gpa * 1000.0
    }

    /// Plane-stress normal modulus `E' = E_c/(1−ν_c²)` (MPa) (Eq. 6).
    pub fn normal_modulus_mpa(&self) -> f64 {
        self.e_mpa() / (1.0 - self.poisson * self.poisson)
    }

    /// Shear modulus `E'' = E_c/(2(1+ν_c))` (MPa) (Eq. 7).
    pub fn shear_modulus_mpa(&self) -> f64 {
        self.e_mpa() / (2.0 * (1.0 + self.poisson))
    }

    /// Contact tensile fracture energy `G_ft^c` (N/mm) (1 N/m = 1e-3 N/mm).
    pub fn gf_tension_n_per_mm(&self) -> f64 {
        self.gf_tension_n_per_m * 1e-3
    }

    /// Contact shear fracture energy `G_ct^c` (N/mm).
    pub fn gf_shear_n_per_mm(&self) -> f64 {
        self.gf_shear_n_per_m * 1e-3
    }
}

impl AggregateClass {
    /// The particle density to use with `content_kg_per_m3` (given, or 2650 kg/m³).
    pub fn density_or_default(&self) -> f64 {
        self.density_kg_per_m3
            .unwrap_or(DEFAULT_AGGREGATE_DENSITY_KG_PER_M3)
    }

    /// Target area fraction of the class in the specimen.
    ///
    /// Either the given `area_fraction`, or the content converted by the **content rule**
    /// `area fraction = content / density`: the content (kg of aggregate per m³ of concrete) divided
    /// by the particle density is the volume fraction of the aggregate, and by the principle of
    /// Delesse (1847) — the basic result of stereology — the expected area fraction of a phase on a
    /// random plane section equals its volume fraction. The 2D model is such a section (decided;
    /// SPEC §4 step 1). `None` when the class gives neither or both (validation rejects that).
    ///
    /// Caveat: applied to the paper's contents (568.5 + 1326.5 kg/m³ for the Bosco beams) the rule
    /// gives far more aggregates than the paper's counts (≈ 1350 instead of ≈ 500), so the shipped
    /// scenarios give area fractions instead; their headers explain the numbers.
    pub fn target_area_fraction(&self) -> Option<f64> {
        match (self.area_fraction, self.content_kg_per_m3) {
            (Some(f), None) => Some(f),
            (None, Some(c)) => Some(content_to_area_fraction(c, self.density_or_default())),
            _ => None,
        }
    }

    /// Mean area of one disc of the class, diameters uniform in `d_min … d_max` (SPEC §4):
    /// `π/4 · E[d²] = π/4 · (d_max³ − d_min³) / (3 (d_max − d_min))` (mm²).
    pub fn mean_disc_area_mm2(&self) -> f64 {
        mean_disc_area(self.min_diameter_mm, self.max_diameter_mm)
    }
}

/// The content rule: volume fraction `content / density`, taken as the area fraction of the section
/// (Delesse's principle; see [`AggregateClass::target_area_fraction`]).
pub fn content_to_area_fraction(content_kg_per_m3: f64, density_kg_per_m3: f64) -> f64 {
    content_kg_per_m3 / density_kg_per_m3
}

/// Mean disc area for diameters uniform in `a … b`; `π a²/4` when the range is a point.
pub fn mean_disc_area(a: f64, b: f64) -> f64 {
    let mean_d2 = if (b - a).abs() <= 1e-12 * b.abs().max(1.0) {
        a * a
    } else {
        (b.powi(3) - a.powi(3)) / (3.0 * (b - a))
    };
    PI / 4.0 * mean_d2
}

impl LoadingKind {
    /// The name used in scenario files.
    pub fn as_str(self) -> &'static str {
        match self {
            LoadingKind::ThreePoint => "three_point",
            LoadingKind::FourPoint => "four_point",
            LoadingKind::UniaxialTension => "uniaxial_tension",
            LoadingKind::UniaxialCompression => "uniaxial_compression",
        }
    }

    /// Three- or four-point bending (supports at the span ends, `span_mm` and `plate_width_mm` used).
    pub fn is_bending(self) -> bool {
        matches!(self, LoadingKind::ThreePoint | LoadingKind::FourPoint)
    }
}

impl Scenario {
    /// Area of the specimen face `length × depth` (mm²) (the notch not subtracted).
    pub fn specimen_area_mm2(&self) -> f64 {
        self.specimen.length_mm * self.specimen.depth_mm
    }

    /// Total target aggregate area fraction over all classes (contents converted by the rule).
    pub fn total_aggregate_area_fraction(&self) -> f64 {
        self.packing
            .aggregate
            .iter()
            .filter_map(AggregateClass::target_area_fraction)
            .sum()
    }

    /// Expected number of aggregates of class `i` if its target area is reached:
    /// `fraction × specimen area / mean disc area`. `None` for a class index out of range.
    pub fn expected_aggregate_count(&self, i: usize) -> Option<f64> {
        let class = self.packing.aggregate.get(i)?;
        let f = class.target_area_fraction()?;
        Some(f * self.specimen_area_mm2() / class.mean_disc_area_mm2())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_disc_area_uniform_diameters() {
        // E[d²] over [10, 12] = (1728 − 1000)/6 = 121.333…
        let a = mean_disc_area(10.0, 12.0);
        assert!((a - PI / 4.0 * 728.0 / 6.0).abs() < 1e-12);
        assert!((mean_disc_area(4.0, 4.0) - 4.0 * PI).abs() < 1e-12);
    }

    #[test]
    fn content_rule() {
        assert!((content_to_area_fraction(1325.0, 2650.0) - 0.5).abs() < 1e-15);
    }
}

//! Scenario → `PackingSpec` conversion (content rule, notch, bars, plates), the derived steel and
//! contact helpers, and `describe`.

use rcdem::packing::{AggregateSpec, BarSpec, Face, Notch, PlateRole};
use rcdem::scenario::{Scenario, DEFAULT_AGGREGATE_DENSITY_KG_PER_M3};
use std::f64::consts::PI;
use std::path::Path;

fn ae8_text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/bosco_1990/ae8.toml");
    std::fs::read_to_string(path).expect("ae8.toml is shipped")
}

/// The AE8 scenario with `from` replaced by `to` (once; `from` must occur).
fn ae8_with(from: &str, to: &str) -> Scenario {
    let text = ae8_text();
    assert!(text.contains(from), "test bug: {from:?} not in ae8.toml");
    let text = text.replacen(from, to, 1);
    Scenario::from_toml_str(&text, Path::new("ae8-edited.toml")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn area_fractions_pass_through_and_specimen_is_copied() {
    let s = ae8_with("seed = 1", "seed = 42");
    let spec = s.packing_spec();
    assert_eq!(
        (spec.length_mm, spec.depth_mm, spec.thickness_mm),
        (700.0, 100.0, 150.0)
    );
    assert_eq!(spec.seed, 42);
    assert_eq!(spec.filler_diameter_mm, 4.0);
    assert_eq!(spec.contact_gap_factor, 1.0);
    assert_eq!(
        spec.aggregates,
        vec![
            AggregateSpec {
                min_diameter_mm: 10.0,
                max_diameter_mm: 12.0,
                area_fraction: 0.12
            },
            AggregateSpec {
                min_diameter_mm: 4.0,
                max_diameter_mm: 8.0,
                area_fraction: 0.16
            },
        ]
    );
}

#[test]
fn content_rule_converts_kg_per_m3_to_area_fraction() {
    // Default density 2650 kg/m³: 1326.5 kg/m³ → 0.5006.
    let s = ae8_with("area_fraction = 0.16", "content_kg_per_m3 = 1326.5");
    let f = s.packing_spec().aggregates[1].area_fraction;
    assert!((f - 1326.5 / DEFAULT_AGGREGATE_DENSITY_KG_PER_M3).abs() < 1e-15);
    assert!((f - 0.5006).abs() < 1e-4, "{f}");
    // An explicit density.
    let s = ae8_with(
        "area_fraction = 0.16",
        "content_kg_per_m3 = 540.0\ndensity_kg_per_m3 = 2700.0",
    );
    assert!((s.packing_spec().aggregates[1].area_fraction - 0.2).abs() < 1e-15);
    assert!((s.total_aggregate_area_fraction() - 0.32).abs() < 1e-12);
}

#[test]
fn notch_only_when_deep() {
    assert_eq!(ae8_with("seed = 1", "seed = 1").packing_spec().notch, None);
    // (5 mm deep: below the bar, whose underside is at 10 − 4 = 6 mm)
    let s = ae8_with(
        "notch_depth_mm = 0.0",
        "notch_depth_mm = 5.0\nnotch_width_mm = 3.0",
    );
    assert_eq!(
        s.packing_spec().notch,
        Some(Notch {
            depth_mm: 5.0,
            width_mm: 3.0
        })
    );
}

#[test]
fn bars_are_horizontal_at_their_height() {
    let spec = ae8_with("seed = 1", "seed = 1").packing_spec();
    assert_eq!(
        spec.bars,
        vec![BarSpec {
            x_start_mm: 15.0,
            y_start_mm: 10.0,
            x_end_mm: 685.0,
            y_end_mm: 10.0,
            diameter_mm: 8.0,
            segment_length_mm: 5.0
        }]
    );
}

#[test]
fn four_point_plates() {
    let s = ae8_with(
        "kind = \"three_point\"",
        "kind = \"four_point\"\nload_spacing_mm = 200.0",
    );
    let got: Vec<_> = s
        .packing_spec()
        .plates
        .iter()
        .map(|p| (p.face, p.role, p.x_centre_mm, p.width_mm))
        .collect();
    assert_eq!(
        got,
        vec![
            (Face::Bottom, PlateRole::Support, 50.0, 20.0),
            (Face::Bottom, PlateRole::Roller, 650.0, 20.0),
            (Face::Top, PlateRole::Load, 250.0, 20.0),
            (Face::Top, PlateRole::Load, 450.0, 20.0),
        ]
    );
}

#[test]
fn uniaxial_plates_cover_the_faces() {
    for kind in ["uniaxial_tension", "uniaxial_compression"] {
        let s = ae8_with("kind = \"three_point\"", &format!("kind = \"{kind}\""));
        let got: Vec<_> = s
            .plate_specs()
            .iter()
            .map(|p| (p.face, p.role, p.x_centre_mm, p.width_mm))
            .collect();
        assert_eq!(
            got,
            vec![
                (Face::Bottom, PlateRole::Support, 350.0, 700.0),
                (Face::Top, PlateRole::Load, 350.0, 700.0),
            ]
        );
    }
}

#[test]
fn steel_helpers() {
    let s = ae8_with("seed = 1", "seed = 1");
    let r = &s.reinforcement[0];
    assert!((r.steel_area_mm2() - 2.0 * PI * 64.0 / 4.0).abs() < 1e-12);
    assert!((r.second_moment_mm4() - 2.0 * PI * 4096.0 / 64.0).abs() < 1e-9);
    assert!((r.tau_max_mpa() - 2.5 * 91.2_f64.sqrt()).abs() < 1e-12);
    assert!((r.bond_perimeter_mm() - 2.0 * PI * 8.0).abs() < 1e-12);
    assert!((r.yield_force_n() - 441.0 * r.steel_area_mm2()).abs() < 1e-9);
    assert_eq!(r.estimated_segments(), 134);
    // notes/mechanics.md §7.2: E_s A_s / L = 4.02e9 N/m = 4.02e6 N/mm for AE8 with L = 5 mm.
    assert!((r.joint_axial_stiffness_n_per_mm() - 4.02e6).abs() < 0.01e6);
}

#[test]
fn concrete_helpers() {
    let c = &ae8_with("seed = 1", "seed = 1").concrete;
    assert_eq!(c.e_mpa(), 26_800.0);
    assert!((c.normal_modulus_mpa() - 26_800.0 / 0.9375).abs() < 1e-9);
    assert!((c.shear_modulus_mpa() - 26_800.0 / 2.5).abs() < 1e-9);
    assert!((c.gf_tension_n_per_mm() - 0.016).abs() < 1e-15);
    assert!((c.gf_shear_n_per_mm() - 0.75).abs() < 1e-15);
}

#[test]
fn describe_names_what_is_built() {
    let d = ae8_with("seed = 1", "seed = 1").describe();
    for part in [
        "bosco-1990-ae8",
        "700 mm long × 100 mm deep, thickness 150 mm",
        "no notch",
        "aggregate 10–12 mm: area fraction 0.12",
        "2 × Φ8 at y = 10 mm",
        "A_s 100.53 mm²",
        "three_point, span 600 mm",
        "support plate on the bottom face: x = 50 mm",
        "roller plate on the bottom face: x = 650 mm",
        "load plate on the top face: x = 350 mm",
        "auto (cmod for three-point bending)",
        "stop at deflection 2 mm",
    ] {
        assert!(d.contains(part), "describe lacks {part:?}:\n{d}");
    }
    let d = ae8_with("area_fraction = 0.16", "content_kg_per_m3 = 1326.5").describe();
    assert!(
        d.contains("1326.5 kg/m³ / density 2650 kg/m³ = area fraction 0.5006"),
        "{d}"
    );
}

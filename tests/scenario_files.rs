//! Every shipped scenario under `scenarios/` loads, validates and says what it builds; the paper's
//! benchmark files carry the paper's numbers (Tables 1–3, §3.1–3.2) and our documented geometry.

use rcdem::packing::{Face, PlateRole};
use rcdem::scenario::{LoadingKind, Scenario};
use std::path::{Path, PathBuf};

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// All `*.toml` files below `dir`, sorted.
fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let entries = std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display()));
        for entry in entries {
            let path = entry.expect("directory entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "toml") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

fn load(rel: &str) -> Scenario {
    let path = scenarios_dir().join(rel);
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn every_shipped_scenario_loads_and_validates() {
    let files = toml_files(&scenarios_dir());
    assert!(
        files.len() >= 15,
        "expected the 15 shipped files, found {files:?}"
    );
    let mut names = std::collections::BTreeSet::new();
    for path in &files {
        let s = Scenario::load(path).unwrap_or_else(|e| panic!("{e}"));
        assert!(names.insert(s.name.clone()), "duplicate name {}", s.name);
        let text = std::fs::read_to_string(path).expect("readable");
        assert!(
            text.starts_with("# "),
            "{}: needs a header comment",
            path.display()
        );
        assert!(
            text.contains("Table"),
            "{}: the header cites the paper's tables",
            path.display()
        );
        let d = s.describe();
        assert!(d.contains(&s.name), "{d}");
        assert!(d.lines().count() >= 8, "{d}");
        let spec = s.packing_spec();
        assert_eq!(spec.length_mm, s.specimen.length_mm);
        assert_eq!(spec.bars.len(), s.reinforcement.len());
        assert!(spec.notch.is_none(), "{}: no notch shipped", path.display());
        for p in &spec.plates {
            assert!(p.x_centre_mm - p.width_mm / 2.0 >= -1e-9, "{p:?}");
            assert!(
                p.x_centre_mm + p.width_mm / 2.0 <= spec.length_mm + 1e-9,
                "{p:?}"
            );
        }
    }
}

/// Table 2 steel (bars = n, diameter = φ), yield limits, and K by file name.
#[test]
fn bosco_cases_match_table_2() {
    let cases = [
        ("ae4", 1, 4.0, 637.0),
        ("ae5", 2, 5.0, 569.0),
        ("ae8", 2, 8.0, 441.0),
        ("ae10", 2, 10.0, 456.0),
    ];
    for (case, n, phi, fy) in cases {
        for (suffix, k) in [("", 0.001), ("_k5", 5.0)] {
            let s = load(&format!("bosco_1990/{case}{suffix}.toml"));
            assert_eq!(s.reinforcement.len(), 1, "{case}{suffix}");
            let r = &s.reinforcement[0];
            assert_eq!((r.bars, r.diameter_mm, r.yield_mpa), (n, phi, fy));
            assert_eq!(r.bond_stiffness_factor, k);
            let a_s = f64::from(n) * std::f64::consts::PI * phi * phi / 4.0;
            assert!(close(r.steel_area_mm2(), a_s, 1e-12));
            assert_eq!((r.y_mm, r.x_start_mm, r.x_end_mm), (10.0, 15.0, 685.0));
            assert_eq!(
                (r.e_gpa, r.segment_length_mm, r.fck_mpa),
                (200.0, 5.0, 91.2)
            );
        }
    }
    assert!(load("bosco_1990/ae0.toml").reinforcement.is_empty());
    // notes/mechanics.md §8.2: A_s = 12.6, 39.3, 100.5, 157.1 mm².
    let a8 = load("bosco_1990/ae8.toml").reinforcement[0].steel_area_mm2();
    assert!(close(a8, 100.5, 0.05), "{a8}");
}

#[test]
fn bosco_geometry_materials_and_plates() {
    for case in ["ae0", "ae4", "ae5_k5", "ae8", "ae10_k5"] {
        let s = load(&format!("bosco_1990/{case}.toml"));
        let sp = &s.specimen;
        assert_eq!(
            (sp.length_mm, sp.depth_mm, sp.thickness_mm),
            (700.0, 100.0, 150.0)
        );
        let c = &s.concrete;
        assert_eq!(
            (c.e_gpa, c.poisson, c.tensile_strength_mpa, c.cohesion_mpa),
            (26.8, 0.25, 5.5, 70.0)
        );
        assert_eq!(
            (c.friction, c.gf_tension_n_per_m, c.gf_shear_n_per_m),
            (0.2, 16.0, 750.0)
        );
        assert_eq!(s.packing.filler_diameter_mm, 4.0);
        assert_eq!(s.loading.kind, LoadingKind::ThreePoint);
        let plates = s.plate_specs();
        let got: Vec<_> = plates
            .iter()
            .map(|p| (p.face, p.role, p.x_centre_mm, p.width_mm))
            .collect();
        assert_eq!(
            got,
            vec![
                (Face::Bottom, PlateRole::Support, 50.0, 20.0),
                (Face::Bottom, PlateRole::Roller, 650.0, 20.0),
                (Face::Top, PlateRole::Load, 350.0, 20.0),
            ]
        );
        assert_eq!(s.solver.max_deflection_mm, 2.0);
        assert_eq!(s.solver.min_load_fraction, 0.05);
        // plain beams stop within 2000 steps; reinforced ones need more (cracks form one by one)
        let cap = if case == "ae0" { 2000 } else { 6000 };
        assert_eq!(s.solver.max_steps, cap, "{case}");
        // ≈ 500 aggregates (paper §3.1) from the fractions 0.12 / 0.16.
        let n: f64 = (0..2).filter_map(|i| s.expected_aggregate_count(i)).sum();
        assert!((420.0..560.0).contains(&n), "{case}: {n} aggregates");
    }
}

#[test]
fn bazant_kazemi_geometry_and_steel() {
    let mut gate = 0.0;
    for (file, d, a_s) in [
        ("d40", 40.64, 25.8),
        ("d61", 60.96, 39.0),
        ("d81", 81.28, 52.4),
    ] {
        let s = load(&format!("bazant_kazemi_1991/{file}.toml"));
        let sp = &s.specimen;
        let tol = 0.006; // values written to 0.01 mm
        assert!(close(sp.depth_mm, 1.25 * d, tol), "{file}");
        assert!(close(sp.length_mm, 9.0 * d, tol), "{file}");
        assert_eq!(sp.thickness_mm, 38.1);
        let l = &s.loading;
        assert_eq!(l.kind, LoadingKind::FourPoint);
        let span = l.span_mm.expect("span");
        let spacing = l.load_spacing_mm.expect("spacing");
        assert!(close(span, 7.0 * d, tol), "{file}");
        assert!(close(spacing, d, tol), "{file}");
        assert!(close((span - spacing) / 2.0, 3.0 * d, tol), "a/d = 3");
        assert!(close(l.plate_width_mm.expect("plate"), 0.25 * d, tol));
        let r = &s.reinforcement[0];
        assert!(
            close(r.steel_area_mm2(), a_s, 0.01),
            "{file}: {}",
            r.steel_area_mm2()
        );
        assert!(
            close(sp.depth_mm - r.y_mm, d, tol),
            "bar at depth d from the top"
        );
        assert_eq!((r.bars, r.yield_mpa, r.e_gpa), (1, 790.0, 200.0));
        assert_eq!(
            (r.segment_length_mm, r.bond_stiffness_factor, r.fck_mpa),
            (2.0, 0.001, 38.8)
        );
        let c = &s.concrete;
        assert_eq!(
            (c.e_gpa, c.poisson, c.tensile_strength_mpa, c.cohesion_mpa),
            (28.0, 0.25, 2.8, 13.0)
        );
        assert_eq!(
            (c.friction, c.gf_tension_n_per_m, c.gf_shear_n_per_m),
            (0.2, 10.0, 500.0)
        );
        // the validation reads the peak and the diagonal crack: stop 15 % below the peak (its
        // peak rule) once the peak has passed the flexural cracks' drops (the gate grows with the
        // beam), and leave room for the flexural cracks that spread contact by contact before it
        assert_eq!(
            (s.solver.min_load_fraction, s.solver.max_steps),
            (0.85, 12000),
            "{file}"
        );
        assert!(s.solver.min_load_fraction_after_kn > gate, "{file}");
        gate = s.solver.min_load_fraction_after_kn;
        let plates = s.plate_specs();
        assert_eq!(plates.len(), 4);
        let mid = sp.length_mm / 2.0;
        let loads: Vec<f64> = plates
            .iter()
            .filter(|p| p.role == PlateRole::Load)
            .map(|p| p.x_centre_mm - mid)
            .collect();
        assert_eq!(loads.len(), 2);
        assert!(close(loads[0], -spacing / 2.0, 1e-9) && close(loads[1], spacing / 2.0, 1e-9));
    }
    // Paper §3.2: ≈ 600 aggregates (d = 40.64) and ≈ 2500 (d = 81.28).
    let n40 = load("bazant_kazemi_1991/d40.toml")
        .expected_aggregate_count(0)
        .expect("class");
    let n81 = load("bazant_kazemi_1991/d81.toml")
        .expected_aggregate_count(0)
        .expect("class");
    assert!((480.0..720.0).contains(&n40), "{n40}");
    assert!((2000.0..3000.0).contains(&n81), "{n81}");
}

#[test]
fn calibration_blocks() {
    let cases = [
        (
            "table1_compression",
            LoadingKind::UniaxialCompression,
            160.0,
            160.0,
            150.0,
            26.8,
        ),
        (
            "table1_tension",
            LoadingKind::UniaxialTension,
            160.0,
            160.0,
            150.0,
            26.8,
        ),
        (
            "table3_compression",
            LoadingKind::UniaxialCompression,
            80.0,
            160.0,
            38.1,
            28.0,
        ),
        (
            "table1_compression_mu0",
            LoadingKind::UniaxialCompression,
            160.0,
            160.0,
            150.0,
            26.8,
        ),
        (
            "table1_compression_mu0_1",
            LoadingKind::UniaxialCompression,
            160.0,
            160.0,
            150.0,
            26.8,
        ),
        (
            "table1_compression_mu0_2",
            LoadingKind::UniaxialCompression,
            160.0,
            160.0,
            150.0,
            26.8,
        ),
    ];
    for (file, kind, length, depth, t, e) in cases {
        let s = load(&format!("calibration/{file}.toml"));
        assert_eq!(s.loading.kind, kind);
        let sp = &s.specimen;
        assert_eq!(
            (sp.length_mm, sp.depth_mm, sp.thickness_mm),
            (length, depth, t)
        );
        assert_eq!(s.concrete.e_gpa, e);
        assert!(s.reinforcement.is_empty());
        // the runs stop within 1 % strain of the block's height (past the peak and, for Table 1
        // compression since session 16, past a first failure the block can stand: 1.5 mm)
        // the platen study: the bonded block's scenario but for its name and platens
        if let Some(mu) = s.loading.platen_friction {
            let bonded = load("calibration/table1_compression.toml");
            let case = rcdem::validate::cases::platen_cases()
                .into_iter()
                .find(|c| c.id == file)
                .expect("a validation case of the platen study");
            assert!(
                matches!(case.kind, rcdem::validate::cases::CaseKind::Calibration {
                    platen_friction: Some(m), ..
                } if m == mu),
                "{file}: the case's μ_p is the file's"
            );
            let mut same = s.clone();
            same.name = bonded.name.clone();
            same.loading.platen_friction = None;
            let text = |x: &Scenario| toml::to_string(x).expect("a scenario serializes");
            assert_eq!(
                text(&same),
                text(&bonded),
                "{file} differs from table1_compression"
            );
        }
        assert!(
            s.solver.max_deflection_mm <= 0.01 * depth,
            "{file}: {}",
            s.solver.max_deflection_mm
        );
        let plates = s.plate_specs();
        let got: Vec<_> = plates
            .iter()
            .map(|p| (p.face, p.role, p.x_centre_mm, p.width_mm))
            .collect();
        assert_eq!(
            got,
            vec![
                (Face::Bottom, PlateRole::Support, length / 2.0, length),
                (Face::Top, PlateRole::Load, length / 2.0, length),
            ]
        );
    }
}

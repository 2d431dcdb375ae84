//! The packing decides the elastic modulus (SPEC §4): on the Table 1 calibration block the
//! modulus from one linear solve through the global system must be E/E_c ∈ [1.1, 1.4]
//! (the paper: 34.7/26.8 = 1.29).

use rcdem::scenario::Scenario;
use std::path::Path;

#[test]
fn table1_tension_block_has_the_papers_modulus_ratio() {
    let s = Scenario::load(Path::new("scenarios/calibration/table1_tension.toml")).unwrap();
    let (_, _, mut model) = rcdem::job::prepare(&s).unwrap();
    let p = 1000.0; // N, pulling the top plate
    let u = rcdem::implicit::linear::solve_linear(&mut model, p).unwrap();
    let elongation = model.deflection.value(&u);
    assert!(elongation > 0.0);
    let (b, h, t) = (
        s.specimen.length_mm,
        s.specimen.depth_mm,
        s.specimen.thickness_mm,
    );
    let e = (p / (b * t)) / (elongation / h);
    let ratio = e / (s.concrete.e_gpa * 1e3);
    eprintln!("E = {:.1} GPa, E/E_c = {ratio:.3}", e / 1e3);
    assert!((1.1..=1.4).contains(&ratio), "E/E_c = {ratio:.3}");
}

//! Bažant's size effect law fit (`validate::size_effect`) against exact answers: points on a
//! known law give back its B f_t and d₀; a strength that does not fall with size, or falls
//! faster than LEFM, has no fit; the report's row carries d₀ and each beam's β.

use approx::assert_relative_eq;
use rcdem::validate::check::{Measured, Verdict};
use rcdem::validate::shear::size_law_check;
use rcdem::validate::size_effect::{fit, SizeEffectFit};

#[test]
fn points_on_a_law_give_back_its_constants() {
    let law = SizeEffectFit {
        b_ft_mpa: 3.2,
        d0_mm: 22.6,
    };
    let pts: Vec<(f64, f64)> = [40.64, 60.96, 81.28]
        .iter()
        .map(|&d| (d, law.v(d)))
        .collect();
    let f = fit(&pts).unwrap();
    assert_relative_eq!(f.b_ft_mpa, 3.2, max_relative = 1e-12);
    assert_relative_eq!(f.d0_mm, 22.6, max_relative = 1e-12);
    assert_relative_eq!(f.beta(45.2), 2.0, max_relative = 1e-12);
    // the limits: v(0) = B f_t, and v ∝ d^(-1/2) for d ≫ d₀
    assert_relative_eq!(f.v(0.0), 3.2, max_relative = 1e-12);
    assert_relative_eq!(f.v(1e6) / f.v(4e6), 2.0, max_relative = 1e-4);
    // two depths: the line through them
    let two = fit(&pts[..2]).unwrap();
    assert_relative_eq!(two.d0_mm, 22.6, max_relative = 1e-12);
}

#[test]
fn no_fit_without_a_size_effect_or_beyond_lefm() {
    // no size effect: A = 0
    assert!(fit(&[(40.0, 2.0), (80.0, 2.0)]).is_none());
    // strength rising with size
    assert!(fit(&[(40.0, 1.8), (80.0, 2.0)]).is_none());
    // a fall steeper than d^(-1/2): 1/v² through the origin or below it
    assert!(fit(&[(40.0, 2.0), (80.0, 2.0 / 2f64.sqrt() * 0.9)]).is_none());
    // one depth, or two points at the same depth, or a non-positive strength
    assert!(fit(&[(40.0, 2.0)]).is_none());
    assert!(fit(&[(40.0, 2.0), (40.0, 1.9)]).is_none());
    assert!(fit(&[(40.0, 2.0), (80.0, 0.0)]).is_none());
}

#[test]
fn the_report_row_gives_d0_and_every_beta() {
    let law = SizeEffectFit {
        b_ft_mpa: 3.0,
        d0_mm: 30.0,
    };
    let v: Vec<(f64, Option<f64>)> = [40.64, 60.96, 81.28]
        .iter()
        .map(|&d| (d, Some(law.v(d))))
        .collect();
    let c = size_law_check(&v, &["cmd".to_string()]);
    assert_eq!(c.verdict, Verdict::Info);
    let Measured::Value(d0) = c.measured else {
        panic!("{:?}", c.measured)
    };
    assert_relative_eq!(d0, 30.0, max_relative = 1e-9);
    assert!(c.detail.contains("B f_t = 3.000 MPa"), "{}", c.detail);
    assert!(
        c.detail.contains("d = 60.96 mm: β = d/d₀ = 2.03"),
        "{}",
        c.detail
    );
    assert_eq!(c.commands, vec!["cmd".to_string()]);
    // a depth without a mean: no value, and why
    let missing = size_law_check(
        &[(40.64, Some(1.9)), (60.96, None), (81.28, Some(1.5))],
        &[],
    );
    assert!(
        matches!(missing.verdict, Verdict::NoData(_)),
        "{:?}",
        missing.verdict
    );
    // no size effect: no fit, and why
    let flat = size_law_check(&[(40.64, Some(1.9)), (60.96, Some(1.9))], &[]);
    let Verdict::NoData(why) = flat.verdict else {
        panic!("{:?}", flat.verdict)
    };
    assert!(why.contains("v must fall with d"), "{why}");
}

//! Numbers read off synthetic load–deflection curves and crack states, against hand-computed
//! values: load at a deflection, work (trapezoids), cracking load, ductility ratio, the
//! calibration unit conversions, beam theory, and the crack indicators of the shear beams.

mod common;
use common::curve;
use rcdem::record::StepRecord;
use rcdem::validate::bosco::beam_stiffness;
use rcdem::validate::calibration::{fracture_energy_n_per_m, modulus_gpa, stress_mpa};
use rcdem::validate::elastic::poisson;
use rcdem::validate::metrics::{
    cracking_load, cracking_point, ductility_ratio, load_at_deflection, max_deflection, peak,
    stiffness_loss_point, work_under_plate_control, work_up_to,
};
use rcdem::validate::readback::ContactState;
use rcdem::validate::shear::{
    crack_indicators, cracks, diagonal_band, load_support_line_deg, nominal_shear_mpa,
    principal_inclination, regions, CrackReading,
};

#[test]
fn load_and_work_along_a_path_with_a_snap_back() {
    // rise to 10 kN at 0.1 mm, snap back to 0.09 mm at 6 kN, then on to 4 kN at 0.5 mm
    let r = curve(&[(0.1, 10.0), (0.09, 6.0), (0.5, 4.0)]);
    assert_eq!(peak(&r), Some((10.0, 0.1)));
    assert!((load_at_deflection(&r, 0.05).unwrap() - 5.0).abs() < 1e-12);
    // 0.3 mm is reached on the last segment: 6 + (0.21/0.41)(4 − 6)
    let p = load_at_deflection(&r, 0.3).unwrap();
    assert!((p - (6.0 - 2.0 * 0.21 / 0.41)).abs() < 1e-12, "{p}");
    assert_eq!(load_at_deflection(&r, 0.6), None);
    // work to 0.1 mm: the triangle 0.5 · 10 · 0.1 = 0.5 J
    assert!((work_up_to(&r, 0.1).unwrap() - 0.5).abs() < 1e-12);
    // to 0.5 mm: 0.5 − 0.5 (10 + 6) 0.01 + 0.5 (6 + 4) 0.41 = 0.5 − 0.08 + 2.05
    assert!((work_up_to(&r, 0.5).unwrap() - 2.47).abs() < 1e-12);
    assert_eq!(max_deflection(&r), 0.5);
}

#[test]
fn work_under_plate_control_drops_at_a_snap_back() {
    // rise to 10 kN at 0.1 mm, snap back to 0.06 mm at 4 kN, return on the softening branch to
    // 0.16 mm at 1 kN, through 0.1 mm at 4 − (0.04/0.1) · 3 = 2.8 kN
    let r = curve(&[(0.1, 10.0), (0.06, 4.0), (0.16, 1.0)]);
    // a plate-controlled test: 0.5 · 10 · 0.1, the drop from 10 to 2.8 kN at 0.1 mm (no area),
    // then the branch from (0.1, 2.8) to (0.16, 1): 0.5 (2.8 + 1) 0.06
    let w = work_under_plate_control(&r);
    assert!((w - (0.5 + 0.114)).abs() < 1e-12, "{w}");
    // the path's own work counts the snap-back with its sign and is smaller
    let along = work_up_to(&r, 0.16).unwrap();
    assert!((along - (0.5 - 0.5 * 14.0 * 0.04 + 0.5 * 5.0 * 0.1)).abs() < 1e-12);
    assert!(along < w);
    // without a snap-back it is the path's work
    let monotone = curve(&[(0.1, 10.0), (0.2, 5.0), (0.3, 0.0)]);
    let w = work_under_plate_control(&monotone);
    assert!((w - work_up_to(&monotone, 0.3).unwrap()).abs() < 1e-12);
    assert!((w - (0.5 + 0.75 + 0.25)).abs() < 1e-12);
    // a path that ends inside its snap-back adds nothing after the turn
    let cut = curve(&[(0.1, 10.0), (0.08, 6.0)]);
    assert!((work_under_plate_control(&cut) - 0.5).abs() < 1e-12);
}

#[test]
fn brittle_and_ductile_curves_are_told_apart() {
    // brittle: cracks at 12 kN, falls to 1 kN
    let brittle = curve(&[(0.1, 12.0), (0.12, 8.0), (0.2, 3.0), (0.3, 1.0)]);
    assert_eq!(cracking_load(&brittle), Some(12.0));
    assert!((ductility_ratio(&brittle).unwrap() - 1.0 / 12.0).abs() < 1e-12);
    // ductile: cracks at 12 kN, drops to 9, the bar carries 20 kN at 2 mm
    let ductile = curve(&[(0.1, 12.0), (0.11, 9.0), (1.0, 18.0), (2.0, 20.0)]);
    assert_eq!(cracking_load(&ductile), Some(12.0));
    assert!((ductility_ratio(&ductile).unwrap() - 20.0 / 12.0).abs() < 1e-12);
    // no drop of 10 %: the peak is the reference, a hardening curve ends at ratio 1
    let hardening = curve(&[(0.1, 12.0), (0.2, 11.5), (1.0, 14.0)]);
    assert_eq!(cracking_load(&hardening), None);
    assert_eq!(ductility_ratio(&hardening), Some(1.0));
}

#[test]
fn calibration_conversions() {
    // 98.56 kN over 160 × 150 mm = 4.107 MPa
    assert!((stress_mpa(98.56, 160.0, 150.0) - 4.10667).abs() < 1e-4);
    // 4578.6 kN/mm on a 160 mm high block: 4578.6e3 · 160 / 24000 MPa = 30.52 GPa
    assert!((modulus_gpa(4578.6, 160.0, 160.0, 150.0) - 30.524).abs() < 1e-3);
    // 0.0024 J over 0.16 × 0.15 m² = 0.1 N/m
    assert!((fracture_energy_n_per_m(0.0024, 160.0, 150.0) - 0.1).abs() < 1e-12);
    assert!((poisson(-0.19e-4, 1e-4) - 0.19).abs() < 1e-12);
}

#[test]
fn beam_theory_of_the_bosco_beam() {
    // mechanics.md §8.3: E 34.2 GPa, ν 0.19, S 600, h 100, b 150 → ≈ 88 kN/mm (95 bending only)
    let k = beam_stiffness(34_200.0, 0.19, 600.0, 100.0, 150.0) / 1e3;
    assert!((k - 88.0).abs() < 1.5, "{k}");
    let bending = 48.0 * 34_200.0 * 150.0 * 100.0_f64.powi(3) / 12.0 / 600.0_f64.powi(3) / 1e3;
    assert!((bending - 95.0).abs() < 0.5, "{bending}");
}

#[test]
fn principal_axis_of_points_on_lines() {
    let line = |angle: f64| -> Vec<([f64; 2], f64)> {
        let (c, s) = (angle.to_radians().cos(), angle.to_radians().sin());
        (0..10)
            .map(|k| ([10.0 + c * k as f64, 5.0 + s * k as f64], 1.0 + k as f64))
            .collect()
    };
    for a in [0.0, 30.0, 45.0, 90.0] {
        let got = principal_inclination(&line(a)).unwrap();
        assert!((got - a).abs() < 1e-9, "{a}: {got}");
    }
    // a line falling to the right has the same inclination
    assert!((principal_inclination(&line(-40.0)).unwrap() - 40.0).abs() < 1e-9);
    assert_eq!(principal_inclination(&line(10.0)[..1]), None);
}

#[test]
fn a_diagonal_crack_in_a_shear_span_is_recognised() {
    // beam 365.76 long, span 284.48, load spacing 40.64: shear spans [40.64, 162.56], [203.2, 325.12]
    let r = regions(365.76, 284.48, 40.64);
    assert!((r[0].0 - 40.64).abs() < 1e-9 && (r[0].1 - 162.56).abs() < 1e-9);
    assert!((r[2].0 - 203.2).abs() < 1e-9 && (r[2].1 - 325.12).abs() < 1e-9);
    let c = |x: f64, y: f64, opening: f64| ContactState {
        x: [x, y],
        damage: 1.0,
        opening,
    };
    // a 35° crack in the right shear span, wide; a narrow vertical flexural crack at mid-span
    let mut contacts: Vec<ContactState> = (0..20)
        .map(|k| {
            let t = k as f64 * 2.0;
            c(
                230.0 + t * 35.0_f64.to_radians().cos(),
                5.0 + t * 35.0_f64.to_radians().sin(),
                0.05,
            )
        })
        .collect();
    contacts.extend((0..10).map(|k| c(182.88, 2.0 + 3.0 * k as f64, 0.01)));
    contacts.push(c(100.0, 20.0, 0.0)); // uncracked contact in the other span
    let reading = CrackReading {
        y_above: None,
        y_web: 0.0,
        link: 7.2,
    };
    let ind = crack_indicators(&contacts, &r, &reading).unwrap();
    assert_eq!(ind.inclination_above_deg, None);
    assert!((ind.main_crack_deg.unwrap() - 35.0).abs() < 1e-6);
    // a splitting crack along the bar (y = 3 mm) from the foot of the diagonal toward the
    // support tilts the principal axis of the span; above y = 4 mm the diagonal alone remains
    contacts.extend((1..=25).map(|k| c(230.0 - 1.0 * k as f64, 3.0, 0.05)));
    let reading = CrackReading {
        y_above: Some(4.0),
        y_web: 4.0,
        link: 7.2,
    };
    let split = crack_indicators(&contacts, &r, &reading).unwrap();
    assert!(split.inclination_deg.unwrap() < 30.0, "{split:?}");
    assert!((split.inclination_above_deg.unwrap() - 35.0).abs() < 1e-6);
    assert!((split.main_crack_deg.unwrap() - 35.0).abs() < 1e-6);
    // a second, narrower vertical crack in the web of the same span, 60 mm from the diagonal:
    // the principal axis of both lies between them; the main crack is still the diagonal
    contacts.extend((0..12).map(|k| c(300.0, 6.0 + 2.0 * k as f64, 0.04)));
    let two = crack_indicators(&contacts, &r, &reading).unwrap();
    assert!(two.inclination_above_deg.unwrap() < 20.0, "{two:?}");
    assert!((two.main_crack_deg.unwrap() - 35.0).abs() < 1e-6, "{two:?}");
    let b = two.main_crack_box.unwrap();
    assert!(b[0] >= 230.0 - 1e-9 && b[1] < 262.0, "{b:?}");
    assert!((two.main_crack_opening - 20.0 * 0.05).abs() < 1e-12);
    assert!(
        (ind.shear_share - 1.0 / 1.1).abs() < 1e-12,
        "{}",
        ind.shear_share
    );
    assert!((ind.inclination_deg.unwrap() - 35.0).abs() < 1e-6);
    assert_eq!((ind.damaged_shear, ind.damaged_moment), (21, 10));
    // single linkage: two chains 10 apart with a link of 3 are two cracks, the wider first
    let chain = |x0: f64, n: usize, w: f64| -> Vec<([f64; 2], f64)> {
        (0..n).map(|k| ([x0, 2.0 * k as f64], w)).collect()
    };
    let mut pts = chain(0.0, 5, 1.0);
    pts.extend(chain(10.0, 4, 2.0));
    let found = cracks(&pts, 3.0);
    assert_eq!(found.len(), 2);
    assert_eq!((found[0].points.len(), found[0].opening), (4, 8.0));
    assert_eq!(cracks(&pts, 10.5).len(), 1);
    // v = (P/2)/(b d): 6.6 kN on 38.1 × 40.64 mm → 2.131 MPa
    assert!((nominal_shear_mpa(6.6, 38.1, 40.64) - 2.1313).abs() < 1e-3);
}

#[test]
fn stalled_runs_are_recognised() {
    use rcdem::validate::metrics::{stall, Stall};
    let rec = |step: usize, d: f64, p: f64, damaged: usize| StepRecord {
        step,
        deflection_mm: d,
        load_kn: p,
        damaged_contacts: damaged,
        ..StepRecord::default()
    };
    // peak 11 kN at 0.13 mm (step 3), then back to the origin with 19 damaged contacts, wandering
    let mut r = vec![
        rec(1, 0.1, 9.0, 0),
        rec(2, 0.12, 10.5, 10),
        rec(3, 0.13, 11.0, 18),
        rec(4, 0.12, 9.0, 19),
    ];
    r.extend((5..100).map(|k| rec(k, 0.001 * (k % 7) as f64, 0.1 * (k % 7) as f64, 19)));
    match stall(&r) {
        Some(Stall::Unloaded {
            peak_step: 3,
            from_step,
            frozen_steps,
            damaged: 19,
        }) => {
            assert_eq!(from_step, 5);
            assert_eq!(frozen_steps, 95);
        }
        other => panic!("{other:?}"),
    }
    assert!(stall(&r)
        .unwrap()
        .to_string()
        .contains("unloaded elastically"));
    // a crawl: 300 steps within 0.1 % of 13.2 kN and 0.16 mm
    let c: Vec<StepRecord> = (1..=300)
        .map(|k| rec(k, 0.16 + 1e-7 * k as f64, 13.2 + 1e-6 * k as f64, 16))
        .collect();
    assert_eq!(stall(&c), Some(Stall::Crawl { steps: 200 }));
    // a softening curve that went on to 0.5 mm is no stall
    let s: Vec<StepRecord> = (1..=300)
        .map(|k| rec(k, 0.002 * k as f64, 10.0 * (-(k as f64) / 50.0).exp(), k))
        .collect();
    assert_eq!(stall(&s), None);
}

#[test]
fn first_peak_is_the_maximum_before_the_first_drop() {
    // rises to 11.9, snaps back to 11.0 (−7.6 %), rises again to 13.2
    let loads = [5.0, 10.0, 11.9, 11.0, 12.0, 13.2, 2.0];
    let pts: Vec<(f64, f64)> = loads
        .iter()
        .enumerate()
        .map(|(i, &l)| (0.01 * (i + 1) as f64, l))
        .collect();
    let r = curve(&pts);
    assert_eq!(rcdem::validate::metrics::first_peak(&r, 0.02), Some(11.9));
    assert_eq!(rcdem::validate::metrics::first_peak(&r, 0.10), Some(13.2));
    let rising = curve(&[(0.1, 1.0), (0.2, 2.0), (0.3, 3.0)]);
    assert_eq!(rcdem::validate::metrics::first_peak(&rising, 0.02), None);
}

/// The rigid-plastic load of AE5 (2Φ5, f_y 569 MPa, bar 10 mm above the soffit of the 100 mm
/// beam, span 600 mm, f_c 91.2 MPa, b = 150 mm) by hand: T = 2·π·25/4·569 = 22,345 N,
/// a = T/(0.85·91.2·150) = 1.922 mm, P_u = 4·T·(90 − 0.961)/600 = 13,264 N.
#[test]
fn plastic_load_of_ae5_by_hand() {
    let s = rcdem::scenario::Scenario::load(std::path::Path::new("scenarios/bosco_1990/ae5.toml"))
        .unwrap();
    assert_eq!(s.specimen.thickness_mm, 150.0);
    let t = 2.0 * std::f64::consts::PI * 25.0 / 4.0 * 569.0;
    let a = t / (0.85 * 91.2 * 150.0);
    let expected = 4.0 * t * (90.0 - a / 2.0) / 600.0;
    assert!((expected - 13_264.0).abs() < 1.0, "{expected}");
    let p_u = rcdem::validate::bosco::plastic_load(&s).unwrap();
    assert!((p_u / expected - 1.0).abs() < 1e-12, "{p_u} vs {expected}");
    let plain =
        rcdem::scenario::Scenario::load(std::path::Path::new("scenarios/bosco_1990/ae0.toml"))
            .unwrap();
    assert!(rcdem::validate::bosco::plastic_load(&plain).is_none());
}

#[test]
fn the_load_to_support_line_of_the_shear_beams() {
    // d = 60.96 mm: span 426.72 mm, load points d apart, depth 1.25 d, bar axis 0.25 d above the
    // bottom: a shear span of 3 d over a height of d, atan(1/3)
    let d = 60.96;
    let a = load_support_line_deg(7.0 * d, d, 1.25 * d, 0.25 * d);
    assert!((a - (1.0f64 / 3.0).atan().to_degrees()).abs() < 1e-9, "{a}");
    // a square shear span: 45°
    assert!((load_support_line_deg(300.0, 100.0, 110.0, 10.0) - 45.0).abs() < 1e-9);
}

#[test]
fn the_diagonal_band_keeps_a_crack_along_the_load_support_line_and_leaves_out_splitting_and_flexure(
) {
    let d = 60.96;
    let (lo, hi) = diagonal_band(load_support_line_deg(7.0 * d, d, 1.25 * d, 0.25 * d));
    let diagonal = |deg: f64| (lo..=hi).contains(&deg);
    // d = 60.96 mm seed 1: a crack from the load plate to the support, 18.6°; d = 40.64 mm: 37°
    assert!(diagonal(18.6) && diagonal(37.0), "{lo}–{hi}");
    // a splitting crack along the bar (closer to 0° than to the 18.4° line) and a flexural crack
    assert!(!diagonal(9.0) && !diagonal(80.0), "{lo}–{hi}");
    assert!((lo - 9.22).abs() < 0.01 && hi == 70.0, "{lo}–{hi}");
}

#[test]
fn cracking_shows_as_a_loss_of_stiffness_where_the_load_does_not_drop() {
    // elastic at 100 kN/mm to 0.1 mm; secant 90 kN/mm at 0.2 mm (18 kN: 10 % below exactly,
    // not more), 80 kN/mm at 0.3 mm (24 kN): the first record more than 10 % below the line
    let r = curve(&[
        (0.1, 10.0),
        (0.2, 18.0),
        (0.3, 24.0),
        (1.0, 40.0),
        (1.01, 18.0),
    ]);
    assert_eq!(stiffness_loss_point(&r, 0.1), Some((24.0, 0.3)));
    // the first 10 % drop below the running maximum is the collapse at 40 kN
    assert_eq!(cracking_point(&r), Some((40.0, 1.0)));
    // a response on its elastic line has not cracked
    assert_eq!(
        stiffness_loss_point(&curve(&[(0.1, 10.0), (0.2, 20.0)]), 0.1),
        None
    );
    // the initial stiffness comes from the first positive deflection (a first record that moved
    // back a little gave none)
    let back = curve(&[(-0.001, 0.05), (0.1, 10.0), (0.3, 24.0)]);
    assert_eq!(stiffness_loss_point(&back, 0.1), Some((24.0, 0.3)));
}

//! The report's explicit-against-implicit rows (SPEC §6: stiffness within 0.5 %, peak within
//! 3 %, every seed) on synthetic curves, through `validate::analyse` (which pairs the explicit
//! case with the implicit case of the same scenario), and the note that says where the two
//! paths part when a peak misses.

mod common;
use rcdem::record::StepRecord;
use rcdem::validate::cases::{explicit_cases, full_cases, Case};
use rcdem::validate::check::{Measured, Verdict};
use rcdem::validate::cross_check::parting;
use rcdem::validate::reference::References;
use rcdem::validate::runs::SeedRun;
use std::path::Path;

/// A record: step, deflection (mm), load (kN), control, snap-back flag, damaged contacts,
/// dissipated energy (J).
fn rec(step: usize, d: f64, p: f64, control: &str, snap: u8, damaged: usize, w: f64) -> StepRecord {
    StepRecord {
        step,
        control: control.to_string(),
        load_kn: p,
        deflection_mm: d,
        snap_back: snap,
        damaged_contacts: damaged,
        dissipated_j: w,
        ..StepRecord::default()
    }
}

/// An implicit block curve (μm-sized deflections): elastic to 100 kN at 20 μm, a snap-back to
/// 85 kN at 18 μm, re-hardening to its peak `peak` kN at 26 μm, then the fall.
fn implicit_curve(peak: f64) -> Vec<StepRecord> {
    let lp = "load_point";
    vec![
        rec(1, 0.010, 50.0, lp, 0, 0, 0.0),
        rec(2, 0.020, 100.0, lp, 0, 2, 0.001),
        rec(3, 0.019, 92.0, "dissipation", 1, 3, 0.002),
        rec(4, 0.018, 85.0, "dissipation", 1, 4, 0.004),
        rec(5, 0.021, 95.0, lp, 0, 5, 0.006),
        rec(6, 0.024, 110.0, lp, 0, 8, 0.010),
        rec(7, 0.026, peak, lp, 0, 12, 0.020),
        rec(8, 0.025, 0.5 * peak, "dissipation", 1, 40, 0.3),
        rec(9, 0.030, 2.0, "dissipation", 0, 60, 1.0),
    ]
}

/// An explicit curve of the same block: elastic, a dynamic jump at 20 μm, re-hardening to its
/// peak `peak` kN at 24 μm, then the collapse in another jump.
fn explicit_curve(peak: f64) -> Vec<StepRecord> {
    let d = "displacement";
    vec![
        rec(1, 0.010, 50.0, d, 0, 0, 0.0),
        rec(2, 0.020, 100.0, d, 0, 2, 0.001),
        rec(3, 0.0205, 90.0, "dynamic", 0, 9, 0.031),
        rec(4, 0.022, 100.0, d, 0, 9, 0.032),
        rec(5, 0.024, peak, d, 0, 11, 0.040),
        rec(6, 0.0245, 3.0, "dynamic", 0, 60, 1.0),
    ]
}

fn seed_run(case: &Case, seed: u64, records: Vec<StepRecord>) -> SeedRun {
    common::seed_run(case, seed, records, true)
}

fn cases() -> Vec<Case> {
    let implicit = full_cases()
        .into_iter()
        .find(|c| c.id == "table1_tension")
        .unwrap();
    vec![implicit, explicit_cases().remove(0)]
}

/// The two cross-check rows of a report over two seeds with the given explicit peaks (the
/// implicit peaks are 120 kN), and the report's notes.
fn rows(explicit_peaks: [f64; 2]) -> (Vec<rcdem::validate::check::Check>, Vec<String>) {
    let cases = cases();
    let mut runs = Vec::new();
    for (k, seed) in [1u64, 2].into_iter().enumerate() {
        runs.push(seed_run(&cases[0], seed, implicit_curve(120.0)));
        runs.push(seed_run(&cases[1], seed, explicit_curve(explicit_peaks[k])));
    }
    let r = common::analyse_in_temp(
        &format!("solver-cross-check-{}", explicit_peaks[0]),
        &cases,
        &runs,
    );
    let checks: Vec<_> = r
        .checks
        .into_iter()
        .filter(|c| c.quantity.contains("explicit / implicit"))
        .collect();
    let notes = r
        .whys
        .iter()
        .filter(|w| w.quantity.contains("explicit / implicit"))
        .map(|w| w.text.clone())
        .collect();
    (checks, notes)
}

#[test]
fn peaks_within_three_percent_pass_and_a_seed_outside_misses_with_where_the_paths_part() {
    let (checks, notes) = rows([118.0, 123.0]);
    assert_eq!(checks.len(), 2);
    assert_eq!(
        checks[1].quantity,
        "tension block: explicit / implicit peak load, same packing"
    );
    // the same first step: stiffness ratio 1
    assert_eq!(checks[0].measured, Measured::Value(1.0));
    assert_eq!(checks[0].verdict, Verdict::Pass);
    let Measured::Value(m) = checks[1].measured else {
        panic!("{:?}", checks[1].measured)
    };
    assert!((m - (118.0 + 123.0) / 240.0).abs() < 1e-12, "{m}");
    assert_eq!(checks[1].verdict, Verdict::Pass);
    assert!(notes.is_empty(), "{notes:?}");

    // seed 1 at -5 %, seed 2 at +1.7 %: the mean (-1.7 %) is within 3 %, seed 1 is not
    let (checks, notes) = rows([114.0, 122.0]);
    let Measured::Value(m) = checks[1].measured else {
        panic!("{:?}", checks[1].measured)
    };
    assert!((m - (114.0 + 122.0) / 240.0).abs() < 1e-12, "{m}");
    assert_eq!(checks[1].verdict, Verdict::Miss);
    assert!(
        checks[1].detail.contains("seed 1 outside it"),
        "{}",
        checks[1].detail
    );
    assert_eq!(notes.len(), 1);
    let n = &notes[0];
    // only the seed outside is described
    assert!(n.contains("seed 1:") && !n.contains("seed 2:"), "{n}");
    assert!(n.contains("snaps back before its peak from 100.00 kN at δ = 20.00 μm (step 2) to 85.00 kN at 18.00 μm"), "{n}");
    assert!(n.contains("jumps at δ = 20.00 μm → 20.50 μm (step 3: 100.00 → 90.00 kN, damaged contacts 2 → 9, dissipated +0.0300 J"), "{n}");
    // at the explicit peak's 24 μm the implicit path (re-hardening) carries 110 kN
    assert!(
        n.contains("δ = 24.00 μm, the two carry 114.00 kN (explicit) and 110.00 kN"),
        "{n}"
    );
    assert!(
        n.contains("jumps again at δ = 24.50 μm (114.00 → 3.00 kN)"),
        "{n}"
    );
    assert!(
        n.contains("against 120.00 kN at 26.00 μm (implicit, -5.0 %)"),
        "{n}"
    );
}

#[test]
fn parting_without_snap_back_or_jump_says_so() {
    let imp: Vec<StepRecord> = implicit_curve(120.0)
        .into_iter()
        .map(|r| StepRecord { snap_back: 0, ..r })
        .collect();
    let exp: Vec<StepRecord> = explicit_curve(110.0)
        .into_iter()
        .map(|r| StepRecord {
            control: "displacement".into(),
            ..r
        })
        .collect();
    let n = parting(&imp, &exp).unwrap();
    assert!(n.contains("does not snap back before its peak"), "{n}");
    assert!(n.contains("no dynamic jump before its peak"), "{n}");
    assert!(!n.contains("jumps again"), "{n}");
    assert!(parting(&[], &exp).is_none());
}

/// The explicit AE0 beam (`explicit_beam_cases`) is checked against the implicit AE0 in the Bosco
/// section, and adds no Table 2 rows and no column of the Table 2 figure of its own.
#[test]
fn the_explicit_beam_is_checked_against_its_implicit_beam_only() {
    use rcdem::validate::cases::{bosco_cases, explicit_beam_cases};
    let ae0 = bosco_cases().into_iter().find(|c| c.id == "ae0").unwrap();
    let ex = explicit_beam_cases().remove(0);
    assert_eq!(ex.id, "ae0_explicit");
    assert!(full_cases().contains(&ex));
    let cases = vec![ae0.clone(), ex.clone()];
    let mut runs = Vec::new();
    for seed in [1u64, 2] {
        runs.push(seed_run(&ae0, seed, implicit_curve(120.0)));
        runs.push(seed_run(&ex, seed, explicit_curve(121.0)));
    }
    let r = common::analyse_in_temp("beam-cross-check", &cases, &runs);
    let rows: Vec<_> = r
        .checks
        .iter()
        .filter(|c| c.quantity.contains("explicit / implicit"))
        .collect();
    assert_eq!(rows.len(), 2, "{rows:#?}");
    assert_eq!(
        rows[1].quantity,
        "AE0, K = 0.001: explicit / implicit peak load, same packing"
    );
    assert!(rows[1].section.starts_with("Bosco"), "{}", rows[1].section);
    assert_eq!(rows[1].verdict, Verdict::Pass);
    // the Table 2 rows once, from the implicit beam
    let table2 = r
        .checks
        .iter()
        .filter(|c| c.quantity == "AE0, K = 0.001: peak load vs the paper's model")
        .count();
    assert_eq!(table2, 1);
    assert_eq!(
        rcdem::validate::summary_figures::peak_columns(
            &cases,
            &runs,
            &References::load(Path::new("validation/reference")).unwrap()
        )
        .len(),
        1
    );
}

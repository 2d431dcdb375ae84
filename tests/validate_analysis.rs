//! The analysis of finished runs on synthetic curves (no solver): the Bosco checks against
//! Table 2, the brittle/ductile verdicts, the K = 5 comparison, and NO DATA for a run that
//! stopped before its peak.

mod common;
use common::curve;
use rcdem::validate::cases::{bosco_cases, Case};
use rcdem::validate::check::Verdict;
use rcdem::validate::runs::SeedRun;
use rcdem::validate::ValidationReport;

fn seed_run(case: &Case, seed: u64, points: &[(f64, f64)], completed: bool) -> SeedRun {
    common::seed_run(case, seed, curve(points), completed)
}

fn report(tag: &str, cases: &[Case], runs: &[SeedRun]) -> ValidationReport {
    common::analyse_in_temp(&format!("validate-analysis-{tag}"), cases, runs)
}

fn verdict(r: &ValidationReport, quantity: &str) -> Verdict {
    r.checks
        .iter()
        .find(|c| c.quantity == quantity)
        .unwrap_or_else(|| {
            panic!(
                "no {quantity} in {:#?}",
                r.checks.iter().map(|c| &c.quantity).collect::<Vec<_>>()
            )
        })
        .verdict
        .clone()
}

#[test]
fn bosco_peaks_ductility_and_bond_against_table_2() {
    let cases = bosco_cases();
    let get = |id: &str| cases.iter().find(|c| c.id == id).unwrap().clone();
    let (ae4, ae8, ae8_k5) = (get("ae4"), get("ae8"), get("ae8_k5"));
    // AE4: cracks at 12.0 / 11.6 kN (mean 11.8: within 10 % of 11.7 and 15 % of 11.8), brittle
    let ae4_curve = |p: f64| vec![(0.13, p), (0.15, 0.5 * p), (0.6, 0.4 * p), (2.0, 0.3 * p)];
    // AE8: cracks at 14 kN, the bar carries 26.5 / 27.5 kN at 2 mm: ductile; K = 5 higher at 1 mm
    let ae8_curve =
        |p: f64, k: f64| vec![(0.15, 14.0), (0.16, 11.0), (1.0, k * (p - 1.0)), (2.0, p)];
    let runs = vec![
        seed_run(&ae4, 1, &ae4_curve(12.0), true),
        seed_run(&ae4, 2, &ae4_curve(11.6), true),
        seed_run(&ae8, 1, &ae8_curve(26.5, 1.0), true),
        seed_run(&ae8, 2, &ae8_curve(27.5, 1.0), true),
        seed_run(&ae8_k5, 1, &ae8_curve(30.0, 1.05), true),
        seed_run(&ae8_k5, 2, &ae8_curve(30.6, 1.05), true),
    ];
    let r = report("bosco", &[ae4, ae8, ae8_k5], &runs);
    assert_eq!(
        verdict(&r, "AE4, K = 0.001: peak load vs the paper's model"),
        Verdict::Pass
    );
    assert_eq!(
        verdict(&r, "AE4, K = 0.001: peak load vs the test"),
        Verdict::Pass
    );
    assert_eq!(
        verdict(&r, "AE4, K = 0.001: final load / cracking load (brittle)"),
        Verdict::Pass
    );
    // AE8 mean peak 27.0: on the paper's model, 4.9 % under the test
    assert_eq!(
        verdict(&r, "AE8, K = 0.001: peak load vs the paper's model"),
        Verdict::Pass
    );
    assert_eq!(
        verdict(&r, "AE8, K = 0.001: final load / cracking load (ductile)"),
        Verdict::Pass
    );
    // K = 5: 30.3 on average, the paper's 30.3
    assert_eq!(
        verdict(&r, "AE8, K = 5: peak load vs the paper's model"),
        Verdict::Pass
    );
    assert_eq!(
        verdict(&r, "AE8: K = 5 over K = 0.001 after cracking"),
        Verdict::Pass
    );
    let bond = r
        .checks
        .iter()
        .find(|c| c.quantity == "AE8: K = 5 over K = 0.001 after cracking")
        .unwrap();
    // loads at 1 mm: K = 0.001 mean 26.0, K = 5 mean 1.05 × 29.3
    let ratio = bond.measured.value().unwrap();
    assert!((ratio - 1.05 * 29.3 / 26.0).abs() < 1e-9, "{ratio}");
}

#[test]
fn a_run_stopped_on_a_rising_load_has_no_peak_and_a_wrong_class_is_a_miss() {
    let cases = bosco_cases();
    let ae0 = cases.iter().find(|c| c.id == "ae0").unwrap().clone();
    let runs = vec![
        // still rising when it stopped, not completed: no peak
        seed_run(&ae0, 1, &[(0.1, 10.0), (0.15, 13.2), (0.16, 13.21)], false),
        // a plain beam that keeps its load (ductile) contradicts the paper: MISS
        seed_run(&ae0, 2, &[(0.1, 11.0), (0.2, 11.2), (2.0, 11.3)], true),
    ];
    let r = report("ae0", std::slice::from_ref(&ae0), &runs);
    let peak = r
        .checks
        .iter()
        .find(|c| c.quantity == "AE0, K = 0.001: peak load vs the paper's model")
        .unwrap();
    // seed 1 is left out; seed 2's 11.3 kN is within 10 % of 11.5
    assert_eq!(peak.verdict, Verdict::Pass);
    assert!(
        peak.detail.contains(
            "no data for seed 1: the run stopped while the load was still at its maximum"
        ),
        "{}",
        peak.detail
    );
    assert_eq!(
        verdict(&r, "AE0, K = 0.001: final load / cracking load (brittle)"),
        Verdict::Miss
    );
    assert!(r
        .whys
        .iter()
        .any(|w| w.quantity.starts_with("AE0, K = 0.001: final load")));
}

/// A run that did not complete has gone through its peak only if the load later fell below
/// 85 % of it (the drop of one more crack is not the peak); a completed run already at 1 %.
#[test]
fn an_incomplete_run_needs_a_real_drop_to_have_a_peak() {
    use rcdem::validate::calibration::{peak_reached, INCOMPLETE_POST_PEAK};
    let case = &bosco_cases()[0];
    let small_drop = [(0.0, 0.0), (0.1, 2.73), (0.11, 2.56)];
    let real_drop = [(0.0, 0.0), (0.1, 5.24), (0.12, 4.29)];
    const { assert!(2.56 / 2.73 > INCOMPLETE_POST_PEAK && 4.29 / 5.24 < INCOMPLETE_POST_PEAK) };
    assert!(!peak_reached(&seed_run(case, 1, &small_drop, false)));
    assert!(peak_reached(&seed_run(case, 1, &small_drop, true)));
    assert!(peak_reached(&seed_run(case, 1, &real_drop, false)));
}

/// An incomplete run whose load fell 14.5 % below its maximum and rose again (Bažant–Kazemi
/// d = 81.28 mm seed 2 at d417443: 8.18 kN, then 7.00 kN, then a tied arch) has no peak, and
/// the report says it re-hardened rather than that its load was still at its maximum.
#[test]
fn an_incomplete_run_that_re_hardened_says_so() {
    use rcdem::validate::bosco::peak_of;
    let case = &bosco_cases()[0];
    let run = seed_run(
        case,
        2,
        &[(0.0, 0.0), (0.75, 8.18), (0.68, 7.0), (0.73, 7.44)],
        false,
    );
    let why = peak_of(&run).unwrap_err();
    assert!(
        why.starts_with(
            "the run stopped after its load had fallen from its maximum so far (8.18 kN at step 2) \
             to 7.00 kN (0.856 of it, not below 0.85) and risen again to 7.44 kN"
        ),
        "{why}"
    );
    let rising = seed_run(case, 1, &[(0.1, 10.0), (0.15, 13.2)], false);
    assert!(peak_of(&rising)
        .unwrap_err()
        .starts_with("the run stopped while the load was still at its maximum so far (13.20 kN)"));
}

/// A K = 5 beam that cracks without a drop of its load (the stiff bond carries it) and whose
/// first 10 % drop is its collapse at its maximum (AE10 K = 5 seed 1: 40.84 kN at 1.37 mm,
/// then 18.2 kN): the bonds are still compared at 1 mm, since every run has left its initial
/// elastic line long before; a run that ends before it has cracked gives no comparison.
#[test]
fn the_bond_comparison_reads_cracking_from_the_stiffness_not_from_a_collapse() {
    let cases = bosco_cases();
    let get = |id: &str| cases.iter().find(|c| c.id == id).unwrap().clone();
    let (ae10, ae10_k5) = (get("ae10"), get("ae10_k5"));
    // K = 0.001: elastic to 13 kN at 0.15 mm, a drop, then rising on the bar to 41 kN at 2 mm
    let low = [(0.15, 13.0), (0.17, 11.0), (1.0, 29.5), (2.0, 41.0)];
    // K = 5: the same elastic line, cracks at 0.15 mm without a drop (secant 30 % below the
    // initial one by 0.3 mm), collapses at 1.37 mm
    let high = [
        (0.15, 13.0),
        (0.3, 18.2),
        (1.0, 33.9),
        (1.37, 40.8),
        (1.373, 18.2),
        (1.69, 22.0),
    ];
    let runs = vec![
        seed_run(&ae10, 1, &low, true),
        seed_run(&ae10, 2, &low, true),
        seed_run(&ae10_k5, 1, &high, false),
        seed_run(&ae10_k5, 2, &high, false),
    ];
    let r = report("bond-collapse", &[ae10.clone(), ae10_k5.clone()], &runs);
    let quantity = "AE10: K = 5 over K = 0.001 after cracking";
    assert_eq!(verdict(&r, quantity), Verdict::Pass);
    let c = r.checks.iter().find(|c| c.quantity == quantity).unwrap();
    let ratio = c.measured.value().unwrap();
    assert!((ratio - 33.9 / 29.5).abs() < 1e-9, "{ratio}");
    // ... and a K = 5 run that ends at 0.25 mm, before the comparison is past its cracking
    let short = [(0.15, 13.0), (0.2, 16.0), (0.25, 17.0)];
    let runs = vec![
        seed_run(&ae10, 1, &low, true),
        seed_run(&ae10_k5, 1, &short, false),
    ];
    let r = report("bond-short", &[ae10, ae10_k5], &runs);
    assert!(
        matches!(verdict(&r, quantity), Verdict::NoData(_)),
        "{:?}",
        verdict(&r, quantity)
    );
}

/// The cracking guard is applied at the deflection the bonds are compared at (1 mm), not at
/// the runs' end: runs that all reach 2 mm but of which one cracks (leaves its initial elastic
/// line by 10 %) only at 0.8 mm are not compared at 1 mm (1 < 1.5 × 0.8), although their end
/// (2 mm) is well past 1.5 × 0.8. A guard read at the runs' end would compare them.
#[test]
fn the_bond_comparison_guards_the_compared_deflection_not_the_runs_end() {
    let cases = bosco_cases();
    let get = |id: &str| cases.iter().find(|c| c.id == id).unwrap().clone();
    let (ae10, ae10_k5) = (get("ae10"), get("ae10_k5"));
    let early = [(0.15, 13.0), (0.17, 11.0), (1.0, 29.5), (2.0, 41.0)];
    // elastic (86.7 kN/mm) to 0.7 mm, then its secant falls 10.6 % below the line at 0.8 mm
    let late = [
        (0.15, 13.0),
        (0.7, 60.67),
        (0.8, 62.0),
        (1.0, 64.0),
        (2.0, 70.0),
    ];
    let quantity = "AE10: K = 5 over K = 0.001 after cracking";
    let runs = vec![
        seed_run(&ae10, 1, &early, true),
        seed_run(&ae10_k5, 1, &late, true),
    ];
    let r = report("bond-at", &[ae10.clone(), ae10_k5.clone()], &runs);
    match verdict(&r, quantity) {
        Verdict::NoData(why) => assert!(why.contains("δ = 1.000 mm"), "{why}"),
        v => panic!("compared although 1 mm is within 1.5 × the cracking at 0.8 mm: {v:?}"),
    }
    // the same K = 5 run cracking at 0.6 mm instead (1 ≥ 1.5 × 0.6) is compared
    let sooner = [
        (0.15, 13.0),
        (0.5, 43.33),
        (0.6, 46.0),
        (1.0, 64.0),
        (2.0, 70.0),
    ];
    let runs = vec![
        seed_run(&ae10, 1, &early, true),
        seed_run(&ae10_k5, 1, &sooner, true),
    ];
    let r = report("bond-at-sooner", &[ae10, ae10_k5], &runs);
    assert_eq!(verdict(&r, quantity), Verdict::Pass);
}

/// A compression block that stands after its first failure and carries more: σ_c is its
/// maximum, the first failure is read apart (the running maximum where the load first falls
/// 5 % below it); a block whose first failure is its collapse has both equal.
#[test]
fn a_compression_block_that_re_hardens_shows_its_first_failure_apart() {
    let cases = rcdem::validate::cases::calibration_cases();
    let case = cases
        .iter()
        .find(|c| c.id == "table1_compression")
        .unwrap()
        .clone();
    // 160 × 150 mm face: 2,400 kN is 100 MPa
    let standing = [
        (0.3, 1200.0),
        (0.55, 2400.0),
        (0.56, 2160.0),
        (1.0, 3600.0),
        (1.05, 100.0),
    ];
    let collapsing = [(0.3, 1200.0), (0.55, 2640.0), (0.56, 100.0)];
    let runs = vec![
        seed_run(&case, 1, &standing, true),
        seed_run(&case, 2, &collapsing, true),
    ];
    let r = report("first-failure", &[case], &runs);
    let value = |q: &str| {
        r.checks
            .iter()
            .find(|c| c.quantity.starts_with(q))
            .and_then(|c| c.measured.value())
            .unwrap_or_else(|| panic!("no value for {q}"))
    };
    // σ_c: mean of 150 and 110 MPa; the first failure: mean of 100 and 110 MPa
    assert!((value("σ_c = P_max") - 130.0).abs() < 1e-9);
    assert!((value("σ at the first failure") - 105.0).abs() < 1e-9);
    // the miss's note names the seed that stood after its first failure, and only that one
    let why = r
        .whys
        .iter()
        .find(|w| w.quantity.starts_with("σ_c"))
        .expect("σ_c misses (+45 %): a why-note");
    assert!(
        why.text
            .contains("seed 1 first fails at 100.0 MPa (+11.6 % of the paper's) and stands, then carries 150.0 MPa"),
        "{}",
        why.text
    );
    assert!(!why.text.contains("seed 2 first fails"), "{}", why.text);
}

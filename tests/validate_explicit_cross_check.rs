//! The validation's explicit cross-check of a tension block (session 20): a small block
//! (tests/data/validate_tension_cross_check.toml, Table 1(a) micro-properties) run by both
//! solvers through `validate::run_cases`, the explicit one as the paper's method
//! (`Case::with_solver`, `rcdem run --solver explicit`).
//!
//! Two independent paths through the same crack: the implicit one follows the snap-back after the
//! peak, the explicit plate cannot go back and the block drops dynamically. The energy the crack
//! dissipates must not depend on the path; the work under plate control of the explicit run
//! (whose plate only moves forward) must be its own external work; the implicit run's work under
//! plate control must account for what it dissipates, stores and would lose in the drop.

use rcdem::scenario::SolverKind;
use rcdem::validate::cases::{explicit_cases, full_cases, quick_cases, BlockTest, Case, CaseKind};
use rcdem::validate::check::{Target, Verdict};
use rcdem::validate::metrics::work_under_plate_control;
use rcdem::validate::runs::command;
use rcdem::validate::{run_cases, ValidateOptions};
use std::path::Path;

#[test]
fn the_explicit_case_runs_the_tension_block_with_the_explicit_solver() {
    let cases = explicit_cases();
    assert_eq!(cases.len(), 1);
    let c = &cases[0];
    assert_eq!(c.id, "table1_tension_explicit");
    assert_eq!(c.solver, Some(SolverKind::Explicit));
    assert!(c.explicit_cross_check());
    assert_eq!(
        command(
            c,
            2,
            Path::new("validation/runs/table1_tension_explicit/seed2")
        ),
        "rcdem run scenarios/calibration/table1_tension.toml --solver explicit --seed 2 \
         --out validation/runs/table1_tension_explicit/seed2"
    );
    // the scenario's own solver: no option
    let implicit = full_cases()
        .into_iter()
        .find(|c| c.id == "table1_tension")
        .expect("the tension case");
    assert_eq!(implicit.scenario, c.scenario);
    assert!(!implicit.explicit_cross_check());
    assert!(!command(&implicit, 1, Path::new("d")).contains("--solver"));
    // in the full validation and, beside its implicit case, in the quick one
    assert!(full_cases().iter().any(|f| f == c));
    let quick = quick_cases();
    assert!(quick.contains(c));
    assert!(quick.contains(&implicit));
}

#[test]
fn the_crack_dissipates_the_same_energy_under_both_solvers() {
    let tmp = std::env::temp_dir().join(format!("rcdem-validate-xcheck-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let opts = ValidateOptions {
        out_dir: tmp.join("runs"),
        report_path: tmp.join("report.md"),
        seeds: vec![1],
        ..ValidateOptions::default()
    };
    let implicit = Case::new(
        "tension_cross_check",
        "tests/data/validate_tension_cross_check.toml",
        CaseKind::Calibration {
            table: rcdem::validate::cases::Table::One,
            test: BlockTest::Tension,
            platen_friction: None,
        },
    );
    let explicit = Case {
        id: "tension_cross_check_explicit".into(),
        ..implicit.clone().with_solver(SolverKind::Explicit)
    };
    let report = run_cases(&opts, &[implicit, explicit]).expect("validation runs");
    assert_eq!(report.runs.len(), 2);
    let rows = |explicit: bool| {
        report
            .checks
            .iter()
            .filter(move |c| c.quantity.contains("explicit solver") == explicit)
    };
    let value = |explicit: bool, prefix: &str| {
        rows(explicit)
            .find(|c| c.quantity.starts_with(prefix))
            .unwrap_or_else(|| {
                panic!(
                    "no row {prefix} (explicit: {explicit}): {:#?}",
                    report.checks
                )
            })
            .measured
            .value()
            .unwrap_or_else(|| panic!("{prefix} (explicit: {explicit}) not measured"))
    };
    // the explicit rows are information beside the implicit targets
    assert!(rows(true).count() >= 4, "{:#?}", report.checks);
    assert!(rows(true).all(|c| c.target == Target::Info && c.verdict == Verdict::Info));
    assert!(rows(false)
        .filter(|c| c.quantity.starts_with("G_t"))
        .all(|c| matches!(c.verdict, Verdict::Pass | Verdict::Miss)));
    // the crack's energy: two paths, one crack
    let (g_imp, g_exp) = (value(false, "G_t"), value(true, "G_t"));
    assert!(
        (g_exp / g_imp - 1.0).abs() < 0.02,
        "dissipated: implicit {g_imp} N/m, explicit {g_exp} N/m"
    );
    // the work under plate control holds at least the crack's energy
    let (w_imp, w_exp) = (
        value(false, "work of fracture"),
        value(true, "work of fracture"),
    );
    assert!(
        w_imp >= g_imp && w_exp >= g_exp,
        "{w_imp} {g_imp} {w_exp} {g_exp}"
    );
    // the explicit plate only moves forward: its work under plate control is the work the run
    // booked along its path (the solver's own sum), and the damping took what the crack did
    // not dissipate and the block does not store
    let records = |case: &str| {
        let r = report
            .runs
            .iter()
            .find(|r| r.case_id == case)
            .expect("a run row");
        rcdem::validate::readback::read_curve(&tmp.join("runs").join(case).join("seed1/curve.csv"))
            .unwrap_or_else(|e| panic!("{}: {e}", r.case_id))
    };
    let exp = records("tension_cross_check_explicit");
    let last = exp.last().expect("records");
    assert!(exp
        .windows(2)
        .all(|w| w[1].deflection_mm >= w[0].deflection_mm));
    let w = work_under_plate_control(&exp);
    assert!(
        (w / last.external_work_j - 1.0).abs() < 1e-2,
        "explicit: {w} J under plate control, {} J booked",
        last.external_work_j
    );
    assert!(last.external_work_j > last.dissipated_j + last.stored_j);
    // the implicit path: the work under plate control is its work along the path plus the
    // energy its snap-back gave back to the plate (never less)
    let imp = records("tension_cross_check");
    let last = imp.last().expect("records");
    let w = work_under_plate_control(&imp);
    assert!(
        w >= last.external_work_j * (1.0 - 1e-9),
        "implicit: {w} J under plate control, {} J along the path",
        last.external_work_j
    );
    // the report carries the explicit run's command
    let md = std::fs::read_to_string(tmp.join("report.md")).expect("report");
    assert!(md.contains(
        "rcdem run tests/data/validate_tension_cross_check.toml --solver explicit --seed 1"
    ));
    let _ = std::fs::remove_dir_all(&tmp);
}

//! End to end on a test-sized case: a small tension block (tests/data/validate_tension_small.toml,
//! Table 1(a) micro-properties) run through `validate::run_cases` into a temporary directory.
//! The report must carry E and σ_t with a verdict, and the numbers must agree with independent
//! paths: σ_t with the peak of the run's own `summary.json`, the linear-solve E with the run's
//! elastic first step.

use rcdem::validate::cases::{BlockTest, Case, CaseKind, Table};
use rcdem::validate::check::Verdict;
use rcdem::validate::{run_cases, ValidateOptions};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

#[test]
fn small_tension_block_gives_e_and_sigma_t_in_a_report() {
    let tmp = std::env::temp_dir().join(format!("rcdem-validate-e2e-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let steps = Arc::new(AtomicUsize::new(0));
    let seen = steps.clone();
    let opts = ValidateOptions {
        quick: true,
        out_dir: tmp.join("runs"),
        report_path: tmp.join("report.md"),
        seeds: vec![1, 2],
        progress: Some(Box::new(move |e| {
            if let rcdem::validate::ProgressEvent::Step { .. } = e {
                seen.fetch_add(1, Ordering::Relaxed);
            }
        })),
        ..ValidateOptions::default()
    };
    let case = Case::new(
        "validate_tension_small",
        "tests/data/validate_tension_small.toml",
        CaseKind::Calibration {
            table: Table::One,
            test: BlockTest::Tension,
            platen_friction: None,
        },
    );
    let report = run_cases(&opts, &[case]).expect("validation runs");
    // quick: the first seed only
    assert_eq!(report.runs.len(), 1);
    assert_eq!(report.runs[0].seed, 1);
    assert!(steps.load(Ordering::Relaxed) > 0, "progress saw the steps");
    let find = |prefix: &str| {
        report
            .checks
            .iter()
            .find(|c| c.quantity.starts_with(prefix))
            .unwrap_or_else(|| panic!("no check {prefix}: {:#?}", report.checks))
    };
    let e = find("E, linear solve");
    let e_val = e.measured.value().expect("E measured");
    assert!(
        matches!(e.verdict, Verdict::Pass | Verdict::Miss),
        "{:?}",
        e.verdict
    );
    assert!((15.0..60.0).contains(&e_val), "E = {e_val} GPa");
    // the first step of the run is elastic: its slope gives the same modulus
    let slope = find("E, initial slope")
        .measured
        .value()
        .expect("slope measured");
    assert!(
        (slope - e_val).abs() < 0.01 * e_val,
        "slope {slope} vs linear {e_val}"
    );
    let st = find("σ_t");
    assert!(
        matches!(st.verdict, Verdict::Pass | Verdict::Miss),
        "{:?}",
        st.verdict
    );
    let dir = tmp.join("runs/validate_tension_small/seed1");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let peak = summary["peak_load_kn"].as_f64().unwrap();
    let sigma = peak * 1e3 / (60.0 * 40.0);
    assert!(
        (st.measured.value().unwrap() - sigma).abs() < 1e-9,
        "σ_t vs summary peak {sigma}"
    );
    // the report on disk
    let md = std::fs::read_to_string(tmp.join("report.md")).unwrap();
    assert!(md.contains("QUICK"));
    let row = md
        .lines()
        .find(|l| l.starts_with("| E, linear solve"))
        .expect("E row");
    assert!(
        row.contains(&format!("{:.2} GPa", e_val))
            && (row.contains("**PASS**") || row.contains("**MISS**")),
        "{row}"
    );
    assert!(
        row.contains("`rcdem run tests/data/validate_tension_small.toml --seed 1 --out "),
        "{row}"
    );
    // the pictures live next to the report (committed with it), not in the run folders
    assert!(
        md.contains("](figures/validate_tension_small_curves.svg)"),
        "curves embedded"
    );
    assert!(tmp
        .join("figures/validate_tension_small_curves.svg")
        .exists());
    assert!(
        md.contains("](figures/validate_tension_small_cracks.svg)"),
        "cracks embedded"
    );
    assert!(tmp
        .join("figures/validate_tension_small_cracks.svg")
        .exists());
    let _ = std::fs::remove_dir_all(&tmp);
}

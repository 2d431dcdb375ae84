//! `rcdem validate --report-only` runs nothing: a missing run is reported as not run, with the
//! command that runs it.

use rcdem::validate::{run, ValidateOptions};

#[test]
fn report_only_runs_nothing_and_names_the_missing_runs() {
    let dir = std::env::temp_dir().join(format!("rcdem-report-only-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let start = std::time::Instant::now();
    let r = run(&ValidateOptions {
        quick: true,
        report_only: true,
        out_dir: dir.join("runs"),
        report_path: dir.join("report.md"),
        ..ValidateOptions::default()
    })
    .unwrap();
    // nothing ran: no run folder with results
    assert!(!dir.join("runs/table1_tension/seed1/summary.json").exists());
    assert!(start.elapsed().as_secs_f64() < 30.0);
    let text = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(text.contains("not run"), "{text}");
    assert!(text.contains("rcdem run scenarios/calibration/table1_tension.toml --seed 1"));
    assert!(!r.runs.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

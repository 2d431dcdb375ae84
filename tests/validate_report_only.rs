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
    // nothing ran, nothing was written into the folder of the runs (not even the folder)
    assert!(!dir.join("runs").exists());
    assert!(start.elapsed().as_secs_f64() < 30.0);
    let text = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(text.contains("not run"), "{text}");
    // a run that is not there was not read back
    assert!(r.runs.iter().all(|x| !x.reused));
    assert!(!text.contains("read back from the run folders"), "{text}");
    assert!(!text.contains("-0.0 min"), "{text}");
    assert!(text.contains("rcdem run scenarios/calibration/table1_tension.toml --seed 1"));
    assert!(!r.runs.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

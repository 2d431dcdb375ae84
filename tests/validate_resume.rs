//! A validation stopped inside a run (Ctrl-C) keeps that run's checkpoint; `--reuse` continues
//! the run from it to the path of an uninterrupted run (the curve byte for byte), and reads a
//! finished run back without running it again. Its own test binary: the stop request is
//! process-wide.

use rcdem::validate::cases::{Case, CaseKind};
use rcdem::validate::runs::run_seed;
use rcdem::validate::{run_cases, ProgressEvent, ValidateOptions};
use std::path::Path;

#[test]
fn a_stopped_validation_run_is_continued_by_reuse() {
    let tmp = std::env::temp_dir().join(format!("rcdem-validate-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let case = Case::new(
        "notched",
        "tests/data/notched_beam_small.toml",
        CaseKind::Bosco {
            label: "AE0".into(),
            k: 0.001,
        },
    );
    let whole = run_seed(&case, 1, Path::new("."), &tmp.join("whole"), None, false);
    assert!(whole.completed(), "{}", whole.status());
    let options = |reuse: bool, stop_at: Option<usize>| ValidateOptions {
        quick: true,
        out_dir: tmp.join("runs"),
        report_path: tmp.join("report.md"),
        seeds: vec![1],
        reuse,
        progress: Some(Box::new(move |e| {
            if let ProgressEvent::Step { record, .. } = e {
                if Some(record.step) == stop_at {
                    rcdem::interrupt::request();
                }
            }
        })),
        ..ValidateOptions::default()
    };
    let stopped = run_cases(&options(false, Some(30)), std::slice::from_ref(&case)).unwrap();
    rcdem::interrupt::clear();
    let dir = tmp.join("runs/notched/seed1");
    assert!(!stopped.runs[0].completed);
    assert!(dir.join("checkpoint.bin").exists());

    let continued = run_cases(&options(true, None), std::slice::from_ref(&case)).unwrap();
    let run = &continued.runs[0];
    assert!(run.completed && !run.reused, "{}", run.status);
    assert!(!dir.join("checkpoint.bin").exists());
    let curve = |d: &Path| std::fs::read_to_string(d.join("curve.csv")).unwrap();
    assert_eq!(curve(&dir), curve(&whole.dir));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["resumed_at_steps"], serde_json::json!([31]));

    let again = run_cases(&options(true, None), std::slice::from_ref(&case)).unwrap();
    assert!(again.runs[0].reused && again.runs[0].completed);
    let _ = std::fs::remove_dir_all(&tmp);
}

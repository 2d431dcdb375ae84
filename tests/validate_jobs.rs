//! `rcdem validate --jobs N` (`ValidateOptions::jobs`): the runs of a validation on several
//! threads at a time. Each run is independent and single-threaded, so two small tension blocks
//! with two seeds each, run two at a time, must give the same runs (curves bit for bit), in the
//! same order, and the same checks as one at a time.

use rcdem::validate::cases::{BlockTest, Case, CaseKind, Table};
use rcdem::validate::{run_cases, ProgressEvent, ValidateOptions};
use std::sync::Mutex;

fn block(id: &str, file: &str) -> Case {
    Case::new(
        id,
        file,
        CaseKind::Calibration {
            table: Table::One,
            test: BlockTest::Tension,
            platen_friction: None,
        },
    )
}

#[test]
fn runs_two_at_a_time_give_the_runs_and_the_report_of_one_at_a_time() {
    let tmp = std::env::temp_dir().join(format!("rcdem-validate-jobs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let cases = [
        block("small", "tests/data/validate_tension_small.toml"),
        block("longer", "tests/data/validate_tension_cross_check.toml"),
    ];
    let started = std::sync::Arc::new(Mutex::new(Vec::new()));
    let validate = |jobs: usize| {
        let seen = started.clone();
        let opts = ValidateOptions {
            out_dir: tmp.join(format!("jobs{jobs}/runs")),
            report_path: tmp.join(format!("jobs{jobs}/report.md")),
            seeds: vec![1, 2],
            jobs,
            progress: Some(Box::new(move |e| match e {
                ProgressEvent::RunStarted { index, .. } => {
                    seen.lock().unwrap().push((jobs, *index, true))
                }
                ProgressEvent::RunFinished { index, .. } => {
                    seen.lock().unwrap().push((jobs, *index, false))
                }
                ProgressEvent::Step { .. } => {}
            })),
            ..ValidateOptions::default()
        };
        run_cases(&opts, &cases).expect("validation runs")
    };
    let one = validate(1);
    let two = validate(2);
    let order = |r: &rcdem::validate::ValidationReport| {
        r.runs
            .iter()
            .map(|x| (x.case_id.clone(), x.seed))
            .collect::<Vec<_>>()
    };
    let expected: Vec<(String, u64)> = ["small", "longer"]
        .iter()
        .flat_map(|c| [(c.to_string(), 1), (c.to_string(), 2)])
        .collect();
    assert_eq!(order(&one), expected);
    assert_eq!(order(&two), expected);
    // the same checks, but for the run folders the commands name
    let checks = |r: &rcdem::validate::ValidationReport, jobs: usize| {
        r.checks
            .iter()
            .map(|c| rcdem::validate::check::Check {
                commands: c
                    .commands
                    .iter()
                    .map(|x| x.replace(&format!("/jobs{jobs}/"), "/jobsN/"))
                    .collect(),
                ..c.clone()
            })
            .collect::<Vec<_>>()
    };
    assert!(!one.checks.is_empty());
    assert_eq!(checks(&one, 1), checks(&two, 2));
    for (case, seed) in &expected {
        let curve = |jobs: usize| {
            std::fs::read(tmp.join(format!("jobs{jobs}/runs/{case}/seed{seed}/curve.csv")))
                .expect("curve.csv")
        };
        assert_eq!(curve(1), curve(2), "{case} seed {seed}");
    }
    // every run was started once per validation: with one job each ends before the next
    // starts; with two the second starts while the first runs (it takes half a second)
    let events = started.lock().unwrap().clone();
    let of = |jobs: usize| -> Vec<(usize, bool)> {
        events
            .iter()
            .filter(|e| e.0 == jobs)
            .map(|e| (e.1, e.2))
            .collect()
    };
    let sequential: Vec<(usize, bool)> = (1..=4).flat_map(|i| [(i, true), (i, false)]).collect();
    assert_eq!(of(1), sequential);
    let two_at_a_time = of(2);
    let mut starts: Vec<usize> = two_at_a_time.iter().filter(|e| e.1).map(|e| e.0).collect();
    starts.sort();
    assert_eq!(starts, vec![1, 2, 3, 4]);
    let at = |e: (usize, bool)| two_at_a_time.iter().position(|&x| x == e).unwrap();
    assert!(
        at((2, true)) < at((1, false)),
        "run 2 waited for run 1: {two_at_a_time:?}"
    );
    // no jobs at all is an error, not a hang
    let none = ValidateOptions {
        out_dir: tmp.join("jobs0/runs"),
        report_path: tmp.join("jobs0/report.md"),
        jobs: 0,
        ..ValidateOptions::default()
    };
    let e = run_cases(&none, &cases).expect_err("jobs = 0 is refused");
    assert!(e.to_string().contains("jobs = 0"), "{e}");
    let _ = std::fs::remove_dir_all(&tmp);
}

/// A run that panics on a worker thread ends the validation with an error (no report), and the
/// other workers take no new runs after it, as one thread would stop at the panic.
#[test]
fn a_panicking_run_stops_the_others_taking_runs_and_is_an_error() {
    let tmp = std::env::temp_dir().join(format!("rcdem-validate-panic-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let cases = [block("small", "tests/data/validate_tension_small.toml")];
    let started = std::sync::Arc::new(Mutex::new(Vec::new()));
    let seen = started.clone();
    let opts = ValidateOptions {
        out_dir: tmp.join("runs"),
        report_path: tmp.join("report.md"),
        seeds: vec![1, 2, 3, 4, 5, 6],
        jobs: 2,
        progress: Some(Box::new(move |e| {
            if let ProgressEvent::RunStarted { index, .. } = e {
                seen.lock().unwrap().push(*index);
                if *index == 1 {
                    panic!("a run that panics");
                }
            }
        })),
        ..ValidateOptions::default()
    };
    let e = run_cases(&opts, &cases).unwrap_err();
    assert!(e.to_string().contains("panicked"), "{e}");
    assert!(!tmp.join("report.md").exists());
    // run 1 panicked at its start; the other worker finishes the run it holds and stops
    let started = started.lock().unwrap().clone();
    assert!(
        started.len() < 6,
        "every run started after the panic: {started:?}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

//! The real validation, for maintainers (ignored by default: minutes to an hour):
//!
//! ```text
//! cargo test --release --test validate_run -- --ignored quick    # validation/quick/, --quick subset
//! cargo test --release --test validate_run -- --ignored full     # every case, seeds 1 and 2
//! cargo test --release --test validate_run -- --ignored rewrite  # full report from the runs on disk
//! ```
//! They do what `rcdem validate [--quick]` does: runs into validation/runs/, the report into
//! validation/report.md (the quick subset into validation/quick/runs/ and
//! validation/quick/report.md).

use rcdem::validate::{run, ProgressEvent, ValidateOptions};

fn options(quick: bool) -> ValidateOptions {
    let base = if quick {
        ValidateOptions::quick()
    } else {
        ValidateOptions::default()
    };
    ValidateOptions {
        reuse: false,
        progress: Some(Box::new(|e| match e {
            ProgressEvent::RunStarted {
                index,
                total,
                command,
                ..
            } => eprintln!("[{index}/{total}] {command}"),
            ProgressEvent::RunFinished {
                case, seed, status, ..
            } => eprintln!("  {case} seed {seed}: {status}"),
            ProgressEvent::Step { .. } => {}
        })),
        ..base
    }
}

#[test]
#[ignore = "runs the quick validation (about a minute) into validation/quick/"]
fn quick() {
    let r = run(&options(true)).expect("quick validation");
    eprintln!("{r}");
    assert!(!r.checks.is_empty());
}

#[test]
#[ignore = "runs the full validation (an hour or more) and rewrites validation/report.md"]
fn full() {
    let r = run(&options(false)).expect("full validation");
    eprintln!("{r}");
    assert!(!r.checks.is_empty());
}

#[test]
#[ignore = "rewrites validation/report.md from the runs already in validation/runs (runs the missing ones)"]
fn rewrite() {
    let r = run(&ValidateOptions {
        reuse: true,
        ..options(false)
    })
    .expect("full validation, reused runs");
    eprintln!("{r}");
    assert!(!r.checks.is_empty());
}

//! The committed validation runs reproduced at HEAD, for maintainers (ignored by default: about
//! a minute and a half on two cores, and byte-identity holds on one machine, not across CPUs):
//!
//! ```text
//! cargo test --release --test validate_reproduce -- --ignored
//! ```
//! runs the quick subset (`ValidateOptions::quick`, seed 1 of its six cases) with two jobs into a
//! temporary folder and compares each run's `curve.csv` and `cracks.csv` byte for byte with the
//! committed ones in `validation/runs/<case>/seed1/`. A solver change that moves a path fails it:
//! the committed runs (and the report) then need the runs again (`rcdem validate --case ID`).

use rcdem::validate::{run, ValidateOptions};

#[test]
#[ignore = "runs the quick validation (about 1.5 min) and compares it with validation/runs"]
fn the_quick_runs_equal_the_committed_runs_byte_for_byte() {
    let dir = std::env::temp_dir().join(format!("rcdem-reproduce-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let r = run(&ValidateOptions {
        out_dir: dir.join("runs"),
        report_path: dir.join("report.md"),
        jobs: 2,
        ..ValidateOptions::quick()
    })
    .expect("quick validation");
    let mut differ = Vec::new();
    for x in &r.runs {
        for file in ["curve.csv", "cracks.csv"] {
            let ours = std::fs::read(x.dir.join(file)).unwrap_or_default();
            let committed = std::path::Path::new("validation/runs")
                .join(&x.case_id)
                .join(format!("seed{}", x.seed))
                .join(file);
            let theirs = std::fs::read(&committed).unwrap_or_default();
            if ours.is_empty() || ours != theirs {
                differ.push(committed.display().to_string());
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(r.runs.len() >= 6, "{} runs", r.runs.len());
    assert!(differ.is_empty(), "not reproduced at HEAD: {differ:?}");
}

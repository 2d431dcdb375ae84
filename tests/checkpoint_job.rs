//! `rcdem run` stopped from outside keeps a checkpoint, and the run continued from it
//! (`--resume`) writes the files of the uninterrupted run: `curve.csv`, `cracks.csv`,
//! `section.csv`, the pictures and the ParaView series byte for byte, and a summary that says
//! where it was continued. A checkpoint of another seed or a damaged file is refused with an
//! error naming it. Its own test binary: the stop request is process-wide.

use rcdem::checkpoint::{CheckpointError, CHECKPOINT_FILE};
use rcdem::job::{self, JobError, RunOptions};
use rcdem::record::StepRecord;
use rcdem::scenario::{Scenario, SolverKind};
use std::path::{Path, PathBuf};

fn scenario() -> Scenario {
    let mut s = Scenario::load(Path::new("tests/data/notched_beam_small.toml")).unwrap();
    s.solver.vtk_every = 20;
    s
}

fn options<'a>(dir: &Path, resume: bool, progress: Option<job::Progress<'a>>) -> RunOptions<'a> {
    RunOptions {
        out_dir: dir.to_path_buf(),
        solver: SolverKind::Implicit,
        threads: 1,
        progress,
        checkpoint_every_s: Some(3600.0),
        resume,
    }
}

/// Every file of a run's folder but `summary.json` (wall times), relative path → bytes.
fn files(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().unwrap() != "summary.json" {
                out.push((
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_stopped_run_continues_from_its_checkpoint_to_the_same_files() {
    let root = std::env::temp_dir().join(format!("rcdem_checkpoint_job_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let (whole, parts) = (root.join("whole"), root.join("parts"));
    let s = scenario();
    job::run(&s, options(&whole, false, None)).unwrap();
    assert!(
        !whole.join(CHECKPOINT_FILE).exists(),
        "a completed run keeps no checkpoint"
    );
    let steps = summary(&whole)["steps"].as_u64().unwrap() as usize;
    assert!(steps > 60, "{steps} steps");

    // stopped after step 45 (as by SIGINT), then once more after step 70 of its continuation
    let mut resumed_at = Vec::new();
    for (resume, stop_after) in [(false, 45), (true, 70)] {
        let mut stop = |r: &StepRecord, _: f64| {
            if r.step == stop_after {
                rcdem::interrupt::request();
            }
        };
        let report = job::run(&s, options(&parts, resume, Some(&mut stop))).unwrap();
        rcdem::interrupt::clear();
        assert_eq!(report.summary.steps, stop_after);
        assert!(!report.summary.completed);
        assert_eq!(report.summary.stop_reason, rcdem::interrupt::STOP_REASON);
        assert!(parts.join(CHECKPOINT_FILE).exists());
        assert_eq!(report.summary.resumed_at_steps, resumed_at);
        resumed_at.push(stop_after + 1);
    }
    // a killed run may have written past its checkpoint: the continuation rewrites from it
    std::fs::write(parts.join("vtk").join("particles_009999.vtu"), b"stale").unwrap();

    // another seed's run may not continue it
    let mut other = scenario();
    other.seed += 1;
    match job::run(&other, options(&parts, true, None)) {
        Err(JobError::Checkpoint(e @ CheckpointError::Mismatch { .. })) => {
            let msg = e.to_string();
            assert!(
                msg.contains("seed") && msg.contains(CHECKPOINT_FILE),
                "{msg}"
            );
        }
        r => panic!("another seed continued the run: {:?}", r.map(|r| r.summary)),
    }

    let report = job::run(&s, options(&parts, true, None)).unwrap();
    assert!(report.summary.completed, "{}", report.summary.stop_reason);
    assert_eq!(report.summary.resumed_at_steps, vec![46, 71]);
    assert!(
        !parts.join(CHECKPOINT_FILE).exists(),
        "a completed run keeps no checkpoint"
    );
    let (a, b) = (files(&whole), files(&parts));
    let names = |f: &[(PathBuf, Vec<u8>)]| f.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b));
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{} differs", name.display());
    }
    let (sa, sb) = (summary(&whole), summary(&parts));
    for k in [
        "steps",
        "iterations",
        "factorizations",
        "peak_load_kn",
        "dissipated_j",
        "rejected_attempts",
        "all_iterations",
    ] {
        assert_eq!(sa[k], sb[k], "{k}");
    }

    // a damaged checkpoint is refused
    let report = {
        let mut stop = |r: &StepRecord, _: f64| {
            if r.step == 10 {
                rcdem::interrupt::request();
            }
        };
        job::run(&s, options(&parts, false, Some(&mut stop))).unwrap()
    };
    rcdem::interrupt::clear();
    assert_eq!(report.summary.steps, 10);
    let cp = parts.join(CHECKPOINT_FILE);
    let bytes = std::fs::read(&cp).unwrap();
    std::fs::write(&cp, &bytes[..bytes.len() / 2]).unwrap();
    match job::run(&s, options(&parts, true, None)) {
        Err(JobError::Checkpoint(e @ CheckpointError::Format { .. })) => {
            assert!(e.to_string().contains(CHECKPOINT_FILE), "{e}");
        }
        r => panic!(
            "a damaged checkpoint was continued: {:?}",
            r.map(|r| r.summary)
        ),
    }
    let _ = std::fs::remove_dir_all(&root);
}

//! Running one case with one seed through `job::run` into `out_dir/<case>/seed<N>/`, and reading
//! its files back.

use super::cases::Case;
use super::readback::{read_curve, read_summary, RunSummary};
use super::ProgressEvent;
use crate::job::{self, RunOptions};
use crate::record::StepRecord;
use crate::scenario::{Scenario, SolverKind};
use std::path::{Path, PathBuf};

/// One run of a case with one seed: what it wrote, or why it wrote nothing.
#[derive(Debug, Clone)]
pub struct SeedRun {
    pub case_id: String,
    pub seed: u64,
    /// The run folder.
    pub dir: PathBuf,
    /// The command that reproduces the run.
    pub command: String,
    /// The scenario with its seed replaced (`None` if the file could not be loaded).
    pub scenario: Option<Scenario>,
    /// `summary.json` (absent when the job failed before the solver).
    pub summary: Option<RunSummary>,
    /// `curve.csv`, one record per converged step.
    pub records: Vec<StepRecord>,
    /// The job's error, if it returned one (scenario, packing, model, solver or file).
    pub error: Option<String>,
    /// Read back from an earlier validation instead of run now.
    pub reused: bool,
}

impl SeedRun {
    /// Whether a stop criterion of the scenario ended the run (deflection or load drop).
    pub fn completed(&self) -> bool {
        self.summary.as_ref().is_some_and(|s| s.completed) && self.error.is_none()
    }

    /// Peak load (kN) of the records, if any.
    pub fn peak_kn(&self) -> Option<f64> {
        super::metrics::peak(&self.records).map(|p| p.0)
    }

    /// How the run ended, for NO DATA reasons and the runs table: `completed = …, stop_reason = …`
    /// from `summary.json`, or the job's error; for a run that did not complete, the stall
    /// pattern of its records if they show one ([`super::metrics::stall`]).
    pub fn status(&self) -> String {
        let base = self.end();
        match super::metrics::stall(&self.records) {
            Some(s) if !self.completed() => format!("{base}; {s}"),
            _ => base,
        }
    }

    /// `completed = …, stop_reason = …` or the job's error.
    fn end(&self) -> String {
        match (&self.summary, &self.error) {
            (Some(s), Some(e)) if !s.stop_reason.contains(e.as_str()) => format!(
                "completed = {}, stop_reason = {} ({e})",
                s.completed, s.stop_reason
            ),
            (Some(s), _) => format!(
                "completed = {}, stop_reason = {}",
                s.completed, s.stop_reason
            ),
            (None, Some(e)) => format!("no summary.json: {e}"),
            (None, None) => "no summary.json".to_string(),
        }
    }
}

/// Run folder of a case and seed.
pub fn run_dir(out_dir: &Path, case: &Case, seed: u64) -> PathBuf {
    out_dir.join(&case.id).join(format!("seed{seed}"))
}

/// The CLI command that reproduces a run.
pub fn command(case: &Case, seed: u64, dir: &Path) -> String {
    let solver = match case.solver {
        Some(SolverKind::Explicit) => " --solver explicit",
        Some(SolverKind::Implicit) => " --solver implicit",
        None => "",
    };
    format!(
        "rcdem run {}{solver} --seed {seed} --out {}",
        case.scenario.display(),
        dir.display()
    )
}

/// Seconds between the checkpoints of a validation run (`checkpoint.bin`, also written when the
/// validation is stopped): `rcdem validate --reuse` continues a stopped run from it.
pub const CHECKPOINT_EVERY_S: f64 = 600.0;

/// Whether the run folder `dir` holds a checkpoint to continue from.
pub fn resumable(dir: &Path) -> bool {
    dir.join(crate::checkpoint::CHECKPOINT_FILE).exists()
}

/// Run `case` with `seed` (the scenario file is read from `root`), reporting steps to `progress`;
/// with `resume`, continue the run in its folder from its checkpoint.
pub fn run_seed(
    case: &Case,
    seed: u64,
    root: &Path,
    out_dir: &Path,
    progress: Option<&super::ProgressFn>,
    resume: bool,
) -> SeedRun {
    let dir = run_dir(out_dir, case, seed);
    let mut run = SeedRun {
        case_id: case.id.clone(),
        seed,
        command: command(case, seed, &dir),
        dir: dir.clone(),
        scenario: None,
        summary: None,
        records: Vec::new(),
        error: None,
        reused: false,
    };
    let mut scenario = match Scenario::load(&root.join(&case.scenario)) {
        Ok(s) => s,
        Err(e) => {
            run.error = Some(e.to_string());
            return run;
        }
    };
    scenario.seed = seed;
    let mut on_step = |r: &StepRecord, p: f64| {
        if let Some(f) = progress {
            f(&ProgressEvent::Step {
                case: &case.id,
                seed,
                record: r,
                peak_kn: p,
            });
        }
    };
    let opts = RunOptions {
        out_dir: dir.clone(),
        solver: case.solver.unwrap_or(scenario.solver.kind),
        threads: 1,
        progress: Some(&mut on_step),
        checkpoint_every_s: Some(CHECKPOINT_EVERY_S),
        resume,
    };
    if let Err(e) = job::run(&scenario, opts) {
        run.error = Some(e.to_string());
    }
    run.scenario = Some(scenario);
    read_back(&mut run);
    run
}

/// A run of `case` with `seed` as an earlier validation left it in `out_dir` (not run again).
pub fn read_seed(case: &Case, seed: u64, root: &Path, out_dir: &Path) -> SeedRun {
    let dir = run_dir(out_dir, case, seed);
    let mut run = SeedRun {
        case_id: case.id.clone(),
        seed,
        command: command(case, seed, &dir),
        dir,
        scenario: None,
        summary: None,
        records: Vec::new(),
        error: None,
        reused: false,
    };
    match Scenario::load(&root.join(&case.scenario)) {
        Ok(mut s) => {
            s.seed = seed;
            run.scenario = Some(s);
        }
        Err(e) => run.error = Some(e.to_string()),
    }
    read_back(&mut run);
    // read back from an earlier validation only when there was something to read
    run.reused = run.summary.is_some() || !run.records.is_empty();
    run
}

/// Fill the summary and the records of `run` from its folder, keeping the first error.
fn read_back(run: &mut SeedRun) {
    let dir = run.dir.clone();
    match read_summary(&dir.join("summary.json")) {
        Ok(s) => run.summary = Some(s),
        Err(e) if run.error.is_none() => run.error = Some(e.to_string()),
        Err(_) => {}
    }
    match read_curve(&dir.join("curve.csv")) {
        Ok(r) => run.records = r,
        Err(e) if run.error.is_none() && run.summary.is_some() => run.error = Some(e.to_string()),
        Err(_) => {}
    }
}

//! `rcdem validate` (SPEC §7): the paper's cases run with several seeds and the numbers set
//! against the paper's tables, written as a markdown report.
//!
//! - [`cases`]: the case list (calibration blocks, Bosco beams, Bažant–Kazemi beams) and the
//!   quick subset.
//! - [`runs`]: one case with one seed through [`crate::job::run`] into `out_dir/<case>/seed<N>/`;
//!   [`readback`] reads the run's `summary.json`, `curve.csv` and final contacts back.
//! - [`reference`](mod@reference): the reference CSVs of `validation/reference/`.
//! - [`metrics`]: numbers read off a load–deflection curve.
//! - [`elastic`]: macro E and ν of a calibration block from one linear solve.
//! - [`calibration`], [`bosco`], [`shear`]: the checks of each group, with why-notes where a
//!   target is missed or a number could not be measured.
//! - [`check`]: target, measured value, PASS/MISS/NO DATA; [`report`]: the markdown writer.
//!
//! The scenarios are run as they are, with only the seed replaced; nothing is tuned.

pub mod bosco;
pub mod calibration;
pub mod cases;
pub mod check;
pub mod cross_check;
pub mod elastic;
pub mod metrics;
pub mod readback;
pub mod reference;
pub mod report;
pub mod runs;
pub mod shear;
pub mod size_effect;
pub mod summary_figures;

use crate::record::StepRecord;
use cases::{Case, CaseKind};
use check::{Check, Verdict};
use reference::References;
use runs::SeedRun;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Anything that stops the validation as a whole (a failed run does not: it is reported).
#[derive(Debug, thiserror::Error)]
pub enum ValidateError {
    #[error("{path}: bad reference file: {message}")]
    Reference { path: PathBuf, message: String },
    /// The cause is the error's source (printed by the CLI's error chain).
    #[error("{path}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("no seeds to run")]
    NoSeeds,
    #[error("no cases to run")]
    NoCases,
    #[error("{path}: the report cannot be a .csv file (its checks are written beside it, as the report's name with the extension csv)")]
    CsvReport { path: PathBuf },
    #[error("--case {id}: no such validation case; the cases are {known}")]
    UnknownCase { id: String, known: String },
    #[error("jobs = 0: at least one run at a time")]
    NoJobs,
    #[error("could not start a worker thread for the runs")]
    Thread { source: std::io::Error },
    #[error("a worker thread of the runs panicked")]
    WorkerPanicked,
    #[error("{path}: no such folder of reference CSVs: run `rcdem validate` from the repository root (the folder holding scenarios/ and validation/)")]
    NoReferences { path: PathBuf },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ValidateError + '_ {
    move |source| ValidateError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// What the validation reports as it goes.
#[derive(Debug)]
pub enum ProgressEvent<'a> {
    /// Run `index` (from 1) of `total` starts.
    RunStarted {
        case: &'a str,
        seed: u64,
        index: usize,
        total: usize,
        command: &'a str,
    },
    /// A step of the current run was accepted.
    Step {
        case: &'a str,
        seed: u64,
        record: &'a StepRecord,
        peak_kn: f64,
    },
    /// Run `index` of `total` ended (completed or not).
    RunFinished {
        case: &'a str,
        seed: u64,
        index: usize,
        total: usize,
        status: &'a str,
    },
}

/// Progress callback (called from the worker threads of parallel runs, [`ValidateOptions::jobs`]).
pub type ProgressFn = dyn Fn(&ProgressEvent<'_>) + Sync;

/// How to validate.
pub struct ValidateOptions {
    /// The quick subset ([`cases::quick_cases`]) with the first seed only.
    pub quick: bool,
    /// Run folders go to `out_dir/<case>/seed<N>/` (default `validation/runs`).
    pub out_dir: PathBuf,
    /// The markdown report (default `validation/report.md`).
    pub report_path: PathBuf,
    /// Seeds of every case (default `[1, 2]`: the paper ran two assemblies per case).
    pub seeds: Vec<u64>,
    /// Repository root: scenario files and `reference_dir` are relative to it (default `.`).
    pub root: PathBuf,
    /// Reference CSVs, relative to `root` (default `validation/reference`).
    pub reference_dir: PathBuf,
    /// Read back the runs already in `out_dir` (those with a `summary.json`) instead of running
    /// them again; only the missing ones are run. For rewriting the report.
    pub reuse: bool,
    /// Run nothing: write the report from the runs on disk, a missing run reported as not run.
    pub report_only: bool,
    /// Run only these cases (ids of the validation's cases); the report still covers every
    /// case, the others read from the runs on disk as with `report_only` (empty: run all).
    pub only: Vec<String>,
    /// Runs at a time (default 1; at least 1). Each run is one thread and independent of the
    /// others, so the runs and the report's checks are the same bit for bit whatever the number
    /// (its times are not).
    pub jobs: usize,
    /// Called at the start and end of every run and after every step.
    pub progress: Option<Box<ProgressFn>>,
}

/// Where the quick subset goes by default ([`ValidateOptions::quick`]): its own folder, so that a
/// quick check never replaces the full report, its figures and its runs.
pub const QUICK_DIR: &str = "validation/quick";

impl ValidateOptions {
    /// The quick subset with its runs in `validation/quick/runs` and its report in
    /// `validation/quick/report.md` ([`QUICK_DIR`]); the rest as [`Default`].
    pub fn quick() -> Self {
        ValidateOptions {
            quick: true,
            out_dir: std::path::Path::new(QUICK_DIR).join("runs"),
            report_path: std::path::Path::new(QUICK_DIR).join("report.md"),
            ..Default::default()
        }
    }
}

impl Default for ValidateOptions {
    fn default() -> Self {
        ValidateOptions {
            quick: false,
            out_dir: PathBuf::from("validation/runs"),
            report_path: PathBuf::from("validation/report.md"),
            seeds: vec![1, 2],
            root: PathBuf::from("."),
            reference_dir: reference::default_dir(),
            reuse: false,
            report_only: false,
            only: Vec::new(),
            jobs: 1,
            progress: None,
        }
    }
}

impl std::fmt::Debug for ValidateOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ValidateOptions")
            .field("quick", &self.quick)
            .field("out_dir", &self.out_dir)
            .field("report_path", &self.report_path)
            .field("seeds", &self.seeds)
            .field("root", &self.root)
            .field("reference_dir", &self.reference_dir)
            .field("reuse", &self.reuse)
            .field("report_only", &self.report_only)
            .field("only", &self.only)
            .field("jobs", &self.jobs)
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

/// Why a target was missed or a number is missing, from the data of the runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Why {
    pub section: String,
    pub quantity: String,
    pub verdict: String,
    pub text: String,
}

impl Why {
    /// A note on check `c`.
    pub fn new(c: &Check, text: &str) -> Why {
        Why {
            section: c.section.clone(),
            quantity: c.quantity.clone(),
            verdict: c.verdict.label().to_string(),
            text: text.to_string(),
        }
    }
}

/// One run in the report's runs table.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    pub case_id: String,
    pub seed: u64,
    pub dir: PathBuf,
    pub command: String,
    pub completed: bool,
    /// `completed = …, stop_reason = …` or the job's error.
    pub status: String,
    pub steps: usize,
    pub peak_kn: Option<f64>,
    pub wall_s: Option<f64>,
    /// The build that wrote the run (`summary.json` `rcdem_build`; empty if not recorded).
    pub build: String,
    /// Read back from an earlier validation (`reuse`), not run by this one.
    pub reused: bool,
    /// Steps crossed by a dynamic jump, and the energy their damping took (J).
    pub jumps: usize,
    pub damped_j: f64,
}

impl RunRow {
    fn of(r: &SeedRun) -> RunRow {
        RunRow {
            case_id: r.case_id.clone(),
            seed: r.seed,
            dir: r.dir.clone(),
            command: r.command.clone(),
            completed: r.completed(),
            status: r.status(),
            steps: r.records.len(),
            peak_kn: r.peak_kn(),
            wall_s: r.summary.as_ref().map(|s| s.wall_s),
            build: r
                .summary
                .as_ref()
                .map(|s| s.rcdem_build.clone())
                .unwrap_or_default(),
            reused: r.reused,
            jumps: metrics::jumps(&r.records).0,
            damped_j: metrics::jumps(&r.records).1,
        }
    }
}

/// The pictures of one case: its curves with the seeds overlaid and the crack picture of the
/// first seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub section: String,
    pub case_id: String,
    pub curves: Option<PathBuf>,
    /// The crack picture and the seed it is of.
    pub cracks: Option<(PathBuf, u64)>,
}

/// A figure across the cases of a report section (the Table 2 peaks, the size effect).
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryFigure {
    pub section: String,
    pub path: PathBuf,
    /// The figure's alt text in the report.
    pub caption: String,
}

/// Everything the validation found.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationReport {
    pub quick: bool,
    /// The cases this validation ran when it ran only some (`--case`); the others were read
    /// from the runs on disk.
    pub only: Vec<String>,
    pub seeds: Vec<u64>,
    pub cases: Vec<String>,
    pub checks: Vec<Check>,
    pub whys: Vec<Why>,
    pub runs: Vec<RunRow>,
    pub figures: Vec<Figure>,
    /// Figures across the cases of a section ([`summary_figures`]), shown after its table.
    pub summary_figures: Vec<SummaryFigure>,
    pub report_path: PathBuf,
    pub wall_s: f64,
    /// `git describe --always --dirty` of the working tree the validation ran in, if known.
    pub revision: Option<String>,
}

impl ValidationReport {
    /// Number of checks with the verdict label `label` ("PASS", "MISS", "NO DATA", "info").
    pub fn count(&self, label: &str) -> usize {
        self.checks
            .iter()
            .filter(|c| c.verdict.label() == label)
            .count()
    }

    /// Number of checks that passed.
    pub fn passed(&self) -> usize {
        self.checks
            .iter()
            .filter(|c| c.verdict == Verdict::Pass)
            .count()
    }

    /// Number of checks that missed their target.
    pub fn missed(&self) -> usize {
        self.checks
            .iter()
            .filter(|c| c.verdict == Verdict::Miss)
            .count()
    }

    /// Number of checks without data.
    pub fn no_data(&self) -> usize {
        self.checks
            .iter()
            .filter(|c| matches!(c.verdict, Verdict::NoData(_)))
            .count()
    }
}

impl std::fmt::Display for ValidationReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} validation: {} runs, {} PASS, {} MISS, {} NO DATA in {}; report {}",
            if self.quick { "quick" } else { "full" },
            self.runs.len(),
            self.passed(),
            self.missed(),
            self.no_data(),
            report::duration(self.wall_s),
            self.report_path.display()
        )
    }
}

/// Run the validation ([`cases::full_cases`], or [`cases::quick_cases`] with `opts.quick`) and
/// write the report.
pub fn run(opts: &ValidateOptions) -> Result<ValidationReport, ValidateError> {
    let cases = if opts.quick {
        cases::quick_cases()
    } else {
        cases::full_cases()
    };
    run_cases(opts, &cases)
}

/// Run the given cases with the seeds of `opts` (the first one only with `opts.quick`), compare
/// with the references and write the report.
pub fn run_cases(
    opts: &ValidateOptions,
    cases: &[Case],
) -> Result<ValidationReport, ValidateError> {
    let start = Instant::now();
    if cases.is_empty() {
        return Err(ValidateError::NoCases);
    }
    if report::is_csv(&opts.report_path) {
        return Err(ValidateError::CsvReport {
            path: opts.report_path.clone(),
        });
    }
    if let Some(id) = opts
        .only
        .iter()
        .find(|id| !cases.iter().any(|c| &c.id == *id))
    {
        return Err(ValidateError::UnknownCase {
            id: id.clone(),
            known: cases
                .iter()
                .map(|c| c.id.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        });
    }

    let seeds: Vec<u64> = if opts.quick {
        opts.seeds.iter().take(1).copied().collect()
    } else {
        opts.seeds.clone()
    };
    if seeds.is_empty() {
        return Err(ValidateError::NoSeeds);
    }
    // the tree the runs are made with (before a long validation, not after it)
    let revision = revision(&opts.root);
    let refs = References::load(&opts.root.join(&opts.reference_dir))?;
    // (--report-only writes nothing into the folder of the runs, not even the folder)
    if !opts.report_only {
        std::fs::create_dir_all(&opts.out_dir).map_err(io(&opts.out_dir))?;
    }
    let progress = opts.progress.as_deref();
    // every run of the validation in report order: case by case, seed by seed
    let tasks: Vec<(&Case, u64)> = cases
        .iter()
        .flat_map(|c| seeds.iter().map(move |&s| (c, s)))
        .collect();
    let total = tasks.len();
    let one = |index: usize| {
        let (case, seed) = tasks[index - 1];
        let dir = runs::run_dir(&opts.out_dir, case, seed);
        let command = runs::command(case, seed, &dir);
        if let Some(p) = progress {
            p(&ProgressEvent::RunStarted {
                case: &case.id,
                seed,
                index,
                total,
                command: &command,
            });
        }
        // a run stopped with a checkpoint is continued from it; one without is read as it is
        let resume = opts.reuse && runs::resumable(&dir);
        let done = opts.reuse && dir.join("summary.json").exists() && !resume;
        // after an interruption the remaining runs are read as they are on disk, and so are
        // the cases that `only` does not name
        let skipped = !opts.only.is_empty() && !opts.only.contains(&case.id);
        let r = if opts.report_only || skipped || crate::interrupt::requested() {
            let mut r = runs::read_seed(case, seed, &opts.root, &opts.out_dir);
            if r.summary.is_none() && r.records.is_empty() {
                r.error = Some(if opts.report_only {
                    format!(
                        "not run (the report was written with --report-only; run it with `{command}`)"
                    )
                } else if skipped {
                    format!(
                        "not run (this validation ran only the cases {}; run it with `{command}`)",
                        opts.only.join(", ")
                    )
                } else {
                    format!(
                        "not run (the validation was interrupted before it; run it with `{command}`)"
                    )
                });
            }
            r
        } else if done {
            runs::read_seed(case, seed, &opts.root, &opts.out_dir)
        } else {
            runs::run_seed(case, seed, &opts.root, &opts.out_dir, progress, resume)
        };
        if let Some(p) = progress {
            p(&ProgressEvent::RunFinished {
                case: &case.id,
                seed,
                index,
                total,
                status: &r.status(),
            });
        }
        r
    };
    let all = run_all(total, opts.jobs, &one)?;
    // the figures go next to the report (committed with it; the run folders are not)
    let figures_dir = opts
        .report_path
        .parent()
        .unwrap_or_else(|| Path::new("."))
        .join("figures");
    let mut report = analyse(cases, &all, &refs, &figures_dir)?;
    report.quick = opts.quick;
    report.only = opts.only.clone();
    report.seeds = seeds;
    report.report_path = opts.report_path.clone();
    report.wall_s = start.elapsed().as_secs_f64();
    report.revision = revision;
    report::write(&opts.report_path, &report)?;
    Ok(report)
}

/// Stack of a worker thread of parallel runs (the main thread's usual 8 MiB, twice).
const WORKER_STACK_BYTES: usize = 16 << 20;

/// `run(1)`, …, `run(total)` on `jobs` threads, each taking the next index when it is free (on
/// the calling thread when `jobs` is 1); the results in index order.
fn run_all<T: Send>(
    total: usize,
    jobs: usize,
    run: &(dyn Fn(usize) -> T + Sync),
) -> Result<Vec<T>, ValidateError> {
    if jobs == 0 {
        return Err(ValidateError::NoJobs);
    }
    if jobs == 1 || total <= 1 {
        return Ok((1..=total).map(run).collect());
    }
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    let next = AtomicUsize::new(1);
    // a run that panics stops the others from taking new runs (as the panic would on one thread)
    let panicked = AtomicBool::new(false);
    let done: Vec<std::sync::Mutex<Option<T>>> =
        (0..total).map(|_| std::sync::Mutex::new(None)).collect();
    let worker = || loop {
        if panicked.load(Ordering::Relaxed) {
            break;
        }
        let k = next.fetch_add(1, Ordering::Relaxed);
        if k > total {
            break;
        }
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(k))) {
            Ok(r) => {
                if let Ok(mut slot) = done[k - 1].lock() {
                    *slot = Some(r);
                }
            }
            Err(_) => {
                panicked.store(true, Ordering::Relaxed);
                break;
            }
        }
    };
    // every worker is joined when the scope ends, also after a failed spawn
    std::thread::scope(|scope| -> Result<(), ValidateError> {
        for _ in 0..jobs.min(total) {
            std::thread::Builder::new()
                .stack_size(WORKER_STACK_BYTES)
                .spawn_scoped(scope, worker)
                .map_err(|source| ValidateError::Thread { source })?;
        }
        Ok(())
    })?;
    if panicked.load(Ordering::Relaxed) {
        return Err(ValidateError::WorkerPanicked);
    }
    done.into_iter()
        .map(|m| {
            m.into_inner()
                .ok()
                .flatten()
                .ok_or(ValidateError::WorkerPanicked)
        })
        .collect()
}

/// `git describe --always --dirty` in `root` (provenance of the report; `None` without git).
fn revision(root: &Path) -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["describe", "--always", "--dirty"])
        .current_dir(root)
        .output()
        .ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    let text = text.trim();
    (out.status.success() && !text.is_empty()).then(|| text.to_string())
}

/// Section of a case in the report.
fn section_of(case: &Case) -> String {
    match &case.kind {
        CaseKind::Calibration { table, .. } => table.section(),
        CaseKind::Bosco { .. } => bosco::SECTION.to_string(),
        CaseKind::Shear { .. } => shear::SECTION.to_string(),
    }
}

/// Checks, why-notes, runs and figures of a set of finished runs (figures are written into
/// `figures_dir`: `<case>_curves.svg`, the seeds overlaid, and `<case>_cracks.svg`, a copy of
/// the crack picture of the first seed that has one, so that the report's pictures do not depend on the run
/// folders).
pub fn analyse(
    cases: &[Case],
    all: &[SeedRun],
    refs: &References,
    figures_dir: &Path,
) -> Result<ValidationReport, ValidateError> {
    let of =
        |case: &Case| -> Vec<&SeedRun> { all.iter().filter(|r| r.case_id == case.id).collect() };
    let mut checks = Vec::new();
    let mut whys = Vec::new();
    let mut figures = Vec::new();
    let mut sizes = Vec::new();
    for case in cases {
        let runs = of(case);
        let (c, w) = match &case.kind {
            CaseKind::Calibration { .. } => calibration::checks(case, &runs, refs),
            // a beam of the explicit cross-check: only its rows against the implicit case
            CaseKind::Bosco { .. } if case.explicit_cross_check() => (Vec::new(), Vec::new()),
            CaseKind::Bosco { .. } => bosco::case_checks(case, &runs, refs),
            CaseKind::Shear { .. } if case.explicit_cross_check() => (Vec::new(), Vec::new()),
            CaseKind::Shear { d_mm } => {
                let (c, w, v) = shear::case_checks(case, &runs, refs);
                sizes.push((
                    *d_mm,
                    v,
                    runs.iter().map(|r| r.command.clone()).collect::<Vec<_>>(),
                ));
                (c, w)
            }
        };
        checks.extend(c);
        whys.extend(w);
        figures.push(figure(case, &runs, figures_dir)?);
    }
    // K = 5 against K = 0.001, per Table 2 label with both
    for case in cases {
        if let CaseKind::Bosco { label, k } = &case.kind {
            if *k != cases::K_HIGH || case.solver.is_some() {
                continue;
            }
            let low = cases.iter().find(|c| {
                c.solver.is_none()
                    && matches!(&c.kind, CaseKind::Bosco { label: l, k } if l == label && *k == cases::K_LOW)
            });
            if let Some(low) = low {
                let c = bosco::bond_comparison(label, &of(low), &of(case));
                if !matches!(c.verdict, Verdict::Pass) {
                    whys.push(Why::new(
                        &c,
                        match &c.verdict {
                            Verdict::NoData(_) => "The runs did not get far enough past cracking to compare the two bonds.",
                            _ => "The high-stiffness bond did not stiffen the cracked response: with the bond far from its \
                                  plateau (§2.4), K only sets how much of the bar's force reaches the particles near the \
                                  crack.",
                        },
                    ));
                }
                checks.push(c);
            }
        }
    }
    // the explicit cross-check against the implicit case of the same scenario (SPEC §6)
    for case in cases.iter().filter(|c| c.explicit_cross_check()) {
        let (section, subject) = match &case.kind {
            CaseKind::Calibration { table, test, .. } => (
                table.section(),
                match test {
                    cases::BlockTest::Tension => "tension block".to_string(),
                    cases::BlockTest::Compression => "compression block".to_string(),
                },
            ),
            CaseKind::Bosco { label, k } => {
                (bosco::SECTION.to_string(), format!("{label}, K = {k}"))
            }
            CaseKind::Shear { d_mm } => (shear::SECTION.to_string(), format!("d = {d_mm} mm")),
        };
        let implicit = cases
            .iter()
            .find(|c| c.solver.is_none() && c.scenario == case.scenario && c.kind == case.kind);
        if let Some(implicit) = implicit {
            let (c, w) = cross_check::solver_checks(&section, &subject, &of(implicit), &of(case));
            checks.extend(c);
            whys.extend(w);
        }
    }
    if sizes.len() > 1 {
        sizes.sort_by(|a, b| a.0.total_cmp(&b.0));
        let v: Vec<(f64, Option<f64>)> = sizes.iter().map(|s| (s.0, s.1)).collect();
        let commands: Vec<String> = sizes.iter().flat_map(|s| s.2.clone()).collect();
        for c in shear::size_checks(&v, &commands) {
            if c.verdict == Verdict::Miss {
                whys.push(Why::new(
                    &c,
                    "The nominal shear strength did not fall with size: the fracture process zone (set by the particle \
                     size and G_ft) is not small against the depth, or the larger beams failed in flexure.",
                ));
            }
            checks.push(c);
        }
    }
    let summary_figures = write_summary_figures(cases, all, refs, figures_dir)?;
    Ok(ValidationReport {
        quick: false,
        only: Vec::new(),
        seeds: Vec::new(),
        cases: cases.iter().map(|c| c.id.clone()).collect(),
        checks,
        whys,
        runs: all.iter().map(RunRow::of).collect(),
        figures,
        summary_figures,
        report_path: PathBuf::new(),
        wall_s: 0.0,
        revision: None,
    })
}

/// Write the figures across cases into `dir`: `table2_peaks.svg` when there are Bosco cases,
/// `size_effect.svg` when two or more Bažant–Kazemi depths have a seed through its peak.
fn write_summary_figures(
    cases: &[Case],
    all: &[SeedRun],
    refs: &References,
    dir: &Path,
) -> Result<Vec<SummaryFigure>, ValidateError> {
    let mut out = Vec::new();
    let columns = summary_figures::peak_columns(cases, all, refs);
    if !columns.is_empty() {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let path = dir.join("table2_peaks.svg");
        std::fs::write(&path, summary_figures::peaks_svg(&columns)).map_err(io(&path))?;
        out.push(SummaryFigure {
            section: bosco::SECTION.to_string(),
            path,
            caption: "peak loads of every beam, bond and seed against Table 2".to_string(),
        });
    }
    let sizes = summary_figures::size_points(cases, all, refs);
    if sizes.iter().filter(|p| !p.seeds.is_empty()).count() > 1 {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let path = dir.join("size_effect.svg");
        std::fs::write(&path, summary_figures::size_effect_svg(&sizes)).map_err(io(&path))?;
        out.push(SummaryFigure {
            section: shear::SECTION.to_string(),
            path,
            caption: "nominal shear strength against depth".to_string(),
        });
    }
    Ok(out)
}

/// Write the overlay of the seeds of a case and find the crack picture of its first seed.
fn figure(case: &Case, runs: &[&SeedRun], dir: &Path) -> Result<Figure, ValidateError> {
    let with_steps: Vec<&&SeedRun> = runs.iter().filter(|r| !r.records.is_empty()).collect();
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let curves = if with_steps.is_empty() {
        None
    } else {
        let path = dir.join(format!("{}_curves.svg", case.id));
        let names: Vec<String> = with_steps
            .iter()
            .map(|r| format!("seed {}", r.seed))
            .collect();
        let curves: Vec<(&str, &[StepRecord])> = with_steps
            .iter()
            .zip(&names)
            .map(|(r, n)| (n.as_str(), r.records.as_slice()))
            .collect();
        let title = format!("{} ({})", case.id, case.scenario.display());
        crate::output::curve::write_overlay_svg(&path, &title, &curves).map_err(io(&path))?;
        Some(path)
    };
    // the first seed that has a crack picture (a run killed without a summary has none)
    let cracks = match runs
        .iter()
        .map(|r| (r.dir.join("cracks.svg"), r.seed))
        .find(|(p, _)| p.exists())
    {
        Some((src, seed)) => {
            let dst = dir.join(format!("{}_cracks.svg", case.id));
            std::fs::copy(&src, &dst).map_err(io(&dst))?;
            Some((dst, seed))
        }
        None => None,
    };
    Ok(Figure {
        section: section_of(case),
        case_id: case.id.clone(),
        curves,
        cracks,
    })
}

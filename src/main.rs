//! `rcdem`: command line of the discrete particle model (SPEC §7).

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rcdem::job::{self, RunOptions};
use rcdem::record::StepRecord;
use rcdem::scenario::{Scenario, SolverKind};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Print a line to standard output. A closed pipe (`rcdem check … | head`) ends the program
/// quietly with success instead of a panic; any other write error is reported.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        if let Err(e) = writeln!(out, $($arg)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            eprintln!("error: writing to standard output: {e}");
            std::process::exit(1);
        }
    }};
}

#[derive(Parser)]
#[command(
    name = "rcdem",
    version,
    about = "2D discrete particle model of plain and reinforced concrete fracture"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum SolverArg {
    Implicit,
    Explicit,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a scenario file and print what it will build.
    Check { scenario: PathBuf },
    /// Generate the packing only: packing.csv, packing.json, packing.svg.
    Generate {
        scenario: PathBuf,
        #[arg(long)]
        out: Option<PathBuf>,
        /// Packing seed instead of the scenario's `seed` (a whole number ≥ 0).
        #[arg(long, value_parser = seed_arg, allow_negative_numbers = true)]
        seed: Option<u64>,
    },
    /// Follow the load path of a scenario and write curve.csv, summary.json and pictures.
    Run {
        scenario: PathBuf,
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long, value_enum)]
        solver: Option<SolverArg>,
        /// Packing seed instead of the scenario's `seed` (a whole number ≥ 0).
        #[arg(long, value_parser = seed_arg, allow_negative_numbers = true)]
        seed: Option<u64>,
        /// Threads for factorizations and law updates (at least 1).
        #[arg(long, default_value_t = 1, value_parser = threads_arg, allow_negative_numbers = true)]
        threads: usize,
        #[arg(long)]
        quiet: bool,
        /// Stop at this load-point deflection (mm) instead of the scenario's
        /// `solver.max_deflection_mm`.
        #[arg(long, allow_negative_numbers = true)]
        max_deflection_mm: Option<f64>,
        /// Write `checkpoint.bin` into the output folder every this many seconds and when the
        /// run is stopped by SIGINT or SIGTERM (implicit solver; 0: never).
        #[arg(long, default_value_t = 600.0, allow_negative_numbers = true)]
        checkpoint_every_s: f64,
        /// Continue the run in the output folder from its `checkpoint.bin` (same scenario,
        /// --seed, --max-deflection-mm, --threads and build): the path goes on bit for bit as
        /// if the run had not stopped.
        #[arg(long)]
        resume: bool,
    },
    /// Run both solvers on the same assembly: wall time, steps, factorizations, peak, initial
    /// stiffness and their ratios (bench.json, curve_overlay.svg).
    Bench {
        #[arg(default_value = "scenarios/bosco_1990/ae8.toml")]
        scenario: PathBuf,
        #[arg(long)]
        out: Option<PathBuf>,
        /// Follow both paths only to this load-point deflection (mm).
        #[arg(long, allow_negative_numbers = true)]
        max_deflection_mm: Option<f64>,
        /// Threads for factorizations and law updates, both solvers (at least 1).
        #[arg(long, default_value_t = 1, value_parser = threads_arg, allow_negative_numbers = true)]
        threads: usize,
    },
    /// Run the validation cases (each with two seeds) and write validation/report.md.
    Validate(ValidateArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // SIGINT / SIGTERM: the solver stops before its next step and writes everything (a second
    // signal ends the program at once)
    let handler = ctrlc::set_handler(|| {
        if rcdem::interrupt::requested() {
            std::process::exit(130);
        }
        rcdem::interrupt::request();
    });
    if let Err(e) = handler {
        eprintln!("warning: no signal handler ({e}); an interrupted run keeps only its curve");
    }
    let result = dispatch(cli);
    if rcdem::interrupt::requested() {
        if let Err(e) = &result {
            eprintln!("error: {e:#}");
        }
        eprintln!("interrupted: the results up to the last converged step are written");
        return ExitCode::from(130);
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// `--seed`: a whole number of at least 0 (what the scenario's `seed` allows).
fn seed_arg(v: &str) -> Result<u64, String> {
    v.parse::<u64>()
        .map_err(|e| format!("must be a whole number ≥ 0, at most {} ({e})", u64::MAX))
}

/// `--threads`: a whole number of at least 1.
fn threads_arg(v: &str) -> Result<usize, String> {
    match v.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        Ok(_) => Err("must be at least 1".to_string()),
        Err(e) => Err(format!("must be a whole number ≥ 1 ({e})")),
    }
}

/// Create the output folder (`--out`, or its default `out/<name>`) and make sure a file can be
/// written in it, before any work: a folder that cannot be written is reported as such.
fn out_folder(dir: &Path, given: bool) -> Result<()> {
    let what = if given {
        format!("--out {}", dir.display())
    } else {
        format!("output folder {} (the default of --out)", dir.display())
    };
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{what}: cannot create the output folder"))?;
    let probe = dir.join(".rcdem-write-probe");
    std::fs::write(&probe, b"")
        .with_context(|| format!("{what}: cannot write into the output folder"))?;
    // (the probe is ours; a failure to remove it is not worth stopping for)
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

fn load(path: &Path, seed: Option<u64>) -> Result<Scenario> {
    let mut s = Scenario::load(path)?;
    if let Some(seed) = seed {
        s.seed = seed;
    }
    Ok(s)
}

/// Override the scenario's deflection stop from the command line.
fn stop_at(s: &mut Scenario, max_deflection_mm: Option<f64>) -> Result<()> {
    if let Some(d) = max_deflection_mm {
        if !(d.is_finite() && d > 0.0) {
            anyhow::bail!("--max-deflection-mm = {d}: must be a positive number of millimetres");
        }
        s.solver.max_deflection_mm = d;
    }
    Ok(())
}

fn default_out(s: &Scenario, out: Option<PathBuf>) -> PathBuf {
    out.unwrap_or_else(|| PathBuf::from("out").join(&s.name))
}

fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Check { scenario } => {
            let s = load(&scenario, None)?;
            say!("{}: valid", scenario.display());
            say!("{}", s.describe());
            let (_, p, m) =
                job::prepare(&s).with_context(|| format!("building {}", scenario.display()))?;
            say!(
                "builds: {} particles, {} contacts, {} bar segments, {} bar–particle interfaces, {} plate ties, {} free DOFs",
                p.particles.len(),
                p.contacts.len(),
                p.segments.len(),
                p.interfaces.len(),
                p.ties.len(),
                m.n_eq()
            );
            Ok(())
        }
        Command::Generate {
            scenario,
            out,
            seed,
        } => {
            let s = load(&scenario, seed)?;
            let given = out.is_some();
            let dir = default_out(&s, out);
            out_folder(&dir, given)?;
            let (spec, p, _) =
                job::prepare(&s).with_context(|| format!("building {}", scenario.display()))?;
            let summary = job::write_packing_files(&dir, &spec, &p)?;
            say!("{summary}");
            say!(
                "wrote {}/packing.csv, packing.json, packing.svg",
                dir.display()
            );
            Ok(())
        }
        Command::Run {
            scenario,
            out,
            solver,
            seed,
            threads,
            quiet,
            max_deflection_mm,
            checkpoint_every_s,
            resume,
        } => {
            let mut s = load(&scenario, seed)?;
            stop_at(&mut s, max_deflection_mm)?;
            if !(checkpoint_every_s.is_finite() && checkpoint_every_s >= 0.0) {
                anyhow::bail!(
                    "--checkpoint-every-s = {checkpoint_every_s}: must be a number of seconds ≥ 0 (0: no checkpoints)"
                );
            }
            let given = out.is_some();
            let dir = default_out(&s, out);
            out_folder(&dir, given)?;
            let solver = match solver {
                Some(SolverArg::Implicit) => SolverKind::Implicit,
                Some(SolverArg::Explicit) => SolverKind::Explicit,
                None => s.solver.kind,
            };
            if threads > 1 {
                rayon_threads(threads)?;
            }
            let bar = progress_bar(quiet);
            let mut show = |r: &StepRecord, peak: f64| {
                bar.set_position(r.step as u64);
                bar.set_message(format!(
                    "P {:.3} kN (peak {:.3}) δ {:.4} mm | {} damaged | {}",
                    r.load_kn, peak, r.deflection_mm, r.damaged_contacts, r.control
                ));
            };
            let opts = RunOptions {
                out_dir: dir.clone(),
                solver,
                threads,
                progress: Some(&mut show),
                checkpoint_every_s: (checkpoint_every_s > 0.0).then_some(checkpoint_every_s),
                resume,
            };
            let result = job::run(&s, opts);
            bar.finish_and_clear();
            let report = result.with_context(|| {
                format!(
                    "run of {} (results so far in {})",
                    scenario.display(),
                    dir.display()
                )
            })?;
            let sm = &report.summary;
            say!(
                "{}: peak {:.3} kN at {:.4} mm, initial stiffness {:.2} kN/mm, {} steps, {} iterations, {} factorizations, dissipated {:.4} J, {:.1} s",
                sm.scenario,
                sm.peak_load_kn,
                sm.deflection_at_peak_mm,
                sm.initial_stiffness_kn_per_mm,
                sm.steps,
                sm.iterations,
                sm.factorizations,
                sm.dissipated_j,
                sm.wall_s
            );
            say!(
                "stopped: {} ({})",
                sm.stop_reason,
                if sm.completed {
                    "completed"
                } else {
                    "not completed"
                }
            );
            say!("wrote {}", report.out_dir.display());
            let cp = report.out_dir.join(rcdem::checkpoint::CHECKPOINT_FILE);
            if cp.exists() {
                let mut same = seed.map(|n| format!(" --seed {n}")).unwrap_or_default();
                if let Some(d) = max_deflection_mm {
                    same += &format!(" --max-deflection-mm {d}");
                }
                if threads > 1 {
                    same += &format!(" --threads {threads}");
                }
                say!(
                    "checkpoint {}: continue with `rcdem run {}{same} --out {} --resume` (with this build)",
                    cp.display(),
                    scenario.display(),
                    report.out_dir.display()
                );
            }
            Ok(())
        }
        Command::Bench {
            scenario,
            out,
            max_deflection_mm,
            threads,
        } => bench(scenario, out, max_deflection_mm, threads),
        Command::Validate(a) => validate(a),
    }
}

fn bench(
    scenario: PathBuf,
    out: Option<PathBuf>,
    max_deflection_mm: Option<f64>,
    threads: usize,
) -> Result<()> {
    if threads > 1 {
        rayon_threads(threads)?;
    }
    let mut s = load(&scenario, None)?;
    stop_at(&mut s, max_deflection_mm)?;
    let given = out.is_some();
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-bench", s.name)));
    out_folder(&dir, given)?;
    let r = rcdem::bench::run(&s, &dir, threads)
        .with_context(|| format!("bench of {}", scenario.display()))?;
    say!(
        "{}: {} particles, {} contacts, {} DOFs",
        r.scenario,
        r.particles,
        r.contacts,
        r.dofs
    );
    for f in [&r.implicit, &r.explicit] {
        say!(
            "  {:8} {:8.2} s  {:5} steps  {:9} iterations/cycles  {:5} factorizations  peak {:.3} kN at {:.4} mm  k0 {:.2} kN/mm  D {:.4} J  {}",
            f.solver, f.wall_s, f.steps, f.iterations, f.factorizations, f.peak_load_kn, f.deflection_at_peak_mm,
            f.initial_stiffness_kn_per_mm, f.dissipated_j, if f.completed { "completed" } else { "not completed" }
        );
    }
    say!(
        "  implicit phases: assembly {:.2} s, factorization {:.2} s, solves {:.2} s, laws {:.2} s, jumps {:.2} s; {} rejected attempts, {} iterations in all",
        r.implicit.time_assembly_s,
        r.implicit.time_factorization_s,
        r.implicit.time_solve_s,
        r.implicit.time_laws_s,
        r.implicit.time_jumps_s,
        r.implicit.rejected_attempts,
        r.implicit.all_iterations
    );
    say!(
        "  explicit/implicit: time {:.2}, initial stiffness {:+.2} %, peak {:+.2} %, dissipated {:+.2} %",
        r.speed_ratio,
        100.0 * r.stiffness_difference,
        100.0 * r.peak_difference,
        100.0 * r.dissipation_difference
    );
    say!("wrote {}/bench.json, curve_overlay.svg", dir.display());
    Ok(())
}

/// The options of `rcdem validate`.
#[derive(clap::Args)]
struct ValidateArgs {
    /// A subset with seed 1 (the tension block and AE0 by both solvers, AE5, AE8, AE5 K = 5; about
    /// a minute), into validation/quick/.
    #[arg(long)]
    quick: bool,
    /// Folder of the runs (default validation/runs; validation/quick/runs with --quick).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Reuse runs already in the output folder; a run stopped with a checkpoint (Ctrl-C, or
    /// killed after its first 10 minutes) is continued from it.
    #[arg(long)]
    reuse: bool,
    /// Run nothing: write the report from the runs in the output folder (missing runs are
    /// reported as not run, with the command that runs them).
    #[arg(long)]
    report_only: bool,
    /// Run only this case (repeatable; e.g. `--case ae5 --case ae5_k5`): the report still
    /// covers every case, the others read from the runs in the output folder.
    #[arg(long = "case", value_name = "ID")]
    cases: Vec<String>,
    /// The report (default validation/report.md; validation/quick/report.md with --quick;
    /// OUT/report.md with --out).
    #[arg(long)]
    report: Option<PathBuf>,
    /// Runs at a time, each on one thread (at least 1; the runs and the report's checks are
    /// the same whatever the number).
    #[arg(long, default_value_t = 1, value_parser = threads_arg, allow_negative_numbers = true)]
    jobs: usize,
    /// No progress bars.
    #[arg(long)]
    quiet: bool,
}

fn validate(a: ValidateArgs) -> Result<()> {
    let base = if a.quick {
        rcdem::validate::ValidateOptions::quick()
    } else {
        rcdem::validate::ValidateOptions::default()
    };
    let mut opts = rcdem::validate::ValidateOptions {
        reuse: a.reuse,
        report_only: a.report_only,
        only: a.cases,
        jobs: a.jobs,
        ..base
    };
    if let Some(o) = a.out {
        // the report beside the runs, so that runs elsewhere never replace the committed report
        opts.report_path = o.join("report.md");
        opts.out_dir = o;
    }
    if let Some(r) = a.report {
        opts.report_path = r;
    }
    let bars = ValidateBars::new(a.quiet);
    let shown = bars.clone();
    opts.progress = Some(Box::new(move |e| shown.show(e)));
    let result = rcdem::validate::run(&opts);
    bars.finish();
    let report = result.context("validation")?;
    say!(
        "wrote {} and its checks as {} ({} runs, {:.0} s)",
        report.report_path.display(),
        report.report_path.with_extension("csv").display(),
        report.runs.len(),
        report.wall_s
    );
    Ok(())
}

/// The progress of `rcdem validate` on a terminal: a bar over the runs and a line per running
/// run (step, load, peak, deflection, damage), a line printed above them as each run ends;
/// hidden when standard error is not a terminal or with `--quiet`.
#[derive(Clone)]
struct ValidateBars {
    multi: indicatif::MultiProgress,
    runs: ProgressBar,
    running: std::sync::Arc<std::sync::Mutex<Vec<RunningBar>>>,
}

/// The spinner of one running run, by case and seed.
type RunningBar = ((String, u64), ProgressBar);

impl ValidateBars {
    fn new(quiet: bool) -> ValidateBars {
        let multi = indicatif::MultiProgress::new();
        if quiet || !std::io::stderr().is_terminal() {
            multi.set_draw_target(ProgressDrawTarget::hidden());
        }
        let runs = multi.add(ProgressBar::new(0));
        runs.set_style(
            ProgressStyle::with_template("runs {pos}/{len} [{elapsed}] {wide_bar}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        ValidateBars {
            multi,
            runs,
            running: Default::default(),
        }
    }

    fn show(&self, e: &rcdem::validate::ProgressEvent<'_>) {
        use rcdem::validate::ProgressEvent;
        let Ok(mut running) = self.running.lock() else {
            return;
        };
        match e {
            ProgressEvent::RunStarted {
                case, seed, total, ..
            } => {
                self.runs.set_length(*total as u64);
                let bar = self.multi.add(ProgressBar::new_spinner());
                bar.set_style(
                    ProgressStyle::with_template("{spinner} {prefix} step {pos} {msg} [{elapsed}]")
                        .unwrap_or_else(|_| ProgressStyle::default_spinner()),
                );
                bar.set_prefix(format!("{case} seed {seed}"));
                bar.enable_steady_tick(std::time::Duration::from_millis(200));
                running.push(((case.to_string(), *seed), bar));
            }
            ProgressEvent::Step {
                case,
                seed,
                record: r,
                peak_kn,
            } => {
                if let Some((_, bar)) = running.iter().find(|(k, _)| k.0 == *case && k.1 == *seed) {
                    bar.set_position(r.step as u64);
                    bar.set_message(format!(
                        "P {:.3} kN (peak {:.3}) δ {:.4} mm | {} damaged | {}",
                        r.load_kn, peak_kn, r.deflection_mm, r.damaged_contacts, r.control
                    ));
                }
            }
            ProgressEvent::RunFinished {
                case,
                seed,
                index,
                total,
                status,
            } => {
                if let Some(k) = running
                    .iter()
                    .position(|(k, _)| k.0 == *case && k.1 == *seed)
                {
                    let (_, bar) = running.remove(k);
                    bar.finish_and_clear();
                    self.multi.remove(&bar);
                }
                self.runs.inc(1);
                self.multi
                    .println(format!("[{index}/{total}] {case} seed {seed}: {status}"))
                    .ok();
            }
        }
    }

    fn finish(&self) {
        if let Ok(running) = self.running.lock() {
            for (_, bar) in running.iter() {
                bar.finish_and_clear();
            }
        }
        self.runs.finish_and_clear();
    }
}

/// `n` threads for the factorizations (faer) and the law updates (rayon's global pool).
fn rayon_threads(n: usize) -> Result<()> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build_global()
        .context("starting the thread pool")?;
    faer::set_global_parallelism(faer::Par::rayon(n));
    Ok(())
}

/// A bar on a terminal; hidden when stderr is not a terminal or with --quiet.
fn progress_bar(quiet: bool) -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    } else {
        bar.set_style(
            ProgressStyle::with_template("{spinner} step {pos} {msg} [{elapsed}]")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        bar.enable_steady_tick(std::time::Duration::from_millis(200));
    }
    bar
}

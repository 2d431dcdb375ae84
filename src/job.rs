//! The main job: scenario → packing → model → solver → records and output files.
//!
//! Everything a run computes is written as it goes (`curve.csv` flushed per step, ParaView files
//! every N steps); `summary.json` is written at the end, also when the solver fails, so a failed
//! or killed run keeps everything computed so far.

use crate::checkpoint::{self, CheckpointError, RunCheckpoint, CHECKPOINT_FILE};
use crate::error::{ModelError, PackingError, ScenarioError, SolverError};
use crate::implicit::{self, Observer, Outcome, PathCheckpoint};
use crate::model::Model;
use crate::output::{
    crack_table::write_crack_table,
    cracks::write_cracks_svg,
    curve::write_curve_svg,
    section::{section_at_main_crack, write_section_table, Section},
    vtk::VtkSeries,
};
use crate::packing::{self, Packing, PackingSpec};
use crate::record::{CurveWriter, StepRecord, Summary};
use crate::scenario::{Scenario, SolverKind};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Anything that stops a job, with the file or stage at fault.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Packing(#[from] PackingError),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Solver(#[from] SolverError),
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    /// A request the run cannot honour (named with the option at fault).
    #[error("{0}")]
    Usage(String),
    /// The cause is the error's source (printed by the CLI's error chain).
    #[error("{path}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> JobError + '_ {
    move |source| JobError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Progress callback: the accepted step and the peak load so far (kN).
pub type Progress<'a> = &'a mut dyn FnMut(&StepRecord, f64);

/// How to run.
pub struct RunOptions<'a> {
    pub out_dir: PathBuf,
    pub solver: SolverKind,
    pub threads: usize,
    /// Called after every accepted step (progress display).
    pub progress: Option<Progress<'a>>,
    /// Write `checkpoint.bin` every this many seconds and when the run is stopped from outside
    /// (implicit solver; `None`: never).
    pub checkpoint_every_s: Option<f64>,
    /// Continue the run in `out_dir` from its `checkpoint.bin` instead of starting it.
    pub resume: bool,
}

/// What a finished run reports.
#[derive(Debug)]
pub struct RunReport {
    pub summary: Summary,
    pub outcome: Outcome,
    pub out_dir: PathBuf,
}

/// Generate the packing of a scenario and build its model.
pub fn prepare(s: &Scenario) -> Result<(PackingSpec, Packing, Model), JobError> {
    let spec = s.packing_spec();
    let packing = packing::generate(&spec)?;
    let model = Model::build(s, &packing)?;
    model.check_support()?;
    Ok((spec, packing, model))
}

/// Write `packing.csv`, `packing.json` and `packing.svg` into `dir`.
pub fn write_packing_files(
    dir: &Path,
    spec: &PackingSpec,
    p: &Packing,
) -> Result<packing::PackingSummary, JobError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let summary = packing::summarize(spec, p);
    let csv = dir.join("packing.csv");
    crate::output::packing::write_packing_csv(&csv, p).map_err(io(&csv))?;
    let json = dir.join("packing.json");
    crate::output::packing::write_packing_json(&json, &summary).map_err(io(&json))?;
    let svg = dir.join("packing.svg");
    crate::output::packing::write_packing_svg(&svg, spec, p).map_err(io(&svg))?;
    Ok(summary)
}

/// Observer writing the curve and the ParaView series as the run goes.
struct Files<'a, 'b> {
    curve: CurveWriter,
    curve_path: PathBuf,
    vtk: VtkSeries,
    vtk_every: usize,
    /// The last peak written to the ParaView series.
    vtk_peak: f64,
    peak: f64,
    /// Three-point bending: the free body at the main crack of the peak state (`section.csv`).
    sections: bool,
    peak_section: Option<(usize, Section)>,
    progress: &'b mut Option<Progress<'a>>,
    checkpoints: Checkpoints,
}

/// When and where [`Files`] writes the run's checkpoint, and what it records of the run.
struct Checkpoints {
    every_s: Option<f64>,
    path: PathBuf,
    /// Last checkpoint written (or the start of this part of the run).
    last: Instant,
    /// Start of this part of the run, and the wall time of the parts before it (s).
    start: Instant,
    wall_before_s: f64,
    scenario_json: String,
    threads: usize,
    resumed_at: Vec<usize>,
}

impl Observer for Files<'_, '_> {
    fn on_step(
        &mut self,
        model: &Model,
        u: &[f64],
        r: &StepRecord,
        new_peak: bool,
    ) -> Result<(), SolverError> {
        self.curve
            .push(r)
            .map_err(|e| SolverError::Output(format!("{}: {e}", self.curve_path.display())))?;
        if new_peak {
            self.peak = r.load_kn;
            if self.sections {
                self.peak_section =
                    section_at_main_crack(model, r.load_kn * 1e3).map(|sec| (r.step, sec));
            }
        }
        // ParaView: every `vtk_every` steps and at each new peak 2 % above the last one written
        let periodic = self.vtk_every > 0 && r.step.is_multiple_of(self.vtk_every);
        let at_peak = new_peak && r.load_kn > 1.02 * self.vtk_peak;
        if periodic || at_peak {
            if at_peak {
                self.vtk_peak = r.load_kn;
            }
            self.vtk
                .write(r.step, r.load_kn, model, u)
                .map_err(|e| SolverError::Output(format!("{}: {e}", self.vtk.dir().display())))?;
        }
        if let Some(p) = self.progress.as_mut() {
            p(r, self.peak);
        }
        Ok(())
    }

    fn keeps_checkpoints(&self) -> bool {
        self.checkpoints.every_s.is_some()
    }

    fn wants_checkpoint(&mut self, _next_step: usize, stopping: bool) -> bool {
        let c = &self.checkpoints;
        match c.every_s {
            None => false,
            Some(every) => stopping || c.last.elapsed().as_secs_f64() >= every,
        }
    }

    fn on_checkpoint(&mut self, path: &PathCheckpoint) -> Result<(), SolverError> {
        let c = &mut self.checkpoints;
        let cp = RunCheckpoint {
            build: env!("RCDEM_BUILD").to_string(),
            scenario_json: c.scenario_json.clone(),
            threads: c.threads,
            wall_s: c.wall_before_s + c.start.elapsed().as_secs_f64(),
            resumed_at: c.resumed_at.clone(),
            vtk_entries: self.vtk.entries().to_vec(),
            vtk_peak_kn: self.vtk_peak,
            peak_kn: self.peak,
            peak_section: self.peak_section.clone(),
            path,
        };
        checkpoint::write(&c.path, &cp)
            .map_err(|e| SolverError::Output(format!("{}: {e}", c.path.display())))?;
        c.last = Instant::now();
        Ok(())
    }
}

/// The files a run writes into its folder. [`run`] removes those an earlier run left there
/// before it starts, so a run that fails or is stopped early is never read back (by a user or
/// by `rcdem validate`) with an older run's curve, crack table or ParaView frames.
pub const RUN_FILES: [&str; 10] = [
    CHECKPOINT_FILE,
    "packing.csv",
    "packing.json",
    "packing.svg",
    "summary.json",
    "curve.csv",
    "curve.svg",
    "cracks.svg",
    "cracks.csv",
    "section.csv",
];

/// Remove what an earlier run left in `dir` ([`RUN_FILES`] and `vtk/`); other files are kept.
fn clear_previous(dir: &Path) -> Result<(), JobError> {
    for f in RUN_FILES {
        let p = dir.join(f);
        match std::fs::remove_file(&p) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(io(&p)(e)),
            _ => {}
        }
    }
    let v = dir.join("vtk");
    match std::fs::remove_dir_all(&v) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io(&v)(e)),
        _ => Ok(()),
    }
}

/// Read the checkpoint a run is continued from and check that it is this run's.
fn read_checkpoint(
    path: &Path,
    scenario_json: &str,
    threads: usize,
    solver: SolverKind,
) -> Result<RunCheckpoint<PathCheckpoint>, JobError> {
    if solver != SolverKind::Implicit {
        return Err(JobError::Usage(
            "--resume: checkpoints are written and continued by the implicit solver only".into(),
        ));
    }
    if !path.exists() {
        return Err(JobError::Usage(format!(
            "--resume: there is no checkpoint {} (a run leaves one when it is stopped by SIGINT or SIGTERM, or killed after its first checkpoint; a run that completed, failed or reached max_steps removes it)",
            path.display()
        )));
    }
    let cp = checkpoint::read(path)?;
    cp.check(path, scenario_json, threads, env!("RCDEM_BUILD"))?;
    Ok(cp)
}

/// Run a scenario end to end (or continue it from its checkpoint, [`RunOptions::resume`]). A solver failure is returned as an error after `summary.json`
/// (with `completed = false`) and everything before it are on disk.
pub fn run(s: &Scenario, mut opts: RunOptions) -> Result<RunReport, JobError> {
    let start = Instant::now();
    let dir = opts.out_dir.clone();
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let cp_path = dir.join(CHECKPOINT_FILE);
    let scenario_json = serde_json::to_string(s)
        .map_err(|e| JobError::Usage(format!("scenario {}: cannot be recorded: {e}", s.name)))?;
    let threads = opts.threads.max(1);
    let resumed = if opts.resume {
        Some(read_checkpoint(
            &cp_path,
            &scenario_json,
            threads,
            opts.solver,
        )?)
    } else {
        clear_previous(&dir)?;
        None
    };
    let (spec, p, mut model) = prepare(s)?;
    model.threads = threads;
    write_packing_files(&dir, &spec, &p)?;
    let curve_path = dir.join("curve.csv");
    let mut curve = CurveWriter::create(&curve_path).map_err(io(&curve_path))?;
    let vtk_dir = dir.join("vtk");
    let vtk = match &resumed {
        None => VtkSeries::new(&vtk_dir),
        Some(cp) => VtkSeries::continue_from(&vtk_dir, &cp.vtk_entries),
    }
    .map_err(io(&vtk_dir))?;
    if let Some(cp) = &resumed {
        // the curve of the steps before the checkpoint (a killed run may have written more)
        for r in cp.path.records() {
            curve.push(r).map_err(io(&curve_path))?;
        }
    }
    let mut resumed_at = resumed
        .as_ref()
        .map(|cp| cp.resumed_at.clone())
        .unwrap_or_default();
    if let Some(cp) = &resumed {
        resumed_at.push(cp.path.next_step);
    }
    let wall_before_s = resumed.as_ref().map(|cp| cp.wall_s).unwrap_or(0.0);
    let mut files = Files {
        curve,
        curve_path,
        vtk,
        vtk_every: s.solver.vtk_every,
        vtk_peak: resumed.as_ref().map(|cp| cp.vtk_peak_kn).unwrap_or(0.0),
        peak: resumed.as_ref().map(|cp| cp.peak_kn).unwrap_or(0.0),
        sections: s.loading.kind == crate::scenario::LoadingKind::ThreePoint,
        peak_section: resumed.as_ref().and_then(|cp| cp.peak_section.clone()),
        progress: &mut opts.progress,
        checkpoints: Checkpoints {
            every_s: opts.checkpoint_every_s,
            path: cp_path.clone(),
            last: start,
            start,
            wall_before_s,
            scenario_json,
            threads,
            resumed_at: resumed_at.clone(),
        },
    };
    let par = if opts.threads > 1 {
        faer::Par::rayon(opts.threads)
    } else {
        faer::Par::Seq
    };
    let outcome = match opts.solver {
        SolverKind::Implicit => {
            let mut settings = implicit::Settings::from_scenario(s, &model);
            settings.par = par;
            match resumed {
                None => implicit::run(&mut model, &settings, &mut files)?,
                Some(cp) => implicit::resume(&mut model, &settings, &mut files, cp.path)?,
            }
        }
        SolverKind::Explicit => {
            let settings = crate::explicit::ExplicitSettings::from_scenario(s, &model);
            crate::explicit::run(&mut model, &settings, &mut files)?
        }
    };
    // the checkpoint stays only for a run stopped from outside (it continues from there); a run
    // that completed, failed or reached its step limit would go the same way again
    let interrupted =
        outcome.failure.is_none() && outcome.stop_reason == crate::interrupt::STOP_REASON;
    if !interrupted {
        match std::fs::remove_file(&cp_path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(io(&cp_path)(e)),
            _ => {}
        }
    }
    let mut summary = Summary {
        scenario: s.name.clone(),
        solver: match opts.solver {
            SolverKind::Implicit => "implicit".into(),
            SolverKind::Explicit => "explicit".into(),
        },
        seed: s.seed,
        particles: model.particles,
        bar_segments: model.segments,
        contacts: model.count(crate::interaction::Kind::ParticleParticle),
        dofs: model.n_eq(),
        completed: outcome.completed,
        stop_reason: outcome.stop_reason.clone(),
        time_assembly_s: outcome.timings.assembly,
        time_factorization_s: outcome.timings.factorization,
        time_solve_s: outcome.timings.solve,
        time_laws_s: outcome.timings.laws,
        time_jumps_s: outcome.timings.jumps,
        rejected_attempts: outcome.timings.rejected_attempts,
        all_iterations: outcome.timings.all_iterations,
        lock_retries: outcome.timings.lock_retries,
        lock_rescues: outcome.timings.lock_rescues,
        held_bonds: outcome.timings.held_bonds,
        settled_jumps: outcome.timings.settled_jumps,
        completed_stalls: outcome.timings.completed_stalls,
        early_completions: outcome.timings.early_completions,
        jump_restarts: outcome.timings.jump_restarts,
        local_reverts: outcome.timings.local_reverts,
        stood_relaxed_on: outcome.timings.stood_relaxed_on,
        stood_relaxed: outcome.timings.stood_relaxed,
        last_resort_steps: outcome.timings.last_resort_steps,
        failed_jumps: outcome.timings.failed_jumps,
        elastic_mass_retries: outcome.timings.elastic_mass_retries,
        ..Summary::default()
    };
    summary.fill_from_records(&outcome.records);
    summary.regularized_bodies = model.regularized_bodies();
    summary.factorizations = outcome.factorizations;
    summary.wall_s = wall_before_s + start.elapsed().as_secs_f64();
    summary.resumed_at_steps = resumed_at;
    if let Some(f) = &outcome.failure {
        summary.stop_reason = format!("solver failure: {f}");
    }
    let sp = dir.join("summary.json");
    summary.write(&sp).map_err(io(&sp))?;
    // pictures and the last ParaView frame of the final (converged) state
    let title = format!("{} ({}, seed {})", s.name, summary.solver, s.seed);
    let cp = dir.join("curve.svg");
    write_curve_svg(&cp, &title, &outcome.records).map_err(io(&cp))?;
    let kp = dir.join("cracks.svg");
    write_cracks_svg(&kp, &model, &outcome.u, &title).map_err(io(&kp))?;
    let kt = dir.join("cracks.csv");
    write_crack_table(&kt, &model, &outcome.u).map_err(io(&kt))?;
    if let (true, Some(last)) = (files.sections, outcome.records.last()) {
        let mut states = Vec::new();
        if let Some((step, sec)) = &files.peak_section {
            states.push(("peak", *step, sec));
        }
        let end = section_at_main_crack(&model, outcome.load);
        if let Some(sec) = &end {
            states.push(("end", last.step, sec));
        }
        let st = dir.join("section.csv");
        write_section_table(&st, &states).map_err(io(&st))?;
    }
    if let Some(last) = outcome.records.last() {
        files
            .vtk
            .write(last.step, last.load_kn, &model, &outcome.u)
            .map_err(io(&vtk_dir))?;
    }
    if let Some(f) = outcome.failure {
        return Err(JobError::Solver(f));
    }
    Ok(RunReport {
        summary,
        outcome,
        out_dir: dir,
    })
}

//! `rcdem bench`: both solvers on the same assembly, timed, with the ratios and a curve overlay.

use crate::job::{self, JobError, RunOptions};
use crate::output::curve::write_overlay_svg;
use crate::record::Summary;
use crate::scenario::{Scenario, SolverKind};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Figures of one solver.
#[derive(Debug, Clone, Serialize)]
pub struct SolverFigures {
    pub solver: String,
    pub wall_s: f64,
    pub steps: usize,
    /// Newton iterations (implicit) or relaxation cycles (explicit).
    pub iterations: usize,
    pub factorizations: usize,
    pub peak_load_kn: f64,
    pub deflection_at_peak_mm: f64,
    pub initial_stiffness_kn_per_mm: f64,
    pub dissipated_j: f64,
    pub completed: bool,
    pub stop_reason: String,
    /// Seconds per phase (implicit): assembly, factorization, solves, law updates.
    pub time_assembly_s: f64,
    pub time_factorization_s: f64,
    pub time_solve_s: f64,
    pub time_laws_s: f64,
    /// Seconds in dynamic jumps (implicit).
    pub time_jumps_s: f64,
    /// Rejected step attempts and the iterations of all attempts (implicit).
    pub rejected_attempts: usize,
    pub all_iterations: usize,
}

/// The comparison written to `bench.json`.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    pub scenario: String,
    pub particles: usize,
    pub contacts: usize,
    pub dofs: usize,
    pub implicit: SolverFigures,
    pub explicit: SolverFigures,
    /// explicit / implicit wall time.
    pub speed_ratio: f64,
    /// explicit / implicit − 1.
    pub stiffness_difference: f64,
    pub peak_difference: f64,
    pub dissipation_difference: f64,
}

fn figures(s: &Summary) -> SolverFigures {
    SolverFigures {
        solver: s.solver.clone(),
        wall_s: s.wall_s,
        steps: s.steps,
        iterations: s.iterations,
        factorizations: s.factorizations,
        peak_load_kn: s.peak_load_kn,
        deflection_at_peak_mm: s.deflection_at_peak_mm,
        initial_stiffness_kn_per_mm: s.initial_stiffness_kn_per_mm,
        dissipated_j: s.dissipated_j,
        completed: s.completed,
        stop_reason: s.stop_reason.clone(),
        time_assembly_s: s.time_assembly_s,
        time_factorization_s: s.time_factorization_s,
        time_solve_s: s.time_solve_s,
        time_laws_s: s.time_laws_s,
        time_jumps_s: s.time_jumps_s,
        rejected_attempts: s.rejected_attempts,
        all_iterations: s.all_iterations,
    }
}

fn relative(a: f64, b: f64) -> f64 {
    if b != 0.0 {
        a / b - 1.0
    } else {
        f64::NAN
    }
}

/// Run the scenario with both solvers into `out/implicit` and `out/explicit`; write
/// `bench.json` and `curve_overlay.svg` into `out`. A solver that fails still counts: its
/// summary (completed = false) is used. `threads` as `rcdem run --threads`, for both solvers.
pub fn run(s: &Scenario, out: &Path, threads: usize) -> Result<BenchReport, JobError> {
    let mut summaries = Vec::new();
    let mut curves = Vec::new();
    for (kind, name) in [
        (SolverKind::Implicit, "implicit"),
        (SolverKind::Explicit, "explicit"),
    ] {
        let dir: PathBuf = out.join(name);
        let result = job::run(
            s,
            RunOptions {
                out_dir: dir.clone(),
                solver: kind,
                threads,
                progress: None,
                checkpoint_every_s: None,
                resume: false,
            },
        );
        let summary: Summary = match result {
            Ok(r) => r.summary,
            Err(JobError::Solver(_)) => read_summary(&dir.join("summary.json"))?,
            Err(e) => return Err(e),
        };
        curves.push((name, read_curve(&dir.join("curve.csv"))?));
        summaries.push(summary);
    }
    let (i, e) = (&summaries[0], &summaries[1]);
    let report = BenchReport {
        scenario: s.name.clone(),
        particles: i.particles,
        contacts: i.contacts,
        dofs: i.dofs,
        implicit: figures(i),
        explicit: figures(e),
        speed_ratio: e.wall_s / i.wall_s,
        stiffness_difference: relative(
            e.initial_stiffness_kn_per_mm,
            i.initial_stiffness_kn_per_mm,
        ),
        peak_difference: relative(e.peak_load_kn, i.peak_load_kn),
        dissipation_difference: relative(e.dissipated_j, i.dissipated_j),
    };
    let path = out.join("bench.json");
    let text = serde_json::to_string_pretty(&report)
        .map_err(|e| io_err(&path, std::io::Error::other(e)))?;
    std::fs::write(&path, text + "\n").map_err(|e| io_err(&path, e))?;
    let overlay = out.join("curve_overlay.svg");
    let refs: Vec<(&str, &[crate::record::StepRecord])> =
        curves.iter().map(|(n, c)| (*n, c.as_slice())).collect();
    write_overlay_svg(
        &overlay,
        &format!("{}: implicit vs explicit", s.name),
        &refs,
    )
    .map_err(|e| io_err(&overlay, e))?;
    Ok(report)
}

fn io_err(path: &Path, source: std::io::Error) -> JobError {
    JobError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Read a `summary.json` written by a run (the fields the bench needs).
fn read_summary(path: &Path) -> Result<Summary, JobError> {
    let text = std::fs::read_to_string(path).map_err(|e| io_err(path, e))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| io_err(path, std::io::Error::other(e)))?;
    let f = |k: &str| v.get(k).and_then(|x| x.as_f64()).unwrap_or(f64::NAN);
    let n = |k: &str| v.get(k).and_then(|x| x.as_u64()).unwrap_or(0) as usize;
    let t = |k: &str| v.get(k).and_then(|x| x.as_str()).unwrap_or("").to_string();
    Ok(Summary {
        solver: t("solver"),
        particles: n("particles"),
        contacts: n("contacts"),
        dofs: n("dofs"),
        steps: n("steps"),
        iterations: n("iterations"),
        factorizations: n("factorizations"),
        peak_load_kn: f("peak_load_kn"),
        deflection_at_peak_mm: f("deflection_at_peak_mm"),
        initial_stiffness_kn_per_mm: f("initial_stiffness_kn_per_mm"),
        dissipated_j: f("dissipated_j"),
        completed: v
            .get("completed")
            .and_then(|x| x.as_bool())
            .unwrap_or(false),
        stop_reason: t("stop_reason"),
        wall_s: f("wall_s"),
        ..Summary::default()
    })
}

/// Read a `curve.csv` back into records.
pub fn read_curve(path: &Path) -> Result<Vec<crate::record::StepRecord>, JobError> {
    let mut r = csv::Reader::from_path(path).map_err(|e| io_err(path, std::io::Error::other(e)))?;
    let mut out = Vec::new();
    for row in r.records() {
        let row = row.map_err(|e| io_err(path, std::io::Error::other(e)))?;
        let num = |k: usize| {
            row.get(k)
                .and_then(|x| x.parse::<f64>().ok())
                .unwrap_or(0.0)
        };
        out.push(crate::record::StepRecord {
            step: num(0) as usize,
            control: row.get(1).unwrap_or("").to_string(),
            load_kn: num(2),
            deflection_mm: num(3),
            cmod_mm: num(4),
            dissipated_j: num(7),
            snap_back: num(15) as u8,
            ..Default::default()
        });
    }
    Ok(out)
}

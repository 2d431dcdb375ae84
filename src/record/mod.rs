//! Per-step records (SPEC §8 `curve.csv`) and the run summary (`summary.json`).
//!
//! The curve is written and flushed row by row as the run goes, so a killed run keeps its curve.

use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// One converged step (or explicit increment). Units as in the column names.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    pub step: usize,
    /// Constraint of the step: load_point, cmod, local, dissipation (explicit: displacement).
    pub control: String,
    pub load_kn: f64,
    pub deflection_mm: f64,
    pub cmod_mm: f64,
    pub external_work_j: f64,
    pub stored_j: f64,
    pub dissipated_j: f64,
    /// `(W − E − D)/W`.
    pub energy_error: f64,
    pub damaged_contacts: usize,
    pub broken_contacts: usize,
    pub yielded_joints: usize,
    /// Iterations (implicit) or cycles (explicit) of the step.
    pub iterations: usize,
    /// Factorizations so far.
    pub factorizations: usize,
    /// Final residual relative to the reference force.
    pub residual: f64,
    /// 1 when the load-point deflection decreased while the load decreased and the control grew.
    pub snap_back: u8,
    /// Kinetic energy (explicit solver; 0 for the implicit one).
    pub kinetic_j: f64,
    /// Size of the step in its control quantity.
    pub step_size: f64,
    /// 1 when the step was accepted with a residual that stagnated within 100× the tolerance.
    pub loose: u8,
    /// Energy taken by the damping of dynamic jumps so far (implicit `jump` steps), J.
    pub damped_j: f64,
}

/// Writes `curve.csv` row by row, flushing each row.
pub struct CurveWriter {
    w: csv::Writer<BufWriter<File>>,
}

impl CurveWriter {
    /// Create (truncate) the file and write the header.
    pub fn create(path: &Path) -> std::io::Result<CurveWriter> {
        let f = File::create(path)?;
        let w = csv::WriterBuilder::new()
            .has_headers(true)
            .from_writer(BufWriter::new(f));
        Ok(CurveWriter { w })
    }

    /// Append one row and flush it to disk.
    pub fn push(&mut self, r: &StepRecord) -> std::io::Result<()> {
        self.w.serialize(r).map_err(std::io::Error::other)?;
        self.w.flush()?;
        Ok(())
    }
}

/// The run summary (SPEC §8 `summary.json`).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Summary {
    pub scenario: String,
    pub solver: String,
    pub seed: u64,
    pub particles: usize,
    pub bar_segments: usize,
    pub contacts: usize,
    pub dofs: usize,
    pub steps: usize,
    pub iterations: usize,
    pub factorizations: usize,
    pub peak_load_kn: f64,
    pub deflection_at_peak_mm: f64,
    pub initial_stiffness_kn_per_mm: f64,
    pub dissipated_j: f64,
    pub max_abs_energy_error: f64,
    pub snap_back_steps: usize,
    /// Steps accepted with a stagnated residual within 100× the tolerance.
    pub loose_steps: usize,
    /// Bodies held only by the matrix damage clamp at the end (all their contacts broken).
    pub regularized_bodies: usize,
    /// Dynamic jumps taken (implicit) over snap-throughs no control could follow.
    pub jumps: usize,
    /// Energy taken by the damping of the jumps (J).
    pub damped_j: f64,
    pub completed: bool,
    pub stop_reason: String,
    /// Wall time of the run, over all its parts when it was continued from checkpoints (s).
    pub wall_s: f64,
    /// Steps at which the run was continued from a checkpoint (`rcdem run --resume`).
    pub resumed_at_steps: Vec<usize>,
    pub rcdem_version: String,
    /// The source the binary was built from: `git describe --always --dirty` at build time.
    pub rcdem_build: String,
    /// Seconds spent per phase: assembly, factorization, solves, law updates (implicit).
    pub time_assembly_s: f64,
    pub time_factorization_s: f64,
    pub time_solve_s: f64,
    pub time_laws_s: f64,
    /// Seconds in dynamic jumps (implicit).
    pub time_jumps_s: f64,
    /// Step attempts rejected and retried smaller or with another control (implicit).
    pub rejected_attempts: usize,
    /// Newton iterations of all attempts, the rejected ones included (implicit).
    pub all_iterations: usize,
    /// Attempts retried with the damage lock after the secant iteration failed, and those the
    /// lock made converge to an equilibrium of the unlocked laws (implicit).
    pub lock_retries: usize,
    pub lock_rescues: usize,
    /// Bonds whose damage was held after flickering between loading and unloading: released at
    /// convergence or kept by a loose step, summed over the attempts (implicit).
    pub held_bonds: usize,
    /// Dynamic jumps done by the preconditioned relaxation, after the explicit relaxation took
    /// more than its cycle limit (implicit).
    pub settled_jumps: usize,
    /// Dynamic jumps whose explicit relaxation ended short of its tolerance and whose static
    /// completion converged (implicit).
    pub completed_stalls: usize,
    /// Dynamic jumps completed statically from ten times their relaxation's tolerance, before
    /// the relaxation reached it (implicit).
    pub early_completions: usize,
    /// Explicit jump relaxations started again with heavier masses after one diverged
    /// (implicit).
    pub jump_restarts: usize,
    /// Jump relaxations whose local-damping stage ended further from equilibrium than the
    /// adaptive damping, and went back to the adaptive damping's end (implicit).
    pub local_reverts: usize,
    /// Jumps whose static completion failed: stood at the end of their relaxation on to a
    /// tighter tolerance, or at the relaxed state with its own histories (implicit).
    pub stood_relaxed_on: usize,
    pub stood_relaxed: usize,
    /// Steps taken by the last resort after every control and the dynamic jump had failed, at
    /// a residual within twice the loose bound (implicit; loose when above the tolerance).
    pub last_resort_steps: usize,
    /// Dynamic jumps that failed (implicit).
    pub failed_jumps: usize,
    /// Last relaxations of a jump done once more with the elastic masses after they had failed
    /// with the secant masses without diverging (implicit).
    pub elastic_mass_retries: usize,
}

impl Summary {
    /// Peak, deflection at peak, initial stiffness, dissipation and snap-back count from records.
    pub fn fill_from_records(&mut self, records: &[StepRecord]) {
        self.steps = records.len();
        // Newton iterations only: a jump's "iterations" are relaxation cycles
        self.iterations = records
            .iter()
            .filter(|r| r.control != "jump")
            .map(|r| r.iterations)
            .sum();
        if let Some(p) = records
            .iter()
            .max_by(|a, b| a.load_kn.total_cmp(&b.load_kn))
        {
            self.peak_load_kn = p.load_kn;
            self.deflection_at_peak_mm = p.deflection_mm;
        }
        if let Some(first) = records.iter().find(|r| r.deflection_mm.abs() > 0.0) {
            self.initial_stiffness_kn_per_mm = first.load_kn / first.deflection_mm;
        }
        if let Some(last) = records.last() {
            self.dissipated_j = last.dissipated_j;
            self.factorizations = last.factorizations;
        }
        self.max_abs_energy_error = records
            .iter()
            .map(|r| r.energy_error.abs())
            .fold(0.0, f64::max);
        self.snap_back_steps = records.iter().filter(|r| r.snap_back == 1).count();
        self.loose_steps = records.iter().filter(|r| r.loose == 1).count();
        self.jumps = records.iter().filter(|r| r.control == "jump").count();
        self.damped_j = records.last().map(|r| r.damped_j).unwrap_or(0.0);
        self.rcdem_version = env!("CARGO_PKG_VERSION").to_string();
        self.rcdem_build = env!("RCDEM_BUILD").to_string();
    }

    /// Write as pretty JSON.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let mut f = BufWriter::new(File::create(path)?);
        serde_json::to_writer_pretty(&mut f, self).map_err(std::io::Error::other)?;
        f.write_all(b"\n")?;
        f.flush()
    }
}

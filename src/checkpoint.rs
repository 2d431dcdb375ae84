//! The checkpoint file of a run (`checkpoint.bin` in its folder): the implicit solver's state
//! between two steps ([`PathCheckpoint`]) with what the run's output files need to go on (the
//! ParaView series so far, the peak and its section), and what the run was: the scenario as run,
//! the build, the threads. `rcdem run … --resume` continues from it, bit for bit the path the
//! uninterrupted run would have followed; a checkpoint of another scenario, seed, build or
//! thread count is refused, since its continuation would not be that path.
//!
//! Format: the 8 bytes [`MAGIC`] and then the [`RunCheckpoint`] in postcard (serde, floats as
//! their IEEE bits). Written through a temporary file and a rename, so a run killed while
//! writing keeps its previous checkpoint.

use crate::implicit::PathCheckpoint;
use crate::output::section::Section;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Name of the checkpoint file in a run's folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";

/// First bytes of a checkpoint file (format version 1).
pub const MAGIC: &[u8; 8] = b"RCDEMCP1";

/// A run's checkpoint; `P` is the path follower's state ([`PathCheckpoint`], borrowed when
/// written).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunCheckpoint<P> {
    /// The build that wrote it (`RCDEM_BUILD`).
    pub build: String,
    /// The scenario as run (seed and command-line overrides included), as JSON.
    pub scenario_json: String,
    /// Threads of factorizations and law updates.
    pub threads: usize,
    /// Wall time of the run up to the checkpoint, over all its parts (s).
    pub wall_s: f64,
    /// Steps at which the run was continued from a checkpoint before.
    pub resumed_at: Vec<usize>,
    /// ParaView steps written so far, with their loads (kN).
    pub vtk_entries: Vec<(usize, f64)>,
    /// The last peak written to the ParaView series (kN).
    pub vtk_peak_kn: f64,
    /// Peak load so far (kN).
    pub peak_kn: f64,
    /// Three-point bending: the free body at the main crack of the peak state so far.
    pub peak_section: Option<(usize, Section)>,
    pub path: P,
}

/// Why a checkpoint cannot be read or continued.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: not an rcdem checkpoint (or one of another format version): {reason}")]
    Format { path: String, reason: String },
    #[error("{path}: written for {what}; a continuation would not follow that run's path (start the run again, or continue it {how})")]
    Mismatch {
        path: String,
        what: String,
        how: String,
    },
}

/// Write `cp` to `path` (through `path.tmp` and a rename).
pub fn write<P: Serialize>(path: &Path, cp: &RunCheckpoint<P>) -> std::io::Result<()> {
    let mut bytes = MAGIC.to_vec();
    let body = postcard::to_stdvec(cp).map_err(std::io::Error::other)?;
    bytes.extend_from_slice(&body);
    let tmp = path.with_extension("bin.tmp");
    std::fs::write(&tmp, &bytes)?;
    std::fs::rename(&tmp, path)
}

/// Read the checkpoint at `path`.
pub fn read(path: &Path) -> Result<RunCheckpoint<PathCheckpoint>, CheckpointError> {
    let p = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io {
        path: p.clone(),
        source,
    })?;
    let body = bytes
        .strip_prefix(MAGIC.as_slice())
        .ok_or_else(|| CheckpointError::Format {
            path: p.clone(),
            reason: "it does not start with the bytes RCDEMCP1".into(),
        })?;
    postcard::from_bytes(body).map_err(|e| CheckpointError::Format {
        path: p,
        reason: e.to_string(),
    })
}

impl RunCheckpoint<PathCheckpoint> {
    /// Check that the checkpoint at `path` belongs to the run of `scenario_json` with `threads`
    /// by this build (`build`).
    pub fn check(
        &self,
        path: &Path,
        scenario_json: &str,
        threads: usize,
        build: &str,
    ) -> Result<(), CheckpointError> {
        let mismatch = |what: String, how: String| CheckpointError::Mismatch {
            path: path.display().to_string(),
            what,
            how,
        };
        if self.build != build {
            return Err(mismatch(
                format!("build {}, this is build {build}", self.build),
                format!("with the binary of build {}", self.build),
            ));
        }
        if self.scenario_json != scenario_json {
            return Err(mismatch(
                format!(
                    "another scenario ({})",
                    first_difference(&self.scenario_json, scenario_json)
                ),
                "with the scenario file, --seed and --max-deflection-mm it was started with".into(),
            ));
        }
        if self.threads != threads {
            return Err(mismatch(
                format!("--threads {}, not {threads}", self.threads),
                format!("with --threads {}", self.threads),
            ));
        }
        Ok(())
    }
}

/// Where two JSON texts part: the key before the first differing character.
fn first_difference(a: &str, b: &str) -> String {
    let at = a
        .bytes()
        .zip(b.bytes())
        .position(|(x, y)| x != y)
        .unwrap_or(a.len().min(b.len()));
    let before = a.get(..at).unwrap_or("");
    let key = before.rfind("\":").and_then(|end| {
        before[..end]
            .rfind('"')
            .map(|start| &before[start + 1..end])
    });
    match key {
        Some(k) => format!("first difference at field `{k}`"),
        None => "it differs".to_string(),
    }
}

//! Reading a run folder back: `summary.json`, `curve.csv` and the final crack state, from
//! `cracks.csv` or, for runs written before it existed (or whose table was removed), the last
//! `vtk/contacts_*.vtu`.
//!
//! The validation reads what `job::run` wrote rather than its return value, so that a run that
//! failed part-way (its files are kept) is reported the same way as one that completed.

use crate::record::StepRecord;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The fields of `summary.json` the validation uses.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct RunSummary {
    pub scenario: String,
    pub seed: u64,
    pub particles: usize,
    pub contacts: usize,
    pub steps: usize,
    pub peak_load_kn: f64,
    pub deflection_at_peak_mm: f64,
    pub initial_stiffness_kn_per_mm: f64,
    pub dissipated_j: f64,
    pub max_abs_energy_error: f64,
    pub snap_back_steps: usize,
    pub completed: bool,
    pub stop_reason: String,
    pub wall_s: f64,
    /// The build that wrote it (absent in runs written before it was recorded).
    #[serde(default)]
    pub rcdem_build: String,
}

/// A problem reading a run file back.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct ReadError {
    pub path: PathBuf,
    pub message: String,
}

fn read_error(path: &Path, message: impl std::fmt::Display) -> ReadError {
    ReadError {
        path: path.to_path_buf(),
        message: message.to_string(),
    }
}

/// Read `summary.json`.
pub fn read_summary(path: &Path) -> Result<RunSummary, ReadError> {
    let text = std::fs::read_to_string(path).map_err(|e| read_error(path, e))?;
    serde_json::from_str(&text).map_err(|e| read_error(path, e))
}

/// The `curve.csv` columns the validation uses (the others are ignored).
#[derive(Debug, Deserialize)]
struct CurveRow {
    step: usize,
    control: String,
    load_kn: f64,
    deflection_mm: f64,
    cmod_mm: f64,
    external_work_j: f64,
    stored_j: f64,
    dissipated_j: f64,
    damaged_contacts: usize,
    broken_contacts: usize,
    iterations: usize,
    snap_back: u8,
    step_size: f64,
    /// Written since the dynamic jumps; absent (0) in older curves.
    #[serde(default)]
    damped_j: f64,
}

/// Read `curve.csv` into step records (columns not in the file stay at their defaults).
pub fn read_curve(path: &Path) -> Result<Vec<StepRecord>, ReadError> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| read_error(path, e))?;
    let mut records = Vec::new();
    for (k, row) in reader.deserialize::<CurveRow>().enumerate() {
        let r = row.map_err(|e| read_error(path, format!("row {}: {e}", k + 1)))?;
        records.push(StepRecord {
            step: r.step,
            control: r.control,
            load_kn: r.load_kn,
            deflection_mm: r.deflection_mm,
            cmod_mm: r.cmod_mm,
            external_work_j: r.external_work_j,
            stored_j: r.stored_j,
            dissipated_j: r.dissipated_j,
            damaged_contacts: r.damaged_contacts,
            broken_contacts: r.broken_contacts,
            iterations: r.iterations,
            snap_back: r.snap_back,
            step_size: r.step_size,
            damped_j: r.damped_j,
            ..StepRecord::default()
        });
    }
    Ok(records)
}

/// One particle–particle contact of a contacts file: its position (midpoint of the two displaced
/// centres, mm), damage and crack opening (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactState {
    pub x: [f64; 2],
    pub damage: f64,
    pub opening: f64,
}

/// The contacts file with the largest step number in `vtk_dir` (the final state of a run).
pub fn last_contacts_file(vtk_dir: &Path) -> Result<PathBuf, ReadError> {
    let entries = std::fs::read_dir(vtk_dir).map_err(|e| read_error(vtk_dir, e))?;
    let mut best: Option<(usize, PathBuf)> = None;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        let step = name
            .strip_prefix("contacts_")
            .and_then(|s| s.strip_suffix(".vtu"))
            .and_then(|s| s.parse::<usize>().ok());
        if let Some(step) = step {
            if best.as_ref().is_none_or(|(b, _)| step > *b) {
                best = Some((step, entry.path()));
            }
        }
    }
    best.map(|(_, p)| p)
        .ok_or_else(|| read_error(vtk_dir, "no contacts_*.vtu file"))
}

/// The values of the ASCII `DataArray` named `name` in VTK XML `text`.
pub fn data_array(text: &str, name: &str) -> Option<Vec<f64>> {
    let key = format!("Name=\"{name}\"");
    let at = text.find(&key)?;
    let open_end = at + text[at..].find('>')? + 1;
    let close = open_end + text[open_end..].find("</DataArray>")?;
    text[open_end..close]
        .split_whitespace()
        .map(|t| t.parse::<f64>().ok())
        .collect()
}

/// Particle–particle contacts (cell `kind` 0) of a contacts file, in file order.
pub fn read_contacts(path: &Path) -> Result<Vec<ContactState>, ReadError> {
    let text = std::fs::read_to_string(path).map_err(|e| read_error(path, e))?;
    let get = |name: &str| {
        data_array(&text, name)
            .ok_or_else(|| read_error(path, format!("no readable `{name}` array")))
    };
    let points = get("Points")?;
    let conn = get("connectivity")?;
    let kind = get("kind")?;
    let damage = get("damage")?;
    let opening = get("crack_opening")?;
    let cells = damage.len();
    if conn.len() != 2 * cells || opening.len() != cells || kind.len() != cells {
        return Err(read_error(path, "cell arrays of different lengths"));
    }
    let point = |k: f64| -> Option<[f64; 2]> {
        let i = k as usize;
        Some([*points.get(3 * i)?, *points.get(3 * i + 1)?])
    };
    let mut out = Vec::new();
    for c in 0..cells {
        if kind[c] != 0.0 {
            continue;
        }
        let (a, b) = match (point(conn[2 * c]), point(conn[2 * c + 1])) {
            (Some(a), Some(b)) => (a, b),
            _ => {
                return Err(read_error(
                    path,
                    format!("cell {c} refers to a missing point"),
                ))
            }
        };
        out.push(ContactState {
            x: [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])],
            damage: damage[c],
            opening: opening[c],
        });
    }
    Ok(out)
}

/// The `cracks.csv` columns the validation uses.
#[derive(Debug, Deserialize)]
struct CrackRow {
    x_mm: f64,
    y_mm: f64,
    damage: f64,
    crack_opening_mm: f64,
}

/// Read `cracks.csv` (the damaged particle contacts of a run's final state, see
/// `output::crack_table`).
pub fn read_crack_table(path: &Path) -> Result<Vec<ContactState>, ReadError> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| read_error(path, e))?;
    let mut out = Vec::new();
    for (k, row) in reader.deserialize::<CrackRow>().enumerate() {
        let r = row.map_err(|e| read_error(path, format!("row {}: {e}", k + 1)))?;
        out.push(ContactState {
            x: [r.x_mm, r.y_mm],
            damage: r.damage,
            opening: r.crack_opening_mm,
        });
    }
    Ok(out)
}

/// The final crack state of the run in `dir`: its `cracks.csv`, else its last contacts file.
/// The table holds the damaged contacts only; the contacts file all of them (the undamaged
/// ones have no damage and no opening, which no crack reading counts).
pub fn final_contacts(dir: &Path) -> Result<Vec<ContactState>, ReadError> {
    let table = dir.join("cracks.csv");
    if table.exists() {
        read_crack_table(&table)
    } else {
        read_contacts(&last_contacts_file(&dir.join("vtk"))?)
    }
}

/// One row of `section.csv` (see `output::section`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SectionRow {
    /// `peak` or `end`.
    pub state: String,
    pub step: usize,
    pub x_cut_mm: f64,
    pub group: String,
    pub fx_n: f64,
    pub moment_n_mm: f64,
    pub share: f64,
}

/// Read `section.csv` of the run in `dir`: `Ok(None)` when the run wrote none (not a
/// three-point beam, or a run from before it existed).
pub fn read_section(dir: &Path) -> Result<Option<Vec<SectionRow>>, ReadError> {
    let path = dir.join("section.csv");
    if !path.exists() {
        return Ok(None);
    }
    let mut reader = csv::Reader::from_path(&path).map_err(|e| read_error(&path, e))?;
    let mut out = Vec::new();
    for (k, row) in reader.deserialize::<SectionRow>().enumerate() {
        out.push(row.map_err(|e| read_error(&path, format!("row {}: {e}", k + 1)))?);
    }
    Ok(Some(out))
}

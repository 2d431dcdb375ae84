//! Numbers read off a load–deflection curve (the records of one run, in step order; the curve
//! starts at the origin). Pure functions: snap-backs make the deflection non-monotone, so every
//! function walks the path in step order.

use crate::record::StepRecord;

/// A load drop of this fraction below the running maximum marks the cracking load.
pub const CRACKING_DROP: f64 = 0.10;

/// Largest load and its deflection (`None` without finite records).
pub fn peak(records: &[StepRecord]) -> Option<(f64, f64)> {
    records
        .iter()
        .filter(|r| r.load_kn.is_finite())
        .max_by(|a, b| a.load_kn.total_cmp(&b.load_kn))
        .map(|r| (r.load_kn, r.deflection_mm))
}

/// Points `(deflection, load)` of the path, starting at the origin.
fn path(records: &[StepRecord]) -> impl Iterator<Item = (f64, f64)> + '_ {
    std::iter::once((0.0, 0.0)).chain(records.iter().map(|r| (r.deflection_mm, r.load_kn)))
}

/// Load where the path first reaches the deflection `d` (linear between records); `None` if
/// it never does.
pub fn load_at_deflection(records: &[StepRecord], d: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = path(records).collect();
    pts.windows(2).find_map(|w| {
        let ((d0, p0), (d1, p1)) = (w[0], w[1]);
        if d0 < d && d1 >= d {
            let t = (d - d0) / (d1 - d0);
            Some(p0 + t * (p1 - p0))
        } else {
            None
        }
    })
}

/// Work `∫ P dδ` along the path until it first reaches the deflection `d` (kN·mm = J); `None`
/// if it never does. Snap-back segments count with their sign.
pub fn work_up_to(records: &[StepRecord], d: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = path(records).collect();
    let mut w = 0.0;
    for s in pts.windows(2) {
        let ((d0, p0), (d1, p1)) = (s[0], s[1]);
        if d0 < d && d1 >= d {
            let t = (d - d0) / (d1 - d0);
            let pd = p0 + t * (p1 - p0);
            return Some(w + 0.5 * (p0 + pd) * (d - d0));
        }
        w += 0.5 * (p0 + p1) * (d1 - d0);
    }
    None
}

/// Work of fracture under plate control (kN·mm = J): the area under the curve that a test at a
/// monotonically growing plate displacement records — a testing machine, or an explicit run
/// whose plate moves at a prescribed rate (the paper's). Such a test cannot follow a snap-back:
/// at the deflection where the path turns back its load drops at once to the branch the path
/// returns on, and the elastic energy the path gives back to the plate along the snap-back goes
/// into the motion of the drop instead (lost to damping). So only the parts of the path beyond
/// the largest deflection reached before them count (`∫ P dδ` over `δ > max δ so far`, the load
/// linear between records); on a path without snap-back it is the whole work `∫ P dδ`.
pub fn work_under_plate_control(records: &[StepRecord]) -> f64 {
    let pts: Vec<(f64, f64)> = path(records).collect();
    let mut reached = 0.0_f64;
    let mut w = 0.0;
    for s in pts.windows(2) {
        let ((d0, p0), (d1, p1)) = (s[0], s[1]);
        if d1 > reached {
            // the part of the segment beyond the deflection reached so far
            let from = d0.max(reached);
            let load = |d: f64| p0 + (d - d0) / (d1 - d0) * (p1 - p0);
            w += 0.5 * (load(from) + p1) * (d1 - from);
            reached = d1;
        }
    }
    w
}

/// Largest deflection reached along the path.
pub fn max_deflection(records: &[StepRecord]) -> f64 {
    records.iter().map(|r| r.deflection_mm).fold(0.0, f64::max)
}

/// Cracking point `(load, deflection)`: the running maximum of the load (and where it was
/// reached) when the load first falls more than [`CRACKING_DROP`] below it; `None` when the load
/// never drops that much.
pub fn cracking_point(records: &[StepRecord]) -> Option<(f64, f64)> {
    let mut max = (f64::NEG_INFINITY, 0.0);
    for r in records {
        if r.load_kn > max.0 {
            max = (r.load_kn, r.deflection_mm);
        }
        if max.0 > 0.0 && r.load_kn < (1.0 - CRACKING_DROP) * max.0 {
            return Some(max);
        }
    }
    None
}

/// A secant stiffness this fraction below the initial one marks where the beam has cracked
/// ([`stiffness_loss_point`]).
pub const CRACKED_STIFFNESS_LOSS: f64 = 0.10;

/// Where the response first leaves its initial elastic line: the first record whose load is
/// more than `loss` (a fraction) below `k₀ δ`, with `k₀` the secant of the first record (the
/// first step is elastic; the first record with a positive deflection); `(load, deflection)` of
/// that record, `None` when it never does. A
/// crack shows here whether or not the load drops: a stiff bond (K = 5) carries the cracking of
/// a reinforced beam without the drop [`cracking_point`] waits for, and its first drop of 10 %
/// can be its final collapse (AE10 with K = 5, seed 1: at its maximum, 40.84 kN at 1.37 mm).
pub fn stiffness_loss_point(records: &[StepRecord], loss: f64) -> Option<(f64, f64)> {
    let first = records.iter().find(|r| r.deflection_mm > 0.0)?;
    let k0 = first.load_kn / first.deflection_mm;
    if !(k0.is_finite() && k0 > 0.0) {
        return None;
    }
    records
        .iter()
        .find(|r| r.deflection_mm > 0.0 && r.load_kn < (1.0 - loss) * k0 * r.deflection_mm)
        .map(|r| (r.load_kn, r.deflection_mm))
}

/// The running maximum of the load when the load first falls `drop` (a fraction) below it.
pub fn first_peak(records: &[StepRecord], drop: f64) -> Option<f64> {
    let mut max = f64::NEG_INFINITY;
    for r in records {
        max = max.max(r.load_kn);
        if max > 0.0 && r.load_kn < (1.0 - drop) * max {
            return Some(max);
        }
    }
    None
}

/// Cracking load (see [`cracking_point`]).
pub fn cracking_load(records: &[StepRecord]) -> Option<f64> {
    cracking_point(records).map(|p| p.0)
}

/// Load of the last record.
pub fn final_load(records: &[StepRecord]) -> Option<f64> {
    records.last().map(|r| r.load_kn)
}

/// Ductility ratio: load at the end of the run over the cracking load (the peak when the curve
/// never drops). Brittle below 1 (the load never recovers the cracking load), ductile at or
/// above 1 (the bar carries at least the cracking load to the maximum deflection).
pub fn ductility_ratio(records: &[StepRecord]) -> Option<f64> {
    let cracking = cracking_load(records).or_else(|| peak(records).map(|p| p.0))?;
    let last = final_load(records)?;
    if cracking > 0.0 {
        Some(last / cracking)
    } else {
        None
    }
}

/// The last record after the peak with its load as a fraction of the peak (`None` before any
/// positive peak).
pub fn final_fraction_of_peak(records: &[StepRecord]) -> Option<f64> {
    let (p, _) = peak(records)?;
    let last = final_load(records)?;
    if p > 0.0 {
        Some(last / p)
    } else {
        None
    }
}

/// Control name of the steps crossed by a dynamic jump.
pub const JUMP: &str = "jump";

/// Number of dynamic-jump steps and the energy their damping took (J, at the last record).
pub fn jumps(records: &[StepRecord]) -> (usize, f64) {
    let n = records.iter().filter(|r| r.control == JUMP).count();
    (n, records.last().map(|r| r.damped_j).unwrap_or(0.0))
}

/// A pattern of an unfinished path-following run read off its records.
#[derive(Debug, Clone, PartialEq)]
pub enum Stall {
    /// After the peak the path went back towards the origin (deflection below half the peak
    /// deflection from `from_step` on) and stayed there with the damage frozen.
    Unloaded {
        peak_step: usize,
        from_step: usize,
        frozen_steps: usize,
        damaged: usize,
    },
    /// The last `steps` steps moved the load and the deflection by less than 1 %.
    Crawl { steps: usize },
}

impl std::fmt::Display for Stall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stall::Unloaded { peak_step, from_step, frozen_steps, damaged } => write!(
                f,
                "after the peak (step {peak_step}) the path went back towards the origin (deflection below half \
                 the peak deflection from step {from_step} on) and stayed there {frozen_steps} steps with the damage \
                 frozen at {damaged} contacts: the path follower unloaded elastically instead of following the crack"
            ),
            Stall::Crawl { steps } => write!(
                f,
                "the last {steps} steps moved the load and the deflection by less than 1 %: the path crawled"
            ),
        }
    }
}

/// The stall pattern of a run, if its records show one.
pub fn stall(records: &[StepRecord]) -> Option<Stall> {
    let k = records
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.load_kn.total_cmp(&b.1.load_kn))?
        .0;
    let (peak, last) = (&records[k], records.last()?);
    let half = 0.5 * peak.deflection_mm;
    if last.deflection_mm < half && last.load_kn < 0.5 * peak.load_kn {
        let from = k + records[k..].iter().position(|r| r.deflection_mm < half)?;
        let frozen = records[from..]
            .iter()
            .filter(|r| r.damaged_contacts == last.damaged_contacts)
            .count();
        if frozen * 2 >= records.len() - from {
            return Some(Stall::Unloaded {
                peak_step: peak.step,
                from_step: records[from].step,
                frozen_steps: frozen,
                damaged: last.damaged_contacts,
            });
        }
    }
    const WINDOW: usize = 200;
    if records.len() > WINDOW {
        let w = &records[records.len() - WINDOW..];
        let spread = |f: &dyn Fn(&StepRecord) -> f64| {
            let lo = w.iter().map(f).fold(f64::INFINITY, f64::min);
            let hi = w.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
            (hi - lo) / hi.abs().max(f64::MIN_POSITIVE)
        };
        if spread(&|r| r.load_kn) < 0.01 && spread(&|r| r.deflection_mm) < 0.01 {
            return Some(Stall::Crawl { steps: WINDOW });
        }
    }
    None
}

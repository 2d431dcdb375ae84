//! Void elimination as a whole (SPEC §4.2): place fillers at a reduced radius, restore the full
//! radius, relax all centres, and — only if the relaxation jams above the overlap tolerance —
//! redo the fill with less shrink or take out the few fillers that stay wedged.
//!
//! The shrink `b` of the placement radius `(1 − b) R_f` is 0.085 (the measured recipe) when
//! aggregates disorder the fill. Tangent placement fills about the same area fraction whatever
//! the placement radius, so the fraction after inflation is known before relaxing; when it
//! exceeds `PackingTuning::max_inflated_fraction` (disordered discs jam near 0.84), the fill is
//! redone with the shrink that gives `target_inflated_fraction`. Where the fill is crystalline
//! (no or few aggregates: tangent placement alone reaches φ ≈ 0.88) this drives the shrink to 0:
//! a filler-only block is placed at full radius and needs no relaxation.
//!
//! With a prescribed area fraction (`PackingSpec::area_fraction`, [`compact_to`]) the shrink is
//! instead found by secant steps on the inflated fraction, the relaxation spreads the overlaps
//! that fraction needs over the whole assembly, and only fillers that stay wedged above
//! [`MAX_TARGET_OVERLAP`] are taken out: the paper's Bosco beams
//! (500 aggregates and 3500 fillers of 4 mm in 100 × 700 mm) are at φ ≈ 0.91, well above the
//! jamming of disordered discs (≈ 0.84), so their discs overlap (decision, session 12).

use super::filler::{tangent_fill, FillParams};
use super::geometry::Domain;
use super::grid::DiscSet;
use super::pairs::{overlap_ratio, pairs_within};
use super::relax::{relax, RelaxParams};
use super::tuning::PackingTuning;
use crate::error::PackingError;
use rand::rngs::ChaCha8Rng;
use std::f64::consts::PI;

/// The compacted discs: aggregates first (`0..n_aggregates`, unchanged order), then fillers.
#[derive(Debug, Clone)]
pub(crate) struct Compacted {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub r: Vec<f64>,
    pub n_aggregates: usize,
    /// Shrink `b` finally used for placement.
    pub shrink: f64,
    /// Number of fills run (1 unless the shrink was lowered).
    pub fills: usize,
    pub relax_iterations: usize,
    pub relax_rebuilds: usize,
    /// Wall time of the placement (all fills), s.
    pub fill_s: f64,
    /// Fillers taken out because they stayed overlapping (jammed).
    pub removed_jammed: usize,
    /// Largest pair overlap ratio at the end.
    pub max_overlap: f64,
}

/// Shrink giving an inflated area fraction of `target` if the placed filler fraction
/// `phi_placed` stays what it was (tangent filling is nearly scale-free).
fn reduced_shrink(phi_agg: f64, phi_placed: f64, target: f64) -> f64 {
    let room = target - phi_agg;
    if room <= phi_placed || phi_placed <= 0.0 {
        0.0
    } else {
        1.0 - (phi_placed / room).sqrt()
    }
}

/// Fillers to take out after a jammed relaxation: for each pair still above `tol`, its filler
/// with the larger summed overlap (or, for two aggregates, the filler most overlapping either).
fn jammed_fillers(x: &[f64], y: &[f64], r: &[f64], n_agg: usize, tol: f64) -> Vec<bool> {
    let n = x.len();
    let pairs: Vec<(usize, usize, f64)> = pairs_within(x, y, r, 0.0)
        .iter()
        .map(|&[i, j]| (i as usize, j as usize))
        .map(|(i, j)| (i, j, overlap_ratio(x, y, r, i, j)))
        .filter(|&(_, _, o)| o > 0.0)
        .collect();
    let mut sum = vec![0.0; n];
    for &(i, j, o) in &pairs {
        sum[i] += o;
        sum[j] += o;
    }
    let mut out = vec![false; n];
    for &(i, j, o) in &pairs {
        if o <= tol {
            continue;
        }
        let pick = match (i >= n_agg, j >= n_agg) {
            (true, true) => {
                if sum[i] >= sum[j] {
                    Some(i)
                } else {
                    Some(j)
                }
            }
            (true, false) => Some(i),
            (false, true) => Some(j),
            (false, false) => pairs
                .iter()
                .filter(|&&(a, b, _)| a == i || a == j || b == i || b == j)
                .map(|&(a, b, o2)| (if a == i || a == j { b } else { a }, o2))
                .filter(|&(f, _)| f >= n_agg)
                .max_by(|p, q| p.1.total_cmp(&q.1).then(p.0.cmp(&q.0)))
                .map(|(f, _)| f),
        };
        if let Some(k) = pick {
            out[k] = true;
        }
    }
    out
}

/// Fillers placed around the aggregates at the shrink `b` (lowered while the predicted inflated
/// fraction exceeds `max_inflated_fraction`); returns the discs and the shrink used.
fn place_fillers(
    domain: &Domain,
    aggregates: &DiscSet,
    r_f: f64,
    mut shrink: f64,
    tuning: &PackingTuning,
    rng: &mut ChaCha8Rng,
    fills: &mut usize,
) -> (DiscSet, f64) {
    let area = domain.area();
    let phi_agg: f64 = aggregates.r.iter().map(|r| PI * r * r).sum::<f64>() / area;
    let mut tries = 0;
    loop {
        *fills += 1;
        tries += 1;
        let rho = (1.0 - shrink) * r_f;
        let mut discs = aggregates.clone();
        let params = FillParams {
            rho,
            jitter: tuning.order_jitter,
            max_count: (1.2 * area / (PI * rho * rho)) as usize + 16,
        };
        let n_f = tangent_fill(domain, &mut discs, params, rng) as f64;
        let phi_placed = n_f * PI * rho * rho / area;
        let phi_inflated = phi_agg + n_f * PI * r_f * r_f / area;
        if shrink == 0.0 || phi_inflated <= tuning.max_inflated_fraction || tries >= 3 {
            return (discs, shrink);
        }
        let lower = reduced_shrink(phi_agg, phi_placed, tuning.target_inflated_fraction);
        shrink = if lower < 0.005 {
            0.0
        } else {
            lower.min(shrink)
        };
    }
}

/// Drop the fillers flagged in `drop`; returns how many.
fn remove(x: &mut Vec<f64>, y: &mut Vec<f64>, r: &mut Vec<f64>, drop: &[bool]) -> usize {
    let keep: Vec<usize> = (0..x.len()).filter(|&k| !drop[k]).collect();
    let removed = x.len() - keep.len();
    *x = keep.iter().map(|&k| x[k]).collect();
    *y = keep.iter().map(|&k| y[k]).collect();
    *r = keep.iter().map(|&k| r[k]).collect();
    removed
}

/// While the relaxation `out` ends above `tol`: take out the fillers of the pairs overlapping
/// beyond it ([`jammed_fillers`]) and relax again, at most `rounds` times, adding the
/// relaxations' iterations and rebuilds to `counts`. Returns the last relaxation and the number
/// of fillers removed, or the last relaxation as the error when the overlap stays above `tol`.
#[allow(clippy::too_many_arguments)]
fn remove_wedged(
    domain: &Domain,
    [x, y, r]: [&mut Vec<f64>; 3],
    n_agg: usize,
    tol: f64,
    params: RelaxParams,
    rounds: usize,
    mut out: super::relax::RelaxOutcome,
    [iterations, rebuilds]: [&mut usize; 2],
) -> Result<(super::relax::RelaxOutcome, usize), super::relax::RelaxOutcome> {
    let mut removed = 0;
    let mut round = 0;
    while out.max_overlap > tol {
        if round >= rounds {
            return Err(out);
        }
        round += 1;
        let drop = jammed_fillers(x, y, r, n_agg, tol);
        removed += remove(x, y, r, &drop);
        out = relax(domain, x, y, r, params);
        *iterations += out.iterations;
        *rebuilds += out.rebuilds;
    }
    Ok((out, removed))
}

/// Fill around the aggregates in `aggregates` with fillers of radius `r_f` and compact.
///
/// If a relaxation jams (stalls above the tolerance) with more than
/// `tuning.jammed_allowance` of the fillers still overlapping, the fill is redone with the shrink
/// lowered by `tuning.shrink_step` (at most `tuning.shrink_retries` times); a few jammed fillers
/// are simply taken out.
pub(crate) fn compact(
    domain: &Domain,
    aggregates: &DiscSet,
    r_f: f64,
    target: Option<f64>,
    tuning: &PackingTuning,
    rng: &mut ChaCha8Rng,
) -> Result<Compacted, PackingError> {
    if let Some(phi) = target {
        return compact_to(domain, aggregates, r_f, phi, tuning, rng);
    }
    let n_agg = aggregates.len();
    let tol = tuning.overlap_tolerance;
    let params = RelaxParams {
        stop: tuning.relax_stop.min(tol),
        max_iterations: tuning.relax_max_iterations,
        skin: tuning.relax_skin * r_f,
        max_move: tuning.relax_max_move * r_f,
        stall_window: tuning.relax_stall_window,
        stall_ratio: tuning.relax_stall_ratio,
    };
    let mut shrink = if n_agg > 0 { tuning.filler_shrink } else { 0.0 };
    let (mut fills, mut iterations, mut rebuilds, mut fill_s) = (0, 0, 0, 0.0);
    let mut retries = 0;
    let (mut x, mut y, mut r, out) = loop {
        let t0 = std::time::Instant::now();
        let (discs, used) = place_fillers(domain, aggregates, r_f, shrink, tuning, rng, &mut fills);
        fill_s += t0.elapsed().as_secs_f64();
        shrink = used;
        let (mut x, mut y, mut r) = (discs.x, discs.y, discs.r);
        for rk in r.iter_mut().skip(n_agg) {
            *rk = r_f;
        }
        let out = relax(domain, &mut x, &mut y, &r, params);
        iterations += out.iterations;
        rebuilds += out.rebuilds;
        if out.max_overlap <= tol || shrink == 0.0 || retries >= tuning.shrink_retries {
            break (x, y, r, out);
        }
        let jammed = jammed_fillers(&x, &y, &r, n_agg, tol);
        let count = jammed.iter().filter(|&&b| b).count();
        if (count as f64) <= tuning.jammed_allowance * (x.len() - n_agg) as f64 {
            break (x, y, r, out);
        }
        retries += 1;
        shrink = (shrink - tuning.shrink_step).max(0.0);
    };
    let (out, removed) = remove_wedged(
        domain,
        [&mut x, &mut y, &mut r],
        n_agg,
        tol,
        params,
        tuning.removal_rounds,
        out,
        [&mut iterations, &mut rebuilds],
    )
    .map_err(|last| {
        PackingError::Impossible(format!(
            "void elimination: the largest overlap is still {:.2} % of the smaller radius \
             after {} rounds of removing jammed fillers (tolerance {:.2} %); try a \
             lower aggregate area_fraction or a smaller filler_diameter_mm",
            100.0 * last.max_overlap,
            tuning.removal_rounds,
            100.0 * tol
        ))
    })?;
    Ok(Compacted {
        x,
        y,
        r,
        n_aggregates: n_agg,
        shrink,
        fills,
        relax_iterations: iterations,
        relax_rebuilds: rebuilds,
        fill_s,
        removed_jammed: removed,
        max_overlap: out.max_overlap,
    })
}

/// Largest overlap `(R_A + R_B − L) / min(R_A, R_B)` a prescribed area fraction may leave.
/// The paper's Bosco density (φ ≈ 0.91) leaves 23 %; beyond a third of the radius a filler
/// sits over the centre line of its neighbour's contact and the triangulation stops
/// describing touching discs.
pub(crate) const MAX_TARGET_OVERLAP: f64 = 0.3;

/// Fills tried to bring the inflated area fraction within [`TARGET_FRACTION_TOLERANCE`] of the
/// prescribed one.
const TARGET_FILLS: usize = 8;

/// How close the inflated area fraction of a fill must come to the prescribed one.
const TARGET_FRACTION_TOLERANCE: f64 = 0.002;

/// Largest miss of the best fill after [`TARGET_FILLS`] fills before the target is refused.
const TARGET_FRACTION_MISS: f64 = 0.01;

/// Largest change of the shrink in one secant step (the fills' jitter can make the slope of
/// two close fills tiny).
const MAX_SECANT_STEP: f64 = 0.1;

/// Void elimination to the prescribed area fraction `phi`: fillers placed at `(1 − b) R_f` with
/// `b` found by secant steps on the inflated fraction `φ_agg + n_f π R_f² / A` (the placed
/// fraction falls slowly as `b` grows, so the closed-form guess of [`reduced_shrink`] is only the
/// first step), then inflated to `R_f` and relaxed; the overlaps left are accepted up to
/// [`MAX_TARGET_OVERLAP`]; a filler that stays wedged above it is taken out (the
/// Bažant–Kazemi d = 40.64 mm beam at 0.90: one pair at 30.9 % after the first relaxation).
fn compact_to(
    domain: &Domain,
    aggregates: &DiscSet,
    r_f: f64,
    phi: f64,
    tuning: &PackingTuning,
    rng: &mut ChaCha8Rng,
) -> Result<Compacted, PackingError> {
    let n_agg = aggregates.len();
    let area = domain.area();
    let phi_agg: f64 = aggregates.r.iter().map(|r| PI * r * r).sum::<f64>() / area;
    if phi <= phi_agg {
        return Err(PackingError::Impossible(format!(
            "packing.area_fraction = {phi}: the aggregates alone cover {phi_agg:.3} of the specimen; \
             the area fraction must exceed it"
        )));
    }
    let fill = |shrink: f64, rng: &mut ChaCha8Rng| {
        let rho = (1.0 - shrink) * r_f;
        let mut discs = aggregates.clone();
        let params = FillParams {
            rho,
            jitter: tuning.order_jitter,
            max_count: (1.2 * area / (PI * rho * rho)) as usize + 16,
        };
        let n_f = tangent_fill(domain, &mut discs, params, rng) as f64;
        let placed = n_f * PI * rho * rho / area;
        let inflated = phi_agg + n_f * PI * r_f * r_f / area;
        (discs, placed, inflated)
    };
    let t0 = std::time::Instant::now();
    let mut shrink = tuning.filler_shrink;
    let (mut discs, mut placed, mut inflated) = fill(shrink, rng);
    let mut fills = 1;
    // the fill closest to the target so far: (miss, discs, shrink)
    let mut best = ((inflated - phi).abs(), discs.clone(), shrink);
    let mut previous: Option<(f64, f64)> = None;
    while (inflated - phi).abs() > TARGET_FRACTION_TOLERANCE && fills < TARGET_FILLS {
        // a secant step where the last two fills give a rising slope, else the closed form
        // from the last fill's placed fraction (the first step, or a noisy slope)
        let next = match previous {
            Some((b0, f0)) if (inflated - f0) * (shrink - b0) > 1e-12 => {
                let step = (phi - inflated) * (shrink - b0) / (inflated - f0);
                shrink + step.clamp(-MAX_SECANT_STEP, MAX_SECANT_STEP)
            }
            _ => reduced_shrink(phi_agg, placed, phi),
        };
        previous = Some((shrink, inflated));
        shrink = next.clamp(0.0, 0.5);
        (discs, placed, inflated) = fill(shrink, rng);
        fills += 1;
        if (inflated - phi).abs() < best.0 {
            best = ((inflated - phi).abs(), discs.clone(), shrink);
        }
    }
    let (miss, discs, shrink) = best;
    if miss > TARGET_FRACTION_MISS {
        return Err(PackingError::Impossible(format!(
            "packing.area_fraction = {phi}: the void elimination came within {miss:.3} of it \
             after {fills} fills (at most {TARGET_FRACTION_MISS}); lower the area fraction"
        )));
    }
    let fill_s = t0.elapsed().as_secs_f64();
    let (mut x, mut y, mut r) = (discs.x, discs.y, discs.r);
    for rk in r.iter_mut().skip(n_agg) {
        *rk = r_f;
    }
    let params = RelaxParams {
        stop: tuning.relax_stop,
        max_iterations: tuning.relax_max_iterations,
        skin: tuning.relax_skin * r_f,
        max_move: tuning.relax_max_move * r_f,
        stall_window: tuning.relax_stall_window,
        stall_ratio: tuning.relax_stall_ratio,
    };
    let out = relax(domain, &mut x, &mut y, &r, params);
    let (mut iterations, mut rebuilds) = (out.iterations, out.rebuilds);
    // a filler wedged between aggregates can keep an overlap well above the rest: take the
    // fillers of such pairs out and relax again, as the default does above its tolerance
    let (out, removed) = remove_wedged(
        domain,
        [&mut x, &mut y, &mut r],
        n_agg,
        MAX_TARGET_OVERLAP,
        params,
        tuning.removal_rounds,
        out,
        [&mut iterations, &mut rebuilds],
    )
    .map_err(|last| {
        PackingError::Impossible(format!(
            "packing.area_fraction = {phi}: the relaxed assembly keeps overlaps of {:.1} % of \
             the smaller radius (at most {:.0} %) after {} rounds of removing wedged \
             fillers; lower the area fraction",
            100.0 * last.max_overlap,
            100.0 * MAX_TARGET_OVERLAP,
            tuning.removal_rounds
        ))
    })?;
    Ok(Compacted {
        x,
        y,
        r,
        n_aggregates: n_agg,
        shrink,
        fills,
        relax_iterations: iterations,
        relax_rebuilds: rebuilds,
        fill_s,
        removed_jammed: removed,
        max_overlap: out.max_overlap,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shrink_is_lowered_for_a_crystalline_fill() {
        // Filler-only fill at 0.877: no room to inflate.
        assert_eq!(reduced_shrink(0.0, 0.877, 0.845), 0.0);
        // Disordered fill around 28 % aggregates: keeps a shrink.
        let b = reduced_shrink(0.28, 0.47, 0.845);
        assert!(b > 0.05 && b < 0.1, "{b}");
    }
}

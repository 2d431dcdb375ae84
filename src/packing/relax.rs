//! Void elimination, compaction stage (SPEC §4.2): with the fillers back at full radius, move
//! all centres (aggregates included) to minimise the overlap energy
//! `E = ½ Σ_pairs ⟨R_A + R_B − L⟩²`, faces and notch acting as hard walls, until the largest
//! overlap is below `stop` × the smaller radius.
//!
//! The minimiser is FIRE (Bitzek et al. 2006, "Structural relaxation made simple"; the
//! variant of Guénolé et al. 2020): damped dynamics that mixes the velocity towards the force and
//! resets on uphill motion. It is serial and deterministic. Masses are proportional to the
//! radius (a large disc has proportionally more neighbours), each move is capped so that no
//! disc can tunnel through another, and a Verlet list with a skin is rebuilt when some centre
//! has moved half the skin.

use super::geometry::Domain;
use super::pairs::pairs_within;

/// Settings of one relaxation run.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RelaxParams {
    /// Stop when the largest pair overlap ratio is at most this.
    pub stop: f64,
    pub max_iterations: usize,
    /// Verlet skin, mm.
    pub skin: f64,
    /// Largest move of a centre per step, mm.
    pub max_move: f64,
    /// Give up (jammed) when the largest overlap has not fallen below `stall_ratio` × its best
    /// value within this many steps.
    pub stall_window: usize,
    pub stall_ratio: f64,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RelaxOutcome {
    pub iterations: usize,
    /// Largest pair overlap ratio at the end.
    pub max_overlap: f64,
    /// Verlet-list builds.
    pub rebuilds: usize,
    /// Stopped because the overlap stalled (jammed), not by the iteration cap or convergence.
    pub stalled: bool,
}

// FIRE constants (Guénolé et al. 2020, Table 1, in units of the unit spring and the
// smallest disc's unit mass).
const DT_START: f64 = 0.1;
const DT_MAX: f64 = 0.5;
const DT_MIN: f64 = 0.005;
const N_DELAY: usize = 5;
const F_INC: f64 = 1.1;
const F_DEC: f64 = 0.5;
const ALPHA_START: f64 = 0.25;
const F_ALPHA: f64 = 0.99;

/// Forces of the overlap energy on each centre; returns the largest overlap ratio.
fn forces(
    pairs: &[[u32; 2]],
    (x, y, r, inv_r): (&[f64], &[f64], &[f64], &[f64]),
    fx: &mut [f64],
    fy: &mut [f64],
) -> f64 {
    fx.fill(0.0);
    fy.fill(0.0);
    let mut worst = 0.0f64;
    for &[i, j] in pairs {
        let (i, j) = (i as usize, j as usize);
        let (dx, dy) = (x[j] - x[i], y[j] - y[i]);
        let s = r[i] + r[j];
        let d2 = dx * dx + dy * dy;
        // Branch-free for the common case: most listed pairs overlap or nearly do.
        let d = d2.sqrt();
        let delta = (s - d).max(0.0);
        worst = worst.max(delta * inv_r[i].max(inv_r[j]));
        let (gx, gy) = if d > 0.0 {
            let f = delta / d;
            (f * dx, f * dy)
        } else {
            // Coincident centres: separate along x (deterministic).
            (delta, 0.0)
        };
        fx[i] -= gx;
        fy[i] -= gy;
        fx[j] += gx;
        fy[j] += gy;
    }
    worst
}

/// Relax the centres `x`, `y` (radii `r`) in place inside `domain`.
pub(crate) fn relax(
    domain: &Domain,
    x: &mut [f64],
    y: &mut [f64],
    r: &[f64],
    p: RelaxParams,
) -> RelaxOutcome {
    let n = x.len();
    if n == 0 {
        return RelaxOutcome {
            iterations: 0,
            max_overlap: 0.0,
            rebuilds: 0,
            stalled: false,
        };
    }
    for k in 0..n {
        (x[k], y[k]) = domain.project(x[k], y[k], r[k]);
    }
    let r_min = r.iter().copied().fold(f64::INFINITY, f64::min);
    let inv_m: Vec<f64> = r.iter().map(|&rk| r_min / rk).collect();
    let inv_r: Vec<f64> = r.iter().map(|&rk| 1.0 / rk).collect();
    let (mut vx, mut vy) = (vec![0.0; n], vec![0.0; n]);
    let (mut fx, mut fy) = (vec![0.0; n], vec![0.0; n]);
    let mut pairs = pairs_within(x, y, r, p.skin);
    let mut rebuilds = 1;
    let (mut x0, mut y0) = (x.to_vec(), y.to_vec());
    let mut worst = forces(&pairs, (x, y, r, &inv_r), &mut fx, &mut fy);
    let (mut dt, mut alpha, mut n_pos) = (DT_START, ALPHA_START, 0usize);
    let mut it = 0;
    let max_move2 = p.max_move * p.max_move;
    let (mut best, mut best_it, mut stalled) = (worst, 0, false);
    while it < p.max_iterations && worst > p.stop {
        it += 1;
        let (mut power, mut f2) = (0.0, 0.0);
        for k in 0..n {
            power += fx[k] * vx[k] + fy[k] * vy[k];
            f2 += fx[k] * fx[k] + fy[k] * fy[k];
        }
        let restart = power <= 0.0;
        if restart {
            n_pos = 0;
            dt = (dt * F_DEC).max(DT_MIN);
            alpha = ALPHA_START;
        } else {
            n_pos += 1;
            if n_pos > N_DELAY {
                dt = (dt * F_INC).min(DT_MAX);
                alpha *= F_ALPHA;
            }
        }
        let mut v2 = 0.0;
        for k in 0..n {
            if restart {
                (vx[k], vy[k]) = (0.0, 0.0);
            }
            vx[k] += dt * inv_m[k] * fx[k];
            vy[k] += dt * inv_m[k] * fy[k];
            v2 += vx[k] * vx[k] + vy[k] * vy[k];
        }
        let (v_norm, f_norm) = (v2.sqrt(), f2.sqrt());
        let mix = if f_norm > 0.0 {
            alpha * v_norm / f_norm
        } else {
            0.0
        };
        let mut moved_max2 = 0.0f64;
        for k in 0..n {
            vx[k] = (1.0 - alpha) * vx[k] + mix * fx[k];
            vy[k] = (1.0 - alpha) * vy[k] + mix * fy[k];
            let (mut dx, mut dy) = (dt * vx[k], dt * vy[k]);
            let step2 = dx * dx + dy * dy;
            if step2 > max_move2 {
                let s = p.max_move / step2.sqrt();
                (dx, dy) = (dx * s, dy * s);
                (vx[k], vy[k]) = (vx[k] * s, vy[k] * s);
            }
            let (ux, uy) = (x[k] + dx, y[k] + dy);
            let (px, py) = domain.project(ux, uy, r[k]);
            if px != ux || py != uy {
                // Stopped by a wall: drop the velocity component into it.
                let (nx, ny) = (px - ux, py - uy);
                let nn = (nx * nx + ny * ny).sqrt();
                let vn = (vx[k] * nx + vy[k] * ny) / nn;
                if vn < 0.0 {
                    vx[k] -= vn * nx / nn;
                    vy[k] -= vn * ny / nn;
                }
            }
            x[k] = px;
            y[k] = py;
            let (mx, my) = (px - x0[k], py - y0[k]);
            moved_max2 = moved_max2.max(mx * mx + my * my);
        }
        if moved_max2 > 0.25 * p.skin * p.skin {
            pairs = pairs_within(x, y, r, p.skin);
            rebuilds += 1;
            x0.copy_from_slice(x);
            y0.copy_from_slice(y);
        }
        worst = forces(&pairs, (x, y, r, &inv_r), &mut fx, &mut fy);
        if worst < p.stall_ratio * best {
            (best, best_it) = (worst, it);
        } else if it - best_it > p.stall_window {
            stalled = true;
            break;
        }
    }
    RelaxOutcome {
        iterations: it,
        max_overlap: worst,
        rebuilds,
        stalled,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separates_an_overlapping_row() {
        let domain = Domain {
            length: 20.0,
            depth: 4.0,
            notch: None,
        };
        // Five discs of radius 1 squeezed into 8 mm: room for them side by side in 20 mm.
        let mut x: Vec<f64> = (0..5).map(|k| 2.0 + 1.6 * k as f64).collect();
        let mut y = vec![2.0; 5];
        let r = vec![1.0; 5];
        let p = RelaxParams {
            stop: 1e-3,
            max_iterations: 10_000,
            skin: 0.5,
            max_move: 0.1,
            stall_window: 10_000,
            stall_ratio: 1.0,
        };
        let out = relax(&domain, &mut x, &mut y, &r, p);
        assert!(out.max_overlap <= 1e-3, "{out:?}");
        assert!(x.iter().all(|&v| (1.0..=19.0).contains(&v)));
    }
}

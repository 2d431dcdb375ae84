//! Near pairs of discs found with a cell grid (the Verlet list of the relaxation) and the
//! overlap measure of SPEC §4.2: `(R_A + R_B − L) / min(R_A, R_B)`.

use super::grid::CellGrid;

/// All pairs `[i, j]`, `i < j`, with centre distance below `R_i + R_j + skin`, in increasing
/// `i` then grid order (deterministic).
pub(crate) fn pairs_within(x: &[f64], y: &[f64], r: &[f64], skin: f64) -> Vec<[u32; 2]> {
    let n = x.len();
    if n == 0 {
        return Vec::new();
    }
    let (mut w, mut h, mut r_min, mut r_max) = (0.0f64, 0.0f64, f64::INFINITY, 0.0f64);
    for k in 0..n {
        w = w.max(x[k] + r[k]);
        h = h.max(y[k] + r[k]);
        r_min = r_min.min(r[k]);
        r_max = r_max.max(r[k]);
    }
    let cell = (2.0 * r_min + skin).max(1e-9);
    let mut grid = CellGrid::new(w.max(cell), h.max(cell), cell, n);
    for k in 0..n {
        grid.insert(k, x[k], y[k], r[k]);
    }
    let mut out = Vec::with_capacity(4 * n);
    for i in 0..n {
        let reach = r[i] + r_max + skin;
        grid.for_each_near(x[i], y[i], reach, |j| {
            if j <= i {
                return;
            }
            let lim = r[i] + r[j] + skin;
            let (dx, dy) = (x[j] - x[i], y[j] - y[i]);
            if dx * dx + dy * dy < lim * lim {
                out.push([i as u32, j as u32]);
            }
        });
    }
    out
}

/// Overlap of a pair relative to the smaller radius (0 if apart).
pub(crate) fn overlap_ratio(x: &[f64], y: &[f64], r: &[f64], i: usize, j: usize) -> f64 {
    let d = (x[j] - x[i]).hypot(y[j] - y[i]);
    ((r[i] + r[j] - d) / r[i].min(r[j])).max(0.0)
}

/// Largest pair overlap ratio of a set of discs.
pub(crate) fn max_pair_overlap(x: &[f64], y: &[f64], r: &[f64]) -> f64 {
    pairs_within(x, y, r, 0.0)
        .iter()
        .map(|&[i, j]| overlap_ratio(x, y, r, i as usize, j as usize))
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brute_force_agrees() {
        let n = 200;
        let x: Vec<f64> = (0..n).map(|k| ((k * 37) % 101) as f64 * 0.5).collect();
        let y: Vec<f64> = (0..n).map(|k| ((k * 53) % 97) as f64 * 0.5).collect();
        let r: Vec<f64> = (0..n).map(|k| 0.5 + (k % 5) as f64 * 0.3).collect();
        let got = pairs_within(&x, &y, &r, 0.2);
        let mut want = 0;
        for i in 0..n {
            for j in i + 1..n {
                if (x[i] - x[j]).hypot(y[i] - y[j]) < r[i] + r[j] + 0.2 {
                    want += 1;
                }
            }
        }
        assert_eq!(got.len(), want);
    }
}

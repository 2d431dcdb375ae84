//! Near pairs of discs found with a cell grid (the Verlet list of the relaxation) and the
//! overlap measure of SPEC §4.2: `(R_A + R_B − L) / min(R_A, R_B)`.

/// All pairs `[i, j]`, `i < j`, with centre distance below `R_i + R_j + skin`, in a fixed
/// order given by the cells (deterministic).
///
/// Discs are binned (counting sort) into square cells of side `2 R_max + skin`, so every pair
/// lies in one cell or in two neighbouring ones, and each cell is compared with itself and its
/// four forward neighbours only.
pub(crate) fn pairs_within(x: &[f64], y: &[f64], r: &[f64], skin: f64) -> Vec<[u32; 2]> {
    let n = x.len();
    if n == 0 {
        return Vec::new();
    }
    let (mut x_lo, mut y_lo, mut x_hi, mut y_hi, mut r_max) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
        0.0f64,
    );
    for k in 0..n {
        x_lo = x_lo.min(x[k]);
        y_lo = y_lo.min(y[k]);
        x_hi = x_hi.max(x[k]);
        y_hi = y_hi.max(y[k]);
        r_max = r_max.max(r[k]);
    }
    let h = (2.0 * r_max + skin).max(1e-9);
    let nx = (((x_hi - x_lo) / h).floor() as usize + 1).min(1 << 20);
    let ny = (((y_hi - y_lo) / h).floor() as usize + 1).min(1 << 20);
    let cell_of = |k: usize| {
        let i = (((x[k] - x_lo) / h) as usize).min(nx - 1);
        let j = (((y[k] - y_lo) / h) as usize).min(ny - 1);
        j * nx + i
    };
    // Counting sort of the discs by cell.
    let mut start = vec![0u32; nx * ny + 1];
    let cells: Vec<usize> = (0..n).map(cell_of).collect();
    for &c in &cells {
        start[c + 1] += 1;
    }
    for c in 0..nx * ny {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut sorted = vec![0u32; n];
    for (k, &c) in cells.iter().enumerate() {
        sorted[fill[c] as usize] = k as u32;
        fill[c] += 1;
    }
    let members = |c: usize| &sorted[start[c] as usize..start[c + 1] as usize];
    let mut out = Vec::with_capacity(4 * n);
    let test = |a: u32, b: u32, out: &mut Vec<[u32; 2]>| {
        let (i, j) = (a.min(b) as usize, a.max(b) as usize);
        let lim = r[i] + r[j] + skin;
        let (dx, dy) = (x[j] - x[i], y[j] - y[i]);
        if dx * dx + dy * dy < lim * lim {
            out.push([i as u32, j as u32]);
        }
    };
    for cj in 0..ny {
        for ci in 0..nx {
            let here = members(cj * nx + ci);
            for (s, &a) in here.iter().enumerate() {
                for &b in &here[s + 1..] {
                    test(a, b, &mut out);
                }
            }
            // Forward neighbours: east, north-west, north, north-east.
            let mut others = [usize::MAX; 4];
            if ci + 1 < nx {
                others[0] = cj * nx + ci + 1;
            }
            if cj + 1 < ny {
                if ci > 0 {
                    others[1] = (cj + 1) * nx + ci - 1;
                }
                others[2] = (cj + 1) * nx + ci;
                if ci + 1 < nx {
                    others[3] = (cj + 1) * nx + ci + 1;
                }
            }
            for c in others.into_iter().filter(|&c| c != usize::MAX) {
                for &a in here {
                    for &b in members(c) {
                        test(a, b, &mut out);
                    }
                }
            }
        }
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

//! Anderson acceleration (type II, Walker & Ni 2011) of the fixed-point map `x ↦ x + Δx(x)`
//! defined by one secant modified-Newton correction.
//!
//! The plain secant iteration contracts by only ≈ 0.87 per iteration once many contacts damage
//! (SPEC §5). Mixing the last `m` corrections turns it into a multisecant quasi-Newton method at
//! the cost of a few dot products per iteration, with no tangent and no extra solve. An affine
//! combination of iterates keeps every linear constraint satisfied.
//!
//! The differences `Δx_j = x_{j+1} − x_j`, `Δf_j = f_{j+1} − f_j` are kept, and so is their Gram
//! matrix `ΔFᵀΔF`, one new row per iteration: an iteration costs about `3 m n` flops and no
//! allocation once the memory is full (it had cost as much as one solve of the secant factor
//! when the `n × m` matrix was rebuilt and multiplied every iteration).

use nalgebra::{DMatrix, DVector};
use std::collections::VecDeque;

/// Memory of the last `m` differences of iterates and corrections.
pub struct Anderson {
    m: usize,
    /// The last iterate and its correction.
    last: Option<(Vec<f64>, Vec<f64>)>,
    dx: VecDeque<Vec<f64>>,
    df: VecDeque<Vec<f64>>,
    /// `gram[i][j] = Δf_i · Δf_j` over the kept differences.
    gram: VecDeque<VecDeque<f64>>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Anderson {
    /// Acceleration with memory `m` (0 = plain iteration).
    pub fn new(m: usize) -> Self {
        Anderson {
            m,
            last: None,
            dx: VecDeque::new(),
            df: VecDeque::new(),
            gram: VecDeque::new(),
        }
    }

    /// Forget the history (after a refactorization or a bad step).
    pub fn reset(&mut self) {
        self.last = None;
        self.dx.clear();
        self.df.clear();
        self.gram.clear();
    }

    /// Take the differences to the last iterate into the memory and keep `(x, f)` as the last.
    fn remember(&mut self, x: &[f64], f: &[f64]) {
        let Some((lx, lf)) = self.last.as_mut() else {
            self.last = Some((x.to_vec(), f.to_vec()));
            return;
        };
        // reuse the oldest difference's storage once the memory is full
        let (mut dx, mut df) = if self.dx.len() == self.m {
            self.gram.pop_front();
            for row in self.gram.iter_mut() {
                row.pop_front();
            }
            (
                self.dx.pop_front().unwrap_or_default(),
                self.df.pop_front().unwrap_or_default(),
            )
        } else {
            (Vec::with_capacity(x.len()), Vec::with_capacity(x.len()))
        };
        dx.clear();
        df.clear();
        dx.extend(x.iter().zip(lx.iter()).map(|(a, b)| a - b));
        df.extend(f.iter().zip(lf.iter()).map(|(a, b)| a - b));
        lx.copy_from_slice(x);
        lf.copy_from_slice(f);
        let row: VecDeque<f64> = self.df.iter().map(|d| dot(d, &df)).collect();
        for (r, v) in self.gram.iter_mut().zip(&row) {
            r.push_back(*v);
        }
        let mut row = row;
        row.push_back(dot(&df, &df));
        self.gram.push_back(row);
        self.dx.push_back(dx);
        self.df.push_back(df);
    }

    /// Next iterate from the current `x` and its correction `f`, into `out`:
    /// `x_{k+1} = x_k + f_k − Σ_j γ_j (Δx_j + Δf_j)` with `γ = argmin ‖f_k − ΔF γ‖`.
    pub fn next(&mut self, x: &[f64], f: &[f64], out: &mut [f64]) {
        for ((o, a), b) in out.iter_mut().zip(x).zip(f) {
            *o = a + b;
        }
        if self.m == 0 {
            return;
        }
        self.remember(x, f);
        let k = self.df.len();
        if k == 0 {
            return;
        }
        let mut a = DMatrix::from_fn(k, k, |i, j| self.gram[i][j]);
        let trace = a.trace().max(f64::MIN_POSITIVE);
        for j in 0..k {
            a[(j, j)] += 1e-12 * trace;
        }
        let b = DVector::from_fn(k, |j, _| dot(&self.df[j], f));
        let gamma = match a.cholesky() {
            Some(c) => c.solve(&b),
            None => {
                self.reset();
                return;
            }
        };
        for j in 0..k {
            let g = gamma[j];
            if g == 0.0 {
                continue;
            }
            for ((o, dx), df) in out.iter_mut().zip(&self.dx[j]).zip(&self.df[j]) {
                *o -= g * (dx + df);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a linear fixed point x = M x + b with slow contraction, Anderson converges in about
    /// n + 1 iterations where the plain iteration needs hundreds.
    #[test]
    fn accelerates_a_slow_linear_fixed_point() {
        let diag = [0.95, 0.9, 0.5, 0.99];
        let b = [1.0, -2.0, 0.5, 3.0];
        let solution: Vec<f64> = (0..4).map(|i| b[i] / (1.0 - diag[i])).collect();
        let mut aa = Anderson::new(5);
        let mut x = vec![0.0; 4];
        let mut iters = 0;
        for it in 0..50 {
            let f: Vec<f64> = (0..4).map(|i| diag[i] * x[i] + b[i] - x[i]).collect();
            if f.iter().map(|v| v * v).sum::<f64>().sqrt() < 1e-10 {
                iters = it;
                break;
            }
            let mut next = vec![0.0; 4];
            aa.next(&x, &f, &mut next);
            x = next;
        }
        assert!(iters > 0 && iters <= 8, "took {iters}");
        for i in 0..4 {
            assert!((x[i] - solution[i]).abs() < 1e-8);
        }
    }

    /// The incremental Gram matrix gives the iterates of the textbook formula (the normal
    /// equations rebuilt from all kept differences at every iteration), also once the memory
    /// is full and the oldest difference is dropped.
    #[test]
    fn incremental_gram_matches_the_rebuilt_least_squares() {
        let m = 3;
        let n = 6;
        let map = |x: &[f64]| -> Vec<f64> {
            // a nonlinear contraction: f = g(x) − x
            (0..n)
                .map(|i| 0.9 * (x[(i + 1) % n]).sin() + 0.1 * i as f64 - x[i])
                .collect()
        };
        let mut aa = Anderson::new(m);
        let (mut xs, mut fs): (Vec<Vec<f64>>, Vec<Vec<f64>>) = (Vec::new(), Vec::new());
        let mut x = vec![0.3; n];
        for _ in 0..10 {
            let f = map(&x);
            xs.push(x.clone());
            fs.push(f.clone());
            if xs.len() > m + 1 {
                xs.remove(0);
                fs.remove(0);
            }
            // reference: the least squares rebuilt from the kept iterates
            let k = xs.len() - 1;
            let mut expect: Vec<f64> = x.iter().zip(&f).map(|(a, b)| a + b).collect();
            if k > 0 {
                let df = DMatrix::from_fn(n, k, |i, j| fs[j + 1][i] - fs[j][i]);
                let mut a = df.transpose() * &df;
                let tr = a.trace();
                for j in 0..k {
                    a[(j, j)] += 1e-12 * tr;
                }
                let g = a
                    .cholesky()
                    .expect("SPD")
                    .solve(&(df.transpose() * DVector::from_column_slice(&f)));
                for j in 0..k {
                    for i in 0..n {
                        expect[i] -= g[j] * ((xs[j + 1][i] - xs[j][i]) + (fs[j + 1][i] - fs[j][i]));
                    }
                }
            }
            let mut got = vec![0.0; n];
            aa.next(&x, &f, &mut got);
            for i in 0..n {
                assert!(
                    (got[i] - expect[i]).abs() <= 1e-10 * (1.0 + expect[i].abs()),
                    "component {i}: {} vs {}",
                    got[i],
                    expect[i]
                );
            }
            x = got;
        }
    }
}

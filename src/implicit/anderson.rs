//! Anderson acceleration (type II, Walker & Ni 2011) of the fixed-point map `x ↦ x + Δx(x)`
//! defined by one secant modified-Newton correction.
//!
//! The plain secant iteration contracts by only ≈ 0.87 per iteration once many contacts damage
//! (SPEC §5). Mixing the last `m` corrections turns it into a multisecant quasi-Newton method at
//! the cost of a few dot products per iteration, with no tangent and no extra solve. An affine
//! combination of iterates keeps every linear constraint satisfied.

use nalgebra::{DMatrix, DVector};

/// Memory of the last `m` iterates and corrections.
pub struct Anderson {
    m: usize,
    xs: Vec<Vec<f64>>,
    fs: Vec<Vec<f64>>,
}

impl Anderson {
    /// Acceleration with memory `m` (0 = plain iteration).
    pub fn new(m: usize) -> Self {
        Anderson {
            m,
            xs: Vec::new(),
            fs: Vec::new(),
        }
    }

    /// Forget the history (after a refactorization or a bad step).
    pub fn reset(&mut self) {
        self.xs.clear();
        self.fs.clear();
    }

    /// Next iterate from the current `x` and its correction `f`; `w` weights the components in
    /// the least-squares problem.
    pub fn next(&mut self, x: &[f64], f: &[f64], w: &[f64]) -> Vec<f64> {
        let plain: Vec<f64> = x.iter().zip(f).map(|(a, b)| a + b).collect();
        if self.m == 0 {
            return plain;
        }
        self.xs.push(x.to_vec());
        self.fs.push(f.to_vec());
        if self.xs.len() > self.m + 1 {
            self.xs.remove(0);
            self.fs.remove(0);
        }
        let k = self.xs.len() - 1;
        if k == 0 {
            return plain;
        }
        // ΔF columns: f_{j+1} − f_j (weighted)
        let n = x.len();
        let df = DMatrix::from_fn(n, k, |i, j| w[i] * (self.fs[j + 1][i] - self.fs[j][i]));
        let fk = DVector::from_fn(n, |i, _| w[i] * f[i]);
        let mut a = df.transpose() * &df;
        let trace = a.trace().max(f64::MIN_POSITIVE);
        for j in 0..k {
            a[(j, j)] += 1e-12 * trace;
        }
        let b = df.transpose() * &fk;
        let gamma = match a.cholesky() {
            Some(c) => c.solve(&b),
            None => {
                self.reset();
                return plain;
            }
        };
        // x_{k+1} = x_k + f_k − Σ γ_j [(x_{j+1} − x_j) + (f_{j+1} − f_j)]
        let mut out = plain;
        for j in 0..k {
            let g = gamma[j];
            if g == 0.0 {
                continue;
            }
            for (i, o) in out.iter_mut().enumerate() {
                *o -=
                    g * ((self.xs[j + 1][i] - self.xs[j][i]) + (self.fs[j + 1][i] - self.fs[j][i]));
            }
        }
        out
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
            x = aa.next(&x, &f, &[1.0; 4]);
        }
        assert!(iters > 0 && iters <= 8, "took {iters}");
        for i in 0..4 {
            assert!((x[i] - solution[i]).abs() < 1e-8);
        }
    }
}

//! The triangular solves `L Lᵀ x = P b` with faer's supernodal Cholesky factor, written as plain
//! loops over the supernodes.
//!
//! faer solves a supernode with its dense kernels (a triangular solve and a matrix product
//! per supernode). The paper's assemblies give thousands of small supernodes (a few bodies
//! each), where the cost of those calls, not the reading of `L`, sets the time of a solve;
//! the secant iteration makes one solve per iteration, so this is on the hot path. The
//! arithmetic is the same (`L` is only read); the order of the sums differs from faer's, so
//! the results agree to round-off (tested against faer's solve).

use faer::sparse::linalg::cholesky::supernodal::SupernodalLltRef;
use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymbolicCholeskyRaw};

/// One supernode: columns `start..start + ncols` of `L` (in the permuted order); its values
/// are a column-major block of `ncols + pattern` rows starting at `offset` in the factor's
/// values: the dense lower triangle of the diagonal block on top, then one row per entry of
/// its pattern (the rows below the block).
#[derive(Debug, Clone)]
struct Supernode {
    start: usize,
    ncols: usize,
    offset: usize,
    /// `rows[pattern.0..pattern.1]`: the row indices below the diagonal block.
    pattern: (usize, usize),
}

/// The supernodes of a symbolic supernodal Cholesky factorization and its fill-reducing
/// permutation, laid out for [`Supernodes::solve`].
#[derive(Debug, Clone)]
pub struct Supernodes {
    nodes: Vec<Supernode>,
    rows: Vec<usize>,
    /// `perm[i]`: the original equation at position `i` of the permuted order.
    perm: Vec<usize>,
    /// Permuted right-hand side (work space).
    work: Vec<f64>,
    /// The rows below one supernode's block (work space).
    below: Vec<f64>,
}

impl Supernodes {
    /// The layout of a supernodal factorization; `None` for a simplicial one.
    pub fn new(sym: &SymbolicCholesky<usize>) -> Option<Supernodes> {
        let SymbolicCholeskyRaw::Supernodal(s) = sym.raw() else {
            return None;
        };
        let n = sym.nrows();
        // the supernode views need a values slice of the right length; only their layout is
        // read here
        let zeros = vec![0.0f64; s.len_val()];
        let factor = SupernodalLltRef::new(s, &zeros);
        let base = zeros.as_ptr() as usize;
        let mut nodes = Vec::with_capacity(s.n_supernodes());
        let mut rows = Vec::new();
        for k in 0..s.n_supernodes() {
            let node = factor.supernode(k);
            let val = node.val();
            let ncols = val.ncols();
            let offset = if ncols > 0 && val.nrows() > 0 {
                (val.as_ptr() as usize - base) / std::mem::size_of::<f64>()
            } else {
                0
            };
            let first = rows.len();
            rows.extend(node.pattern().iter().copied());
            nodes.push(Supernode {
                start: node.start(),
                ncols,
                offset,
                pattern: (first, rows.len()),
            });
            debug_assert_eq!(val.nrows(), ncols + node.pattern().len());
            debug_assert!(ncols <= 1 || val.col_stride() == val.nrows() as isize);
        }
        let perm = match sym.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        let widest = nodes
            .iter()
            .map(|s| s.pattern.1 - s.pattern.0)
            .max()
            .unwrap_or(0);
        Some(Supernodes {
            nodes,
            rows,
            perm,
            work: vec![0.0; n],
            below: vec![0.0; widest],
        })
    }

    /// Overwrite `x` with `A⁻¹ x`, where `A = Pᵀ L Lᵀ P` and `l` holds the values of `L`.
    pub fn solve(&mut self, l: &[f64], x: &mut [f64]) {
        let y = &mut self.work;
        for (yi, &p) in y.iter_mut().zip(&self.perm) {
            *yi = x[p];
        }
        // forward: L y' = y, supernode by supernode: the diagonal block column by column, the
        // rows below it summed into `t` and scattered once
        let t = &mut self.below;
        for s in &self.nodes {
            let below = &self.rows[s.pattern.0..s.pattern.1];
            let nr = s.ncols + below.len();
            let t = &mut t[..below.len()];
            t.fill(0.0);
            for j in 0..s.ncols {
                let col = &l[s.offset + j * nr..s.offset + (j + 1) * nr];
                let yj = y[s.start + j] / col[j];
                y[s.start + j] = yj;
                for i in j + 1..s.ncols {
                    y[s.start + i] -= col[i] * yj;
                }
                for (tp, v) in t.iter_mut().zip(&col[s.ncols..]) {
                    *tp += v * yj;
                }
            }
            for (tp, &r) in t.iter().zip(below) {
                y[r] -= tp;
            }
        }
        // backward: Lᵀ y'' = y', the supernodes in reverse: the rows below gathered into `t`
        // once, then each column of the block a dot product
        for s in self.nodes.iter().rev() {
            let below = &self.rows[s.pattern.0..s.pattern.1];
            let nr = s.ncols + below.len();
            let t = &mut t[..below.len()];
            for (tp, &r) in t.iter_mut().zip(below) {
                *tp = y[r];
            }
            for j in (0..s.ncols).rev() {
                let col = &l[s.offset + j * nr..s.offset + (j + 1) * nr];
                let mut sum = y[s.start + j];
                for i in j + 1..s.ncols {
                    sum -= col[i] * y[s.start + i];
                }
                let dot = dot(&col[s.ncols..], t);
                y[s.start + j] = (sum - dot) / col[j];
            }
        }
        for (yi, &p) in y.iter().zip(&self.perm) {
            x[p] = *yi;
        }
    }
}

/// `Σ a_i b_i` with four partial sums (independent chains the processor overlaps).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    let mut acc = [0.0f64; 4];
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

//! The global sparse system (SPEC §5 "Matrix"): the secant blocks of every interaction
//! scattered into one faer sparse symmetric matrix with a fixed pattern, a symbolic Cholesky
//! factorization computed once, numeric factorizations without allocation, and an LU fallback.

mod triangular;

use crate::error::SystemError;
use crate::interaction::Interaction;
use crate::model::{Model, DOF_NAMES, FIXED};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymmetricOrdering,
};
use faer::sparse::linalg::lu::{factorize_symbolic_lu, LuSymbolicParams, NumericLu, SymbolicLu};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, MatMut, Par, Side};

/// Which factorization is current.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Factor {
    None,
    Cholesky,
    Lu,
}

/// Fixed-pattern sparse matrix of the model with its factorizations.
pub struct System {
    a: SparseColMat<usize, f64>,
    /// `slots[i][r*6+c]` = index into the CSC values of entry (r, c) of interaction i.
    slots: Vec<[usize; 36]>,
    sym: SymbolicCholesky<usize>,
    l_vals: Vec<f64>,
    /// The supernodes of `sym`, for the triangular solves of [`triangular`].
    supernodes: Option<triangular::Supernodes>,
    /// Solve with faer's own supernodal solve instead (the reference of the tests).
    pub faer_solves: bool,
    lu_sym: Option<SymbolicLu<usize>>,
    lu_num: NumericLu<usize, f64>,
    mem: MemBuffer,
    par: Par,
    owner: Vec<(usize, usize)>,
    factor: Factor,
    /// Number of numeric factorizations so far.
    pub factorizations: usize,
    /// Number of LU fallbacks so far.
    pub lu_fallbacks: usize,
}

impl System {
    /// Pattern and symbolic factorization of a model's interaction graph.
    pub fn new(model: &Model, par: Par) -> Result<System, SystemError> {
        let n = model.n_eq();
        let mut trip = Vec::new();
        for e in 0..n {
            trip.push(Triplet::new(e, e, 0.0));
        }
        for i in &model.interactions {
            let eqs = model.eqs(i);
            for &r in &eqs {
                for &c in &eqs {
                    if r != FIXED && c != FIXED {
                        trip.push(Triplet::new(r, c, 0.0));
                    }
                }
            }
        }
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &trip)
            .map_err(|e| SystemError::Faer(format!("{e:?}")))?;
        let slot_of = |r: usize, c: usize| -> usize {
            let rows = a.row_idx_of_col_raw(c);
            a.col_ptr()[c] + rows.binary_search(&r).unwrap_or(0)
        };
        let slots = model
            .interactions
            .iter()
            .map(|i| {
                let eqs = model.eqs(i);
                let mut s = [FIXED; 36];
                for (ri, &r) in eqs.iter().enumerate() {
                    for (ci, &c) in eqs.iter().enumerate() {
                        if r != FIXED && c != FIXED {
                            s[ri * 6 + ci] = slot_of(r, c);
                        }
                    }
                }
                s
            })
            .collect();
        // supernodal always: faer's automatic choice takes the simplicial factorization for the
        // paper's beams (few flops per entry of L), which factors AE8 (11,151 equations) in
        // 13.4 ms against 5.8 ms supernodal, with solves of the same cost (0.7 ms)
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let sym =
            factorize_symbolic_cholesky(a.symbolic(), Side::Lower, SymmetricOrdering::Amd, params)
                .map_err(|e| SystemError::Faer(format!("{e:?}")))?;
        let l_vals = vec![0.0; sym.len_val()];
        let req = sym
            .factorize_numeric_llt_scratch::<f64>(par, Default::default())
            .or(sym.solve_in_place_scratch::<f64>(2, par));
        let mem = MemBuffer::try_new(req).map_err(|e| SystemError::Faer(format!("{e:?}")))?;
        let supernodes = triangular::Supernodes::new(&sym);
        Ok(System {
            a,
            slots,
            sym,
            l_vals,
            supernodes,
            faer_solves: false,
            lu_sym: None,
            lu_num: NumericLu::new(),
            mem,
            par,
            owner: model.dofs.owner.clone(),
            factor: Factor::None,
            factorizations: 0,
            lu_fallbacks: 0,
        })
    }

    /// Number of equations.
    pub fn n(&self) -> usize {
        self.a.nrows()
    }

    /// Scatter the secant element matrices of the model's current (trial) state; no allocation.
    /// `floor` is the smallest stiffness fraction kept in the matrix (damage clamp).
    pub fn assemble(&mut self, model: &Model, floor: f64) {
        self.assemble_with(model, |i| i.matrix_stiffness(floor));
    }

    /// Assemble `Σ_c B_cᵀ diag(k(c)) B_c` with the per-component stiffnesses `k` of every
    /// interaction (the secant matrix with [`System::assemble`]).
    pub fn assemble_with(&mut self, model: &Model, k: impl Fn(&Interaction) -> [f64; 3]) {
        let v = self.a.val_mut();
        v.fill(0.0);
        for (i, s) in model.interactions.iter().zip(&self.slots) {
            let k = i.kin.stiffness(&k(i));
            for (idx, &slot) in s.iter().enumerate() {
                if slot != FIXED {
                    v[slot] += k[(idx / 6, idx % 6)];
                }
            }
        }
        self.factor = Factor::None;
    }

    /// Add `value` to the diagonal entry of equation `e` (regularization).
    pub fn add_diagonal(&mut self, e: usize, value: f64) {
        let rows = self.a.row_idx_of_col_raw(e);
        if let Ok(k) = rows.binary_search(&e) {
            let p = self.a.col_ptr()[e] + k;
            self.a.val_mut()[p] += value;
        }
        self.factor = Factor::None;
    }

    /// Diagonal of the assembled matrix.
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n())
            .map(|e| {
                let rows = self.a.row_idx_of_col_raw(e);
                rows.binary_search(&e)
                    .map(|k| self.a.val()[self.a.col_ptr()[e] + k])
                    .unwrap_or(0.0)
            })
            .collect()
    }

    /// `y = A x`.
    pub fn multiply(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n()];
        let (cp, ri, v) = (self.a.col_ptr(), self.a.row_idx(), self.a.val());
        for (c, &xc) in x.iter().enumerate() {
            for p in cp[c]..cp[c + 1] {
                y[ri[p]] += v[p] * xc;
            }
        }
        y
    }

    /// Numeric factorization: Cholesky, or LU when Cholesky finds a non-positive pivot (reported
    /// through `lu_fallbacks`). A matrix singular under both is an error naming the DOF.
    pub fn factorize(&mut self) -> Result<Factor, SystemError> {
        self.factorizations += 1;
        let res = self.sym.factorize_numeric_llt(
            &mut self.l_vals,
            self.a.as_ref(),
            Side::Lower,
            LltRegularization::default(),
            self.par,
            MemStack::new(&mut self.mem),
            Default::default(),
        );
        match res {
            Ok(_) => {
                self.factor = Factor::Cholesky;
                Ok(Factor::Cholesky)
            }
            Err(err) => {
                let index = match err {
                    faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => {
                        index
                    }
                };
                self.lu_fallbacks += 1;
                self.factorize_lu().map_err(|_| self.singular_at(index))?;
                Ok(Factor::Lu)
            }
        }
    }

    fn factorize_lu(&mut self) -> Result<(), SystemError> {
        if self.lu_sym.is_none() {
            let s = factorize_symbolic_lu(self.a.symbolic(), LuSymbolicParams::default())
                .map_err(|e| SystemError::Faer(format!("{e:?}")))?;
            self.lu_sym = Some(s);
        }
        let sym = self
            .lu_sym
            .as_ref()
            .ok_or_else(|| SystemError::Faer("no LU".into()))?;
        let req = sym
            .factorize_numeric_lu_scratch::<f64>(self.par, Default::default())
            .or(sym.solve_in_place_scratch::<f64>(2, self.par));
        let mut mem = MemBuffer::try_new(req).map_err(|e| SystemError::Faer(format!("{e:?}")))?;
        sym.factorize_numeric_lu(
            &mut self.lu_num,
            self.a.as_ref(),
            self.par,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|e| SystemError::Faer(format!("{e:?}")))?;
        self.mem = mem;
        self.factor = Factor::Lu;
        Ok(())
    }

    /// Map a pivot index of the AMD-permuted order back to the body and DOF.
    fn singular_at(&self, index: usize) -> SystemError {
        let n = self.n();
        let k = index.min(n.saturating_sub(1));
        let equation = self.sym.perm().map(|p| p.arrays().0[k]).unwrap_or(k);
        let (body, dof) = self.owner.get(equation).copied().unwrap_or((0, 0));
        SystemError::Singular {
            equation,
            body,
            dof: DOF_NAMES[dof],
        }
    }

    /// Overwrite the columns of `x` (n × m, column-major) with `A⁻¹ x`.
    pub fn solve_in_place(&mut self, x: &mut [f64], m: usize) -> Result<(), SystemError> {
        let n = self.n();
        if x.len() != n * m {
            return Err(SystemError::Faer(
                "right-hand side of the wrong size".into(),
            ));
        }
        if m > 2 {
            let req = self.sym.solve_in_place_scratch::<f64>(m, self.par);
            if self.mem.len() < req.size_bytes() {
                self.mem = MemBuffer::try_new(req.or(faer::dyn_stack::StackReq::EMPTY))
                    .map_err(|e| SystemError::Faer(format!("{e:?}")))?;
            }
        }
        let mat = MatMut::from_column_major_slice_mut(x, n, m);
        match self.factor {
            Factor::Cholesky if self.supernodes.is_some() && !self.faer_solves => {
                // the plain supernodal loops (`triangular`): on AE8 1.9 s against 3.2 s for
                // faer's kernels over 2,055 solves
                if let Some(sn) = self.supernodes.as_mut() {
                    for col in x.chunks_exact_mut(n) {
                        sn.solve(&self.l_vals, col);
                    }
                }
            }
            Factor::Cholesky => {
                LltRef::new(&self.sym, &self.l_vals).solve_in_place_with_conj(
                    Conj::No,
                    mat,
                    self.par,
                    MemStack::new(&mut self.mem),
                );
            }
            Factor::Lu => {
                let sym = self
                    .lu_sym
                    .as_ref()
                    .ok_or_else(|| SystemError::Faer("no LU".into()))?;
                let req = sym.solve_in_place_scratch::<f64>(m, self.par);
                let mut mem =
                    MemBuffer::try_new(req).map_err(|e| SystemError::Faer(format!("{e:?}")))?;
                faer::sparse::linalg::lu::LuRef::new_unchecked(sym, &self.lu_num)
                    .solve_in_place_with_conj(Conj::No, mat, self.par, MemStack::new(&mut mem));
            }
            Factor::None => return Err(SystemError::Faer("solve before factorization".into())),
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(self.singular_at(0));
        }
        Ok(())
    }

    /// Convenience: solve one right-hand side.
    pub fn solve(&mut self, b: &[f64]) -> Result<Vec<f64>, SystemError> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x, 1)?;
        Ok(x)
    }
}

//! The consistent tangent of the interactions that left their factored stiffness, as a low-rank
//! (Woodbury) correction of the secant factor (SPEC §5, "Acceleration").
//!
//! The factored matrix is the secant `K₀ = Σ_c B_cᵀ S_c B_c` of the state it was assembled at.
//! Within a step only the contacts that load on their envelope (damage, friction, yield), or
//! whose secant moved (a crack that closes), have a tangent `J_c = ∂F_c/∂δ_c` different from
//! `S_c`; the tangent matrix is
//!
//! `K_t = K₀ + U C Uᵀ`, with `U = [B_cᵀ]` (one column per used component) and `C = diag(J_c − S_c)`,
//!
//! and its solution follows from the factor of `K₀` (Woodbury): with `y = K₀⁻¹ b`,
//! `Z = K₀⁻¹ U` and `(I + C Uᵀ Z) w = C Uᵀ y`, `K_t⁻¹ b = y − Z w`. `C` need not be invertible
//! and `J_c` need not be symmetric (Mohr–Coulomb couples shear to the normal opening). The
//! columns `Z` are kept per interaction while the factor stays the same, so a contact that keeps
//! loading over several steps costs one solve.
//!
//! A softening contact has `J < 0 < S`: the secant iteration contracts slowly (or cycles) in its
//! mode, while Newton on `K_t` converges in a few iterations once the active set settles.

use crate::error::SolverError;
use crate::model::{Model, FIXED};
use crate::system::System;
use nalgebra::DMatrix;
use std::collections::HashMap;

/// A column of `U` is dropped when its tangent differs from the factored stiffness by less than
/// this fraction of the elastic stiffness (the matrix damage clamp, round-off).
const RELATIVE_CHANGE: f64 = 1e-6;

/// Largest number of columns of `U`; beyond it the plain secant correction is used.
pub const MAX_COLUMNS: usize = 600;

/// One column of `U`: component `c` of interaction `k`.
#[derive(Debug, Clone, Copy)]
struct Column {
    k: usize,
    c: usize,
    /// Position of its `Z` column in the cache.
    z: usize,
}

/// The correction of one iterate.
pub struct Correction {
    n: usize,
    /// The factorization count the cached `Z` columns belong to.
    factor_id: Option<usize>,
    /// `(k, c)` → column of `z`.
    index: HashMap<(usize, usize), usize>,
    /// Cached `K₀⁻¹ B_cᵀ`, column-major, `n` rows.
    z: Vec<f64>,
    cols: Vec<Column>,
    /// Tangent blocks: for each entry of `cols`, the row of `C` restricted to `cols` of the same
    /// interaction, as (column position, value) pairs.
    c_rows: Vec<Vec<(usize, f64)>>,
    /// LU of `I + C Uᵀ Z`.
    lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    /// Solves spent on new `Z` columns.
    pub column_solves: usize,
}

impl Correction {
    /// An empty correction for `n` equations.
    pub fn new(n: usize) -> Self {
        Correction {
            n,
            factor_id: None,
            index: HashMap::new(),
            z: Vec::new(),
            cols: Vec::new(),
            c_rows: Vec::new(),
            lu: None,
            column_solves: 0,
        }
    }

    /// Columns in use at the last [`Correction::prepare`].
    pub fn rank(&self) -> usize {
        if self.lu.is_some() {
            self.cols.len()
        } else {
            0
        }
    }

    /// Build the correction at the model's trial state. `factored` holds the per-component
    /// stiffnesses of every interaction in the factored matrix, `factor_id` identifies the
    /// factor. Returns false (and corrects nothing) when there is nothing to correct or too much.
    pub fn prepare(
        &mut self,
        model: &Model,
        system: &mut System,
        factored: &[[f64; 3]],
        factor_id: usize,
        lock: bool,
    ) -> Result<bool, SolverError> {
        if self.factor_id != Some(factor_id) {
            self.factor_id = Some(factor_id);
            self.index.clear();
            self.z.clear();
        }
        self.cols.clear();
        self.c_rows.clear();
        self.lu = None;
        // the tangent blocks of the interactions that left their factored stiffness
        let mut blocks: Vec<(usize, Vec<usize>, [[f64; 3]; 3])> = Vec::new();
        for (k, i) in model.interactions.iter().enumerate() {
            let st = i.response.status;
            let s0 = factored[k];
            let moved = i
                .response
                .secant
                .iter()
                .zip(&s0)
                .zip(&i.law.elastic_stiffness())
                .any(|((s, f), e)| (s.max(1e-6 * e) - f).abs() > RELATIVE_CHANGE * e);
            if !(st.damaging || st.slipping || moved) {
                continue;
            }
            let mut j = i.tangent(lock);
            // a sliding platen tie keeps the small shear stiffness of its iteration matrix (its
            // tangent is 0: on frictionless platens nothing would hold the block sideways)
            if let crate::law::Law::PlatenFriction(l) = &i.law {
                j[1][1] = j[1][1].max(crate::law::platen_friction::SLIP_MATRIX_FRACTION * l.k[1]);
            }
            let e = i.law.elastic_stiffness();
            let mut used = Vec::new();
            let mut c = [[0.0; 3]; 3];
            for a in 0..3 {
                for b in 0..3 {
                    c[a][b] = j[a][b] - if a == b { s0[a] } else { 0.0 };
                }
            }
            for a in 0..3 {
                if i.kin.rows[a].iter().all(|&v| v == 0.0) {
                    continue;
                }
                let big = (0..3).any(|b| c[a][b].abs() > RELATIVE_CHANGE * e[a].max(e[b]))
                    || (0..3).any(|b| c[b][a].abs() > RELATIVE_CHANGE * e[a].max(e[b]));
                if big {
                    used.push(a);
                }
            }
            if !used.is_empty() {
                blocks.push((k, used, c));
            }
        }
        let m: usize = blocks.iter().map(|b| b.1.len()).sum();
        if m == 0 || m > MAX_COLUMNS {
            return Ok(false);
        }
        // Z columns for components not cached yet, in one multi-column solve
        let missing: Vec<(usize, usize)> = blocks
            .iter()
            .flat_map(|(k, used, _)| used.iter().map(move |&c| (*k, c)))
            .filter(|key| !self.index.contains_key(key))
            .collect();
        if !missing.is_empty() {
            let n = self.n;
            let mut rhs = vec![0.0; n * missing.len()];
            for (col, &(k, c)) in missing.iter().enumerate() {
                let i = &model.interactions[k];
                let eqs = model.eqs(i);
                for (d, &e) in eqs.iter().enumerate() {
                    if e != FIXED {
                        rhs[col * n + e] += i.kin.rows[c][d];
                    }
                }
            }
            system.solve_in_place(&mut rhs, missing.len())?;
            self.column_solves += missing.len();
            let base = self.z.len() / n;
            self.z.extend_from_slice(&rhs);
            for (col, key) in missing.into_iter().enumerate() {
                self.index.insert(key, base + col);
            }
        }
        // the columns and the rows of C
        let mut first = Vec::with_capacity(blocks.len());
        for (k, used, _) in &blocks {
            first.push(self.cols.len());
            for &c in used {
                self.cols.push(Column {
                    k: *k,
                    c,
                    z: self.index[&(*k, c)],
                });
            }
        }
        for ((_, used, c), &f) in blocks.iter().zip(&first) {
            for &a in used {
                let row: Vec<(usize, f64)> = used
                    .iter()
                    .enumerate()
                    .map(|(pos, &b)| (f + pos, c[a][b]))
                    .filter(|&(_, v)| v != 0.0)
                    .collect();
                self.c_rows.push(row);
            }
        }
        // M = I + C Uᵀ Z
        let ut_z = DMatrix::from_fn(m, m, |r, q| self.u_dot(model, r, self.z_col(q)));
        let mut mat = DMatrix::<f64>::identity(m, m);
        for r in 0..m {
            for &(p, v) in &self.c_rows[r] {
                for q in 0..m {
                    mat[(r, q)] += v * ut_z[(p, q)];
                }
            }
        }
        let lu = mat.lu();
        if !lu.is_invertible() {
            return Ok(false);
        }
        self.lu = Some(lu);
        Ok(true)
    }

    fn z_col(&self, col: usize) -> &[f64] {
        let z = self.cols[col].z;
        &self.z[z * self.n..(z + 1) * self.n]
    }

    /// `U_rᵀ x`: component `c` of the relative displacement of interaction `k` under `x`.
    fn u_dot(&self, model: &Model, r: usize, x: &[f64]) -> f64 {
        let Column { k, c, .. } = self.cols[r];
        let i = &model.interactions[k];
        model
            .eqs(i)
            .iter()
            .zip(&i.kin.rows[c])
            .filter(|(&e, _)| e != FIXED)
            .map(|(&e, b)| b * x[e])
            .sum()
    }

    /// Turn `y = K₀⁻¹ b` into `K_t⁻¹ b` (no-op when the correction is empty).
    pub fn apply(&self, model: &Model, y: &mut [f64]) {
        let Some(lu) = &self.lu else {
            return;
        };
        let m = self.cols.len();
        let t: Vec<f64> = (0..m).map(|r| self.u_dot(model, r, y)).collect();
        let rhs = nalgebra::DVector::from_fn(m, |r, _| {
            self.c_rows[r].iter().map(|&(p, v)| v * t[p]).sum::<f64>()
        });
        let Some(w) = lu.solve(&rhs) else {
            return;
        };
        for (q, wq) in w.iter().enumerate() {
            if *wq != 0.0 {
                for (yi, zi) in y.iter_mut().zip(self.z_col(q)) {
                    *yi -= wq * zi;
                }
            }
        }
    }
}

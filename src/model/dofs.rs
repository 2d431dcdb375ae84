//! DOF numbering: 3 DOFs per body (`ux, uy, θ`), fixed DOFs get no equation.

/// Equation number of a fixed DOF.
pub const FIXED: usize = usize::MAX;

/// Names of the three DOFs of a body.
pub const DOF_NAMES: [&str; 3] = ["ux", "uy", "theta"];

/// Equation numbers per body.
#[derive(Debug, Clone, PartialEq)]
pub struct Dofs {
    /// `eq[body][k]` = equation of DOF k, or [`FIXED`].
    pub eq: Vec<[usize; 3]>,
    /// Number of equations.
    pub n_eq: usize,
    /// `owner[e]` = (body, dof) of equation e.
    pub owner: Vec<(usize, usize)>,
}

impl Dofs {
    /// Number the free DOFs body by body; `fixed[b][k]` marks prescribed DOFs.
    pub fn number(fixed: &[[bool; 3]]) -> Dofs {
        let mut eq = Vec::with_capacity(fixed.len());
        let mut owner = Vec::new();
        for (b, f) in fixed.iter().enumerate() {
            let mut e = [FIXED; 3];
            for k in 0..3 {
                if !f[k] {
                    e[k] = owner.len();
                    owner.push((b, k));
                }
            }
            eq.push(e);
        }
        Dofs {
            eq,
            n_eq: owner.len(),
            owner,
        }
    }

    /// Number of fixed DOFs of a body.
    pub fn fixed_count(&self, body: usize) -> usize {
        self.eq[body].iter().filter(|&&e| e == FIXED).count()
    }

    /// Whether equation `e` is a rotation.
    pub fn is_rotation(&self, e: usize) -> bool {
        self.owner[e].1 == 2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbering_skips_fixed_dofs() {
        let d = Dofs::number(&[
            [false, false, false],
            [true, true, true],
            [false, true, false],
        ]);
        assert_eq!(d.n_eq, 5);
        assert_eq!(d.eq[1], [FIXED; 3]);
        assert_eq!(d.eq[2], [3, FIXED, 4]);
        assert_eq!(d.owner[4], (2, 2));
        assert_eq!(d.fixed_count(2), 1);
    }
}

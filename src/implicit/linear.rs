//! One linear elastic solve through the global sparse system.

use crate::error::SolverError;
use crate::model::Model;
use crate::system::System;
use faer::Par;

/// Displacements of the elastic (virgin, secant) model under the load `p_n · f̂` plus the
/// prescribed displacements: `u = K⁻¹ (p f̂ − f_int(0))`. Leaves the model evaluated at `u`
/// (trial state, not committed).
pub fn solve_linear(model: &mut Model, p_n: f64) -> Result<Vec<f64>, SolverError> {
    model.check_support()?;
    let n = model.n_eq();
    let mut system = System::new(model, Par::Seq)?;
    // one solve: faer's own (the reference the solver's loops are tested against). The explicit
    // Mohr–Coulomb patch test (`tests/explicit_chain.rs`) starts from this response and its
    // energy error under adaptive damping moves from 4.3e-3 to 8.1e-3 with the round-off of the
    // other solve (the dissipation of its softening increments is that sensitive to the start)
    system.faer_solves = true;
    let zero = vec![0.0; n];
    let mut f_int = vec![0.0; n];
    model.evaluate(&zero, false, &mut f_int);
    system.assemble(model, 1e-6);
    system.factorize()?;
    let rhs: Vec<f64> = (0..n).map(|e| p_n * model.load[e] - f_int[e]).collect();
    let u = system.solve(&rhs)?;
    model.evaluate(&u, false, &mut f_int);
    Ok(u)
}

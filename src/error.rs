//! Library error types.
use std::path::PathBuf;

/// A scenario file that cannot be used: names the file, the field, the value and what is allowed.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("{path}: cannot read the file")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: not a valid scenario: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: field `{field}` = {value}: {allowed}")]
    Invalid {
        path: PathBuf,
        field: String,
        value: String,
        allowed: String,
    },
}

/// A packing request that cannot be met.
#[derive(Debug, thiserror::Error)]
pub enum PackingError {
    #[error("packing: {0}")]
    Impossible(String),
}

/// A model that cannot be built or solved.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("model: body {body} ({kind}) is not held: {reason}")]
    Unsupported {
        body: usize,
        kind: String,
        reason: String,
    },
    #[error("model: {0}")]
    Invalid(String),
}

/// Failure of the global linear system.
#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    #[error("the stiffness matrix is singular or not positive definite at equation {equation} (body {body}, {dof}); the structure may have lost its support or a body all its contacts")]
    Singular {
        equation: usize,
        body: usize,
        dof: &'static str,
    },
    #[error("sparse matrix error: {0}")]
    Faer(String),
}

/// Failure of a solver run (results so far are kept on disk by the caller).
#[derive(Debug, thiserror::Error)]
pub enum SolverError {
    #[error(transparent)]
    System(#[from] SystemError),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("no convergence at step {step} (load {load_kn:.4} kN, deflection {deflection_mm:.5} mm): {reason}")]
    NoConvergence {
        step: usize,
        load_kn: f64,
        deflection_mm: f64,
        reason: String,
    },
    #[error("output: {0}")]
    Output(String),
    /// A checkpoint that does not fit the model it is continued on.
    #[error("checkpoint: {0}")]
    Checkpoint(String),
}

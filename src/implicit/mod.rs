//! Implicit quasi-static solver (SPEC §5): secant modified Newton with path-following
//! constraints through the peak, the softening branch and snap-back.
//!
//! - [`constraint`]: the path-following constraints (load point, CMOD, local, dissipation).
//! - [`anderson`]: Anderson acceleration of the secant fixed-point iteration.
//! - [`path`]: the step loop with step control, switching, energy audit and records; its
//!   parts: the iteration of one attempt, the step limits, branch selection at competing cracks,
//!   dynamic jumps over snap-throughs.
//! - [`tangent`]: the consistent tangent of the loading contacts as a Woodbury correction of the
//!   secant factor (Newton tail, opt-in).
//! - [`linear`]: one elastic solve.

pub mod anderson;
pub mod constraint;
pub mod linear;
pub mod path;
pub mod tangent;

pub use path::{resume, run, Observer, Outcome, PathCheckpoint, Settings};

//! Implicit quasi-static solver (SPEC §5): secant modified Newton with path-following
//! constraints through the peak, the softening branch and snap-back.
//!
//! - [`constraint`]: the path-following constraints (load point, CMOD, local, dissipation).
//! - [`anderson`]: Anderson acceleration of the secant fixed-point iteration.
//! - [`path`]: the step loop with step control, switching, energy audit and records.
//! - [`linear`]: one elastic solve.

pub mod anderson;
pub mod constraint;
pub mod linear;
pub mod path;
pub mod tangent;

pub use path::{run, Observer, Outcome, Settings};

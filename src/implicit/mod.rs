//! Implicit quasi-static solver (SPEC §5): secant modified Newton with path-following
//! constraints through the peak, the softening branch and snap-back.

pub mod linear;

//! # rcdem — a 2D discrete particle model for reinforced concrete fracture
//!
//! The model of Monteiro Azevedo, Lemos & Almeida (*A discrete particle model for reinforced
//! concrete fracture analysis*): rigid circular particles bonded at their contacts by a
//! Mohr–Coulomb law with tension cut-off and bilinear softening, reinforcement as chains of rigid
//! bar segments tied to the particles through bond-slip interfaces.
//!
//! Data flows one way: [`scenario`] → [`packing`] → [`model`] → solver ([`implicit`],
//! [`explicit`]) → [`record`] → [`output`].
//!
//! Units inside: mm, N, MPa (N/mm²), N·mm; fracture energies per contact in N·mm.

pub mod bench;
pub mod checkpoint;
pub mod error;
pub mod explicit;
pub mod implicit;
pub mod interaction;
pub mod interrupt;
pub mod job;
pub mod law;
pub mod model;
pub mod output;
pub mod packing;
pub mod record;
pub mod scenario;
pub mod system;
pub mod validate;

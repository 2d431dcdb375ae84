//! Output files (SPEC §8): packing files, curves, crack pictures, ParaView series.
pub mod packing;

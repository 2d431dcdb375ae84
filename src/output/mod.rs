//! Output files (SPEC §8): packing files, curves, crack pictures, ParaView series.
pub mod packing;
pub mod curve;
pub mod cracks;
pub mod vtk;
pub mod svg;

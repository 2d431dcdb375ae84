//! Output files (SPEC §8): packing files, curves, crack pictures, ParaView series.
pub mod crack_table;
pub mod cracks;
pub mod curve;
pub mod packing;
pub mod section;
pub mod svg;
pub mod vtk;

//! packing.csv, packing.json, packing.svg writers.

//! Every numerical knob of packing generation in one place, with the reason for its default.

/// Knobs of [`generate_with`](super::generate_with). [`PackingTuning::default`] is what
/// [`generate`](super::generate) uses; change a value only with a measurement behind it.
#[derive(Debug, Clone, PartialEq)]
pub struct PackingTuning {
    /// Consecutive failed random positions after which an aggregate class stops (SPEC §4.1).
    /// 200 000 as in `notes/compact-packing.md`; random sequential insertion of the paper's
    /// classes needs far fewer.
    pub aggregate_attempts: usize,
    /// A class that stops below this share of its target area fraction is an error ("well
    /// short"); between this and 1 the shortfall is only reported.
    pub min_class_fill: f64,
    /// Fractional radius reduction `b` of fillers at placement (SPEC §4.2: placed at
    /// `(1 − b) R_f`). 0.085 gives φ ≈ 0.83–0.84 with ≤ 2 % overlap on the Bosco beam.
    pub filler_shrink: f64,
    /// If inflating the placed fillers to `R_f` would give an area fraction above this, the fill
    /// is crystalline (filler-only or nearly so: tangent placement alone then reaches 0.88) and
    /// is redone with a smaller shrink. Disordered discs jam near 0.84–0.85.
    pub max_inflated_fraction: f64,
    /// Area fraction aimed at when the shrink is reduced.
    pub target_inflated_fraction: f64,
    /// The heap of candidate positions is ordered by `y + jitter · u · R_f` with `u` uniform in
    /// [0, 1) from the seed, so that equal-height candidates (a filler-only fill starts on a
    /// flat face) are taken in a seed-dependent order.
    pub order_jitter: f64,
    /// Largest accepted overlap `(R_A + R_B − L) / min(R_A, R_B)` after relaxation (SPEC §4.2).
    pub overlap_tolerance: f64,
    /// The relaxation stops once the largest overlap is below this (a margin under
    /// `overlap_tolerance`).
    pub relax_stop: f64,
    /// Iteration cap of one relaxation run (FIRE steps).
    pub relax_max_iterations: usize,
    /// Verlet-list skin, in filler radii: pairs closer than `R_A + R_B + skin` are listed.
    pub relax_skin: f64,
    /// Largest move of a centre in one relaxation step, in filler radii ("moves capped per
    /// pass": no disc can tunnel through another).
    pub relax_max_move: f64,
    /// Rounds of "remove the fillers that are still overlapping, relax again" allowed when a
    /// relaxation ends above `overlap_tolerance` (jammed).
    pub removal_rounds: usize,
    /// Fewest contacts a particle may have (SPEC §4.3: 3).
    pub min_contacts: usize,
    /// Safety cap on the number of particles (memory), checked before anything is generated.
    pub max_particles: usize,
    /// Particles whose centre is closer than this many filler diameters to a face or the notch
    /// are left out of the interior coordination number.
    pub boundary_band: f64,
}

impl Default for PackingTuning {
    fn default() -> Self {
        PackingTuning {
            aggregate_attempts: 200_000,
            min_class_fill: 0.9,
            filler_shrink: 0.085,
            max_inflated_fraction: 0.86,
            target_inflated_fraction: 0.845,
            order_jitter: 0.02,
            overlap_tolerance: 0.02,
            relax_stop: 0.015,
            relax_max_iterations: 4000,
            relax_skin: 0.8,
            relax_max_move: 0.1,
            removal_rounds: 8,
            min_contacts: 3,
            max_particles: 20_000_000,
            boundary_band: 2.0,
        }
    }
}

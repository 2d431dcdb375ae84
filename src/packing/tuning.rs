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
    /// is redone with a smaller shrink. Disordered discs jam near 0.84: the relaxation of the
    /// Bosco beam converges from 0.836 in 500–1700 steps, slows to 3000 from 0.839, and a
    /// 5–6 mm + 2–4.8 mm mix with 2 mm fillers stalls from 0.852. A crystalline fill (no or
    /// few aggregates: tangent placement alone reaches 0.88) has no room to inflate at all.
    pub max_inflated_fraction: f64,
    /// Inflated area fraction aimed at when the shrink is lowered (placement fills about the
    /// same fraction whatever the radius, so the new shrink follows in closed form).
    pub target_inflated_fraction: f64,
    /// When a relaxation stalls with more than this share of the fillers still overlapping
    /// beyond the tolerance, the fill is redone with a smaller shrink instead of removing them.
    pub jammed_allowance: f64,
    /// Shrink decrement of such a retry.
    pub shrink_step: f64,
    /// Retries allowed.
    pub shrink_retries: usize,
    /// The heap of candidate positions is ordered by `y + jitter · u · ρ` (then x) with `u`
    /// uniform in [0, 1) from the seed. Default 0: any jitter lets disorder grow from grain
    /// boundaries in filler-only regions (a 1 m² block drops from φ = 0.905 to 0.82 at 0.02).
    /// The seed enters the fill anyway through the first filler, put on the bottom face at a
    /// random x.
    pub order_jitter: f64,
    /// Largest accepted overlap `(R_A + R_B − L) / min(R_A, R_B)` after relaxation (SPEC §4.2).
    pub overlap_tolerance: f64,
    /// The relaxation stops once the largest overlap is below this (a margin under
    /// `overlap_tolerance`; the last tenth of a percent costs the most steps).
    pub relax_stop: f64,
    /// Iteration cap of one relaxation run (FIRE steps).
    pub relax_max_iterations: usize,
    /// The relaxation has stalled (jammed) when its largest overlap has not fallen below
    /// `relax_stall_ratio` × the best so far within `relax_stall_window` steps. A converging
    /// run gains 10 % per 250 steps near the end; a jammed one wanders at a plateau.
    pub relax_stall_window: usize,
    pub relax_stall_ratio: f64,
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
}

impl Default for PackingTuning {
    fn default() -> Self {
        PackingTuning {
            aggregate_attempts: 200_000,
            min_class_fill: 0.9,
            filler_shrink: 0.085,
            max_inflated_fraction: 0.838,
            target_inflated_fraction: 0.834,
            jammed_allowance: 0.01,
            shrink_step: 0.015,
            shrink_retries: 3,
            order_jitter: 0.0,
            overlap_tolerance: 0.02,
            relax_stop: 0.018,
            relax_max_iterations: 4000,
            relax_stall_window: 600,
            relax_stall_ratio: 0.97,
            relax_skin: 0.8,
            relax_max_move: 0.1,
            removal_rounds: 8,
            min_contacts: 3,
            max_particles: 20_000_000,
        }
    }
}

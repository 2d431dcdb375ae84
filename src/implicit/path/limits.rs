//! Step limits (SPEC §5 step control): energy balance of the step, mechanism-sized
//! displacements, elastic unloading, new damage, damage increments, intact-to-broken contacts.

use super::{step_work, Audit, State, StepFailure};

/// A step in which load and deflection both fall is elastic unloading (rejected) when it
/// dissipates less than this fraction of `P̄ |Δδ|`, the elastic energy such a step releases to
/// first order. A snap-back step turns a good part of what it releases into crack growth; a
/// step that dissipates next to nothing (friction noise) is the beam unloading elastically.
/// (Against `|ΔP| |Δδ|`, of second order in the step, small unloading steps passed: AE8 seed 1
/// cycled between 1.47 and 1.57 mm for 2,000 steps, CMOD loading and `local` unloading it, with
/// no contact damaging.)
const UNLOADING_DISSIPATION: f64 = 1e-3;

/// A step is rejected when its energy balance error exceeds this fraction of the work so far.
const STEP_ENERGY_TOLERANCE: f64 = 1e-4;

/// A step is rejected when the run's energy balance error would exceed this fraction of the work.
const TOTAL_ENERGY_TOLERANCE: f64 = 5e-4;

/// The energy limits of a step (SPEC §5): its own balance error `W − E − D − L` of the step,
/// `step_error`, within [`STEP_ENERGY_TOLERANCE`] of the work `w` after it, and the run's error
/// after it, `total_error`, within [`TOTAL_ENERGY_TOLERANCE`] of `w` — unless the run was already
/// beyond that bound before the step (`error_before` of the work `w_before`). No step can undo
/// an error of earlier steps (one accepted at the last halving level, where the limits are
/// waived), and rejecting every later step for it collapsed the steps to the last halving
/// level: Bažant–Kazemi d = 81.28 mm seed 2 after its snap-back step 1,837 (3.3e-3 W of
/// trapezoidal error over a 0.077 mm return of the deflection) crawled at 1e-17 mm steps, 632
/// steps below 1e-12 of their control; seed 1 after step 2,350 and the Table 3 compression block
/// seed 1 after step 513 likewise. Such a run is then held to the step bound alone; its
/// `energy_error` column shows the error it carries.
pub(super) fn energy_limits(
    step_error: f64,
    total_error: f64,
    w: f64,
    error_before: f64,
    w_before: f64,
) -> Result<(), String> {
    let beyond_before = error_before.abs() > TOTAL_ENERGY_TOLERANCE * w_before.abs();
    if step_error.abs() > STEP_ENERGY_TOLERANCE * w.abs()
        || (!beyond_before && total_error.abs() > TOTAL_ENERGY_TOLERANCE * w.abs())
    {
        return Err(format!(
            "energy balance of the step off by {:.2e} of the external work (the run's by {:.2e})",
            step_error / w,
            total_error / w
        ));
    }
    Ok(())
}

/// Displacements beyond this fraction of the specimen size violate the small-displacement
/// kinematics (SPEC §1) and mean a mechanism: such a step is rejected.
const MAX_DISPLACEMENT_FRACTION: f64 = 0.05;

impl State<'_> {
    /// Going back along the path: the load and the deflection fall while nothing dissipates
    /// (elastic unloading). A snap-back dissipates; a step that only unloads is a control (e.g.
    /// the opening of a contact that opens as the beam unloads) driving the wrong way. Applied
    /// also at the last halving level, where the other limits are waived: accepting such a step
    /// there made AE5 seed 2 loop between a jump and an unloading step for hundreds of steps.
    pub(super) fn check_unloading(&self, u0: &[f64], lam0: f64) -> Result<(), StepFailure> {
        let d_step: f64 = self
            .model
            .interactions
            .iter()
            .map(|i| i.trial.dissipated() - i.committed.dissipated())
            .sum();
        let (defl0, defl1) = (
            self.model.deflection.value(u0),
            self.model.deflection.value(&self.u),
        );
        if self.lam < lam0
            && defl1 < defl0
            && d_step <= UNLOADING_DISSIPATION * 0.5 * (self.lam + lam0).abs() * (defl0 - defl1)
        {
            return Err(StepFailure::Limits(format!(
                "the step unloads elastically (load {:.4e} → {:.4e} N, deflection falls, dissipation {d_step:.2e} N·mm)",
                lam0, self.lam
            )));
        }
        Ok(())
    }

    /// Step limits on new damage (SPEC §5).
    pub(super) fn check_limits(
        &self,
        audit: &Audit,
        u0: &[f64],
        lam0: f64,
    ) -> Result<(), StepFailure> {
        // three-point bending: load–CMOD stays single-valued whatever control took the step
        if self.monotone_cmod {
            if let Some(g) = &self.model.cmod {
                let (c0, c1) = (g.value(u0), g.value(&self.u));
                if c1 < c0 {
                    return Err(StepFailure::Limits(format!(
                        "CMOD decreased ({c0:.4e} → {c1:.4e} mm)"
                    )));
                }
            }
        }
        // energy of the step: the trapezoidal external work must match the laws' stored and
        // dissipated energy (a step across a kink of many envelopes, or a spurious branch, fails)
        let w = audit.work + step_work(self.model, &self.u, u0, lam0, self.lam);
        let stored: f64 = self
            .model
            .interactions
            .iter()
            .map(|i| i.response.stored)
            .sum();
        let dissipated: f64 = self
            .model
            .interactions
            .iter()
            .map(|i| i.trial.dissipated())
            .sum();
        let total_error = w - stored - dissipated - audit.damped;
        let step_error = total_error - audit.error;
        energy_limits(step_error, total_error, w, audit.error, audit.work)
            .map_err(StepFailure::Limits)?;
        self.check_unloading(u0, lam0)?;
        let umax = self.u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if umax > MAX_DISPLACEMENT_FRACTION * self.size {
            return Err(StepFailure::Limits(format!(
                "a displacement of {umax:.3e} mm: a mechanism, not a small-displacement state"
            )));
        }
        let mut new_damaged = 0;
        for (k, i) in self.model.interactions.iter().enumerate() {
            let (d0, d1) = (i.committed.damage, i.trial.damage);
            if d0 == 0.0 && d1 > 0.0 {
                new_damaged += 1;
            }
            if d1 - d0 > self.s.max_damage_increment {
                return Err(StepFailure::Limits(format!(
                    "damage of interaction {k} grew by {:.3}",
                    d1 - d0
                )));
            }
            if d0 == 0.0 && d1 >= 0.999 {
                return Err(StepFailure::Limits(format!(
                    "interaction {k} went from intact to broken"
                )));
            }
        }
        if new_damaged > self.s.max_new_damaged {
            return Err(StepFailure::Limits(format!(
                "{new_damaged} contacts newly damaged"
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: f64 = 1000.0;

    #[test]
    fn a_step_within_both_bounds_passes() {
        assert!(energy_limits(0.05, 0.2, W, 0.15, 990.0).is_ok());
    }

    #[test]
    fn a_step_off_by_more_than_its_bound_fails() {
        let e = energy_limits(0.2, 0.2, W, 0.0, 990.0).unwrap_err();
        assert!(e.contains("2.00e-4"), "{e}");
    }

    #[test]
    fn a_good_step_that_carries_the_run_past_its_bound_fails() {
        // 0.45 of 990 before (within 5e-4), 0.55 of 1000 after
        assert!(energy_limits(0.099, 0.55, W, 0.451, 990.0).is_err());
    }

    #[test]
    fn a_good_step_of_a_run_already_beyond_its_bound_passes() {
        // 3.6e-3 of the work before, as Bažant–Kazemi d = 81.28 mm seed 2 after step 1,837
        assert!(energy_limits(1e-12, 3.6, W, 3.6, 999.0).is_ok());
        assert!(energy_limits(-0.09, 3.51, W, 3.6, 999.0).is_ok());
        // ... but its steps still answer to their own bound
        assert!(energy_limits(0.2, 3.8, W, 3.6, 999.0).is_err());
    }
}

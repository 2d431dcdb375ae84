//! Particle–particle bond law (paper Fig. 3, SPEC §3.1): Mohr–Coulomb with tension cut-off,
//! bilinear Rokugo softening, one damage, secant unloading, crack closure and residual friction.
//!
//! Written as secant damage driven by displacement plus perfectly plastic Coulomb friction on the
//! damaged part (the damage–friction interface of Alfano & Sacco 2006), so that for a given
//! relative displacement and converged history the new state is unique and in closed form.

use super::{with_state, History, Rel, Response, Softening, Status};

/// Parameters of one particle–particle bond (all already contain the thickness t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MohrCoulomb {
    /// Normal stiffness k_n = E' h t / L (Eq. 6), N/mm.
    pub kn: f64,
    /// Shear stiffness k_s = E'' h t / L (Eq. 7), N/mm.
    pub ks: f64,
    /// Tension softening: T0 = 2 σ_t R_min t (Eq. 9) and 𝒢_I = G_ft · 2 R_min t.
    pub tension: Softening,
    /// Shear softening: C0 = 2 C R_min t (Eq. 9) and 𝒢_II = G_ct · 2 R_min t.
    pub shear: Softening,
    /// Friction coefficient μ.
    pub mu: f64,
}

impl MohrCoulomb {
    /// The bond between two discs of radii `ra`, `rb` at centre distance `l` (Eqs. 6, 7, 9).
    ///
    /// `e_mpa`, `nu`: contact modulus E_c and Poisson ratio ν_c; `sigma_t_mpa`, `cohesion_mpa`:
    /// σ_t^c, C^c; `gf_n_per_mm`, `gs_n_per_mm`: G_ft^c, G_ct^c (N/mm); `t`: thickness (mm).
    #[allow(clippy::too_many_arguments)]
    pub fn for_discs(
        ra: f64,
        rb: f64,
        l: f64,
        t: f64,
        e_mpa: f64,
        nu: f64,
        sigma_t_mpa: f64,
        cohesion_mpa: f64,
        mu: f64,
        gf_n_per_mm: f64,
        gs_n_per_mm: f64,
    ) -> Self {
        let r_min = ra.min(rb);
        let h = 2.0 * r_min;
        let e1 = e_mpa / (1.0 - nu * nu);
        let e2 = e_mpa / (2.0 * (1.0 + nu));
        let width = 2.0 * r_min * t;
        MohrCoulomb {
            kn: e1 * h * t / l,
            ks: e2 * h * t / l,
            tension: Softening {
                s0: sigma_t_mpa * width,
                g: gf_n_per_mm * width,
            },
            shear: Softening {
                s0: cohesion_mpa * width,
                g: gs_n_per_mm * width,
            },
            mu,
        }
    }

    /// Elastic limit in tension u_n = T0/k_n.
    pub fn un(&self) -> f64 {
        self.tension.s0 / self.kn
    }

    /// Elastic limit in shear at zero normal force u_s = C0/k_s.
    pub fn us(&self) -> f64 {
        self.shear.s0 / self.ks
    }

    /// SPEC §3.1 steps 1–7, from the converged history `h`.
    pub fn respond(&self, h: &History, rel: Rel) -> (Response, History) {
        self.respond_locked(h, rel, 0.0)
    }

    /// As [`MohrCoulomb::respond`] with the damage held at least at `d_min`.
    pub fn respond_locked(&self, h: &History, rel: Rel, d_min: f64) -> (Response, History) {
        self.respond_full(h, rel, d_min, false)
    }

    /// The full law: damage at least `d_min`; with `frozen` the envelopes do not advance (κ and D
    /// stay at their converged values; friction still slides).
    #[inline]
    pub fn respond_full(
        &self,
        h: &History,
        rel: Rel,
        d_min: f64,
        frozen: bool,
    ) -> (Response, History) {
        let (mut response, mut new) = (Response::default(), *h);
        self.respond_into(h, rel, d_min, frozen, &mut response, &mut new);
        (response, new)
    }

    /// [`MohrCoulomb::respond_full`] written into `response` and `new` (the law pass keeps them
    /// in the interaction: returning the pair by value cost a stack copy per evaluation).
    #[inline(always)]
    pub fn respond_into(
        &self,
        h: &History,
        rel: Rel,
        d_min: f64,
        frozen: bool,
        response: &mut Response,
        new: &mut History,
    ) {
        let (dn, ds) = (rel[0], rel[1]);
        if h.damage == 0.0 && d_min <= 0.0 {
            let (kappa_n, kappa_s) = self.kappas(h, dn, ds, frozen);
            if self.kn * kappa_n < ELASTIC_MARGIN * self.tension.s0
                && self.ks * kappa_s < ELASTIC_MARGIN * self.shear.s0
            {
                self.intact(h, rel, kappa_n, kappa_s, response, new);
                return;
            }
        }
        (*response, *new) = self.general(h, rel, d_min, frozen);
    }

    /// The largest normal opening κ_n and effective shear displacement κ_s reached, with the
    /// current `δ_n`, `δ_s` (steps 2–3; held at the converged values when `frozen`).
    #[inline(always)]
    fn kappas(&self, h: &History, dn: f64, ds: f64, frozen: bool) -> (f64, f64) {
        if frozen {
            return (h.kappa_n, h.kappa_s);
        }
        let n_comp = self.kn * (-dn).max(0.0);
        let e_s = (ds.abs() - self.mu * n_comp / self.ks).max(0.0);
        (h.kappa_n.max(dn), h.kappa_s.max(e_s))
    }

    /// Steps 1–7 in general (any damage, either envelope).
    #[inline(never)]
    fn general(&self, h: &History, rel: Rel, d_min: f64, frozen: bool) -> (Response, History) {
        let (dn, ds) = (rel[0], rel[1]);
        let (kn, ks, mu) = (self.kn, self.ks, self.mu);
        // 1. compression carried
        let n_comp = kn * (-dn).max(0.0);
        // 2. tension damage
        let kappa_n = if frozen { h.kappa_n } else { h.kappa_n.max(dn) };
        let d1 = self.tension.damage(kn, kappa_n);
        // 3. shear damage with Mohr–Coulomb onset
        let e_s = (ds.abs() - mu * n_comp / ks).max(0.0);
        let kappa_s = if frozen {
            h.kappa_s
        } else {
            h.kappa_s.max(e_s)
        };
        let d2 = self.shear.damage(ks, kappa_s);
        // 4. one damage, never decreasing
        let d = h.damage.max(d1).max(d2).max(d_min);
        // 5. normal force: cracks close, compression never damages
        let f_n = if dn > 0.0 {
            (1.0 - d) * kn * dn
        } else {
            kn * dn
        };
        // 6. friction slip returned radially from the converged slip
        let limit = mu * n_comp;
        let trial = ks * (ds - h.slip);
        // the friction slip is that of the damaged part: it only evolves once D > 0
        let slip = if d == 0.0 {
            h.slip
        } else if n_comp <= 0.0 {
            ds
        } else if trial.abs() > limit {
            ds - trial.signum() * limit / ks
        } else {
            h.slip
        };
        let f_fric = ks * (ds - slip);
        let f_s = (1.0 - d) * ks * ds + d * f_fric;
        let sliding = (slip - h.slip).abs() > 0.0 && n_comp > 0.0 && d > 0.0;
        let stick = n_comp > 0.0 && !sliding;
        // 7. dissipation: damage work with the midpoint energy-release rate, friction work
        let release = |dn: f64, ds: f64, slip: f64| {
            0.5 * kn * dn.max(0.0).powi(2) + 0.5 * ks * ds * ds - 0.5 * ks * (ds - slip).powi(2)
        };
        let dd = d - h.damage;
        let y_mid = 0.5 * (release(h.rel[0], h.rel[1], h.slip) + release(dn, ds, slip));
        // Damage driven along one envelope from a state damaged by that same envelope: the
        // envelope part is booked exactly (Ψ(κ) = ∫F_env − ½F_env κ), the other part's energy
        // release by the midpoint rule. Otherwise the midpoint rule on the whole release rate.
        let shear_mid = 0.5
            * (0.5 * ks * (h.rel[1].powi(2) - (h.rel[1] - h.slip).powi(2))
                + 0.5 * ks * (ds * ds - (ds - slip).powi(2)));
        let normal_mid =
            0.5 * (0.5 * kn * h.rel[0].max(0.0).powi(2) + 0.5 * kn * dn.max(0.0).powi(2));
        let damage_work = if dd <= 0.0 {
            0.0
        } else if d == d1 && h.damage <= self.tension.damage(kn, h.kappa_n) {
            self.tension.dissipated(kn, kappa_n) - self.tension.dissipated(kn, h.kappa_n)
                + dd * shear_mid
        } else if d == d2
            && n_comp == 0.0
            && h.slip == 0.0
            && h.damage <= self.shear.damage(ks, h.kappa_s)
        {
            self.shear.dissipated(ks, kappa_s) - self.shear.dissipated(ks, h.kappa_s)
                + dd * normal_mid
        } else {
            dd * y_mid
        };
        let friction_work = limit * (slip - h.slip).abs() * if n_comp > 0.0 { d } else { 0.0 };
        let stored = 0.5
            * kn
            * if dn > 0.0 {
                (1.0 - d) * dn * dn
            } else {
                dn * dn
            }
            + 0.5 * (1.0 - d) * ks * ds * ds
            + 0.5 * d * ks * (ds - slip).powi(2);
        let secant_n = if dn > 0.0 { (1.0 - d) * kn } else { kn };
        let secant_s = (1.0 - d) * ks + if stick { d * ks } else { 0.0 };
        let force = [f_n, f_s, 0.0];
        let new = History {
            kappa_n,
            kappa_s,
            damage: d,
            slip,
            dissipated_damage: h.dissipated_damage + damage_work,
            dissipated_friction: h.dissipated_friction + friction_work,
            mode_one: if dd > 0.0 { d1 >= d2 } else { h.mode_one },
            ..*h
        };
        let response = Response {
            force,
            secant: [secant_n, secant_s, 0.0],
            stored,
            status: Status {
                damaging: dd > 0.0,
                slipping: sliding,
                open: dn > 0.0,
            },
        };
        (response, with_state(new, rel, force))
    }

    /// Steps 1–7 for an intact bond that stays clear of both envelopes (`D = 0` before and
    /// after): linear elastic, no slip, nothing dissipated — the same numbers, bit for bit, as
    /// the general path of [`MohrCoulomb::respond_full`] takes with `D = 0`, without its damage
    /// and dissipation terms (most bonds of a beam are in this state at every iteration).
    #[inline(always)]
    fn intact(
        &self,
        h: &History,
        rel: Rel,
        kappa_n: f64,
        kappa_s: f64,
        response: &mut Response,
        new: &mut History,
    ) {
        let (dn, ds) = (rel[0], rel[1]);
        let (kn, ks) = (self.kn, self.ks);
        let force = [kn * dn, ks * ds, 0.0];
        *new = History {
            kappa_n,
            kappa_s,
            rel,
            force,
            ..*h
        };
        *response = Response {
            force,
            secant: [kn, ks, 0.0],
            stored: 0.5 * kn * (dn * dn) + 0.5 * ks * ds * ds,
            status: Status {
                damaging: false,
                slipping: false,
                open: dn > 0.0,
            },
        };
    }
}

/// A bond is taken as clear of its envelope below this fraction of its strength (a margin on
/// the elastic limits `u_n = T0/k_n`, `u_s = C0/k_s`, so that the test by multiplication never
/// disagrees with the law's own test by division at the limit).
const ELASTIC_MARGIN: f64 = 0.999;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Table 1 micro-properties, two 4 mm fillers touching, t = 150 mm.
    fn table1_pair() -> MohrCoulomb {
        MohrCoulomb::for_discs(
            2.0, 2.0, 4.0, 150.0, 26_800.0, 0.25, 5.5, 70.0, 0.2, 0.016, 0.75,
        )
    }

    /// The shortcut for intact bonds gives the general law's response and history, bit for
    /// bit, over openings, closures and shears up to just below both elastic limits (with and
    /// without frozen envelopes, from a virgin and from a loaded history); at and beyond the
    /// limits the general law answers.
    #[test]
    fn intact_shortcut_equals_the_general_law() {
        let law = table1_pair();
        let (un, us) = (law.un(), law.us());
        let loaded = law
            .respond(&History::default(), [0.5 * un, -0.3 * us, 0.0])
            .1;
        let mut shortcuts = 0;
        for h in [History::default(), loaded] {
            for frozen in [false, true] {
                for i in -20..=20 {
                    for j in -20..=20 {
                        let rel = [
                            un * i as f64 / 20.0,
                            us * j as f64 / 20.0 + 0.37 * us * (i as f64 / 20.0),
                            0.0,
                        ];
                        let full = law.respond_full(&h, rel, 0.0, frozen);
                        let general = law.general(&h, rel, 0.0, frozen);
                        assert_eq!(full, general, "rel {rel:?}, frozen {frozen}");
                        let (kn_, ks_) = law.kappas(&h, rel[0], rel[1], frozen);
                        if law.kn * kn_ < ELASTIC_MARGIN * law.tension.s0
                            && law.ks * ks_ < ELASTIC_MARGIN * law.shear.s0
                        {
                            shortcuts += 1;
                            assert!(!full.0.status.damaging);
                        }
                    }
                }
            }
        }
        assert!(shortcuts > 1000, "the shortcut was taken {shortcuts} times");
    }

    /// Work of a monotonic path, trapezoidal, in `n` steps, of component `c`, with the other
    /// component held at `other`.
    fn work_along(law: &MohrCoulomb, c: usize, other: f64, to: f64, n: usize) -> (f64, History) {
        let mut h = History::default();
        let mut work = 0.0;
        let mut f_old = 0.0;
        let mut x_old = 0.0;
        for i in 1..=n {
            let x = to * i as f64 / n as f64;
            let mut rel = [other, other, 0.0];
            rel[c] = x;
            let (r, nh) = law.respond(&h, rel);
            work += 0.5 * (r.force[c] + f_old) * (x - x_old);
            f_old = r.force[c];
            x_old = x;
            h = nh;
        }
        (work, h)
    }

    #[test]
    fn eqs_6_7_9_numbers() {
        let l = table1_pair();
        // E' = 26.8/(1-0.0625) GPa = 28.587 GPa; k_n = E' h t / L = E' t for touching equal discs
        assert_relative_eq!(l.kn, 26_800.0 / 0.9375 * 150.0, max_relative = 1e-12);
        assert_relative_eq!(l.ks / l.kn, 0.375, max_relative = 1e-12);
        assert_relative_eq!(l.tension.s0, 2.0 * 5.5 * 2.0 * 150.0, max_relative = 1e-12);
        assert_relative_eq!(l.shear.s0, 2.0 * 70.0 * 2.0 * 150.0, max_relative = 1e-12);
        assert_relative_eq!(l.tension.g, 0.016 * 4.0 * 150.0, max_relative = 1e-12);
    }

    #[test]
    fn monotonic_opening_does_elastic_plus_fracture_work() {
        let l = table1_pair();
        let to = l.un() + l.tension.wc() * 1.2;
        let (work, h) = work_along(&l, 0, 0.0, to, 200_000);
        let expected = 0.5 * l.tension.s0 * l.un() + l.tension.g;
        assert_relative_eq!(work, expected, max_relative = 1e-6);
        assert_eq!(h.damage, 1.0);
        // all of it is dissipated: the broken contact stores nothing
        assert_relative_eq!(h.dissipated(), work, max_relative = 1e-6);
    }

    #[test]
    fn shear_at_zero_normal_force_dissipates_mode_two_energy() {
        let l = table1_pair();
        let to = l.us() + l.shear.wc() * 1.1;
        let (work, h) = work_along(&l, 1, 0.0, to, 200_000);
        let expected = 0.5 * l.shear.s0 * l.us() + l.shear.g;
        assert_relative_eq!(work, expected, max_relative = 1e-6);
        assert_relative_eq!(h.dissipated(), work, max_relative = 1e-6);
    }

    #[test]
    fn unloading_follows_the_secant_to_the_origin_and_damage_never_decreases() {
        let l = table1_pair();
        let peak = l.un() + 0.5 * l.tension.w1();
        let (_, h) = l.respond(&History::default(), [peak, 0.0, 0.0]);
        let d = h.damage;
        assert!(d > 0.0 && d < 1.0);
        for f in [0.75, 0.5, 0.25, 0.0] {
            let (r, h2) = l.respond(&h, [f * peak, 0.0, 0.0]);
            assert_relative_eq!(
                r.force[0],
                (1.0 - d) * l.kn * f * peak,
                max_relative = 1e-12
            );
            assert_eq!(h2.damage, d, "damage unchanged on unloading");
            assert!(!r.status.damaging);
        }
        // closing: full stiffness in compression
        let (r, h3) = l.respond(&h, [-1e-4, 0.0, 0.0]);
        assert_relative_eq!(r.force[0], -l.kn * 1e-4, max_relative = 1e-12);
        assert!(h3.damage >= d);
    }

    #[test]
    fn shear_damage_starts_at_cohesion_plus_friction() {
        let l = table1_pair();
        let dn = -0.5 * l.un(); // compression
        let n = l.kn * 0.5 * l.un();
        let onset = (l.shear.s0 + l.mu * n) / l.ks;
        let (r, h) = l.respond(&History::default(), [dn, onset * (1.0 - 1e-9), 0.0]);
        assert_eq!(h.damage, 0.0);
        assert_relative_eq!(r.force[1], l.shear.s0 + l.mu * n, max_relative = 1e-6);
        let (_, h) = l.respond(&History::default(), [dn, onset * (1.0 + 1e-6), 0.0]);
        assert!(h.damage > 0.0);
    }

    #[test]
    fn fully_damaged_contact_slides_at_mu_n_both_ways() {
        let l = table1_pair();
        let dn = -0.5 * l.un();
        let n = l.kn * 0.5 * l.un();
        let far = l.us() * 3.0 + l.shear.wc() * 2.0;
        let (_, h) = l.respond(&History::default(), [dn, far, 0.0]);
        assert_eq!(h.damage, 1.0);
        let (r, h) = l.respond(&h, [dn, far * 1.5, 0.0]);
        assert_relative_eq!(r.force[1], l.mu * n, max_relative = 1e-12);
        let (r, _) = l.respond(&h, [dn, -far, 0.0]);
        assert_relative_eq!(r.force[1], -l.mu * n, max_relative = 1e-12);
    }

    #[test]
    fn friction_work_is_mu_n_times_slip_once_broken() {
        let l = table1_pair();
        let dn = -0.5 * l.un();
        let n = l.kn * 0.5 * l.un();
        let far = l.us() * 3.0 + l.shear.wc() * 2.0;
        let (_, h) = l.respond(&History::default(), [dn, far, 0.0]);
        let before = h.dissipated_friction;
        let (_, h2) = l.respond(&h, [dn, far + 0.01, 0.0]);
        assert_relative_eq!(
            h2.dissipated_friction - before,
            l.mu * n * 0.01,
            max_relative = 1e-9
        );
    }
}

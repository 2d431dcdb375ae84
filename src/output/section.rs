//! `section.csv` (our addition): what carries the bending moment across the main crack of a
//! three-point beam — the free body of every body left of a vertical cut through the crack, at
//! the run's maximum load (`state = peak`, the cut through the crack of that state) and at its
//! end (`end`).
//!
//! The cut is the vertical line `x = x_cut` through the contact point of the most opened bond
//! (committed `max(0, δ_n) · D`) within one beam depth of the loading plate; the *left part* is
//! every body whose reference centre lies at `x < x_cut`. An interaction whose two bodies lie on
//! either side crosses the cut; its action on the body of the left part is `−Bᵀ F` (the
//! generalized force `Bᵀ F` is what holds the body against the interaction, Eqs. 3, 10, 16), a
//! force `[Fx, Fy]` and a moment at the body's centre. Moments are taken about the point
//! `(x_cut, y_top)` on the loaded face, so a group's moment is its force times its lever arm to
//! the top fibre. Equilibrium of the left part: the crossing actions balance the external ones
//! (the support reaction and the applied load on the left part), to the step's residual:
//!
//! `Σ_crossing M_i = M_section = −Σ_left (M_ext)`,
//!
//! where a fixed DOF's reaction is the sum of the forces its body's interactions ask for and a
//! free DOF's external force is `λ f̂ + f_dead`. Rows of `section.csv`, one per group of crossing
//! interactions (kind and sign of the normal force: `tension` > 0, `compression` < 0, `unloaded`
//! = 0, e.g. broken bonds), then `interactions` (their sum) and `section` (the external side):
//!
//! `state,step,x_cut_mm,y_top_mm,group,interactions,fx_n,fy_n,moment_n_mm,share`
//!
//! `share` = moment / `M_section`; the `interactions` row's share is the closure (1 at
//! equilibrium). Geometry is the reference configuration of the small-displacement kinematics.

use super::vtk::crack_opening;
use crate::interaction::particle_particle::DiscPair;
use crate::interaction::{Interaction, Kind};
use crate::model::{BodyKind, Model, FIXED};
use std::io::Write;
use std::path::Path;

/// The header of `section.csv`.
pub const HEADER: &str =
    "state,step,x_cut_mm,y_top_mm,group,interactions,fx_n,fy_n,moment_n_mm,share";

/// Sign of the normal force of a crossing interaction.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum Sign {
    Tension,
    Compression,
    Unloaded,
}

impl Sign {
    fn of(normal: f64) -> Sign {
        if normal > 0.0 {
            Sign::Tension
        } else if normal < 0.0 {
            Sign::Compression
        } else {
            Sign::Unloaded
        }
    }

    /// Lower-case name used in `section.csv`.
    pub fn name(&self) -> &'static str {
        match self {
            Sign::Tension => "tension",
            Sign::Compression => "compression",
            Sign::Unloaded => "unloaded",
        }
    }
}

/// The crossing interactions of one kind and sign, summed: their actions on the left part.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Share {
    pub kind: Kind,
    pub sign: Sign,
    pub count: usize,
    /// `[Fx, Fy]` on the left part (N).
    pub force: [f64; 2],
    /// Moment about `(x_cut, y_top)` (N·mm, counter-clockwise positive).
    pub moment: f64,
}

/// The free body left of a vertical cut.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Section {
    pub x_cut: f64,
    pub y_top: f64,
    /// Groups in the order (kind, sign) of [`Kind`] and [`Sign`].
    pub shares: Vec<Share>,
    /// External force on the left part (support reaction and applied loads), N.
    pub external_force: [f64; 2],
    /// Moment of the external actions on the left part about `(x_cut, y_top)`, N·mm.
    pub external_moment: f64,
}

impl Section {
    /// The moment the cut must carry: the external moment on the left part reversed.
    pub fn section_moment(&self) -> f64 {
        -self.external_moment
    }

    /// Sum of the crossing interactions' moments.
    pub fn interaction_moment(&self) -> f64 {
        self.shares.iter().map(|s| s.moment).sum()
    }

    /// Sum of the crossing interactions' forces.
    pub fn interaction_force(&self) -> [f64; 2] {
        self.shares.iter().fold([0.0; 2], |acc, s| {
            [acc[0] + s.force[0], acc[1] + s.force[1]]
        })
    }

    /// The group of `kind` and `sign`, if any interaction of it crosses the cut.
    pub fn share(&self, kind: Kind, sign: Sign) -> Option<&Share> {
        self.shares
            .iter()
            .find(|s| s.kind == kind && s.sign == sign)
    }
}

/// Moment about `o` of a generalized force `f = [Fx, Fy, M]` acting at the centre `x` of a body.
fn moment_about(o: [f64; 2], x: [f64; 2], f: [f64; 3]) -> f64 {
    f[2] + (x[0] - o[0]) * f[1] - (x[1] - o[1]) * f[0]
}

/// The generalized forces `Bᵀ F` of an interaction's committed forces on its bodies A and B.
fn held_forces(i: &Interaction) -> ([f64; 3], [f64; 3]) {
    let f = i.kin.forces(&i.committed.force);
    ([f[0], f[1], f[2]], [f[3], f[4], f[5]])
}

fn kind_order(k: Kind) -> u8 {
    match k {
        Kind::ParticleParticle => 0,
        Kind::BarBar => 1,
        Kind::BarParticle => 2,
        Kind::PlateTie => 3,
    }
}

/// Lower-case name of an interaction kind in `section.csv`.
pub fn kind_name(k: Kind) -> &'static str {
    match k {
        Kind::ParticleParticle => "particle_particle",
        Kind::BarBar => "bar_bar",
        Kind::BarParticle => "bar_particle",
        Kind::PlateTie => "plate_tie",
    }
}

/// Free body of the bodies left of `x = x_cut` in the committed state of `model` under the load
/// factor `lam` (N), moments about `(x_cut, y_top)`.
pub fn free_body(model: &Model, lam: f64, x_cut: f64, y_top: f64) -> Section {
    let o = [x_cut, y_top];
    let left = |b: usize| model.bodies[b].x[0] < x_cut;
    let mut shares: Vec<Share> = Vec::new();
    // the forces every body's interactions ask for (a fixed DOF's reaction)
    let mut held = vec![[0.0f64; 3]; model.bodies.len()];
    for i in &model.interactions {
        let (fa, fb) = held_forces(i);
        for (body, f) in [(i.a, fa), (i.b, fb)] {
            for k in 0..3 {
                held[body][k] += f[k];
            }
        }
        if left(i.a) == left(i.b) {
            continue;
        }
        let (body, f) = if left(i.a) { (i.a, fa) } else { (i.b, fb) };
        // (+ 0.0: an unloaded interaction acts with +0, not −0)
        let action = [0.0 - f[0], 0.0 - f[1], 0.0 - f[2]];
        let sign = Sign::of(i.committed.force[0]);
        let m = moment_about(o, model.bodies[body].x, action);
        match shares
            .iter_mut()
            .find(|s| s.kind == i.kind && s.sign == sign)
        {
            Some(s) => {
                s.count += 1;
                s.force[0] += action[0];
                s.force[1] += action[1];
                s.moment += m;
            }
            None => shares.push(Share {
                kind: i.kind,
                sign,
                count: 1,
                force: [action[0], action[1]],
                moment: m,
            }),
        }
    }
    shares.sort_by_key(|s| (kind_order(s.kind), s.sign));
    let (mut external_force, mut external_moment) = ([0.0; 2], 0.0);
    for (b, body) in model.bodies.iter().enumerate() {
        if !left(b) {
            continue;
        }
        let f: [f64; 3] = std::array::from_fn(|k| match model.dofs.eq[b][k] {
            FIXED => held[b][k],
            e => lam * model.load[e] + model.dead_load[e],
        });
        external_force[0] += f[0];
        external_force[1] += f[1];
        external_moment += moment_about(o, body.x, f);
    }
    Section {
        x_cut,
        y_top,
        shares,
        external_force,
        external_moment,
    }
}

/// The cut through the main crack of a three-point beam: the `x` of the contact point of the most
/// opened bond within one beam depth of the loading plate, with the top face `y` (the loading
/// plate's face). `None` without a loading plate; the plate's `x` when no bond there has opened.
pub fn main_crack_cut(model: &Model) -> Option<(f64, f64)> {
    let plate = model
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.kind == BodyKind::Plate)
        .find(|(b, _)| {
            model.dofs.eq[*b]
                .iter()
                .any(|&e| e != FIXED && model.load[e] != 0.0)
        })?
        .1;
    let (x_load, y_top) = (plate.x[0], plate.x[1]);
    let y_bottom = model.bodies[..model.particles]
        .iter()
        .map(|b| b.x[1] - b.size)
        .fold(f64::INFINITY, f64::min);
    let depth = y_top - y_bottom;
    let mut best: Option<(f64, f64)> = None; // (opening, x)
    for i in &model.interactions {
        if i.kind != Kind::ParticleParticle {
            continue;
        }
        let w = crack_opening(&i.committed);
        let (a, b) = (&model.bodies[i.a], &model.bodies[i.b]);
        // the contact point of Eq. 3 (the middle of the gap on the line of centres)
        let pair = DiscPair::new(a.x, a.size, b.x, b.size);
        let x = a.x[0] + pair.d_a * pair.n[0];
        if w > 0.0 && (x - x_load).abs() <= depth && best.is_none_or(|(wb, _)| w > wb) {
            best = Some((w, x));
        }
    }
    Some((best.map_or(x_load, |(_, x)| x), y_top))
}

/// The free body at the main crack ([`main_crack_cut`]) of the committed state of `model` under
/// the load factor `lam` (N); `None` when the model has no loading plate.
pub fn section_at_main_crack(model: &Model, lam: f64) -> Option<Section> {
    let (x_cut, y_top) = main_crack_cut(model)?;
    Some(free_body(model, lam, x_cut, y_top))
}

/// Write `section.csv` with the rows of each `(state, step, section)`: `peak` (the state of the
/// run's maximum load) and `end` (its last converged step).
pub fn write_section_table(path: &Path, states: &[(&str, usize, &Section)]) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "{HEADER}")?;
    for &(state, step, sec) in states {
        let (x_cut, y_top) = (sec.x_cut, sec.y_top);
        let lead = format!("{state},{step},{x_cut},{y_top}");
        let m = sec.section_moment();
        let share = |v: f64| if m != 0.0 { v / m } else { f64::NAN };
        for s in &sec.shares {
            writeln!(
                w,
                "{lead},{}_{},{},{},{},{},{}",
                kind_name(s.kind),
                s.sign.name(),
                s.count,
                s.force[0],
                s.force[1],
                s.moment,
                share(s.moment)
            )?;
        }
        let f = sec.interaction_force();
        let count: usize = sec.shares.iter().map(|s| s.count).sum();
        let mi = sec.interaction_moment();
        writeln!(
            w,
            "{lead},interactions,{count},{},{},{mi},{}",
            f[0],
            f[1],
            share(mi)
        )?;
        writeln!(
            w,
            "{lead},section,,{},{},{m},1",
            0.0 - sec.external_force[0],
            0.0 - sec.external_force[1]
        )?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_force_through_the_point_has_no_moment() {
        // a force along the line from the body's centre to the point
        let m = moment_about([3.0, 4.0], [0.0, 0.0], [3.0, 4.0, 0.0]);
        assert!(m.abs() < 1e-12);
        // an upward force to the left of the point turns clockwise
        assert_eq!(moment_about([0.0, 0.0], [-2.0, 0.0], [0.0, 1.0, 0.0]), -2.0);
        assert_eq!(moment_about([0.0, 0.0], [0.0, 0.0], [0.0, 0.0, 5.0]), 5.0);
    }
}

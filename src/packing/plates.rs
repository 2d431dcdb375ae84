//! Support and loading plates (SPEC §3.4) and the particles tied to them.
//!
//! A plate lies on its face (`y_face = 0` bottom, `= depth` top), centred at `x_centre_mm`.
//!
//! **Tie rule \[decided\].** Only particles whose centre x lies within the plate's width and
//! whose nearest edge is within one filler diameter `d_f` of the face are candidates. Of those,
//! a particle is tied if
//! 1. its centre is within `d_f` of the face (SPEC §3.4 as written), or its nearest edge is
//!    within `d_f / 2` of it (the gap rule 1 leaves a filler, extended to large grains touching
//!    the face, whose centres are farther than `d_f`: a plate would otherwise press through
//!    them); or
//! 2. it is the first particle met, moving away from the face, along one of the lines normal to
//!    the face spaced `d_f / 2` apart across the plate: the first layer, also where it stands off
//!    the face (a crystalline fill may leave a gap of up to `0.87 d_f` under the top face, where
//!    rule 1 alone would tie nothing).
//!
//! Measuring a full `d_f` from the nearest edge for every particle would also tie most of the
//! second layer of fillers, whose edges sit about `0.87 d_f` from the face.

use super::{Face, Particle, Plate, PlateSpec};
use crate::error::PackingError;

/// The plates of the spec, in spec order.
pub(crate) fn plates(specs: &[PlateSpec], depth: f64) -> Vec<Plate> {
    specs
        .iter()
        .map(|p| Plate {
            x: p.x_centre_mm,
            y_face: match p.face {
                Face::Bottom => 0.0,
                Face::Top => depth,
            },
            half_width: 0.5 * p.width_mm,
            face: p.face,
            role: p.role,
        })
        .collect()
}

/// Distance from a particle's centre to the plate's face (positive inside the specimen).
fn to_face(plate: &Plate, q: &Particle) -> f64 {
    match plate.face {
        Face::Bottom => q.y - plate.y_face,
        Face::Top => plate.y_face - q.y,
    }
}

/// Rule 1 of the module documentation.
fn close_to_face(plate: &Plate, q: &Particle, d_f: f64) -> bool {
    let t = to_face(plate, q);
    t <= d_f || t - q.r <= 0.5 * d_f
}

/// Particles tied to one plate (rules in the module documentation), increasing.
pub fn tied_particles(plate: &Plate, particles: &[Particle], d_f: f64) -> Vec<usize> {
    // Everything that may block a line normal to the face under the plate.
    let near: Vec<usize> = (0..particles.len())
        .filter(|&k| {
            let q = &particles[k];
            (q.x - plate.x).abs() <= plate.half_width + q.r && to_face(plate, q) - q.r <= d_f
        })
        .collect();
    let inside = |q: &Particle| (q.x - plate.x).abs() <= plate.half_width;
    let mut tied: Vec<usize> = near
        .iter()
        .copied()
        .filter(|&k| inside(&particles[k]) && close_to_face(plate, &particles[k], d_f))
        .collect();
    let width = 2.0 * plate.half_width;
    let lines = ((width / (0.5 * d_f)).ceil() as usize).max(1);
    let spacing = width / lines as f64;
    for l in 0..lines {
        let c = plate.x - plate.half_width + (l as f64 + 0.5) * spacing;
        // Distance from the face to where the line enters each disc it crosses.
        let first = near
            .iter()
            .copied()
            .filter(|&k| (particles[k].x - c).abs() < particles[k].r)
            .map(|k| {
                let q = &particles[k];
                let dx = q.x - c;
                (to_face(plate, q) - (q.r * q.r - dx * dx).sqrt(), k)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if let Some((_, k)) = first {
            if inside(&particles[k]) {
                tied.push(k);
            }
        }
    }
    tied.sort_unstable();
    tied.dedup();
    tied
}

/// Ties `(plate, particle)`, sorted. Errors if a plate ties nothing.
pub(crate) fn ties(
    plates: &[Plate],
    particles: &[Particle],
    filler_diameter: f64,
) -> Result<Vec<(usize, usize)>, PackingError> {
    let mut out = Vec::new();
    for (k, plate) in plates.iter().enumerate() {
        let tied = tied_particles(plate, particles, filler_diameter);
        if tied.is_empty() {
            return Err(PackingError::Impossible(format!(
                "plate {k} ({:?} face, x_centre_mm = {}, width_mm = {}) has no particle next to \
                 its face within its width; widen the plate",
                plate.face,
                plate.x,
                2.0 * plate.half_width
            )));
        }
        out.extend(tied.into_iter().map(|p| (k, p)));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::packing::{ParticleKind, PlateRole};

    fn disc(x: f64, y: f64, r: f64) -> Particle {
        Particle {
            x,
            y,
            r,
            kind: ParticleKind::Filler,
        }
    }

    #[test]
    fn first_layer_only() {
        let plate = Plate {
            x: 10.0,
            y_face: 20.0,
            half_width: 4.0,
            face: Face::Top,
            role: PlateRole::Load,
        };
        let h = 3f64.sqrt();
        // A hexagonal top layer standing 1.5 mm off the face, a second layer in its hollows,
        // and a large grain touching the face.
        let mut parts: Vec<Particle> = (0..8)
            .map(|k| disc(2.0 * k as f64 + 3.0, 17.5, 1.0))
            .collect();
        parts.extend((0..7).map(|k| disc(2.0 * k as f64 + 4.0, 17.5 - h, 1.0)));
        parts.push(disc(40.0, 15.0, 5.0));
        let tied = tied_particles(&plate, &parts, 2.0);
        // Centres within the plate: x in [6, 14] → top layer 7, 9, 11, 13 (indices 2..=5).
        assert_eq!(tied, vec![2, 3, 4, 5]);
        let grain = Plate { x: 40.0, ..plate };
        assert_eq!(tied_particles(&grain, &parts, 2.0), vec![15]);
    }
}

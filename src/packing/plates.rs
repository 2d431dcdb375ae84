//! Support and loading plates (SPEC §3.4) and the particles tied to them.
//!
//! A plate lies on its face (`y_face = 0` bottom, `= depth` top), centred at `x_centre_mm`.
//! **Tie rule [decided]:** a particle is tied to a plate if its centre's x lies within the
//! plate's width and its *nearest edge* is within one filler diameter of the face
//! (`dist(centre, face) − R ≤ d_f`). This contains SPEC §3.4's set (centres within `d_f`) and adds
//! the large grains that touch the face but whose centres are farther than `d_f` from it; a
//! plate would otherwise press through such a grain.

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

/// Whether a particle is tied to a plate (rule in the module documentation).
pub fn is_tied(plate: &Plate, q: &Particle, filler_diameter: f64) -> bool {
    let to_face = match plate.face {
        Face::Bottom => q.y - plate.y_face,
        Face::Top => plate.y_face - q.y,
    };
    (q.x - plate.x).abs() <= plate.half_width && to_face - q.r <= filler_diameter
}

/// Ties `(plate, particle)`, sorted. Errors if a plate ties nothing.
pub(crate) fn ties(
    plates: &[Plate],
    particles: &[Particle],
    filler_diameter: f64,
) -> Result<Vec<(usize, usize)>, PackingError> {
    let mut out = Vec::new();
    for (k, plate) in plates.iter().enumerate() {
        let before = out.len();
        out.extend(
            particles
                .iter()
                .enumerate()
                .filter(|(_, q)| is_tied(plate, q, filler_diameter))
                .map(|(p, _)| (k, p)),
        );
        if out.len() == before {
            return Err(PackingError::Impossible(format!(
                "plate {k} ({:?} face, x_centre_mm = {}, width_mm = {}) has no particle within \
                 one filler diameter of its face; widen the plate",
                plate.face,
                plate.x,
                2.0 * plate.half_width
            )));
        }
    }
    Ok(out)
}

//! `cracks.csv` (SPEC §8, our addition): the final crack state as a table a spreadsheet or
//! Python opens — one row per particle–particle contact with committed damage > 0, in
//! interaction order:
//!
//! `interaction,particle_a,particle_b,x_mm,y_mm,normal_x,normal_y,damage,crack_opening_mm`
//!
//! `(x_mm, y_mm)` is the midpoint of the two displaced particle centres (the position the
//! contacts' `.vtu` cells give), `normal` the contact normal from A to B, `crack_opening_mm`
//! as in the `.vtu` files (`max(0, δ_n) · D`). Undamaged contacts have no opening and are left
//! out, which keeps the table small (a few thousand rows on a broken beam against tens of
//! thousands of contacts) so that a run's crack state can be kept where its `vtk/` is not.

use super::cracks::body_displacements;
use super::vtk::crack_opening;
use crate::interaction::Kind;
use crate::model::Model;
use std::io::Write;
use std::path::Path;

/// The header of `cracks.csv`.
pub const HEADER: &str =
    "interaction,particle_a,particle_b,x_mm,y_mm,normal_x,normal_y,damage,crack_opening_mm";

/// Write `cracks.csv` of `model` in the state `u`.
pub fn write_crack_table(path: &Path, model: &Model, u: &[f64]) -> std::io::Result<()> {
    let disp = body_displacements(model, u)?;
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "{HEADER}")?;
    for (k, i) in model.interactions.iter().enumerate() {
        if i.kind != Kind::ParticleParticle || i.committed.damage <= 0.0 {
            continue;
        }
        let (a, b) = (&model.bodies[i.a], &model.bodies[i.b]);
        let (da, db) = (disp[i.a], disp[i.b]);
        let x = 0.5 * (a.x[0] + da[0] + b.x[0] + db[0]);
        let y = 0.5 * (a.x[1] + da[1] + b.x[1] + db[1]);
        let n = [i.kin.rows[0][3], i.kin.rows[0][4]];
        writeln!(
            w,
            "{k},{},{},{x},{y},{},{},{},{}",
            i.a,
            i.b,
            n[0],
            n[1],
            i.committed.damage,
            crack_opening(&i.committed)
        )?;
    }
    w.flush()
}

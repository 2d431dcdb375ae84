//! ParaView output (SPEC §8 `vtk/`): a series of VTK XML unstructured grids (ASCII) with a
//! `series.pvd` collection rewritten after every step, so that a killed run leaves a valid series.
//!
//! Per written step:
//! - `particles_{step:06}.vtu`: one `VTK_VERTEX` per body (particles, bar segments and plates, in
//!   body order) at its displaced centre, with point data `radius` (particle radius; half-length
//!   of a bar segment, half-width of a plate), `kind` (0 aggregate, 1 filler, 2 bar, 3 plate),
//!   `displacement` (3 components, z = 0), `rotation` (rad) and `axis` (3 components);
//! - `contacts_{step:06}.vtu`: the same points, one `VTK_LINE` per interaction between its two
//!   bodies' displaced centres, with cell data `kind` (0 particle–particle, 1 bar–bar,
//!   2 bar–particle, 3 plate tie), `normal_force` and `shear_force` (N, committed `force[0]`,
//!   `force[1]`), `damage` and `crack_opening` (`max(0, rel[0]) × damage`, mm).
//!
//! Both files carry field data `step` and `load_kn`. Interaction values are the committed
//! (last converged) state.

use super::cracks::body_displacements;
use crate::interaction::Kind;
use crate::law::History;
use crate::model::{BodyKind, Model};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Name of the collection file.
pub const PVD_NAME: &str = "series.pvd";

/// Values per line of an ASCII data array.
const PER_LINE: usize = 9;

/// A series of ParaView files in one directory.
#[derive(Debug, Clone)]
pub struct VtkSeries {
    dir: PathBuf,
    /// Steps written, in order, with their loads.
    entries: Vec<(usize, f64)>,
}

impl VtkSeries {
    /// A new, empty series in `dir` (created with its parents if needed).
    pub fn new(dir: &Path) -> std::io::Result<VtkSeries> {
        std::fs::create_dir_all(dir)?;
        Ok(VtkSeries {
            dir: dir.to_path_buf(),
            entries: Vec::new(),
        })
    }

    /// The series of a run continued from a checkpoint: the steps `entries` written before it.
    /// The frames of other steps in `dir` (written by the run after its checkpoint) are removed
    /// and `series.pvd` is rewritten, so the folder holds the series of the checkpoint's state.
    pub fn continue_from(dir: &Path, entries: &[(usize, f64)]) -> std::io::Result<VtkSeries> {
        std::fs::create_dir_all(dir)?;
        let kept: Vec<String> = entries
            .iter()
            .flat_map(|&(step, _)| [particles_file_name(step), contacts_file_name(step)])
            .collect();
        for e in std::fs::read_dir(dir)? {
            let name = e?.file_name().to_string_lossy().into_owned();
            let frame = (name.starts_with("particles_") || name.starts_with("contacts_"))
                && name.ends_with(".vtu");
            if frame && !kept.contains(&name) {
                std::fs::remove_file(dir.join(&name))?;
            }
        }
        let series = VtkSeries {
            dir: dir.to_path_buf(),
            entries: entries.to_vec(),
        };
        series.write_pvd()?;
        Ok(series)
    }

    /// Directory of the series.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Write the two files of `step` for the displacement `u` (over the equations), then
    /// rewrite `series.pvd`. Writing a step again replaces its files and its entry.
    pub fn write(
        &mut self,
        step: usize,
        load_kn: f64,
        model: &Model,
        u: &[f64],
    ) -> std::io::Result<()> {
        let disp = body_displacements(model, u)?;
        write_with(&self.dir.join(particles_file_name(step)), |w| {
            write_particles_vtu(w, model, &disp, step, load_kn)
        })?;
        write_with(&self.dir.join(contacts_file_name(step)), |w| {
            write_contacts_vtu(w, model, &disp, step, load_kn)
        })?;
        match self.entries.iter_mut().find(|e| e.0 == step) {
            Some(e) => e.1 = load_kn,
            None => self.entries.push((step, load_kn)),
        }
        self.write_pvd()
    }

    /// Number of distinct steps written.
    pub fn written(&self) -> usize {
        self.entries.len()
    }

    /// Steps written, in order, with their loads (kN).
    pub fn entries(&self) -> &[(usize, f64)] {
        &self.entries
    }

    /// Rewrite the collection through a temporary file and a rename (atomic on one file system).
    fn write_pvd(&self) -> std::io::Result<()> {
        let tmp = self.dir.join(format!("{PVD_NAME}.tmp"));
        write_with(&tmp, |w| write_pvd(w, &self.entries))?;
        std::fs::rename(&tmp, self.dir.join(PVD_NAME))
    }
}

/// File name of the particles of a step.
pub fn particles_file_name(step: usize) -> String {
    format!("particles_{step:06}.vtu")
}

/// File name of the contacts of a step.
pub fn contacts_file_name(step: usize) -> String {
    format!("contacts_{step:06}.vtu")
}

/// Code of a body kind in the `kind` point data.
pub fn body_kind_code(kind: BodyKind) -> i32 {
    match kind {
        BodyKind::Aggregate => 0,
        BodyKind::Filler => 1,
        BodyKind::BarSegment => 2,
        BodyKind::Plate => 3,
    }
}

/// Code of an interaction kind in the `kind` cell data.
pub fn interaction_kind_code(kind: Kind) -> i32 {
    match kind {
        Kind::ParticleParticle => 0,
        Kind::BarBar => 1,
        Kind::BarParticle => 2,
        Kind::PlateTie => 3,
    }
}

/// Crack opening of a contact state: `max(0, normal opening) × damage` (mm).
pub fn crack_opening(h: &History) -> f64 {
    h.rel[0].max(0.0) * h.damage
}

/// A number in ASCII VTK: shortest round-trip form, exponent notation for very small or large
/// magnitudes; non-finite values (which VTK readers reject) are written as 0.
pub fn number(v: f64) -> String {
    if !v.is_finite() {
        return "0".into();
    }
    let a = v.abs();
    if a == 0.0 || (1e-4..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Create `path` and fill it through a buffered writer.
fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let mut w = BufWriter::new(File::create(path)?);
    fill(&mut w)?;
    w.flush()
}

/// One `DataArray` element with its values, `PER_LINE` to a line.
fn data_array<W: Write, T: std::fmt::Display>(
    w: &mut W,
    ty: &str,
    name: &str,
    components: usize,
    values: impl IntoIterator<Item = T>,
) -> std::io::Result<()> {
    writeln!(
        w,
        "<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">"
    )?;
    let mut k = 0;
    for v in values {
        if k > 0 {
            w.write_all(if k % PER_LINE == 0 { b"\n" } else { b" " })?;
        }
        write!(w, "{v}")?;
        k += 1;
    }
    if k > 0 {
        w.write_all(b"\n")?;
    }
    writeln!(w, "</DataArray>")
}

/// Floating-point data array (`Float64`).
fn float_array<W: Write>(
    w: &mut W,
    name: &str,
    components: usize,
    values: impl IntoIterator<Item = f64>,
) -> std::io::Result<()> {
    data_array(
        w,
        "Float64",
        name,
        components,
        values.into_iter().map(number),
    )
}

/// XML header, opening of the grid with its field data, and the piece.
fn open_grid<W: Write>(
    w: &mut W,
    points: usize,
    cells: usize,
    step: usize,
    load_kn: f64,
) -> std::io::Result<()> {
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    )?;
    writeln!(w, "<UnstructuredGrid>")?;
    writeln!(w, "<FieldData>")?;
    writeln!(w, "<DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" format=\"ascii\">{step}</DataArray>")?;
    writeln!(
        w,
        "<DataArray type=\"Float64\" Name=\"load_kn\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>",
        number(load_kn)
    )?;
    writeln!(w, "</FieldData>")?;
    writeln!(
        w,
        "<Piece NumberOfPoints=\"{points}\" NumberOfCells=\"{cells}\">"
    )
}

/// Points at the displaced body centres (z = 0).
fn write_points<W: Write>(w: &mut W, model: &Model, disp: &[[f64; 3]]) -> std::io::Result<()> {
    writeln!(w, "<Points>")?;
    float_array(
        w,
        "Points",
        3,
        model
            .bodies
            .iter()
            .zip(disp)
            .flat_map(|(b, d)| [b.x[0] + d[0], b.x[1] + d[1], 0.0]),
    )?;
    writeln!(w, "</Points>")
}

/// Cells from their connectivity, with the given `VTK` cell type and points per cell.
fn write_cells<W: Write>(
    w: &mut W,
    connectivity: &[usize],
    per_cell: usize,
    vtk_type: u8,
) -> std::io::Result<()> {
    let n = connectivity.len() / per_cell;
    writeln!(w, "<Cells>")?;
    data_array(w, "Int64", "connectivity", 1, connectivity.iter())?;
    data_array(w, "Int64", "offsets", 1, (1..=n).map(|k| k * per_cell))?;
    data_array(w, "UInt8", "types", 1, std::iter::repeat_n(vtk_type, n))?;
    writeln!(w, "</Cells>")
}

/// Closing of the piece, grid and file.
fn close_grid<W: Write>(w: &mut W) -> std::io::Result<()> {
    writeln!(w, "</Piece>")?;
    writeln!(w, "</UnstructuredGrid>")?;
    writeln!(w, "</VTKFile>")
}

/// The particles file of one step (`disp`: displacement of every body).
pub fn write_particles_vtu<W: Write>(
    w: &mut W,
    model: &Model,
    disp: &[[f64; 3]],
    step: usize,
    load_kn: f64,
) -> std::io::Result<()> {
    let n = model.bodies.len();
    open_grid(w, n, n, step, load_kn)?;
    writeln!(w, "<PointData Scalars=\"radius\" Vectors=\"displacement\">")?;
    float_array(w, "radius", 1, model.bodies.iter().map(|b| b.size))?;
    data_array(
        w,
        "Int32",
        "kind",
        1,
        model.bodies.iter().map(|b| body_kind_code(b.kind)),
    )?;
    float_array(
        w,
        "displacement",
        3,
        disp.iter().flat_map(|d| [d[0], d[1], 0.0]),
    )?;
    float_array(w, "rotation", 1, disp.iter().map(|d| d[2]))?;
    float_array(
        w,
        "axis",
        3,
        model
            .bodies
            .iter()
            .flat_map(|b| [b.axis[0], b.axis[1], 0.0]),
    )?;
    writeln!(w, "</PointData>")?;
    write_points(w, model, disp)?;
    let conn: Vec<usize> = (0..n).collect();
    write_cells(w, &conn, 1, 1)?;
    close_grid(w)
}

/// The contacts file of one step: one line per interaction, committed state.
pub fn write_contacts_vtu<W: Write>(
    w: &mut W,
    model: &Model,
    disp: &[[f64; 3]],
    step: usize,
    load_kn: f64,
) -> std::io::Result<()> {
    let inter = &model.interactions;
    open_grid(w, model.bodies.len(), inter.len(), step, load_kn)?;
    write_points(w, model, disp)?;
    let conn: Vec<usize> = inter.iter().flat_map(|i| [i.a, i.b]).collect();
    write_cells(w, &conn, 2, 3)?;
    writeln!(w, "<CellData Scalars=\"damage\">")?;
    data_array(
        w,
        "Int32",
        "kind",
        1,
        inter.iter().map(|i| interaction_kind_code(i.kind)),
    )?;
    float_array(
        w,
        "normal_force",
        1,
        inter.iter().map(|i| i.committed.force[0]),
    )?;
    float_array(
        w,
        "shear_force",
        1,
        inter.iter().map(|i| i.committed.force[1]),
    )?;
    float_array(w, "damage", 1, inter.iter().map(|i| i.committed.damage))?;
    float_array(
        w,
        "crack_opening",
        1,
        inter.iter().map(|i| crack_opening(&i.committed)),
    )?;
    writeln!(w, "</CellData>")?;
    close_grid(w)
}

/// The collection: for every step, the particles (part 0) and contacts (part 1) files.
pub fn write_pvd<W: Write>(w: &mut W, entries: &[(usize, f64)]) -> std::io::Result<()> {
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"
    )?;
    writeln!(w, "<Collection>")?;
    for &(step, load) in entries {
        writeln!(w, "<!-- step {step}: load {} kN -->", number(load))?;
        writeln!(
            w,
            "<DataSet timestep=\"{step}\" group=\"particles\" part=\"0\" file=\"{}\"/>",
            particles_file_name(step)
        )?;
        writeln!(
            w,
            "<DataSet timestep=\"{step}\" group=\"contacts\" part=\"1\" file=\"{}\"/>",
            contacts_file_name(step)
        )?;
    }
    writeln!(w, "</Collection>")?;
    writeln!(w, "</VTKFile>")
}

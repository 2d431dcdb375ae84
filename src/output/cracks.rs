//! `cracks.svg` (SPEC §8): the assembly to scale on its magnified deformed shape, with every
//! damaged particle contact drawn as a short crack mark coloured by its damage.
//!
//! Title, caption and legend are laid out in pixels. The specimen is drawn inside the group
//! `id="specimen"`, whose user units are model millimetres with y negated (`(x, y)` is drawn at
//! `(x, −y)`), so the picture is to scale with y up and coordinates can be read back. Its
//! subgroups are `particles` (with `aggregates` and `fillers`: one circle per particle),
//! `plates`, `bars` and `cracks` (one line per damaged contact, in one subgroup per damage
//! class). Coordinates are rounded to 0.01 mm and elements share their style through groups,
//! which keeps a 15,000-particle picture well under a megabyte.

use super::svg::{self, Anchor, Svg};
use crate::interaction::Kind;
use crate::model::{Body, BodyKind, Model};
use std::path::Path;

/// Fill of aggregates, fillers; outline of particles.
const AGGREGATE_FILL: &str = "#c2c2c2";
const FILLER_FILL: &str = "#ebebeb";
const PARTICLE_STROKE: &str = "#8e8e8e";
/// Bar segments and plates.
const BAR_COLOUR: &str = "#27476e";
const PLATE_FILL: &str = "#5a5a5a";
/// Fully broken contacts (damage ≥ [`BROKEN`]).
const BROKEN_COLOUR: &str = "#6b0000";
/// Damage from which a contact counts as fully broken.
pub const BROKEN: f64 = 0.999;
/// Number of colour classes of the damage scale below [`BROKEN`].
pub const DAMAGE_BINS: usize = 10;
/// Largest displacement drawn, as a fraction of the specimen length.
pub const TARGET_FRACTION: f64 = 0.02;
/// Width of the picture in pixels (for its larger dimension).
const PICTURE_PX: f64 = 1600.0;

/// Displacement `[ux, uy, θ]` of every body from the vector over the equations.
///
/// Fails with `InvalidInput` when `u` is shorter than the model's number of equations.
pub fn body_displacements(model: &Model, u: &[f64]) -> std::io::Result<Vec<[f64; 3]>> {
    if u.len() < model.n_eq() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!(
                "displacement vector has {} entries, the model has {} equations",
                u.len(),
                model.n_eq()
            ),
        ));
    }
    Ok((0..model.bodies.len())
        .map(|b| model.body_displacement(b, u))
        .collect())
}

/// Displacement of the material point at offset `r` from a rigid body's centre (small rotation).
pub fn point_displacement(d: [f64; 3], r: [f64; 2]) -> [f64; 2] {
    [d[0] - d[2] * r[1], d[1] + d[2] * r[0]]
}

/// Undeformed bounding box `[xmin, ymin, xmax, ymax]` of the particles (of every body centre if
/// there are none).
pub fn specimen_box(model: &Model) -> [f64; 4] {
    let mut bb = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    let parts = &model.bodies[..model.particles.min(model.bodies.len())];
    let grow = |bb: &mut [f64; 4], x: [f64; 2], r: f64| {
        bb[0] = bb[0].min(x[0] - r);
        bb[1] = bb[1].min(x[1] - r);
        bb[2] = bb[2].max(x[0] + r);
        bb[3] = bb[3].max(x[1] + r);
    };
    if parts.is_empty() {
        model.bodies.iter().for_each(|b| grow(&mut bb, b.x, 0.0));
    } else {
        parts.iter().for_each(|b| grow(&mut bb, b.x, b.size));
    }
    if !bb[0].is_finite() {
        return [0.0, 0.0, 1.0, 1.0];
    }
    bb
}

/// Magnification of the displacements: the largest body translation is drawn as
/// [`TARGET_FRACTION`] of the specimen length (its larger dimension), rounded to two
/// significant digits; 1 when nothing moved.
pub fn magnification(model: &Model, disp: &[[f64; 3]]) -> f64 {
    let bb = specimen_box(model);
    let length = (bb[2] - bb[0]).max(bb[3] - bb[1]);
    let umax = max_translation(disp);
    if umax <= 0.0 || !umax.is_finite() || length <= 0.0 {
        return 1.0;
    }
    let raw = TARGET_FRACTION * length / umax;
    let mag = 10f64.powi(raw.log10().floor() as i32 - 1);
    (raw / mag).round() * mag
}

/// Largest body translation `|(ux, uy)|`.
pub fn max_translation(disp: &[[f64; 3]]) -> f64 {
    disp.iter().map(|d| d[0].hypot(d[1])).fold(0.0, f64::max)
}

/// Contact point of two discs: on the line of centres at `d_A = R_A + g/2` from A's centre, with
/// the gap `g = L − R_A − R_B`; `n` is the unit normal from A to B.
pub fn contact_point(a: &Body, b: &Body, n: [f64; 2]) -> [f64; 2] {
    let l = (b.x[0] - a.x[0]).hypot(b.x[1] - a.x[1]);
    let d_a = a.size + 0.5 * (l - a.size - b.size);
    [a.x[0] + d_a * n[0], a.x[1] + d_a * n[1]]
}

/// A crack mark of one damaged particle contact (undeformed geometry).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackMark {
    /// Index of the interaction.
    pub interaction: usize,
    /// Contact point (mm).
    pub centre: [f64; 2],
    /// Unit direction of the mark (perpendicular to the contact normal).
    pub dir: [f64; 2],
    /// Half its length: the smaller radius of the two particles (mm).
    pub half_length: f64,
    /// Committed damage.
    pub damage: f64,
}

/// Crack marks of every particle contact with committed damage > 0, in interaction order.
pub fn crack_marks(model: &Model) -> Vec<CrackMark> {
    model
        .interactions
        .iter()
        .enumerate()
        .filter(|(_, i)| i.kind == Kind::ParticleParticle && i.committed.damage > 0.0)
        .map(|(k, i)| {
            let (a, b) = (&model.bodies[i.a], &model.bodies[i.b]);
            let n = [i.kin.rows[0][3], i.kin.rows[0][4]];
            CrackMark {
                interaction: k,
                centre: contact_point(a, b, n),
                dir: [-n[1], n[0]],
                half_length: a.size.min(b.size),
                damage: i.committed.damage,
            }
        })
        .collect()
}

/// Colour class of a damage value: `0..DAMAGE_BINS` below [`BROKEN`], `DAMAGE_BINS` when broken.
pub fn damage_class(d: f64) -> usize {
    if d >= BROKEN {
        DAMAGE_BINS
    } else {
        ((d * DAMAGE_BINS as f64).floor() as usize).min(DAMAGE_BINS - 1)
    }
}

/// Colour of a damage class: yellow → red over the classes, dark red when broken.
pub fn class_colour(c: usize) -> String {
    if c >= DAMAGE_BINS {
        return BROKEN_COLOUR.to_string();
    }
    let t = (c as f64 + 0.5) / DAMAGE_BINS as f64;
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        lerp(245.0, 215.0),
        lerp(205.0, 0.0),
        0
    )
}

/// Write the crack picture (see [`cracks_svg`]).
pub fn write_cracks_svg(path: &Path, model: &Model, u: &[f64], title: &str) -> std::io::Result<()> {
    let text = cracks_svg(model, u, title)?;
    svg::write_file(path, &text)
}

/// Drawing scales shared by the parts of the specimen drawing (all in mm).
#[derive(Debug, Clone, Copy)]
struct Scales {
    /// Magnification of the displacements.
    factor: f64,
    /// Millimetres per output pixel.
    mm_per_px: f64,
    /// Mean particle radius.
    radius: f64,
    /// Drawn plate thickness.
    plate: f64,
    /// y of the specimen centre (plates below it extend downwards).
    y_mid: f64,
}

/// Heights (pixels) of the title block above the drawing and of the legend below it.
const HEADER_PX: f64 = 64.0;
const LEGEND_PX: f64 = 84.0;
/// Smallest canvas width (pixels), so that the caption and the legend fit.
const MIN_WIDTH_PX: f64 = 980.0;

/// The crack picture of the model at displacement `u` (vector over the equations).
///
/// Titles and legend are in pixels; the specimen is drawn in a group `id="specimen"` whose
/// user units are millimetres with y negated.
pub fn cracks_svg(model: &Model, u: &[f64], title: &str) -> std::io::Result<String> {
    let disp = body_displacements(model, u)?;
    let factor = magnification(model, &disp);
    let bb = specimen_box(model);
    let (w0, h0) = (bb[2] - bb[0], bb[3] - bb[1]);
    let size = w0.max(h0).max(1e-9);
    let radius = if model.particles > 0 {
        model.mean_radius
    } else {
        0.01 * size
    };
    let mut sc = Scales {
        factor,
        mm_per_px: 1.0,
        radius,
        plate: (1.2 * radius).max(0.03 * h0),
        y_mid: 0.5 * (bb[1] + bb[3]),
    };
    let dbb = deformed_box(model, &disp, &sc);
    let margin = 0.02 * size;
    let (dw, dh) = (
        dbb[2] - dbb[0] + 2.0 * margin,
        dbb[3] - dbb[1] + 2.0 * margin,
    );
    // px per mm: the larger dimension of the drawing spans PICTURE_PX (a tall one 2/3 of it)
    let k = if dw >= dh {
        PICTURE_PX / dw
    } else {
        PICTURE_PX / 1.5 / dh
    };
    sc.mm_per_px = 1.0 / k;
    let width = (dw * k).max(MIN_WIDTH_PX);
    let height = HEADER_PX + dh * k + LEGEND_PX;
    let mut doc = Svg::new(width, height, [0.0, 0.0, width, height]);

    let marks = crack_marks(model);
    let broken = marks.iter().filter(|m| m.damage >= BROKEN).count();
    doc.text(
        [0.5 * width, 26.0],
        20.0,
        Anchor::Middle,
        title,
        "font-weight=\"bold\"",
    );
    let caption = format!(
        "deformed shape, displacements ×{} (max |u| = {} mm); {} damaged contacts, {} broken",
        svg::sig(factor, 2),
        svg::sig(max_translation(&disp), 3),
        marks.len(),
        broken,
    );
    doc.text(
        [0.5 * width, 48.0],
        14.0,
        Anchor::Middle,
        &caption,
        "fill=\"#333\"",
    );

    // (x, −y) in mm → pixels: left edge of the drawing centred, top edge under the header
    let ox = 0.5 * (width - dw * k) - k * (dbb[0] - margin);
    let oy = HEADER_PX + k * (dbb[3] + margin);
    doc.open_group(&format!(
        "id=\"specimen\" transform=\"translate({} {}) scale({})\"",
        svg::fixed(ox, 3),
        svg::fixed(oy, 3),
        svg::fixed(k, 6)
    ));
    draw_particles(&mut doc, model, &disp, &sc);
    draw_plates(&mut doc, model, &disp, &sc);
    draw_bars(&mut doc, model, &disp, &sc);
    draw_cracks(&mut doc, model, &marks, &disp, &sc);
    doc.close_group();
    draw_legend(&mut doc, [0.5 * width - 310.0, HEADER_PX + dh * k + 30.0]);
    Ok(doc.finish())
}

/// Drawn (magnified) position of the material point at offset `r` from body `b`'s centre.
fn drawn(model: &Model, disp: &[[f64; 3]], b: usize, r: [f64; 2], factor: f64) -> [f64; 2] {
    let x = model.bodies[b].x;
    let d = point_displacement(disp[b], r);
    [x[0] + r[0] + factor * d[0], x[1] + r[1] + factor * d[1]]
}

/// Model coordinates to SVG user units (y negated).
fn flip(p: [f64; 2]) -> [f64; 2] {
    [p[0], -p[1]]
}

/// Corners of a plate: the face segment and the outer side (away from the specimen).
fn plate_offsets(b: &Body, sc: &Scales) -> [[f64; 2]; 4] {
    let out = if b.x[1] < sc.y_mid {
        -sc.plate
    } else {
        sc.plate
    };
    let (ax, h) = (b.axis, b.size);
    let nrm = [-ax[1], ax[0]];
    [
        [-h * ax[0], -h * ax[1]],
        [h * ax[0], h * ax[1]],
        [h * ax[0] + out * nrm[0], h * ax[1] + out * nrm[1]],
        [-h * ax[0] + out * nrm[0], -h * ax[1] + out * nrm[1]],
    ]
}

/// Bounding box `[xmin, ymin, xmax, ymax]` of everything drawn, on the magnified deformed shape.
fn deformed_box(model: &Model, disp: &[[f64; 3]], sc: &Scales) -> [f64; 4] {
    let mut bb = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut grow = |p: [f64; 2], r: f64| {
        bb[0] = bb[0].min(p[0] - r);
        bb[1] = bb[1].min(p[1] - r);
        bb[2] = bb[2].max(p[0] + r);
        bb[3] = bb[3].max(p[1] + r);
    };
    for (k, b) in model.bodies.iter().enumerate() {
        match b.kind {
            BodyKind::Aggregate | BodyKind::Filler => {
                grow(drawn(model, disp, k, [0.0, 0.0], sc.factor), b.size)
            }
            BodyKind::BarSegment => {
                for s in [-1.0, 1.0] {
                    let r = [s * b.size * b.axis[0], s * b.size * b.axis[1]];
                    grow(drawn(model, disp, k, r, sc.factor), 0.5 * sc.radius);
                }
            }
            BodyKind::Plate => {
                for r in plate_offsets(b, sc) {
                    grow(drawn(model, disp, k, r, sc.factor), 0.0);
                }
            }
        }
    }
    if !bb[0].is_finite() {
        return [0.0, 0.0, 1.0, 1.0];
    }
    bb
}

/// Aggregates and fillers as circles at their magnified displaced centres.
fn draw_particles(doc: &mut Svg, model: &Model, disp: &[[f64; 3]], sc: &Scales) {
    let stroke = (0.06 * sc.radius).max(0.3 * sc.mm_per_px);
    doc.open_group(&format!(
        "id=\"particles\" stroke=\"{PARTICLE_STROKE}\" stroke-width=\"{}\"",
        svg::fixed(stroke, 3)
    ));
    for (kind, id, fill) in [
        (BodyKind::Aggregate, "aggregates", AGGREGATE_FILL),
        (BodyKind::Filler, "fillers", FILLER_FILL),
    ] {
        doc.open_group(&format!("id=\"{id}\" fill=\"{fill}\""));
        for (k, b) in model
            .bodies
            .iter()
            .enumerate()
            .filter(|(_, b)| b.kind == kind)
        {
            doc.circle(
                flip(drawn(model, disp, k, [0.0, 0.0], sc.factor)),
                b.size,
                "",
            );
        }
        doc.close_group();
    }
    doc.close_group();
}

/// Plates as (possibly rotated) rectangles on their faces.
fn draw_plates(doc: &mut Svg, model: &Model, disp: &[[f64; 3]], sc: &Scales) {
    doc.open_group(&format!(
        "id=\"plates\" fill=\"{PLATE_FILL}\" stroke=\"black\" stroke-width=\"{}\"",
        svg::fixed(0.6 * sc.mm_per_px, 3)
    ));
    for (k, b) in model
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.kind == BodyKind::Plate)
    {
        let pts: Vec<[f64; 2]> = plate_offsets(b, sc)
            .iter()
            .map(|&r| flip(drawn(model, disp, k, r, sc.factor)))
            .collect();
        doc.polygon(&pts, "");
    }
    doc.close_group();
}

/// Bar segments as thick lines between their displaced ends.
fn draw_bars(doc: &mut Svg, model: &Model, disp: &[[f64; 3]], sc: &Scales) {
    let width = (0.9 * sc.radius).max(2.0 * sc.mm_per_px);
    doc.open_group(&format!(
        "id=\"bars\" stroke=\"{BAR_COLOUR}\" stroke-width=\"{}\" stroke-linecap=\"round\"",
        svg::fixed(width, 3)
    ));
    for (k, b) in model
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.kind == BodyKind::BarSegment)
    {
        let r = [b.size * b.axis[0], b.size * b.axis[1]];
        let p = drawn(model, disp, k, [-r[0], -r[1]], sc.factor);
        let q = drawn(model, disp, k, r, sc.factor);
        doc.line(flip(p), flip(q), "");
    }
    doc.close_group();
}

/// Crack marks grouped by damage class (heavier damage drawn on top). Each mark moves with the
/// mean of the two particles' (magnified) displacements at the contact point.
fn draw_cracks(doc: &mut Svg, model: &Model, marks: &[CrackMark], disp: &[[f64; 3]], sc: &Scales) {
    let width = (0.35 * sc.radius).max(1.2 * sc.mm_per_px);
    doc.open_group(&format!(
        "id=\"cracks\" stroke-width=\"{}\" stroke-linecap=\"butt\"",
        svg::fixed(width, 3)
    ));
    for class in 0..=DAMAGE_BINS {
        let in_class: Vec<&CrackMark> = marks
            .iter()
            .filter(|m| damage_class(m.damage) == class)
            .collect();
        if in_class.is_empty() {
            continue;
        }
        doc.open_group(&format!("stroke=\"{}\"", class_colour(class)));
        for m in in_class {
            let i = &model.interactions[m.interaction];
            let mut c = m.centre;
            for b in [i.a, i.b] {
                let x = model.bodies[b].x;
                let d = point_displacement(disp[b], [c[0] - x[0], c[1] - x[1]]);
                c[0] += 0.5 * sc.factor * d[0];
                c[1] += 0.5 * sc.factor * d[1];
            }
            let h = m.half_length;
            let p = [c[0] - h * m.dir[0], c[1] - h * m.dir[1]];
            let q = [c[0] + h * m.dir[0], c[1] + h * m.dir[1]];
            doc.line(flip(p), flip(q), "");
        }
        doc.close_group();
    }
    doc.close_group();
}

/// Key under the specimen (pixels): materials on the first row, the damage scale on the
/// second.
fn draw_legend(doc: &mut Svg, origin: [f64; 2]) {
    let f = 13.0;
    let [x0, y0] = origin;
    doc.open_group("id=\"legend\"");
    let outline = format!("stroke=\"{PARTICLE_STROKE}\" stroke-width=\"0.8\"");
    doc.circle(
        [x0 + 7.0, y0 - 4.5],
        6.5,
        &format!("fill=\"{AGGREGATE_FILL}\" {outline}"),
    );
    doc.text([x0 + 19.0, y0], f, Anchor::Start, "aggregate", "");
    let x = x0 + 110.0;
    doc.circle(
        [x + 7.0, y0 - 4.5],
        5.0,
        &format!("fill=\"{FILLER_FILL}\" {outline}"),
    );
    doc.text([x + 19.0, y0], f, Anchor::Start, "filler", "");
    let x = x + 85.0;
    doc.line(
        [x, y0 - 4.5],
        [x + 26.0, y0 - 4.5],
        &format!("stroke=\"{BAR_COLOUR}\" stroke-width=\"5\" stroke-linecap=\"round\""),
    );
    doc.text([x + 34.0, y0], f, Anchor::Start, "reinforcement", "");
    let x = x + 150.0;
    doc.rect(
        x,
        y0 - 10.0,
        26.0,
        10.0,
        &format!("fill=\"{PLATE_FILL}\" stroke=\"black\" stroke-width=\"0.8\""),
    );
    doc.text([x + 34.0, y0], f, Anchor::Start, "plate", "");
    let y1 = y0 + 30.0;
    doc.text([x0, y1], f, Anchor::Start, "contact damage D", "");
    let xs = x0 + 125.0;
    let cell = 30.0;
    for c in 0..DAMAGE_BINS {
        let style = format!("fill=\"{}\"", class_colour(c));
        doc.rect(xs + c as f64 * cell, y1 - 11.0, cell, 11.0, &style);
    }
    for k in 0..=DAMAGE_BINS / 2 {
        let v = 2.0 * k as f64 / DAMAGE_BINS as f64;
        let label = svg::fixed(v, 1);
        doc.text(
            [xs + 2.0 * k as f64 * cell, y1 + 15.0],
            11.5,
            Anchor::Middle,
            &label,
            "",
        );
    }
    let x = xs + DAMAGE_BINS as f64 * cell + 24.0;
    doc.rect(
        x,
        y1 - 11.0,
        cell,
        11.0,
        &format!("fill=\"{BROKEN_COLOUR}\""),
    );
    let label = format!("broken (D ≥ {BROKEN})");
    doc.text([x + cell + 8.0, y1], f, Anchor::Start, &label, "");
    doc.close_group();
}

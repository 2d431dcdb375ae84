//! packing.csv, packing.json and packing.svg writers (SPEC §8).
//!
//! `packing.csv` has one row per body: particles (`id` = particle index), bar segments
//! (`id` = segment index) and plates (`id` = plate index); `kind` tells which. Axis and
//! half-length are filled for bars and plates (a plate's axis is along its face), the radius
//! for particles only. `packing.json` is the [`PackingSummary`]. `packing.svg` draws the
//! assembly to scale with y up.

use crate::packing::{Face, Packing, PackingSpec, PackingSummary, ParticleKind, PlateRole};
use std::fmt::Write as _;
use std::io::{self, Write};
use std::path::Path;

/// Write `packing.csv` (columns `id,kind,x_mm,y_mm,radius_mm,axis_x,axis_y,half_length_mm`).
pub fn write_packing_csv(path: &Path, packing: &Packing) -> io::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record([
        "id",
        "kind",
        "x_mm",
        "y_mm",
        "radius_mm",
        "axis_x",
        "axis_y",
        "half_length_mm",
    ])?;
    for (id, p) in packing.particles.iter().enumerate() {
        let kind = match p.kind {
            ParticleKind::Aggregate => "aggregate",
            ParticleKind::Filler => "filler",
        };
        w.write_record([
            id.to_string(),
            kind.to_string(),
            p.x.to_string(),
            p.y.to_string(),
            p.r.to_string(),
            String::new(),
            String::new(),
            String::new(),
        ])?;
    }
    for (id, s) in packing.segments.iter().enumerate() {
        w.write_record([
            id.to_string(),
            "bar".to_string(),
            s.x.to_string(),
            s.y.to_string(),
            String::new(),
            s.axis_x.to_string(),
            s.axis_y.to_string(),
            s.half_length.to_string(),
        ])?;
    }
    for (id, p) in packing.plates.iter().enumerate() {
        w.write_record([
            id.to_string(),
            "plate".to_string(),
            p.x.to_string(),
            p.y_face.to_string(),
            String::new(),
            "1".to_string(),
            "0".to_string(),
            p.half_width.to_string(),
        ])?;
    }
    w.flush()
}

/// Write `packing.json`: the summary, pretty-printed.
pub fn write_packing_json(path: &Path, summary: &PackingSummary) -> io::Result<()> {
    let text = serde_json::to_string_pretty(summary).map_err(io::Error::other)?;
    std::fs::write(path, text + "\n")
}

/// Contacts are drawn only up to this many (beyond, the file would be unwieldy).
const MAX_DRAWN_CONTACTS: usize = 200_000;

/// Colours of the drawing.
const AGGREGATE: &str = "#8c6d46";
const FILLER: &str = "#d9d4c7";
const BAR: &str = "#c0392b";
const SUPPORT: &str = "#2c5aa0";
const LOAD: &str = "#1e8449";
const CONTACT: &str = "#333333";

/// The SVG text of a packing (see [`write_packing_svg`]).
pub fn packing_svg(spec: &PackingSpec, packing: &Packing) -> String {
    let (l, d) = (spec.length_mm, spec.depth_mm);
    let margin = 0.04 * l.max(d) + 2.0 * spec.filler_diameter_mm;
    let legend_h = 2.0 * legend_font(l);
    let (w, h) = (l + 2.0 * margin, d + 2.0 * margin + legend_h);
    let px_per_mm = (2000.0 / w).min(1200.0 / h);
    let fy = |y: f64| margin + d - y; // y up
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {w:.3} {h:.3}">"#,
        w * px_per_mm,
        h * px_per_mm
    );
    let _ = writeln!(
        s,
        r#"<rect x="0" y="0" width="{w:.3}" height="{h:.3}" fill="white"/>"#
    );
    // Line widths scale with the filler, so that the discs stay readable at any size.
    let line = 0.1 * spec.filler_diameter_mm;
    let _ = writeln!(
        s,
        r#"<rect x="{margin:.3}" y="{margin:.3}" width="{l:.3}" height="{d:.3}" fill="none" stroke="black" stroke-width="{line:.3}"/>"#
    );
    if let Some(n) = spec.notch.filter(|n| n.depth_mm > 0.0 && n.width_mm > 0.0) {
        let _ = writeln!(
            s,
            r#"<rect x="{:.3}" y="{:.3}" width="{:.3}" height="{:.3}" fill="black"/>"#,
            margin + 0.5 * (l - n.width_mm),
            fy(n.depth_mm),
            n.width_mm,
            n.depth_mm
        );
    }
    let _ = writeln!(
        s,
        r#"<g stroke="black" stroke-width="{:.3}">"#,
        0.03 * spec.filler_diameter_mm
    );
    for p in &packing.particles {
        let fill = match p.kind {
            ParticleKind::Aggregate => AGGREGATE,
            ParticleKind::Filler => FILLER,
        };
        let _ = writeln!(
            s,
            r#"<circle cx="{:.3}" cy="{:.3}" r="{:.3}" fill="{fill}"/>"#,
            margin + p.x,
            fy(p.y),
            p.r
        );
    }
    let _ = writeln!(s, "</g>");
    if packing.contacts.len() <= MAX_DRAWN_CONTACTS {
        // Drawn before the bars and plates, over the discs.
        let _ = writeln!(
            s,
            r#"<g stroke="{CONTACT}" stroke-width="{:.3}" stroke-opacity="0.6">"#,
            0.4 * line
        );
        for &(i, j) in &packing.contacts {
            if let (Some(a), Some(b)) = (packing.particles.get(i), packing.particles.get(j)) {
                let _ = writeln!(
                    s,
                    r#"<line x1="{:.3}" y1="{:.3}" x2="{:.3}" y2="{:.3}"/>"#,
                    margin + a.x,
                    fy(a.y),
                    margin + b.x,
                    fy(b.y)
                );
            }
        }
        let _ = writeln!(s, "</g>");
    }
    for seg in &packing.segments {
        let phi = spec.bars.get(seg.bar).map_or(line, |b| b.diameter_mm);
        let (hx, hy) = (seg.axis_x * seg.half_length, seg.axis_y * seg.half_length);
        let _ = writeln!(
            s,
            r#"<line x1="{:.3}" y1="{:.3}" x2="{:.3}" y2="{:.3}" stroke="{BAR}" stroke-width="{:.3}" stroke-opacity="0.6"/>"#,
            margin + seg.x - hx,
            fy(seg.y - hy),
            margin + seg.x + hx,
            fy(seg.y + hy),
            phi
        );
    }
    let plate_t = 1.5 * spec.filler_diameter_mm;
    for p in &packing.plates {
        let colour = match p.role {
            PlateRole::Load => LOAD,
            PlateRole::Support | PlateRole::Roller => SUPPORT,
        };
        let y_top = match p.face {
            Face::Bottom => fy(p.y_face),
            Face::Top => fy(p.y_face) - plate_t,
        };
        let _ = writeln!(
            s,
            r#"<rect x="{:.3}" y="{y_top:.3}" width="{:.3}" height="{plate_t:.3}" fill="{colour}"/>"#,
            margin + p.x - p.half_width,
            2.0 * p.half_width
        );
    }
    let contacts_drawn = packing.contacts.len() <= MAX_DRAWN_CONTACTS;
    legend(&mut s, margin, margin + d + 0.5 * margin, l, contacts_drawn);
    let _ = writeln!(s, "</svg>");
    s
}

/// Legend entries: colour and label.
const LEGEND: [(&str, &str); 6] = [
    (AGGREGATE, "aggregate"),
    (FILLER, "filler"),
    (BAR, "bar segment"),
    (SUPPORT, "support plate"),
    (LOAD, "loading plate"),
    (CONTACT, "contact"),
];

/// Font size of the legend for a drawing `width` mm wide: six labels of up to 13 characters
/// side by side.
fn legend_font(width: f64) -> f64 {
    width / LEGEND.len() as f64 / 9.0
}

/// A row of swatches with labels under the specimen, starting at `(x0, y0)`; the contact entry
/// only when contacts are drawn.
fn legend(s: &mut String, x0: f64, y0: f64, width: f64, contacts: bool) {
    let font = legend_font(width);
    let step = width / LEGEND.len() as f64;
    let shown = if contacts {
        LEGEND.len()
    } else {
        LEGEND.len() - 1
    };
    for (k, (colour, label)) in LEGEND.iter().take(shown).enumerate() {
        let x = x0 + k as f64 * step;
        let _ = writeln!(
            s,
            r#"<rect x="{x:.3}" y="{y0:.3}" width="{font:.3}" height="{font:.3}" fill="{colour}" stroke="black" stroke-width="{:.3}"/>"#,
            0.05 * font
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.3}" y="{:.3}" font-family="sans-serif" font-size="{font:.3}">{label}</text>"#,
            x + 1.4 * font,
            y0 + 0.85 * font
        );
    }
}

/// Write `packing.svg`: to scale, y up; aggregates, fillers, bar segments (drawn with the bar
/// diameter), support and loading plates in distinct colours with a legend; contacts as thin
/// lines (up to 200 000 of them).
pub fn write_packing_svg(path: &Path, spec: &PackingSpec, packing: &Packing) -> io::Result<()> {
    let mut f = io::BufWriter::new(std::fs::File::create(path)?);
    f.write_all(packing_svg(spec, packing).as_bytes())?;
    f.flush()
}

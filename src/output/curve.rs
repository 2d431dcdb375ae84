//! `curve.svg` (SPEC §8): load–deflection and load–CMOD panels of one run, and an overlay of the
//! load–deflection curves of several runs (solver or seed comparisons).
//!
//! Each curve is a polyline from the origin through one point per record; snap-back steps are
//! red dots, the peak is a hollow diamond labelled with its value.

use super::svg::{self, Anchor, Axes, Svg};
use crate::record::StepRecord;
use std::path::Path;

/// Colours of the overlay curves, in order (then repeated with dashes).
pub const PALETTE: [&str; 8] = [
    "#1f5fa8", "#c8281e", "#2e8b3a", "#e08a00", "#7b4fa0", "#8c564b", "#d4569c", "#1aa3b5",
];

/// Dash patterns used once the palette is exhausted.
const DASHES: [&str; 3] = ["", "6 3", "2 2"];

/// Colour of the single-run curve.
const CURVE_COLOUR: &str = "#1f5fa8";
/// Colour of the snap-back markers.
const SNAP_COLOUR: &str = "#d62728";

/// Size of a panel's plotting area (pixels).
const PANEL_W: f64 = 480.0;
const PANEL_H: f64 = 340.0;
/// Left and top margins of the first panel, and the horizontal gap between panels.
const LEFT: f64 = 90.0;
const TOP: f64 = 80.0;
const GAP: f64 = 120.0;

/// Points `(x, load)` of a curve: the origin, then one per record.
pub fn curve_points(records: &[StepRecord], x: impl Fn(&StepRecord) -> f64) -> Vec<[f64; 2]> {
    std::iter::once([0.0, 0.0])
        .chain(records.iter().map(|r| [x(r), r.load_kn]))
        .collect()
}

/// Index of the record with the largest load (the first one on ties), if any.
pub fn peak_index(records: &[StepRecord]) -> Option<usize> {
    let mut best: Option<usize> = None;
    for (k, r) in records.iter().enumerate() {
        if !r.load_kn.is_finite() {
            continue;
        }
        if best.is_none_or(|b| r.load_kn > records[b].load_kn) {
            best = Some(k);
        }
    }
    best
}

/// Whether the run had a CMOD gauge (some record has a non-zero CMOD).
pub fn has_cmod(records: &[StepRecord]) -> bool {
    records.iter().any(|r| r.cmod_mm != 0.0)
}

/// Write the curve figure of one run (see [`curve_svg`]).
pub fn write_curve_svg(path: &Path, title: &str, records: &[StepRecord]) -> std::io::Result<()> {
    svg::write_file(path, &curve_svg(title, records))
}

/// The curve figure of one run: load–deflection and, when the run had a CMOD gauge, load–CMOD.
pub fn curve_svg(title: &str, records: &[StepRecord]) -> String {
    let cmod = has_cmod(records);
    let panels = if cmod { 2.0 } else { 1.0 };
    let width = LEFT + panels * PANEL_W + (panels - 1.0) * GAP + 40.0;
    let height = TOP + PANEL_H + 100.0;
    let mut doc = Svg::titled(width, height, title, &subtitle(records, cmod));
    let peak = peak_index(records);
    let frame = [LEFT, TOP, PANEL_W, PANEL_H];
    let pts = curve_points(records, |r| r.deflection_mm);
    let ax = Axes::fit(frame, &pts);
    ax.draw(&mut doc, "Deflection δ (mm)", "Load P (kN)");
    draw_run(&mut doc, &ax, &pts, records, peak, "deflection");
    if cmod {
        let frame = [LEFT + PANEL_W + GAP, TOP, PANEL_W, PANEL_H];
        let pts = curve_points(records, |r| r.cmod_mm);
        let ax = Axes::fit(frame, &pts);
        ax.draw(&mut doc, "Crack mouth opening CMOD (mm)", "Load P (kN)");
        draw_run(&mut doc, &ax, &pts, records, peak, "cmod");
    }
    draw_run_legend(&mut doc, width, TOP + PANEL_H + 80.0, records, cmod);
    doc.finish()
}

/// Second title line: steps, peak, snap-back count.
fn subtitle(records: &[StepRecord], cmod: bool) -> String {
    let mut s = format!("{} steps", records.len());
    if let Some(k) = peak_index(records) {
        let r = &records[k];
        s.push_str(&format!(
            ", peak {} kN at δ = {} mm",
            svg::sig(r.load_kn, 4),
            svg::sig(r.deflection_mm, 3)
        ));
        if cmod {
            s.push_str(&format!(", CMOD = {} mm", svg::sig(r.cmod_mm, 3)));
        }
    }
    let snaps = records.iter().filter(|r| r.snap_back == 1).count();
    s.push_str(&format!(", {snaps} snap-back steps"));
    if !cmod {
        s.push_str(" (no CMOD gauge)");
    }
    s
}

/// The curve of one run in a panel, with its snap-back dots and its peak.
fn draw_run(
    doc: &mut Svg,
    ax: &Axes,
    pts: &[[f64; 2]],
    records: &[StepRecord],
    peak: Option<usize>,
    id: &str,
) {
    let px: Vec<[f64; 2]> = pts.iter().map(|&p| ax.map(p)).collect();
    doc.polyline(
        &px,
        &format!(
            "id=\"curve_{id}\" fill=\"none\" stroke=\"{CURVE_COLOUR}\" stroke-width=\"1.8\" \
             stroke-linejoin=\"round\""
        ),
    );
    doc.open_group(&format!(
        "id=\"snap_back_{id}\" fill=\"{SNAP_COLOUR}\" stroke=\"none\""
    ));
    for (k, r) in records.iter().enumerate() {
        if r.snap_back == 1 {
            doc.circle(px[k + 1], 3.2, "");
        }
    }
    doc.close_group();
    if let Some(k) = peak {
        let label = format!("peak {} kN", svg::sig(records[k].load_kn, 4));
        draw_peak(
            doc,
            ax,
            px[k + 1],
            &label,
            "black",
            &format!("id=\"peak_{id}\""),
        );
    }
}

/// A hollow diamond at `p` with a label above it, kept inside the panel.
fn draw_peak(doc: &mut Svg, ax: &Axes, p: [f64; 2], label: &str, colour: &str, attrs: &str) {
    let s = 6.0;
    doc.polygon(
        &[
            [p[0], p[1] - s],
            [p[0] + s, p[1]],
            [p[0], p[1] + s],
            [p[0] - s, p[1]],
        ],
        &format!("{attrs} fill=\"white\" stroke=\"{colour}\" stroke-width=\"1.6\""),
    );
    let [l, t, w, _] = ax.frame;
    let (anchor, x) = if p[0] > l + 0.75 * w {
        (Anchor::End, p[0] - 4.0)
    } else if p[0] < l + 0.25 * w {
        (Anchor::Start, p[0] + 4.0)
    } else {
        (Anchor::Middle, p[0])
    };
    let y = (p[1] - 11.0).max(t + 14.0);
    doc.text([x, y], 13.0, anchor, label, &format!("fill=\"{colour}\""));
}

/// Key under the panels of a single-run figure.
fn draw_run_legend(doc: &mut Svg, width: f64, y: f64, records: &[StepRecord], cmod: bool) {
    let snaps = records.iter().filter(|r| r.snap_back == 1).count();
    let mut x = 0.5 * width - if cmod { 260.0 } else { 230.0 };
    doc.line(
        [x, y - 4.0],
        [x + 28.0, y - 4.0],
        &format!("stroke=\"{CURVE_COLOUR}\" stroke-width=\"1.8\""),
    );
    doc.text([x + 34.0, y], 13.0, Anchor::Start, "equilibrium path", "");
    x += 160.0;
    doc.circle([x + 8.0, y - 4.0], 3.2, &format!("fill=\"{SNAP_COLOUR}\""));
    doc.text(
        [x + 18.0, y],
        13.0,
        Anchor::Start,
        &format!("snap-back step ({snaps})"),
        "",
    );
    x += 170.0;
    let p = [x + 8.0, y - 4.0];
    let s = 6.0;
    doc.polygon(
        &[
            [p[0], p[1] - s],
            [p[0] + s, p[1]],
            [p[0], p[1] + s],
            [p[0] - s, p[1]],
        ],
        "fill=\"white\" stroke=\"black\" stroke-width=\"1.6\"",
    );
    doc.text([x + 20.0, y], 13.0, Anchor::Start, "peak load", "");
}

/// Write the overlay figure of several runs (see [`overlay_svg`]).
pub fn write_overlay_svg(
    path: &Path,
    title: &str,
    curves: &[(&str, &[StepRecord])],
) -> std::io::Result<()> {
    svg::write_file(path, &overlay_svg(title, curves))
}

/// Load–deflection curves of several runs in distinct colours, each with its peak marked, and
/// a legend naming each run with its peak load.
pub fn overlay_svg(title: &str, curves: &[(&str, &[StepRecord])]) -> String {
    let panel_w = 560.0;
    let legend_w = 260.0;
    let width = LEFT + panel_w + 40.0 + legend_w;
    let height = TOP + PANEL_H + 70.0;
    let mut doc = Svg::titled(
        width,
        height,
        title,
        &format!("load–deflection of {} runs", curves.len()),
    );
    let all: Vec<[f64; 2]> = curves
        .iter()
        .flat_map(|(_, r)| curve_points(r, |s| s.deflection_mm))
        .collect();
    let ax = Axes::fit([LEFT, TOP, panel_w, PANEL_H], &all);
    ax.draw(&mut doc, "Deflection δ (mm)", "Load P (kN)");
    let lx = LEFT + panel_w + 40.0;
    doc.text(
        [lx, TOP + 4.0],
        14.0,
        Anchor::Start,
        "Runs",
        "font-weight=\"bold\"",
    );
    for (k, (name, records)) in curves.iter().enumerate() {
        let style = curve_style(k);
        let px: Vec<[f64; 2]> = curve_points(records, |s| s.deflection_mm)
            .into_iter()
            .map(|p| ax.map(p))
            .collect();
        doc.polyline(
            &px,
            &format!(
                "id=\"curve_{k}\" fill=\"none\" {style} stroke-width=\"1.8\" \
                 stroke-linejoin=\"round\""
            ),
        );
        let peak = peak_index(records);
        if let Some(p) = peak {
            let s = 5.0;
            let c = px[p + 1];
            doc.polygon(
                &[
                    [c[0], c[1] - s],
                    [c[0] + s, c[1]],
                    [c[0], c[1] + s],
                    [c[0] - s, c[1]],
                ],
                &format!(
                    "fill=\"white\" stroke=\"{}\" stroke-width=\"1.5\"",
                    colour(k)
                ),
            );
        }
        let y = TOP + 30.0 + 40.0 * k as f64;
        doc.line(
            [lx, y - 4.0],
            [lx + 30.0, y - 4.0],
            &format!("{style} stroke-width=\"2.2\""),
        );
        doc.text([lx + 38.0, y], 13.0, Anchor::Start, name, "");
        let detail = match peak {
            Some(p) => format!(
                "peak {} kN at {} mm",
                svg::sig(records[p].load_kn, 4),
                svg::sig(records[p].deflection_mm, 3)
            ),
            None => "no steps".to_string(),
        };
        doc.text(
            [lx + 38.0, y + 16.0],
            11.5,
            Anchor::Start,
            &detail,
            "fill=\"#555\"",
        );
    }
    doc.finish()
}

/// Colour of overlay curve `k`.
fn colour(k: usize) -> &'static str {
    PALETTE[k % PALETTE.len()]
}

/// Stroke attributes (colour and dashes) of overlay curve `k`.
fn curve_style(k: usize) -> String {
    let dash = DASHES[(k / PALETTE.len()) % DASHES.len()];
    if dash.is_empty() {
        format!("stroke=\"{}\"", colour(k))
    } else {
        format!("stroke=\"{}\" stroke-dasharray=\"{dash}\"", colour(k))
    }
}

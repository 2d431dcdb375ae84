//! The report's figures across cases: the Bosco peak loads against Table 2 (every beam, both
//! bonds, every seed, the paper's model and the experiment) and the Bažant–Kazemi nominal shear
//! strength against the depth (every seed, the mean, Bažant's size effect law fitted to the
//! means, the Bažant–Sun estimate, and the two limits of size-effect theory through the
//! smallest beam: no size effect and LEFM's `v ∝ d^(−1/2)`).
//!
//! The data come from the same functions as the report's rows (`bosco::peak_of`,
//! `shear::nominal_shear_mpa`), so a point in a figure is a number of a table.

use super::cases::{Case, CaseKind, K_HIGH, K_LOW};
use super::reference::References;
use super::runs::SeedRun;
use crate::output::svg::{Anchor, Axes, Svg};

/// One Bosco beam and bond of Table 2.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakColumn {
    /// Table 2 label, e.g. `AE5`.
    pub label: String,
    /// Bond factor K of the runs.
    pub k: f64,
    /// Peak load (kN) of every seed that went through its peak.
    pub seeds: Vec<f64>,
    /// The paper's numerical peak for this K (kN).
    pub paper_kn: Option<f64>,
    /// The experimental peak (kN).
    pub experiment_kn: Option<f64>,
}

/// One Bažant–Kazemi depth.
#[derive(Debug, Clone, PartialEq)]
pub struct SizePoint {
    pub d_mm: f64,
    /// Nominal shear strength `v = (P/2)/(b d)` (MPa) of every seed that went through its peak.
    pub seeds: Vec<f64>,
    /// The Bažant–Sun (1987) estimate (MPa).
    pub estimate_mpa: Option<f64>,
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The Table 2 columns of `cases` (Bosco cases with their scenario's solver only), in the order
/// of the cases.
pub fn peak_columns(cases: &[Case], all: &[SeedRun], refs: &References) -> Vec<PeakColumn> {
    cases
        .iter()
        .filter(|c| c.solver.is_none())
        .filter_map(|c| match &c.kind {
            CaseKind::Bosco { label, k } => {
                let row = refs.bosco(label);
                let seeds = all
                    .iter()
                    .filter(|r| r.case_id == c.id)
                    .filter_map(|r| super::bosco::peak_of(r).ok())
                    .collect();
                let paper_kn = row.and_then(|r| {
                    if *k == K_LOW {
                        Some(r.p_num_k0001_kn)
                    } else if *k == K_HIGH {
                        r.p_num_k5_kn
                    } else {
                        None
                    }
                });
                Some(PeakColumn {
                    label: label.clone(),
                    k: *k,
                    seeds,
                    paper_kn,
                    experiment_kn: row.map(|r| r.p_exp_kn),
                })
            }
            _ => None,
        })
        .collect()
}

/// The size points of `cases` (shear cases only), by depth.
pub fn size_points(cases: &[Case], all: &[SeedRun], refs: &References) -> Vec<SizePoint> {
    let mut out: Vec<SizePoint> = cases
        .iter()
        .filter(|c| c.solver.is_none())
        .filter_map(|c| match c.kind {
            CaseKind::Shear { d_mm } => {
                let seeds = all
                    .iter()
                    .filter(|r| r.case_id == c.id)
                    .filter_map(|r| {
                        let b = r.scenario.as_ref()?.specimen.thickness_mm;
                        let p = super::bosco::peak_of(r).ok()?;
                        Some(super::shear::nominal_shear_mpa(p, b, d_mm))
                    })
                    .collect();
                Some(SizePoint {
                    d_mm,
                    seeds,
                    estimate_mpa: refs.shear_estimate(d_mm).map(|e| e.v_u_mpa),
                })
            }
            _ => None,
        })
        .collect();
    out.sort_by(|a, b| a.d_mm.total_cmp(&b.d_mm));
    out
}

const BLUE: &str = "#1f5fa8";
const RED: &str = "#c0392b";
const GREY: &str = "#555555";

/// A page with a title and subtitle, a plot frame and room for a legend on the right.
fn page(title: &str, subtitle: &str) -> (Svg, [f64; 4], f64) {
    let (left, top, panel_w, panel_h, legend_w) = (90.0, 80.0, 560.0, 340.0, 300.0);
    let width = left + panel_w + 40.0 + legend_w;
    let height = top + panel_h + 70.0;
    let doc = Svg::titled(width, height, title, subtitle);
    (doc, [left, top, panel_w, panel_h], left + panel_w + 40.0)
}

/// Marker shapes of the figures.
#[derive(Debug, Clone, Copy)]
enum Marker {
    Dot,
    Circle,
    Square,
    Diamond,
}

fn marker(doc: &mut Svg, c: [f64; 2], m: Marker, colour: &str) {
    let s = 5.0;
    match m {
        Marker::Dot => doc.circle(c, 3.2, &format!("fill=\"{colour}\" fill-opacity=\"0.75\"")),
        Marker::Circle => doc.circle(
            c,
            s,
            &format!("fill=\"white\" stroke=\"{colour}\" stroke-width=\"1.8\""),
        ),
        Marker::Square => doc.rect(
            c[0] - s,
            c[1] - s,
            2.0 * s,
            2.0 * s,
            &format!("fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.8\""),
        ),
        Marker::Diamond => doc.polygon(
            &[
                [c[0], c[1] - 1.3 * s],
                [c[0] + 1.3 * s, c[1]],
                [c[0], c[1] + 1.3 * s],
                [c[0] - 1.3 * s, c[1]],
            ],
            &format!("fill=\"{colour}\" stroke=\"{colour}\" stroke-width=\"1\""),
        ),
    }
}

/// A legend sample drawn centred at a point.
type Sample = dyn Fn(&mut Svg, [f64; 2]);

/// A horizontal line of half-length `half` centred at `c`, with stroke attributes `stroke`
/// (a mean bar, a legend sample).
fn dash(doc: &mut Svg, c: [f64; 2], half: f64, stroke: &str) {
    doc.line([c[0] - half, c[1]], [c[0] + half, c[1]], stroke);
}

/// One legend line at row `k`: a marker or a line sample and the text.
fn legend(doc: &mut Svg, x: f64, top: f64, k: usize, sample: &Sample, text: &str) {
    let y = top + 30.0 + 26.0 * k as f64;
    sample(doc, [x + 15.0, y - 4.0]);
    doc.text([x + 38.0, y], 13.0, Anchor::Start, text, "");
}

/// The Table 2 figure: peak load per beam; K = 0.001 left of each beam's tick, K = 5 right;
/// every seed a dot, the seeds' mean a bar, the paper's model a circle, the experiment a
/// diamond on the tick.
pub fn peaks_svg(columns: &[PeakColumn]) -> String {
    let mut labels: Vec<&str> = Vec::new();
    for c in columns {
        if !labels.contains(&c.label.as_str()) {
            labels.push(&c.label);
        }
    }
    let (mut doc, frame, lx) = page(
        "Bosco et al. (1990) three-point bending: peak loads",
        "rcdem (each seed, mean) against the paper's model and the experiment (Table 2)",
    );
    let offset = |k: f64| if k == K_LOW { -0.17 } else { 0.17 };
    // beam k on the tick k + 1 (the range from 0 to n + 1 does not cross zero: no zero line)
    let x_of = |label: &str| labels.iter().position(|l| *l == label).unwrap_or(0) as f64 + 1.0;
    let n = labels.len() as f64;
    let mut pts: Vec<[f64; 2]> = vec![[0.0, 0.0], [n + 1.0, 0.0]];
    for c in columns {
        let x = x_of(&c.label);
        pts.extend(c.seeds.iter().map(|&p| [x, p]));
        pts.extend(c.paper_kn.map(|p| [x, p]));
        pts.extend(c.experiment_kn.map(|p| [x, p]));
    }
    let mut ax = Axes::fit(frame, &pts);
    ax.x = [0.0, n + 1.0, 1.0];
    let names = labels.clone();
    ax.draw_with(&mut doc, "Beam (Table 2)", "Peak load P (kN)", &|v| {
        let k = v.round();
        match names.get((k as usize).wrapping_sub(1)) {
            Some(s) if (v - k).abs() < 1e-9 && k >= 1.0 => s.to_string(),
            _ => String::new(),
        }
    });
    for c in columns {
        let x = x_of(&c.label) + offset(c.k);
        let colour = if c.k == K_LOW { BLUE } else { RED };
        for &p in &c.seeds {
            marker(&mut doc, ax.map([x, p]), Marker::Dot, colour);
        }
        if let Some(m) = mean(&c.seeds) {
            let half = ax.map([x + 0.1, m])[0] - ax.map([x, m])[0];
            dash(
                &mut doc,
                ax.map([x, m]),
                half,
                &format!("stroke=\"{colour}\" stroke-width=\"3\""),
            );
        }
        if let Some(p) = c.paper_kn {
            marker(&mut doc, ax.map([x, p]), Marker::Circle, colour);
        }
    }
    let mut done: Vec<&str> = Vec::new();
    for c in columns {
        if let (Some(p), false) = (c.experiment_kn, done.contains(&c.label.as_str())) {
            marker(&mut doc, ax.map([x_of(&c.label), p]), Marker::Diamond, GREY);
            done.push(&c.label);
        }
    }
    let top = frame[1];
    doc.text(
        [lx, top + 4.0],
        14.0,
        Anchor::Start,
        "Legend",
        "font-weight=\"bold\"",
    );
    let rows: [(&Sample, &str); 7] = [
        (
            &|d, c| marker(d, c, Marker::Dot, BLUE),
            "rcdem K = 0.001, a seed",
        ),
        (
            &|d, c| dash(d, c, 8.0, &format!("stroke=\"{BLUE}\" stroke-width=\"3\"")),
            "rcdem K = 0.001, mean",
        ),
        (
            &|d, c| marker(d, c, Marker::Circle, BLUE),
            "paper's model, K = 0.001",
        ),
        (
            &|d, c| marker(d, c, Marker::Dot, RED),
            "rcdem K = 5, a seed",
        ),
        (
            &|d, c| dash(d, c, 8.0, &format!("stroke=\"{RED}\" stroke-width=\"3\"")),
            "rcdem K = 5, mean",
        ),
        (
            &|d, c| marker(d, c, Marker::Circle, RED),
            "paper's model, K = 5",
        ),
        (
            &|d, c| marker(d, c, Marker::Diamond, GREY),
            "experiment (Bosco et al.)",
        ),
    ];
    for (k, (sample, text)) in rows.iter().enumerate() {
        legend(&mut doc, lx, top, k, *sample, text);
    }
    doc.finish()
}

/// The size-effect figure: `v` against `d`, every seed a dot and the means joined; Bažant's
/// size effect law fitted to the means when every depth has one; the Bažant–Sun estimate as
/// squares; through the mean of the smallest depth that has one the two limits of size-effect
/// theory, no size effect (`v` constant) and LEFM (`v ∝ d^(−1/2)`).
pub fn size_effect_svg(points: &[SizePoint]) -> String {
    let (mut doc, frame, lx) = page(
        "Bažant–Kazemi (1991) four-point bending: size effect",
        "nominal shear strength v = (P/2) / (b d) against the depth d",
    );
    let mut pts: Vec<[f64; 2]> = Vec::new();
    for p in points {
        pts.extend(p.seeds.iter().map(|&v| [p.d_mm, v]));
        pts.extend(p.estimate_mpa.map(|v| [p.d_mm, v]));
    }
    let d_max = points.iter().map(|p| p.d_mm).fold(0.0, f64::max);
    pts.push([1.1 * d_max, 0.0]);
    // Bažant's size effect law through the means, when every depth has one (as its report row)
    let means_dv: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| mean(&p.seeds).map(|m| (p.d_mm, m)))
        .collect();
    let law = if means_dv.len() == points.len() {
        super::size_effect::fit(&means_dv)
    } else {
        None
    };
    // the law from the smallest depth to the right edge, inside the axes
    let law_from = means_dv.first().map_or(0.0, |p| p.0);
    if let Some(f) = law {
        pts.push([law_from, f.v(law_from)]);
    }
    let ax = Axes::fit(frame, &pts);
    ax.draw(&mut doc, "Depth d (mm)", "v (MPa)");
    let first = points
        .iter()
        .find_map(|p| mean(&p.seeds).map(|m| (p.d_mm, m)));
    if let Some((d0, v0)) = first {
        // the limits through the smallest beam, over the plotted depths
        let span: Vec<f64> = (0..=40)
            .map(|k| d0 + (ax.x[1] - d0) * k as f64 / 40.0)
            .collect();
        let lefm: Vec<[f64; 2]> = span
            .iter()
            .map(|&d| ax.map([d, v0 * (d0 / d).sqrt()]))
            .collect();
        doc.polyline(
            &lefm,
            &format!(
                "fill=\"none\" stroke=\"{GREY}\" stroke-width=\"1.2\" stroke-dasharray=\"6 4\""
            ),
        );
        doc.line(
            ax.map([d0, v0]),
            ax.map([ax.x[1], v0]),
            &format!("stroke=\"{GREY}\" stroke-width=\"1.2\" stroke-dasharray=\"2 3\""),
        );
    }
    if let Some(f) = law {
        let lo = law_from;
        let curve: Vec<[f64; 2]> = (0..=60)
            .map(|k| lo + (ax.x[1] - lo) * k as f64 / 60.0)
            .map(|d| ax.map([d, f.v(d)]))
            .collect();
        doc.polyline(
            &curve,
            &format!(
                "fill=\"none\" stroke=\"{BLUE}\" stroke-width=\"1.2\" stroke-dasharray=\"8 3 2 3\""
            ),
        );
    }
    let est: Vec<[f64; 2]> = points
        .iter()
        .filter_map(|p| p.estimate_mpa.map(|v| ax.map([p.d_mm, v])))
        .collect();
    if est.len() > 1 {
        doc.polyline(
            &est,
            &format!("fill=\"none\" stroke=\"{GREY}\" stroke-width=\"1\""),
        );
    }
    for &c in &est {
        marker(&mut doc, c, Marker::Square, GREY);
    }
    let means: Vec<[f64; 2]> = points
        .iter()
        .filter_map(|p| mean(&p.seeds).map(|m| ax.map([p.d_mm, m])))
        .collect();
    if means.len() > 1 {
        doc.polyline(
            &means,
            &format!("fill=\"none\" stroke=\"{BLUE}\" stroke-width=\"2.2\""),
        );
    }
    for p in points {
        for &v in &p.seeds {
            marker(&mut doc, ax.map([p.d_mm, v]), Marker::Dot, BLUE);
        }
        if let Some(m) = mean(&p.seeds) {
            let c = ax.map([p.d_mm, m]);
            doc.text(
                [c[0] + 9.0, c[1] - 8.0],
                12.0,
                Anchor::Start,
                &format!("{m:.2}"),
                &format!("fill=\"{BLUE}\""),
            );
        }
    }
    let top = frame[1];
    doc.text(
        [lx, top + 4.0],
        14.0,
        Anchor::Start,
        "Legend",
        "font-weight=\"bold\"",
    );
    let law_text = law.map_or("size effect law (no fit)".to_string(), |f| {
        format!("size effect law, d₀ = {:.1} mm", f.d0_mm)
    });
    let rows: [(&Sample, &str); 6] = [
        (&|d, c| marker(d, c, Marker::Dot, BLUE), "rcdem, a seed"),
        (
            &|d, c| {
                dash(
                    d,
                    c,
                    10.0,
                    &format!("stroke=\"{BLUE}\" stroke-width=\"2.2\""),
                )
            },
            "rcdem, mean over the seeds",
        ),
        (
            &|d, c| {
                dash(
                    d,
                    c,
                    10.0,
                    &format!("stroke=\"{BLUE}\" stroke-width=\"1.2\" stroke-dasharray=\"8 3 2 3\""),
                )
            },
            &law_text,
        ),
        (
            &|d, c| marker(d, c, Marker::Square, GREY),
            "Bažant–Sun (1987) formula",
        ),
        (
            &|d, c| {
                dash(
                    d,
                    c,
                    10.0,
                    &format!("stroke=\"{GREY}\" stroke-width=\"1.2\" stroke-dasharray=\"6 4\""),
                )
            },
            "LEFM: v ∝ d^(−1/2)",
        ),
        (
            &|d, c| {
                dash(
                    d,
                    c,
                    10.0,
                    &format!("stroke=\"{GREY}\" stroke-width=\"1.2\" stroke-dasharray=\"2 3\""),
                )
            },
            "no size effect",
        ),
    ];
    for (k, (sample, text)) in rows.iter().enumerate() {
        legend(&mut doc, lx, top, k, *sample, text);
    }
    doc.finish()
}

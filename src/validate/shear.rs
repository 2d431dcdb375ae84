//! Bažant–Kazemi (1991) four-point bending without stirrups, paper §3.2: peak loads, nominal
//! shear strength `v = V / (b d)` with `V = P / 2` against size, and the crack pattern of the
//! final state (a diagonal shear crack in a shear span is expected).
//!
//! No test values are available here: the peaks are set against the Bažant–Sun (1987) formula
//! estimates as an order-of-magnitude check only.
//!
//! Crack indicators, from the final `vtk/contacts_*.vtu` of a run:
//! * shear-span share: the crack opening summed over the contacts in the two shear spans
//!   (between a support and the nearer load plate) over that summed over the whole span;
//! * inclination of the main crack: the opened contacts of the more opened shear span (opening at
//!   least [`OPENING_FLOOR`] of that span's largest one) in the web — above the bar by a quarter
//!   of the effective depth — are joined into cracks (single linkage: two contacts closer than
//!   [`LINK_FACTOR`] times the largest particle diameter belong to one crack); the crack with
//!   the largest summed opening is the main one, and its inclination is that of its
//!   opening-weighted principal axis (0° horizontal, 90° vertical; a flexural crack is near 90°,
//!   a diagonal shear crack in between);
//! * for information, the principal axis of all the span's opened contacts, and of those above
//!   the bar.
//!
//! Decision: the main crack as a connected cluster in the web, not the principal axis of the
//! whole span (the first version). On d = 40.64 mm, seed 1, the span held a diagonal crack
//! (x 136–161 mm, y 21–39 mm, 37°), a vertical crack above the support and a splitting crack
//! along the bar 2.4 mm wide (y 15–18 mm, from the diagonal's foot to the support); the
//! principal axis of their union was 3° (4° above the bar's cover), a line between separate
//! cracks.

use super::calibration::peak_reached;
use super::cases::{Case, CaseKind};
use super::check::{aggregate, Check, Measured, Target, Verdict};
use super::readback::{final_contacts, ContactState};
use super::reference::References;
use super::runs::SeedRun;
use super::Why;

/// Section title in the report.
pub const SECTION: &str = "Bažant–Kazemi (1991) four-point bending — diagonal shear";
/// Order-of-magnitude band around the formula estimate (±50 %).
pub const TOL_FORMULA: f64 = 0.5;
/// A diagonal-shear failure opens its widest cracks in the shear spans.
pub const MIN_SHEAR_SHARE: f64 = 0.5;
/// Upper end of the diagonal band (degrees from the beam axis): a flexural crack is near
/// vertical.
pub const FLEXURAL_DEG: f64 = 70.0;
/// Contacts below this fraction of the largest opening of a span are left out of the fit.
pub const OPENING_FLOOR: f64 = 0.1;
/// Two opened contacts closer than this many largest particle diameters lie on one crack.
pub const LINK_FACTOR: f64 = 1.5;
/// The web starts this fraction of the effective depth above the bar axis.
pub const WEB_ABOVE_BAR: f64 = 0.25;

/// An opened contact: position (mm) and opening (mm).
pub type Opened = ([f64; 2], f64);

/// A crack: its opened contacts and their summed opening (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct Crack {
    pub points: Vec<Opened>,
    pub opening: f64,
}

/// The cracks of `pts`: groups of points linked by distances of at most `link` (single
/// linkage), the widest (largest summed opening) first.
pub fn cracks(pts: &[Opened], link: f64) -> Vec<Crack> {
    let n = pts.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for i in 0..n {
        for j in 0..i {
            let (dx, dy) = (pts[i].0[0] - pts[j].0[0], pts[i].0[1] - pts[j].0[1]);
            if dx * dx + dy * dy <= link * link {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                if a != b {
                    parent[a.max(b)] = a.min(b);
                }
            }
        }
    }
    let mut roots: Vec<usize> = Vec::new();
    let mut out: Vec<Crack> = Vec::new();
    for (i, &p) in pts.iter().enumerate() {
        let r = root(&mut parent, i);
        match roots.iter().position(|&g| g == r) {
            Some(k) => {
                out[k].points.push(p);
                out[k].opening += p.1;
            }
            None => {
                roots.push(r);
                out.push(Crack {
                    points: vec![p],
                    opening: p.1,
                });
            }
        }
    }
    out.sort_by(|a, b| b.opening.total_cmp(&a.opening));
    out
}

/// Where the cracks of a span are read: the web's lower edge (mm) and the link distance (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackReading {
    /// The bar level and one filler diameter (for the "above the bar" axis).
    pub y_above: Option<f64>,
    /// The web: above the bar axis by [`WEB_ABOVE_BAR`] of the effective depth.
    pub y_web: f64,
    /// [`LINK_FACTOR`] times the largest particle diameter.
    pub link: f64,
}

/// The x ranges `[left shear span, constant-moment region, right shear span]` of a four-point
/// beam of length `l`, support span `s` and load spacing `a`, centred on `l/2`.
pub fn regions(l: f64, s: f64, a: f64) -> [(f64, f64); 3] {
    let c = 0.5 * l;
    [
        (c - 0.5 * s, c - 0.5 * a),
        (c - 0.5 * a, c + 0.5 * a),
        (c + 0.5 * a, c + 0.5 * s),
    ]
}

/// Inclination (degrees in [0, 90] from the x axis) of the weighted principal axis of `pts`
/// `(position, weight)`; `None` with fewer than two points or no spread.
pub fn principal_inclination(pts: &[([f64; 2], f64)]) -> Option<f64> {
    let w: f64 = pts.iter().map(|p| p.1).sum();
    if pts.len() < 2 || w <= 0.0 {
        return None;
    }
    let mx = pts.iter().map(|p| p.1 * p.0[0]).sum::<f64>() / w;
    let my = pts.iter().map(|p| p.1 * p.0[1]).sum::<f64>() / w;
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for (x, wi) in pts {
        let (dx, dy) = (x[0] - mx, x[1] - my);
        sxx += wi * dx * dx;
        syy += wi * dy * dy;
        sxy += wi * dx * dy;
    }
    if sxx + syy <= 0.0 {
        return None;
    }
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    Some(theta.to_degrees().abs())
}

/// Crack indicators of a final state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackIndicators {
    /// Crack opening in the shear spans over that in the whole span.
    pub shear_share: f64,
    /// Inclination of the main crack in the web of the more opened shear span (degrees).
    pub main_crack_deg: Option<f64>,
    /// The main crack's extent `[x_min, x_max, y_min, y_max]` (mm) and summed opening (mm).
    pub main_crack_box: Option<[f64; 4]>,
    pub main_crack_opening: f64,
    /// Principal axis of all the opened contacts of the more opened shear span (degrees).
    pub inclination_deg: Option<f64>,
    /// The same over the contacts above `y_above` only (the bar level and one filler diameter
    /// when given): without the splitting crack that runs along the bar from a diagonal crack to
    /// the support, which pulls the principal axis toward the horizontal.
    pub inclination_above_deg: Option<f64>,
    /// Contacts with damage ≥ 0.5 in the shear spans and in the constant-moment region.
    pub damaged_shear: usize,
    pub damaged_moment: usize,
}

/// The crack indicators of `contacts` for the [`regions`] `r`.
pub fn crack_indicators(
    contacts: &[ContactState],
    r: &[(f64, f64); 3],
    reading: &CrackReading,
) -> Option<CrackIndicators> {
    let y_above = reading.y_above;
    let inside = |c: &ContactState, k: usize| (r[k].0..r[k].1).contains(&c.x[0]);
    let sum = |k: usize| {
        contacts
            .iter()
            .filter(|c| inside(c, k))
            .map(|c| c.opening.max(0.0))
            .sum::<f64>()
    };
    let (left, mid, right) = (sum(0), sum(1), sum(2));
    let total = left + mid + right;
    if total <= 0.0 {
        return None;
    }
    let span = if right > left { 2 } else { 0 };
    let max = contacts
        .iter()
        .filter(|c| inside(c, span))
        .map(|c| c.opening)
        .fold(0.0, f64::max);
    let pts: Vec<([f64; 2], f64)> = contacts
        .iter()
        .filter(|c| inside(c, span) && c.opening >= OPENING_FLOOR * max && c.opening > 0.0)
        .map(|c| (c.x, c.opening))
        .collect();
    let damaged = |k: usize| {
        contacts
            .iter()
            .filter(|c| inside(c, k) && c.damage >= 0.5)
            .count()
    };
    let above: Vec<([f64; 2], f64)> = match y_above {
        Some(y) => pts.iter().copied().filter(|p| p.0[1] > y).collect(),
        None => Vec::new(),
    };
    let web: Vec<([f64; 2], f64)> = pts
        .iter()
        .copied()
        .filter(|p| p.0[1] > reading.y_web)
        .collect();
    let main = cracks(&web, reading.link).into_iter().next();
    let main_box = main.as_ref().map(|c| {
        c.points.iter().fold(
            [
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ],
            |b, p| {
                [
                    b[0].min(p.0[0]),
                    b[1].max(p.0[0]),
                    b[2].min(p.0[1]),
                    b[3].max(p.0[1]),
                ]
            },
        )
    });
    Some(CrackIndicators {
        main_crack_deg: main.as_ref().and_then(|c| principal_inclination(&c.points)),
        main_crack_box: main_box,
        main_crack_opening: main.as_ref().map(|c| c.opening).unwrap_or(0.0),
        shear_share: (left + right) / total,
        inclination_deg: principal_inclination(&pts),
        inclination_above_deg: principal_inclination(&above),
        damaged_shear: damaged(0) + damaged(2),
        damaged_moment: damaged(1),
    })
}

/// Crack indicators of a run's final state, or why there are none.
pub fn run_indicators(run: &SeedRun, d_mm: f64) -> Result<CrackIndicators, String> {
    let s = run.scenario.as_ref().ok_or_else(|| run.status())?;
    if !peak_reached(run) {
        return Err(format!(
            "the run did not go past its peak: {}",
            run.status()
        ));
    }
    let (span, spacing) = match (s.loading.span_mm, s.loading.load_spacing_mm) {
        (Some(a), Some(b)) => (a, b),
        _ => return Err("the scenario has no span or load spacing".into()),
    };
    let contacts = final_contacts(&run.dir).map_err(|e| e.to_string())?;
    // the bar level plus one filler diameter; the web above the bar axis by a quarter of d
    let bar = s
        .reinforcement
        .iter()
        .map(|b| (b.y_mm, b.y_mm + b.diameter_mm / 2.0))
        .reduce(|a, b| (a.0.max(b.0), a.1.max(b.1)));
    let y_above = bar.map(|(_, top)| top + s.packing.filler_diameter_mm);
    let y_web = bar.map(|(axis, _)| axis).unwrap_or(0.0) + WEB_ABOVE_BAR * d_mm;
    let largest = s
        .packing
        .aggregate
        .iter()
        .map(|a| a.max_diameter_mm)
        .fold(s.packing.filler_diameter_mm, f64::max);
    let reading = CrackReading {
        y_above,
        y_web,
        link: LINK_FACTOR * largest,
    };
    crack_indicators(
        &contacts,
        &regions(s.specimen.length_mm, span, spacing),
        &reading,
    )
    .ok_or_else(|| "no open crack in the span".to_string())
}

/// Inclination (degrees) of the straight line from a load point on the top face to the
/// support at the bar axis, over a shear span of `(span − spacing)/2`: a diagonal crack that
/// runs the whole shear span is about this steep (d = 60.96 mm, a/d = 3: 18.4°).
pub fn load_support_line_deg(span: f64, spacing: f64, depth: f64, bar_y: f64) -> f64 {
    let a = 0.5 * (span - spacing);
    (depth - bar_y).atan2(a).to_degrees()
}

/// Inclination band (degrees) of a diagonal crack in a shear span whose load–support line is
/// `line_deg` steep ([`load_support_line_deg`]): from half that line's inclination — a crack
/// closer in angle to the line from the load plate to the support than to a splitting crack
/// along the bar — to [`FLEXURAL_DEG`].
///
/// Decision (session 10): the band was 20–70° for every size; for these a/d = 3 beams the
/// line itself is 18.4°, so a crack that runs the whole shear span from the load plate to the
/// support, the crack §3.2 describes, fell below it (d = 60.96 mm seed 1: 18.6°).
pub fn diagonal_band(line_deg: f64) -> (f64, f64) {
    (0.5 * line_deg, FLEXURAL_DEG)
}

/// Nominal shear strength (MPa) of a total load `P` (kN): `v = (P/2) / (b d)`.
pub fn nominal_shear_mpa(p_kn: f64, b_mm: f64, d_mm: f64) -> f64 {
    0.5 * p_kn * 1e3 / (b_mm * d_mm)
}

/// The peak load of a run, if it went past its peak (or completed).
fn peak_of(run: &SeedRun) -> Result<f64, String> {
    super::bosco::peak_of(run)
}

/// Checks of one Bažant–Kazemi case; returns also the mean nominal strength for the size trend.
pub fn case_checks(
    case: &Case,
    runs: &[&SeedRun],
    refs: &References,
) -> (Vec<Check>, Vec<Why>, Option<f64>) {
    let CaseKind::Shear { d_mm } = case.kind else {
        return (Vec::new(), Vec::new(), None);
    };
    let name = format!("d = {d_mm} mm");
    let commands: Vec<String> = runs.iter().map(|r| r.command.clone()).collect();
    let b = runs
        .iter()
        .find_map(|r| r.scenario.as_ref())
        .map(|s| s.specimen.thickness_mm);
    let est = refs.shear_estimate(d_mm);
    let mut out = Vec::new();
    let mut why = Vec::new();
    let peaks: Vec<(u64, Result<f64, String>)> =
        runs.iter().map(|r| (r.seed, peak_of(r))).collect();
    let (p, pd) = aggregate(&peaks, "kN", 2);
    let c = Check::new(
        SECTION,
        &format!("{name}: peak load P"),
        "kN",
        match est {
            Some(e) => Target::Within {
                reference: e.p_kn,
                tolerance: TOL_FORMULA,
            },
            None => Target::Info,
        },
        "Bažant–Sun (1987) FORMULA estimate, not test data (order of magnitude, ±50 %); the peak is the \
         run's maximum load, as the tests' maximum load — a beam that re-hardens as a tied arch after its \
         first diagonal drop counts once the load has fallen 15 % below that maximum or the run completed",
        p,
    )
    .with_detail(pd)
    .with_commands(commands.clone());
    if let Verdict::NoData(r) = &c.verdict {
        why.push(Why::new(
            &c,
            &format!("The solver did not follow the response through its peak: {r}."),
        ));
    }
    out.push(c);
    let mut v_mean = None;
    if let Some(b) = b {
        let v: Vec<(u64, Result<f64, String>)> = peaks
            .iter()
            .map(|(s, p)| (*s, p.clone().map(|p| nominal_shear_mpa(p, b, d_mm))))
            .collect();
        let (m, d) = aggregate(&v, "MPa", 3);
        v_mean = m.value();
        out.push(
            Check::new(
                SECTION,
                &format!("{name}: v = (P/2) / (b d)"),
                "MPa",
                Target::Info,
                &match est {
                    Some(e) => format!("Bažant–Sun (1987) FORMULA: {} MPa", e.v_u_mpa),
                    None => "—".into(),
                },
                m,
            )
            .with_detail(d)
            .with_commands(commands.clone()),
        );
    }
    let ind: Vec<(u64, Result<CrackIndicators, String>)> = runs
        .iter()
        .map(|r| (r.seed, run_indicators(r, d_mm)))
        .collect();
    let share: Vec<(u64, Result<f64, String>)> = ind
        .iter()
        .map(|(s, i)| (*s, i.as_ref().map(|i| i.shear_share).map_err(Clone::clone)))
        .collect();
    let (m, mut d) = aggregate(&share, "", 2);
    let counts: Vec<String> = ind
        .iter()
        .filter_map(|(s, i)| {
            i.as_ref()
                .ok()
                .map(|i| format!("seed {s}: {} / {}", i.damaged_shear, i.damaged_moment))
        })
        .collect();
    if !counts.is_empty() {
        d.push_str(&format!(
            "; contacts with D ≥ 0.5 in shear spans / constant-moment region: {}",
            counts.join(", ")
        ));
    }
    let c = Check::new(
        SECTION,
        &format!("{name}: crack opening in the shear spans / in the span"),
        "",
        Target::AtLeast(MIN_SHEAR_SHARE),
        "§3.2, Fig. 13(b): diagonal crack in a shear span (criterion ours)",
        m,
    )
    .with_detail(d)
    .with_commands(commands.clone());
    why.extend(why_crack(&c));
    out.push(c);
    let angle: Vec<(u64, Result<f64, String>)> = ind
        .iter()
        .map(|(s, i)| {
            let a = i.as_ref().map_err(Clone::clone).and_then(|i| {
                i.main_crack_deg
                    .ok_or_else(|| "too few open contacts in the web".to_string())
            });
            (*s, a)
        })
        .collect();
    let (m, mut d) = aggregate(&angle, "°", 1);
    let seen: Vec<String> = ind
        .iter()
        .filter_map(|(s, i)| {
            let i = i.as_ref().ok()?;
            let b = i.main_crack_box?;
            let axis = |a: Option<f64>| a.map(|a| format!("{a:.1}°")).unwrap_or("—".into());
            Some(format!(
                "seed {s}: main crack x {:.0}–{:.0} mm, y {:.0}–{:.0} mm, summed opening {:.2} mm; \
                 principal axis of all the span's opened contacts {}, of those above the bar {}",
                b[0],
                b[1],
                b[2],
                b[3],
                i.main_crack_opening,
                axis(i.inclination_deg),
                axis(i.inclination_above_deg)
            ))
        })
        .collect();
    if !seen.is_empty() {
        d.push_str(&format!("; {}", seen.join("; ")));
    }
    let line = runs.iter().find_map(|r| {
        let s = r.scenario.as_ref()?;
        // to the support at the bar axis; at the bottom face for a beam without bars
        let bar_y = s
            .reinforcement
            .iter()
            .map(|b| b.y_mm)
            .reduce(f64::max)
            .unwrap_or(0.0);
        Some(load_support_line_deg(
            s.loading.span_mm?,
            s.loading.load_spacing_mm?,
            s.specimen.depth_mm,
            bar_y,
        ))
    });
    if let Some(line) = line {
        d.push_str(&format!(
            "; the line from a load point on the top face to the support at the bar axis (the bottom face without bars): {line:.1}°"
        ));
    }
    let target = match line {
        Some(line) => {
            // the bound as printed (0.1°) is the bound applied
            let (lo, hi) = diagonal_band(line);
            Target::Between((10.0 * lo).round() / 10.0, hi)
        }
        None => Target::Info,
    };
    let c = Check::new(
        SECTION,
        &format!("{name}: inclination of the main shear-span crack"),
        "°",
        target,
        &format!(
            "§3.2: diagonal (en échelon) crack from the load plate to the support (band and crack reading ours: \
             from half the inclination of the line from a load point to the support — closer to that line than \
             to a splitting crack along the bar — to {FLEXURAL_DEG}°, flexural cracks being near vertical; the \
             widest connected crack in the web, above the bar by d/4; the band was 20–70° before session 10, \
             which left out a crack running the whole shear span of these a/d = 3 beams; every seed's crack \
             must lie in the band, since session 11)"
        ),
        m,
    )
    .with_detail(d)
    .for_every_seed(&angle)
    .with_commands(commands);
    why.extend(why_crack(&c));
    out.push(c);
    (out, why, v_mean)
}

/// Why a crack indicator is missing or missed.
fn why_crack(c: &Check) -> Option<Why> {
    match &c.verdict {
        Verdict::NoData(r) => Some(Why::new(c, &format!("No final crack pattern to read: {r}."))),
        Verdict::Miss => Some(Why::new(
            c,
            "The widest crack in the web of the more opened shear span is not inclined like a diagonal: the failure \
             was flexural (a vertical crack), the run ended before the diagonal crack opened, or the diagonal crack \
             runs flat into a splitting crack along the bar — the detail gives the main crack's extent, and the \
             report's crack picture shows which.",
        )),
        _ => None,
    }
}

/// Size-effect checks: the nominal strength must fall from each size to the next larger one.
pub fn size_checks(v: &[(f64, Option<f64>)], commands: &[String]) -> Vec<Check> {
    let mut out = Vec::new();
    for w in v.windows(2) {
        let ((d0, v0), (d1, v1)) = (w[0], w[1]);
        let m = match (v0, v1) {
            (Some(a), Some(b)) if a > 0.0 => Measured::Value(b / a),
            _ => Measured::Missing(format!("no mean nominal strength for d = {d0} or {d1} mm")),
        };
        out.push(
            Check::new(
                SECTION,
                &format!("size effect: v(d = {d1}) / v(d = {d0})"),
                "",
                Target::Below(1.0),
                "§3.2: the size effect on diagonal shear (v falls with d)",
                m,
            )
            .with_commands(commands.to_vec()),
        );
    }
    out.push(size_law_check(v, commands));
    out
}

/// Bažant's size effect law fitted to the mean strengths ([`super::size_effect`]): the
/// transitional size d₀ (information), with B f_t, each beam's brittleness number and the
/// law's strength against the measured one in the detail.
pub fn size_law_check(v: &[(f64, Option<f64>)], commands: &[String]) -> Check {
    let pts: Vec<(f64, f64)> = v.iter().filter_map(|&(d, m)| m.map(|m| (d, m))).collect();
    let fit = super::size_effect::fit(&pts);
    let (m, detail) = match fit {
        Some(f) if pts.len() == v.len() => {
            let each: Vec<String> = pts
                .iter()
                .map(|&(d, m)| {
                    format!(
                        "d = {d} mm: β = d/d₀ = {:.2}, v = {m:.3} MPa, the law {:.3} MPa",
                        f.beta(d),
                        f.v(d)
                    )
                })
                .collect();
            (
                Measured::Value(f.d0_mm),
                format!("B f_t = {:.3} MPa; {}", f.b_ft_mpa, each.join("; ")),
            )
        }
        Some(_) => (
            Measured::Missing("not every depth has a mean nominal strength".to_string()),
            String::new(),
        ),
        None => (
            Measured::Missing(format!(
                "no size effect law through {} point(s): v must fall with d, no faster than d^(-1/2)",
                pts.len()
            )),
            String::new(),
        ),
    };
    Check::new(
        SECTION,
        "size effect law v = B f_t / √(1 + d/d₀) (Bažant 1984), least squares on 1/v²: d₀",
        "mm",
        Target::Info,
        "β = d/d₀ places a beam between strength theory (β ≪ 1) and LEFM (β ≫ 1); Bažant & Kazemi (1991) \
         fit their tests with this law",
        m,
    )
    .with_detail(detail)
    .with_commands(commands.to_vec())
}

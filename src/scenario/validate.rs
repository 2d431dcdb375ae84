//! Field-by-field validation of a parsed scenario (SPEC §9).
//!
//! Every rule names the field by its dotted TOML path (`concrete.poisson`,
//! `reinforcement[1].y_mm`, `packing.aggregate[0].max_diameter_mm`), quotes the value and says what
//! is allowed. The first violation found is returned; sections are checked in file order, and a
//! field is only compared with fields that were checked before it (the specimen first), so every
//! message is about a field whose own value is fine except for the stated relation.
//!
//! Fields that the chosen loading kind does not use (`span_mm`, `plate_width_mm`,
//! `load_spacing_mm` for `uniaxial_*`; `load_spacing_mm` for `three_point`) are accepted and
//! ignored, but must still be finite numbers when they are written. The same holds for the notch
//! width when the notch depth is 0.

use super::derived::DEFAULT_AGGREGATE_DENSITY_KG_PER_M3;
use super::{
    AggregateClass, Concrete, Control, Loading, LoadingKind, PackingParams, Reinforcement,
    Scenario, Specimen,
};
use crate::error::ScenarioError;
use std::fmt;
use std::ops::Bound::{self, Excluded, Included, Unbounded};
use std::path::Path;

/// Largest aggregate area fraction, per class and in total [decided: the paper's compact
/// assemblies reach ≈ 0.85 with the fillers included, SPEC §4].
pub const MAX_AGGREGATE_AREA_FRACTION: f64 = 0.9;

/// Smallest aggregate diameter as a multiple of the filler diameter [decided]: the aggregates
/// are the coarse fraction of the grading (paper §2.2), inserted before the fillers; a class
/// much finer than the filler (down to a vanishing disc, whose contacts have no stiffness) is
/// not what the model describes.
pub const MIN_AGGREGATE_TO_FILLER: f64 = 0.5;

/// Stiffest modulus accepted for the concrete's contacts and the steel (GPa) [decided]: above
/// every construction material by far (steel 200, cemented carbide ≈ 600); larger values are
/// typing errors (and values such as `1e308` overflow the stiffness matrices to infinity).
pub const MAX_MODULUS_GPA: f64 = 1000.0;

/// Largest platen friction coefficient accepted [decided]: steel platens on concrete have
/// μ ≈ 0.1–0.6 and a rough platen stays below 1; far above it a compressed tie sticks at any
/// load, which the bonded tie (the field left out) already is.
pub const MAX_PLATEN_FRICTION: f64 = 2.0;

/// Thinnest bar accepted (mm) [decided]: thinner than any reinforcing wire; below it the bar's
/// axial and bending stiffness vanish against the concrete's and the system loses its
/// conditioning (at 1e-300 mm it is singular).
pub const MIN_BAR_DIAMETER_MM: f64 = 0.1;

/// Most segments per bar (the packing's limit, `crate::packing::MAX_SEGMENTS_PER_BAR`, checked
/// here on the scenario's field with the same expression).
pub use crate::packing::MAX_SEGMENTS_PER_BAR;

/// Check every field: finite numbers, physical ranges, geometry that fits.
pub fn validate(s: &Scenario, path: &Path) -> Result<(), ScenarioError> {
    let c = Checker { path };
    name(&c, &s.name)?;
    specimen(&c, &s.specimen)?;
    packing(&c, &s.packing, &s.specimen)?;
    concrete(&c, &s.concrete)?;
    for (i, bar) in s.reinforcement.iter().enumerate() {
        reinforcement(&c, i, bar, &s.specimen)?;
        for (j, earlier) in s.reinforcement[..i].iter().enumerate() {
            not_twice(&c, (i, bar), (j, earlier))?;
        }
    }
    loading(&c, &s.loading, &s.specimen)?;
    solver(&c, s)?;
    Ok(())
}

/// The value of a number as TOML would write it (`nan`, `inf`, `-inf`, `26.8`, `1e-7`).
pub(crate) fn toml_number(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        format!("{v:?}")
    }
}

/// A short human form of a bound or derived value, about five significant digits, at most four
/// decimals, trailing zeros dropped (`25`, `0.5`, `100.53`, `28587`, `7.696e-4`).
pub(crate) fn short(v: f64) -> String {
    if !v.is_finite() {
        return toml_number(v);
    }
    let a = v.abs();
    if a == 0.0 || (1e-3..1e7).contains(&a) {
        let decimals = (4.0 - a.log10().floor()).clamp(0.0, 4.0) as usize;
        let s = format!("{v:.decimals$}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let s = format!("{v:.3e}");
        match s.split_once('e') {
            Some((mantissa, exp)) => {
                let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
                format!("{mantissa}e{exp}")
            }
            None => s,
        }
    }
}

/// An interval of allowed values, written in the usual notation: `(0, 0.5]`, `> 0`, `≥ 1`.
#[derive(Debug, Clone, Copy)]
struct Range {
    lo: Bound<f64>,
    hi: Bound<f64>,
}

impl Range {
    fn new(lo: Bound<f64>, hi: Bound<f64>) -> Range {
        Range { lo, hi }
    }
    /// `> 0`.
    fn positive() -> Range {
        Range::new(Excluded(0.0), Unbounded)
    }
    /// `≥ 0`.
    fn non_negative() -> Range {
        Range::new(Included(0.0), Unbounded)
    }
    /// `(a, b)`.
    fn open(a: f64, b: f64) -> Range {
        Range::new(Excluded(a), Excluded(b))
    }

    fn contains(&self, v: f64) -> bool {
        let above = match self.lo {
            Included(a) => v >= a,
            Excluded(a) => v > a,
            Unbounded => true,
        };
        let below = match self.hi {
            Included(b) => v <= b,
            Excluded(b) => v < b,
            Unbounded => true,
        };
        above && below
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.lo, self.hi) {
            (Unbounded, Unbounded) => write!(f, "any finite number"),
            (Excluded(a), Unbounded) => write!(f, "> {}", short(a)),
            (Included(a), Unbounded) => write!(f, "≥ {}", short(a)),
            (Unbounded, Excluded(b)) => write!(f, "< {}", short(b)),
            (Unbounded, Included(b)) => write!(f, "≤ {}", short(b)),
            (lo, hi) => {
                let (open, a) = match lo {
                    Included(a) => ('[', a),
                    Excluded(a) => ('(', a),
                    Unbounded => ('(', f64::NEG_INFINITY),
                };
                let (close, b) = match hi {
                    Included(b) => (']', b),
                    Excluded(b) => (')', b),
                    Unbounded => (')', f64::INFINITY),
                };
                write!(f, "in {open}{}, {}{close}", short(a), short(b))
            }
        }
    }
}

/// Builds errors that name the scenario file.
struct Checker<'a> {
    path: &'a Path,
}

type Check = Result<(), ScenarioError>;

impl Checker<'_> {
    fn invalid(
        &self,
        field: &str,
        value: impl Into<String>,
        allowed: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            path: self.path.to_path_buf(),
            field: field.to_string(),
            value: value.into(),
            allowed: allowed.into(),
        }
    }

    /// A finite number inside `range`; `why` (may be empty) explains a derived bound.
    fn number(&self, field: &str, v: f64, range: Range, why: &str) -> Check {
        let why = if why.is_empty() {
            String::new()
        } else {
            format!(" ({why})")
        };
        if !v.is_finite() {
            return Err(self.invalid(
                field,
                toml_number(v),
                format!("must be a finite number {range}{why}"),
            ));
        }
        if !range.contains(v) {
            return Err(self.invalid(field, toml_number(v), format!("must be {range}{why}")));
        }
        Ok(())
    }

    /// Any finite number (fields accepted and ignored).
    fn finite(&self, field: &str, v: f64) -> Check {
        self.number(field, v, Range::new(Unbounded, Unbounded), "")
    }

    /// An integer count of at least `min`.
    fn count(&self, field: &str, v: u64, min: u64) -> Check {
        if v < min {
            return Err(self.invalid(field, v.to_string(), format!("must be an integer ≥ {min}")));
        }
        Ok(())
    }

    /// A field the loading kind needs.
    fn required(
        &self,
        field: &str,
        v: Option<f64>,
        kind: LoadingKind,
    ) -> Result<f64, ScenarioError> {
        v.ok_or_else(|| {
            self.invalid(
                field,
                "(missing)",
                format!("required for loading.kind = \"{}\"", kind.as_str()),
            )
        })
    }
}

/// `name` names the output folder `out/<name>/`: a single non-empty path component [decided].
fn name(c: &Checker, name: &str) -> Check {
    let bad = name.trim().is_empty()
        || name == "."
        || name == ".."
        || name
            .chars()
            .any(|ch| ch == '/' || ch == '\\' || ch.is_control());
    if bad {
        return Err(c.invalid(
            "name",
            format!("{name:?}"),
            "must be a non-empty folder name without '/', '\\' or control characters (not \".\" or \"..\")",
        ));
    }
    Ok(())
}

/// Specimen dimensions and the optional notch (SPEC §9).
fn specimen(c: &Checker, s: &Specimen) -> Check {
    c.number("specimen.length_mm", s.length_mm, Range::positive(), "")?;
    c.number("specimen.depth_mm", s.depth_mm, Range::positive(), "")?;
    c.number(
        "specimen.thickness_mm",
        s.thickness_mm,
        Range::positive(),
        "",
    )?;
    c.number(
        "specimen.notch_depth_mm",
        s.notch_depth_mm,
        Range::new(Included(0.0), Excluded(s.depth_mm / 2.0)),
        "0 = no notch; less than half the specimen depth",
    )?;
    if s.notch_depth_mm > 0.0 {
        c.number(
            "specimen.notch_width_mm",
            s.notch_width_mm,
            Range::open(0.0, s.length_mm / 4.0),
            "less than a quarter of the specimen length",
        )
    } else {
        c.finite("specimen.notch_width_mm", s.notch_width_mm)
    }
}

/// Filler, contact criterion and aggregate classes (SPEC §4).
fn packing(c: &Checker, p: &PackingParams, s: &Specimen) -> Check {
    let smaller_side = s.depth_mm.min(s.length_mm);
    c.number(
        "packing.filler_diameter_mm",
        p.filler_diameter_mm,
        Range::open(0.0, smaller_side / 4.0),
        "less than a quarter of the smaller specimen side",
    )?;
    c.number(
        "packing.contact_gap_factor",
        p.contact_gap_factor,
        Range::new(Excluded(0.0), Included(5.0)),
        "",
    )?;
    if let Some(phi) = p.area_fraction {
        c.number(
            "packing.area_fraction",
            phi,
            Range::new(Included(0.8), Included(0.92)),
            "the total area fraction of aggregates and fillers after void elimination (omit it \
             for the default, about 0.83–0.84 with overlaps ≤ 2 %)",
        )?;
    }
    let mut total = 0.0;
    let mut parts = Vec::with_capacity(p.aggregate.len());
    for (i, class) in p.aggregate.iter().enumerate() {
        let f = aggregate(c, i, class, smaller_side, p.filler_diameter_mm)?;
        total += f;
        parts.push(short(f));
    }
    if total > MAX_AGGREGATE_AREA_FRACTION {
        return Err(c.invalid(
            "packing.aggregate",
            format!("total area fraction {} = {}", short(total), parts.join(" + ")),
            format!(
                "the aggregate classes together must cover at most {MAX_AGGREGATE_AREA_FRACTION} of \
                 the specimen (contents converted by area fraction = content / density)"
            ),
        ));
    }
    Ok(())
}

/// One aggregate class; returns its target area fraction.
fn aggregate(
    c: &Checker,
    i: usize,
    a: &AggregateClass,
    smaller_side: f64,
    filler_diameter_mm: f64,
) -> Result<f64, ScenarioError> {
    let field = |name: &str| format!("packing.aggregate[{i}].{name}");
    c.number(
        &field("min_diameter_mm"),
        a.min_diameter_mm,
        Range::new(
            Included(MIN_AGGREGATE_TO_FILLER * filler_diameter_mm),
            Unbounded,
        ),
        &format!(
            "at least {MIN_AGGREGATE_TO_FILLER} × packing.filler_diameter_mm = {} mm: the \
             aggregates are the coarse fraction, the filler discs the fine end of the grading",
            short(filler_diameter_mm)
        ),
    )?;
    c.number(
        &field("max_diameter_mm"),
        a.max_diameter_mm,
        Range::open(0.0, smaller_side),
        "smaller than min(specimen depth, length)",
    )?;
    if a.max_diameter_mm < a.min_diameter_mm {
        return Err(c.invalid(
            &field("max_diameter_mm"),
            toml_number(a.max_diameter_mm),
            format!(
                "must be ≥ min_diameter_mm = {}",
                toml_number(a.min_diameter_mm)
            ),
        ));
    }
    let fraction_range = Range::open(0.0, MAX_AGGREGATE_AREA_FRACTION);
    match (a.area_fraction, a.content_kg_per_m3) {
        (Some(f), Some(m)) => Err(c.invalid(
            &format!("packing.aggregate[{i}]"),
            format!(
                "area_fraction = {} and content_kg_per_m3 = {}",
                toml_number(f),
                toml_number(m)
            ),
            "give exactly one of area_fraction or content_kg_per_m3, not both",
        )),
        (None, None) => Err(c.invalid(
            &format!("packing.aggregate[{i}]"),
            "neither area_fraction nor content_kg_per_m3",
            format!("give exactly one: area_fraction {fraction_range}, or content_kg_per_m3 > 0"),
        )),
        (Some(f), None) => {
            c.number(&field("area_fraction"), f, fraction_range, "")?;
            if let Some(rho) = a.density_kg_per_m3 {
                return Err(c.invalid(
                    &field("density_kg_per_m3"),
                    toml_number(rho),
                    "only used with content_kg_per_m3; remove it or give a content instead of area_fraction",
                ));
            }
            Ok(f)
        }
        (None, Some(m)) => {
            c.number(&field("content_kg_per_m3"), m, Range::positive(), "")?;
            if let Some(rho) = a.density_kg_per_m3 {
                c.number(&field("density_kg_per_m3"), rho, Range::positive(), "")?;
            }
            let rho = a
                .density_kg_per_m3
                .unwrap_or(DEFAULT_AGGREGATE_DENSITY_KG_PER_M3);
            let f = m / rho;
            if !fraction_range.contains(f) {
                return Err(c.invalid(
                    &field("content_kg_per_m3"),
                    format!(
                        "{} (area fraction {} / {} = {})",
                        toml_number(m),
                        short(m),
                        short(rho),
                        short(f)
                    ),
                    format!("the converted area fraction must be {fraction_range}"),
                ));
            }
            Ok(f)
        }
    }
}

/// Contact micro-properties (paper Tables 1a, 3a; SPEC §3.1).
fn concrete(c: &Checker, m: &Concrete) -> Check {
    c.number(
        "concrete.e_gpa",
        m.e_gpa,
        Range::new(Excluded(0.0), Included(MAX_MODULUS_GPA)),
        "",
    )?;
    // a strength above the modulus would be a strain above one
    let below_modulus = Range::open(0.0, 1000.0 * m.e_gpa);
    let why = format!(
        "below the contact modulus concrete.e_gpa = {} GPa = {} MPa",
        short(m.e_gpa),
        short(1000.0 * m.e_gpa)
    );
    c.number(
        "concrete.poisson",
        m.poisson,
        Range::new(Included(0.0), Excluded(0.5)),
        "",
    )?;
    c.number(
        "concrete.tensile_strength_mpa",
        m.tensile_strength_mpa,
        below_modulus,
        &why,
    )?;
    c.number("concrete.cohesion_mpa", m.cohesion_mpa, below_modulus, &why)?;
    c.number("concrete.friction", m.friction, Range::non_negative(), "")?;
    c.number(
        "concrete.gf_tension_n_per_m",
        m.gf_tension_n_per_m,
        Range::positive(),
        "",
    )?;
    c.number(
        "concrete.gf_shear_n_per_m",
        m.gf_shear_n_per_m,
        Range::positive(),
        "",
    )
}

/// One equivalent bar: inside the specimen, positive steel and bond properties (SPEC §2, §3.2–3.3).
fn reinforcement(c: &Checker, i: usize, r: &Reinforcement, s: &Specimen) -> Check {
    let field = |name: &str| format!("reinforcement[{i}].{name}");
    c.count(&field("bars"), u64::from(r.bars), 1)?;
    c.number(
        &field("diameter_mm"),
        r.diameter_mm,
        Range::new(Included(MIN_BAR_DIAMETER_MM), Excluded(s.depth_mm)),
        "from the thinnest wire to less than the specimen depth",
    )?;
    let radius = r.diameter_mm / 2.0;
    c.number(
        &field("y_mm"),
        r.y_mm,
        Range::open(radius, s.depth_mm - radius),
        &format!(
            "the bar of diameter {} mm must lie inside the specimen depth {} mm",
            short(r.diameter_mm),
            short(s.depth_mm)
        ),
    )?;
    c.number(
        &field("x_start_mm"),
        r.x_start_mm,
        Range::new(Included(0.0), Excluded(s.length_mm)),
        "inside the specimen length",
    )?;
    c.number(
        &field("x_end_mm"),
        r.x_end_mm,
        Range::new(Excluded(r.x_start_mm), Included(s.length_mm)),
        "after x_start_mm and inside the specimen length",
    )?;
    if s.notch_depth_mm > 0.0 {
        let (x0, x1) = (
            0.5 * (s.length_mm - s.notch_width_mm),
            0.5 * (s.length_mm + s.notch_width_mm),
        );
        if r.x_start_mm < x1 && r.x_end_mm > x0 && r.y_mm - radius < s.notch_depth_mm {
            return Err(c.invalid(
                &field("y_mm"),
                toml_number(r.y_mm),
                format!(
                    "the bar (diameter {} mm, x {}–{} mm) would cross the notch (x {}–{} mm, \
                     depth {} mm): y_mm must be ≥ notch_depth_mm + diameter/2 = {} mm, or the bar \
                     must lie clear of x {}–{} mm",
                    short(r.diameter_mm),
                    short(r.x_start_mm),
                    short(r.x_end_mm),
                    short(x0),
                    short(x1),
                    short(s.notch_depth_mm),
                    short(s.notch_depth_mm + radius),
                    short(x0),
                    short(x1)
                ),
            ));
        }
    }
    c.number(
        &field("e_gpa"),
        r.e_gpa,
        Range::new(Excluded(0.0), Included(MAX_MODULUS_GPA)),
        "",
    )?;
    c.number(
        &field("yield_mpa"),
        r.yield_mpa,
        Range::open(0.0, 1000.0 * r.e_gpa),
        &format!(
            "below the steel modulus e_gpa = {} GPa = {} MPa (a yield strain below one)",
            short(r.e_gpa),
            short(1000.0 * r.e_gpa)
        ),
    )?;
    let length = r.x_end_mm - r.x_start_mm;
    c.number(
        &field("segment_length_mm"),
        r.segment_length_mm,
        Range::new(Excluded(0.0), Included(length)),
        "at most the bar length x_end_mm − x_start_mm",
    )?;
    // (the packing's own test, `length / segment_length_mm > MAX_SEGMENTS_PER_BAR`)
    if length / r.segment_length_mm > MAX_SEGMENTS_PER_BAR {
        return Err(c.invalid(
            &field("segment_length_mm"),
            toml_number(r.segment_length_mm),
            format!(
                "gives {} segments over the bar's {} mm: at most {} segments (segment_length_mm ≥ {} mm)",
                short((length / r.segment_length_mm).floor()),
                short(length),
                short(MAX_SEGMENTS_PER_BAR),
                short(length / MAX_SEGMENTS_PER_BAR)
            ),
        ));
    }
    c.number(
        &field("bond_stiffness_factor"),
        r.bond_stiffness_factor,
        Range::positive(),
        "",
    )?;
    c.number(&field("fck_mpa"), r.fck_mpa, Range::positive(), "")
}

/// The same bar written twice is refused: two entries with every field equal are one layer
/// typed twice (a layer of n equal bars is one entry with `bars = n`). Bars at the same height
/// with other diameters or lengths are accepted: in 2D they lie side by side across the
/// thickness (mixed diameters in one layer, lap splices).
fn not_twice(
    c: &Checker,
    (i, a): (usize, &Reinforcement),
    (j, b): (usize, &Reinforcement),
) -> Check {
    if a == b {
        return Err(c.invalid(
            &format!("reinforcement[{i}]"),
            format!(
                "the same bar as reinforcement[{j}] (y_mm = {}, x {}–{} mm, diameter {} mm)",
                toml_number(a.y_mm),
                short(a.x_start_mm),
                short(a.x_end_mm),
                short(a.diameter_mm)
            ),
            format!(
                "each bar once: for several equal bars in one layer write bars = {} in one entry",
                a.bars + b.bars
            ),
        ));
    }
    Ok(())
}

/// Loading arrangement: supports and load plates must fit and not overlap (SPEC §3.4, §9).
fn loading(c: &Checker, l: &Loading, s: &Specimen) -> Check {
    let length = s.length_mm;
    match l.kind {
        LoadingKind::ThreePoint | LoadingKind::FourPoint => {
            let w = c.required("loading.plate_width_mm", l.plate_width_mm, l.kind)?;
            c.number("loading.plate_width_mm", w, Range::positive(), "")?;
            let span = c.required("loading.span_mm", l.span_mm, l.kind)?;
            c.number(
                "loading.span_mm",
                span,
                Range::new(Excluded(0.0), Included(length - w)),
                &format!(
                    "the support plates, {} mm wide and centred at the span ends, must fit on the \
                     specimen length {} mm: span + plate width ≤ length",
                    short(w),
                    short(length)
                ),
            )?;
            c.number(
                "loading.plate_width_mm",
                w,
                Range::open(0.0, span / 2.0),
                "less than half the span, so that the plates do not overlap",
            )?;
            if l.kind == LoadingKind::FourPoint {
                let spacing = c.required("loading.load_spacing_mm", l.load_spacing_mm, l.kind)?;
                c.number(
                    "loading.load_spacing_mm",
                    spacing,
                    Range::open(w, span - 2.0 * w),
                    "the two load plates must not overlap each other (spacing > plate width) nor \
                     reach over the supports (spacing < span − 2 × plate width)",
                )?;
            } else if let Some(v) = l.load_spacing_mm {
                c.finite("loading.load_spacing_mm", v)?;
            }
            if let Some(mu) = l.platen_friction {
                return Err(c.invalid(
                    "loading.platen_friction",
                    toml_number(mu),
                    format!(
                        "platen friction applies to the platens of uniaxial_compression, not to \
                         the plates of loading.kind = \"{}\" (their ties are bonded, SPEC §3.4); \
                         remove the field",
                        l.kind.as_str()
                    ),
                ));
            }
            Ok(())
        }
        LoadingKind::UniaxialTension | LoadingKind::UniaxialCompression => {
            // Plates cover the whole top and bottom faces; the bending fields are ignored.
            let ignored = [
                ("loading.span_mm", l.span_mm),
                ("loading.plate_width_mm", l.plate_width_mm),
                ("loading.load_spacing_mm", l.load_spacing_mm),
            ];
            for (field, v) in ignored {
                if let Some(v) = v {
                    c.finite(field, v)?;
                }
            }
            if let (Some(mu), LoadingKind::UniaxialTension) = (l.platen_friction, l.kind) {
                return Err(c.invalid(
                    "loading.platen_friction",
                    toml_number(mu),
                    "platen friction applies to uniaxial_compression: the platens of a tension \
                     test pull their ties, which then carry no friction whatever μ_p; remove the \
                     field (the ties stay bonded)",
                ));
            }
            if let Some(mu) = l.platen_friction {
                c.number(
                    "loading.platen_friction",
                    mu,
                    Range::new(Included(0.0), Included(MAX_PLATEN_FRICTION)),
                    "a Coulomb coefficient: 0 for lubricated platens, about 0.1–0.6 for steel on \
                     concrete; leave the field out for platens bonded to the block",
                )?;
            }
            Ok(())
        }
    }
}

/// Solver parameters (SPEC §5, §6).
fn solver(c: &Checker, scenario: &Scenario) -> Check {
    let (p, s, kind) = (&scenario.solver, &scenario.specimen, scenario.loading.kind);
    if p.control == Control::Cmod && !kind.is_bending() {
        return Err(c.invalid(
            "solver.control",
            "\"cmod\"",
            format!(
                "cmod needs a bending test (three_point or four_point), not loading.kind = \"{}\"; \
                 use auto, load_point, local or dissipation",
                kind.as_str()
            ),
        ));
    }
    if kind.is_bending() {
        cmod_gauge(c, scenario)?;
    } else {
        c.number(
            "solver.cmod_gauge_mm",
            p.cmod_gauge_mm,
            Range::open(0.0, s.length_mm / 2.0),
            "less than half the specimen length (not used by this loading kind)",
        )?;
    }
    c.number(
        "solver.max_deflection_mm",
        p.max_deflection_mm,
        Range::positive(),
        "",
    )?;
    c.number(
        "solver.min_load_fraction",
        p.min_load_fraction,
        Range::new(Included(0.0), Excluded(1.0)),
        "",
    )?;
    c.number(
        "solver.min_load_fraction_after_kn",
        p.min_load_fraction_after_kn,
        Range::new(Included(0.0), Unbounded),
        "a load in kN; 0 arms the load-drop stop from the first step",
    )?;
    c.count("solver.max_steps", p.max_steps as u64, 1)?;
    c.count("solver.max_iterations", p.max_iterations as u64, 1)?;
    c.number(
        "solver.tolerance",
        p.tolerance,
        Range::new(Excluded(0.0), Included(1e-2)),
        "",
    )?;
    c.count("solver.n_opt", p.n_opt as u64, 1)?;
    c.count("solver.max_new_damaged", p.max_new_damaged as u64, 1)?;
    c.number(
        "solver.max_damage_increment",
        p.max_damage_increment,
        Range::new(Excluded(0.0), Included(1.0)),
        "",
    )?;
    c.number(
        "solver.damping",
        p.damping,
        Range::new(Included(0.0), Excluded(1.0)),
        "",
    )?;
    c.number(
        "solver.rotational_inertia_factor",
        p.rotational_inertia_factor,
        Range::new(Included(1.0), Unbounded),
        "1 = Eq. 8 verbatim, which is marginally stable for rotation, SPEC §6",
    )?;
    c.number(
        "solver.explicit_tolerance",
        p.explicit_tolerance,
        Range::new(Excluded(0.0), Included(0.1)),
        "",
    )?;
    c.count("solver.max_cycles", p.max_cycles as u64, 1)
}

/// The CMOD gauge of a bending test: its two points on the bottom face, `L/2 ± gauge/2`, must
/// straddle the notch, be at least one filler diameter apart (necessary for them to sit on
/// different particles, not sufficient: the model refuses a gauge whose two points one particle
/// carries, `model::build`), and lie between the supports and inside half the length.
fn cmod_gauge(c: &Checker, scenario: &Scenario) -> Check {
    let (g, s) = (scenario.solver.cmod_gauge_mm, &scenario.specimen);
    let filler = scenario.packing.filler_diameter_mm;
    let notched = s.notch_depth_mm > 0.0 && s.notch_width_mm >= filler;
    let (lo, why) = if notched {
        (
            Excluded(s.notch_width_mm),
            format!(
                "wider than the notch (specimen.notch_width_mm = {} mm): its two points straddle it",
                short(s.notch_width_mm)
            ),
        )
    } else {
        (
            Included(filler),
            format!(
                "at least packing.filler_diameter_mm = {} mm, so that its two points can sit on \
                 different particles",
                short(filler)
            ),
        )
    };
    // (`loading.span_mm` is required and checked for bending tests before the solver)
    let (hi, within) = match scenario.loading.span_mm {
        Some(span) if span < s.length_mm / 2.0 => {
            (span, format!("loading.span_mm = {} mm", short(span)))
        }
        _ => (
            s.length_mm / 2.0,
            format!("half the specimen length, {} mm", short(s.length_mm / 2.0)),
        ),
    };
    c.number(
        "solver.cmod_gauge_mm",
        g,
        Range::new(lo, Excluded(hi)),
        &format!("{why}; and less than {within}"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_notation() {
        assert_eq!(Range::positive().to_string(), "> 0");
        assert_eq!(
            Range::new(Included(0.0), Excluded(0.5)).to_string(),
            "in [0, 0.5)"
        );
        assert_eq!(
            Range::new(Excluded(0.0), Included(1e-2)).to_string(),
            "in (0, 0.01]"
        );
        assert!(!Range::open(0.0, 1.0).contains(f64::NAN));
    }

    #[test]
    fn toml_number_forms() {
        assert_eq!(toml_number(f64::NAN), "nan");
        assert_eq!(toml_number(f64::NEG_INFINITY), "-inf");
        assert_eq!(toml_number(26.8), "26.8");
        assert_eq!(short(25.0), "25");
        assert_eq!(short(1e-7), "1e-7");
        assert_eq!(short(28586.6667), "28587");
        assert_eq!(short(100.531), "100.53");
        assert_eq!(short(0.943396), "0.9434");
        assert_eq!(short(0.0), "0");
    }
}

//! Calibration blocks (paper §3.1–3.2, Tables 1(b) and 3(b)): macro E and ν from one linear
//! solve on the packing of each seed ([`super::elastic`]), σ_t and σ_c from the peak loads, G_t
//! from the energy dissipated by the tension test.
//!
//! * `σ = P_max / (b t)`, `G_t = D / (b t)` once the tension test has softened to
//!   [`SOFTENED_FRACTION`] of its peak.

use super::cases::{BlockTest, Case, CaseKind, Table};
use super::check::{aggregate, deviation, Check, Target};
use super::elastic::{linear_macro, LinearMacro};
use super::reference::{macro_value, References};
use super::runs::SeedRun;
use super::Why;

/// Targets of the brief: E within 10 %, σ_t within 15 %.
pub const TOL_E: f64 = 0.10;
pub const TOL_SIGMA_T: f64 = 0.15;
/// Our tolerances for the other macro-properties (the brief sets none).
pub const TOL_NU: f64 = 0.20;
pub const TOL_SIGMA_C: f64 = 0.15;
pub const TOL_G_T: f64 = 0.25;
/// The tension test has softened when its last load is at most this fraction of the peak.
pub const SOFTENED_FRACTION: f64 = 0.10;
/// Mean stress (MPa) of a load (kN) over the loaded face `b · t` (mm²).
pub fn stress_mpa(load_kn: f64, width_mm: f64, thickness_mm: f64) -> f64 {
    load_kn * 1e3 / (width_mm * thickness_mm)
}

/// Modulus (GPa) of a block of height `h` from its stiffness `k` (kN/mm) over the face `b · t`.
pub fn modulus_gpa(k_kn_per_mm: f64, width_mm: f64, height_mm: f64, thickness_mm: f64) -> f64 {
    stress_mpa(k_kn_per_mm, width_mm, thickness_mm) * height_mm / 1e3
}

/// Fracture energy (N/m) of a dissipated energy (J) over the cracked section `b · t` (mm²).
pub fn fracture_energy_n_per_m(dissipated_j: f64, width_mm: f64, thickness_mm: f64) -> f64 {
    dissipated_j / (width_mm * thickness_mm * 1e-6)
}

/// A run that did not complete (interrupted, step cap, solver failure) has gone through its
/// peak only if its load later fell below this fraction of it: the drop of one more flexural
/// crack (Bažant–Kazemi d = 60.96 mm, interrupted at 2.73 kN before its peak, had fallen to
/// 94 %) is not the peak.
pub const INCOMPLETE_POST_PEAK: f64 = 0.85;

/// A run that did not go through its peak by [`INCOMPLETE_POST_PEAK`] but whose load fell
/// below this fraction of its maximum so far and rose again is said to have re-hardened (the
/// report names the drop rather than calling the load still at its maximum).
pub const PEAK_DROP_SEEN: f64 = 0.99;

/// Relative load drop that marks a compression block's first failure: the first time the load
/// falls this far below its running maximum (one dynamic jump breaks bonds across the block).
pub const FIRST_FAILURE_DROP: f64 = 0.05;

/// Whether a curve went through its peak: some later record carries less than 99 % of it (a
/// completed run, whose stop criteria end it after its peak), or less than
/// [`INCOMPLETE_POST_PEAK`] of it (a run that did not complete).
pub fn peak_reached(run: &SeedRun) -> bool {
    let Some((p, from_peak)) = from_peak(run) else {
        return false;
    };
    let fraction = if run.completed() {
        0.99
    } else {
        INCOMPLETE_POST_PEAK
    };
    from_peak.iter().any(|r| r.load_kn < fraction * p)
}

/// A run's largest load and its records from the first that carries it on, if it has steps.
pub fn from_peak(run: &SeedRun) -> Option<(f64, &[crate::record::StepRecord])> {
    let (p, _) = super::metrics::peak(&run.records)?;
    let k = run.records.iter().position(|r| r.load_kn == p).unwrap_or(0);
    Some((p, &run.records[k..]))
}

/// Geometry `(b, h, t)` of a run's scenario.
fn geometry(run: &SeedRun) -> Option<(f64, f64, f64)> {
    run.scenario.as_ref().map(|s| {
        (
            s.specimen.length_mm,
            s.specimen.depth_mm,
            s.specimen.thickness_mm,
        )
    })
}

/// The peak stress (MPa) of a run, or why there is none.
fn peak_stress(run: &SeedRun) -> Result<f64, String> {
    let (b, _, t) = geometry(run).ok_or_else(|| run.status())?;
    let (p, _) =
        super::metrics::peak(&run.records).ok_or_else(|| format!("no steps; {}", run.status()))?;
    if !peak_reached(run) {
        return Err(format!(
            "the load never fell after its maximum {p:.2} kN ({})",
            run.status()
        ));
    }
    Ok(stress_mpa(p, b, t))
}

/// The stress (MPa) at a block's first failure: its running maximum when the load first falls
/// [`FIRST_FAILURE_DROP`] below it. Equal to the peak stress when the first failure is the
/// collapse; lower when the block stands after it and carries more (the branch after a
/// snap-through is that of the jump's relaxation).
fn first_failure_stress(run: &SeedRun) -> Result<f64, String> {
    let (b, _, t) = geometry(run).ok_or_else(|| run.status())?;
    let p = super::metrics::first_peak(&run.records, FIRST_FAILURE_DROP).ok_or_else(|| {
        format!(
            "the load never fell {:.0} % below its running maximum; {}",
            100.0 * FIRST_FAILURE_DROP,
            run.status()
        )
    })?;
    Ok(stress_mpa(p, b, t))
}

/// The tensile fracture energy (N/m) of a run, or why it cannot be measured.
fn fracture_energy(run: &SeedRun) -> Result<f64, String> {
    let (b, _, t) = geometry(run).ok_or_else(|| run.status())?;
    let fraction =
        super::metrics::final_fraction_of_peak(&run.records).ok_or_else(|| run.status())?;
    if fraction > SOFTENED_FRACTION {
        return Err(format!(
            "not softened: the run ended at {:.0} % of its peak load (softened: ≤ {:.0} %) after {} steps, {}",
            100.0 * fraction,
            100.0 * SOFTENED_FRACTION,
            run.records.len(),
            run.status()
        ));
    }
    let d = run.records.last().map(|r| r.dissipated_j).unwrap_or(0.0);
    Ok(fracture_energy_n_per_m(d, b, t))
}

/// The modulus (GPa) from a run's first step (its initial slope).
fn slope_modulus(run: &SeedRun) -> Result<f64, String> {
    let (b, h, t) = geometry(run).ok_or_else(|| run.status())?;
    let first = run
        .records
        .iter()
        .find(|r| r.deflection_mm.abs() > 0.0)
        .ok_or_else(|| format!("no steps; {}", run.status()))?;
    Ok(modulus_gpa(first.load_kn / first.deflection_mm, b, h, t))
}

/// Checks and why-notes of one calibration case over its seed runs.
pub fn checks(case: &Case, runs: &[&SeedRun], refs: &References) -> (Vec<Check>, Vec<Why>) {
    let CaseKind::Calibration {
        table,
        test,
        platen_friction,
    } = case.kind
    else {
        return (Vec::new(), Vec::new());
    };
    // a block of the platen study or of the explicit cross-check: information rows, named by
    // its platen friction or its solver
    let platen = match (platen_friction, case.explicit_cross_check()) {
        (Some(mu), _) => format!(", platens with Coulomb friction μ_p = {mu}"),
        (None, true) => EXPLICIT_LABEL.to_string(),
        (None, false) => String::new(),
    };
    let info_only = !platen.is_empty();
    let rows = refs.macro_table(table);
    let src = table.macro_label();
    let section = table.section();
    let commands: Vec<String> = runs.iter().map(|r| r.command.clone()).collect();
    let test_name = match test {
        BlockTest::Tension => "tension",
        BlockTest::Compression => "compression",
    };
    let mut out = Vec::new();
    let mut why = Vec::new();
    // elastic constants: from the tension block for Table 1 (its compression block is the same
    // packing), from the compression block for Table 3 (the only one)
    let elastic_here = !info_only
        && matches!(
            (table, test),
            (Table::One, BlockTest::Tension) | (Table::Three, _)
        );
    if elastic_here {
        let lin: Vec<(u64, Result<LinearMacro, String>)> = runs
            .iter()
            .map(|r| {
                let m = r
                    .scenario
                    .as_ref()
                    .ok_or_else(|| r.status())
                    .and_then(linear_macro);
                (r.seed, m)
            })
            .collect();
        let e: Vec<(u64, Result<f64, String>)> = lin
            .iter()
            .map(|(s, m)| (*s, m.as_ref().map(|m| m.e_gpa).map_err(Clone::clone)))
            .collect();
        let nu: Vec<(u64, Result<f64, String>)> = lin
            .iter()
            .map(|(s, m)| (*s, m.as_ref().map(|m| m.nu).map_err(Clone::clone)))
            .collect();
        if let Some(e_ref) = macro_value(rows, "E") {
            let (m, d) = aggregate(&e, "GPa", 2);
            let c = Check::new(
                &section,
                &format!("E, linear solve of the {test_name} block (plate displacement / height)"),
                "GPa",
                Target::Within {
                    reference: e_ref,
                    tolerance: TOL_E,
                },
                src,
                m,
            )
            .with_detail(d)
            .with_commands(commands.clone());
            why.extend(why_modulus(&c, e_ref, case, runs));
            out.push(c);
        }
        if let Some(nu_ref) = macro_value(rows, "nu") {
            let (m, d) = aggregate(&nu, "", 3);
            let c = Check::new(
                &section,
                &format!("ν, linear solve of the {test_name} block (mid-height gauges)"),
                "",
                Target::Within {
                    reference: nu_ref,
                    tolerance: TOL_NU,
                },
                &format!("{src} (tolerance ours)"),
                m,
            )
            .with_detail(d)
            .with_commands(commands.clone());
            if matches!(c.verdict, super::check::Verdict::Miss) {
                why.push(Why::new(
                    &c,
                    "ν is an elastic property of the contact network alone (packing and the ratio k_s/k_n of Eqs. 6–7 \
                     set by ν_c), measured by a linear solve: no solver or softening is involved.",
                ));
            }
            out.push(c);
        }
    }
    // initial slope of the run (cross-check of the linear solve)
    if let Some(e_ref) = macro_value(rows, "E") {
        let e: Vec<(u64, Result<f64, String>)> =
            runs.iter().map(|r| (r.seed, slope_modulus(r))).collect();
        let (m, d) = aggregate(&e, "GPa", 2);
        out.push(
            Check::new(
                &section,
                &format!("E, initial slope of the {test_name} run (first step){platen}"),
                "GPa",
                Target::Info,
                &format!("{src}: {e_ref} GPa"),
                m,
            )
            .with_detail(d)
            .with_commands(commands.clone()),
        );
    }
    // strength
    let (q, tol, label) = match test {
        BlockTest::Tension => ("sigma_t", TOL_SIGMA_T, "σ_t = P_max / (b t)"),
        BlockTest::Compression => ("sigma_c", TOL_SIGMA_C, "σ_c = P_max / (b t)"),
    };
    if let Some(s_ref) = macro_value(rows, q) {
        let s: Vec<(u64, Result<f64, String>)> =
            runs.iter().map(|r| (r.seed, peak_stress(r))).collect();
        let (m, d) = aggregate(&s, "MPa", 2);
        let c = if info_only {
            let why_info = if platen_friction.is_some() {
                "the paper does not say how its platens hold the block; the target row above uses \
                 the bonded ties of SPEC §3.4"
            } else {
                "the target row above is the implicit run's"
            };
            Check::new(
                &section,
                &format!("{label}{platen}"),
                "MPa",
                Target::Info,
                &format!("{src}: {s_ref} MPa ({why_info})"),
                m,
            )
        } else {
            let tsrc = if test == BlockTest::Tension {
                src.to_string()
            } else {
                format!("{src} (tolerance ours)")
            };
            Check::new(
                &section,
                label,
                "MPa",
                Target::Within {
                    reference: s_ref,
                    tolerance: tol,
                },
                &tsrc,
                m,
            )
        }
        .with_detail(d)
        .with_commands(commands.clone());
        why.extend(why_strength(&c, rows, runs, test, table));
        out.push(c);
        if test == BlockTest::Compression {
            let f: Vec<(u64, Result<f64, String>)> = runs
                .iter()
                .map(|r| (r.seed, first_failure_stress(r)))
                .collect();
            let (m, d) = aggregate(&f, "MPa", 2);
            out.push(
                Check::new(
                    &section,
                    &format!(
                        "σ at the first failure (the running maximum where the load first falls {:.0} % below it){platen}",
                        100.0 * FIRST_FAILURE_DROP
                    ),
                    "MPa",
                    Target::Info,
                    &format!(
                        "{src}: σ_c = {s_ref} MPa; equal to σ_c where the first failure is the \
                         collapse, below it where the block stands after its first jump and carries more"
                    ),
                    m,
                )
                .with_detail(d)
                .with_commands(commands.clone()),
            );
        }
    }
    // fracture energy of the tension test
    if test == BlockTest::Tension {
        if let Some(g_ref) = macro_value(rows, "G_t") {
            let g: Vec<(u64, Result<f64, String>)> =
                runs.iter().map(|r| (r.seed, fracture_energy(r))).collect();
            let (m, mut d) = aggregate(&g, "N/m", 1);
            let jumped: Vec<String> = runs
                .iter()
                .filter_map(|r| {
                    let (n, e) = super::metrics::jumps(&r.records);
                    (n > 0).then(|| {
                        format!(
                            "seed {}: {n} dynamic jump step(s), damping took {e:.3} J (not in G_t)",
                            r.seed
                        )
                    })
                })
                .collect();
            if !jumped.is_empty() {
                d.push_str(&format!("; {}", jumped.join("; ")));
            }
            let label = format!("G_t = dissipated energy / (b t){platen}");
            let c = if info_only {
                Check::new(
                    &section,
                    &label,
                    "N/m",
                    Target::Info,
                    &format!("{src}: {g_ref} N/m (the target row above is the implicit run's)"),
                    m,
                )
            } else {
                Check::new(
                    &section,
                    &label,
                    "N/m",
                    Target::Within {
                        reference: g_ref,
                        tolerance: TOL_G_T,
                    },
                    &format!("{src} (tolerance ours)"),
                    m,
                )
            }
            .with_detail(d)
            .with_commands(commands.clone());
            if !info_only {
                why.extend(why_fracture_energy(&c, runs));
            }
            out.push(c);
            // the area under the curve a plate-controlled test records
            let w: Vec<(u64, Result<f64, String>)> = runs
                .iter()
                .map(|r| (r.seed, plate_work(r).map(|p| p.g_n_per_m)))
                .collect();
            let (m, mut d) = aggregate(&w, "N/m", 1);
            let split: Vec<String> = runs
                .iter()
                .filter_map(|r| plate_work(r).ok().map(|p| format!("seed {}: {p}", r.seed)))
                .collect();
            if !split.is_empty() {
                d.push_str(&format!("; {}", split.join("; ")));
            }
            out.push(
                Check::new(
                    &section,
                    &format!(
                        "work of fracture under plate control / (b t): the area under the curve of a \
                         monotonic plate displacement (no snap-back: the load drops at the peak \
                         displacement){platen}"
                    ),
                    "N/m",
                    Target::Info,
                    &format!(
                        "{src}: G_t = {g_ref} N/m, if the paper's G_t is the area under its curve (its \
                         runs are explicit, the plate at a prescribed velocity; the paper does not say \
                         how it measured G_t)"
                    ),
                    m,
                )
                .with_detail(d)
                .with_commands(commands),
            );
        }
    }
    (out, why)
}

/// Suffix of the rows of the explicit cross-check ([`super::cases::explicit_cases`]).
pub const EXPLICIT_LABEL: &str = ", explicit solver (the paper's method, SPEC §6)";

/// The energies of a softened tension run under plate control ([`plate_work`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateWork {
    /// Work of fracture under plate control over the section (N/m).
    pub g_n_per_m: f64,
    /// Work of fracture under plate control (J, [`super::metrics::work_under_plate_control`]).
    pub work_j: f64,
    /// The run's external work along its own path, at its peak and at its end (J).
    pub work_at_peak_j: f64,
    pub work_at_end_j: f64,
    /// Energy stored at the peak and at the end, dissipated by the contacts at the end (J).
    pub stored_at_peak_j: f64,
    pub stored_at_end_j: f64,
    pub dissipated_j: f64,
}

impl PlateWork {
    /// What a plate-controlled test loses in its drop: the work it does less what the contacts
    /// dissipate and what is still stored at the end (J).
    pub fn lost_in_the_drop_j(&self) -> f64 {
        self.work_j - self.dissipated_j - self.stored_at_end_j
    }
}

impl std::fmt::Display for PlateWork {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.3} J under plate control = {:.3} J dissipated by the contacts + {:.3} J stored at the end + \
             {:.3} J lost in the drop; along its own path the run's work is {:.3} J at the peak (stored \
             {:.3} J) and {:.3} J at the end",
            self.work_j,
            self.dissipated_j,
            self.stored_at_end_j,
            self.lost_in_the_drop_j(),
            self.work_at_peak_j,
            self.stored_at_peak_j,
            self.work_at_end_j
        )
    }
}

/// The work of fracture under plate control of a tension run that softened (as
/// [`fracture_energy`]), with the energies at its peak and end.
fn plate_work(run: &SeedRun) -> Result<PlateWork, String> {
    let (b, _, t) = geometry(run).ok_or_else(|| run.status())?;
    fracture_energy(run)?;
    let peak = run
        .records
        .iter()
        .max_by(|a, b| a.load_kn.total_cmp(&b.load_kn))
        .ok_or_else(|| run.status())?;
    let last = run.records.last().ok_or_else(|| run.status())?;
    let work_j = super::metrics::work_under_plate_control(&run.records);
    Ok(PlateWork {
        g_n_per_m: fracture_energy_n_per_m(work_j, b, t),
        work_j,
        work_at_peak_j: peak.external_work_j,
        work_at_end_j: last.external_work_j,
        stored_at_peak_j: peak.stored_j,
        stored_at_end_j: last.stored_j,
        dissipated_j: last.dissipated_j,
    })
}

/// Why the modulus missed: the elastic network (coordination number, E/E_c of the paper).
fn why_modulus(c: &Check, e_ref: f64, case: &Case, runs: &[&SeedRun]) -> Option<Why> {
    if !matches!(c.verdict, super::check::Verdict::Miss) {
        return None;
    }
    let m = c.measured.value()?;
    let e_c = runs
        .iter()
        .find_map(|r| r.scenario.as_ref())
        .map(|s| s.concrete.e_gpa)?;
    let coordination: Vec<String> = runs
        .iter()
        .filter_map(|r| r.summary.as_ref())
        .filter(|s| s.particles > 0)
        .map(|s| format!("{:.2}", 2.0 * s.contacts as f64 / s.particles as f64))
        .collect();
    Some(Why::new(
        c,
        &format!(
            "{}: E is {:+.1} % off the paper's. It comes from a linear solve, so it is set by the elastic contact \
             network alone (packing density and connectivity, contact stiffnesses of Eqs. 6–7, plate ties): \
             E/E_c = {:.3} here against {:.3} in the paper (E_c = {e_c} GPa); mean coordination number \
             2·contacts/particles = {} (interior contacts per particle, plates excluded). A stiffness deficit of \
             the generated network, not of the solver; the paper's micro-properties are not changed to hide it.",
            case.id,
            100.0 * deviation(m, e_ref),
            m / e_c,
            e_ref / e_c,
            if coordination.is_empty() { "n/a".to_string() } else { coordination.join(", ") }
        ),
    ))
}

/// Why a strength missed: split the deviation into the run's initial modulus and its peak
/// strain (σ = E ε at the peak when the response stays near-linear to it).
fn why_strength(
    c: &Check,
    rows: &[super::reference::MacroProperty],
    runs: &[&SeedRun],
    test: BlockTest,
    table: Table,
) -> Option<Why> {
    match &c.verdict {
        super::check::Verdict::NoData(reason) => Some(Why::new(
            c,
            &format!("The peak was not measured: {reason}."),
        )),
        super::check::Verdict::Miss => {
            let m = c.measured.value()?;
            let s_ref = match &c.target {
                Target::Within { reference, .. } => *reference,
                _ => return None,
            };
            let e_ref = macro_value(rows, "E")?;
            let mean = |v: Vec<f64>| {
                if v.is_empty() {
                    None
                } else {
                    Some(v.iter().sum::<f64>() / v.len() as f64)
                }
            };
            let eps = mean(
                runs.iter()
                    .filter_map(|r| {
                        let (_, h, _) = geometry(r)?;
                        super::metrics::peak(&r.records).map(|(_, d)| d / h)
                    })
                    .collect(),
            )?;
            let e_run = mean(runs.iter().filter_map(|r| slope_modulus(r).ok()).collect())?;
            let eps_ref = s_ref / (e_ref * 1e3);
            let nonlinear = m / (e_run * 1e3 * eps);
            Some(Why::new(
                c,
                &format!(
                    "The strength is {:+.1} % off. It factors as σ = E · ε_peak · f: the initial modulus of \
                     the run E = {:.2} GPa is {:+.1} % off the paper's (the contact network, see E); the strain at \
                     the peak (plate displacement / height) {:.3e} is {:+.1} % off the paper's σ/E = {:.3e} (when \
                     the contacts start to fail: the Mohr–Coulomb criterion with tension cut-off of Fig. 3 and how \
                     failure spreads before the peak); f = σ/(E ε_peak) = {:.3} is the pre-peak non-linearity.{}{}",
                    100.0 * deviation(m, s_ref),
                    e_run,
                    100.0 * deviation(e_run, e_ref),
                    eps,
                    100.0 * deviation(eps, eps_ref),
                    eps_ref,
                    nonlinear,
                    standing_after_first_failure(runs, s_ref),
                    if test == BlockTest::Compression && table == Table::One {
                        " The platens are tied to the block in shear (SPEC §3.4): they hold its ends \
                         against lateral expansion as glued platens would; the rows on platens with \
                         Coulomb friction μ_p below measure how much of σ_c that end restraint \
                         decides, seed by seed."
                    } else {
                        ""
                    }
                ),
            ))
        }
        _ => None,
    }
}

/// The seeds whose block stood after its first failure and carried more (their maximum more
/// than [`FIRST_FAILURE_DROP`] above the first failure), as a sentence for the why-note of σ (empty when none did).
fn standing_after_first_failure(runs: &[&SeedRun], s_ref: f64) -> String {
    let standing: Vec<String> = runs
        .iter()
        .filter_map(|r| {
            let first = first_failure_stress(r).ok()?;
            let peak = peak_stress(r).ok()?;
            (peak > (1.0 + FIRST_FAILURE_DROP) * first).then(|| {
                format!(
                    "seed {} first fails at {:.1} MPa ({:+.1} % of the paper's) and stands, then carries {:.1} MPa",
                    r.seed,
                    first,
                    100.0 * deviation(first, s_ref),
                    peak
                )
            })
        })
        .collect();
    if standing.is_empty() {
        String::new()
    } else {
        format!(
            " Not every block collapses at its first failure: {}. The branch after a snap-through is \
             the one the jump's damped relaxation settles on (a static equilibrium either way); the \
             first-failure row compares the seeds on the same event.",
            standing.join("; ")
        )
    }
}

/// The part of a G_t miss that is the snap-back of the block (empty when no run snapped back):
/// the energy a plate-controlled test loses in its drop, against the gap between `g` (N/m, the
/// dissipated energy) and the paper's `g_ref`.
fn why_snap_back(runs: &[&SeedRun], g: f64, g_ref: f64) -> String {
    let works: Vec<(u64, PlateWork)> = runs
        .iter()
        .filter_map(|r| plate_work(r).ok().map(|p| (r.seed, p)))
        .collect();
    let snapped: Vec<String> = works
        .iter()
        .filter(|(_, p)| p.stored_at_peak_j > p.dissipated_j)
        .map(|(seed, p)| {
            format!(
                "seed {seed}: {:.3} J stored at the peak against {:.3} J dissipated; its work falls from {:.3} to {:.3} J",
                p.stored_at_peak_j, p.dissipated_j, p.work_at_peak_j, p.work_at_end_j
            )
        })
        .collect();
    if snapped.is_empty() {
        return String::new();
    }
    let g_plate = works.iter().map(|(_, p)| p.g_n_per_m).sum::<f64>() / works.len() as f64;
    format!(
        " The block also snaps back: at its peak it stores more elastic energy than its crack dissipates to \
         the end, and along the static path the implicit solver follows the difference goes back to the plate \
         ({}). A test or an explicit run at a prescribed plate displacement cannot follow that branch: its load \
         drops at the peak displacement and the difference goes into the motion of the drop and the damping. \
         The area under such a curve, the work of fracture under plate control of the next row, is {g_plate:.1} \
         N/m ({:+.1} % of the paper's). If the paper's G_t is that area (it does not say how it measured G_t; \
         its runs are explicit, the plate at a prescribed velocity), {:.0} % of the gap is the energy lost in \
         the drop, not the crack; the explicit cross-check rows below run the same blocks by the paper's method.",
        snapped.join("; "),
        100.0 * (g_plate / g_ref - 1.0),
        100.0 * (g_plate - g) / (g_ref - g)
    )
}

/// Why G_t is missing or missed: the state of the runs that did not soften, and the energy
/// against the contact fracture energy.
fn why_fracture_energy(c: &Check, runs: &[&SeedRun]) -> Option<Why> {
    let unfinished: Vec<String> = runs
        .iter()
        .filter(|r| fracture_energy(r).is_err())
        .filter_map(|r| {
            let s = r.summary.as_ref()?;
            let last = r.records.last()?;
            Some(format!(
                "seed {}: {} steps ({} snap-back), last step size {:.2e} under {} control, load {:.1} kN \
                 after a peak of {:.1} kN, dissipated {:.4} J, stop_reason = {}",
                r.seed,
                s.steps,
                s.snap_back_steps,
                last.step_size,
                last.control,
                last.load_kn,
                s.peak_load_kn,
                last.dissipated_j,
                s.stop_reason
            ))
        })
        .collect();
    let mut text = String::new();
    if !unfinished.is_empty() {
        text.push_str(&format!(
            "The post-peak branch was not completed by the solver for {}, so its dissipated energy is only that \
             of the first part of the softening and is left out. ",
            unfinished.join("; ")
        ));
    }
    if let (super::check::Verdict::Miss, Some(g)) = (&c.verdict, c.measured.value()) {
        let g_ft = runs
            .iter()
            .find_map(|r| r.scenario.as_ref())
            .map(|s| s.concrete.gf_tension_n_per_m)?;
        let cracked: Vec<String> = runs
            .iter()
            .filter(|r| fracture_energy(r).is_ok())
            .filter_map(|r| {
                r.records.last().map(|l| {
                    format!(
                        "seed {}: {} damaged, {} broken",
                        r.seed, l.damaged_contacts, l.broken_contacts
                    )
                })
            })
            .collect();
        text.push_str(&format!(
            "G_t = {g:.1} N/m is {:.2} × the contact G_ft = {g_ft} N/m (the paper's G_t is {:.2} ×). The energy \
             is dissipated by the contacts of the crack ({}); a macro G_t well above G_ft needs many more \
             contacts to fail or to slip in friction around the crack (a tortuous, branched crack band) than \
             the single crack of this run.",
            g / g_ft,
            match c.target {
                Target::Within { reference, .. } => reference / g_ft,
                _ => f64::NAN,
            },
            cracked.join("; ")
        ));
        if let Target::Within { reference, .. } = c.target {
            text.push_str(&why_snap_back(runs, g, reference));
        }
    }
    if text.is_empty() {
        None
    } else {
        Some(Why::new(c, text.trim_end()))
    }
}

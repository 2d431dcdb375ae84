//! Bosco et al. (1990) three-point bending, paper §3.1 and Table 2: peak loads per seed against
//! the paper's numerical and experimental values, the stiffer post-cracking response of the
//! high-stiffness bond (K = 5), and the brittle-to-ductile transition between AE5 and AE8.

use super::cases::{Case, CaseKind, K_LOW};
use super::check::{aggregate, deviation, Check, Measured, Target, Verdict};
use super::metrics;
use super::reference::References;
use super::runs::SeedRun;
use super::Why;

/// Section title in the report.
pub const SECTION: &str = "Bosco et al. (1990) three-point bending — Table 2";
/// Targets of the brief for K = 0.001: 10 % of the paper's numerical peak, 15 % of the test.
pub const TOL_NUMERICAL: f64 = 0.10;
pub const TOL_EXPERIMENT: f64 = 0.15;
/// Deflection at which the two bond stiffnesses are compared after cracking (mm).
pub const COMPARE_AT_MM: f64 = 1.0;

/// Whether the paper reports a ductile response for a Table 2 case (§3.1, Fig. 10(f): "the
/// transition between brittle and plastic response occurs for a reinforcement ratio above 2Φ5").
pub fn expect_ductile(label: &str) -> bool {
    matches!(label, "AE8" | "AE10")
}

/// Elastic mid-span stiffness (N/mm) of a simply supported beam under a central load:
/// Euler–Bernoulli bending plus Timoshenko shear (κ = 5/6), `E` in MPa, lengths in mm.
pub fn beam_stiffness(e_mpa: f64, nu: f64, span: f64, depth: f64, thickness: f64) -> f64 {
    let i = thickness * depth.powi(3) / 12.0;
    let g = e_mpa / (2.0 * (1.0 + nu));
    let a_s = 5.0 / 6.0 * thickness * depth;
    1.0 / (span.powi(3) / (48.0 * e_mpa * i) + span / (4.0 * g * a_s))
}

/// Rigid-plastic flexural load (N) of a reinforced beam under a central load: every bar at
/// yield, `T = A_s f_y`, balanced by a rectangular stress block `a = T / (0.85 f_c b)` at the top,
/// lever arm `z = d − a/2`, `P_u = 4 T z / L` (`f_c` = the bond law's `fck_mpa`). `None` for a
/// plain beam or a loading without a span.
pub fn plastic_load(s: &crate::scenario::Scenario) -> Option<f64> {
    let span = s.loading.span_mm?;
    let (mut t, mut moment_about_top) = (0.0, 0.0);
    let mut fc = f64::INFINITY;
    for r in &s.reinforcement {
        let force = r.steel_area_mm2() * r.yield_mpa;
        t += force;
        moment_about_top += force * (s.specimen.depth_mm - r.y_mm);
        fc = fc.min(r.fck_mpa);
    }
    if t <= 0.0 {
        return None;
    }
    let a = t / (0.85 * fc * s.specimen.thickness_mm);
    Some(4.0 * (moment_about_top - t * a / 2.0) / span)
}

/// The peak load (kN) of a run, or why it does not count: a run that stopped while its load was
/// still rising (without completing) has no peak.
pub fn peak_of(run: &SeedRun) -> Result<f64, String> {
    let (p, from_peak) =
        super::calibration::from_peak(run).ok_or_else(|| format!("no steps; {}", run.status()))?;
    if run.completed() || super::calibration::peak_reached(run) {
        return Ok(p);
    }
    let lowest = from_peak.iter().map(|r| r.load_kn).fold(p, f64::min);
    if lowest < super::calibration::PEAK_DROP_SEEN * p {
        // a drop that re-hardened (a beam without stirrups as a tied arch after its first
        // diagonal crack): the maximum so far may still be passed
        Err(format!(
            "the run stopped after its load had fallen from its maximum so far ({p:.2} kN at \
             step {}) to {lowest:.2} kN ({:.3} of it, not below {}) and risen again to {:.2} kN; {}",
            from_peak[0].step,
            lowest / p,
            super::calibration::INCOMPLETE_POST_PEAK,
            run.records.last().map_or(p, |r| r.load_kn),
            run.status()
        ))
    } else {
        Err(format!(
            "the run stopped while the load was still at its maximum so far ({p:.2} kN); {}",
            run.status()
        ))
    }
}

/// The ductility ratio of a completed run.
fn ductility_of(run: &SeedRun) -> Result<f64, String> {
    if !run.completed() {
        return Err(run.status());
    }
    metrics::ductility_ratio(&run.records).ok_or_else(|| "no steps".to_string())
}

/// What carried the bending moment across the main crack in a `state` of a run (`peak` or
/// `end`), read from its `section.csv` (`output::section`): the shares of the section's moment
/// by interaction kind (bar joints, bar–particle interfaces, bonds in tension and in
/// compression, plate ties), where the cut lies, and the load at which the bar joints' moment
/// alone would hold a crack at mid-span. `None` without the table or its step's record.
pub fn section_reading(run: &SeedRun, state: &str) -> Option<String> {
    let rows: Vec<_> = match super::readback::read_section(&run.dir) {
        Ok(Some(rows)) => rows.into_iter().filter(|r| r.state == state).collect(),
        _ => return None,
    };
    let step = rows.first()?.step;
    let last = run.records.iter().find(|r| r.step == step)?;
    let sum = |prefix: &str, f: fn(&super::readback::SectionRow) -> f64| -> f64 {
        rows.iter()
            .filter(|r| r.group.starts_with(prefix))
            .map(f)
            .sum::<f64>()
            + 0.0 // (an empty sum is −0)
    };
    let share = |prefix: &str| sum(prefix, |r| r.share);
    let x_cut = rows.first()?.x_cut_mm;
    // where the cut lies, and the load at which the bar joints' moment alone would hold a crack
    // at mid-span (M = P L / 4)
    let place = match run
        .scenario
        .as_ref()
        .and_then(|s| Some((s.specimen.length_mm, s.loading.span_mm?)))
    {
        Some((length, span)) => {
            let m_bar = sum("bar_bar_", |r| r.moment_n_mm);
            format!(
                "cut {:.1} mm from mid-span; the bar joints' moment alone would hold a mid-span crack at {:.2} kN",
                (x_cut - 0.5 * length).abs(),
                4.0 * m_bar / span * 1e-3
            )
        }
        None => format!("cut at x = {x_cut:.1} mm"),
    };
    Some(format!(
        "seed {} at δ = {:.2} mm ({:.2} kN): bar joints {:.1} %, bar–particle interfaces {:.1} %, bonds in \
         tension {:.1} %, in compression {:.1} %, plate ties {:.1} % of the section's moment (closure {:.4}); {place}",
        run.seed,
        last.deflection_mm,
        last.load_kn,
        100.0 * share("bar_bar_"),
        100.0 * share("bar_particle_"),
        100.0 * share("particle_particle_tension"),
        100.0 * share("particle_particle_compression"),
        100.0 * share("plate_tie_"),
        share("interactions"),
    ))
}

/// Per-seed values of `f` over `runs`.
fn per_seed(
    runs: &[&SeedRun],
    f: impl Fn(&SeedRun) -> Result<f64, String>,
) -> Vec<(u64, Result<f64, String>)> {
    runs.iter().map(|r| (r.seed, f(r))).collect()
}

/// The first local peak of a run (see [`metrics::first_peak`]).
fn first_peak_of(run: &SeedRun) -> Result<f64, String> {
    metrics::first_peak(&run.records, FIRST_PEAK_DROP).ok_or_else(|| {
        format!(
            "the load never fell {:.0} % below its running maximum; {}",
            100.0 * FIRST_PEAK_DROP,
            run.status()
        )
    })
}

/// Relative drop that ends the first local peak.
const FIRST_PEAK_DROP: f64 = 0.02;

/// Checks and why-notes of one Bosco case.
pub fn case_checks(case: &Case, runs: &[&SeedRun], refs: &References) -> (Vec<Check>, Vec<Why>) {
    let CaseKind::Bosco { label, k } = &case.kind else {
        return (Vec::new(), Vec::new());
    };
    let k_name = if *k == K_LOW {
        "0.001".to_string()
    } else {
        format!("{k}")
    };
    let name = format!("{label}, K = {k_name}");
    let commands: Vec<String> = runs.iter().map(|r| r.command.clone()).collect();
    let mut out = Vec::new();
    let mut why = Vec::new();
    let stiffness = stiffness_check(&name, runs, refs, &commands);
    let row = refs.bosco(label);
    let (peak, detail) = aggregate(&per_seed(runs, peak_of), "kN", 2);
    let numerical = row.and_then(|r| {
        if *k == K_LOW {
            Some(r.p_num_k0001_kn)
        } else {
            r.p_num_k5_kn
        }
    });
    if let Some(p_num) = numerical {
        let c = Check::new(
            SECTION,
            &format!("{name}: peak load vs the paper's model"),
            "kN",
            Target::Within {
                reference: p_num,
                tolerance: TOL_NUMERICAL,
            },
            &format!(
                "Table 2, P_num(K = {k_name}){}",
                if *k == K_LOW { "" } else { " (tolerance ours)" }
            ),
            peak.clone(),
        )
        .with_detail(detail.clone())
        .with_commands(commands.clone());
        why.extend(why_peak(&c, runs, &stiffness));
        out.push(c);
    }
    if let (Some(r), true) = (row, *k == K_LOW) {
        let c = Check::new(
            SECTION,
            &format!("{name}: peak load vs the test"),
            "kN",
            Target::Within {
                reference: r.p_exp_kn,
                tolerance: TOL_EXPERIMENT,
            },
            "Table 2, P_exp (Bosco et al. 1990)",
            peak.clone(),
        )
        .with_detail(detail)
        .with_commands(commands.clone());
        why.extend(why_peak(&c, runs, &stiffness));
        out.push(c);
    }
    let (first, first_detail) = aggregate(&per_seed(runs, first_peak_of), "kN", 2);
    out.push(
        Check::new(
            SECTION,
            &format!("{name}: first local peak"),
            "kN",
            Target::Info,
            "the load where it first falls 2 % below its running maximum: the peak a \
             displacement-driven (explicit) run meets before it jumps over the snap-back that \
             the implicit path follows; compare Table 2",
            first,
        )
        .with_detail(first_detail)
        .with_commands(commands.clone()),
    );
    out.push(stiffness);
    if *k == K_LOW {
        let ductile = expect_ductile(label);
        let (m, mut d) = aggregate(&per_seed(runs, ductility_of), "", 2);
        // the closed-form plastic load and the paper's own ratio of this beam's peak to the
        // plain beam's, to read the ratio against
        let p_u = runs
            .iter()
            .find_map(|r| r.scenario.as_ref())
            .and_then(plastic_load);
        let paper_ratio = match (row, refs.bosco("AE0")) {
            (Some(r), Some(r0)) if r0.p_num_k0001_kn > 0.0 && *label != "AE0" => {
                Some((r.p_num_k0001_kn, r0.p_num_k0001_kn))
            }
            _ => None,
        };
        let mut context = String::new();
        if let Some(p_u) = p_u {
            context.push_str(&format!(
                " The bar's rigid-plastic load 4 A_s f_y (d − a/2) / L is {:.2} kN.",
                p_u * 1e-3
            ));
        }
        if let Some((p, p0)) = paper_ratio {
            context.push_str(&format!(
                " The paper's own Table 2 puts this beam's peak at {p} kN against {p0} kN for the plain \
                 beam AE0 (ratio {:.2}).",
                p / p0
            ));
        }
        if let Some(p_u) = p_u {
            d.push_str(&format!("; plastic load {:.2} kN", p_u * 1e-3));
        }
        // what carries the moment across the main crack at the end (`section.csv`)
        let sections: Vec<String> = runs
            .iter()
            .filter_map(|r| section_reading(r, "end"))
            .collect();
        if !sections.is_empty() {
            d.push_str(&format!(
                "; section at the end (section.csv): {}",
                sections.join("; ")
            ));
            context.push_str(&format!(
                " What carries the moment across the main crack at the end (section.csv; the moments about the \
                 top fibre at the cut, as shares of P/2 · (x_cut − x_support)): {}. A final load above the bar's \
                 own capacity at mid-span comes from what the yield of the bar joints does not limit: a crack off \
                 mid-span (the same moment needs a larger load there), the bar–particle interfaces of the segment \
                 the crack crosses and the bonds' tension.",
                sections.join("; ")
            ));
        }
        let c = Check::new(
            SECTION,
            &format!(
                "{name}: final load / cracking load ({})",
                if ductile { "ductile" } else { "brittle" }
            ),
            "",
            if ductile {
                Target::AtLeast(1.0)
            } else {
                Target::Below(1.0)
            },
            "§3.1, Fig. 10(f): brittle up to 2Φ5, ductile above",
            m,
        )
        .with_detail(d)
        .with_commands(commands);
        if !matches!(c.verdict, Verdict::Pass) {
            why.push(Why::new(
                &c,
                &format!(
                    "{}. Cracking load = the running maximum when the load first drops {:.0} % below it; a brittle beam \
                     never recovers it, a ductile one carries it to the maximum deflection once the bar takes the \
                     tension.{context}",
                    match &c.verdict {
                        Verdict::NoData(r) => format!("The response was not followed to the end: {r}"),
                        _ => "The steel did not reproduce the paper's response class".to_string(),
                    },
                    100.0 * metrics::CRACKING_DROP
                ),
            ));
        }
        out.push(c);
    }
    (out, why)
}

/// Initial stiffness of the runs against beam theory with the Table 1(b) modulus (information).
fn stiffness_check(name: &str, runs: &[&SeedRun], refs: &References, commands: &[String]) -> Check {
    let k: Vec<(u64, Result<f64, String>)> = per_seed(runs, |r| {
        let first = r
            .records
            .iter()
            .find(|x| x.deflection_mm > 0.0)
            .ok_or_else(|| r.status())?;
        Ok(first.load_kn / first.deflection_mm)
    });
    let (m, mut d) = aggregate(&k, "kN/mm", 1);
    let e = super::reference::macro_value(&refs.table1b, "E");
    let nu = super::reference::macro_value(&refs.table1b, "nu");
    let geom = runs.iter().find_map(|r| r.scenario.as_ref()).and_then(|s| {
        Some((
            s.loading.span_mm?,
            s.specimen.depth_mm,
            s.specimen.thickness_mm,
        ))
    });
    let mut source = "beam theory".to_string();
    if let (Some(e), Some(nu), Some((span, h, t))) = (e, nu, geom) {
        let kb = beam_stiffness(e * 1e3, nu, span, h, t) / 1e3;
        source = format!("beam theory with Table 1(b) E, ν: {kb:.1} kN/mm");
        if let Some(v) = m.value() {
            d.push_str(&format!(
                "; {:+.0} % of beam theory",
                100.0 * deviation(v, kb)
            ));
        }
    }
    Check::new(
        SECTION,
        &format!("{name}: initial stiffness"),
        "kN/mm",
        Target::Info,
        &source,
        m,
    )
    .with_detail(d)
    .with_commands(commands.to_vec())
}

/// Why a peak is missing or missed.
fn why_peak(c: &Check, runs: &[&SeedRun], stiffness: &Check) -> Option<Why> {
    match &c.verdict {
        Verdict::NoData(r) => Some(Why::new(
            c,
            &format!("The solver did not follow the response through its peak: {r}."),
        )),
        Verdict::Miss => {
            let m = c.measured.value()?;
            let Target::Within { reference, .. } = c.target else {
                return None;
            };
            let incomplete: Vec<String> = runs
                .iter()
                .filter(|r| !r.completed())
                .map(|r| format!("seed {}: {}", r.seed, r.status()))
                .collect();
            Some(Why::new(
                c,
                &format!(
                    "The mean peak is {:+.1} % off. {} Initial stiffness {} ({}). The cracking peak is set by the \
                     contact strengths and the network (compare the calibration σ_t); the reinforced peaks add the bar \
                     yield force and the bond stiffness K through the lever arm.{}{}",
                    100.0 * deviation(m, reference),
                    if incomplete.is_empty() {
                        "All runs completed.".to_string()
                    } else {
                        format!("Runs not completed: {}.", incomplete.join("; "))
                    },
                    stiffness.measured.value().map(|v| format!("{v:.1} kN/mm")).unwrap_or_else(|| "n/a".into()),
                    stiffness.detail,
                    match runs.iter().find_map(|r| r.scenario.as_ref()).and_then(plastic_load) {
                        Some(p_u) => format!(
                            " The bar's rigid-plastic load 4 A_s f_y (d − a/2) / L is {:.2} kN: the measured peak is {:+.0} % \
                             from it, the target {:+.0} % (a section with an open crack carries no more than that; a \
                             peak above it needs concrete tension across the crack, a cracking load above it is the \
                             cracking peak itself).",
                            p_u * 1e-3,
                            100.0 * deviation(m, p_u * 1e-3),
                            100.0 * deviation(reference, p_u * 1e-3)
                        ),
                        None => String::new(),
                    },
                    {
                        let at_peak: Vec<String> =
                            runs.iter().filter_map(|r| section_reading(r, "peak")).collect();
                        if at_peak.is_empty() {
                            String::new()
                        } else {
                            format!(
                                " What carried the moment across the main crack at the peak (section.csv; moments about \
                                 the top fibre at the cut, as shares of P/2 · (x_cut − x_support)): {}.",
                                at_peak.join("; ")
                            )
                        }
                    }
                ),
            ))
        }
        _ => None,
    }
}

/// K = 5 against K = 0.001 after cracking for one Table 2 label: the mean load at
/// [`COMPARE_AT_MM`] when every run got there, else the mean work up to the smallest final
/// deflection of the runs (the two bonds are compared over the same deflection range).
pub fn bond_comparison(label: &str, low: &[&SeedRun], high: &[&SeedRun]) -> Check {
    let name = format!("{label}: K = 5 over K = 0.001 after cracking");
    let commands: Vec<String> = low.iter().chain(high).map(|r| r.command.clone()).collect();
    let source = "§3.1, Fig. 10: K = 5 gives a stiffer response after cracking (compared at 1 mm, which must be \
                  1.5 times past the deflection where every run has lost 10 % of its initial stiffness; until \
                  session 11, past its first 10 % load drop, which a K = 5 beam may first show at its collapse)";
    let all: Vec<&&SeedRun> = low.iter().chain(high).collect();
    if let Some(r) = all.iter().find(|r| r.records.is_empty()) {
        let m = Measured::Missing(format!(
            "seed {} of {} has no steps: {}",
            r.seed,
            r.case_id,
            r.status()
        ));
        return Check::new(SECTION, &name, "", Target::AtLeast(1.0), source, m)
            .with_commands(commands);
    }
    let reach = all
        .iter()
        .map(|r| metrics::max_deflection(&r.records))
        .fold(f64::INFINITY, f64::min);
    // where every run has cracked: its response has left the initial elastic line (decision,
    // session 11: it was the first drop of 10 % below the running maximum, which a K = 5 beam
    // may first show at its final collapse — AE10 K = 5 seed 1 at 1.37 mm, its maximum — and the
    // comparison at 1 mm was then refused as "too close to cracking")
    let cracked = all
        .iter()
        .filter_map(|r| {
            metrics::stiffness_loss_point(&r.records, metrics::CRACKED_STIFFNESS_LOSS)
                .or_else(|| metrics::peak(&r.records))
        })
        .map(|p| p.1)
        .fold(0.0, f64::max);
    let mean = |runs: &[&SeedRun], f: &dyn Fn(&SeedRun) -> Option<f64>| -> Option<f64> {
        let v: Vec<f64> = runs.iter().filter_map(|r| f(r)).collect();
        if v.len() == runs.len() && !v.is_empty() {
            Some(v.iter().sum::<f64>() / v.len() as f64)
        } else {
            None
        }
    };
    let (what, lo, hi) = if reach >= COMPARE_AT_MM {
        let f = |r: &SeedRun| metrics::load_at_deflection(&r.records, COMPARE_AT_MM);
        (
            format!("load at δ = {COMPARE_AT_MM} mm"),
            mean(low, &f),
            mean(high, &f),
        )
    } else {
        let f = move |r: &SeedRun| metrics::work_up_to(&r.records, reach);
        (
            format!("work up to δ = {reach:.3} mm (the smallest final deflection)"),
            mean(low, &f),
            mean(high, &f),
        )
    };
    // the deflection the bonds are compared at must be well past cracking
    let at = reach.min(COMPARE_AT_MM);
    let m = match (lo, hi) {
        _ if at < 1.5 * cracked => Measured::Missing(format!(
            "the comparison at δ = {at:.3} mm is too close to the cracking deflection {cracked:.3} mm (the runs end at {reach:.3} mm) to compare post-cracking responses"
        )),
        (Some(l), Some(h)) if l > 0.0 => Measured::Value(h / l),
        _ => Measured::Missing(format!("{what} not available for every run")),
    };
    let detail = match (lo, hi) {
        (Some(l), Some(h)) => {
            format!("{what}: K = 0.001 {l:.3}, K = 5 {h:.3} (kN or J, mean over seeds)")
        }
        _ => what,
    };
    let detail = format!(
        "{detail}; cracked (every run {:.0} % below its initial stiffness) by δ = {cracked:.3} mm",
        100.0 * metrics::CRACKED_STIFFNESS_LOSS
    );
    Check::new(SECTION, &name, "", Target::AtLeast(1.0), source, m)
        .with_detail(detail)
        .with_commands(commands)
}

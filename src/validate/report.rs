//! The markdown report: summary, one table per section (target, measured value, verdict,
//! reproducing commands) with the case figures embedded by relative path, the why-notes, and
//! the table of runs.

use super::check::{deviation, Check, Measured, Target, Verdict};
use super::{RunRow, ValidateError, ValidationReport};
use std::path::{Component, Path, PathBuf};

/// A number with `digits` significant digits (plain notation for ordinary magnitudes).
pub fn fmt_num(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..=6).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1), v);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{v:.decimals$}")
}

/// A reference number as given (up to 4 significant digits, trailing zeros dropped).
pub fn fmt_ref(v: f64) -> String {
    let s = fmt_num(v, 4);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The target as text, e.g. `34.7 GPa ± 10 %`, `< 1`, `20 – 70 °`, `—`.
pub fn fmt_target(t: &Target, unit: &str) -> String {
    let u = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    match t {
        Target::Within {
            reference,
            tolerance,
        } => format!("{}{u} ± {:.0} %", fmt_ref(*reference), 100.0 * tolerance),
        Target::Below(b) => format!("< {}{u}", fmt_ref(*b)),
        Target::AtLeast(b) => format!("≥ {}{u}", fmt_ref(*b)),
        Target::Between(lo, hi) => format!("{} – {}{u}", fmt_ref(*lo), fmt_ref(*hi)),
        Target::Info => "—".into(),
    }
}

/// The measured value as text, with its deviation for a relative target.
pub fn fmt_measured(c: &Check) -> String {
    match &c.measured {
        Measured::Missing(_) => "—".into(),
        Measured::Value(v) => {
            let u = if c.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", c.unit)
            };
            match c.target {
                Target::Within { reference, .. } => {
                    format!(
                        "{}{u} ({:+.1} %)",
                        fmt_num(*v, 4),
                        100.0 * deviation(*v, reference)
                    )
                }
                _ => format!("{}{u}", fmt_num(*v, 4)),
            }
        }
    }
}

/// Text safe inside a markdown table cell.
pub fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// The verdict as printed: bold for PASS and MISS, with the reason for NO DATA.
pub fn fmt_verdict(v: &Verdict) -> String {
    match v {
        Verdict::Pass => "**PASS**".into(),
        Verdict::Miss => "**MISS**".into(),
        Verdict::NoData(r) => format!("NO DATA: {r}"),
        Verdict::Info => "info".into(),
    }
}

/// Absolute form of a path (against the current directory), lexically normalised.
fn absolute(p: &Path) -> PathBuf {
    let abs = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

/// Path of `to` relative to the directory `from` (both made absolute first); for the links of
/// the report. Uses `/` separators.
pub fn relative_path(from: &Path, to: &Path) -> String {
    let (f, t) = (absolute(from), absolute(to));
    let fc: Vec<Component> = f.components().collect();
    let tc: Vec<Component> = t.components().collect();
    let common = fc.iter().zip(&tc).take_while(|(a, b)| a == b).count();
    let mut parts: Vec<String> = vec!["..".to_string(); fc.len() - common];
    parts.extend(
        tc[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().to_string()),
    );
    if parts.is_empty() {
        ".".into()
    } else {
        parts.join("/")
    }
}

/// One table row of a check.
fn check_row(c: &Check) -> String {
    let commands = if c.commands.is_empty() {
        "—".to_string()
    } else {
        c.commands
            .iter()
            .map(|s| format!("`{}`", cell(s)))
            .collect::<Vec<_>>()
            .join("<br>")
    };
    format!(
        "| {} | {} ({}) | {} | {} | {} | {} |\n",
        cell(&c.quantity),
        cell(&fmt_target(&c.target, &c.unit)),
        cell(&c.target_source),
        cell(&fmt_measured(c)),
        cell(&fmt_verdict(&c.verdict)),
        if c.detail.is_empty() {
            "—".to_string()
        } else {
            cell(&c.detail)
        },
        commands
    )
}

/// The builds that wrote `runs` (`summary.json` `rcdem_build`) and how many runs each, the
/// most frequent first (ties by name); runs without a recorded build are left out.
pub fn builds_of(runs: &[RunRow]) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    for x in runs.iter().filter(|x| !x.build.is_empty()) {
        let b = x.build.as_str();
        match out.iter_mut().find(|(k, _)| k == b) {
            Some((_, n)) => *n += 1,
            None => out.push((b.to_string(), 1)),
        }
    }
    out.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    out
}

/// A wall time in seconds below two minutes, in minutes above.
pub fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else {
        format!("{:.1} min", s / 60.0)
    }
}

/// Sections in order of first appearance among the checks.
fn sections(r: &ValidationReport) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for s in r
        .checks
        .iter()
        .map(|c| &c.section)
        .chain(r.figures.iter().map(|f| &f.section))
        .chain(r.summary_figures.iter().map(|f| &f.section))
    {
        if !out.contains(s) {
            out.push(s.clone());
        }
    }
    out
}

/// The whole report as markdown; links are relative to `report_dir`.
pub fn render(r: &ValidationReport, report_dir: &Path) -> String {
    let mut s = String::new();
    if r.quick {
        s.push_str("# rcdem validation report — QUICK (subset)\n\n");
        s.push_str(&format!(
            "> **Quick validation**: only the cases {} with seed {}; the full validation is `rcdem validate`. \
             Numbers from one seed carry no spread.\n\n",
            r.cases.iter().map(|c| format!("`{c}`")).collect::<Vec<_>>().join(", "),
            r.seeds.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ")
        ));
    } else {
        s.push_str("# rcdem validation report\n\n");
    }
    let flags = format!(
        "{}{}",
        if r.quick { " --quick" } else { "" },
        r.only
            .iter()
            .map(|c| format!(" --case {c}"))
            .collect::<String>()
    );
    s.push_str(&format!(
        "Generated by `rcdem validate{}` (rcdem {}{}): {} cases × seeds {} = {} runs, wall time {}. \
         The scenarios of `scenarios/` are run unchanged except for the seed (and the solver of the explicit \
         cross-check, `--solver explicit`), with the paper's micro-properties (Tables 1(a), 3(a)); nothing is tuned. Every number is the mean over the seeds unless a seed is named.\n\n",
        flags,
        env!("CARGO_PKG_VERSION"),
        r.revision.as_ref().map(|v| format!(", source tree `{v}`")).unwrap_or_default(),
        r.cases.len(),
        r.seeds.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", "),
        r.runs.len(),
        duration(r.wall_s)
    ));
    let reused = r.runs.iter().filter(|x| x.reused).count();
    let compute = r
        .runs
        .iter()
        .filter_map(|x| x.wall_s)
        .fold(0.0, |a, b| a + b);
    s.push_str(&format!(
        "Compute time of the runs (sum of their `summary.json` `wall_s`): {:.1} min",
        compute / 60.0
    ));
    if reused > 0 {
        s.push_str(&format!(
            "; {reused} of the {} runs were read back from the run folders of an earlier validation rather than \
             run again (the source tree named above is the one that wrote this report)",
            r.runs.len()
        ));
    }
    s.push_str(".\n\n");
    let builds = builds_of(&r.runs);
    if !builds.is_empty() {
        s.push_str(&format!(
            "The runs were written by {} ({}{}; the runs table names each run's).\n\n",
            if builds.len() == 1 {
                "one build"
            } else {
                "these builds"
            },
            builds
                .iter()
                .map(|(b, n)| format!("`{b}`: {n} run{}", if *n == 1 { "" } else { "s" }))
                .collect::<Vec<_>>()
                .join(", "),
            match r.runs.iter().filter(|x| x.build.is_empty()).count() {
                0 => String::new(),
                n => format!("; {n} run(s) without a recorded build"),
            }
        ));
    }
    s.push_str("## Summary\n\n| verdict | checks |\n|---|---|\n");
    for label in ["PASS", "MISS", "NO DATA", "info"] {
        s.push_str(&format!("| {label} | {} |\n", r.count(label)));
    }
    s.push('\n');
    let completed = r.runs.iter().filter(|x| x.completed).count();
    s.push_str(&format!(
        "{completed} of {} runs completed (a stop criterion of the scenario ended them).\n\n",
        r.runs.len()
    ));
    for sec in sections(r) {
        s.push_str(&format!("## {sec}\n\n"));
        let rows: Vec<&Check> = r.checks.iter().filter(|c| c.section == sec).collect();
        if !rows.is_empty() {
            s.push_str(
                "| quantity | target (source) | measured | verdict | per seed | reproduce |\n",
            );
            s.push_str("|---|---|---|---|---|---|\n");
            for c in rows {
                s.push_str(&check_row(c));
            }
            s.push('\n');
        }
        for f in r.summary_figures.iter().filter(|f| f.section == sec) {
            s.push_str(&format!(
                "![{}]({})\n\n",
                f.caption,
                relative_path(report_dir, &f.path)
            ));
        }
        for f in r.figures.iter().filter(|f| f.section == sec) {
            if f.curves.is_none() && f.cracks.is_none() {
                continue;
            }
            s.push_str(&format!("### {}\n\n", f.case_id));
            if let Some(p) = &f.curves {
                s.push_str(&format!(
                    "![{} load–deflection, seeds overlaid]({})\n\n",
                    f.case_id,
                    relative_path(report_dir, p)
                ));
            }
            if let Some((p, seed)) = &f.cracks {
                s.push_str(&format!(
                    "![{} final cracks, seed {seed}]({})\n\n",
                    f.case_id,
                    relative_path(report_dir, p)
                ));
            }
        }
    }
    if !r.whys.is_empty() {
        s.push_str("## Why targets were missed or not measured\n\n");
        for w in &r.whys {
            s.push_str(&format!(
                "- **{}** — {} ({}): {}\n",
                w.verdict, w.quantity, w.section, w.text
            ));
        }
        s.push('\n');
    }
    s.push_str(
        "## Runs\n\n| case | seed | completed | status | steps | jumps (damping J) | peak (kN) | wall (s) | build | command |\n",
    );
    s.push_str("|---|---|---|---|---|---|---|---|---|---|\n");
    for x in &r.runs {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | `{}` |\n",
            x.case_id,
            x.seed,
            x.completed,
            cell(&x.status),
            x.steps,
            if x.jumps == 0 {
                "0".to_string()
            } else {
                format!("{} ({:.3})", x.jumps, x.damped_j)
            },
            x.peak_kn
                .map(|p| fmt_num(p, 4))
                .unwrap_or_else(|| "—".into()),
            x.wall_s
                .map(|w| format!("{w:.0}"))
                .unwrap_or_else(|| "—".into()),
            if x.build.is_empty() {
                "—".to_string()
            } else {
                format!("`{}`", x.build)
            },
            cell(&x.command)
        ));
    }
    s
}

/// The checks as CSV, a row per check, for Python and spreadsheets: `section, quantity, unit,
/// verdict, measured` (empty when not measured), `no_data` (why not), the target as `target`
/// (`within`, `below`, `at_least`, `between`, `info`) with `reference, tolerance, lower, upper`
/// (those that apply), `target_source, detail, commands` (joined by ` ; `).
pub fn checks_csv(r: &ValidationReport) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "section",
        "quantity",
        "unit",
        "verdict",
        "measured",
        "no_data",
        "target",
        "reference",
        "tolerance",
        "lower",
        "upper",
        "target_source",
        "detail",
        "commands",
    ])?;
    let num = |v: f64| format!("{v}");
    for c in &r.checks {
        let (measured, no_data) = match &c.measured {
            Measured::Value(v) => (num(*v), String::new()),
            Measured::Missing(why) => (String::new(), why.clone()),
        };
        let none = String::new;
        let (kind, reference, tolerance, lower, upper) = match c.target {
            Target::Within {
                reference,
                tolerance,
            } => ("within", num(reference), num(tolerance), none(), none()),
            Target::Below(b) => ("below", none(), none(), none(), num(b)),
            Target::AtLeast(b) => ("at_least", none(), none(), num(b), none()),
            Target::Between(lo, hi) => ("between", none(), none(), num(lo), num(hi)),
            Target::Info => ("info", none(), none(), none(), none()),
        };
        w.write_record([
            c.section.as_str(),
            &c.quantity,
            &c.unit,
            c.verdict.label(),
            &measured,
            &no_data,
            kind,
            &reference,
            &tolerance,
            &lower,
            &upper,
            &c.target_source,
            &c.detail,
            &c.commands.join(" ; "),
        ])?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Whether `path` names a CSV file (the report's checks table goes beside the report under
/// that extension, so the report itself cannot have it).
pub fn is_csv(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
}

/// Write the report to `path` (its directory is created), and its checks as CSV beside it
/// (`path` with the extension `csv`, [`checks_csv`]); a `path` that is itself a `.csv` is
/// refused.
pub fn write(path: &Path, r: &ValidationReport) -> Result<(), ValidateError> {
    if is_csv(path) {
        return Err(ValidateError::CsvReport {
            path: path.to_path_buf(),
        });
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|source| ValidateError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    std::fs::write(path, render(r, dir)).map_err(|source| ValidateError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let table = path.with_extension("csv");
    let text = checks_csv(r).map_err(|e| ValidateError::Io {
        path: table.clone(),
        source: std::io::Error::other(e),
    })?;
    std::fs::write(&table, text).map_err(|source| ValidateError::Io {
        path: table.clone(),
        source,
    })
}

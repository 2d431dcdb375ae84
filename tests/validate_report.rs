//! The report writer on synthetic results: a value inside its target is PASS, one outside is
//! MISS, a missing one is NO DATA with its reason; links are relative to the report.

use rcdem::validate::check::{meets, verdict, Check, Measured, Target, Verdict};
use rcdem::validate::report::{builds_of, fmt_num, relative_path, render};
use rcdem::validate::{Figure, RunRow, ValidationReport, Why};
use std::path::{Path, PathBuf};

fn within(reference: f64, tolerance: f64) -> Target {
    Target::Within {
        reference,
        tolerance,
    }
}

#[test]
fn verdicts_follow_the_targets() {
    // E within 10 % of 34.7 GPa: 31.3 (−9.8 %) passes, 31.1 (−10.4 %) misses
    assert_eq!(
        verdict(&within(34.7, 0.10), &Measured::Value(31.3)),
        Verdict::Pass
    );
    assert_eq!(
        verdict(&within(34.7, 0.10), &Measured::Value(31.1)),
        Verdict::Miss
    );
    assert_eq!(
        verdict(&within(34.7, 0.10), &Measured::Value(38.1)),
        Verdict::Pass
    );
    assert_eq!(
        verdict(&within(34.7, 0.10), &Measured::Value(38.3)),
        Verdict::Miss
    );
    assert_eq!(meets(&Target::Below(1.0), 0.99), Some(true));
    assert_eq!(meets(&Target::Below(1.0), 1.0), Some(false));
    assert_eq!(meets(&Target::AtLeast(1.0), 1.0), Some(true));
    assert_eq!(meets(&Target::Between(20.0, 70.0), 45.0), Some(true));
    assert_eq!(meets(&Target::Between(20.0, 70.0), 85.0), Some(false));
    assert_eq!(meets(&Target::Info, 1.0), None);
    assert_eq!(meets(&within(1.0, 0.5), f64::NAN), Some(false));
    assert_eq!(
        verdict(
            &within(1.0, 0.1),
            &Measured::Missing("run not completed".into())
        ),
        Verdict::NoData("run not completed".into())
    );
}

fn synthetic() -> ValidationReport {
    let pass = Check::new("Calibration — Table 1", "E", "GPa", within(34.7, 0.10), "Table 1(b)", Measured::Value(33.0))
        .with_commands(vec!["rcdem run scenarios/calibration/table1_tension.toml --seed 1 --out validation/runs/table1_tension/seed1".into()]);
    let miss = Check::new(
        "Calibration — Table 1",
        "σ_t",
        "MPa",
        within(5.3, 0.15),
        "Table 1(b)",
        Measured::Value(4.1),
    );
    let none = Check::new(
        "Calibration — Table 1",
        "G_t",
        "N/m",
        within(100.0, 0.25),
        "Table 1(b)",
        Measured::Missing("completed = false, stop_reason = max_steps reached".into()),
    );
    let why = Why::new(&miss, "the network is too soft");
    ValidationReport {
        quick: true,
        only: vec![],
        seeds: vec![1],
        cases: vec!["table1_tension".into()],
        checks: vec![pass, miss, none],
        whys: vec![why],
        runs: vec![RunRow {
            case_id: "table1_tension".into(),
            seed: 1,
            dir: PathBuf::from("/r/validation/runs/table1_tension/seed1"),
            command: "rcdem run scenarios/calibration/table1_tension.toml --seed 1 --out validation/runs/table1_tension/seed1".into(),
            completed: false,
            status: "completed = false, stop_reason = max_steps reached".into(),
            steps: 2000,
            peak_kn: Some(98.56),
            wall_s: Some(27.8),
            build: "3aefc1f2e0-dirty".into(),
            reused: false,
            jumps: 2,
            damped_j: 0.25,
        }],
        figures: vec![Figure {
            section: "Calibration — Table 1".into(),
            case_id: "table1_tension".into(),
            curves: Some(PathBuf::from("/r/validation/runs/table1_tension/curves.svg")),
            cracks: Some((
                PathBuf::from("/r/validation/runs/table1_tension/seed1/cracks.svg"),
                1,
            )),
        }],
        summary_figures: vec![],
        report_path: PathBuf::from("/r/validation/report.md"),
        wall_s: 30.0,
        revision: Some("abc1234-dirty".into()),
    }
}

#[test]
fn the_report_marks_a_number_inside_its_target_pass_and_one_outside_miss() {
    let r = synthetic();
    assert_eq!((r.passed(), r.missed(), r.no_data()), (1, 1, 1));
    let md = render(&r, Path::new("/r/validation"));
    let row = |q: &str| {
        md.lines()
            .find(|l| l.starts_with(&format!("| {q} |")))
            .unwrap_or_else(|| panic!("no row {q} in\n{md}"))
            .to_string()
    };
    let e = row("E");
    assert!(
        e.contains("**PASS**") && e.contains("34.7 GPa ± 10 %") && e.contains("33.00 GPa (-4.9 %)"),
        "{e}"
    );
    assert!(
        e.contains("`rcdem run scenarios/calibration/table1_tension.toml --seed 1"),
        "{e}"
    );
    let s = row("σ_t");
    assert!(s.contains("**MISS**") && s.contains("(-22.6 %)"), "{s}");
    let g = row("G_t");
    assert!(
        g.contains("NO DATA: completed = false, stop_reason = max_steps reached"),
        "{g}"
    );
    assert!(md.contains("QUICK"), "quick runs are labelled");
    assert!(md.contains("source tree `abc1234-dirty`"), "{md}");
    assert!(
        md.contains("Generated by `rcdem validate --quick` ("),
        "{md}"
    );
    let some = render(
        &ValidationReport {
            only: vec!["ae5".into(), "ae5_k5".into()],
            ..synthetic()
        },
        Path::new("/r/validation"),
    );
    assert!(
        some.contains("Generated by `rcdem validate --quick --case ae5 --case ae5_k5` ("),
        "{some}"
    );
    // a short wall time in seconds, a long one in minutes
    assert!(md.contains("= 1 runs, wall time 30 s."), "{md}");
    let long = render(
        &ValidationReport {
            wall_s: 750.0,
            ..synthetic()
        },
        Path::new("/r/validation"),
    );
    assert!(long.contains("wall time 12.5 min."), "{long}");
    assert!(
        md.contains("| 28 | `3aefc1f2e0-dirty` | `rcdem run"),
        "each run names the build that wrote it: {md}"
    );
    assert!(
        md.contains("The runs were written by one build (`3aefc1f2e0-dirty`: 1 run;"),
        "the header counts the builds: {md}"
    );
    assert!(md.contains("](runs/table1_tension/curves.svg)"), "{md}");
    assert!(
        md.contains("final cracks, seed 1](runs/table1_tension/seed1/cracks.svg)"),
        "{md}"
    );
    assert!(
        md.contains("**MISS** — σ_t (Calibration — Table 1): the network is too soft"),
        "{md}"
    );
    assert!(
        md.contains("| PASS | 1 |")
            && md.contains("| MISS | 1 |")
            && md.contains("| NO DATA | 1 |"),
        "{md}"
    );
}

#[test]
fn table_cells_escape_pipes_and_numbers_keep_four_digits() {
    let c = Check::new(
        "S",
        "a | b",
        "",
        Target::Info,
        "src",
        Measured::Value(0.123456),
    );
    let r = ValidationReport {
        checks: vec![c],
        figures: vec![],
        whys: vec![],
        ..synthetic()
    };
    let md = render(&r, Path::new("/r/validation"));
    assert!(md.contains("| a \\| b |"), "{md}");
    assert_eq!(fmt_num(0.123456, 4), "0.1235");
    assert_eq!(fmt_num(98.5617, 4), "98.56");
    assert_eq!(fmt_num(4578.6, 4), "4579");
    assert_eq!(fmt_num(0.0, 4), "0");
}

#[test]
fn relative_paths_climb_out_of_the_report_directory() {
    assert_eq!(
        relative_path(
            Path::new("/a/validation"),
            Path::new("/a/validation/runs/x.svg")
        ),
        "runs/x.svg"
    );
    assert_eq!(
        relative_path(Path::new("/a/validation"), Path::new("/a/out/x.svg")),
        "../out/x.svg"
    );
    assert_eq!(
        relative_path(
            Path::new("/a/b/../validation"),
            Path::new("/a/validation/./r.svg")
        ),
        "r.svg"
    );
}

#[test]
fn seeds_without_a_value_are_left_out_of_the_mean_and_named() {
    use rcdem::validate::check::aggregate;
    let (m, d) = aggregate(&[(1, Ok(10.0)), (2, Ok(12.0))], "kN", 2);
    assert_eq!(m, Measured::Value(11.0));
    assert_eq!(d, "seed 1: 10.00; seed 2: 12.00; range 2.00 kN");
    let (m, d) = aggregate(&[(1, Err("not completed".into())), (2, Ok(12.0))], "kN", 1);
    assert_eq!(m, Measured::Value(12.0));
    assert!(
        d.contains("mean of 1 of 2 seeds; no data for seed 1: not completed"),
        "{d}"
    );
    let (m, _) = aggregate(&[(1, Err("a".into())), (2, Err("b".into()))], "kN", 1);
    assert_eq!(m, Measured::Missing("seed 1: a; seed 2: b".into()));
}

#[test]
fn the_builds_of_the_runs_are_counted_most_frequent_first() {
    let base = synthetic().runs[0].clone();
    let row = |b: &str| RunRow {
        build: b.into(),
        ..base.clone()
    };
    let runs = vec![row("b"), row("a"), row(""), row("a"), row("b"), row("a")];
    // most frequent first, a run without a recorded build left out
    assert_eq!(
        builds_of(&runs),
        vec![("a".to_string(), 3), ("b".to_string(), 2)]
    );
    // a tie goes by name
    assert_eq!(
        builds_of(&[row("z"), row("c")]),
        vec![("c".to_string(), 1), ("z".to_string(), 1)]
    );
    // the header names several builds and the runs without one
    let mut r = synthetic();
    r.runs = runs;
    let md = render(&r, Path::new("/r/validation"));
    assert!(
        md.contains("The runs were written by these builds (`a`: 3 runs, `b`: 2 runs; 1 run(s) without a recorded build;"),
        "{md}"
    );
    assert!(builds_of(&[]).is_empty());
}

#[test]
fn the_checks_csv_has_a_row_per_check_with_its_target_and_value() {
    let r = synthetic();
    let text = rcdem::validate::report::checks_csv(&r).unwrap();
    let mut rd = csv::Reader::from_reader(text.as_bytes());
    let head: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        head,
        [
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
            "commands"
        ]
    );
    let rows: Vec<csv::StringRecord> = rd.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), r.checks.len());
    for (row, c) in rows.iter().zip(&r.checks) {
        assert_eq!(&row[1], c.quantity);
        assert_eq!(&row[3], c.verdict.label());
        match &c.measured {
            Measured::Value(v) => {
                assert_eq!(row[4].parse::<f64>().unwrap(), *v);
                assert!(row[5].is_empty());
            }
            Measured::Missing(why) => {
                assert!(row[4].is_empty());
                assert_eq!(&row[5], why);
            }
        }
        if let Target::Within {
            reference,
            tolerance,
        } = c.target
        {
            assert_eq!(&row[6], "within");
            assert_eq!(row[7].parse::<f64>().unwrap(), reference);
            assert_eq!(row[8].parse::<f64>().unwrap(), tolerance);
        }
        assert_eq!(&row[13], c.commands.join(" ; "));
    }
    // written beside the report
    let dir = std::env::temp_dir().join(format!("rcdem-checks-csv-{}", std::process::id()));
    rcdem::validate::report::write(&dir.join("report.md"), &r).unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.join("report.csv")).unwrap(),
        text
    );
    let _ = std::fs::remove_dir_all(&dir);
}

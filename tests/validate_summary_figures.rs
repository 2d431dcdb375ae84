//! The report's figures across cases (`validate::summary_figures`) on synthetic runs: the
//! Table 2 peaks of every beam, bond and seed with the paper's and the experiment's values, and
//! the size effect of the Bažant–Kazemi beams; both written by `analyse` and embedded in their
//! report sections.

mod common;
use common::curve;
use rcdem::scenario::Scenario;
use rcdem::validate::analyse;
use rcdem::validate::cases::{bosco_cases, shear_cases, Case};
use rcdem::validate::readback::RunSummary;
use rcdem::validate::reference::References;
use rcdem::validate::report::render;
use rcdem::validate::runs::SeedRun;
use rcdem::validate::summary_figures::{
    peak_columns, peaks_svg, size_effect_svg, size_points, SizePoint,
};
use std::path::Path;

/// A completed run of `case` whose curve peaks at `p` kN and falls to half of it.
fn seed_run(case: &Case, seed: u64, p: f64) -> SeedRun {
    common::seed_run(
        case,
        seed,
        curve(&[(0.1, 0.6 * p), (0.2, p), (0.3, 0.5 * p)]),
        true,
    )
}

fn refs() -> References {
    References::load(Path::new("validation/reference")).unwrap()
}

fn case(cases: &[Case], id: &str) -> Case {
    cases.iter().find(|c| c.id == id).unwrap().clone()
}

#[test]
fn the_table_2_columns_hold_every_seed_and_the_paper_and_test_values() {
    let b = bosco_cases();
    let cases = vec![case(&b, "ae5"), case(&b, "ae5_k5"), case(&b, "ae8")];
    let runs = vec![
        seed_run(&cases[0], 1, 14.0),
        seed_run(&cases[0], 2, 15.0),
        seed_run(&cases[1], 1, 17.0),
        seed_run(&cases[2], 1, 28.0),
    ];
    let cols = peak_columns(&cases, &runs, &refs());
    assert_eq!(cols.len(), 3);
    assert_eq!((cols[0].label.as_str(), cols[0].k), ("AE5", 0.001));
    assert_eq!(cols[0].seeds, vec![14.0, 15.0]);
    // Table 2: AE5 13.9 (K = 0.001), 19.7 (K = 5), experiment 15.2
    assert_eq!(cols[0].paper_kn, Some(13.9));
    assert_eq!(cols[1].paper_kn, Some(19.7));
    assert_eq!(cols[0].experiment_kn, Some(15.2));
    assert_eq!(cols[2].experiment_kn, Some(28.4));
    let svg = peaks_svg(&cols);
    // the beams label their ticks, once each
    assert_eq!(svg.matches(">AE5</text>").count(), 1, "{svg}");
    assert_eq!(svg.matches(">AE8</text>").count(), 1, "{svg}");
    // a dot per seed (and two in the legend)
    assert_eq!(svg.matches("fill-opacity=\"0.75\"").count(), 4 + 2);
    // a run that stopped before its peak is not a point
    let mut stopped = seed_run(&cases[2], 2, 30.0);
    stopped.summary = Some(RunSummary {
        completed: false,
        stop_reason: "interrupted".into(),
        ..RunSummary::default()
    });
    stopped.records = curve(&[(0.1, 10.0), (0.2, 20.0)]);
    let cols = peak_columns(&cases, &[runs, vec![stopped]].concat(), &refs());
    assert_eq!(cols[2].seeds, vec![28.0]);
}

#[test]
fn the_size_points_are_the_nominal_strengths_by_depth() {
    let s = shear_cases();
    // in reverse order: the points come sorted by depth
    let cases = vec![case(&s, "d61"), case(&s, "d40")];
    let runs = vec![
        seed_run(&cases[0], 1, 8.0),
        seed_run(&cases[1], 1, 5.8),
        seed_run(&cases[1], 2, 6.0),
    ];
    let pts = size_points(&cases, &runs, &refs());
    assert_eq!(pts.len(), 2);
    assert_eq!(pts[0].d_mm, 40.64);
    let b = Scenario::load(&cases[1].scenario)
        .unwrap()
        .specimen
        .thickness_mm;
    let v = |p: f64, d: f64| 0.5 * p * 1e3 / (b * d);
    assert_eq!(pts[0].seeds, vec![v(5.8, 40.64), v(6.0, 40.64)]);
    assert_eq!(pts[1].seeds, vec![v(8.0, 60.96)]);
    assert_eq!(pts[0].estimate_mpa, Some(2.14));
    let svg = size_effect_svg(&pts);
    // the means are labelled
    let m0 = 0.5 * (v(5.8, 40.64) + v(6.0, 40.64));
    assert!(svg.contains(&format!(">{m0:.2}</text>")), "{svg}");
    assert!(svg.contains("LEFM"), "{svg}");
    // two falling means: the size effect law through them, named with its d₀
    let law = rcdem::validate::size_effect::fit(&[(40.64, m0), (60.96, v(8.0, 60.96))]).unwrap();
    assert!(
        svg.contains(&format!("size effect law, d₀ = {:.1} mm", law.d0_mm)),
        "{svg}"
    );
    // a single depth has no trend to draw, but still a figure
    let one = size_effect_svg(&[SizePoint {
        d_mm: 40.64,
        seeds: vec![1.9],
        estimate_mpa: None,
    }]);
    assert!(one.contains(">1.90</text>"));
}

#[test]
fn analyse_writes_both_figures_into_their_sections() {
    let b = bosco_cases();
    let s = shear_cases();
    let cases = vec![case(&b, "ae8"), case(&s, "d40"), case(&s, "d61")];
    let runs = vec![
        seed_run(&cases[0], 1, 28.0),
        seed_run(&cases[1], 1, 5.8),
        seed_run(&cases[2], 1, 8.0),
    ];
    let dir = std::env::temp_dir().join(format!("rcdem-summary-figures-{}", std::process::id()));
    let figures = dir.join("figures");
    let r = analyse(&cases, &runs, &refs(), &figures).unwrap();
    assert_eq!(r.summary_figures.len(), 2);
    for f in &r.summary_figures {
        let text = std::fs::read_to_string(&f.path).unwrap();
        assert!(
            text.starts_with("<svg") || text.starts_with("<?xml"),
            "{text}"
        );
    }
    let md = render(&r, &dir);
    let bosco = md.find("## Bosco").unwrap();
    let shear = md.find("## Bažant").unwrap();
    let peaks = md.find("(figures/table2_peaks.svg)").unwrap();
    let size = md.find("(figures/size_effect.svg)").unwrap();
    assert!(bosco < peaks && peaks < shear && shear < size, "{md}");
    // one depth: no size figure
    let r = analyse(&cases[..2], &runs[..2], &refs(), &figures).unwrap();
    assert_eq!(r.summary_figures.len(), 1);
    // two depths, one without a run through its peak: no size figure either
    let r = analyse(&cases, &runs[..2], &refs(), &figures).unwrap();
    assert_eq!(r.summary_figures.len(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

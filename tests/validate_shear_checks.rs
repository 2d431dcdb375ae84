//! The Bažant–Kazemi checks end to end on synthetic runs (no solver): the d = 60.96 mm scenario,
//! curves with a peak and a fall, and final crack patterns written as `contacts_*.vtu` files of
//! straight cracks in the right shear span. The inclination band comes from the geometry (the
//! load–support line of these a/d = 3 beams is 18.4°, the band 9.2–70°), and every seed's crack
//! must lie in it: a 12° crack running the shear span passes (the fixed 20–70° band of before
//! session 10 missed it), and a 5° and an 85° crack miss although their mean, 45°, is inside.

mod common;
use common::curve;
use rcdem::scenario::Scenario;
use rcdem::validate::cases::shear_cases;
use rcdem::validate::check::{Target, Verdict};
use rcdem::validate::readback::RunSummary;
use rcdem::validate::reference::References;
use rcdem::validate::runs::SeedRun;
use rcdem::validate::{analyse, ValidationReport};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A contact's midpoint, opening (mm) and damage.
type Contact = ([f64; 2], f64, f64);

const INCLINATION: &str = "d = 60.96 mm: inclination of the main shear-span crack";

/// A contacts file holding one straight crack of open, broken contacts every 2 mm from `from`
/// at `deg` over `length` mm, plus closed contacts under it (kind 0 = particle–particle).
fn write_crack(dir: &Path, from: [f64; 2], deg: f64, length: f64) {
    let (c, s) = (deg.to_radians().cos(), deg.to_radians().sin());
    let mut mids: Vec<Contact> = (0..=(length / 2.0) as usize)
        .map(|k| {
            let t = 2.0 * k as f64;
            ([from[0] + t * c, from[1] + t * s], 0.1, 1.0)
        })
        .collect();
    // intact contacts along the bottom of the span (no opening)
    mids.extend((0..20).map(|k| ([320.0 + 5.0 * k as f64, 5.0], 0.0, 0.0)));
    let (mut points, mut conn) = (String::new(), String::new());
    for (k, (m, _, _)) in mids.iter().enumerate() {
        // the two ends of the contact, half a millimetre either side of its midpoint
        write!(
            points,
            "{} {} 0 {} {} 0 ",
            m[0] - 0.5 * s,
            m[1] + 0.5 * c,
            m[0] + 0.5 * s,
            m[1] - 0.5 * c
        )
        .unwrap();
        write!(conn, "{} {} ", 2 * k, 2 * k + 1).unwrap();
    }
    let join = |f: &dyn Fn(&Contact) -> f64| {
        mids.iter()
            .map(|m| format!("{}", f(m)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let vtu = format!(
        "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid><Piece>\n\
         <Points><DataArray Name=\"Points\" NumberOfComponents=\"3\">{points}</DataArray></Points>\n\
         <Cells><DataArray Name=\"connectivity\">{conn}</DataArray></Cells>\n\
         <CellData><DataArray Name=\"kind\">{}</DataArray>\n\
         <DataArray Name=\"damage\">{}</DataArray>\n\
         <DataArray Name=\"crack_opening\">{}</DataArray></CellData>\n\
         </Piece></UnstructuredGrid></VTKFile>\n",
        join(&|_| 0.0),
        join(&|m| m.2),
        join(&|m| m.1)
    );
    std::fs::create_dir_all(dir.join("vtk")).unwrap();
    std::fs::write(dir.join("vtk").join("contacts_000100.vtu"), vtu).unwrap();
}

fn seed_run(tmp: &Path, seed: u64, crack: ([f64; 2], f64, f64)) -> SeedRun {
    let case = shear_cases().into_iter().find(|c| c.id == "d61").unwrap();
    let mut s = Scenario::load(&case.scenario).unwrap();
    s.seed = seed;
    let dir: PathBuf = tmp.join(format!("seed{seed}"));
    write_crack(&dir, crack.0, crack.1, crack.2);
    SeedRun {
        case_id: case.id.clone(),
        seed,
        dir,
        command: format!(
            "rcdem run {} --seed {seed} --out x",
            case.scenario.display()
        ),
        scenario: Some(s),
        summary: Some(RunSummary {
            completed: true,
            stop_reason: "load fell below 0.5 of the peak".into(),
            ..RunSummary::default()
        }),
        // a peak of 7 kN and a fall to 45 % of it
        records: curve(&[(0.2, 4.0), (0.7, 7.0), (0.8, 5.0), (1.0, 3.15)]),
        error: None,
        reused: false,
    }
}

fn report(tag: &str, cracks: [([f64; 2], f64, f64); 2]) -> ValidationReport {
    let tmp = std::env::temp_dir().join(format!("rcdem-shear-checks-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let runs = vec![seed_run(&tmp, 1, cracks[0]), seed_run(&tmp, 2, cracks[1])];
    let cases: Vec<_> = shear_cases()
        .into_iter()
        .filter(|c| c.id == "d61")
        .collect();
    let refs = References::load(Path::new("validation/reference")).unwrap();
    let r = analyse(&cases, &runs, &refs, &tmp.join("report")).unwrap();
    let _ = std::fs::remove_dir_all(&tmp);
    r
}

fn inclination(r: &ValidationReport) -> &rcdem::validate::check::Check {
    r.checks
        .iter()
        .find(|c| c.quantity == INCLINATION)
        .unwrap_or_else(|| panic!("no {INCLINATION} in {:#?}", r.checks))
}

#[test]
fn a_crack_along_the_load_support_line_passes_with_the_band_from_the_geometry() {
    // 12° and 30° cracks in the web of the right shear span (x 304.8–487.7 mm, above y = 30.5)
    let r = report(
        "pass",
        [([320.0, 35.0], 12.0, 100.0), ([330.0, 32.0], 30.0, 60.0)],
    );
    let c = inclination(&r);
    assert_eq!(c.target, Target::Between(9.2, 70.0), "{c:?}");
    let m = c.measured.value().expect("measured");
    assert!(
        (m - 21.0).abs() < 0.5,
        "mean inclination {m}° ({})",
        c.detail
    );
    assert_eq!(c.verdict, Verdict::Pass, "{c:?}");
    assert!(
        c.detail.contains("seed 1: 12.0") && c.detail.contains("seed 2: 30.0"),
        "{}",
        c.detail
    );
    // the peak and the nominal strength are read too: P = 7 kN, v = (P/2)/(b d)
    let v = r
        .checks
        .iter()
        .find(|c| c.quantity == "d = 60.96 mm: v = (P/2) / (b d)")
        .and_then(|c| c.measured.value())
        .expect("v");
    assert!((v - 3500.0 / (38.1 * 60.96)).abs() < 1e-9, "{v}");
}

#[test]
fn every_seed_must_lie_in_the_band_not_only_their_mean() {
    let r = report(
        "seeds",
        [([320.0, 40.0], 5.0, 120.0), ([400.0, 32.0], 85.0, 40.0)],
    );
    let c = inclination(&r);
    let m = c.measured.value().expect("measured");
    assert!((m - 45.0).abs() < 0.5, "mean {m}°");
    assert_eq!(c.verdict, Verdict::Miss, "{c:?}");
    assert!(
        c.detail.contains("seed 1, seed 2 outside it"),
        "{}",
        c.detail
    );
}

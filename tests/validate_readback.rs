//! Reading a run folder back: `curve.csv` as written by the record writer, the contacts of
//! the last ParaView frame as written by the vtu writer, and `cracks.csv` against that frame
//! on a cracked state (small notched beam of tests/data).

use rcdem::implicit::path::NoObserver;
use rcdem::implicit::{run, Settings};
use rcdem::interaction::Kind;
use rcdem::output::crack_table::write_crack_table;
use rcdem::output::vtk::VtkSeries;
use rcdem::record::{CurveWriter, StepRecord};
use rcdem::scenario::Scenario;
use rcdem::validate::readback::{
    final_contacts, last_contacts_file, read_contacts, read_crack_table, read_curve,
};
use std::path::Path;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("rcdem-validate-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn curve_rows_come_back_as_written() {
    let d = tmp("curve");
    let path = d.join("curve.csv");
    let mut w = CurveWriter::create(&path).unwrap();
    let rows: Vec<StepRecord> = (1..=3)
        .map(|k| StepRecord {
            step: k,
            control: "cmod".into(),
            load_kn: 1.5 * k as f64,
            deflection_mm: 0.01 * k as f64,
            dissipated_j: 1e-3 * k as f64,
            damaged_contacts: 2 * k,
            snap_back: (k == 2) as u8,
            step_size: 1e-4,
            ..StepRecord::default()
        })
        .collect();
    for r in &rows {
        w.push(r).unwrap();
    }
    drop(w);
    let back = read_curve(&path).unwrap();
    assert_eq!(back.len(), 3);
    for (a, b) in rows.iter().zip(&back) {
        assert_eq!(
            (a.step, &a.control, a.damaged_contacts, a.snap_back),
            (b.step, &b.control, b.damaged_contacts, b.snap_back)
        );
        assert_eq!(
            (a.load_kn, a.deflection_mm, a.dissipated_j, a.step_size),
            (b.load_kn, b.deflection_mm, b.dissipated_j, b.step_size)
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_last_contacts_frame_gives_every_particle_contact() {
    let s = Scenario::load(Path::new("tests/data/notched_beam_small.toml")).unwrap();
    let (_, _, model) = rcdem::job::prepare(&s).unwrap();
    let d = tmp("vtu");
    let mut series = VtkSeries::new(&d).unwrap();
    let u = vec![0.0; model.n_eq()];
    series.write(3, 0.5, &model, &u).unwrap();
    series.write(12, 1.0, &model, &u).unwrap();
    let last = last_contacts_file(&d).unwrap();
    assert!(last.ends_with("contacts_000012.vtu"), "{}", last.display());
    let contacts = read_contacts(&last).unwrap();
    let pp: Vec<_> = model
        .interactions
        .iter()
        .filter(|i| i.kind == Kind::ParticleParticle)
        .collect();
    assert_eq!(contacts.len(), pp.len());
    // positions are the midpoints of the two centres (no displacement), nothing is damaged yet
    for (c, i) in contacts.iter().zip(&pp) {
        let (a, b) = (&model.bodies[i.a], &model.bodies[i.b]);
        assert!(
            (c.x[0] - 0.5 * (a.x[0] + b.x[0])).abs() < 1e-9
                && (c.x[1] - 0.5 * (a.x[1] + b.x[1])).abs() < 1e-9
        );
        assert_eq!((c.damage, c.opening), (0.0, 0.0));
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// `cracks.csv` holds exactly the damaged contacts of the last frame, with the same position,
/// damage and opening, and the run folder's crack state is read from it when it is there.
#[test]
fn the_crack_table_is_the_damaged_part_of_the_last_frame() {
    let s = Scenario::load(Path::new("tests/data/notched_beam_small.toml")).unwrap();
    let (_, _, mut model) = rcdem::job::prepare(&s).unwrap();
    let mut settings = Settings::from_scenario(&s, &model);
    settings.max_steps = 60;
    let out = run(&mut model, &settings, &mut NoObserver).unwrap();
    let d = tmp("cracks");
    let mut series = VtkSeries::new(&d.join("vtk")).unwrap();
    series.write(60, out.load, &model, &out.u).unwrap();
    write_crack_table(&d.join("cracks.csv"), &model, &out.u).unwrap();
    let frame = read_contacts(&last_contacts_file(&d.join("vtk")).unwrap()).unwrap();
    let damaged: Vec<_> = frame.iter().filter(|c| c.damage > 0.0).collect();
    let table = read_crack_table(&d.join("cracks.csv")).unwrap();
    assert!(
        damaged.len() >= 5,
        "the state is not cracked: {}",
        damaged.len()
    );
    assert_eq!(table.len(), damaged.len());
    assert!(table.iter().any(|c| c.opening > 0.0));
    for (t, f) in table.iter().zip(&damaged) {
        for k in 0..2 {
            assert!((t.x[k] - f.x[k]).abs() < 1e-9, "{t:?} {f:?}");
        }
        assert!((t.damage - f.damage).abs() <= 1e-12 * f.damage.abs().max(1.0));
        assert!((t.opening - f.opening).abs() <= 1e-12 * f.opening.abs().max(1e-3));
    }
    // the folder's crack state comes from the table; without it, from the frame
    assert_eq!(final_contacts(&d).unwrap(), table);
    std::fs::remove_file(d.join("cracks.csv")).unwrap();
    assert_eq!(final_contacts(&d).unwrap(), frame);
    let _ = std::fs::remove_dir_all(&d);
}

/// `section.csv` of a run comes back into the report's reading: the run of the small notched
/// beam (no bar) carries its moment by the bonds, with the closure of its last step.
#[test]
fn the_section_of_a_run_is_read_back_for_the_report() {
    use rcdem::validate::bosco::section_reading;
    use rcdem::validate::cases::{Case, CaseKind};
    use rcdem::validate::readback::read_section;
    use rcdem::validate::runs::run_seed;
    let out = tmp("section");
    let case = Case::new(
        "notched",
        "tests/data/notched_beam_small.toml",
        CaseKind::Bosco {
            label: "AE0".into(),
            k: 0.001,
        },
    );
    let run = run_seed(&case, 1, Path::new("."), &out, None, false);
    assert!(run.completed(), "{}", run.status());
    let rows = read_section(&run.dir)
        .unwrap()
        .expect("a three-point beam writes section.csv");
    assert!(
        rows.iter().any(|r| r.state == "peak"),
        "the peak state's rows"
    );
    let share = |g: &str| {
        rows.iter()
            .find(|r| r.state == "end" && r.group == g)
            .map(|r| r.share)
    };
    assert_eq!(share("section"), Some(1.0));
    let closure = share("interactions").unwrap();
    assert!((closure - 1.0).abs() < 1e-4, "{closure}");
    // no bar: the bonds in tension carry more than the whole moment about the top fibre, those
    // in compression (below it) take some back
    assert!(share("particle_particle_tension").unwrap() > 1.0);
    assert!(share("particle_particle_compression").unwrap() < 0.0);
    assert!(rows.iter().all(|r| !r.group.starts_with("bar_")));
    let text = section_reading(&run, "end").unwrap();
    assert!(section_reading(&run, "peak")
        .unwrap()
        .contains("closure 1.0000"));
    assert!(text.contains("bar joints 0.0 %"), "{text}");
    assert!(text.contains("closure 1.0000"), "{text}");
    // a run folder without the table has no reading
    std::fs::remove_file(run.dir.join("section.csv")).unwrap();
    assert!(section_reading(&run, "end").is_none());
    let _ = std::fs::remove_dir_all(&out);
}

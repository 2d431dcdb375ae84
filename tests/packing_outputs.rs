//! packing.csv, packing.json and packing.svg (SPEC §8): columns, keys, and one element per body.

use rcdem::output::packing::{
    packing_svg, write_packing_csv, write_packing_json, write_packing_svg,
};
use rcdem::packing::{
    generate, summarize, AggregateSpec, BarSpec, Face, PackingSpec, ParticleKind, PlateRole,
    PlateSpec,
};
use std::path::PathBuf;

fn spec() -> PackingSpec {
    PackingSpec {
        length_mm: 120.0,
        depth_mm: 40.0,
        thickness_mm: 40.0,
        notch: None,
        filler_diameter_mm: 2.0,
        contact_gap_factor: 1.0,
        area_fraction: None,
        aggregates: vec![AggregateSpec {
            min_diameter_mm: 3.0,
            max_diameter_mm: 6.0,
            area_fraction: 0.25,
        }],
        bars: vec![BarSpec {
            x_start_mm: 5.0,
            y_start_mm: 6.0,
            x_end_mm: 115.0,
            y_end_mm: 6.0,
            diameter_mm: 3.0,
            segment_length_mm: 5.0,
        }],
        plates: vec![
            PlateSpec {
                face: Face::Bottom,
                role: PlateRole::Support,
                x_centre_mm: 10.0,
                width_mm: 8.0,
            },
            PlateSpec {
                face: Face::Top,
                role: PlateRole::Load,
                x_centre_mm: 60.0,
                width_mm: 8.0,
            },
        ],
        seed: 4,
    }
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rcdem-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn csv_has_one_row_per_body_with_the_spec_columns() {
    let s = spec();
    let p = generate(&s).unwrap();
    let dir = out_dir("packing-csv");
    let path = dir.join("packing.csv");
    write_packing_csv(&path, &p).unwrap();
    let mut r = csv::Reader::from_path(&path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header,
        [
            "id",
            "kind",
            "x_mm",
            "y_mm",
            "radius_mm",
            "axis_x",
            "axis_y",
            "half_length_mm"
        ]
    );
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(
        rows.len(),
        p.particles.len() + p.segments.len() + p.plates.len()
    );
    let count = |k: &str| rows.iter().filter(|row| &row[1] == k).count();
    let aggregates = p
        .particles
        .iter()
        .filter(|q| q.kind == ParticleKind::Aggregate)
        .count();
    assert_eq!(count("aggregate"), aggregates);
    assert_eq!(count("filler"), p.particles.len() - aggregates);
    assert_eq!(count("bar"), p.segments.len());
    assert_eq!(count("plate"), p.plates.len());
    // Values round-trip; empty fields where the kind has none.
    let first = &rows[0];
    assert_eq!(first[2].parse::<f64>().unwrap(), p.particles[0].x);
    assert_eq!(first[4].parse::<f64>().unwrap(), p.particles[0].r);
    assert!(first[5].is_empty() && first[7].is_empty());
    let bar = rows.iter().find(|row| &row[1] == "bar").unwrap();
    assert!(bar[4].is_empty());
    assert_eq!(bar[7].parse::<f64>().unwrap(), p.segments[0].half_length);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn json_has_the_spec_keys() {
    let s = spec();
    let p = generate(&s).unwrap();
    let dir = out_dir("packing-json");
    let path = dir.join("packing.json");
    write_packing_json(&path, &summarize(&s, &p)).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for key in [
        "aggregates",
        "fillers",
        "area_fraction",
        "contacts",
        "mean_coordination",
        "min_contacts",
        "bar_segments",
        "bar_interfaces",
        "plate_ties",
        "particles_per_class",
        "area_fraction_per_class",
        "interior_mean_coordination",
        "max_overlap_ratio",
        "segments_without_interface",
    ] {
        assert!(v.get(key).is_some(), "packing.json lacks {key}");
    }
    assert_eq!(v["contacts"].as_u64().unwrap() as usize, p.contacts.len());
    assert_eq!(
        v["bar_segments"].as_u64().unwrap() as usize,
        p.segments.len()
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn svg_draws_every_body_with_a_legend() {
    let s = spec();
    let p = generate(&s).unwrap();
    let svg = packing_svg(&s, &p);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<circle").count(), p.particles.len());
    for label in [
        "aggregate",
        "filler",
        "bar segment",
        "support plate",
        "loading plate",
        "contact",
    ] {
        assert!(
            svg.contains(&format!(">{label}</text>")),
            "legend lacks {label}"
        );
    }
    // Bars as lines drawn with the bar diameter, contacts as lines, plates as rectangles.
    assert_eq!(
        svg.matches(r#"stroke-width="3.000" stroke-opacity"#)
            .count(),
        p.segments.len()
    );
    assert!(svg.matches("<line").count() >= p.contacts.len() + p.segments.len());
    // y up: the top plate is drawn above (smaller SVG y than) the bottom plate.
    let rects: Vec<f64> = svg
        .lines()
        .filter(|l| l.contains("#2c5aa0") || l.contains("#1e8449"))
        .filter(|l| l.starts_with("<rect x") && !l.contains("stroke"))
        .map(|l| {
            let y = l.split("y=\"").nth(1).unwrap();
            y[..y.find('"').unwrap()].parse().unwrap()
        })
        .collect();
    assert_eq!(rects.len(), 2);
    assert!(
        rects[1] < rects[0],
        "top plate not above the bottom one: {rects:?}"
    );
    let dir = out_dir("packing-svg");
    let path = dir.join("packing.svg");
    write_packing_svg(&path, &s, &p).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), svg);
    let _ = std::fs::remove_dir_all(dir);
}

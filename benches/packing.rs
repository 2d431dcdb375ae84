//! Packing generation timings (SPEC §4).
//!
//! * `packing/bazant_kazemi_d81`: the whole generation of the d = 81.28 mm beam (731.5 × 101.6 mm,
//!   2.0–4.8 mm aggregates at 0.28, 2 mm fillers, ≈ 15 500 particles) with its bar and four
//!   plates: aggregates, fillers, relaxation, contacts, interfaces, ties. Target < 1 s.
//! * `packing_large/filler_only_1m`: a 1.9 × 1.9 m filler-only block of 2 mm discs
//!   (≈ 940 000 particles). Target < 30 s and < 2 GB. Skipped when `RCDEM_BENCH_SKIP_LARGE` is
//!   set.
//!
//! Each case prints its stage times once (`GenerationReport`) before being measured.

use criterion::{criterion_group, criterion_main, Criterion};
use rcdem::packing::{
    generate, generate_with, summarize, AggregateSpec, BarSpec, Face, PackingSpec, PackingTuning,
    PlateRole, PlateSpec,
};
use std::hint::black_box;
use std::time::Duration;

fn plate(face: Face, role: PlateRole, x: f64) -> PlateSpec {
    PlateSpec {
        face,
        role,
        x_centre_mm: x,
        width_mm: 20.32,
    }
}

/// scenarios/bazant_kazemi_1991/d81.toml as a packing spec.
fn bazant_kazemi_d81() -> PackingSpec {
    let (l, span, spacing) = (731.52, 568.96, 81.28);
    PackingSpec {
        length_mm: l,
        depth_mm: 101.6,
        thickness_mm: 38.1,
        notch: None,
        filler_diameter_mm: 2.0,
        contact_gap_factor: 1.0,
        area_fraction: None,
        aggregates: vec![AggregateSpec {
            min_diameter_mm: 2.0,
            max_diameter_mm: 4.8,
            area_fraction: 0.28,
        }],
        bars: vec![BarSpec {
            x_start_mm: 20.32,
            y_start_mm: 20.32,
            x_end_mm: 711.2,
            y_end_mm: 20.32,
            diameter_mm: 8.1681,
            segment_length_mm: 2.0,
        }],
        plates: vec![
            plate(Face::Bottom, PlateRole::Support, 0.5 * (l - span)),
            plate(Face::Bottom, PlateRole::Roller, 0.5 * (l + span)),
            plate(Face::Top, PlateRole::Load, 0.5 * (l - spacing)),
            plate(Face::Top, PlateRole::Load, 0.5 * (l + spacing)),
        ],
        seed: 1,
    }
}

fn filler_only_block() -> PackingSpec {
    PackingSpec {
        length_mm: 1900.0,
        depth_mm: 1900.0,
        thickness_mm: 10.0,
        notch: None,
        filler_diameter_mm: 2.0,
        contact_gap_factor: 1.0,
        area_fraction: None,
        aggregates: vec![],
        bars: vec![],
        plates: vec![],
        seed: 1,
    }
}

/// Print the summary and stage times of one run.
fn describe(name: &str, spec: &PackingSpec) {
    match generate_with(spec, &PackingTuning::default()) {
        Ok((p, report)) => {
            println!("{name}:\n{}\n{report:?}", summarize(spec, &p));
        }
        Err(e) => println!("{name}: {e}"),
    }
}

fn bench_paper_beam(c: &mut Criterion) {
    let spec = bazant_kazemi_d81();
    describe("bazant_kazemi_d81", &spec);
    let mut g = c.benchmark_group("packing");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("bazant_kazemi_d81", |b| {
        b.iter(|| generate(black_box(&spec)).map(|p| p.contacts.len()))
    });
    g.finish();
}

fn bench_large_block(c: &mut Criterion) {
    if std::env::var_os("RCDEM_BENCH_SKIP_LARGE").is_some() {
        return;
    }
    let spec = filler_only_block();
    describe("filler_only_1m", &spec);
    let mut g = c.benchmark_group("packing_large");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(40));
    g.bench_function("filler_only_1m", |b| {
        b.iter(|| generate(black_box(&spec)).map(|p| p.particles.len()))
    });
    g.finish();
}

criterion_group!(benches, bench_paper_beam, bench_large_block);
criterion_main!(benches);

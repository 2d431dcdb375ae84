//! Criterion bench of the explicit centred-difference cycle (SPEC §6) on a ~10k-contact jittered
//! lattice of discs with the Table 1 bond law: one cycle = every law evaluated through
//! `Model::evaluate` with the force scatter, then the damped velocity/displacement update.
//! Throughput is in contact updates (law evaluation + scatter) per second.

#[path = "../tests/explicit_models.rs"]
mod models;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rcdem::explicit::{Damping, Dynamics, MassScaling};
use rcdem::model::Model;
use std::hint::black_box;

/// A 60 × 60 jittered lattice (3600 discs, about 10 500 bonds), bottom row clamped, every
/// other disc displaced by a small random amount (elastic: far below the bond strength).
fn setup() -> (Model, Dynamics) {
    let n = 60;
    let (bodies, inter) = models::lattice(n, n, 2.0, 0.15, 11, &models::table1);
    let mut fixed = vec![[false; 3]; bodies.len()];
    fixed.iter_mut().take(n).for_each(|f| *f = [true; 3]);
    let model = Model::from_parts(bodies, &fixed, inter, &[], &[], None, models::T).unwrap();
    let mut d = Dynamics::new(&model, &[]);
    d.set_masses(&model, &MassScaling::default(), 1.0);
    let mut g = models::Jitter::new(5);
    for u in d.u.iter_mut() {
        *u = 1e-5 * g.uniform();
    }
    d.rest();
    (model, d)
}

fn cycle(c: &mut Criterion) {
    let (mut model, mut d) = setup();
    let contacts = model.interactions.len() as u64;
    let mut group = c.benchmark_group("explicit");
    group.throughput(Throughput::Elements(contacts));
    for (name, damping) in [
        ("cycle_local_damping", Damping::default()),
        ("cycle_adaptive", Damping::Adaptive),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let unb = d.forces(&mut model);
                black_box(unb.force);
                black_box(d.advance(&damping))
            })
        });
    }
    group.bench_function("laws_only", |b| {
        b.iter(|| black_box(d.forces(&mut model).force))
    });
    group.finish();
    println!(
        "{} bodies, {} equations, {contacts} contacts",
        model.bodies.len(),
        model.n_eq()
    );
}

/// CPU time of this thread (s), from `/proc/thread-self/schedstat` (Linux); `None` elsewhere.
fn thread_cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Contact updates per second of wall-clock and of CPU time over a fixed run: on a shared
/// machine the wall-clock rate of criterion also counts the time other processes hold the core.
fn cpu_rate(_: &mut Criterion) {
    let (mut model, mut d) = setup();
    let contacts = model.interactions.len() as f64;
    let cycles = 3000;
    let updates = contacts * cycles as f64;
    let parts: [(&str, Option<Damping>, bool); 4] = [
        ("cycle, local damping", Some(Damping::default()), true),
        ("cycle, adaptive damping", Some(Damping::Adaptive), true),
        ("laws only (Model::evaluate + norms)", None, true),
        ("integration only", Some(Damping::default()), false),
    ];
    for (name, damping, laws) in parts {
        let (w0, c0) = (std::time::Instant::now(), thread_cpu_seconds());
        for _ in 0..cycles {
            if laws {
                black_box(d.forces(&mut model).force);
            }
            if let Some(damping) = &damping {
                black_box(d.advance(damping));
            }
        }
        let wall = w0.elapsed().as_secs_f64();
        match (c0, thread_cpu_seconds()) {
            (Some(a), Some(b)) => println!(
                "{name}: {:.1} M contact updates/s wall-clock, {:.1} M/s CPU time ({:.0} % of a core), {:.1} µs CPU per cycle",
                updates / wall * 1e-6,
                updates / (b - a) * 1e-6,
                100.0 * (b - a) / wall,
                (b - a) / cycles as f64 * 1e6
            ),
            _ => println!("{name}: {:.1} M contact updates/s wall-clock", updates / wall * 1e-6),
        }
    }
}

criterion_group!(benches, cycle, cpu_rate);
criterion_main!(benches);

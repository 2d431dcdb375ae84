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
    // two workers for the parallel variant (as `rcdem run --threads 2`); ignored if the pool
    // already exists
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build_global();
    let contacts = setup().0.interactions.len() as u64;
    let mut group = c.benchmark_group("explicit");
    group.throughput(Throughput::Elements(contacts));
    // every bench starts from the same state (the cycles move the lattice on, and the speed of
    // the law pass depends on the state it is at)
    for (name, damping) in [
        ("cycle_local_damping", Damping::default()),
        ("cycle_adaptive", Damping::Adaptive),
    ] {
        let (mut model, mut d) = setup();
        group.bench_function(name, |b| {
            b.iter(|| {
                let unb = d.forces(&mut model);
                black_box(unb.force);
                black_box(d.advance(&damping))
            })
        });
    }
    let (mut model, mut d) = setup();
    group.bench_function("laws_only", |b| {
        b.iter(|| black_box(d.forces(&mut model).force))
    });
    // the product's parallel law pass (`rcdem run --threads 2`): the same cycle with the laws
    // updated by two threads of the global pool
    if rayon::current_num_threads() >= 2 {
        let (mut model, mut d) = setup();
        model.threads = 2;
        group.bench_function("cycle_local_damping_2_threads", |b| {
            b.iter(|| {
                let unb = d.forces(&mut model);
                black_box(unb.force);
                black_box(d.advance(&Damping::default()))
            })
        });
    }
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

/// Measurement only (not used by the solver): what a parallel `Model::evaluate` could gain. The
/// interactions are split into `threads` fixed parts, each evaluated by its own persistent
/// worker (the same `Interaction::evaluate`, gather and scatter as `Model::evaluate`) into its
/// own force vector, synchronised by a barrier every cycle; the parts are summed afterwards.
/// Returns the wall-clock contact-update rate over `cycles` cycles at a fixed `u`.
fn split_rate_with(model: &mut Model, u: &[f64], threads: usize, cycles: usize) -> f64 {
    use rcdem::model::FIXED;
    use std::sync::{Barrier, Mutex};
    let n = model.n_eq();
    let contacts = model.interactions.len() as f64;
    let Model {
        interactions,
        dofs,
        prescribed,
        ..
    } = model;
    let (dofs, prescribed) = (&*dofs, &*prescribed);
    let chunk = interactions.len().div_ceil(threads);
    let bufs: Vec<Mutex<Vec<f64>>> = (0..threads).map(|_| Mutex::new(vec![0.0; n])).collect();
    let barrier = Barrier::new(threads + 1);
    let mut f_int = vec![0.0; n];
    let w0 = std::time::Instant::now();
    std::thread::scope(|s| {
        for (part, buf) in interactions.chunks_mut(chunk).zip(&bufs) {
            let barrier = &barrier;
            s.spawn(move || {
                for _ in 0..cycles {
                    barrier.wait();
                    let mut buf = buf.lock().unwrap_or_else(|e| e.into_inner());
                    buf.fill(0.0);
                    for i in part.iter_mut() {
                        let (ea, eb) = (dofs.eq[i.a], dofs.eq[i.b]);
                        let (pa, pb) = (prescribed[i.a], prescribed[i.b]);
                        let mut d = [0.0; 6];
                        for k in 0..3 {
                            d[k] = if ea[k] == FIXED { pa[k] } else { u[ea[k]] };
                            d[k + 3] = if eb[k] == FIXED { pb[k] } else { u[eb[k]] };
                        }
                        i.evaluate(&d, false, false);
                        let f = i.forces();
                        for k in 0..3 {
                            if ea[k] != FIXED {
                                buf[ea[k]] += f[k];
                            }
                            if eb[k] != FIXED {
                                buf[eb[k]] += f[k + 3];
                            }
                        }
                    }
                    drop(buf);
                    barrier.wait();
                }
            });
        }
        for _ in 0..cycles {
            barrier.wait();
            barrier.wait();
            f_int.fill(0.0);
            for b in &bufs {
                let b = b.lock().unwrap_or_else(|e| e.into_inner());
                for (f, x) in f_int.iter_mut().zip(b.iter()) {
                    *f += x;
                }
            }
            black_box(f_int[0]);
        }
    });
    contacts * cycles as f64 / w0.elapsed().as_secs_f64()
}

/// Wall-clock rate of the law evaluations split over 1 and 2 persistent workers.
fn split_rate(_: &mut Criterion) {
    let (mut model, d) = setup();
    for threads in [1usize, 2] {
        let rate = split_rate_with(&mut model, &d.u, threads, 3000);
        println!(
            "laws split over {threads} persistent worker(s): {:.1} M contact updates/s wall-clock",
            rate * 1e-6
        );
    }
}

criterion_group!(benches, cycle, cpu_rate, split_rate);
criterion_main!(benches);

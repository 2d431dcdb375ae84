//! Criterion bench of one solve with the factor of the secant matrix on the AE8 beam (11,151
//! equations): the plain supernodal loops of `system::triangular` (what the implicit solver
//! uses) against faer's supernodal solve, and one numeric factorization.

use criterion::{criterion_group, criterion_main, Criterion};
use rcdem::system::System;
use std::hint::black_box;

fn solve(c: &mut Criterion) {
    let s = rcdem::scenario::Scenario::load(std::path::Path::new("scenarios/bosco_1990/ae8.toml"))
        .expect("the AE8 scenario");
    let (_, _, mut model) = rcdem::job::prepare(&s).expect("the AE8 model");
    let n = model.n_eq();
    let mut system = System::new(&model, faer::Par::Seq).expect("the system");
    let mut f = vec![0.0; n];
    model.evaluate(&vec![0.0; n], false, &mut f);
    system.assemble(&model, 1e-6);
    system.factorize().expect("the factor");
    let b = model.load.clone();
    let mut x = b.clone();
    let mut group = c.benchmark_group("ae8_secant");
    group.bench_function("solve_supernodal_loops", |bch| {
        bch.iter(|| {
            x.copy_from_slice(&b);
            system.faer_solves = false;
            system.solve_in_place(&mut x, 1).expect("solve");
            black_box(x[0])
        })
    });
    group.bench_function("solve_faer", |bch| {
        bch.iter(|| {
            x.copy_from_slice(&b);
            system.faer_solves = true;
            system.solve_in_place(&mut x, 1).expect("solve");
            black_box(x[0])
        })
    });
    group.bench_function("factorize", |bch| {
        bch.iter(|| black_box(system.factorize().expect("factor")))
    });
    group.finish();
}

criterion_group!(benches, solve);
criterion_main!(benches);

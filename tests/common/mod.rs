//! Small models with exact answers, shared by the path-following tests.
#![allow(dead_code)]

use rcdem::interaction::{particle_particle::DiscPair, Interaction, Kind};
use rcdem::law::{Elastic, ElastoPlastic, Law, MohrCoulomb, Softening};
use rcdem::model::{Body, BodyKind, Model};

pub const R: f64 = 2.0;
/// Contact stiffness k (N/mm), strength T0 (N), fracture energy 𝒢 (N·mm): k𝒢/T0² = 10.2.
pub const K: f64 = 1.0e6;
pub const T0: f64 = 1000.0;
pub const G: f64 = 10.2;

/// A softening contact law of strength `s0` (shear made strong so that only tension acts).
pub fn tension_law(s0: f64, g: f64) -> Law {
    let strong = Softening { s0: 1e12, g: 1e12 };
    Law::MohrCoulomb(MohrCoulomb {
        kn: K,
        ks: K,
        tension: Softening { s0, g },
        shear: strong,
        mu: 0.0,
    })
}

fn disc(k: usize) -> Body {
    Body {
        kind: BodyKind::Filler,
        x: [2.0 * R * k as f64, 0.0],
        size: R,
        axis: [1.0, 0.0],
    }
}

fn contact(a: usize, b: usize, law: Law) -> Interaction {
    let pair = DiscPair::new(disc(a).x, R, disc(b).x, R);
    Interaction::new(Kind::ParticleParticle, a, b, pair.kinematics(), law)
}

/// A chain of `n` contacts along x (n + 1 discs, disc 0 fixed, only ux free) pulled at the last
/// disc; contact `weak` has strength `0.99 T0`. Optionally a parallel elastic–plastic bar from
/// disc 0 to the last disc with stiffness `bar_k` and yield force `bar_fy`.
pub fn chain(n: usize, weak: usize, bar: Option<(f64, f64)>) -> Model {
    let bodies: Vec<Body> = (0..=n).map(disc).collect();
    let mut fixed = vec![[false, true, true]; n + 1];
    fixed[0] = [true; 3];
    let mut inter: Vec<Interaction> = (0..n)
        .map(|k| {
            let s0 = if k == weak { 0.99 * T0 } else { T0 };
            contact(k, k + 1, tension_law(s0, G))
        })
        .collect();
    if let Some((bar_k, bar_fy)) = bar {
        let pair = DiscPair::new(disc(0).x, R, disc(n).x, R);
        let law = Law::ElastoPlastic(ElastoPlastic {
            k: [bar_k, 0.0, 0.0],
            f_max: bar_fy,
        });
        inter.push(Interaction::new(Kind::BarBar, 0, n, pair.kinematics(), law));
    }
    let load = [(n, 0, 1.0)];
    Model::from_parts(bodies, &fixed, inter, &load, &load, None, 1.0).unwrap()
}

/// One softening contact (disc 0–1) in series with an elastic spring `k_e` (disc 1–2).
pub fn softening_in_series(k_e: f64) -> Model {
    let bodies: Vec<Body> = (0..3).map(disc).collect();
    let mut fixed = vec![[false, true, true]; 3];
    fixed[0] = [true; 3];
    let inter = vec![
        contact(0, 1, tension_law(T0, G)),
        contact(1, 2, Law::Elastic(Elastic { k: [k_e, 0.0, 0.0] })),
    ];
    let load = [(2, 0, 1.0)];
    Model::from_parts(bodies, &fixed, inter, &load, &load, None, 1.0).unwrap()
}

/// Inverse of the Rokugo envelope on its softening part: `w` with `φ(w) = p`.
pub fn softening_opening(s0: f64, g: f64, p: f64) -> f64 {
    let s = Softening { s0, g };
    let (w1, wc) = (s.w1(), s.wc());
    if p >= 0.25 * s0 {
        (1.0 - p / s0) * w1 / 0.75
    } else {
        wc - p * (wc - w1) / (0.25 * s0)
    }
}

/// Two discs in contact along x (disc 0 fixed, disc 1 free in ux and uy) pressed together by a
/// constant force `n` and sheared by the proportional load along y. Table 1 law.
pub fn shear_patch(n: f64) -> Model {
    let bodies: Vec<Body> = (0..2).map(disc).collect();
    let fixed = vec![[true; 3], [false, false, true]];
    let law = MohrCoulomb::for_discs(
        R,
        R,
        2.0 * R,
        150.0,
        26_800.0,
        0.25,
        5.5,
        70.0,
        0.2,
        0.016,
        0.75,
    );
    let inter = vec![contact(0, 1, Law::MohrCoulomb(law))];
    let load = [(1, 1, 1.0)];
    let mut m = Model::from_parts(bodies, &fixed, inter, &load, &load, None, 150.0).unwrap();
    m.dead_load[0] = -n; // equation 0 is ux of disc 1
    m
}

/// The Table 1 law of `shear_patch`.
pub fn patch_law() -> MohrCoulomb {
    MohrCoulomb::for_discs(
        R,
        R,
        2.0 * R,
        150.0,
        26_800.0,
        0.25,
        5.5,
        70.0,
        0.2,
        0.016,
        0.75,
    )
}

/// A load–deflection path from `(deflection mm, load kN)` points, one record per point.
pub fn curve(points: &[(f64, f64)]) -> Vec<rcdem::record::StepRecord> {
    points
        .iter()
        .enumerate()
        .map(|(k, &(d, p))| rcdem::record::StepRecord {
            step: k + 1,
            deflection_mm: d,
            load_kn: p,
            ..Default::default()
        })
        .collect()
}

/// The energy audit of a path with dynamic jumps: |W − E − D − L| ≤ 1e-3 W at every step, and
/// the energy the damping took (L) never falls by more than 1e-4 W (a loose state's residual
/// work): a jump's damping can only take energy.
pub fn assert_energy_with_jumps(records: &[rcdem::record::StepRecord]) {
    let mut before = 0.0;
    for r in records {
        assert!(
            r.damped_j >= before - 1e-4 * r.external_work_j,
            "step {} ({}): the damping's energy fell from {before:.6e} to {:.6e} J",
            r.step,
            r.control,
            r.damped_j
        );
        assert!(
            r.energy_error.abs() <= 1e-3,
            "step {} ({}): |W − E − D − L|/W = {:.2e}",
            r.step,
            r.control,
            r.energy_error
        );
        before = r.damped_j;
    }
}

/// A finished validation run of `case` with `seed` and the given records (no files on disk):
/// completed (stopped by max deflection) or not (stopped by the step cap).
pub fn seed_run(
    case: &rcdem::validate::cases::Case,
    seed: u64,
    records: Vec<rcdem::record::StepRecord>,
    completed: bool,
) -> rcdem::validate::runs::SeedRun {
    let mut s = rcdem::scenario::Scenario::load(&case.scenario).unwrap();
    s.seed = seed;
    rcdem::validate::runs::SeedRun {
        case_id: case.id.clone(),
        seed,
        dir: std::path::PathBuf::from(format!("/nonexistent/{}/seed{seed}", case.id)),
        command: format!(
            "rcdem run {} --seed {seed} --out x",
            case.scenario.display()
        ),
        scenario: Some(s),
        summary: Some(rcdem::validate::readback::RunSummary {
            completed,
            stop_reason: if completed {
                "max deflection reached".into()
            } else {
                "max_steps reached".into()
            },
            ..Default::default()
        }),
        records,
        error: None,
        reused: false,
    }
}

/// `validate::analyse` of synthetic runs against the committed references, into a temporary
/// folder (named by `tag` and the process) that is removed afterwards.
pub fn analyse_in_temp(
    tag: &str,
    cases: &[rcdem::validate::cases::Case],
    runs: &[rcdem::validate::runs::SeedRun],
) -> rcdem::validate::ValidationReport {
    let refs =
        rcdem::validate::reference::References::load(std::path::Path::new("validation/reference"))
            .unwrap();
    let out = std::env::temp_dir().join(format!("rcdem-{tag}-{}", std::process::id()));
    let r = rcdem::validate::analyse(cases, runs, &refs, &out).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    r
}

/// The small notched beam of `tests/data/notched_beam_small.toml`, built, with its settings;
/// `max_iterations` and `jump_cycles` override the scenario's (6 iterations make the attempts on
/// the softening branch fail, so that jumps cross it).
pub fn notched_beam(
    max_iterations: Option<usize>,
    jump_cycles: Option<usize>,
) -> (Model, rcdem::implicit::Settings) {
    let s =
        rcdem::scenario::Scenario::load(std::path::Path::new("tests/data/notched_beam_small.toml"))
            .unwrap();
    let (_, _, model) = rcdem::job::prepare(&s).unwrap();
    let mut settings = rcdem::implicit::Settings::from_scenario(&s, &model);
    if let Some(m) = max_iterations {
        settings.max_iterations = m;
    }
    if let Some(j) = jump_cycles {
        settings.jump_cycles = j;
    }
    (model, settings)
}

/// An observer that keeps the checkpoints before the steps `at`, and asks the run to stop (the
/// process-wide request) once step `stop_in` has begun.
#[derive(Default)]
pub struct Checkpoints {
    pub at: Vec<usize>,
    pub stop_in: Option<usize>,
    pub taken: Vec<rcdem::implicit::PathCheckpoint>,
}

impl rcdem::implicit::Observer for Checkpoints {
    fn on_step(
        &mut self,
        _: &Model,
        _: &[f64],
        _: &rcdem::record::StepRecord,
        _: bool,
    ) -> Result<(), rcdem::error::SolverError> {
        Ok(())
    }

    fn keeps_checkpoints(&self) -> bool {
        true
    }

    fn wants_checkpoint(&mut self, next_step: usize, _stopping: bool) -> bool {
        if self.stop_in == Some(next_step) {
            rcdem::interrupt::request();
        }
        self.at.contains(&next_step)
    }

    fn on_checkpoint(
        &mut self,
        cp: &rcdem::implicit::PathCheckpoint,
    ) -> Result<(), rcdem::error::SolverError> {
        self.taken.push(cp.clone());
        Ok(())
    }
}

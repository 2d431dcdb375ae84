//! The validation cases: which scenario file, what it validates, and the quick subset.
//!
//! Every case is one scenario of `scenarios/` run unchanged except for its seed (and, for the
//! cross-check of the paper's own method, the solver: `rcdem run --solver explicit`); the micro-
//! properties are the paper's (Tables 1(a) and 3(a)) and are never tuned here.

use crate::scenario::SolverKind;
use std::path::PathBuf;

/// Which calibration table a block test belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Table {
    /// Table 1: the Bosco concrete, 160 × 160 mm assemblies.
    One,
    /// Table 3: the Bažant–Kazemi micro-concrete, 80 × 160 mm assemblies.
    Three,
}

impl Table {
    /// "Table 1(b)" or "Table 3(b)".
    pub fn macro_label(&self) -> &'static str {
        match self {
            Table::One => "Table 1(b)",
            Table::Three => "Table 3(b)",
        }
    }

    /// Report section of the table's blocks, "Calibration — Table 1".
    pub fn section(&self) -> String {
        format!(
            "Calibration — {}",
            self.macro_label().trim_end_matches("(b)")
        )
    }
}

/// Uniaxial test of a calibration block.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlockTest {
    Tension,
    Compression,
}

/// What a case validates.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseKind {
    /// A calibration block (macro E, ν, strength, fracture energy). With `platen_friction`
    /// (the scenario's `loading.platen_friction`), a block of the platen study: its platens hold
    /// the block by Coulomb friction instead of the bonded ties of SPEC §3.4, and its rows are
    /// information beside the bonded block's targets.
    Calibration {
        table: Table,
        test: BlockTest,
        platen_friction: Option<f64>,
    },
    /// A Bosco et al. (1990) beam: Table 2 label ("AE4") and the bond factor K.
    Bosco { label: String, k: f64 },
    /// A Bažant–Kazemi (1991) beam of effective depth `d_mm`.
    Shear { d_mm: f64 },
}

/// One validation case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Folder name under the output directory, e.g. `ae4_k5`.
    pub id: String,
    /// Scenario file, relative to the repository root.
    pub scenario: PathBuf,
    pub kind: CaseKind,
    /// The solver instead of the scenario's `solver.kind` (`None`: the scenario's). A case with
    /// another solver than its scenario's is a cross-check: its rows are information beside
    /// the targets of the scenario's own case.
    pub solver: Option<SolverKind>,
}

impl Case {
    /// A case named `id` for the scenario at `scenario`, with the scenario's solver.
    pub fn new(id: &str, scenario: &str, kind: CaseKind) -> Case {
        Case {
            id: id.to_string(),
            scenario: PathBuf::from(scenario),
            kind,
            solver: None,
        }
    }

    /// The same case run with `solver`.
    pub fn with_solver(self, solver: SolverKind) -> Case {
        Case {
            solver: Some(solver),
            ..self
        }
    }

    /// Whether the case runs with the explicit solver instead of its scenario's.
    pub fn explicit_cross_check(&self) -> bool {
        self.solver == Some(SolverKind::Explicit)
    }
}

/// The bond factors of the paper (§2.4): low and high stiffness bond.
pub const K_LOW: f64 = 0.001;
pub const K_HIGH: f64 = 5.0;

/// The calibration blocks of Tables 1 and 3.
pub fn calibration_cases() -> Vec<Case> {
    vec![
        Case::new(
            "table1_tension",
            "scenarios/calibration/table1_tension.toml",
            CaseKind::Calibration {
                table: Table::One,
                test: BlockTest::Tension,
                platen_friction: None,
            },
        ),
        Case::new(
            "table1_compression",
            "scenarios/calibration/table1_compression.toml",
            CaseKind::Calibration {
                table: Table::One,
                test: BlockTest::Compression,
                platen_friction: None,
            },
        ),
        Case::new(
            "table3_compression",
            "scenarios/calibration/table3_compression.toml",
            CaseKind::Calibration {
                table: Table::Three,
                test: BlockTest::Compression,
                platen_friction: None,
            },
        ),
    ]
}

/// The platen study of the Table 1 compression block: the same block and seeds on platens with
/// Coulomb friction μ_p = 0 (lubricated), 0.1 and 0.2 (dry steel), beside the bonded platens of
/// the target row — how much of σ_c the end restraint decides (session 17).
pub fn platen_cases() -> Vec<Case> {
    [
        ("table1_compression_mu0", 0.0),
        ("table1_compression_mu0_1", 0.1),
        ("table1_compression_mu0_2", 0.2),
    ]
    .iter()
    .map(|&(id, mu)| {
        Case::new(
            id,
            &format!("scenarios/calibration/{id}.toml"),
            CaseKind::Calibration {
                table: Table::One,
                test: BlockTest::Compression,
                platen_friction: Some(mu),
            },
        )
    })
    .collect()
}

/// The cross-check of the Table 1 tension block with the paper's own method: the same block and
/// seeds run by the explicit centred-difference solver with density scaling (SPEC §6), whose
/// plate moves in prescribed increments and so cannot follow the snap-back after the peak (the
/// energy the implicit path gives back to the plate along it goes into the motion of the drop
/// and the damping) — what the work of fracture of a plate-controlled test is (session 20).
pub fn explicit_cases() -> Vec<Case> {
    explicit_variants(calibration_cases(), &["table1_tension"])
}

/// The cases `ids` of `cases` run by the explicit solver, each named `<id>_explicit`.
fn explicit_variants(cases: Vec<Case>, ids: &[&str]) -> Vec<Case> {
    cases
        .into_iter()
        .filter(|c| ids.contains(&c.id.as_str()))
        .map(|c| Case {
            id: format!("{}_explicit", c.id),
            ..c.with_solver(SolverKind::Explicit)
        })
        .collect()
}

/// The cross-check of a Bosco beam with the paper's own method: the plain beam AE0 and its seeds
/// run by the explicit solver (SPEC §6, session 21): the paper's method on the paper's beam.
pub fn explicit_beam_cases() -> Vec<Case> {
    explicit_variants(bosco_cases(), &["ae0"])
}

/// The Bosco beams of Table 2: AE0–AE10 with K = 0.001 and AE4–AE10 with K = 5.
pub fn bosco_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for (file, label) in [
        ("ae0", "AE0"),
        ("ae4", "AE4"),
        ("ae5", "AE5"),
        ("ae8", "AE8"),
        ("ae10", "AE10"),
    ] {
        cases.push(bosco(file, label, K_LOW));
    }
    for (file, label) in [
        ("ae4_k5", "AE4"),
        ("ae5_k5", "AE5"),
        ("ae8_k5", "AE8"),
        ("ae10_k5", "AE10"),
    ] {
        cases.push(bosco(file, label, K_HIGH));
    }
    cases
}

fn bosco(file: &str, label: &str, k: f64) -> Case {
    Case::new(
        file,
        &format!("scenarios/bosco_1990/{file}.toml"),
        CaseKind::Bosco {
            label: label.to_string(),
            k,
        },
    )
}

/// The Bažant–Kazemi beams, d = 40.64, 60.96 and 81.28 mm.
pub fn shear_cases() -> Vec<Case> {
    [("d40", 40.64), ("d61", 60.96), ("d81", 81.28)]
        .iter()
        .map(|&(file, d_mm)| {
            Case::new(
                file,
                &format!("scenarios/bazant_kazemi_1991/{file}.toml"),
                CaseKind::Shear { d_mm },
            )
        })
        .collect()
}

/// Every case of the full validation.
pub fn full_cases() -> Vec<Case> {
    let mut cases = calibration_cases();
    cases.extend(explicit_cases());
    cases.extend(platen_cases());
    cases.extend(bosco_cases());
    cases.extend(explicit_beam_cases());
    cases.extend(shear_cases());
    cases
}

/// The quick subset (run with one seed): the Table 1 tension block by both solvers (E, ν, σ_t,
/// G_t and SPEC §6's cross-check), the Bosco beams AE0, AE5, AE8 with K = 0.001 and AE5 with
/// K = 5 (Table 2 peaks, the plain, the brittle and the ductile reinforced response, K = 5
/// against K = 0.001), and AE0 by the explicit solver: 60 s with `--jobs 2`, measured in session
/// 21 (the shear beams take 6 min and more each).
pub fn quick_cases() -> Vec<Case> {
    const QUICK: [&str; 7] = [
        "table1_tension",
        "table1_tension_explicit",
        "ae0",
        "ae5",
        "ae8",
        "ae5_k5",
        "ae0_explicit",
    ];
    full_cases()
        .into_iter()
        .filter(|c| QUICK.contains(&c.id.as_str()))
        .collect()
}

//! The reference values (`validation/reference/*.csv`): the paper's Tables 1(b), 2 and 3(b) and
//! the Bažant–Sun (1987) formula estimates for the Bažant–Kazemi beams. Every file has a
//! `source` column; the readers check the columns and the numbers and name the file and row of
//! anything wrong.

use super::ValidateError;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// File names inside the reference directory.
pub const TABLE1B: &str = "table1b_macro.csv";
pub const TABLE2: &str = "table2_bosco_peaks.csv";
pub const TABLE3B: &str = "table3b_macro.csv";
pub const BAZANT_KAZEMI: &str = "bazant_kazemi.csv";

/// One macro-property of a calibration table (`quantity` is `E`, `nu`, `G_t`, `sigma_t` or
/// `sigma_c`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct MacroProperty {
    pub quantity: String,
    pub unit: String,
    pub value: f64,
    pub source: String,
}

/// One row of Table 2: maximum loads of a Bosco beam (kN); the plain beam has no K = 5 value.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct BoscoPeak {
    pub case: String,
    pub steel: String,
    pub yield_mpa: Option<f64>,
    pub p_exp_kn: f64,
    pub p_num_k0001_kn: f64,
    pub p_num_k5_kn: Option<f64>,
    pub source: String,
}

/// One row of the Bažant–Kazemi file: formula estimates (`kind` = `formula`), not test data.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct ShearEstimate {
    pub d_mm: f64,
    pub steel_area_mm2: f64,
    pub v_u_mpa: f64,
    pub v_kn: f64,
    pub p_kn: f64,
    pub kind: String,
    pub source: String,
}

/// All reference values.
#[derive(Debug, Clone, PartialEq)]
pub struct References {
    pub table1b: Vec<MacroProperty>,
    pub table2: Vec<BoscoPeak>,
    pub table3b: Vec<MacroProperty>,
    pub shear: Vec<ShearEstimate>,
}

impl References {
    /// Read the four files from `dir`.
    pub fn load(dir: &Path) -> Result<References, ValidateError> {
        if !dir.is_dir() {
            return Err(ValidateError::NoReferences {
                path: dir.to_path_buf(),
            });
        }
        Ok(References {
            table1b: read_csv(&dir.join(TABLE1B))?,
            table2: read_csv(&dir.join(TABLE2))?,
            table3b: read_csv(&dir.join(TABLE3B))?,
            shear: read_csv(&dir.join(BAZANT_KAZEMI))?,
        })
    }

    /// The macro-properties of a calibration table.
    pub fn macro_table(&self, table: super::cases::Table) -> &[MacroProperty] {
        match table {
            super::cases::Table::One => &self.table1b,
            super::cases::Table::Three => &self.table3b,
        }
    }

    /// The Table 2 row of a Bosco case label (`AE4`).
    pub fn bosco(&self, label: &str) -> Option<&BoscoPeak> {
        self.table2
            .iter()
            .find(|r| r.case.eq_ignore_ascii_case(label))
    }

    /// The formula estimate of the beam of effective depth `d_mm` (to 0.1 mm).
    pub fn shear_estimate(&self, d_mm: f64) -> Option<&ShearEstimate> {
        self.shear.iter().find(|r| (r.d_mm - d_mm).abs() < 0.1)
    }
}

/// The value of `quantity` in a macro table, if listed.
pub fn macro_value(rows: &[MacroProperty], quantity: &str) -> Option<f64> {
    rows.iter()
        .find(|r| r.quantity == quantity)
        .map(|r| r.value)
}

/// Rows of a reference file; every numeric field must be finite and every `source` non-empty.
pub fn read_csv<T: for<'de> Deserialize<'de> + HasSource>(
    path: &Path,
) -> Result<Vec<T>, ValidateError> {
    let bad = |message: String| ValidateError::Reference {
        path: path.to_path_buf(),
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| bad(e.to_string()))?;
    let mut rows = Vec::new();
    for (k, row) in reader.deserialize::<T>().enumerate() {
        let row = row.map_err(|e| bad(format!("row {}: {e}", k + 1)))?;
        if row.source().trim().is_empty() {
            return Err(bad(format!("row {}: empty `source`", k + 1)));
        }
        if let Some(v) = row.numbers().into_iter().find(|v| !v.is_finite()) {
            return Err(bad(format!("row {}: non-finite value {v}", k + 1)));
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(bad("no rows".into()));
    }
    Ok(rows)
}

/// What the reader checks on every row.
pub trait HasSource {
    /// The `source` column.
    fn source(&self) -> &str;
    /// The numeric fields that are present.
    fn numbers(&self) -> Vec<f64>;
}

impl HasSource for MacroProperty {
    fn source(&self) -> &str {
        &self.source
    }
    fn numbers(&self) -> Vec<f64> {
        vec![self.value]
    }
}

impl HasSource for BoscoPeak {
    fn source(&self) -> &str {
        &self.source
    }
    fn numbers(&self) -> Vec<f64> {
        [
            Some(self.p_exp_kn),
            Some(self.p_num_k0001_kn),
            self.p_num_k5_kn,
            self.yield_mpa,
        ]
        .into_iter()
        .flatten()
        .collect()
    }
}

impl HasSource for ShearEstimate {
    fn source(&self) -> &str {
        &self.source
    }
    fn numbers(&self) -> Vec<f64> {
        vec![
            self.d_mm,
            self.steel_area_mm2,
            self.v_u_mpa,
            self.v_kn,
            self.p_kn,
        ]
    }
}

/// Bažant & Sun (1987) nominal diagonal-shear strength (MPa) of a beam without stirrups
/// (notes/mechanics.md §9.3): `v_u = 0.54 ρ^⅓ [√f_c + 249 √(ρ/(a/d)⁵)] (1 + √(5.08/d_a)) /
/// √(1 + d/(25 d_a))`, with `f_c` in MPa, `d` and `d_a` in mm. A formula, not test data.
pub fn bazant_sun_1987(f_c: f64, rho: f64, a_over_d: f64, d_a: f64, d: f64) -> f64 {
    0.54 * rho.cbrt()
        * (f_c.sqrt() + 249.0 * (rho / a_over_d.powi(5)).sqrt())
        * (1.0 + (5.08 / d_a).sqrt())
        / (1.0 + d / (25.0 * d_a)).sqrt()
}

/// Default reference directory relative to the repository root.
pub fn default_dir() -> PathBuf {
    PathBuf::from("validation/reference")
}

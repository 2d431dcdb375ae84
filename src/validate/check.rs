//! One checked number: a target, a measured value and the verdict.
//!
//! Verdicts are pure functions of the target and the value, so the report writer can be tested
//! on synthetic numbers. A value that could not be measured carries the reason instead.

/// What a measured value is compared with.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// `|m − reference| ≤ tolerance · |reference|` (tolerance as a fraction, e.g. 0.10).
    Within { reference: f64, tolerance: f64 },
    /// `m < bound` (strictly).
    Below(f64),
    /// `m ≥ bound`.
    AtLeast(f64),
    /// `lo ≤ m ≤ hi`.
    Between(f64, f64),
    /// Reported for information only; no verdict.
    Info,
}

/// Outcome of one check.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    Pass,
    Miss,
    /// Not measured; the reason says why (a run that did not complete, a missing file…).
    NoData(String),
    /// Informational row without a target.
    Info,
}

impl Verdict {
    /// The word printed in the report.
    pub fn label(&self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Miss => "MISS",
            Verdict::NoData(_) => "NO DATA",
            Verdict::Info => "info",
        }
    }
}

/// A measured value, or the reason there is none.
#[derive(Debug, Clone, PartialEq)]
pub enum Measured {
    Value(f64),
    Missing(String),
}

impl Measured {
    /// The value, if any.
    pub fn value(&self) -> Option<f64> {
        match self {
            Measured::Value(v) => Some(*v),
            Measured::Missing(_) => None,
        }
    }
}

/// Whether `m` meets `target` (`None` for [`Target::Info`]). Non-finite values never pass.
pub fn meets(target: &Target, m: f64) -> Option<bool> {
    if matches!(target, Target::Info) {
        return None;
    }
    if !m.is_finite() {
        return Some(false);
    }
    Some(match *target {
        Target::Within {
            reference,
            tolerance,
        } => (m - reference).abs() <= tolerance * reference.abs(),
        Target::Below(b) => m < b,
        Target::AtLeast(b) => m >= b,
        Target::Between(lo, hi) => (lo..=hi).contains(&m),
        Target::Info => unreachable!("handled above"),
    })
}

/// The verdict of a measurement against a target.
pub fn verdict(target: &Target, measured: &Measured) -> Verdict {
    match measured {
        Measured::Missing(reason) => Verdict::NoData(reason.clone()),
        Measured::Value(m) => match meets(target, *m) {
            None => Verdict::Info,
            Some(true) => Verdict::Pass,
            Some(false) => Verdict::Miss,
        },
    }
}

/// Relative deviation `(m − reference)/reference` (NaN for a zero reference).
pub fn deviation(m: f64, reference: f64) -> f64 {
    if reference == 0.0 {
        f64::NAN
    } else {
        (m - reference) / reference
    }
}

/// One row of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// Report section (e.g. "Calibration — Table 1").
    pub section: String,
    /// What was measured, e.g. "E (linear solve)".
    pub quantity: String,
    /// Unit of the value and the target ("GPa", "kN", "" for ratios).
    pub unit: String,
    pub target: Target,
    /// Where the target comes from (e.g. "Table 1(b)").
    pub target_source: String,
    /// The value the verdict is taken on (the mean over seeds where there are several).
    pub measured: Measured,
    /// Per-seed values and their spread, or other detail printed next to the value.
    pub detail: String,
    pub verdict: Verdict,
    /// Commands that reproduce the runs behind the number.
    pub commands: Vec<String>,
}

impl Check {
    /// A check with its verdict computed from the target and the measurement.
    pub fn new(
        section: &str,
        quantity: &str,
        unit: &str,
        target: Target,
        target_source: &str,
        measured: Measured,
    ) -> Check {
        let verdict = verdict(&target, &measured);
        Check {
            section: section.to_string(),
            quantity: quantity.to_string(),
            unit: unit.to_string(),
            target,
            target_source: target_source.to_string(),
            measured,
            detail: String::new(),
            verdict,
            commands: Vec::new(),
        }
    }

    /// The same check with `detail` set.
    pub fn with_detail(mut self, detail: impl Into<String>) -> Check {
        self.detail = detail.into();
        self
    }

    /// The same check, passed only when every seed's value meets the target as well as their
    /// mean (for a quantity whose mean says nothing of its seeds: a 5° and an 85° crack do not
    /// make a 45° one); the seeds outside the target are named in the detail. Seeds without a
    /// value are left out, as they are of the mean (the detail of [`aggregate`] names them with
    /// their reason). Call it after
    /// [`Check::with_detail`].
    pub fn for_every_seed(mut self, values: &[(u64, Result<f64, String>)]) -> Check {
        let outside: Vec<String> = values
            .iter()
            .filter_map(|(s, v)| match v {
                Ok(x) if meets(&self.target, *x) == Some(false) => Some(format!("seed {s}")),
                _ => None,
            })
            .collect();
        if outside.is_empty() {
            return self;
        }
        if self.verdict == Verdict::Pass {
            self.verdict = Verdict::Miss;
        }
        let note = format!(
            "every seed must meet the target: {} outside it",
            outside.join(", ")
        );
        self.detail = if self.detail.is_empty() {
            note
        } else {
            format!("{}; {note}", self.detail)
        };
        self
    }

    /// The same check with the reproducing commands set.
    pub fn with_commands(mut self, commands: Vec<String>) -> Check {
        self.commands = commands;
        self
    }
}

/// Mean and range (max − min) of a set of values; `None` when empty or any value is non-finite.
pub fn mean_and_range(values: &[f64]) -> Option<(f64, f64)> {
    if values.is_empty() || values.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some((mean, hi - lo))
}

/// The mean over seeds of per-seed values (or the reasons they are missing), and the per-seed
/// detail. Seeds without a value are left out of the mean and named with their reason in the
/// detail; with no value at all the measurement is missing, with every reason.
pub fn aggregate(
    values: &[(u64, Result<f64, String>)],
    unit: &str,
    digits: usize,
) -> (Measured, String) {
    let ok: Vec<f64> = values
        .iter()
        .filter_map(|(_, v)| v.as_ref().ok().copied())
        .collect();
    let reasons: Vec<String> = values
        .iter()
        .filter_map(|(s, v)| v.as_ref().err().map(|e| format!("seed {s}: {e}")))
        .collect();
    let Some((mean, range)) = mean_and_range(&ok) else {
        let why = if reasons.is_empty() {
            "no seed gave a value".to_string()
        } else {
            reasons.join("; ")
        };
        return (Measured::Missing(why), String::new());
    };
    let mut detail: Vec<String> = values
        .iter()
        .filter_map(|(s, v)| v.as_ref().ok().map(|x| format!("seed {s}: {x:.digits$}")))
        .collect();
    if ok.len() > 1 {
        detail.push(
            format!("range {range:.digits$} {unit}")
                .trim_end()
                .to_string(),
        );
    }
    if !reasons.is_empty() {
        detail.push(format!(
            "mean of {} of {} seeds; no data for {}",
            ok.len(),
            values.len(),
            reasons.join("; ")
        ));
    }
    (Measured::Value(mean), detail.join("; "))
}

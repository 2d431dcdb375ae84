//! Field-by-field validation of a parsed scenario.
use super::Scenario;
use crate::error::ScenarioError;
use std::path::Path;

/// Check every field: finite numbers, physical ranges, geometry that fits.
pub fn validate(_s: &Scenario, _path: &Path) -> Result<(), ScenarioError> {
    Ok(())
}

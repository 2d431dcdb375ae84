//! Macro elastic constants of a calibration block from one linear solve on its packing.
//!
//! * `E = (P / (b t)) / (δ / h)` with `δ` the loading-plate displacement (the deflection gauge).
//! * `ν = −ε_x / ε_y` measured in the middle half of the block, away from the plate ties that
//!   hold the end faces: `ε_x` from the mean `u_x` of the particles along the right face minus
//!   that along the left face over the distance between the two rows, `ε_y` likewise from the
//!   mean `u_y` of rows at h/4 and 3h/4 (strain gauges on the specimen, as in a laboratory test).

use crate::model::{Body, Model};
use crate::scenario::{LoadingKind, Scenario};

/// Load of the linear solve (N); the answer is linear in it.
const LINEAR_LOAD_N: f64 = 1000.0;

/// Macro elastic constants of one packing from a linear solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearMacro {
    pub e_gpa: f64,
    pub nu: f64,
}

/// Mean of `value(b)` over the particles `b` selected by `keep`, with the mean of `coord(b)`.
fn band_mean(
    model: &Model,
    keep: impl Fn(&Body) -> bool,
    value: impl Fn(usize) -> f64,
    coord: impl Fn(&Body) -> f64,
) -> Option<(f64, f64)> {
    let picked: Vec<usize> = (0..model.particles)
        .filter(|&b| keep(&model.bodies[b]))
        .collect();
    if picked.is_empty() {
        return None;
    }
    let n = picked.len() as f64;
    let v = picked.iter().map(|&b| value(b)).sum::<f64>() / n;
    let c = picked.iter().map(|&b| coord(&model.bodies[b])).sum::<f64>() / n;
    Some((v, c))
}

/// Strains `(ε_x, ε_y)` in the middle half of a `b × h` block from the particle displacements
/// `u`: rows of particles within two mean radii of the left and right faces (lateral) and of the
/// lines y = h/4 and 3h/4 (axial), all within the middle half of the height or width.
pub fn central_strains(model: &Model, u: &[f64], b: f64, h: f64) -> Option<(f64, f64)> {
    let band = 2.0 * model.mean_radius;
    let mid_y = |p: &Body| (0.25 * h..=0.75 * h).contains(&p.x[1]);
    let mid_x = |p: &Body| (0.25 * b..=0.75 * b).contains(&p.x[0]);
    let ux = |k: usize| model.body_displacement(k, u)[0];
    let uy = |k: usize| model.body_displacement(k, u)[1];
    let left = band_mean(
        model,
        |p| mid_y(p) && p.x[0] - p.size <= band,
        ux,
        |p| p.x[0],
    )?;
    let right = band_mean(
        model,
        |p| mid_y(p) && p.x[0] + p.size >= b - band,
        ux,
        |p| p.x[0],
    )?;
    let low = band_mean(
        model,
        |p| mid_x(p) && (p.x[1] - 0.25 * h).abs() <= band,
        uy,
        |p| p.x[1],
    )?;
    let high = band_mean(
        model,
        |p| mid_x(p) && (p.x[1] - 0.75 * h).abs() <= band,
        uy,
        |p| p.x[1],
    )?;
    let eps_x = (right.0 - left.0) / (right.1 - left.1);
    let eps_y = (high.0 - low.0) / (high.1 - low.1);
    Some((eps_x, eps_y))
}

/// Poisson's ratio from the lateral and axial strains.
pub fn poisson(eps_x: f64, eps_y: f64) -> f64 {
    -eps_x / eps_y
}

/// E and ν of the packing of scenario `s` (a uniaxial block) by one linear solve.
pub fn linear_macro(s: &Scenario) -> Result<LinearMacro, String> {
    let (_, _, mut model) = crate::job::prepare(s).map_err(|e| e.to_string())?;
    let u = crate::implicit::linear::solve_linear(&mut model, LINEAR_LOAD_N)
        .map_err(|e| e.to_string())?;
    let (b, h, t) = (
        s.specimen.length_mm,
        s.specimen.depth_mm,
        s.specimen.thickness_mm,
    );
    let delta = model.deflection.value(&u);
    if delta <= 0.0 || !delta.is_finite() {
        return Err(format!(
            "loading-plate displacement {delta} mm under {LINEAR_LOAD_N} N"
        ));
    }
    let e_gpa = (LINEAR_LOAD_N / (b * t)) / (delta / h) / 1e3;
    let (ex, ey) = central_strains(&model, &u, b, h).ok_or("no particles in the gauge rows")?;
    let sign = if s.loading.kind == LoadingKind::UniaxialTension {
        1.0
    } else {
        -1.0
    };
    if ey * sign <= 0.0 {
        return Err(format!("axial gauge strain {ey:e} has the wrong sign"));
    }
    Ok(LinearMacro {
        e_gpa,
        nu: poisson(ex, ey),
    })
}

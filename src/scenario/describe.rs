//! A readable summary of what a scenario will build, for `rcdem check` (SPEC §7).

use super::validate::short;
use super::{AggregateClass, Concrete, Control, LoadingKind, Reinforcement, Scenario, SolverKind};
use crate::packing::{Face, PlateRole, PlateSpec};
use std::fmt::Write;

impl Scenario {
    /// A multi-line summary: specimen, packing targets, materials with the derived contact values
    /// of a filler–filler contact, bars with their steel area, loading with the plate positions,
    /// solver settings. Every line ends with `\n`.
    pub fn describe(&self) -> String {
        let mut out = String::new();
        let mut line = |s: String| {
            out.push_str(&s);
            out.push('\n');
        };
        line(format!("scenario `{}` (seed {})", self.name, self.seed));
        for l in self.specimen_lines() {
            line(l);
        }
        for l in self.packing_lines() {
            line(l);
        }
        for l in concrete_lines(
            &self.concrete,
            self.packing.filler_diameter_mm,
            self.specimen.thickness_mm,
        ) {
            line(l);
        }
        for l in self.reinforcement_lines() {
            line(l);
        }
        for l in self.loading_lines() {
            line(l);
        }
        for l in self.solver_lines() {
            line(l);
        }
        out
    }

    fn specimen_lines(&self) -> Vec<String> {
        let s = &self.specimen;
        let notch = if s.notch_depth_mm > 0.0 {
            format!(
                "notch {} mm deep, {} mm wide at mid-length on the bottom face",
                short(s.notch_depth_mm),
                short(s.notch_width_mm)
            )
        } else {
            "no notch".to_string()
        };
        vec![format!(
            "specimen: {} mm long × {} mm deep, thickness {} mm; {notch}",
            short(s.length_mm),
            short(s.depth_mm),
            short(s.thickness_mm)
        )]
    }

    fn packing_lines(&self) -> Vec<String> {
        let p = &self.packing;
        let mut v = vec![format!(
            "packing: filler discs {} mm{}; contacts between triangulation neighbours with gap ≤ {} × R_min",
            short(p.filler_diameter_mm),
            match p.area_fraction {
                Some(phi) => format!(", void elimination to an area fraction of {}", short(phi)),
                None => String::new(),
            },
            short(p.contact_gap_factor)
        )];
        if p.aggregate.is_empty() {
            v.push("  no aggregate classes (filler only)".to_string());
        }
        for (i, a) in p.aggregate.iter().enumerate() {
            let count = self.expected_aggregate_count(i).unwrap_or(0.0);
            v.push(format!(
                "  aggregate {}–{} mm: {} → ≈ {:.0} discs",
                short(a.min_diameter_mm),
                short(a.max_diameter_mm),
                fraction_source(a),
                count
            ));
        }
        if !p.aggregate.is_empty() {
            let total: f64 = (0..p.aggregate.len())
                .filter_map(|i| self.expected_aggregate_count(i))
                .sum();
            v.push(format!(
                "  aggregates in total: area fraction {}, ≈ {:.0} discs on {} mm²",
                short(self.total_aggregate_area_fraction()),
                total,
                short(self.specimen_area_mm2())
            ));
        }
        v
    }

    fn reinforcement_lines(&self) -> Vec<String> {
        if self.reinforcement.is_empty() {
            return vec!["reinforcement: none".to_string()];
        }
        let mut v = vec!["reinforcement:".to_string()];
        for (i, r) in self.reinforcement.iter().enumerate() {
            v.extend(bar_lines(i, r));
        }
        v
    }

    fn loading_lines(&self) -> Vec<String> {
        let l = &self.loading;
        let head = match l.kind {
            LoadingKind::ThreePoint | LoadingKind::FourPoint => {
                let mut s = format!(
                    "loading: {}, span {} mm, plates {} mm wide",
                    l.kind.as_str(),
                    short(l.span_mm.unwrap_or(0.0)),
                    short(l.plate_width_mm.unwrap_or(0.0))
                );
                if l.kind == LoadingKind::FourPoint {
                    let spacing = l.load_spacing_mm.unwrap_or(0.0);
                    let shear_span = (l.span_mm.unwrap_or(0.0) - spacing) / 2.0;
                    let _ = write!(
                        s,
                        ", load plates {} mm apart (shear spans {} mm)",
                        short(spacing),
                        short(shear_span)
                    );
                }
                s
            }
            LoadingKind::UniaxialTension | LoadingKind::UniaxialCompression => format!(
                "loading: {}, plates over the whole top and bottom faces, {}",
                l.kind.as_str(),
                match l.platen_friction {
                    Some(mu) =>
                        format!("holding the block by Coulomb friction μ_p = {}", short(mu)),
                    None => "tied to the block (bonded in shear)".to_string(),
                }
            ),
        };
        let mut v = vec![head];
        v.extend(self.plate_specs().iter().map(plate_line));
        v
    }

    fn solver_lines(&self) -> Vec<String> {
        let p = &self.solver;
        let kind = match p.kind {
            SolverKind::Implicit => "implicit quasi-static",
            SolverKind::Explicit => "explicit centred differences",
        };
        let mut v = vec![format!("solver: {kind}")];
        match p.kind {
            SolverKind::Implicit => {
                let gauge = if self.loading.kind.is_bending() {
                    format!(
                        "; CMOD gauge {} mm across mid-span on the bottom face",
                        short(p.cmod_gauge_mm)
                    )
                } else {
                    String::new()
                };
                v.push(format!(
                    "  control {}{gauge}",
                    control_text(p.control, self.loading.kind)
                ));
                v.push(format!(
                    "  tolerance {} × F_ref, ≤ {} iterations per step, n_opt {}; reject a step with > {} \
                     newly damaged contacts or a damage increment > {}",
                    short(p.tolerance),
                    p.max_iterations,
                    p.n_opt,
                    p.max_new_damaged,
                    short(p.max_damage_increment)
                ));
                v.push(if p.consistent_tangent {
                    "  iteration: secant modified Newton with Anderson acceleration, finished by Newton \
                     on the consistent tangent (Woodbury correction)"
                        .to_string()
                } else {
                    "  iteration: secant modified Newton with Anderson acceleration".to_string()
                });
            }
            SolverKind::Explicit => {
                let damping = if p.adaptive_damping {
                    "adaptive dynamic relaxation".to_string()
                } else {
                    format!("local damping α = {}", short(p.damping))
                };
                v.push(format!(
                    "  {damping}; rotational inertia × {}; unbalanced-force tolerance {}, ≤ {} cycles per increment",
                    short(p.rotational_inertia_factor),
                    short(p.explicit_tolerance),
                    p.max_cycles
                ));
            }
        }
        let armed = if p.min_load_fraction_after_kn > 0.0 {
            format!(
                " (once the peak has reached {} kN)",
                short(p.min_load_fraction_after_kn)
            )
        } else {
            String::new()
        };
        v.push(format!(
            "  stop at deflection {} mm, at load < {} × peak after the peak{armed}, or after {} steps",
            short(p.max_deflection_mm),
            short(p.min_load_fraction),
            p.max_steps
        ));
        let vtk = if p.vtk_every == 0 {
            "VTK output at peak and end only".to_string()
        } else {
            format!("VTK output every {} steps, at peak and end", p.vtk_every)
        };
        v.push(format!("  {vtk}"));
        v
    }
}

/// "area fraction 0.12" or "1326.5 kg/m³ / 2650 kg/m³ = area fraction 0.501".
fn fraction_source(a: &AggregateClass) -> String {
    match (a.area_fraction, a.content_kg_per_m3) {
        (Some(f), None) => format!("area fraction {}", short(f)),
        (None, Some(c)) => format!(
            "{} kg/m³ / density {} kg/m³ = area fraction {}",
            short(c),
            short(a.density_or_default()),
            short(a.target_area_fraction().unwrap_or(0.0))
        ),
        _ => "no valid fraction".to_string(),
    }
}

/// Materials, with the Eq. 6–9 values of a contact between two touching fillers.
fn concrete_lines(m: &Concrete, filler_d: f64, t: f64) -> Vec<String> {
    let kn = m.normal_modulus_mpa() * t; // E' h t / L with h = L = filler diameter
    let ks = m.shear_modulus_mpa() * t;
    let t0 = m.tensile_strength_mpa * filler_d * t;
    let c0 = m.cohesion_mpa * filler_d * t;
    let g1 = m.gf_tension_n_per_mm() * filler_d * t;
    let g2 = m.gf_shear_n_per_mm() * filler_d * t;
    vec![
        format!(
            "concrete (contact micro-properties): E_c {} GPa, ν_c {}, σ_t {} MPa, C {} MPa, μ {}, G_ft {} N/m, G_ct {} N/m",
            short(m.e_gpa),
            short(m.poisson),
            short(m.tensile_strength_mpa),
            short(m.cohesion_mpa),
            short(m.friction),
            short(m.gf_tension_n_per_m),
            short(m.gf_shear_n_per_m)
        ),
        format!(
            "  E' = E_c/(1−ν²) = {} MPa, E'' = E_c/(2(1+ν)) = {} MPa, k_s/k_n = {}",
            short(m.normal_modulus_mpa()),
            short(m.shear_modulus_mpa()),
            short(m.shear_modulus_mpa() / m.normal_modulus_mpa())
        ),
        format!(
            "  two touching {} mm fillers: k_n {} N/mm, k_s {} N/mm, T0 {} N, C0 {} N, 𝒢_I {} N·mm, 𝒢_II {} N·mm, u_n = T0/k_n {} mm",
            short(filler_d),
            short(kn),
            short(ks),
            short(t0),
            short(c0),
            short(g1),
            short(g2),
            short(t0 / kn)
        ),
    ]
}

fn bar_lines(i: usize, r: &Reinforcement) -> Vec<String> {
    vec![
        format!(
            "  bar {i}: {} × Φ{} at y = {} mm, x {}–{} mm: A_s {} mm², I {} mm⁴",
            r.bars,
            short(r.diameter_mm),
            short(r.y_mm),
            short(r.x_start_mm),
            short(r.x_end_mm),
            short(r.steel_area_mm2()),
            short(r.second_moment_mm4())
        ),
        format!(
            "    E_s {} GPa, f_y {} MPa (N_y = {} kN); ≈ {} segments of ≈ {} mm (E_s A_s/L = {} N/mm)",
            short(r.e_gpa),
            short(r.yield_mpa),
            short(r.yield_force_n() / 1000.0),
            r.estimated_segments(),
            short(r.segment_length_mm),
            short(r.joint_axial_stiffness_n_per_mm())
        ),
        format!(
            "    bond: K = {} (axial interface {} N/mm), τ_max = 2.5 √{} = {} MPa over perimeter {} mm",
            short(r.bond_stiffness_factor),
            short(r.bond_stiffness_factor * r.joint_axial_stiffness_n_per_mm()),
            short(r.fck_mpa),
            short(r.tau_max_mpa()),
            short(r.bond_perimeter_mm())
        ),
    ]
}

fn plate_line(p: &PlateSpec) -> String {
    let role = match p.role {
        PlateRole::Support => "support",
        PlateRole::Roller => "roller",
        PlateRole::Load => "load",
    };
    let face = match p.face {
        Face::Bottom => "bottom",
        Face::Top => "top",
    };
    format!(
        "  {role} plate on the {face} face: x = {} mm, width {} mm ({}–{} mm)",
        short(p.x_centre_mm),
        short(p.width_mm),
        short(p.x_centre_mm - p.width_mm / 2.0),
        short(p.x_centre_mm + p.width_mm / 2.0)
    )
}

/// The control, with what `auto` resolves to (SPEC §5).
fn control_text(c: Control, kind: LoadingKind) -> String {
    match c {
        Control::Auto => {
            if kind == LoadingKind::ThreePoint {
                "auto (cmod for three-point bending)".to_string()
            } else {
                "auto (load_point until a step dissipates, then dissipation)".to_string()
            }
        }
        Control::LoadPoint => "load_point".to_string(),
        Control::Cmod => "cmod".to_string(),
        Control::Local => "local".to_string(),
        Control::Dissipation => "dissipation".to_string(),
    }
}

//! Building the model from a packing and a scenario.

use super::{Body, BodyKind, Dofs, Gauge, Model, FIXED};
use crate::error::ModelError;
use crate::interaction::{
    bar_bar::Joint, bar_particle::Interface, particle_particle::DiscPair, point_contact,
    Interaction, Kind,
};
use crate::law::{Elastic, ElastoPlastic, Law, MohrCoulomb, PlatenFriction};
use crate::packing::{Face, Packing, ParticleKind, PlateRole};
use crate::scenario::{LoadingKind, Scenario};

/// 1 N/m = 1e-3 N/mm.
const N_PER_M_TO_N_PER_MM: f64 = 1e-3;
/// 1 GPa = 1e3 MPa.
const GPA_TO_MPA: f64 = 1e3;

impl Model {
    /// Assemble bodies and interactions from parts (used by `build` and by tests).
    ///
    /// `load` is `f̂` per (body, dof); `deflection` and `cmod` are (body, dof, weight) terms.
    #[allow(clippy::too_many_arguments)]
    pub fn from_parts(
        bodies: Vec<Body>,
        fixed: &[[bool; 3]],
        interactions: Vec<Interaction>,
        load: &[(usize, usize, f64)],
        deflection: &[(usize, usize, f64)],
        cmod: Option<&[(usize, usize, f64)]>,
        thickness: f64,
    ) -> Result<Model, ModelError> {
        if fixed.len() != bodies.len() {
            return Err(ModelError::Invalid(
                "one fixity triple per body is needed".into(),
            ));
        }
        let dofs = Dofs::number(fixed);
        let to_gauge = |terms: &[(usize, usize, f64)]| -> Result<Gauge, ModelError> {
            let mut g = Gauge::default();
            for &(b, k, w) in terms {
                let e = dofs.eq[b][k];
                if e == FIXED {
                    return Err(ModelError::Invalid(format!(
                        "gauge or load on fixed DOF {k} of body {b}"
                    )));
                }
                g.terms.push((e, w));
            }
            Ok(g)
        };
        let load = to_gauge(load)?.dense(dofs.n_eq);
        let deflection = to_gauge(deflection)?;
        let cmod = cmod.map(to_gauge).transpose()?;
        let particles = bodies
            .iter()
            .take_while(|b| matches!(b.kind, BodyKind::Aggregate | BodyKind::Filler))
            .count();
        let segments = bodies
            .iter()
            .filter(|b| b.kind == BodyKind::BarSegment)
            .count();
        let mean_radius = if particles > 0 {
            bodies[..particles].iter().map(|b| b.size).sum::<f64>() / particles as f64
        } else {
            1.0
        };
        let prescribed = vec![[0.0; 3]; bodies.len()];
        let dead_load = vec![0.0; dofs.n_eq];
        Ok(Model {
            dead_load,
            threads: 1,
            hold_flicker: false,
            parallel_out: Default::default(),
            body_u: Vec::new(),
            body_f: Vec::new(),
            prescribed,
            bodies,
            dofs,
            interactions,
            load,
            deflection,
            cmod,
            thickness,
            mean_radius,
            particles,
            segments,
        })
    }

    /// The model of a scenario on its packing: bodies are the particles, then the bar segments,
    /// then the plates, in packing order.
    pub fn build(s: &Scenario, p: &Packing) -> Result<Model, ModelError> {
        let t = s.specimen.thickness_mm;
        let c = &s.concrete;
        let e_c = c.e_gpa * GPA_TO_MPA;
        let mut bodies = Vec::new();
        for q in &p.particles {
            let kind = match q.kind {
                ParticleKind::Aggregate => BodyKind::Aggregate,
                ParticleKind::Filler => BodyKind::Filler,
            };
            bodies.push(Body {
                kind,
                x: [q.x, q.y],
                size: q.r,
                axis: [1.0, 0.0],
            });
        }
        let seg0 = bodies.len();
        for g in &p.segments {
            bodies.push(Body {
                kind: BodyKind::BarSegment,
                x: [g.x, g.y],
                size: g.half_length,
                axis: [g.axis_x, g.axis_y],
            });
        }
        let plate0 = bodies.len();
        for pl in &p.plates {
            bodies.push(Body {
                kind: BodyKind::Plate,
                x: [pl.x, pl.y_face],
                size: pl.half_width,
                axis: [1.0, 0.0],
            });
        }
        let mut interactions = Vec::new();
        // particle–particle bonds (Eqs. 3, 6, 7, 9)
        for &(i, j) in &p.contacts {
            let (a, b) = (&p.particles[i], &p.particles[j]);
            let pair = DiscPair::new([a.x, a.y], a.r, [b.x, b.y], b.r);
            let law = MohrCoulomb::for_discs(
                a.r,
                b.r,
                pair.l,
                t,
                e_c,
                c.poisson,
                c.tensile_strength_mpa,
                c.cohesion_mpa,
                c.friction,
                c.gf_tension_n_per_m * N_PER_M_TO_N_PER_MM,
                c.gf_shear_n_per_m * N_PER_M_TO_N_PER_MM,
            );
            interactions.push(Interaction::new(
                Kind::ParticleParticle,
                i,
                j,
                pair.kinematics(),
                Law::MohrCoulomb(law),
            ));
        }
        // bar–bar joints (Eqs. 10–13), steel elastic–perfectly plastic
        for &(ia, ib) in &p.joints {
            let (ga, gb) = (&p.segments[ia], &p.segments[ib]);
            let r = bar_of(s, ga.bar)?;
            let joint = Joint::new(
                [ga.axis_x, ga.axis_y],
                ga.half_length,
                [gb.axis_x, gb.axis_y],
                gb.half_length,
            );
            let e_s = r.e_gpa * GPA_TO_MPA;
            let k = joint.stiffness(e_s, steel_area(r), steel_inertia(r));
            let law = ElastoPlastic {
                k,
                f_max: r.yield_mpa * steel_area(r),
            };
            interactions.push(Interaction::new(
                Kind::BarBar,
                seg0 + ia,
                seg0 + ib,
                joint.kinematics(),
                Law::ElastoPlastic(law),
            ));
        }
        // bar–particle interfaces (Eqs. 16–18, corrected), bond plateau (CEB-FIP 1990)
        for &(ig, ip) in &p.interfaces {
            let (g, q) = (&p.segments[ig], &p.particles[ip]);
            let r = bar_of(s, g.bar)?;
            let iface = Interface::new([g.x, g.y], [g.axis_x, g.axis_y], [q.x, q.y]);
            let k_bar = r.e_gpa * GPA_TO_MPA * steel_area(r) / (2.0 * g.half_length);
            let k = [r.bond_stiffness_factor * k_bar, k_bar, k_bar * q.r * q.r];
            let chord = 2.0 * (q.r * q.r - iface.d_b.powi(2).min(q.r * q.r)).sqrt();
            let l_trib = chord.max(q.r);
            let tau_max = 2.5 * r.fck_mpa.sqrt();
            let f_max = tau_max * std::f64::consts::PI * r.diameter_mm * r.bars as f64 * l_trib;
            interactions.push(Interaction::new(
                Kind::BarParticle,
                seg0 + ig,
                ip,
                iface.kinematics(),
                Law::ElastoPlastic(ElastoPlastic { k, f_max }),
            ));
        }
        // plate ties: mirror particle of the same radius, contact point on the face (SPEC §3.4);
        // bonded in shear, or with Coulomb friction along the platen (`loading.platen_friction`)
        let platen_mu = s.loading.platen_friction;
        let e1 = e_c / (1.0 - c.poisson * c.poisson);
        let e2 = e_c / (2.0 * (1.0 + c.poisson));
        for &(ip, iq) in &p.ties {
            let (pl, q) = (&p.plates[ip], &p.particles[iq]);
            let n = match pl.face {
                Face::Bottom => [0.0, 1.0],
                Face::Top => [0.0, -1.0],
            };
            let dist = (q.y - pl.y_face).abs().max(0.5 * q.r);
            let l = 2.0 * dist;
            let h = 2.0 * q.r;
            let kin = point_contact::kinematics([pl.x, pl.y_face], [q.x, q.y], [q.x, pl.y_face], n);
            let k = [e1 * h * t / l, e2 * h * t / l, 0.0];
            let law = match platen_mu {
                Some(mu) => Law::PlatenFriction(PlatenFriction { k, mu }),
                None => Law::Elastic(Elastic { k }),
            };
            interactions.push(Interaction::new(Kind::PlateTie, plate0 + ip, iq, kin, law));
        }
        // fixities, load pattern, gauges
        let mut fixed = vec![[false; 3]; bodies.len()];
        let loaded: Vec<usize> = (0..p.plates.len())
            .filter(|&k| p.plates[k].role == PlateRole::Load)
            .collect();
        if loaded.is_empty() {
            return Err(ModelError::Invalid("no loading plate".into()));
        }
        // bending supports are a hinge and a roller: the plate turns with the beam end (a plate
        // held against rotation clamps the end through its non-failing ties); the loading plate
        // of a bending test is free (the load acts through a hinge). The platens of the uniaxial
        // tests are those of a stiff testing machine, as the paper's calibration tests whose
        // boundary particles move at a prescribed velocity: the support platen is fixed, the
        // loading platen moves only along the load (held against tilt and sway; decision,
        // session 12 — a free loading platen tilted once the first crack opened on one side, and
        // the tension block's crack then opened as a hinge: G_t 30.7 N/m against 43.5 held)
        let bending = matches!(
            s.loading.kind,
            LoadingKind::ThreePoint | LoadingKind::FourPoint
        );
        for (k, pl) in p.plates.iter().enumerate() {
            fixed[plate0 + k] = match (pl.role, bending) {
                (PlateRole::Support, true) => [true, true, false],
                (PlateRole::Support, false) => [true; 3],
                (PlateRole::Roller, _) => [false, true, !bending],
                (PlateRole::Load, true) => [false; 3],
                (PlateRole::Load, false) => [true, false, true],
            };
        }
        let dir = match s.loading.kind {
            LoadingKind::UniaxialTension => 1.0,
            _ => -1.0,
        };
        let share = 1.0 / loaded.len() as f64;
        let load: Vec<_> = loaded
            .iter()
            .map(|&k| (plate0 + k, 1, dir * share))
            .collect();
        let cmod = match s.loading.kind {
            LoadingKind::ThreePoint | LoadingKind::FourPoint => Some(cmod_terms(
                &bodies[..seg0],
                s.specimen.length_mm,
                s.solver.cmod_gauge_mm,
            )?),
            _ => None,
        };
        Model::from_parts(
            bodies,
            &fixed,
            interactions,
            &load,
            &load,
            cmod.as_deref(),
            t,
        )
    }
}

fn bar_of(s: &Scenario, k: usize) -> Result<&crate::scenario::Reinforcement, ModelError> {
    s.reinforcement
        .get(k)
        .ok_or_else(|| ModelError::Invalid(format!("bar segment refers to reinforcement[{k}]")))
}

/// Steel area A_s = n π φ²/4 (mm²).
pub fn steel_area(r: &crate::scenario::Reinforcement) -> f64 {
    r.bars as f64 * std::f64::consts::PI * r.diameter_mm.powi(2) / 4.0
}

/// Second moment I = n π φ⁴/64 (sum over the real bars, SPEC §2), mm⁴.
pub fn steel_inertia(r: &crate::scenario::Reinforcement) -> f64 {
    r.bars as f64 * std::f64::consts::PI * r.diameter_mm.powi(4) / 64.0
}

/// CMOD: horizontal displacement difference of the bottom-face points at `L/2 ± gauge/2`, each
/// carried by the particle nearest to it (rigid-body point displacement `ux − θ (y_p − y_c)`).
/// Errors when one particle carries both points (the CMOD would be zero throughout).
fn cmod_terms(
    particles: &[Body],
    length: f64,
    gauge: f64,
) -> Result<Vec<(usize, usize, f64)>, ModelError> {
    let mut terms = Vec::new();
    let mut carriers = Vec::with_capacity(2);
    for (sign, x) in [
        (-1.0, 0.5 * (length - gauge)),
        (1.0, 0.5 * (length + gauge)),
    ] {
        let nearest = particles
            .iter()
            .enumerate()
            .min_by(|(_, a), (_, b)| {
                let da = (a.x[0] - x).hypot(a.x[1]) - a.size;
                let db = (b.x[0] - x).hypot(b.x[1]) - b.size;
                da.total_cmp(&db)
            })
            .map(|(k, _)| k);
        if let Some(k) = nearest {
            let yc = particles[k].x[1];
            terms.push((k, 0, sign));
            terms.push((k, 2, -sign * (0.0 - yc)));
            carriers.push((k, x));
        }
    }
    if let [(a, xa), (b, xb)] = carriers[..] {
        if a == b {
            return Err(ModelError::Invalid(format!(
                "solver.cmod_gauge_mm = {}: both gauge points (x = {xa:.3} and {xb:.3} mm on the \
                 bottom face) are carried by the same particle {a} (diameter {} mm), so the CMOD \
                 would be zero; the gauge must be wider than that particle",
                crate::scenario::toml_number(gauge),
                crate::scenario::short(2.0 * particles[a].size)
            )));
        }
    }
    Ok(terms)
}

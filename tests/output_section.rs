//! `section.csv`: the free body left of a vertical cut balances the support reaction and the
//! load (statics of the simply supported beam), and in an elastic beam the cut carries the
//! bending moment by a tension and a compression resultant of beam theory.

use rcdem::implicit::linear::solve_linear;
use rcdem::interaction::Kind;
use rcdem::model::Model;
use rcdem::output::section::{free_body, main_crack_cut, Sign};
use rcdem::scenario::{Reinforcement, Scenario};
use std::path::Path;

/// The small notched beam: length 220, depth 50 (notch 10), span 200 (supports at x = 10 and
/// 210, load at x = 110), in the elastic state under `p_n` N, committed.
fn elastic_beam(s: &Scenario, p_n: f64) -> Model {
    let (_, _, mut m) = rcdem::job::prepare(s).unwrap();
    solve_linear(&mut m, p_n).unwrap();
    m.commit();
    m
}

fn small_beam() -> Scenario {
    Scenario::load(Path::new("tests/data/notched_beam_small.toml")).unwrap()
}

#[test]
fn the_cut_balances_the_support_reaction() {
    let p = 1000.0;
    let m = elastic_beam(&small_beam(), p);
    let (x_load, y_top) = main_crack_cut(&m).unwrap();
    assert!(
        (x_load - 110.0).abs() < 1e-9,
        "no crack: the cut is under the load plate"
    );
    assert!((y_top - 50.0).abs() < 1e-9);
    for x_cut in [35.0, 60.0, 85.0, 108.0, 135.0, 180.0] {
        let sec = free_body(&m, p, x_cut, y_top);
        // simply supported, load at mid-span: M(x) = P/2 · (x − 10) left of the load
        let l = if x_cut < 110.0 {
            x_cut - 10.0
        } else {
            210.0 - x_cut
        };
        let m_beam = 0.5 * p * l;
        let m_sec = sec.section_moment();
        assert!(
            (m_sec - m_beam).abs() < 1e-6 * m_beam,
            "x {x_cut}: the external moment on the left part {m_sec} N mm, statics {m_beam}"
        );
        // the crossing interactions carry it (equilibrium to the solve's round-off)
        let m_int = sec.interaction_moment();
        assert!(
            (m_int - m_beam).abs() < 1e-6 * m_beam,
            "x {x_cut}: interactions {m_int}, statics {m_beam}"
        );
        let f = sec.interaction_force();
        assert!(
            f[0].abs() < 1e-6 * p,
            "x {x_cut}: net horizontal force {}",
            f[0]
        );
        // shear force: P/2 downwards on the left part's cut face left of the load
        let v = if x_cut < 110.0 { -0.5 * p } else { 0.5 * p };
        assert!(
            (f[1] - v).abs() < 1e-6 * p,
            "x {x_cut}: shear {} against {v}",
            f[1]
        );
    }
}

#[test]
fn an_elastic_section_has_the_lever_arm_of_beam_theory() {
    // away from the notch, the load and the supports (one depth from each): linear stresses over
    // the depth h, tension and compression resultants T = C = M / (2h/3)
    let p = 1000.0;
    let m = elastic_beam(&small_beam(), p);
    for x_cut in [60.0, 160.0] {
        let sec = free_body(&m, p, x_cut, 50.0);
        let t = sec.share(Kind::ParticleParticle, Sign::Tension).unwrap();
        let c = sec
            .share(Kind::ParticleParticle, Sign::Compression)
            .unwrap();
        let m_sec = sec.section_moment();
        let t_beam = m_sec / (2.0 * 50.0 / 3.0);
        let ratio = t.force[0] / t_beam;
        eprintln!(
            "x {x_cut}: T {} C {} beam {t_beam} ratio {ratio}",
            t.force[0], c.force[0]
        );
        assert!((0.8..1.2).contains(&ratio), "x {x_cut}: T/T_beam = {ratio}");
        assert!((t.force[0] + c.force[0]).abs() < 1e-6 * p);
        // the tension below the neutral axis turns the left part the other way than the
        // reaction, about the top fibre: positive
        assert!(t.moment > 0.9 * m_sec, "{} of {m_sec}", t.moment);
    }
}

#[test]
fn a_bar_crossing_the_cut_carries_its_axial_force() {
    let mut s = small_beam();
    s.specimen.notch_depth_mm = 0.0;
    s.reinforcement = vec![Reinforcement {
        y_mm: 5.0,
        x_start_mm: 5.0,
        x_end_mm: 215.0,
        bars: 1,
        diameter_mm: 6.0,
        e_gpa: 200.0,
        yield_mpa: 500.0,
        segment_length_mm: 5.0,
        bond_stiffness_factor: 5.0,
        fck_mpa: 40.0,
    }];
    let p = 2000.0;
    let m = elastic_beam(&s, p);
    let x_cut = 82.0;
    let sec = free_body(&m, p, x_cut, 50.0);
    let bar = sec
        .share(Kind::BarBar, Sign::Tension)
        .expect("the bar crosses the cut in tension");
    assert_eq!(
        bar.count, 1,
        "one joint of a straight bar crosses a vertical cut"
    );
    // the joint's committed axial force along the bar (x) is its action on the left part
    let joint = m
        .interactions
        .iter()
        .find(|i| {
            i.kind == Kind::BarBar && (m.bodies[i.a].x[0] < x_cut) != (m.bodies[i.b].x[0] < x_cut)
        })
        .unwrap();
    assert!(
        (bar.force[0] - joint.committed.force[0]).abs() < 1e-9 * joint.committed.force[0].abs(),
        "{} against {}",
        bar.force[0],
        joint.committed.force[0]
    );
    // the bar near the bottom: its lever arm to the top is 45 of the 50 mm
    let arm = bar.moment / bar.force[0];
    assert!((arm - 45.0).abs() < 1.0, "lever arm {arm}");
    let m_int = sec.interaction_moment();
    assert!((m_int - sec.section_moment()).abs() < 1e-6 * m_int);
}

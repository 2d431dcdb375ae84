//! Supports of the bending tests are a hinge and a roller: the support plates turn with the beam
//! ends (a plate held against rotation would clamp the end through its non-failing ties, and made
//! the Bosco beams 12 % stiffer than the simply supported beam); the platens of the uniaxial tests
//! are those of a stiff testing machine: the support platen is fixed, the loading platen moves
//! only along the load (no tilt, no sway).

use rcdem::model::FIXED;
use rcdem::model::{BodyKind, Model};
use rcdem::packing::{Packing, PlateRole};
use rcdem::scenario::Scenario;
use std::path::Path;

fn build(file: &str) -> (Packing, Model) {
    let s = Scenario::load(Path::new(file)).unwrap();
    let (_, p, m) = rcdem::job::prepare(&s).unwrap();
    (p, m)
}

/// `(role, [ux, uy, θ] fixed)` of every plate.
fn plate_fixities(p: &Packing, m: &Model) -> Vec<(PlateRole, [bool; 3])> {
    let plate0 = m
        .bodies
        .iter()
        .position(|b| b.kind == BodyKind::Plate)
        .expect("plates");
    p.plates
        .iter()
        .enumerate()
        .map(|(k, pl)| (pl.role, m.dofs.eq[plate0 + k].map(|e| e == FIXED)))
        .collect()
}

#[test]
fn three_point_bending_rests_on_a_hinge_and_a_roller() {
    let (p, m) = build("tests/data/notched_beam_small.toml");
    let mut got = plate_fixities(&p, &m);
    got.sort_by_key(|(r, _)| *r as u8);
    assert_eq!(
        got,
        vec![
            (PlateRole::Support, [true, true, false]),
            (PlateRole::Roller, [false, true, false]),
            (PlateRole::Load, [false, false, false]),
        ]
    );
}

#[test]
fn uniaxial_platens_do_not_tilt() {
    let (p, m) = build("tests/data/validate_tension_small.toml");
    let got = plate_fixities(&p, &m);
    assert!(got.iter().any(|(r, _)| *r == PlateRole::Support));
    for (role, fixed) in got {
        match role {
            PlateRole::Support => assert_eq!(fixed, [true; 3]),
            PlateRole::Load => assert_eq!(fixed, [true, false, true]),
            PlateRole::Roller => panic!("no roller in a uniaxial test"),
        }
    }
}

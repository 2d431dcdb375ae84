//! The reference CSVs of `validation/reference/` parse, carry a source on every row, hold the
//! paper's numbers (Tables 1(b), 2, 3(b)) and, for the Bažant–Kazemi beams, the Bažant–Sun
//! (1987) formula estimates of notes/mechanics.md §9.3 (recomputed here from the formula).

use rcdem::validate::cases::Table;
use rcdem::validate::reference::{bazant_sun_1987, macro_value, References};
use std::path::Path;

fn refs() -> References {
    References::load(Path::new("validation/reference")).expect("reference CSVs parse")
}

#[test]
fn table1b_and_table3b_hold_the_papers_macro_properties() {
    let r = refs();
    let t1 = r.macro_table(Table::One);
    assert_eq!(macro_value(t1, "E"), Some(34.7));
    assert_eq!(macro_value(t1, "nu"), Some(0.19));
    assert_eq!(macro_value(t1, "G_t"), Some(100.0));
    assert_eq!(macro_value(t1, "sigma_t"), Some(5.3));
    assert_eq!(macro_value(t1, "sigma_c"), Some(89.6));
    let t3 = r.macro_table(Table::Three);
    assert_eq!(macro_value(t3, "E"), Some(35.1));
    assert_eq!(macro_value(t3, "nu"), Some(0.21));
    assert_eq!(macro_value(t3, "sigma_c"), Some(47.6));
    assert_eq!(macro_value(t3, "sigma_t"), None);
    assert!(t1.iter().chain(t3).all(|m| m.source.contains("Table")));
}

#[test]
fn table2_holds_the_papers_peak_loads() {
    let r = refs();
    let expected = [
        ("AE0", 11.8, 11.5, None),
        ("AE4", 11.8, 11.7, Some(13.7)),
        ("AE5", 15.2, 13.9, Some(19.7)),
        ("AE8", 28.4, 27.0, Some(30.3)),
        ("AE10", 47.8, 43.2, Some(42.8)),
    ];
    assert_eq!(r.table2.len(), expected.len());
    for (case, exp, k0001, k5) in expected {
        let row = r.bosco(case).unwrap_or_else(|| panic!("{case} missing"));
        assert_eq!(row.p_exp_kn, exp, "{case}");
        assert_eq!(row.p_num_k0001_kn, k0001, "{case}");
        assert_eq!(row.p_num_k5_kn, k5, "{case}");
        assert!(row.source.contains("Table 2"), "{case}: {}", row.source);
    }
}

#[test]
fn bazant_kazemi_rows_are_the_bazant_sun_formula_not_test_data() {
    let r = refs();
    assert_eq!(r.shear.len(), 3);
    let b = 38.1;
    for row in &r.shear {
        assert_eq!(row.kind, "formula");
        assert!(row.source.contains("not test data"), "{}", row.source);
        let v = bazant_sun_1987(46.8, 0.0165, 3.0, 4.8, row.d_mm);
        assert!(
            (v - row.v_u_mpa).abs() < 0.01,
            "d = {}: formula {v:.3} vs csv {}",
            row.d_mm,
            row.v_u_mpa
        );
        let v_kn = v * b * row.d_mm / 1e3;
        assert!(
            (v_kn - row.v_kn).abs() < 0.01 * row.v_kn,
            "d = {}",
            row.d_mm
        );
        assert!(
            (2.0 * row.v_kn - row.p_kn).abs() < 0.1,
            "P = 2V at d = {}",
            row.d_mm
        );
    }
    assert!(r.shear_estimate(60.96).is_some());
    assert!(r.shear_estimate(100.0).is_none());
}

#[test]
fn a_reference_file_with_an_empty_source_is_rejected_with_its_row() {
    let dir = std::env::temp_dir().join(format!("rcdem-validate-ref-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.csv");
    std::fs::write(
        &path,
        "quantity,unit,value,source\nE,GPa,34.7,Table 1(b)\nnu,,0.19,\n",
    )
    .unwrap();
    let err =
        rcdem::validate::reference::read_csv::<rcdem::validate::reference::MacroProperty>(&path)
            .unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("row 2") && msg.contains("source"), "{msg}");
    std::fs::write(&path, "quantity,unit,value,source\nE,GPa,abc,Table 1(b)\n").unwrap();
    let msg =
        rcdem::validate::reference::read_csv::<rcdem::validate::reference::MacroProperty>(&path)
            .unwrap_err()
            .to_string();
    assert!(msg.contains("row 1"), "{msg}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Run away from the repository root, the validation says where it must run from.
#[test]
fn a_missing_reference_folder_says_to_run_from_the_repository_root() {
    let missing = std::env::temp_dir().join("rcdem-no-such-reference-folder");
    let err = match rcdem::validate::reference::References::load(&missing) {
        Ok(_) => panic!("a missing folder of references is an error"),
        Err(e) => e.to_string(),
    };
    assert!(err.contains("rcdem-no-such-reference-folder"), "{err}");
    assert!(err.contains("repository root"), "{err}");
}

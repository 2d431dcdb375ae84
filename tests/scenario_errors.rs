//! Every class of scenario error (SPEC §9): the message names the file, the field and the value,
//! and nothing panics. Scenario texts are one shared valid base with a line edited.

use rcdem::error::ScenarioError;
use rcdem::scenario::Scenario;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

/// The file name used in messages.
const FILE: &str = "scenarios/test/bad_case.toml";

/// A valid three-point scenario with one bar, one class by area fraction, one by content.
const BASE: &str = r#"name = "base"
seed = 7

[specimen]
length_mm = 700.0
depth_mm = 100.0
thickness_mm = 150.0
notch_depth_mm = 0.0
notch_width_mm = 2.0

[packing]
filler_diameter_mm = 4.0
contact_gap_factor = 1.0

[[packing.aggregate]]
min_diameter_mm = 10.0
max_diameter_mm = 12.0
area_fraction = 0.12

[[packing.aggregate]]
min_diameter_mm = 4.0
max_diameter_mm = 8.0
content_kg_per_m3 = 424.0

[concrete]
e_gpa = 26.8
poisson = 0.25
tensile_strength_mpa = 5.5
cohesion_mpa = 70.0
friction = 0.2
gf_tension_n_per_m = 16.0
gf_shear_n_per_m = 750.0

[[reinforcement]]
y_mm = 10.0
x_start_mm = 15.0
x_end_mm = 685.0
bars = 2
diameter_mm = 8.0
e_gpa = 200.0
yield_mpa = 441.0
segment_length_mm = 5.0
bond_stiffness_factor = 0.001
fck_mpa = 91.2

[loading]
kind = "three_point"
span_mm = 600.0
plate_width_mm = 20.0

[solver]
control = "auto"
max_deflection_mm = 2.0
"#;

/// Scenario text under construction: the base with lines replaced, removed or added.
#[derive(Clone)]
struct Text(String);

impl Text {
    fn base() -> Text {
        Text(BASE.to_string())
    }

    /// Line range `[start, end)` of the `n`-th section with this header (`""` = top level).
    fn section(lines: &[String], header: &str, n: usize) -> (usize, usize) {
        let start = if header.is_empty() {
            0
        } else {
            let found = lines
                .iter()
                .enumerate()
                .filter(|(_, l)| l.trim() == header)
                .nth(n)
                .unwrap_or_else(|| panic!("test bug: no section {header} #{n}"));
            found.0 + 1
        };
        let end = lines[start..]
            .iter()
            .position(|l| l.trim_start().starts_with('['))
            .map_or(lines.len(), |p| start + p);
        (start, end)
    }

    /// Replace the line `key = …` in the `n`-th `header` section by `line` (empty: remove it).
    fn set_nth(self, header: &str, n: usize, key: &str, line: &str) -> Text {
        let mut lines: Vec<String> = self.0.lines().map(str::to_string).collect();
        let (start, end) = Self::section(&lines, header, n);
        let i = (start..end)
            .find(|&i| lines[i].split('=').next().map(str::trim) == Some(key))
            .unwrap_or_else(|| panic!("test bug: no key {key} in {header} #{n}"));
        if line.is_empty() {
            lines.remove(i);
        } else {
            lines[i] = line.to_string();
        }
        Text(lines.join("\n") + "\n")
    }

    /// Replace the line `key = …` in the first `header` section.
    fn set(self, header: &str, key: &str, line: &str) -> Text {
        self.set_nth(header, 0, key, line)
    }

    /// Add `line` at the start of the first `header` section (`""` = top of the file).
    fn add(self, header: &str, line: &str) -> Text {
        let mut lines: Vec<String> = self.0.lines().map(str::to_string).collect();
        let (start, _) = Self::section(&lines, header, 0);
        lines.insert(start, line.to_string());
        Text(lines.join("\n") + "\n")
    }

    /// Append raw text at the end of the file.
    fn append(self, text: &str) -> Text {
        Text(self.0 + text)
    }

    /// Parse and validate, asserting no panic.
    fn result(&self) -> Result<Scenario, ScenarioError> {
        let text = self.0.clone();
        catch_unwind(AssertUnwindSafe(|| {
            Scenario::from_toml_str(&text, Path::new(FILE))
        }))
        .unwrap_or_else(|_| panic!("scenario parsing panicked on:\n{text}"))
    }

    /// The error, asserting that there is one.
    fn error(&self) -> ScenarioError {
        match self.result() {
            Ok(_) => panic!("expected an error for:\n{}", self.0),
            Err(e) => e,
        }
    }
}

/// Assert a validation error on `field` with `value`, and that the message names file, field, value.
fn assert_invalid(text: Text, field: &str, value: &str) -> String {
    let err = text.error();
    let msg = err.to_string();
    match &err {
        ScenarioError::Invalid {
            path,
            field: f,
            value: v,
            ..
        } => {
            assert_eq!(path, Path::new(FILE), "{msg}");
            assert_eq!(f, field, "{msg}");
            assert_eq!(v, value, "{msg}");
        }
        other => panic!("expected Invalid for {field}, got {other:?}"),
    }
    for part in [FILE, field, value] {
        assert!(msg.contains(part), "message lacks {part:?}: {msg}");
    }
    msg
}

/// Assert a parse error whose message contains the file and every one of `parts`.
fn assert_parse(text: Text, parts: &[&str]) -> String {
    let err = text.error();
    let msg = err.to_string();
    assert!(
        matches!(err, ScenarioError::Parse { .. }),
        "expected Parse, got {err:?}"
    );
    assert!(msg.contains(FILE), "message lacks the file: {msg}");
    for part in parts {
        assert!(msg.contains(part), "message lacks {part:?}: {msg}");
    }
    msg
}

#[test]
fn base_is_valid() {
    let s = Text::base().result().expect("the base scenario is valid");
    assert_eq!(s.name, "base");
    assert_eq!(s.seed, 7);
}

#[test]
fn unknown_key_at_top_level() {
    let msg = assert_parse(
        Text::base().add("", "colour = \"red\""),
        &["`colour`", "\"red\"", "line 1"],
    );
    assert!(msg.contains("unknown field"), "{msg}");
}

#[test]
fn unknown_key_in_a_table() {
    assert_parse(
        Text::base().add("[concrete]", "young_gpa = 30.0"),
        &["`concrete.young_gpa`", "30.0", "unknown field"],
    );
    // In the second entry of an array of tables the index is named.
    assert_parse(
        Text::base().add("[solver]", "cmod_gauge = 20.0"),
        &["`solver.cmod_gauge`", "20.0"],
    );
    let second_bar = BASE
        .split("[[reinforcement]]")
        .nth(1)
        .and_then(|s| s.split("[loading]").next())
        .expect("base has a bar");
    let text = Text::base().append(&format!(
        "\n[[reinforcement]]{}cover_mm = 5.0\n",
        second_bar
    ));
    assert_parse(text, &["`reinforcement[1].cover_mm`", "5.0"]);
}

#[test]
fn negative_modulus() {
    assert_invalid(
        Text::base().set("[concrete]", "e_gpa", "e_gpa = -26.8"),
        "concrete.e_gpa",
        "-26.8",
    );
    assert_invalid(
        Text::base().set("[[reinforcement]]", "e_gpa", "e_gpa = 0.0"),
        "reinforcement[0].e_gpa",
        "0.0",
    );
}

#[test]
fn poisson_at_or_above_one_half() {
    let msg = assert_invalid(
        Text::base().set("[concrete]", "poisson", "poisson = 0.5"),
        "concrete.poisson",
        "0.5",
    );
    assert!(msg.contains("[0, 0.5)"), "{msg}");
    assert_invalid(
        Text::base().set("[concrete]", "poisson", "poisson = -0.1"),
        "concrete.poisson",
        "-0.1",
    );
}

#[test]
fn nan_is_rejected() {
    let msg = assert_invalid(
        Text::base().set("[specimen]", "depth_mm", "depth_mm = nan"),
        "specimen.depth_mm",
        "nan",
    );
    assert!(msg.contains("finite"), "{msg}");
    assert_invalid(
        Text::base().set("[solver]", "max_deflection_mm", "max_deflection_mm = nan"),
        "solver.max_deflection_mm",
        "nan",
    );
}

#[test]
fn inf_is_rejected() {
    assert_invalid(
        Text::base().set(
            "[concrete]",
            "tensile_strength_mpa",
            "tensile_strength_mpa = inf",
        ),
        "concrete.tensile_strength_mpa",
        "inf",
    );
    assert_invalid(
        Text::base().set("[concrete]", "friction", "friction = -inf"),
        "concrete.friction",
        "-inf",
    );
    // An unused field must still be finite.
    assert_invalid(
        Text::base().add("[loading]", "load_spacing_mm = +inf"),
        "loading.load_spacing_mm",
        "inf",
    );
}

#[test]
fn bar_outside_the_specimen_in_y() {
    assert_invalid(
        Text::base().set("[[reinforcement]]", "y_mm", "y_mm = 120.0"),
        "reinforcement[0].y_mm",
        "120.0",
    );
    // The bar's radius must be inside too: an 8 mm bar at 3 mm pokes out of the bottom face.
    let msg = assert_invalid(
        Text::base().set("[[reinforcement]]", "y_mm", "y_mm = 3.0"),
        "reinforcement[0].y_mm",
        "3.0",
    );
    assert!(msg.contains("(4, 96)"), "{msg}");
}

#[test]
fn bar_outside_the_specimen_in_x() {
    assert_invalid(
        Text::base().set("[[reinforcement]]", "x_end_mm", "x_end_mm = 750.0"),
        "reinforcement[0].x_end_mm",
        "750.0",
    );
    assert_invalid(
        Text::base().set("[[reinforcement]]", "x_start_mm", "x_start_mm = -1.0"),
        "reinforcement[0].x_start_mm",
        "-1.0",
    );
    assert_invalid(
        Text::base().set("[[reinforcement]]", "x_end_mm", "x_end_mm = 10.0"),
        "reinforcement[0].x_end_mm",
        "10.0",
    );
}

#[test]
fn bad_bar_properties() {
    assert_invalid(
        Text::base().set("[[reinforcement]]", "bars", "bars = 0"),
        "reinforcement[0].bars",
        "0",
    );
    assert_invalid(
        Text::base().set(
            "[[reinforcement]]",
            "segment_length_mm",
            "segment_length_mm = 700.0",
        ),
        "reinforcement[0].segment_length_mm",
        "700.0",
    );
    // A wrong type is a parse error that still names the field.
    assert_parse(
        Text::base().set("[[reinforcement]]", "bars", "bars = 2.5"),
        &["`reinforcement[0].bars`", "2.5"],
    );
}

#[test]
fn span_longer_than_the_specimen() {
    let msg = assert_invalid(
        Text::base().set("[loading]", "span_mm", "span_mm = 800.0"),
        "loading.span_mm",
        "800.0",
    );
    assert!(msg.contains("(0, 680]"), "{msg}");
}

#[test]
fn plates_that_do_not_fit() {
    // Support plates hanging over the ends: span + plate width > length.
    assert_invalid(
        Text::base().set("[loading]", "plate_width_mm", "plate_width_mm = 120.0"),
        "loading.span_mm",
        "600.0",
    );
    // Load plate touching the supports.
    assert_invalid(
        Text::base()
            .set("[loading]", "span_mm", "span_mm = 200.0")
            .set("[loading]", "plate_width_mm", "plate_width_mm = 110.0"),
        "loading.plate_width_mm",
        "110.0",
    );
    // Four-point: the two load plates overlap, or reach over the supports.
    let four = Text::base().set("[loading]", "kind", "kind = \"four_point\"");
    assert_invalid(
        four.clone().add("[loading]", "load_spacing_mm = 15.0"),
        "loading.load_spacing_mm",
        "15.0",
    );
    assert_invalid(
        four.clone().add("[loading]", "load_spacing_mm = 570.0"),
        "loading.load_spacing_mm",
        "570.0",
    );
    assert_invalid(four, "loading.load_spacing_mm", "(missing)");
    assert_invalid(
        Text::base().set("[loading]", "plate_width_mm", ""),
        "loading.plate_width_mm",
        "(missing)",
    );
}

#[test]
fn notch_too_deep() {
    assert_invalid(
        Text::base().set("[specimen]", "notch_depth_mm", "notch_depth_mm = 50.0"),
        "specimen.notch_depth_mm",
        "50.0",
    );
    assert_invalid(
        Text::base()
            .set("[specimen]", "notch_depth_mm", "notch_depth_mm = 10.0")
            .set("[specimen]", "notch_width_mm", "notch_width_mm = 0.0"),
        "specimen.notch_width_mm",
        "0.0",
    );
}

#[test]
fn aggregate_larger_than_the_specimen() {
    assert_invalid(
        Text::base().set(
            "[[packing.aggregate]]",
            "max_diameter_mm",
            "max_diameter_mm = 120.0",
        ),
        "packing.aggregate[0].max_diameter_mm",
        "120.0",
    );
    assert_invalid(
        Text::base().set_nth(
            "[[packing.aggregate]]",
            1,
            "max_diameter_mm",
            "max_diameter_mm = 3.0",
        ),
        "packing.aggregate[1].max_diameter_mm",
        "3.0",
    );
    assert_invalid(
        Text::base().set(
            "[packing]",
            "filler_diameter_mm",
            "filler_diameter_mm = 30.0",
        ),
        "packing.filler_diameter_mm",
        "30.0",
    );
}

#[test]
fn fractions_above_0_9() {
    // 0.12 + 424/2650 = 0.28 in the base; 0.75 + 0.16 = 0.91 is too much.
    let msg = assert_invalid(
        Text::base().set(
            "[[packing.aggregate]]",
            "area_fraction",
            "area_fraction = 0.75",
        ),
        "packing.aggregate",
        "total area fraction 0.91 = 0.75 + 0.16",
    );
    assert!(msg.contains("0.9"), "{msg}");
    // One class alone.
    assert_invalid(
        Text::base().set(
            "[[packing.aggregate]]",
            "area_fraction",
            "area_fraction = 0.95",
        ),
        "packing.aggregate[0].area_fraction",
        "0.95",
    );
    // A content whose converted fraction is too large.
    assert_invalid(
        Text::base().set_nth(
            "[[packing.aggregate]]",
            1,
            "content_kg_per_m3",
            "content_kg_per_m3 = 2500.0",
        ),
        "packing.aggregate[1].content_kg_per_m3",
        "2500.0 (area fraction 2500 / 2650 = 0.9434)",
    );
}

#[test]
fn both_or_neither_of_fraction_and_content() {
    assert_invalid(
        Text::base().add("[[packing.aggregate]]", "content_kg_per_m3 = 500.0"),
        "packing.aggregate[0]",
        "area_fraction = 0.12 and content_kg_per_m3 = 500.0",
    );
    assert_invalid(
        Text::base().set("[[packing.aggregate]]", "area_fraction", ""),
        "packing.aggregate[0]",
        "neither area_fraction nor content_kg_per_m3",
    );
    // A density without a content is a mistake, not silently ignored.
    assert_invalid(
        Text::base().add("[[packing.aggregate]]", "density_kg_per_m3 = 2700.0"),
        "packing.aggregate[0].density_kg_per_m3",
        "2700.0",
    );
}

#[test]
fn malformed_toml() {
    let line = BASE
        .lines()
        .position(|l| l == "e_gpa = 26.8")
        .expect("base has e_gpa")
        + 1;
    let msg = assert_parse(
        Text::base().set("[concrete]", "e_gpa", "e_gpa = = 26.8"),
        &[&format!("line {line}")],
    );
    assert!(msg.contains("e_gpa"), "{msg}");
    assert_parse(Text("[specimen\nlength_mm = 1.0\n".into()), &["line 1"]);
    assert_parse(
        Text::base().set("[loading]", "kind", "kind = \"five_point\""),
        &["five_point", "`loading.kind`"],
    );
}

#[test]
fn missing_field() {
    assert_parse(
        Text::base().set("[concrete]", "cohesion_mpa", ""),
        &["`concrete`", "cohesion_mpa"],
    );
}

#[test]
fn missing_file() {
    let path = Path::new("scenarios/does/not/exist.toml");
    let err = catch_unwind(|| Scenario::load(path))
        .expect("no panic")
        .expect_err("a missing file is an error");
    assert!(matches!(err, ScenarioError::Io { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains("scenarios/does/not/exist.toml"), "{msg}");
    assert!(msg.contains("cannot read"), "{msg}");
}

#[test]
fn solver_fields() {
    assert_invalid(
        Text::base().add("[solver]", "tolerance = 0.5"),
        "solver.tolerance",
        "0.5",
    );
    assert_invalid(
        Text::base().add("[solver]", "max_steps = 0"),
        "solver.max_steps",
        "0",
    );
    assert_invalid(
        Text::base().add("[solver]", "min_load_fraction = 1.0"),
        "solver.min_load_fraction",
        "1.0",
    );
    assert_invalid(
        Text::base().add("[solver]", "cmod_gauge_mm = 400.0"),
        "solver.cmod_gauge_mm",
        "400.0",
    );
    assert_invalid(
        Text::base().add("[solver]", "damping = 1.0"),
        "solver.damping",
        "1.0",
    );
    assert_invalid(
        Text::base().add("[solver]", "rotational_inertia_factor = 0.9"),
        "solver.rotational_inertia_factor",
        "0.9",
    );
    assert_invalid(
        Text::base().add("[solver]", "explicit_tolerance = 0.2"),
        "solver.explicit_tolerance",
        "0.2",
    );
    // CMOD control needs a bending test.
    assert_invalid(
        Text::base()
            .set("[loading]", "kind", "kind = \"uniaxial_tension\"")
            .set("[solver]", "control", "control = \"cmod\""),
        "solver.control",
        "\"cmod\"",
    );
}

#[test]
fn uniaxial_ignores_bending_fields() {
    let s = Text::base()
        .set("[loading]", "kind", "kind = \"uniaxial_compression\"")
        .set("[loading]", "span_mm", "span_mm = 5000.0")
        .result()
        .expect("bending fields are ignored for uniaxial tests");
    assert_eq!(s.plate_specs().len(), 2);
}

/// `loading.platen_friction`: a Coulomb coefficient in [0, 2] of the compression platens;
/// refused on the plates of a bending test (their ties are bonded) and of a tension test (its
/// ties are pulled and carry no friction).
#[test]
fn platen_friction() {
    let uniaxial = || Text::base().set("[loading]", "kind", "kind = \"uniaxial_compression\"");
    for (mu, field_value) in [("-0.1", "-0.1"), ("2.5", "2.5"), ("nan", "nan")] {
        let msg = assert_invalid(
            uniaxial().add("[loading]", &format!("platen_friction = {mu}")),
            "loading.platen_friction",
            field_value,
        );
        assert!(msg.contains("lubricated"), "{msg}");
    }
    for mu in ["0.0", "0.2", "2.0"] {
        let s = uniaxial()
            .add("[loading]", &format!("platen_friction = {mu}"))
            .result()
            .expect("a platen friction in [0, 2] is valid");
        assert_eq!(s.loading.platen_friction, Some(mu.parse().unwrap()));
    }
    let msg = assert_invalid(
        Text::base().add("[loading]", "platen_friction = 0.2"),
        "loading.platen_friction",
        "0.2",
    );
    assert!(msg.contains("three_point"), "{msg}");
    let msg = assert_invalid(
        Text::base()
            .set("[loading]", "kind", "kind = \"uniaxial_tension\"")
            .add("[loading]", "platen_friction = 0.2"),
        "loading.platen_friction",
        "0.2",
    );
    assert!(msg.contains("pull their ties"), "{msg}");
}

#[test]
fn load_drop_stop_gate() {
    assert_invalid(
        Text::base().add("[solver]", "min_load_fraction_after_kn = -1.0"),
        "solver.min_load_fraction_after_kn",
        "-1.0",
    );
    let s = Text::base()
        .add("[solver]", "min_load_fraction_after_kn = 4.5")
        .result()
        .expect("a gate in kN is valid");
    assert_eq!(s.solver.min_load_fraction_after_kn, 4.5);
    assert_eq!(
        Text::base()
            .result()
            .expect("valid")
            .solver
            .min_load_fraction_after_kn,
        0.0,
        "armed from the first step by default"
    );
}

#[test]
fn bad_name() {
    assert_invalid(
        Text::base().set("", "name", "name = \"a/b\""),
        "name",
        "\"a/b\"",
    );
}

/// No edit of any single value panics, and every validation error names the file.
#[test]
fn no_panic_on_any_single_bad_value() {
    let keys: Vec<(String, usize, String)> = {
        let mut header = String::new();
        let mut counts = std::collections::HashMap::<String, usize>::new();
        let mut v = Vec::new();
        for line in BASE.lines() {
            let t = line.trim();
            if t.starts_with('[') {
                let n = counts.entry(t.to_string()).or_insert(0);
                *n += 1;
                header = t.to_string();
            } else if let Some((k, _)) = t.split_once('=') {
                let n = if header.is_empty() {
                    0
                } else {
                    counts[&header] - 1
                };
                v.push((header.clone(), n, k.trim().to_string()));
            }
        }
        v
    };
    let values = [
        "nan",
        "inf",
        "-inf",
        "-1.0",
        "0.0",
        "0",
        "-1",
        "1e300",
        "-1e300",
        "1e-300",
        "\"x\"",
        "true",
        "[]",
        "99999999999",
    ];
    for (header, n, key) in &keys {
        for value in values {
            let text = Text::base().set_nth(header, *n, key, &format!("{key} = {value}"));
            if let Err(e) = text.result() {
                assert!(e.to_string().contains(FILE), "{e}");
            }
            let removed = Text::base().set_nth(header, *n, key, "");
            if let Err(e) = removed.result() {
                assert!(e.to_string().contains(FILE), "{e}");
            }
        }
    }
}

#[test]
fn area_fraction_outside_its_range() {
    for bad in ["0.95", "0.5"] {
        let msg = assert_invalid(
            Text::base().add("[packing]", &format!("area_fraction = {bad}")),
            "packing.area_fraction",
            bad,
        );
        assert!(msg.contains("[0.8, 0.92]"), "{msg}");
    }
}

/// Relations between fields that each look fine alone (the audit of session 16): each names the
/// field, its value and the other field it is measured against.
#[test]
fn cmod_gauge_must_straddle_the_notch_and_span_two_particles() {
    // the base beam's filler is 4 mm: a gauge of 1 mm would have both points on one particle
    let msg = assert_invalid(
        Text::base().add("[solver]", "cmod_gauge_mm = 1.0"),
        "solver.cmod_gauge_mm",
        "1.0",
    );
    assert!(msg.contains("packing.filler_diameter_mm = 4 mm"), "{msg}");
    // a 10 mm wide notch (5 mm deep, below the bar): a gauge of 8 mm has both points inside it
    let notched = Text::base()
        .set("[specimen]", "notch_depth_mm", "notch_depth_mm = 5.0")
        .set("[specimen]", "notch_width_mm", "notch_width_mm = 10.0");
    let msg = assert_invalid(
        notched.clone().add("[solver]", "cmod_gauge_mm = 8.0"),
        "solver.cmod_gauge_mm",
        "8.0",
    );
    assert!(msg.contains("specimen.notch_width_mm = 10 mm"), "{msg}");
    // … and exactly the notch width is still inside the notch's edges
    assert_invalid(
        notched.clone().add("[solver]", "cmod_gauge_mm = 10.0"),
        "solver.cmod_gauge_mm",
        "10.0",
    );
    notched
        .add("[solver]", "cmod_gauge_mm = 12.0")
        .result()
        .expect("a gauge wider than the notch is fine");
    // the gauge lies between the supports (span 600 mm; half the length is 350)
    let msg = assert_invalid(
        Text::base()
            .set("[loading]", "span_mm", "span_mm = 300.0")
            .add("[solver]", "cmod_gauge_mm = 320.0"),
        "solver.cmod_gauge_mm",
        "320.0",
    );
    assert!(msg.contains("loading.span_mm = 300 mm"), "{msg}");
    // a notch narrower than the filler: the filler diameter is the bound (the points straddle it)
    let msg = assert_invalid(
        Text::base()
            .set("[specimen]", "notch_depth_mm", "notch_depth_mm = 5.0")
            .add("[solver]", "cmod_gauge_mm = 3.0"),
        "solver.cmod_gauge_mm",
        "3.0",
    );
    assert!(msg.contains("packing.filler_diameter_mm = 4 mm"), "{msg}");
    // not a bending test: the gauge is not used, only checked to be inside half the length
    Text::base()
        .set("[loading]", "kind", "kind = \"uniaxial_tension\"")
        .add("[solver]", "cmod_gauge_mm = 1.0")
        .result()
        .expect("uniaxial tests do not use the gauge");
}

#[test]
fn moduli_and_strengths_stay_physical() {
    let msg = assert_invalid(
        Text::base().set("[concrete]", "e_gpa", "e_gpa = 1e308"),
        "concrete.e_gpa",
        "1e308",
    );
    assert!(msg.contains("in (0, 1000]"), "{msg}");
    let msg = assert_invalid(
        Text::base().set(
            "[concrete]",
            "tensile_strength_mpa",
            "tensile_strength_mpa = 30000.0",
        ),
        "concrete.tensile_strength_mpa",
        "30000.0",
    );
    assert!(msg.contains("concrete.e_gpa = 26.8 GPa"), "{msg}");
    assert_invalid(
        Text::base().set("[concrete]", "cohesion_mpa", "cohesion_mpa = 27000.0"),
        "concrete.cohesion_mpa",
        "27000.0",
    );
    assert_invalid(
        Text::base().set("[[reinforcement]]", "e_gpa", "e_gpa = 5000.0"),
        "reinforcement[0].e_gpa",
        "5000.0",
    );
    assert_invalid(
        Text::base().set("[[reinforcement]]", "yield_mpa", "yield_mpa = 250000.0"),
        "reinforcement[0].yield_mpa",
        "250000.0",
    );
}

#[test]
fn bars_are_real_bars_in_the_concrete() {
    let msg = assert_invalid(
        Text::base().set("[[reinforcement]]", "diameter_mm", "diameter_mm = 1e-300"),
        "reinforcement[0].diameter_mm",
        "1e-300",
    );
    assert!(msg.contains("in [0.1, 100)"), "{msg}");
    assert_invalid(
        Text::base().set(
            "[[reinforcement]]",
            "segment_length_mm",
            "segment_length_mm = 1e-9",
        ),
        "reinforcement[0].segment_length_mm",
        "1e-9",
    );
    // a bar through the notch (bar at y = 10 mm, radius 4 mm; notch 20 mm deep at mid-length)
    let msg = assert_invalid(
        Text::base()
            .set("[specimen]", "notch_depth_mm", "notch_depth_mm = 20.0")
            .set("[specimen]", "notch_width_mm", "notch_width_mm = 10.0")
            .add("[solver]", "cmod_gauge_mm = 20.0"),
        "reinforcement[0].y_mm",
        "10.0",
    );
    assert!(msg.contains("notch"), "{msg}");
    // the same bar above the notch is fine
    Text::base()
        .set("[specimen]", "notch_depth_mm", "notch_depth_mm = 20.0")
        .set("[[reinforcement]]", "y_mm", "y_mm = 25.0")
        .result()
        .expect("a bar above the notch tip is fine");
    // a bar that ends before the notch may lie below its tip
    Text::base()
        .set("[specimen]", "notch_depth_mm", "notch_depth_mm = 20.0")
        .set("[[reinforcement]]", "x_end_mm", "x_end_mm = 300.0")
        .result()
        .expect("a bar clear of the notch is fine");
    // the same layer written twice
    let bar = BASE
        .split("[[reinforcement]]")
        .nth(1)
        .and_then(|t| t.split("[loading]").next())
        .expect("test bug: the base has one bar");
    let twice = Text(BASE.replacen("[loading]", &format!("[[reinforcement]]{bar}[loading]"), 1));
    let msg = assert_invalid(
        twice.clone(),
        "reinforcement[1]",
        "the same bar as reinforcement[0] (y_mm = 10.0, x 15–685 mm, diameter 8 mm)",
    );
    assert!(msg.contains("bars = 4"), "{msg}");
    // a second layer higher up is fine, and so are other bars at the same height (side by side
    // across the thickness: mixed diameters in one layer)
    Text(twice.0.replacen("y_mm = 10.0", "y_mm = 30.0", 1))
        .result()
        .expect("two layers 20 mm apart are fine");
    Text(
        twice
            .0
            .replacen("\ndiameter_mm = 8.0", "\ndiameter_mm = 6.0", 1),
    )
    .result()
    .expect("two diameters in one layer are fine");
}

#[test]
fn aggregates_are_the_coarse_fraction() {
    let msg = assert_invalid(
        Text::base().set_nth(
            "[[packing.aggregate]]",
            1,
            "min_diameter_mm",
            "min_diameter_mm = 1e-300",
        ),
        "packing.aggregate[1].min_diameter_mm",
        "1e-300",
    );
    assert!(msg.contains("packing.filler_diameter_mm = 4 mm"), "{msg}");
    Text::base()
        .set_nth(
            "[[packing.aggregate]]",
            1,
            "min_diameter_mm",
            "min_diameter_mm = 2.0",
        )
        .result()
        .expect("half the filler diameter is allowed");
}

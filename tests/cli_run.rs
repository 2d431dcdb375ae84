//! The command line end to end: a run writes every output file of SPEC §8; bad input exits
//! non-zero with a message naming the field, never a panic.

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

fn rcdem() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rcdem"))
}

/// `rcdem run` of the small notched beam into `out`, quiet.
fn notched_beam_run(out: &std::path::Path) -> Command {
    let mut c = rcdem();
    c.args([
        "run",
        "tests/data/notched_beam_small.toml",
        "--quiet",
        "--out",
    ])
    .arg(out);
    c
}

/// `rcdem run` of the small notched beam into `out`, quiet, stopped at `max_mm` of deflection.
fn notched_beam_run_to(out: &std::path::Path, max_mm: &str) -> Command {
    let mut c = notched_beam_run(out);
    c.args(["--max-deflection-mm", max_mm]);
    c
}

/// The step of the maximum load in `curve.csv` (the first of equal maxima).
fn curve_step_of_peak(curve: &str) -> String {
    let mut best = (f64::NEG_INFINITY, String::new());
    for l in curve.lines().skip(1) {
        let c: Vec<&str> = l.split(',').collect();
        let p: f64 = c[2].parse().unwrap();
        if p > best.0 {
            best = (p, c[0].to_string());
        }
    }
    best.1
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rcdem-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn run_writes_every_output_file() {
    let out = temp_dir("run");
    let status = notched_beam_run(&out).output().unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    for f in [
        "curve.csv",
        "summary.json",
        "curve.svg",
        "cracks.svg",
        "cracks.csv",
        "section.csv",
        "packing.csv",
        "packing.json",
        "packing.svg",
        "vtk/series.pvd",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["completed"], true);
    assert!(summary["peak_load_kn"].as_f64().unwrap() > 0.0);
    // the build that wrote the run: a commit id in a checkout ("unknown" outside one)
    let build = summary["rcdem_build"].as_str().unwrap_or("");
    assert!(!build.is_empty(), "summary.json names its build");
    let curve = std::fs::read_to_string(out.join("curve.csv")).unwrap();
    let header = curve.lines().next().unwrap();
    for col in [
        "step",
        "control",
        "load_kn",
        "deflection_mm",
        "cmod_mm",
        "external_work_j",
        "stored_j",
        "dissipated_j",
        "energy_error",
        "damaged_contacts",
        "broken_contacts",
        "yielded_joints",
        "iterations",
        "factorizations",
        "residual",
        "snap_back",
    ] {
        assert!(header.split(',').any(|c| c == col), "column {col} missing");
    }
    assert_eq!(
        curve.lines().count() - 1,
        summary["steps"].as_u64().unwrap() as usize
    );
    // section.csv: at the peak and at the end the crossing interactions carry the section's
    // moment (each step's equilibrium), and the cut is through the notch's crack, near mid-span
    // (x = 110)
    let section = std::fs::read_to_string(out.join("section.csv")).unwrap();
    let rows: Vec<Vec<&str>> = section
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let load_at = |step: &str| -> f64 {
        let line = curve
            .lines()
            .find(|l| l.split(',').next() == Some(step))
            .unwrap();
        line.split(',').nth(2).unwrap().parse().unwrap()
    };
    for (state, step) in [
        ("peak", curve_step_of_peak(&curve)),
        ("end", summary["steps"].as_u64().unwrap().to_string()),
    ] {
        let row = |g: &str| {
            rows.iter()
                .find(|r| r[0] == state && r[4] == g)
                .unwrap_or_else(|| panic!("no {state} {g} row"))
        };
        assert_eq!(
            row("section")[1],
            step,
            "the {state} rows are of step {step}"
        );
        let closure: f64 = row("interactions")[9].parse().unwrap();
        assert!((closure - 1.0).abs() < 1e-4, "{state}: closure {closure}");
        let x_cut: f64 = row("section")[2].parse().unwrap();
        assert!((x_cut - 110.0).abs() < 5.0, "{state}: cut at x = {x_cut}");
        let m: f64 = row("section")[8].parse().unwrap();
        // M = P/2 (x_cut − 10) left of the load, P/2 (210 − x_cut) right of it
        let m_beam = 500.0 * load_at(&step) * (x_cut - 10.0).min(210.0 - x_cut);
        assert!(
            (m - m_beam).abs() < 1e-6 * m,
            "{state}: {m} against {m_beam}"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// A run into a folder an earlier run used replaces that run's files (a ParaView frame of a
/// step the new run never reaches must not stay in `vtk/`) and leaves the user's other files.
#[test]
fn a_run_into_a_used_folder_clears_the_earlier_runs_files_only() {
    let out = temp_dir("reuse");
    std::fs::create_dir_all(out.join("vtk")).unwrap();
    let stale = out.join("vtk").join("contacts_999999.vtu");
    std::fs::write(&stale, "an earlier run's frame").unwrap();
    std::fs::write(out.join("cracks.csv"), "an earlier run's cracks").unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = notched_beam_run_to(&out, "0.01").output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        !stale.exists(),
        "the earlier run's ParaView frame is still there"
    );
    let cracks = std::fs::read_to_string(out.join("cracks.csv")).unwrap();
    assert!(cracks.starts_with("interaction,"), "{cracks}");
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_scenario_exits_non_zero_naming_the_field() {
    let dir = temp_dir("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string("tests/data/notched_beam_small.toml")
        .unwrap()
        .replace("poisson = 0.25", "poisson = 0.5");
    let path = dir.join("bad.toml");
    std::fs::write(&path, text).unwrap();
    for cmd in ["check", "run", "generate"] {
        let o = rcdem().arg(cmd).arg(&path).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{cmd} accepted a Poisson ratio of 0.5");
        assert!(
            err.contains("concrete.poisson") && err.contains("0.5"),
            "{cmd}: {err}"
        );
        assert!(!err.contains("panicked"), "{cmd}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn max_deflection_on_the_command_line_stops_the_run_there_and_is_checked() {
    let out = temp_dir("stop");
    let o = notched_beam_run_to(&out, "0.03").output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["completed"], true);
    assert!(
        summary["stop_reason"]
            .as_str()
            .unwrap()
            .contains("0.0300 mm"),
        "{}",
        summary["stop_reason"]
    );
    let bad = rcdem()
        .args([
            "run",
            "tests/data/notched_beam_small.toml",
            "--quiet",
            "--max-deflection-mm=0",
        ])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("--max-deflection-mm") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn a_closed_pipe_ends_check_quietly_not_with_a_panic() {
    use std::process::Stdio;
    let mut child = rcdem()
        .args(["check", "tests/data/notched_beam_small.toml"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // close the reading end at once (like `| head -0`): the first line `check` prints, after
    // reading the scenario, meets a closed pipe
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(o.status.success(), "{err}");
}

/// SIGTERM during a run: the solver stops before its next step and writes the summary (not
/// completed, the interruption as stop reason), the pictures, the curve up to the last
/// converged step and a checkpoint; the program exits with 130. `--resume` continues it to the
/// whole run's curve.
#[test]
fn sigterm_keeps_the_results_and_exits_130() {
    let out = temp_dir("interrupt");
    let mut child = notched_beam_run(&out).spawn().unwrap();
    // wait for a few converged steps
    let curve = out.join("curve.csv");
    let t0 = Instant::now();
    loop {
        let rows = std::fs::read_to_string(&curve)
            .map(|s| s.lines().count())
            .unwrap_or(0);
        if rows > 5 {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "no steps written");
        std::thread::sleep(Duration::from_millis(20));
    }
    let kill = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["completed"], false);
    let reason = summary["stop_reason"].as_str().unwrap();
    assert!(reason.contains("interrupted"), "{reason}");
    let steps = summary["steps"].as_u64().unwrap();
    let rows = std::fs::read_to_string(&curve).unwrap().lines().count() as u64;
    assert_eq!(rows, steps + 1, "curve rows and summary steps");
    assert!(
        (5..90).contains(&steps),
        "{steps} steps: the run was not stopped early"
    );
    assert!(out.join("cracks.svg").exists() && out.join("curve.svg").exists());
    // it kept a checkpoint and says how to continue; the continuation ends where a whole run
    // ends, with its curve byte for byte
    assert!(out.join("checkpoint.bin").exists());
    let resumed = notched_beam_run(&out).arg("--resume").output().unwrap();
    let said = String::from_utf8_lossy(&resumed.stdout);
    assert!(
        resumed.status.success(),
        "{said}{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert!(!out.join("checkpoint.bin").exists(), "{said}");
    let whole = temp_dir("interrupt-whole");
    assert!(notched_beam_run(&whole).status().unwrap().success());
    let curve_of = |d: &std::path::Path| std::fs::read_to_string(d.join("curve.csv")).unwrap();
    assert_eq!(curve_of(&out), curve_of(&whole));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["resumed_at_steps"][0].as_u64(), Some(steps + 1));
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&whole);
}

/// `--resume` where no checkpoint is, and a negative checkpoint interval: non-zero, named.
#[test]
fn resume_without_a_checkpoint_and_a_bad_interval_are_named() {
    let out = temp_dir("resume-none");
    let r = notched_beam_run(&out).arg("--resume").output().unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success());
    assert!(
        err.contains("--resume") && err.contains("checkpoint.bin"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    let r = notched_beam_run(&out)
        .args(["--checkpoint-every-s", "-5"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success());
    assert!(err.contains("--checkpoint-every-s = -5"), "{err}");
    let _ = std::fs::remove_dir_all(&out);
}

/// Bad command-line values and an output folder that cannot be made: non-zero, the flag named,
/// never a panic.
#[test]
fn bad_flags_and_an_unwritable_out_are_named() {
    let dir = temp_dir("flags");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a_file");
    std::fs::write(&file, "not a folder").unwrap();
    let beam = "tests/data/notched_beam_small.toml";
    let cases: Vec<(Vec<std::ffi::OsString>, &str)> = vec![
        (
            vec![
                "run".into(),
                beam.into(),
                "--out".into(),
                file.clone().into(),
            ],
            "cannot create the output folder",
        ),
        (
            vec![
                "generate".into(),
                beam.into(),
                "--out".into(),
                file.join("x").into(),
            ],
            "--out",
        ),
        (
            vec!["run".into(), beam.into(), "--threads".into(), "0".into()],
            "must be at least 1",
        ),
        (
            vec!["run".into(), beam.into(), "--seed".into(), "-1".into()],
            "must be a whole number ≥ 0",
        ),
        (
            vec!["validate".into(), "--jobs".into(), "0".into()],
            "must be at least 1",
        ),
        (
            vec![
                "validate".into(),
                "--report-only".into(),
                "--case".into(),
                "ae55".into(),
                "--out".into(),
                file.join("v").into(),
            ],
            "--case ae55: no such validation case; the cases are table1_tension, ",
        ),
        (
            vec![
                "run".into(),
                beam.into(),
                "--max-deflection-mm".into(),
                "-1".into(),
            ],
            "--max-deflection-mm = -1",
        ),
    ];
    for (args, expected) in cases {
        let o = rcdem().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} was accepted");
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `rcdem validate --case ID --out DIR`: only the named case runs, the report goes beside the
/// runs (not over validation/report.md) and names the cases that did not run with their
/// commands.
#[test]
fn validate_runs_only_the_named_case_and_reports_beside_the_runs() {
    let dir = std::env::temp_dir().join(format!("rcdem-cli-validate-case-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let committed = std::fs::read_to_string("validation/report.md").ok();
    let o = rcdem()
        .args([
            "validate",
            "--quick",
            "--quiet",
            "--case",
            "table1_tension",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join("table1_tension/seed1/summary.json").exists());
    assert!(!dir.join("ae0").exists(), "a case not named was run");
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.contains("σ_t = P_max / (b t)"), "{md}");
    assert!(
        md.contains("not run (this validation ran only the cases table1_tension; run it with `rcdem run scenarios/bosco_1990/ae0.toml"),
        "{md}"
    );
    assert!(dir.join("figures/table1_tension_curves.svg").exists());
    // the committed report is untouched
    assert_eq!(
        std::fs::read_to_string("validation/report.md").ok(),
        committed
    );
    let _ = std::fs::remove_dir_all(&dir);
}

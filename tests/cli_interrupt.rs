//! SIGTERM during a run: the solver stops before its next step and writes the summary (not
//! completed, the interruption as stop reason), the pictures and the curve up to the last
//! converged step; the program exits with 130.

use std::process::Command;
use std::time::{Duration, Instant};

#[test]
fn sigterm_keeps_the_results_and_exits_130() {
    let out = std::env::temp_dir().join(format!("rcdem_interrupt_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut child = Command::new(env!("CARGO_BIN_EXE_rcdem"))
        .args([
            "run",
            "tests/data/notched_beam_small.toml",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .spawn()
        .unwrap();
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
    let _ = std::fs::remove_dir_all(&out);
}

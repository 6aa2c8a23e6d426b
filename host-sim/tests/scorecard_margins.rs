//! Issue 20 without the occupant: the misuse margin of `score`, what
//! `calibrate` demands and how it is validated (`--margin`,
//! `--misuse-margin`, `--validate`, `--holdout-seeds`), each against a
//! hand-computed value or the command's own other output.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rttf_core::units::G0;
use serde_json::Value;

mod common;
use common::sim;

/// A halfsine misuse pulse of `peak_g` for `duration_s`, 300 ms at 10 kHz
/// (the file's acceleration is the negative deceleration). Its largest
/// `dv` is `2 A D / pi`.
fn write_halfsine(dir: &Path, name: &str, peak_g: f64, duration_s: f64, header: &str) -> PathBuf {
    let mut s = format!("{header}time_s,accel_g\n");
    for i in 0..3000 {
        let t = i as f64 * 1e-4;
        let a = if t < duration_s {
            peak_g * (std::f64::consts::PI * t / duration_s).sin()
        } else {
            0.0
        };
        let _ = writeln!(s, "{t:.4},{}", -a);
    }
    let path = dir.join(name);
    std::fs::write(&path, s).unwrap();
    path
}

fn lines(out: &[u8]) -> Vec<Value> {
    String::from_utf8(out.to_vec())
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

/// The misuse margin of a velocity gate (`vt-boundary` with its knee past
/// the record and no start: it fires when `dv >= floor`) on a 10 g, 20 ms
/// halfsine is `floor / (2 A D / pi)`, found to 1 % from above.
#[test]
fn the_misuse_margin_of_a_velocity_gate_on_a_halfsine_is_the_hand_value() {
    let dir = tempfile::tempdir().unwrap();
    write_halfsine(dir.path(), "blow.csv", 10.0, 0.020, "");
    let matrix = dir.path().join("matrix.csv");
    std::fs::write(
        &matrix,
        "file,mode,impact_speed_mps,class\nblow.csv,misuse,0,no\n",
    )
    .unwrap();
    let dv_max = 2.0 * 10.0 * G0 * 0.020 / std::f64::consts::PI;
    assert!((dv_max - 1.24856).abs() < 1e-4);
    for (floor, low) in [(2.0, false), (1.4, true), (1.0, true)] {
        let spec = format!("vt-boundary:floor={floor}m/s,knee=500ms,start=0ms");
        let out = sim()
            .arg("score")
            .arg(&matrix)
            .args(["--algorithm", &spec, "--format", "json"])
            .output()
            .unwrap();
        let v = lines(&out.stdout);
        let truth = floor / dv_max;
        let m = v[0]["misuse_margin"].as_f64().unwrap();
        // The search's answer fires; the truth is within 1 % below it
        // (and the sampled dv a hair below the closed form's).
        assert!(
            m >= truth * 0.9999 && m <= truth * 1.0101,
            "{floor}: {m} vs {truth}"
        );
        assert_eq!(v[1]["summary"]["misuse_margin"].as_f64(), Some(m));
        // Below 1 the event already fires: a false fire.
        let verdict = v[0]["verdict"].as_str().unwrap();
        assert_eq!(verdict == "false-fire", truth < 1.0, "{floor}: {verdict}");
        // Text: the column, and the warning below x1.2.
        let text = sim()
            .arg("score")
            .arg(&matrix)
            .args(["--algorithm", &spec])
            .output()
            .unwrap();
        let text = String::from_utf8(text.stdout).unwrap();
        assert!(text.contains(&format!("x{m:.2}")), "{text}");
        assert_eq!(text.contains("LOW, below x1.2"), low, "{text}");
        // CSV: the last column.
        let csv = sim()
            .arg("score")
            .arg(&matrix)
            .args(["--algorithm", &spec, "--format", "csv"])
            .output()
            .unwrap();
        let csv = String::from_utf8(csv.stdout).unwrap();
        let mut rows = csv.lines();
        assert!(rows.next().unwrap().ends_with(",misuse_margin"));
        let last: f64 = rows
            .next()
            .unwrap()
            .rsplit(',')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(last, m);
        // HTML: the column, highlighted when low.
        let page = dir.path().join("card.html");
        sim()
            .arg("score")
            .arg(&matrix)
            .args(["--algorithm", &spec, "--html"])
            .arg(&page)
            .output()
            .unwrap();
        let html = std::fs::read_to_string(&page).unwrap();
        assert!(html.contains("misuse margin (x)"));
        assert_eq!(html.contains("misuse-low"), low);
    }
}

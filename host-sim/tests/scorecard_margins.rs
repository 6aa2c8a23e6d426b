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
        let column = rows
            .next()
            .unwrap()
            .split(',')
            .position(|h| h == "misuse_margin")
            .unwrap();
        let cell: f64 = rows
            .next()
            .unwrap()
            .split(',')
            .nth(column)
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(cell, m);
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

/// Writes the standard matrix (`rttf-sim matrix -o DIR`, and more options)
/// into `dir`; returns its matrix file.
fn matrix_in(dir: &Path, extra: &[&str]) -> PathBuf {
    let out = sim()
        .args(["matrix", "-o"])
        .arg(dir)
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir.join("matrix.csv")
}

fn calibrate_json(matrix: &Path, extra: &[&str]) -> (Vec<Value>, i32) {
    let out = sim()
        .arg("calibrate")
        .arg(matrix)
        .args(["--format", "json"])
        .args(extra)
        .output()
        .unwrap();
    (lines(&out.stdout), out.status.code().unwrap())
}

fn summary(v: &[Value]) -> &Value {
    &v.iter().find(|l| l.get("summary").is_some()).unwrap()["summary"]
}

/// `--misuse-margin 1.5`: the threshold is searched over the no-fire runs
/// scaled by 1.5, so the chosen setting's smallest misuse margin is above
/// 1.5, where the plain calibration's binding event has none (the lowest
/// quiet threshold: x1.00 to x1.01).
#[test]
fn a_demanded_misuse_margin_is_met() {
    let dir = tempfile::tempdir().unwrap();
    let m = matrix_in(dir.path(), &[]);
    let (plain, _) = calibrate_json(&m, &["--algorithm", "window"]);
    let (demanded, _) = calibrate_json(&m, &["--algorithm", "window", "--misuse-margin", "1.5"]);
    let p = summary(&plain)["misuse_margin"].as_f64().unwrap();
    let d = summary(&demanded)["misuse_margin"].as_f64().unwrap();
    assert!((1.0..=1.0101).contains(&p), "{p}");
    assert!(d > 1.5 && d < 1.52, "{d}");
    // Out of range: a usage error.
    let out = sim()
        .arg("calibrate")
        .arg(&m)
        .args(["--algorithm", "window", "--misuse-margin", "0.8"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--misuse-margin 0.8"));
}

/// `--margin 2ms`: a must-fire event fired with less than 2 ms to spare is
/// late. `vt-boundary` on the default vehicle chooses the same setting
/// with and without the demand, so the demand's verdicts are the plain
/// calibration's margins read against 2 ms: on time exactly where the
/// plain margin is at least 2 ms (the 20 mph barrier's 1.21 ms is late).
#[test]
fn a_demanded_must_fire_margin_makes_closer_fires_late() {
    let dir = tempfile::tempdir().unwrap();
    let m = matrix_in(dir.path(), &[]);
    let (plain, _) = calibrate_json(&m, &["--algorithm", "vt-boundary"]);
    let (v, code) = calibrate_json(&m, &["--algorithm", "vt-boundary", "--margin", "2ms"]);
    let algorithm = |v: &[Value]| v[0]["calibration"]["algorithm"].clone();
    assert_eq!(algorithm(&plain), algorithm(&v));
    let events = |v: &[Value]| -> Vec<Value> {
        v.iter()
            .filter(|l| l.get("verdict").is_some() && l["class"] == "must")
            .cloned()
            .collect()
    };
    let (before, after) = (events(&plain), events(&v));
    assert_eq!(before.len(), 9);
    let mut late_with_time_to_spare = 0;
    for (b, a) in before.iter().zip(&after) {
        let margin = b["margin_s"].as_f64().unwrap();
        assert_eq!(a["margin_s"].as_f64(), Some(margin));
        let on_time = a["verdict"] == "on-time";
        assert_eq!(on_time, margin >= 0.002, "{a}");
        if !on_time && margin > 0.0 {
            late_with_time_to_spare += 1;
        }
    }
    assert!(late_with_time_to_spare >= 1);
    assert_eq!(code, 1);
    let out = sim()
        .arg("calibrate")
        .arg(&m)
        .args([
            "--algorithm",
            "window",
            "--margin",
            "1ms",
            "--tolerance",
            "1ms",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// `--validate`: the chosen parameters scored on other matrices beside the
/// training one. `combined` calibrated on the default vehicle passes its
/// own matrix and fails the stiff small car's: "VALIDATION FAILED", exit 3;
/// validated on its own matrix again, the line equals the training one.
#[test]
fn validation_on_other_matrices_is_reported_beside_the_training_one() {
    let dir = tempfile::tempdir().unwrap();
    let m = matrix_in(&dir.path().join("camry"), &[]);
    let stiff = matrix_in(
        &dir.path().join("stiff"),
        &["--v0", "35mph", "--crush", "540mm", "--tm", "61ms"],
    );
    let out = sim()
        .arg("calibrate")
        .arg(&m)
        .args(["--algorithm", "combined", "--validate"])
        .arg(&stiff)
        .arg(&m)
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(3), "{text}");
    assert!(text.contains("VALIDATION FAILED"), "{text}");
    let table: Vec<&str> = text
        .lines()
        .skip_while(|l| !(l.starts_with("scorecard ") && l.contains("on time")))
        .take(4)
        .collect();
    assert_eq!(table.len(), 4, "{text}");
    assert!(table[1].contains("(training)") && table[1].ends_with("passed"));
    assert!(table[2].ends_with("FAILED"), "{}", table[2]);
    // The same matrix validated: the same numbers as the training line.
    let numbers = |l: &str| l.split_whitespace().skip(1).collect::<Vec<_>>().join(" ");
    assert_eq!(
        numbers(table[3]),
        numbers(table[1]).replace("(training) ", "")
    );
    // Validated on itself only: passes, exit 0.
    let out = sim()
        .arg("calibrate")
        .arg(&m)
        .args(["--algorithm", "combined", "--format", "json", "--validate"])
        .arg(&m)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v = lines(&out.stdout);
    let val = v.iter().find(|l| l.get("validation").is_some()).unwrap();
    assert_eq!(val["validation_failed"], false);
    assert_eq!(val["validation"][0]["summary"]["on_time"], 9);
}

/// `--holdout-seeds 1` with `noise=0.5g,seeds=3`: the search runs the
/// nominal case and seeds 1 and 2 (3 runs an event), the held-out
/// scorecard the nominal case and seed 3 (2 runs an event).
#[test]
fn held_out_seeds_are_scored_apart_from_the_search() {
    let dir = tempfile::tempdir().unwrap();
    let m = matrix_in(dir.path(), &[]);
    let pert = ["--perturb", "noise=0.5g,seeds=3"];
    let mut args = vec!["--algorithm", "window", "--holdout-seeds", "1"];
    args.extend(pert);
    let (v, _) = calibrate_json(&m, &args);
    assert_eq!(summary(&v)["runs"], 20 * 3);
    let val = v.iter().find(|l| l.get("validation").is_some()).unwrap();
    assert_eq!(val["validation"][0]["name"], "held-out seeds (1)");
    assert_eq!(val["validation"][0]["summary"]["runs"], 20 * 2);
    // As many seeds held out as there are: an error naming the count.
    let out = sim()
        .arg("calibrate")
        .arg(&m)
        .args(["--algorithm", "window", "--holdout-seeds", "3"])
        .args(pert)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("3 noise/drop seed(s)"));
}

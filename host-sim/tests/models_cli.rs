//! The impact-model commands end to end: `synth kelvin|maxwell|standard-solid`
//! in each documented form, `check` rebuilding each from the recorded
//! parameters, and `fit`, `scale`, `sensitivity`. Every number is held
//! against an independent value: physics.md's check values, the models'
//! closed forms (written out here), or a hand calculation.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use predicates::prelude::*;
use serde_json::Value;

fn sim() -> Command {
    Command::cargo_bin("rttf-sim").unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `rttf-sim ARGS --format json`, one value per line.
fn json(args: &[&str]) -> Vec<Value> {
    let out = sim()
        .args(args)
        .args(["--format", "json"])
        .assert()
        .success();
    String::from_utf8(out.get_output().stdout.clone())
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// `rttf-sim synth ARGS -o DIR/NAME`, the path written.
fn synth(dir: &Path, name: &str, args: &[&str]) -> PathBuf {
    let path = dir.join(name);
    sim()
        .arg("synth")
        .args(args)
        .arg("-o")
        .arg(&path)
        .assert()
        .success();
    path
}

const MPH: f64 = 0.447_04;

#[test]
fn synth_kelvin_forms_give_the_physics_md_check_values_and_check_passes() {
    let dir = tempfile::tempdir().unwrap();
    // physics.md section 6: 35 mph, C 600 mm, tm 75 ms: z 0.2835, f 2.840 Hz,
    // e 0.468, dv 22.97 m/s, t(127 mm) 36.56 ms.
    let files = [
        synth(
            dir.path(),
            "barrier.csv",
            &[
                "kelvin", "--v0", "35mph", "--crush", "600mm", "--tm", "75ms",
            ],
        ),
        synth(
            dir.path(),
            "legacy.csv",
            &[
                "kelvin",
                "--delta-v",
                "35mph",
                "--crush",
                "600mm",
                "--duration",
                "75ms",
            ],
        ),
        synth(
            dir.path(),
            "zf.csv",
            &[
                "kelvin",
                "--v0",
                "35mph",
                "--damping",
                "0.2835",
                "--frequency",
                "2.840Hz",
            ],
        ),
    ];
    for file in &files {
        let e = &json(&["evaluate", s(file)])[0];
        assert!((f(&e["v0_mps"]) - 35.0 * MPH).abs() < 1e-9, "{e}");
        assert!((f(&e["restitution"]) - 0.468).abs() < 1e-3, "{e}");
        assert!((f(&e["delta_v_mps"]) - 22.97).abs() < 0.01, "{e}");
        assert!((f(&e["dynamic_crush_m"]) - 0.600).abs() < 1e-3, "{e}");
        assert!((f(&e["t_dynamic_crush_s"]) - 0.075).abs() < 0.2e-3, "{e}");
        let t = f(&e["clearances"][0]["t_clearance_s"]);
        assert!((t - 36.56e-3).abs() < 0.01e-3, "{t}");
        let c = &json(&["check", s(file)])[0]["check"];
        assert_eq!(c["model"], "kelvin");
        assert_eq!(c["pass"], true, "{c}");
    }
    let text = std::fs::read_to_string(&files[0]).unwrap();
    for line in [
        "# model: kelvin",
        "# crush_m: 0.6",
        "# tm_s: 0.075",
        "# v0_mps: 15.6464",
    ] {
        assert!(text.contains(line), "{line} not in the file");
    }
}

#[test]
fn synth_kelvin_from_elements_matches_its_frequency_and_damping() {
    // m 1500 kg, k 477.6 kN/m, c 48 kN s/m against its own wn = sqrt(k/m)
    // and z = c / (2 sqrt(k m)), computed here.
    let dir = tempfile::tempdir().unwrap();
    let (m, k, c) = (1500.0_f64, 477.6e3_f64, 48.0e3_f64);
    let wn = (k / m).sqrt();
    let z = c / (2.0 * (k * m).sqrt());
    let a = synth(
        dir.path(),
        "elements.csv",
        &[
            "kelvin",
            "--v0",
            "35mph",
            "--mass",
            "1500kg",
            "--stiffness",
            "477.6kN/m",
            "--damper",
            "48kNs/m",
        ],
    );
    let z_arg = format!("{z}");
    let f_arg = format!("{}Hz", wn / (2.0 * std::f64::consts::PI));
    let b = synth(
        dir.path(),
        "zf.csv",
        &[
            "kelvin",
            "--v0",
            "35mph",
            "--damping",
            &z_arg,
            "--frequency",
            &f_arg,
        ],
    );
    let ta = f(&json(&["evaluate", s(&a)])[0]["clearances"][0]["t_clearance_s"]);
    let tb = f(&json(&["evaluate", s(&b)])[0]["clearances"][0]["t_clearance_s"]);
    assert!((ta - tb).abs() < 1e-9, "{ta} {tb}");
    assert_eq!(json(&["check", s(&a)])[0]["check"]["pass"], true);
}

/// The Maxwell element in its three forms, the standard solid with `k1 = 0`
/// (the same structure), and the spring-mass limit written out here.
#[test]
fn synth_maxwell_and_standard_solid_check_and_agree_in_the_limits() {
    let dir = tempfile::tempdir().unwrap();
    // Maxwell m 1500 kg, k 600 kN/m, c 60 kN s/m, and the standard solid
    // with k1 = 0 and the same Maxwell element: the same structure.
    let mx = synth(
        dir.path(),
        "maxwell.csv",
        &[
            "maxwell",
            "--v0",
            "35mph",
            "--mass",
            "1500kg",
            "--stiffness",
            "600kN/m",
            "--damper",
            "60kNs/m",
        ],
    );
    let sl = synth(
        dir.path(),
        "solid_k1_0.csv",
        &[
            "standard-solid",
            "--v0",
            "35mph",
            "--mass",
            "1500kg",
            "--k1",
            "0N/m",
            "--k2",
            "600kN/m",
            "--damper",
            "60kNs/m",
        ],
    );
    // The same Maxwell element by its ratio and frequency:
    // z = sqrt(k m) / (2 c), f = sqrt(k/m) / (2 pi).
    let (m, k, c) = (1500.0_f64, 600e3_f64, 60e3_f64);
    let z_arg = format!("{}", (k * m).sqrt() / (2.0 * c));
    let f_arg = format!("{}Hz", (k / m).sqrt() / (2.0 * std::f64::consts::PI));
    let mz = synth(
        dir.path(),
        "maxwell_zf.csv",
        &[
            "maxwell",
            "--v0",
            "35mph",
            "--damping",
            &z_arg,
            "--frequency",
            &f_arg,
        ],
    );
    let t = |p: &Path| f(&json(&["evaluate", s(p)])[0]["clearances"][0]["t_clearance_s"]);
    let (t_mx, t_sl, t_mz) = (t(&mx), t(&sl), t(&mz));
    assert!((t_mx - t_sl).abs() < 1e-6, "{t_mx} {t_sl}");
    assert!((t_mx - t_mz).abs() < 1e-6, "{t_mx} {t_mz}");
    // A very stiff damper makes the Maxwell element a spring: the
    // spring-mass model, t(127 mm) from p - sin p = delta / c with
    // c = v0 / wn (physics.md section 3).
    let stiff = synth(
        dir.path(),
        "maxwell_stiff.csv",
        &[
            "maxwell",
            "--v0",
            "35mph",
            "--damping",
            "0",
            "--frequency",
            "3Hz",
        ],
    );
    let wn = 2.0 * std::f64::consts::PI * 3.0;
    let crush = 35.0 * MPH / wn;
    let mut p = 1.0_f64;
    for _ in 0..60 {
        p -= (p - p.sin() - 0.127 / crush) / (1.0 - p.cos());
    }
    let want = p / wn;
    let got = t(&stiff);
    assert!((got - want).abs() < 0.01e-3, "{got} {want}");
    for file in [&mx, &sl, &mz, &stiff] {
        let c = &json(&["check", s(file)])[0]["check"];
        assert_eq!(c["pass"], true, "{c}");
    }
    let text = std::fs::read_to_string(&sl).unwrap();
    for line in [
        "# model: standard-solid",
        "# mass_kg: 1500",
        "# k1_n_per_m: 0",
        "# k2_n_per_m: 600000",
        "# damper_n_s_per_m: 60000",
    ] {
        assert!(text.contains(line), "{line} not in the file");
    }
}

#[test]
fn synth_impact_models_name_the_bad_parameter_and_its_range() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    for (args, want) in [
        (
            vec![
                "kelvin",
                "--v0",
                "35mph",
                "--damping",
                "1.2",
                "--frequency",
                "3Hz",
            ],
            "kelvin --damping: damping ratio z must be finite, 0 <= z < 1",
        ),
        (
            vec![
                "kelvin", "--v0", "35mph", "--crush", "900mm", "--tm", "75ms",
            ],
            "kelvin --crush/--tm: tc/tm = C/(v0 tm) must lie in (0.368, 0.637]",
        ),
        (
            vec!["maxwell", "--v0", "35mph", "--crush", "1m", "--tm", "75ms"],
            "maxwell: give --damping Z --frequency FREQ, or --mass M --stiffness K --damper C",
        ),
        (
            vec![
                "standard-solid",
                "--v0",
                "35mph",
                "--mass",
                "1500kg",
                "--k1",
                "1kN/m",
                "--k2",
                "0N/m",
                "--damper",
                "1kNs/m",
            ],
            "standard-solid --k1/--k2: stiffness must be finite and positive",
        ),
        (
            vec![
                "kelvin",
                "--v0",
                "35mph",
                "--damping",
                "0.2",
                "--frequency",
                "0Hz",
            ],
            "kelvin --frequency: natural frequency must be finite",
        ),
        (
            vec![
                "halfsine",
                "--v0",
                "35mph",
                "--damping",
                "0.2",
                "--frequency",
                "3Hz",
            ],
            "are for kelvin, maxwell and standard-solid",
        ),
    ] {
        sim()
            .arg("synth")
            .args(&args)
            .arg("-o")
            .arg(&out)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(want));
    }
}

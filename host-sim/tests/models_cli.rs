//! The impact-model commands end to end: `synth kelvin|maxwell|standard-solid`
//! in each documented form, `check` rebuilding each from the recorded
//! parameters, and `fit`, `scale`, `sensitivity`. Every number is held
//! against an independent value: docs/method.md's check values, the models'
//! closed forms (written out here), or a hand calculation.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use predicates::prelude::*;
use serde_json::Value;

mod common;
use common::{json, recorded, sim};

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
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
fn synth_kelvin_forms_give_the_method_md_check_values_and_check_passes() {
    let dir = tempfile::tempdir().unwrap();
    // docs/method.md section 7: 35 mph, C 600 mm, tm 75 ms: z 0.2835, f 2.840 Hz,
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
    // c = v0 / wn (docs/method.md section 4).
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

const CAMRY: &str = "nhtsa-10146-camry-2018-ncap/v10146.EV5";
const NEON: &str = "nhtsa-2320-neon-1996-ncap/v02320tsv.078";

/// The fit of `model` in a `fit --format json` report.
fn fit_of<'a>(report: &'a Value, model: &str) -> &'a Value {
    report["fits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["model"] == model)
        .unwrap_or_else(|| panic!("no {model} fit in {report}"))
}

/// `p` with `p - sin p = q` (Newton), for the spring-mass model's time to
/// a clearance: `t = tc p`.
fn p_of(q: f64) -> f64 {
    let mut p = (6.0 * q).cbrt().min(3.0);
    for _ in 0..60 {
        p -= (p - p.sin() - q) / (1.0 - p.cos()).max(1e-12);
    }
    p
}

#[test]
fn fit_recovers_the_parameters_of_synthetic_pulses() {
    let dir = tempfile::tempdir().unwrap();
    let kelvin = synth(
        dir.path(),
        "kelvin.csv",
        &[
            "kelvin",
            "--v0",
            "35mph",
            "--damping",
            "0.2835",
            "--frequency",
            "2.84Hz",
        ],
    );
    let maxwell = synth(
        dir.path(),
        "maxwell.csv",
        &[
            "maxwell",
            "--v0",
            "30mph",
            "--damping",
            "0.35",
            "--frequency",
            "3.2Hz",
        ],
    );
    let hs = synth(
        dir.path(),
        "halfsine.csv",
        &["halfsine", "--delta-v", "48km/h", "--duration", "90ms"],
    );
    let r = &json(&["fit", s(&kelvin), "--model", "kelvin", "--model", "sine"])[0];
    let k = fit_of(r, "kelvin");
    assert_eq!(k["method"], "least squares on dv to tm and e");
    assert!(k["converged"].as_bool().unwrap(), "{k}");
    // A synthetic Kelvin rebounds as its model: e of the fit is the record's.
    assert!(
        (f(&k["restitution"]) - f(&r["restitution"])).abs() < 1e-3,
        "{k}"
    );
    assert!(f(&k["rating"]["delta_v"]["overall"]) > 0.99, "{k}");
    assert!(
        (f(&k["parameters"]["damping_ratio"]) - 0.2835).abs() < 1e-3,
        "{k}"
    );
    assert!(
        (f(&k["parameters"]["frequency_hz"]) - 2.84).abs() < 2e-3,
        "{k}"
    );
    assert!(
        f(&k["rms_delta_v_mps"]) < 1e-3 && f(&k["rms_sled_m"]) < 1e-4,
        "{k}"
    );
    // Its RTTF is the model's: docs/method.md's 36.56 ms - 30 ms.
    assert!(
        (f(&k["clearances"][0]["rttf_s"]) - 6.56e-3).abs() < 0.01e-3,
        "{k}"
    );
    assert!(f(&k["clearances"][0]["error_s"]).abs() < 0.01e-3, "{k}");
    // The sine fit from the record's v0, C: w = v0 / C.
    let sine = fit_of(r, "sine");
    let w = f(&r["v0_mps"]) / f(&r["dynamic_crush_m"]);
    assert!(
        (f(&sine["parameters"]["omega_rad_s"]) - w).abs() < 1e-9 * w,
        "{sine}"
    );
    let r = &json(&["fit", s(&maxwell), "--model", "maxwell"])[0];
    let m = fit_of(r, "maxwell");
    assert!(
        (f(&m["parameters"]["damping_ratio"]) - 0.35).abs() < 1e-3,
        "{m}"
    );
    assert!(
        (f(&m["parameters"]["frequency_hz"]) - 3.2).abs() < 1e-3,
        "{m}"
    );
    let r = &json(&["fit", s(&hs), "--model", "halfsine"])[0];
    let h = fit_of(r, "halfsine");
    assert!(
        (f(&h["parameters"]["duration_s"]) - 0.090).abs() < 1e-6,
        "{h}"
    );
    assert!(
        (f(&h["parameters"]["delta_v_mps"]) - 48.0 / 3.6).abs() < 1e-9,
        "{h}"
    );
}

#[test]
fn fit_normalized_curves_of_one_linear_structure_lie_on_one_another() {
    let dir = tempfile::tempdir().unwrap();
    let files: Vec<PathBuf> = ["20mph", "30mph", "40mph"]
        .iter()
        .map(|v| {
            synth(
                dir.path(),
                &format!("k{v}.csv"),
                &[
                    "kelvin",
                    "--v0",
                    v,
                    "--damping",
                    "0.25",
                    "--frequency",
                    "3Hz",
                ],
            )
        })
        .collect();
    let plots = dir.path().join("plots");
    let mut args = vec![
        "fit",
        "--normalized",
        "--model",
        "sine",
        "--plot",
        s(&plots),
    ];
    args.extend(files.iter().map(|p| s(p)));
    let out = json(&args);
    assert_eq!(out.len(), 4, "three reports and the normalized view");
    let n = &out[3]["normalized"];
    assert!(f(&n["x_over_c_spread"]) < 2e-3, "{n}");
    // x/c at p = 1 from the Kelvin closed form written out here:
    // x = (v0/wd) exp(-z wn t) sin(wd t), C = x(tm), wd tm = acos z,
    // tc = C/v0; the ratio x(tc)/C does not depend on v0.
    let (z, wn) = (0.25_f64, 2.0 * std::f64::consts::PI * 3.0);
    let wd = wn * (1.0 - z * z).sqrt();
    let x = |t: f64| (-z * wn * t).exp() * (wd * t).sin() / wd;
    let crush = x(z.acos() / wd);
    let want = x(crush) / crush;
    for got in n["x_over_c_at_p1"].as_array().unwrap() {
        assert!((f(got) - want).abs() < 1e-3, "{got} {want}");
    }
    for name in [
        "k20mph_fit.svg",
        "k30mph_fit.svg",
        "k40mph_fit.svg",
        "normalized.svg",
    ] {
        let svg = std::fs::read_to_string(plots.join(name)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("p = t / tc"),
            "{name}"
        );
    }
    // The spring-mass model's own normalized curve is sin p exactly.
    let sine = synth(
        dir.path(),
        "sine.csv",
        &["sine", "--v0", "14mph", "--crush", "10in"],
    );
    let n = &json(&["fit", "--normalized", s(&sine)])[1]["normalized"];
    assert!(
        (f(&n["x_over_c_at_p1"][0]) - 1.0_f64.sin()).abs() < 1e-4,
        "{n}"
    );
    assert!(n["x_over_c_spread"].is_null());
}

#[test]
fn fit_on_the_real_camry_and_neon() {
    let Some(dir) = recorded("fit_on_the_real_camry_and_neon") else {
        return;
    };
    let camry = dir.join(CAMRY);
    let neon = dir.join(NEON);
    for (file, extra, rttf_ms) in [(&camry, None, 17.34), (&neon, Some("56.5km/h"), 17.41)] {
        let mut args = vec!["fit", s(file)];
        if let Some(v) = extra {
            args.extend(["--v0", v]);
        }
        let r = &json(&args)[0];
        let (v0, c, tm) = (
            f(&r["v0_mps"]),
            f(&r["dynamic_crush_m"]),
            f(&r["t_dynamic_crush_s"]),
        );
        // The record's own RTTF: docs/verification.md's "Validated on real tests" table.
        let rec = f(&r["recorded"][0][1]) * 1e3;
        assert!((rec - rttf_ms).abs() <= 0.005, "{rec}");
        // Sine: w = v0/C; its RTTF tc p(delta/c) - 30 ms by hand.
        let sine = fit_of(r, "sine");
        assert!((f(&sine["parameters"]["omega_rad_s"]) - v0 / c).abs() < 1e-9);
        let t = c / v0 * p_of(0.127 / c) - 0.030;
        assert!(
            (f(&sine["clearances"][0]["rttf_s"]) - t).abs() < 1e-7,
            "{sine}"
        );
        // ESW: A = v0^2/(2C), t = tm' sqrt(delta/c) with tm' = 2c/v0.
        let esw = fit_of(r, "esw");
        assert!((f(&esw["parameters"]["level_mps2"]) - v0 * v0 / (2.0 * c)).abs() < 1e-9);
        let t = 2.0 * c / v0 * (0.127 / c).sqrt() - 0.030;
        assert!(
            (f(&esw["clearances"][0]["rttf_s"]) - t).abs() < 1e-7,
            "{esw}"
        );
        // TESW: d0 = (v0/tm)(4 - 6r), d1 = (v0/tm)(6r - 2), r = C/(v0 tm).
        let tesw = fit_of(r, "tesw");
        let ratio = c / (v0 * tm);
        assert!((f(&tesw["parameters"]["d0_mps2"]) - v0 / tm * (4.0 - 6.0 * ratio)).abs() < 1e-6);
        assert!((f(&tesw["parameters"]["d1_mps2"]) - v0 / tm * (6.0 * ratio - 2.0)).abs() < 1e-6);
        // Every fit is a fit: its dv error is a fraction of v0, its RTTF
        // error reported against the record's.
        for fit in r["fits"].as_array().unwrap() {
            assert!(f(&fit["rms_delta_v_mps"]) < 0.15 * v0, "{fit}");
            let e = f(&fit["clearances"][0]["error_s"]);
            let want = f(&fit["clearances"][0]["rttf_s"]) - rttf_ms / 1e3;
            assert!((e - want).abs() < 0.01e-3, "{fit}");
        }
        // The restitution-aware fits rebound as the test did (issue 19:
        // within 0.03 of the record's e, about 0.16 on both); the standard
        // solid's third element buys back the loading the Kelvin gives up.
        assert_eq!(r["v0_guessed"], false, "{r}");
        let e_rec = f(&r["restitution"]);
        assert!((0.14..0.18).contains(&e_rec), "{e_rec}");
        let kelvin = fit_of(r, "kelvin");
        let solid = fit_of(r, "standard-solid");
        for fit in [kelvin, solid] {
            assert!((f(&fit["restitution"]) - e_rec).abs() < 0.03, "{fit}");
            assert!(fit["converged"].as_bool().unwrap(), "{fit}");
        }
        assert!(f(&solid["rms_delta_v_mps"]) < f(&kelvin["rms_delta_v_mps"]));
        // Every fit carries its standard errors and its ISO/TS 18571
        // ratings, each score in [0, 1] and the overall their weighted sum.
        for fit in r["fits"].as_array().unwrap() {
            assert!(fit["standard_errors"].as_object().is_some(), "{fit}");
            for curve in ["pulse", "delta_v"] {
                let g = &fit["rating"][curve];
                let sc = ["corridor", "phase", "magnitude", "slope"].map(|k| f(&g[k]));
                assert!(sc.iter().all(|x| (0.0..=1.0).contains(x)), "{g}");
                let overall = 0.4 * sc[0] + 0.2 * (sc[1] + sc[2] + sc[3]);
                assert!((f(&g["overall"]) - overall).abs() < 1e-12, "{g}");
            }
        }
    }
    // Issue 19: the Neon TSV has no impact speed; without --v0 the fit
    // guesses it (the largest dv) and says so, in text and in JSON.
    let out = sim()
        .args(["fit", s(&neon), "--model", "kelvin", "--format", "json"])
        .assert()
        .success();
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        stderr.contains("warning") && stderr.contains("give the test's --v0"),
        "{stderr}"
    );
    let r: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(r["v0_guessed"], true, "{r}");
    assert_eq!(r["v0_source"], "max_delta_v", "{r}");
    assert!(
        r["warnings"][0]
            .as_str()
            .unwrap()
            .contains("largest velocity change")
    );
    let text = sim()
        .args(["fit", s(&neon), "--model", "kelvin"])
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&text.get_output().stdout).to_string();
    assert!(stdout.contains("m/s (guessed)"), "{stdout}");
    // sensitivity follows the same rule.
    let r = &json(&["sensitivity", s(&neon)])[0];
    assert_eq!(r["v0_guessed"], true, "{r}");
    assert_eq!(r["v0_source"], "max_delta_v", "{r}");
    let r = &json(&["sensitivity", s(&neon), "--v0", "56.5km/h"])[0];
    assert_eq!(r["v0_guessed"], false, "{r}");
    assert_eq!(r["v0_source"], "option", "{r}");
}

/// The `sensitivity --format json` table's derivative of `parameter`, s per
/// SI unit.
fn d_of(table: &Value, parameter: &str) -> f64 {
    let row = table["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["parameter"] == parameter)
        .unwrap_or_else(|| panic!("no {parameter} in {table}"));
    f(&row["derivative"])
}

#[test]
fn sensitivity_of_the_14_mph_worked_case_is_the_analytic_one() {
    // docs/method.md section 4: 14 mph, c = 10 in, spring-mass; 5 in and 6 in.
    let r = &json(&[
        "sensitivity",
        "--v0",
        "14mph",
        "--crush",
        "10in",
        "--clearance",
        "5in",
        "--clearance",
        "6in",
    ])[0];
    assert_eq!(r["model"], "sine");
    let (v0, c) = (14.0 * MPH, 0.254);
    for (i, (delta, rttf)) in [(0.127, 30.8e-3), (0.1524, 34.9e-3)]
        .into_iter()
        .enumerate()
    {
        let t = &r["tables"][i];
        // t = tc p, p - sin p = delta/c, tc = c/v0 (written out here).
        let p = p_of(delta / c);
        let time = c / v0 * p;
        assert!((f(&t["rttf_s"]) - rttf).abs() < 0.05e-3, "{t}");
        assert!((f(&t["rttf_s"]) - (time - 0.030)).abs() < 1e-9, "{t}");
        let tol = |x: f64| 1e-6 * x.abs() + 1e-9;
        let want_v0 = -time / v0;
        let want_c = (p - (delta / c) / (1.0 - p.cos())) / v0;
        let want_delta = 1.0 / (v0 * (1.0 - p.cos()));
        assert!((d_of(t, "v0_mps") - want_v0).abs() < tol(want_v0), "{t}");
        assert!((d_of(t, "crush_m") - want_c).abs() < tol(want_c), "{t}");
        assert!(
            (d_of(t, "clearance_m") - want_delta).abs() < tol(want_delta),
            "{t}"
        );
        assert!((d_of(t, "inflation_s") + 1.0).abs() < 1e-9, "{t}");
    }
    // The ESW: t = tm sqrt(delta/c), tm = 2c/v0.
    let r = &json(&[
        "sensitivity",
        "--v0",
        "14mph",
        "--crush",
        "10in",
        "--model",
        "esw",
    ])[0];
    let t = &r["tables"][0];
    let time = 2.0 * c / v0 * (0.127_f64 / c).sqrt();
    assert!((f(&t["rttf_s"]) - (time - 0.030)).abs() < 1e-9, "{t}");
    assert!(
        (d_of(t, "v0_mps") + time / v0).abs() < 1e-6 * time / v0,
        "{t}"
    );
    assert!(
        (d_of(t, "crush_m") - time / (2.0 * c)).abs() < 1e-6 * time / c,
        "{t}"
    );
    assert!(
        (d_of(t, "clearance_m") - time / (2.0 * 0.127)).abs() < 1e-6 * time / 0.127,
        "{t}"
    );
}

#[test]
fn sensitivity_of_a_kelvin_model_against_its_closed_form() {
    // Kelvin (v0, z, f): s = v0 (t - g(t)), g = exp(-z wn t) sin(wd t)/wd,
    // so at fixed z, f: dt/dv0 = -delta / (v0^2 (1 - g'(t))) and
    // dt/ddelta = 1 / (v0 (1 - g'(t))), written out here.
    let r = &json(&[
        "sensitivity",
        "--v0",
        "35mph",
        "--damping",
        "0.2835",
        "--frequency",
        "2.84Hz",
    ])[0];
    assert_eq!(r["model"], "kelvin");
    let t = &r["tables"][0];
    let (v0, z, wn) = (35.0 * MPH, 0.2835_f64, 2.0 * std::f64::consts::PI * 2.84);
    let wd = wn * (1.0 - z * z).sqrt();
    let g = |t: f64| (-z * wn * t).exp() * (wd * t).sin() / wd;
    let dg = |t: f64| (-z * wn * t).exp() * ((wd * t).cos() - z * wn * (wd * t).sin() / wd);
    let mut time = 0.03_f64;
    for _ in 0..60 {
        time -= (v0 * (time - g(time)) - 0.127) / (v0 * (1.0 - dg(time)));
    }
    // docs/method.md: t(127 mm) = 36.56 ms.
    assert!((time - 36.56e-3).abs() < 0.01e-3, "{time}");
    assert!((f(&t["rttf_s"]) - (time - 0.030)).abs() < 1e-9, "{t}");
    let want_v0 = -0.127 / (v0 * v0 * (1.0 - dg(time)));
    let want_delta = 1.0 / (v0 * (1.0 - dg(time)));
    assert!(
        (d_of(t, "v0_mps") - want_v0).abs() < 1e-6 * want_v0.abs(),
        "{t}"
    );
    assert!(
        (d_of(t, "clearance_m") - want_delta).abs() < 1e-6 * want_delta,
        "{t}"
    );
    // Stiffer (higher f) structure: earlier clearance, so dRTTF/df < 0.
    assert!(d_of(t, "frequency_hz") < 0.0, "{t}");
}

#[test]
fn sensitivity_names_missing_or_bad_parameters() {
    sim()
        .args(["sensitivity", "--crush", "10in"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("give --v0"));
    sim()
        .args([
            "sensitivity",
            "--v0",
            "35mph",
            "--crush",
            "900mm",
            "--tm",
            "75ms",
            "--model",
            "kelvin",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "kelvin from --v0 15.6464 m/s, --crush 900 mm, --tm 75 ms (--crush/--tm): tc/tm = C/(v0 tm) must lie in (0.368, 0.637]",
        ));
}

#[test]
fn scale_gives_method_md_weight_and_speed_scaling_of_a_linear_pulse() {
    // docs/method.md section 7: the same spring-mass structure at r = 4 times
    // the mass: C' = C sqrt(r), tm' = tm sqrt(r); at twice the speed the
    // crush doubles and tm stays.
    let dir = tempfile::tempdir().unwrap();
    let sine = synth(
        dir.path(),
        "sine.csv",
        &["sine", "--v0", "14mph", "--crush", "10in"],
    );
    let heavy = dir.path().join("heavy.csv");
    sim()
        .args(["scale", s(&sine), "--mass-ratio", "4", "-o", s(&heavy)])
        .assert()
        .success()
        .stderr(predicate::str::contains("assumption of a linear structure"));
    let fast = dir.path().join("fast.csv");
    sim()
        .args(["scale", s(&sine), "--speed", "28mph", "-o", s(&fast)])
        .assert()
        .success();
    let (v0, c, tm) = (
        14.0 * MPH,
        0.254,
        std::f64::consts::FRAC_PI_2 * 0.254 / (14.0 * MPH),
    );
    for (file, v, c2, tm2) in [
        (&heavy, v0, 2.0 * c, 2.0 * tm),
        (&fast, 2.0 * v0, 2.0 * c, tm),
    ] {
        let e = &json(&["evaluate", s(file)])[0];
        assert!((f(&e["v0_mps"]) - v).abs() < 1e-9, "{e}");
        assert!((f(&e["dynamic_crush_m"]) - c2).abs() < 1e-4, "{e}");
        assert!((f(&e["t_dynamic_crush_s"]) - tm2).abs() < 0.1e-3, "{e}");
        // RTTF of the scaled spring-mass model: tc p(delta/c) - 30 ms.
        let want = c2 / v * p_of(0.127 / c2) - 0.030;
        let got = f(&e["clearances"][0]["rttf_s"]);
        assert!((got - want).abs() < 0.05e-3, "{got} {want}");
        let text = std::fs::read_to_string(file).unwrap();
        assert!(text.contains("# warning: scaled on the assumption of a linear structure"));
    }
    // A record without an impact speed: scale guesses it, says so, and
    // records it; the next read does not take it as the file's own.
    let bare = dir.path().join("bare.csv");
    let mut rows = String::from("time_s,accel_g\n");
    for k in 0..=1200 {
        // A 15 m/s halfsine of 100 ms, in g (SAE J211: negative).
        let t = f64::from(k) * 1e-4;
        let a = if t < 0.1 {
            -(std::f64::consts::PI * t / 0.1).sin() * 15.0 * std::f64::consts::PI / 0.2
        } else {
            0.0
        };
        writeln!(rows, "{t},{}", a / 9.80665).unwrap();
    }
    std::fs::write(&bare, rows).unwrap();
    let guessed = dir.path().join("guessed.csv");
    sim()
        .args(["scale", s(&bare), "--mass-ratio", "2", "-o", s(&guessed)])
        .assert()
        .success()
        .stderr(predicate::str::contains("largest velocity change"))
        .stderr(predicate::str::contains("# v0_source: guess"));
    assert!(
        std::fs::read_to_string(&guessed)
            .unwrap()
            .contains("\n# v0_source: guess\n")
    );
    let e = &json(&["evaluate", s(&guessed)])[0];
    assert_eq!(e["v0_source"], "file_guess", "{e}");
    let text = sim().args(["evaluate", s(&guessed)]).assert().success();
    let out = String::from_utf8_lossy(&text.get_output().stdout).to_string();
    assert!(
        !out.contains("mph), from the file\n") && out.contains("which says it was guessed"),
        "{out}"
    );
    // A file scaled from a measured v0 stays measured.
    assert_eq!(json(&["evaluate", s(&heavy)])[0]["v0_source"], "file");
    sim()
        .args(["scale", s(&sine), "--mass-ratio=-1", "-o", s(&heavy)])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "--mass-ratio: -1 is outside 1e-6 to 1e6",
        ));
}

#[test]
fn v2v_vehicle_from_a_recorded_barrier_test_gives_the_method_md_check_values() {
    // Vehicle 1's barrier test as a file (35 mph, C 600 mm, tm 75 ms);
    // vehicle 2 by its figures: docs/method.md section 7's V2V check, e 0.4569,
    // separation 146.0 ms, dv 21.66 / 14.77 m/s, RTTF 6.65 / 13.96 ms.
    let dir = tempfile::tempdir().unwrap();
    let test1 = synth(
        dir.path(),
        "barrier1.csv",
        &[
            "kelvin", "--v0", "35mph", "--crush", "600mm", "--tm", "75ms",
        ],
    );
    let plots = dir.path().join("plots");
    let r = &json(&[
        "v2v",
        "--mass1",
        "1500kg",
        "--mass2",
        "2200kg",
        "--closing-speed",
        "90km/h",
        "--vehicle1-from",
        s(&test1),
        "--crush2",
        "550mm",
        "--tm2",
        "70ms",
        "--test-speed2",
        "35mph",
        "--plot",
        s(&plots),
    ])[0];
    // The file's C and tm are the sampled record's (to 0.1 mm, 0.01 ms):
    // the check values hold to their printed digits.
    assert!((f(&r["restitution"]) - 0.4569).abs() < 2e-4, "{r}");
    assert!((f(&r["t_separation_s"]) - 0.1460).abs() < 1e-4, "{r}");
    let v = &r["vehicles"];
    for (i, (dv, rttf)) in [(21.66, 6.65e-3), (14.77, 13.96e-3)]
        .into_iter()
        .enumerate()
    {
        assert!((f(&v[i]["delta_v_mps"]) - dv).abs() < 0.01, "{}", v[i]);
        assert!(
            (f(&v[i]["clearances"][0]["rttf_s"]) - rttf).abs() < 0.02e-3,
            "{}",
            v[i]
        );
    }
    let svg = std::fs::read_to_string(plots.join("v2v.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("vehicle 2"));
    sim()
        .args([
            "v2v",
            "--mass1",
            "1500kg",
            "--mass2",
            "2200kg",
            "--closing-speed",
            "90km/h",
        ])
        .args(["--vehicle1-from", s(&dir.path().join("absent.csv"))])
        .args(["--damping2", "0.2", "--frequency2", "3Hz"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--vehicle1-from"));
}

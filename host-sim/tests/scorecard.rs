//! `rttf-sim score`, `matrix` and `calibrate` end to end: verdicts held
//! against hand-computed values on closed-form pulses, the class rules,
//! and the errors of a malformed matrix (each names the row and column).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use predicates::prelude::*;
use rttf_core::models::{Esw, PulseModel, SpringMass};
use rttf_core::units::{G0, INCH, MPH};
use serde_json::Value;

mod common;
use common::sim;

const CAMRY: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/data/recorded/nhtsa-10146-camry-2018-ncap/v10146.EV5"
);

/// Writes a canonical CSV of `model` sampled at 10 kHz for 200 ms.
fn write_model(dir: &Path, name: &str, model: &dyn PulseModel) -> PathBuf {
    let mut s = format!("# v0_mps: {}\ntime_s,accel_g\n", model.impact_speed());
    for i in 0..2000 {
        let t = i as f64 * 1e-4;
        let _ = writeln!(s, "{t:.4},{}", -model.sampled_decel(t) / G0);
    }
    let path = dir.join(name);
    std::fs::write(&path, s).unwrap();
    path
}

/// Writes the standard matrix (`rttf-sim matrix -o DIR`) into `dir`.
fn standard_matrix(dir: &Path) {
    sim().args(["matrix", "-o"]).arg(dir).assert().success();
}

fn lines(out: &[u8]) -> Vec<Value> {
    String::from_utf8(out.to_vec())
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

struct Case {
    dir: tempfile::TempDir,
    /// Hand RTTFs, s: severe ESW (negative), 14 mph sine, mild ESW.
    rttf: [f64; 3],
}

/// Three closed-form pulses:
/// * `severe.csv`: ESW, v0 15 m/s, c 0.1913 m (A = 588 m/s^2 = 60 g):
///   t(127 mm) = sqrt(2 0.127 / A) = 20.78 ms, RTTF -9.22 ms;
/// * `sine14.csv`: the 14 mph spring-mass with c = 10 in: RTTF 30.77 ms;
/// * `mild.csv`: ESW 20 g (v0 8 m/s): t = 35.99 ms, RTTF 5.99 ms.
fn case() -> Case {
    let dir = tempfile::tempdir().unwrap();
    let severe = Esw::new(15.0, 15.0 * 15.0 / (2.0 * 60.0 * G0)).unwrap();
    let sine = SpringMass::new(14.0 * MPH, 10.0 * INCH).unwrap();
    let mild = Esw::new(8.0, 64.0 / (2.0 * 20.0 * G0)).unwrap();
    write_model(dir.path(), "severe.csv", &severe);
    write_model(dir.path(), "sine14.csv", &sine);
    write_model(dir.path(), "mild.csv", &mild);
    let r = |m: &dyn PulseModel| m.required_time_to_fire(0.127, 0.030).unwrap();
    let rttf = [r(&severe), r(&sine), r(&mild)];
    assert!((rttf[0] + 9.22e-3).abs() < 0.01e-3, "{}", rttf[0]);
    assert!((rttf[1] - 30.77e-3).abs() < 0.01e-3);
    assert!((rttf[2] - 5.99e-3).abs() < 0.01e-3);
    Case { dir, rttf }
}

fn score_json(matrix: &Path, extra: &[&str]) -> (Vec<Value>, i32) {
    let out = sim()
        .arg("score")
        .arg(matrix)
        .args(extra)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (lines(&out.stdout), out.status.code().unwrap())
}

#[test]
fn fire_column_verdicts_match_hand_computed_values() {
    let c = case();
    // First the RTTF the core reports for the sine, to fire exactly at it.
    let m = c.dir.path().join("matrix.csv");
    std::fs::write(
        &m,
        "file,mode,impact_speed_mps,class,fire_s\nsine14.csv,barrier,6.25856,must,\n",
    )
    .unwrap();
    let (v, _) = score_json(&m, &[]);
    let core_rttf = f(&v[0]["rttf_s"]);
    assert!((core_rttf - c.rttf[1]).abs() < 0.01e-3);
    std::fs::write(
        &m,
        format!(
            "file,mode,impact_speed_mps,class,fire_s\n\
             severe.csv,barrier,15,must,0\n\
             sine14.csv,barrier,6.25856,must,{core_rttf}\n\
             sine14.csv,barrier,6.25856,must,0.025\n\
             sine14.csv,barrier,6.25856,must,\n\
             mild.csv,barrier,8,no,0.05\n\
             mild.csv,barrier,8,may,0.010\n\
             mild.csv,barrier,8,may,0.004\n\
             mild.csv,barrier,8,no,\n"
        ),
    )
    .unwrap();
    let (v, code) = score_json(&m, &[]);
    assert_eq!(code, 1, "a late, a missed and a false fire fail");
    assert_eq!(v.len(), 9);
    let expect = [
        ("late", Some(c.rttf[0])), // RTTF < 0: a fire at 0 is late
        ("on-time", Some(0.0)),    // exactly at the RTTF
        ("on-time", Some(c.rttf[1] - 0.025)),
        ("missed", None),
        ("false-fire", Some(c.rttf[2] - 0.05)),
        ("late-fire", Some(c.rttf[2] - 0.010)), // may-fire, 4.01 ms late
        ("ok", Some(c.rttf[2] - 0.004)),
        ("ok", None),
    ];
    for (e, (verdict, margin)) in v.iter().zip(expect) {
        assert_eq!(e["verdict"], verdict, "{e}");
        match margin {
            Some(m) => assert!((f(&e["margin_s"]) - m).abs() < 0.01e-3, "{e}"),
            None => assert!(e["margin_s"].is_null(), "{e}"),
        }
        for key in [
            "file",
            "class",
            "mode",
            "impact_speed_mps",
            "rttf_s",
            "fire_s",
        ] {
            assert!(e.get(key).is_some(), "{key} in {e}");
        }
    }
    let s = &v[8]["summary"];
    let n = |k: &str| s[k].as_u64().unwrap();
    assert_eq!(
        [n("must_fire"), n("on_time"), n("late"), n("missed")],
        [4, 2, 1, 1]
    );
    assert_eq!([n("no_fire"), n("false_fire")], [2, 1]);
    assert_eq!([n("may_fire"), n("late_fire")], [2, 1]);
    assert!((f(&s["worst_margin_s"]["must"]) - c.rttf[0]).abs() < 0.01e-3);
    assert!((f(&s["worst_margin_s"]["may"]) - (c.rttf[2] - 0.010)).abs() < 0.01e-3);
    assert_eq!(s["lateness_bands"]["over-5ms"], 1);
    assert_eq!(s["lateness_bands"]["0-2ms"], 0);
    // Without the failures it passes.
    std::fs::write(
        &m,
        "file,mode,impact_speed_mps,class,fire_s\nmild.csv,barrier,8,no,\nsine14.csv,barrier,6.25856,must,0.02\n",
    )
    .unwrap();
    assert_eq!(score_json(&m, &[]).1, 0);
    // The text table names every event and the totals.
    sim()
        .arg("score")
        .arg(&m)
        .assert()
        .success()
        .stdout(predicate::str::contains("sine14.csv"))
        .stdout(predicate::str::contains(
            "must-fire 1: 1 on time, 0 late, 0 missed",
        ));
}

#[test]
fn a_built_in_algorithm_fires_on_the_core_s_conditioned_samples() {
    let c = case();
    let m = c.dir.path().join("matrix.csv");
    std::fs::write(
        &m,
        "file,mode,impact_speed_mps,class\nmild.csv,barrier,8,must\n",
    )
    .unwrap();
    // window 10 ms, 1 m/s on 20 g held from time zero: dv = A t reaches
    // 1.0 m/s at 5.099 ms, step 51 (core/src/sensing/mod.rs).
    let (v, code) = score_json(&m, &["--algorithm", "window:window=10ms,threshold=1m/s"]);
    assert!((f(&v[0]["fire_s"]) - 0.0051).abs() < 1e-9, "{}", v[0]);
    assert!((f(&v[0]["margin_s"]) - (c.rttf[2] - 0.0051)).abs() < 0.01e-3);
    assert_eq!(v[0]["verdict"], "on-time");
    assert_eq!(code, 0);
    // Under perturbations: a lower gain fires later; the worst case is named.
    let (v, _) = score_json(
        &m,
        &[
            "--algorithm",
            "window:window=10ms,threshold=1m/s",
            "--perturb",
            "gain=0.8..1.2",
        ],
    );
    assert_eq!(v[0]["runs"], 3);
    // 0.8 A t = 1 m/s at 6.37 ms: step 64.
    assert!((f(&v[0]["fire_s"]) - 0.0064).abs() < 1e-9, "{}", v[0]);
    assert_eq!(v[0]["worst_case"], "gain=0.8");
    assert!((f(&v[0]["nominal_fire_s"]) - 0.0051).abs() < 1e-9);
}

#[test]
fn classes_come_from_the_rules_when_the_row_has_none() {
    let c = case();
    let m = c.dir.path().join("matrix.csv");
    // 8 mph exactly (3.57632 m/s) is no-fire, 10 mph may, 14 mph must;
    // the row's own class wins over the rules.
    std::fs::write(
        &m,
        "file,mode,impact_speed_mps,class,fire_s\n\
         mild.csv,barrier,3.57632,,\n\
         mild.csv,barrier,4.4704,,\n\
         mild.csv,barrier,6.25856,,0.001\n\
         mild.csv,barrier,20,no,\n",
    )
    .unwrap();
    let (v, _) = score_json(
        &m,
        &["--no-fire-below", "8mph", "--must-fire-above", "14mph"],
    );
    let classes: Vec<_> = v[..4]
        .iter()
        .map(|e| (e["class"].clone(), e["class_source"].clone()))
        .collect();
    assert_eq!(
        classes,
        [
            ("no".into(), "rule".into()),
            ("may".into(), "rule".into()),
            ("must".into(), "rule".into()),
            ("no".into(), "matrix".into())
        ]
    );
    // A row no rule covers is an error naming it.
    sim()
        .arg("score")
        .arg(&m)
        .args(["--no-fire-below", "8mph"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "matrix.csv:3: column class: no class, and no rule covers 4.470 m/s (10.0 mph)",
        ));
    sim()
        .arg("score")
        .arg(&m)
        .args(["--no-fire-below", "14mph", "--must-fire-above", "8mph"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("must be below --must-fire-above"));
}

#[test]
fn a_malformed_matrix_is_an_error_naming_the_row_and_the_column() {
    let c = case();
    let m = c.dir.path().join("matrix.csv");
    for (body, what) in [
        (
            "mild.csv,barrier,8,must,\nnone.csv,barrier,8,must,\n",
            ":3: column file: none.csv: no such file",
        ),
        (
            "mild.csv,barrier,8,maybe,\n",
            ":2: column class: \"maybe\" is not must, no or may",
        ),
        (
            "mild.csv,barrier,8,must,\nmild.csv,barrier,8,must,12ms\n",
            ":3: column fire_s: \"12ms\" is not a time in s",
        ),
        (
            "mild.csv,barrier,eight,must,\n",
            ":2: column impact_speed_mps: \"eight\" is not a speed",
        ),
    ] {
        std::fs::write(
            &m,
            format!("file,mode,impact_speed_mps,class,fire_s\n{body}"),
        )
        .unwrap();
        sim()
            .arg("score")
            .arg(&m)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(format!("matrix.csv{what}")));
    }
}

#[test]
fn without_a_fire_source_the_error_names_the_three() {
    let c = case();
    let m = c.dir.path().join("matrix.csv");
    std::fs::write(
        &m,
        "file,mode,impact_speed_mps,class\nmild.csv,barrier,8,must\n",
    )
    .unwrap();
    sim()
        .arg("score")
        .arg(&m)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no fire_s column"))
        .stderr(predicate::str::contains("--algorithm"))
        .stderr(predicate::str::contains("--algorithm-lib"))
        .stderr(predicate::str::contains("--qemu"));
    // A recorded fire time cannot be perturbed.
    std::fs::write(
        &m,
        "file,mode,impact_speed_mps,class,fire_s\nmild.csv,barrier,8,must,0.001\n",
    )
    .unwrap();
    sim()
        .arg("score")
        .arg(&m)
        .args(["--perturb", "gain=0.9..1.1"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--perturb needs a fire algorithm"));
}

#[test]
fn the_standard_matrix_scores_and_calibrates() {
    let dir = tempfile::tempdir().unwrap();
    standard_matrix(dir.path());
    let m = dir.path().join("matrix.csv");
    let text = std::fs::read_to_string(&m).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("events/")).count(),
        20
    );
    let out = sim()
        .arg("calibrate")
        .arg(&m)
        .args(["--algorithm", "predicted", "--format", "json"])
        .output()
        .unwrap();
    let v = lines(&out.stdout);
    let spec = v[0]["calibration"]["algorithm"]
        .as_str()
        .unwrap()
        .to_string();
    let s = &v.last().unwrap()["summary"];
    assert_eq!(s["false_fire"], 0, "{s}");
    // The printed parameters give the same scorecard back.
    let (again, _) = score_json(&m, &["--algorithm", &spec]);
    assert_eq!(&again.last().unwrap()["summary"]["on_time"], &s["on_time"]);
    // The scatter plot.
    let plot = dir.path().join("plot");
    sim()
        .arg("score")
        .arg(&m)
        .args(["--algorithm", &spec, "--plot"])
        .arg(&plot)
        .assert()
        .code(predicate::in_iter([0, 1]));
    let svg = std::fs::read_to_string(plot.join("scorecard.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("fire = RTTF"));
}

/// docs/scorecard.md's claim: `combined` with its defaults (the perturbed
/// calibration with margin towards the no-fire events) meets both goals on
/// the default vehicle's standard matrix: nominal, 0 false fires and every
/// must-fire event on time; under a gain of 0.9 to 1.1 and 0.5 g of noise
/// (worst case per event), the same.
#[test]
fn combined_meets_the_goals_on_the_standard_matrix() {
    let dir = tempfile::tempdir().unwrap();
    standard_matrix(dir.path());
    let m = dir.path().join("matrix.csv");
    for extra in [
        &[][..],
        &["--perturb", "gain=0.9..1.1,noise=0.5g,seeds=3"][..],
    ] {
        let mut args = vec!["--algorithm", "combined"];
        args.extend_from_slice(extra);
        let (v, code) = score_json(&m, &args);
        let s = &v.last().unwrap()["summary"];
        assert_eq!(code, 0, "{extra:?}: {s}");
        assert_eq!(s["false_fire"], 0, "{extra:?}: {s}");
        assert_eq!(s["on_time"], 9, "{extra:?}: {s}");
    }
}

#[test]
fn the_default_vehicle_against_the_real_camry_test() {
    // Skips with a reason where the shared folder is absent (fails instead
    // under RTTF_REQUIRE_SHARED_DATA).
    if common::recorded("the_default_vehicle_against_the_real_camry_test").is_none() {
        return;
    }
    // The real test's RTTF, read in place.
    let out = sim()
        .args(["evaluate", CAMRY, "--format", "json"])
        .output()
        .unwrap();
    let real_rttf = f(&lines(&out.stdout)[0]["clearances"][0]["rttf_s"]);
    assert!((real_rttf - 0.01734).abs() < 0.01e-3, "{real_rttf}");
    // The default vehicle at the test's 57.09 km/h (15.858 m/s).
    let v = rttf_sim::scorecard::standard::Vehicle::camry_10146();
    let p = v.barrier(15.858);
    let dir = tempfile::tempdir().unwrap();
    let mut s = String::from("# v0_mps: 15.858\ntime_s,accel_g\n");
    for i in 0..3000 {
        let t = i as f64 * 1e-4;
        let _ = writeln!(s, "{t:.4},{}", -p.decel(t) / G0);
    }
    std::fs::write(dir.path().join("model.csv"), s).unwrap();
    let out = sim()
        .arg("evaluate")
        .arg(dir.path().join("model.csv"))
        .args(["--format", "json"])
        .output()
        .unwrap();
    let model_rttf = f(&lines(&out.stdout)[0]["clearances"][0]["rttf_s"]);
    // 18.41 ms: 1.07 ms later than the real test (the real pulse is
    // front-loaded against a sine of the same crush).
    assert!(
        (model_rttf - real_rttf - 1.07e-3).abs() < 0.05e-3,
        "{model_rttf} vs {real_rttf}"
    );

    // --from: the real pulse scaled by speed. At the test's own speed the
    // scale is 1 and the RTTF the real one; at 35 mph (0.9866 of it) the
    // linear structure's travel scales with speed, so the RTTF is later
    // (free flight's: the unbelted requirement).
    sim()
        .args(["matrix", "--requirement", "unbelted", "--from", CAMRY, "-o"])
        .arg(dir.path().join("from"))
        .assert()
        .success();
    let m = dir.path().join("from/matrix.csv");
    let out = sim()
        .arg("score")
        .arg(&m)
        .args(["--algorithm", "window", "--format", "json"])
        .output()
        .unwrap();
    let v = lines(&out.stdout);
    let b35 = v
        .iter()
        .find(|e| e["file"] == "events/barrier_35mph.csv")
        .unwrap();
    let r35 = f(&b35["rttf_s"]);
    assert!(r35 > real_rttf && r35 < real_rttf + 0.5e-3, "{r35}");
    let b8 = v
        .iter()
        .find(|e| e["file"] == "events/barrier_08mph.csv")
        .unwrap();
    // dv scales with speed: 18.37 m/s x 8 mph / 15.858 m/s.
    assert!(
        (f(&b8["delta_v_mps"]) - 18.369 * 8.0 * MPH / 15.858).abs() < 0.02,
        "{b8}"
    );
}

#[test]
fn a_c_plug_in_scores_the_matrix_as_the_same_built_in_algorithm_does() {
    // The C window plug-in (ffi/examples/plugin/window_plugin.c), loaded
    // with its parameters, against rttf-core's `window` with the same ones:
    // every event's fire time is the same, nominal and under perturbation.
    let dir = tempfile::tempdir().unwrap();
    let so = common::window_plugin(dir.path());
    sim()
        .args(["matrix", "-o"])
        .arg(dir.path().join("std"))
        .assert()
        .success();
    let m = dir.path().join("std/matrix.csv");
    let lib = format!("{}:0.008,2.0", so.display());
    for perturb in [None, Some("gain=0.9..1.1/3,noise=0.5g,seeds=2")] {
        let mut c = vec!["--algorithm-lib", lib.as_str()];
        let mut r = vec!["--algorithm", "window:window=8ms,threshold=2m/s"];
        if let Some(p) = perturb {
            c.extend(["--perturb", p]);
            r.extend(["--perturb", p]);
        }
        let (from_c, code_c) = score_json(&m, &c);
        let (from_rust, code_rust) = score_json(&m, &r);
        assert_eq!(code_c, code_rust);
        assert_eq!(from_c.len(), from_rust.len());
        // The standard matrix's field requirement: belted events among them.
        let belted = from_c
            .iter()
            .filter(|e| {
                e["occupant"]
                    .as_str()
                    .is_some_and(|o| o.starts_with("belted:"))
            })
            .count();
        assert_eq!(belted, 3);
        for (a, b) in from_c.iter().zip(&from_rust) {
            if a.get("summary").is_some() {
                assert_eq!(a["summary"]["on_time"], b["summary"]["on_time"]);
                continue;
            }
            assert_eq!(a["file"], b["file"]);
            assert_eq!(a["fire_s"], b["fire_s"], "{}", a["file"]);
            assert_eq!(a["verdict"], b["verdict"], "{}", a["file"]);
            // Judged against the event's own requirement, the same one.
            assert_eq!(a["rttf_s"], b["rttf_s"], "{}", a["file"]);
            assert_eq!(a["occupant"], b["occupant"], "{}", a["file"]);
        }
    }
    // A plug-in that is not there is a clear error.
    sim()
        .arg("score")
        .arg(&m)
        .args(["--algorithm-lib", "/nonexistent/libnothing.so"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("/nonexistent/libnothing.so"));
}

/// The scatter's axes run over what it draws: a misuse event's "RTTF"
/// (the standard matrix's hammer blow reaches 127 mm at 293 ms) no longer
/// crowds the must-fire points into a corner.
#[test]
fn scatter_axes_ignore_unfired_no_fire_events() {
    use rttf_sim::scorecard::{Class, FireSource, ScoreOptions, plot, run};
    let dir = tempfile::tempdir().unwrap();
    let m = dir.path().join("m");
    sim().arg("matrix").arg("-o").arg(&m).assert().success();
    let algorithm =
        rttf_sim::scorecard::parse_algorithm("window:window=20ms,threshold=1.67m/s").unwrap();
    let (scores, _) = run::score_matrix(
        &m.join("matrix.csv"),
        Some(FireSource::Builtin(Box::new(algorithm))),
        &ScoreOptions::default(),
    )
    .unwrap();
    let all_rttf = scores
        .iter()
        .filter_map(|e| e.rttf_s)
        .fold(0.0_f64, f64::max);
    assert!(all_rttf > 0.2, "{all_rttf}");
    // Every must-fire RTTF and every fire time inside the axes, which stop
    // short of 100 ms.
    let (lo, hi) = plot::axis_range_ms(&scores);
    assert_eq!(lo, -5.0);
    for e in &scores {
        if e.class == Class::Must {
            assert!(e.rttf_s.unwrap() * 1e3 < hi);
        }
        if let Some(f) = e.fire_s {
            assert!(f * 1e3 < hi);
        }
    }
    assert!(hi < 100.0, "{hi}");
}

/// Calibration replays each run's recorded sensing inputs; stepping the
/// core again for every setting (the reference) must choose the same
/// parameters and give the same scorecard, nominal and under a
/// perturbation that touches every stage of the sensor chain (rate, gain,
/// offset, noise, saturation, drops, wake-up). (`combined`, too slow for a
/// debug build, is held by `scripts/scorecard.sh --check`: the same
/// output as the stepping path wrote into docs/scorecard.txt.)
#[test]
fn recorded_calibration_chooses_what_stepping_the_core_chooses() {
    use rttf_sim::scorecard::calibrate::{calibrate, calibrate_stepping};
    use rttf_sim::scorecard::standard::{self, BarrierSource, Vehicle};
    use rttf_sim::scorecard::{ScoreOptions, parse_algorithm, perturb, read_matrix, run};
    let dir = tempfile::tempdir().unwrap();
    let events =
        standard::events(&Vehicle::camry_10146(), &BarrierSource::Model, 2000, 1e-4).unwrap();
    let path = standard::write(dir.path(), &events, 1e-4, "test").unwrap();
    let matrix = read_matrix(&path).unwrap();
    let chain = "rate=5kHz,gain=0.9,offset=0.2g,noise=0.5g,saturation=30g,drop=1%,wake=1ms";
    for perturbations in [vec![], vec![chain.to_string()]] {
        let options = ScoreOptions {
            perturbations: perturb::expand(&perturbations).unwrap(),
            ..ScoreOptions::default()
        };
        let loaded = run::load_events(&matrix, &options).unwrap();
        for name in ["dv-gate", "window", "immunity", "vt-boundary"] {
            let a = parse_algorithm(name).unwrap();
            let new = calibrate(&loaded, &a, &options);
            let old = calibrate_stepping(&loaded, &a, &options);
            assert_eq!(new.algorithm, old.algorithm, "{name} {perturbations:?}");
            assert_eq!(new.scores, old.scores, "{name} {perturbations:?}");
            assert_eq!((new.settings, new.runs), (old.settings, old.runs));
            // Not vacuous: the search found a threshold inside its range
            // and the scorecard has every event.
            assert_eq!(new.scores.len(), 20);
            assert!(new.scores.iter().any(|s| s.fire_s.is_some()), "{name}");
        }
    }
}

/// `combined`'s replay by a scan over each run's windowed column (what
/// calibration uses) gives the fire time of stepping the core with a
/// latched sensor, run by run, for settings across its grid, nominal and
/// under the whole sensor chain (gaps from drops included).
#[test]
fn combined_column_scan_fires_when_stepping_the_core_fires() {
    use rttf_sim::scorecard::sensed;
    use rttf_sim::scorecard::standard::{self, BarrierSource, Vehicle};
    use rttf_sim::scorecard::{ScoreOptions, parse_algorithm, perturb, read_matrix, run};
    let dir = tempfile::tempdir().unwrap();
    let events =
        standard::events(&Vehicle::camry_10146(), &BarrierSource::Model, 2000, 1e-4).unwrap();
    let path = standard::write(dir.path(), &events, 1e-4, "test").unwrap();
    let matrix = read_matrix(&path).unwrap();
    let chain = "rate=5kHz,gain=0.9..1.1,offset=0.2g,noise=0.5g,saturation=30g,drop=1%,wake=1ms";
    let options = ScoreOptions {
        perturbations: perturb::expand(&[chain.to_string()]).unwrap(),
        ..ScoreOptions::default()
    };
    let loaded = run::load_events(&matrix, &options).unwrap();
    let refs: Vec<&run::Event> = loaded.iter().collect();
    let settings: Vec<_> = [
        "combined",
        "combined:floor=0.62m/s,knee=24ms,start=17ms,window=1.5ms,severity=0.11m/s",
        "combined:floor=0.3m/s,knee=30ms,start=0ms,window=4ms,severity=0.08m/s",
        "combined:floor=1.2m/s,knee=36ms,start=10ms,window=3ms,severity=0.17m/s",
        "combined:floor=0.5m/s,knee=20ms,start=5ms,window=12ms,severity=0m/s",
    ]
    .iter()
    .map(|s| parse_algorithm(s).unwrap())
    .collect();
    let mut recorded = sensed::record(&refs, &options.perturbations);
    sensed::prepare(&mut recorded, &settings);
    let runs: Vec<&[sensed::SensedRun]> = recorded.iter().map(Vec::as_slice).collect();
    let mut fired = 0;
    for a in &settings {
        let scanned = sensed::fire_times(&runs, a);
        let stepped = run::fire_times(&refs, a, &options.perturbations);
        assert_eq!(scanned, stepped, "{}", rttf_sim::scorecard::spec_text(a));
        fired += scanned.iter().flatten().filter(|f| f.is_some()).count();
    }
    // Not vacuous: most runs fire, some do not.
    let total = settings.len() * loaded.len() * options.perturbations.len();
    assert!(fired > total / 3 && fired < total, "{fired} of {total}");
}

/// `calibrate`'s progress bar is drawn only on a terminal: piped, stderr
/// holds no bar and stdout is the report alone.
#[test]
fn calibrate_shows_no_progress_bar_when_not_on_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    standard_matrix(dir.path());
    let out = sim()
        .arg("calibrate")
        .arg(dir.path().join("matrix.csv"))
        .args(["--algorithm", "window", "--format", "json"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("settings"), "{stderr}");
    let v = lines(&out.stdout);
    assert_eq!(v[0]["calibration"]["settings"], 13);
}

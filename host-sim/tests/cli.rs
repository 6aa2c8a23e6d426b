//! End-to-end tests of the `rttf-sim` binary: every printed number is held
//! against an independent value (docs/method.md's worked cases, the closed
//! forms, hand formulas).

use std::path::{Path, PathBuf};

use predicates::prelude::*;
use rttf_core::models::{ModelKind, PulseModel, SpringMass};
use rttf_core::units::{G0, INCH, MPH};
use serde_json::Value;

mod common;
use common::{json, repo, sim};

fn example(name: &str) -> PathBuf {
    repo().join("examples/pulses").join(name)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn worked_case_14_mph_barrier_comes_out_of_evaluate() {
    let file = example("barrier_14mph_c10in_sine.csv");
    let e = &json(&[
        "evaluate",
        file.to_str().unwrap(),
        "--clearance",
        "5in",
        "--clearance",
        "6in",
    ])[0];
    // docs/method.md: 60.8 ms / RTTF 30.8 ms at 5 in, 64.9 ms / 34.9 ms at 6 in.
    let c = e["clearances"].as_array().unwrap();
    for (i, (t, rttf)) in [(60.8e-3, 30.8e-3), (64.9e-3, 34.9e-3)]
        .into_iter()
        .enumerate()
    {
        assert!((f(&c[i]["t_clearance_s"]) - t).abs() < 0.1e-3, "{}", c[i]);
        assert!((f(&c[i]["rttf_s"]) - rttf).abs() < 0.1e-3, "{}", c[i]);
    }
    // ... and to 0.01 ms against the spring-mass closed form itself.
    let model = SpringMass::new(14.0 * MPH, 10.0 * INCH).unwrap();
    for (i, inches) in [5.0, 6.0].into_iter().enumerate() {
        let t = model.time_to_travel(inches * INCH).unwrap();
        assert!((f(&c[i]["t_clearance_s"]) - t).abs() < 1e-5);
        assert!((f(&c[i]["closed_form"]["sine"]["t_clearance_s"]) - t).abs() < 1e-5);
    }
    // Pulse summary: c = 10 in at tm = pi/(2w), tc = c/v0 = 40.6 ms.
    assert!((f(&e["dynamic_crush_m"]) - 0.254).abs() < 1e-4);
    assert!((f(&e["t_centroid_s"]) - 0.254 / (14.0 * MPH)).abs() < 1e-5);
    assert!((f(&e["t_dynamic_crush_s"]) - model.t_dynamic_crush().unwrap()).abs() < 1e-4);
    assert_eq!(e["samples"], 1776);
    assert_eq!(f(&e["sample_rate_hz"]), 10_000.0);
    assert_eq!(f(&e["inflation_s"]), 0.030);
    assert!((f(&e["v0_mps"]) - 14.0 * MPH).abs() < 1e-9);
    // Rebound: the total velocity change is 2 v0.
    assert!((f(&e["delta_v_mps"]) - 2.0 * 14.0 * MPH).abs() < 1e-3);

    // The peers' summary figures, against the spring-mass closed form:
    // the sine is elastic (e = 1, rebound at v0), its peak v0 w = v0^2/c
    // at tm, its mean deceleration v0/tm = 2 v0 w / pi.
    let (v0, w) = (14.0 * MPH, 14.0 * MPH / (10.0 * INCH));
    assert!((f(&e["restitution"]) - 1.0).abs() < 1e-3);
    assert!((f(&e["rebound_velocity_mps"]) - v0).abs() < 1e-3);
    assert!((f(&e["peak_decel_mps2"]) / (v0 * w) - 1.0).abs() < 1e-6);
    assert!((f(&e["t_peak_decel_s"]) - model.t_dynamic_crush().unwrap()).abs() <= 1e-4);
    assert!((f(&e["mean_decel_mps2"]) / (2.0 * v0 * w / std::f64::consts::PI) - 1.0).abs() < 1e-4);
    assert!(e["static_crush_m"].is_null());
    // Contact: V* = dv(t_delta) = v0 (1 - cos p) with p = w t_delta, and
    // delta/c = 0.5 and 0.6 (the 6 in bag is reached after tm: V* > v0).
    for (i, ratio) in [(0, 0.5), (1, 0.6)] {
        let p = w * model.time_to_travel(ratio * 10.0 * INCH).unwrap();
        let v_star = v0 * (1.0 - p.cos());
        assert!(
            (f(&c[i]["v_contact_mps"]) - v_star).abs() < 1e-4,
            "{}",
            c[i]
        );
        assert!((f(&c[i]["v_contact_ratio"]) - v_star / v0).abs() < 1e-4);
        assert!((f(&c[i]["clearance_crush_ratio"]) - ratio).abs() < 1e-3);
    }
    assert!(f(&c[1]["v_contact_ratio"]) > 1.0);
    // Clearances are reported as asked, not as their f32.
    assert_eq!(f(&c[0]["clearance_m"]), 5.0 * INCH);
    assert!(e["channel_description"].is_null() && e["channel_place"].is_null());
}

#[test]
fn esw_contact_velocity_holds_the_ridedown_identity() {
    // docs/method.md section 5: for an ESW, V*/v0 = t*/tm = sqrt(delta/c).
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("esw.csv");
    sim()
        .args([
            "synth",
            "esw",
            "--delta-v",
            "30mph",
            "--crush",
            "24in",
            "-o",
        ])
        .arg(&file)
        .assert()
        .success();
    let e = &json(&[
        "evaluate",
        file.to_str().unwrap(),
        "--clearance",
        "127mm",
        "--clearance",
        "300mm",
    ])[0];
    for c in e["clearances"].as_array().unwrap() {
        let ratio = f(&c["clearance_crush_ratio"]);
        assert!((ratio - f(&c["clearance_m"]) / (24.0 * INCH)).abs() < 1e-4);
        assert!(
            (f(&c["v_contact_ratio"]) - ratio.sqrt()).abs() < 1e-3,
            "{c}"
        );
    }
    // The square wave's level is its mean deceleration, and it is its peak.
    let a = (30.0 * MPH).powi(2) / (2.0 * 24.0 * INCH);
    assert!((f(&e["mean_decel_mps2"]) / a - 1.0).abs() < 1e-3);
    assert!((f(&e["peak_decel_mps2"]) / a - 1.0).abs() < 1e-6);
    // No rebound, but for the first-order hold of the end step off the
    // sample grid: at most A h / (2 v0) = 5.5e-4.
    assert!(
        f(&e["restitution"]) <= a * 1e-4 / (2.0 * 30.0 * MPH),
        "{}",
        e["restitution"]
    );
}

#[test]
fn truck_35_mph_summary_holds_the_chapter_identity() {
    let e = &json(&[
        "evaluate",
        example("truck_35mph_c23in_tm75ms_tesw.csv")
            .to_str()
            .unwrap(),
    ])[0];
    let v0 = 35.0 * MPH;
    let c = f(&e["dynamic_crush_m"]);
    let tm = f(&e["t_dynamic_crush_s"]);
    assert!((c - 23.0 * INCH).abs() < 0.5e-3, "c = {c}");
    assert!((tm - 0.075).abs() < 0.1e-3, "tm = {tm}");
    // tc = 23 in / (35 * 17.6 in/s) = 37.3 ms, tc/tm = 0.50.
    assert!((f(&e["t_centroid_s"]) - 23.0 / (35.0 * 17.6)).abs() < 0.1e-3);
    assert!((f(&e["centroid_ratio"]) - 0.50).abs() < 0.005);
    // s(tm) + c = v0 tm = 46 in: the occupant travel at tm is v0 tm - c.
    let s_tm = v0 * tm - c;
    assert!((s_tm + c - 46.2 * INCH).abs() < 0.2 * INCH);
}

#[test]
fn every_input_format_gives_the_same_result_for_the_same_pulse() {
    let csv = &json(&[
        "evaluate",
        example("barrier_14mph_c10in_sine.csv").to_str().unwrap(),
    ])[0];
    let mme = &json(&[
        "evaluate",
        example("isomme/BARRIER14/BARRIER14.mme").to_str().unwrap(),
    ])[0];
    let ev5 = &json(&[
        "evaluate",
        example("ev5/BARRIER14/BARRIER14.EV5").to_str().unwrap(),
    ])[0];
    for other in [mme, ev5] {
        assert_eq!(
            other["clearances"][0]["t_clearance_s"],
            csv["clearances"][0]["t_clearance_s"]
        );
        assert_eq!(
            other["clearances"][0]["rttf_known_step"],
            csv["clearances"][0]["rttf_known_step"]
        );
        assert!(
            (f(&other["v0_mps"]) - f(&csv["v0_mps"])).abs() < 1e-6,
            "v0 from the file"
        );
        assert_eq!(other["v0_source"], "file");
    }
    // The ISO-MME copy has 10 ms of pre-trigger: kept, not integrated.
    assert_eq!(mme["samples"], 1876);
    assert!((f(&mme["t_first_s"]) + 0.010).abs() < 1e-12);
}

#[test]
fn check_passes_on_every_shipped_example_and_fails_on_a_wrong_model() {
    let files: Vec<PathBuf> = [
        "barrier_14mph_c10in_sine.csv",
        "truck_35mph_c23in_tm75ms_tesw.csv",
        "halfsine_48kmh_90ms_noise.csv",
        "isomme/BARRIER14/BARRIER14.mme",
    ]
    .iter()
    .map(|n| example(n))
    .collect();
    sim()
        .arg("check")
        .args(&files)
        .assert()
        .success()
        .stdout(predicate::str::contains("PASS"));
    // The same samples claiming another model: the check must fail (exit 1).
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(&files[0])
        .unwrap()
        .replace("# model: sine", "# model: haversine");
    let wrong = dir.path().join("wrong.csv");
    std::fs::write(&wrong, text).unwrap();
    sim()
        .args(["check", wrong.to_str().unwrap()])
        .assert()
        .code(1)
        .stdout(predicate::str::contains("FAIL"));
}

#[test]
fn synth_then_evaluate_matches_each_closed_form() {
    let dir = tempfile::tempdir().unwrap();
    for kind in ModelKind::ALL {
        let out = dir.path().join(format!("{kind}.csv"));
        sim()
            .args([
                "synth",
                kind.name(),
                "--delta-v",
                "50km/h",
                "--duration",
                "80ms",
                "-o",
            ])
            .arg(&out)
            .assert()
            .success();
        let e = &json(&[
            "evaluate",
            out.to_str().unwrap(),
            "--clearance",
            "127mm",
            "--clearance",
            "250mm",
        ])[0];
        let model =
            rttf_core::models::Model::from_delta_v_duration(kind, 50.0 / 3.6, 0.080).unwrap();
        for c in e["clearances"].as_array().unwrap() {
            let t = model.time_to_travel(f(&c["clearance_m"])).unwrap();
            let tol = if model.starts_with_step() {
                0.05e-3
            } else {
                0.01e-3
            };
            assert!(
                (f(&c["t_clearance_s"]) - t).abs() <= tol,
                "{kind}: {c} vs {t}"
            );
            assert!((f(&c["rttf_s"]) - (t - 0.030)).abs() <= tol);
        }
        sim()
            .args(["check", out.to_str().unwrap()])
            .assert()
            .success();
    }
}

#[test]
fn units_on_the_command_line_are_equivalent() {
    let file = example("barrier_14mph_c10in_sine.csv");
    let a = &json(&[
        "evaluate",
        file.to_str().unwrap(),
        "--clearance",
        "5in",
        "--inflation",
        "30ms",
    ])[0];
    let b = &json(&[
        "evaluate",
        file.to_str().unwrap(),
        "--clearance",
        "127mm",
        "--inflation",
        "0.03s",
    ])[0];
    assert_eq!(a["clearances"], b["clearances"]);
    let c = &json(&["evaluate", file.to_str().unwrap(), "--v0", "22.530816km/h"])[0];
    assert!((f(&c["v0_mps"]) - 14.0 * MPH).abs() < 1e-9);
    assert_eq!(c["v0_source"], "option");
    sim()
        .args(["evaluate", file.to_str().unwrap(), "--clearance", "127"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("is not a length"));
}

#[test]
fn fire_at_gives_the_margin_rttf_minus_fire_time() {
    let file = example("barrier_14mph_c10in_sine.csv");
    let e = &json(&["evaluate", file.to_str().unwrap(), "--fire-at", "20ms"])[0];
    let c = &e["clearances"][0];
    assert!((f(&c["margin_s"]) - (f(&c["rttf_s"]) - 0.020)).abs() < 1e-6);
    let late = &json(&["evaluate", file.to_str().unwrap(), "--fire-at", "40ms"])[0];
    assert!(
        f(&late["clearances"][0]["margin_s"]) < 0.0,
        "a fire after the RTTF is late"
    );
}

#[test]
fn values_that_do_not_exist_are_null() {
    // 127 mm is never reached in a 2 m/s bump, and with no impact speed the
    // largest velocity change stands in for v0 (with a warning).
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bump.csv");
    sim()
        .args([
            "synth",
            "halfsine",
            "--delta-v",
            "0.5m/s",
            "--duration",
            "40ms",
            "--post",
            "10ms",
            "-o",
        ])
        .arg(&out)
        .assert()
        .success();
    let e = &json(&["evaluate", out.to_str().unwrap()])[0];
    let c = &e["clearances"][0];
    assert!(c["t_clearance_s"].is_null() && c["rttf_s"].is_null(), "{c}");
    assert!(c["fire_required_s"].is_null());
    assert!(
        c["closed_form"]["esw"]["t_clearance_s"].is_null()
            || c["closed_form"]["esw"]["t_clearance_s"].is_number()
    );
}

#[test]
fn ridedown_matches_the_hand_formulas() {
    let out = sim()
        .args([
            "ridedown",
            "--delta-v",
            "35mph",
            "--duration",
            "80ms",
            "--slack",
            "100mm",
            "--frequency",
            "8Hz",
            "--format",
            "json",
        ])
        .assert()
        .success();
    let r: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let v0 = 35.0 * MPH;
    let a = v0 / 0.080;
    let c = v0 * 0.080 / 2.0;
    let t_star = (2.0 * 0.1 / a).sqrt();
    let v_star = a * t_star;
    let w = 2.0 * std::f64::consts::PI * 8.0;
    assert!((f(&r["t_contact_s"]) - t_star).abs() < 1e-9);
    assert!((f(&r["v_contact_mps"]) - v_star).abs() < 1e-9);
    assert!((f(&r["contact_ratio"]) - (0.1 / c).sqrt()).abs() < 1e-9);
    // Peak while the vehicle still decelerates: A + sqrt(A^2 + (V* w)^2) at
    // w tau = pi - atan(V* w / A).
    let peak = a + (a * a + (v_star * w).powi(2)).sqrt();
    let t_peak = t_star + (std::f64::consts::PI - (v_star * w / a).atan()) / w;
    if t_peak < 0.080 {
        assert!((f(&r["a_peak_mps2"]) - peak).abs() < 1e-6 * peak);
        assert!((f(&r["t_peak_s"]) - t_peak).abs() < 1e-6);
    }
    let eta = f(&r["ridedown_efficiency"]);
    assert!(eta > 0.0 && eta < 1.0, "{eta}");
    for key in [
        "t_contact_s",
        "v_contact_mps",
        "contact_ratio",
        "t_peak_s",
        "a_peak_mps2",
        "ridedown_efficiency",
    ] {
        assert!(r[key].is_number(), "{key}");
    }
    let _ = G0;
}

#[test]
fn batch_lists_every_file_and_fails_when_one_fails() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "barrier_14mph_c10in_sine.csv",
        "truck_35mph_c23in_tm75ms_tesw.csv",
    ] {
        std::fs::copy(example(name), dir.path().join(name)).unwrap();
    }
    std::fs::write(
        dir.path().join("broken.csv"),
        "time_s,accel_g\n0,1\n0.0001,abc\n",
    )
    .unwrap();
    std::fs::write(dir.path().join("notes.txt"), "not a pulse").unwrap();
    let outdir = tempfile::tempdir().unwrap();
    let summary = outdir.path().join("summary.csv");
    sim()
        .args([
            "batch",
            dir.path().to_str().unwrap(),
            "--jobs",
            "2",
            "--out",
        ])
        .arg(&summary)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("2 evaluated, 1 failed"))
        .stderr(predicate::str::contains("notes.txt"));
    let text = std::fs::read_to_string(&summary).unwrap();
    assert_eq!(
        text.lines().count(),
        4,
        "header + 2 results + 1 failure:\n{text}"
    );
    assert!(
        text.contains("broken.csv") && text.contains("is not a number"),
        "{text}"
    );
    // JSON summary: the same three entries.
    let json_out = outdir.path().join("summary.json");
    sim()
        .args(["batch", dir.path().to_str().unwrap(), "--out"])
        .arg(&json_out)
        .assert()
        .code(1);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json_out).unwrap()).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 3);
}

#[test]
fn plot_writes_an_svg_with_the_three_views() {
    let dir = tempfile::tempdir().unwrap();
    sim()
        .args([
            "evaluate",
            example("barrier_14mph_c10in_sine.csv").to_str().unwrap(),
            "--plot",
        ])
        .arg(dir.path())
        .assert()
        .success();
    // Named by the whole file name and the channel (files that share a stem
    // each get their own).
    let svg = std::fs::read_to_string(dir.path().join("barrier_14mph_c10in_sine_csv_accel_g.svg"))
        .unwrap();
    for text in [
        "<svg",
        "Vehicle x acceleration",
        "Velocity change",
        "occupant travel",
        "RTTF 30.8 ms",
        "127.0 mm",
    ] {
        assert!(svg.contains(text), "missing {text:?}");
    }
}

/// The bad-input table: each case, its exit status and what the message names.
#[test]
fn bad_inputs_give_clear_errors_and_no_output() {
    let fx = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let dir = tempfile::tempdir().unwrap();
    let binary = dir.path().join("binary.csv");
    std::fs::write(&binary, [0u8, 159, 146, 150, 0, 1, 2]).unwrap();
    // A truncated ISO-MME channel file, and a .chn naming a missing file.
    let copy = |name: &str| {
        let to = dir.path().join(name);
        copy_dir(&fx.join("isomme/T001"), &to);
        to
    };
    let truncated = copy("trunc");
    let ch = truncated.join("Channel/T001.001");
    let text = std::fs::read_to_string(&ch).unwrap();
    let keep = text.lines().count() - 5;
    std::fs::write(&ch, text.lines().take(keep).collect::<Vec<_>>().join("\n")).unwrap();
    let missing = copy("missing");
    std::fs::remove_file(missing.join("Channel/T001.001")).unwrap();
    let ev5 = dir.path().join("ev5");
    copy_dir(&fx.join("ev5/01234"), &ev5);
    std::fs::remove_file(ev5.join("01234.001")).unwrap();

    let bad = fx.join("csv/bad");
    let cases: Vec<(PathBuf, Vec<&str>, &str)> = vec![
        (bad.join("empty.csv"), vec![], "empty"),
        (bad.join("header_only.csv"), vec![], "no sample"),
        (bad.join("unknown_unit.csv"), vec![], "unit"),
        (bad.join("text_in_number.csv"), vec![], "not a number"),
        (bad.join("nan.csv"), vec![], "NaN"),
        (bad.join("nonmonotonic.csv"), vec![], "time"),
        (bad.join("duplicate.csv"), vec![], "time"),
        (truncated.join("T001.mme"), vec![], "T001.001"),
        (missing.join("T001.mme"), vec![], "T001.001"),
        (ev5.join("01234.EV5"), vec![], "01234.001"),
        (binary.clone(), vec![], "binary"),
        (
            fx.join("isomme/T001/T001.mme"),
            vec!["--channel", "99XXXX??????????"],
            "99XXXX",
        ),
    ];
    for (file, extra, says) in cases {
        let out = sim()
            .arg("evaluate")
            .arg(&file)
            .args(&extra)
            .assert()
            .code(2);
        let o = out.get_output();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(
            o.stdout.is_empty(),
            "{}: partial output {:?}",
            file.display(),
            String::from_utf8_lossy(&o.stdout)
        );
        let name = file.file_name().unwrap().to_str().unwrap();
        assert!(
            stderr.contains(name) || stderr.contains(says),
            "{}: {stderr}",
            file.display()
        );
        assert!(
            stderr.to_lowercase().contains(&says.to_lowercase()),
            "{}: expected {says:?} in {stderr}",
            file.display()
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let p = entry.unwrap().path();
        let dest = to.join(p.file_name().unwrap());
        if p.is_dir() {
            copy_dir(&p, &dest);
        } else {
            std::fs::copy(&p, &dest).unwrap();
        }
    }
}

#[test]
fn the_recorded_iihs_pulse_evaluates_when_it_is_present() {
    let Some(dir) = common::recorded("the_recorded_iihs_pulse_evaluates_when_it_is_present") else {
        return;
    };
    let file = dir.join("iihs_CEP1705_2017_honda_accord_small_overlap_passenger_ACXD.csv");
    // 64 km/h nominal; CFC 60 already applied (the D suffix).
    let e = &json(&[
        "evaluate",
        file.to_str().unwrap(),
        "--v0",
        "64km/h",
        "--remove-bias",
    ])[0];
    let t = f(&e["clearances"][0]["t_clearance_s"]);
    // Independent check: integrate the file's samples twice by the trapezoid
    // rule in f64 and find 127 mm.
    let text = std::fs::read_to_string(&file).unwrap();
    let rows: Vec<(f64, f64)> = text
        .lines()
        .filter(|l| l.starts_with(|c: char| c.is_ascii_digit() || c == '-'))
        .map(|l| {
            let mut it = l.split(',').map(|x| x.trim().parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .collect();
    let pre: Vec<f64> = rows.iter().filter(|r| r.0 < -0.5e-4).map(|r| r.1).collect();
    let bias = pre.iter().sum::<f64>() / pre.len() as f64;
    let (mut dv, mut s, mut prev) = (0.0_f64, 0.0_f64, None::<f64>);
    let h = 1.0e-4;
    let mut t_hand = None;
    for &(time, g) in rows.iter().filter(|r| r.0 > -0.5e-4) {
        let d = -(g - bias) * G0;
        if let Some(p) = prev {
            let ds = h * dv + h * h * (2.0 * p + d) / 6.0;
            dv += h * (p + d) / 2.0;
            if s < 0.127 && s + ds >= 0.127 && t_hand.is_none() {
                t_hand = Some(time - h + h * (0.127 - s) / ds);
            }
            s += ds;
        }
        prev = Some(d);
    }
    let t_hand = t_hand.expect("127 mm reached");
    assert!((t - t_hand).abs() < 0.05e-3, "streamed {t}, hand {t_hand}");
}

#[test]
fn replay_to_the_software_device_agrees_step_for_step() {
    let files = [
        example("barrier_14mph_c10in_sine.csv"),
        example("truck_35mph_c23in_tm75ms_tesw.csv"),
        example("isomme/BARRIER14/BARRIER14.mme"),
    ];
    let out = sim()
        .args([
            "replay",
            "--loopback",
            "--clearance",
            "5in",
            "--clearance",
            "6in",
            "--format",
            "json",
        ])
        .args(&files)
        .assert()
        .success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let reports: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(reports.len(), 3);
    for (r, file) in reports.iter().zip(&files) {
        assert_eq!(r["agree"], true, "{r}");
        assert_eq!(r["host_rttf_s"], r["device_rttf_s"]);
        assert_eq!(r["host_fire_step"], r["device_fire_step"]);
        // The replay's host side is the evaluate path: same RTTF.
        let e = &json(&["evaluate", file.to_str().unwrap(), "--clearance", "5in"])[0];
        assert!((f(&r["host_rttf_s"]) - f(&e["clearances"][0]["rttf_s"])).abs() < 1e-9);
        for key in [
            "file",
            "host_rttf_s",
            "device_rttf_s",
            "host_fire_step",
            "device_fire_step",
            "agree",
        ] {
            assert!(!r[key].is_null(), "{key} in {r}");
        }
    }
    // A fire command carried over the link lands on the same step.
    let out = sim()
        .args([
            "replay",
            "--loopback",
            "--fire-at",
            "20ms",
            "--format",
            "json",
        ])
        .arg(&files[0])
        .assert()
        .success();
    let r: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(r["device_fire_step"], 200);
    assert_eq!(r["agree"], true);
}

#[test]
fn replay_without_a_device_is_a_usage_error() {
    sim()
        .args(["replay"])
        .arg(example("barrier_14mph_c10in_sine.csv"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("needs a device"));
}

#[test]
fn shipped_examples_are_exactly_what_synth_writes() {
    let dir = tempfile::tempdir().unwrap();
    let script = repo().join("scripts/make-examples.sh");
    let sim_path = assert_cmd::cargo::cargo_bin("rttf-sim");
    let status = std::process::Command::new("bash")
        .arg(&script)
        .arg(dir.path())
        .env("RTTF_SIM", &sim_path)
        .status()
        .unwrap();
    assert!(status.success());
    let mut compared = 0;
    let mut stack = vec![dir.path().to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let rel = p.strip_prefix(dir.path()).unwrap();
            let shipped = repo().join("examples/pulses").join(rel);
            assert_eq!(
                std::fs::read(&p).unwrap(),
                std::fs::read(&shipped).unwrap_or_default(),
                "{} differs from what synth writes",
                shipped.display()
            );
            compared += 1;
        }
    }
    assert_eq!(
        compared, 9,
        "4 CSV, an ISO-MME folder (3 files) and an EV5 test (2 files)"
    );
}

/// `rttf-sim evaluate ... | head -1`: a reader that closes the pipe early
/// ends the run with status 141 and no panic message (before, `println!`
/// panicked with "failed printing to stdout: Broken pipe").
#[test]
fn a_reader_closing_the_pipe_ends_the_run_quietly() {
    use std::process::{Command, Stdio};
    let file = example("kelvin_35mph_c600mm_tm75ms.csv");
    // 300 JSON lines of about 2 kB: far more than a pipe holds, so the
    // writer meets the closed pipe whenever it starts.
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("rttf-sim"))
        .arg("evaluate")
        .args(std::iter::repeat_n(&file, 300))
        .args(["--format", "json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(141), "{stderr}");
}

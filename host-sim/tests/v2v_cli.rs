//! `rttf-sim v2v` end to end, against docs/method.md section 7's V2V check
//! values (oracle: numerical integration) and the written pulses against the
//! printed figures.

use serde_json::Value;

mod common;
use common::{recorded, sim};

const CHECK: [&str; 18] = [
    "v2v",
    "--mass1",
    "1500kg",
    "--mass2",
    "2200kg",
    "--closing-speed",
    "90km/h",
    "--crush1",
    "600mm",
    "--tm1",
    "75ms",
    "--test-speed1",
    "35mph",
    "--crush2",
    "550mm",
    "--tm2",
    "70ms",
    "--test-speed2",
];

fn close(v: &Value, want: f64, tol: f64) -> bool {
    v.as_f64().is_some_and(|x| (x - want).abs() <= tol)
}

#[test]
fn v2v_json_has_the_method_md_check_values_and_writes_both_pulses() {
    let dir = tempfile::tempdir().unwrap();
    let out = sim()
        .args(CHECK)
        .args(["35mph", "--format", "json", "-o"])
        .arg(dir.path())
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let r: Value = serde_json::from_slice(&out).unwrap();
    assert!(close(&r["restitution"], 0.4569, 5e-5), "{r}");
    assert!(close(&r["t_separation_s"], 0.1460, 5e-5), "{r}");
    assert!(r["max_approach_m"].as_f64().unwrap() > 0.0);
    assert!(r["t_max_approach_s"].as_f64().unwrap() < 0.1460);
    let v = &r["vehicles"];
    for (i, (dv, peak, rttf)) in [(21.66, 220.2, 0.00665), (14.77, 150.1, 0.01396)]
        .into_iter()
        .enumerate()
    {
        assert!(close(&v[i]["delta_v_mps"], dv, 5e-3), "{}", v[i]);
        assert!(close(&v[i]["peak_decel_mps2"], peak, 0.05), "{}", v[i]);
        assert!(close(&v[i]["clearances"][0]["clearance_m"], 0.127, 1e-12));
        assert!(
            close(&v[i]["clearances"][0]["rttf_s"], rttf, 5e-6),
            "{}",
            v[i]
        );
        for key in ["mass_kg", "t_peak_s", "crush_m", "energy_j", "ebs_mps"] {
            assert!(v[i][key].is_f64(), "{key}");
        }
    }
    // Momentum: m1 dv1 = m2 dv2.
    let p1 = 1500.0 * v[0]["delta_v_mps"].as_f64().unwrap();
    let p2 = 2200.0 * v[1]["delta_v_mps"].as_f64().unwrap();
    assert!((p1 - p2).abs() < 1e-9 * p1);
    assert!(r["resultant"]["restitution_error"].as_f64().unwrap().abs() < 1e-3);
    assert!(r["resultant"]["delta_v_error_mps"][0].is_f64());
    // The written pulse of vehicle 1 integrates to its dv (trapezoid, 10 kHz).
    let csv = std::fs::read_to_string(dir.path().join("vehicle1.csv")).unwrap();
    let a: Vec<f64> = csv
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("time"))
        .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap())
        .collect();
    let dv: f64 = a
        .windows(2)
        .map(|w| -(w[0] + w[1]) / 2.0 * 9.806_65e-4)
        .sum();
    assert!((dv - 21.66).abs() < 0.05, "{dv}");
    assert!(dir.path().join("vehicle2.csv").exists());
}

#[test]
fn v2v_text_and_errors() {
    sim()
        .args(CHECK)
        .arg("35mph")
        .assert()
        .success()
        .stdout(predicates::str::contains("e = 0.4569"))
        .stdout(predicates::str::contains("RTTF 6.65 ms"))
        .stdout(predicates::str::contains("RTTF 13.96 ms"));
    // A barrier test no Kelvin model has: the typed error, exit 2.
    let mut bad = CHECK;
    bad[8] = "200mm"; // --crush1
    sim()
        .args(bad)
        .arg("35mph")
        .assert()
        .code(2)
        .stderr(predicates::str::contains("(0.368, 0.637]"));
    // A front given by damping and frequency; a mass in pounds.
    sim()
        .args([
            "v2v",
            "--mass1",
            "3300lb",
            "--mass2",
            "1500kg",
            "--closing-speed",
            "50km/h",
        ])
        .args([
            "--damping1",
            "0.2",
            "--frequency1",
            "3Hz",
            "--damping2",
            "1.2",
            "--frequency2",
            "3Hz",
        ])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("damping ratio"));
}

/// Issue 19's test 4429 as far as the shared data goes: 2873 kg into the
/// 1378 kg Neon at 97 km/h, the Camry's barrier test standing in for the
/// striking SUV's (no SUV test is shared). The fronts are the
/// restitution-aware Kelvin fits: each rebounds from a barrier as its test
/// did, and momentum fixes dv_i = (1 + e) vr mu / m_i.
#[test]
fn v2v_fronts_from_real_tests_rebound_as_their_records() {
    let Some(dir) = recorded("v2v_fronts_from_real_tests_rebound_as_their_records") else {
        return;
    };
    let camry = dir.join("nhtsa-10146-camry-2018-ncap/v10146.EV5");
    let neon = dir.join("nhtsa-2320-neon-1996-ncap/v02320tsv.078");
    let out = sim()
        .args(["v2v", "--mass1", "2873kg", "--mass2", "1378kg"])
        .args(["--closing-speed", "97km/h", "--vehicle1-from"])
        .arg(&camry)
        .arg("--vehicle2-from")
        .arg(&neon)
        .args(["--vehicle2-v0", "56.5km/h", "--format", "json"])
        .assert()
        .success();
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    // Each front's barrier e beside its record's, and no warning: they
    // agree within 0.03 (the warning's tolerance is 0.05).
    for line in stderr.lines().filter(|l| l.contains(" from ")) {
        let num = |key: &str| -> f64 {
            let at = line.find(key).unwrap() + key.len();
            line[at..]
                .split([' ', ','])
                .next()
                .unwrap()
                .parse()
                .unwrap()
        };
        assert!((num("barrier e ") - num(", e ")).abs() < 0.03, "{line}");
    }
    assert!(!stderr.contains("warning"), "{stderr}");
    let r: Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let e = r["restitution"].as_f64().unwrap();
    assert!((0.1..0.25).contains(&e), "{r}");
    let (m1, m2, vr) = (2873.0, 1378.0, 97.0 / 3.6);
    let mu = m1 * m2 / (m1 + m2);
    for (i, m) in [m1, m2].into_iter().enumerate() {
        let dv = r["vehicles"][i]["delta_v_mps"].as_f64().unwrap();
        let want = (1.0 + e) * vr * mu / m;
        assert!((dv - want).abs() < 2e-3 * want, "{i}: {dv} vs {want}");
    }
    // Test 4429 measured 9.9 and 19.6 m/s; the fronts that fitted dv alone
    // gave 16.4 and 34.1 (e 0.87). These are within 10 %.
    for (i, measured) in [9.9, 19.6].into_iter().enumerate() {
        let dv = r["vehicles"][i]["delta_v_mps"].as_f64().unwrap();
        assert!((dv - measured).abs() < 0.1 * measured, "{i}: {dv}");
    }
    // The Neon TSV has no impact speed: without --vehicle2-v0 the front is
    // identified from a guessed v0, and v2v says so.
    let out = sim()
        .args(["v2v", "--mass1", "2873kg", "--mass2", "1378kg"])
        .args(["--closing-speed", "97km/h", "--vehicle1-from"])
        .arg(&camry)
        .arg("--vehicle2-from")
        .arg(&neon)
        .assert()
        .success();
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        stderr.contains("warning: --vehicle2-from") && stderr.contains("largest velocity change"),
        "{stderr}"
    );
}

//! The data-quality flags (`rttf_sim::quality`), each on a real test of the
//! shared data folder (through `common::recorded`, which skips without it)
//! or on a file built here whose fault is known by construction. Every value
//! a flag carries is held against one found another way: the same record
//! evaluated separately, the construction's own numbers.

use std::fmt::Write as _;
use std::path::Path;

use rttf_core::units::G0;
use serde_json::Value;

mod common;
use common::recorded;
use common::sim;

const CAMRY: &str = "nhtsa-10146-camry-2018-ncap/v10146.EV5";
const NEON: &str = "nhtsa-2320-neon-1996-ncap/v02320tsv.078";
const IIHS: &str = "iihs_CEP1705_2017_honda_accord_small_overlap_passenger_ACXD.csv";

/// `rttf-sim evaluate ARGS --format json`: the one result.
fn evaluate(args: &[&str]) -> Value {
    let out = sim()
        .arg("evaluate")
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn codes(v: &Value) -> Vec<String> {
    v["quality"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["code"].as_str().unwrap().to_string())
        .collect()
}

fn flag(v: &Value, code: &str) -> Value {
    v["quality"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["code"] == code)
        .cloned()
        .unwrap_or_else(|| panic!("no {code} flag in {}", v["quality"]))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// A CSV pulse `time_s,accel_g` from `t0` at `h`, with `# key: value` lines.
fn csv(dir: &Path, name: &str, meta: &[&str], t0: f64, h: f64, g: &[f64]) -> String {
    let mut s = String::new();
    for m in meta {
        let _ = writeln!(s, "# {m}");
    }
    s.push_str("time_s,accel_g\n");
    for (i, a) in g.iter().enumerate() {
        let _ = writeln!(s, "{},{a}", t0 + i as f64 * h);
    }
    let p = dir.join(name);
    std::fs::write(&p, s).unwrap();
    p.to_str().unwrap().to_string()
}

/// A half-sine pulse of `peak` g lasting `dur` s at 10 kHz, `pre` s of
/// zeros first and `post` s after.
fn halfsine(peak: f64, dur: f64, pre: f64, post: f64) -> Vec<f64> {
    let h = 1e-4;
    let (np, nd, nq) = (
        (pre / h).round() as usize,
        (dur / h).round() as usize,
        (post / h).round() as usize,
    );
    let mut g = vec![0.0; np];
    g.extend((0..nd).map(|i| -peak * (std::f64::consts::PI * i as f64 / nd as f64).sin()));
    g.extend(vec![0.0; nq]);
    g
}

#[test]
fn camry_unfiltered_peak_against_its_cfc60_evaluation() {
    let Some(dir) = recorded("camry_unfiltered_peak_against_its_cfc60_evaluation") else {
        return;
    };
    let file = dir.join(CAMRY);
    let file = file.to_str().unwrap();
    let raw = evaluate(&[file]);
    let c60 = evaluate(&[file, "--cfc", "60"]);
    // The peaks the flag compares are those of the two evaluations.
    let unfiltered = f(&raw["peak_decel_mps2"]);
    let filtered = f(&c60["peak_decel_mps2"]);
    assert!((f(&raw["peak_decel_unfiltered"]["decel_mps2"]) - unfiltered).abs() < 1e-9);
    assert!((f(&raw["peak_decel_cfc60"]["decel_mps2"]) - filtered).abs() < 1e-6);
    assert!((f(&c60["peak_decel_cfc60"]["decel_mps2"]) - filtered).abs() < 1e-6);
    let fl = flag(&raw, "unfiltered_peak");
    assert_eq!(fl["severity"], "warning");
    assert!((f(&fl["value"]) - unfiltered / filtered).abs() < 1e-9);
    assert_eq!(f(&fl["threshold"]), 1.5);
    assert!(unfiltered / filtered > 3.0, "{unfiltered} {filtered}");
    // At CFC 60 the peak is the CFC 60 peak: no flag.
    assert!(!codes(&c60).contains(&"unfiltered_peak".to_string()));
}

#[test]
fn camry_primary_against_redundant_channel() {
    let Some(dir) = recorded("camry_primary_against_redundant_channel") else {
        return;
    };
    let file = dir.join(CAMRY);
    let file = file.to_str().unwrap();
    let primary = evaluate(&[file]);
    assert_eq!(primary["redundant_channel"], "99");
    let p = evaluate(&[file, "--channel", "093"]);
    let r = evaluate(&[file, "--channel", "099"]);
    let dv = (f(&p["delta_v_mps"]) - f(&r["delta_v_mps"])).abs();
    let dt =
        (f(&p["clearances"][0]["t_clearance_s"]) - f(&r["clearances"][0]["t_clearance_s"])).abs();
    // 093 and 099 sit side by side on the left rear-seat crossmember: 0.36
    // m/s and 0.8 ms apart, beyond the flags' 0.3 m/s and 0.5 ms.
    assert!((dv - 0.362).abs() < 0.01, "{dv}");
    assert!((dt - 0.79e-3).abs() < 0.05e-3, "{dt}");
    assert!((f(&flag(&primary, "redundant_dv")["value"]) - dv).abs() < 1e-9);
    assert!((f(&flag(&primary, "redundant_t_clearance")["value"]) - dt).abs() < 1e-9);
    // Asked for by --channel, no partner is compared.
    assert!(p["redundant_channel"].is_null());
    assert!(!codes(&p).iter().any(|c| c.starts_with("redundant")));
}

#[test]
fn camry_driver_chest_is_not_a_vehicle_pulse() {
    let Some(dir) = recorded("camry_driver_chest_is_not_a_vehicle_pulse") else {
        return;
    };
    let file = dir.join(CAMRY);
    let file = file.to_str().unwrap();
    let chest = evaluate(&[file, "--channel", "013"]);
    let fl = flag(&chest, "channel_not_vehicle");
    assert_eq!(fl["severity"], "error");
    assert!(fl["message"].as_str().unwrap().contains("DRIVER CHEST X"));
    assert!(fl["value"].is_null());
    let sill = evaluate(&[file, "--channel", "093"]);
    assert!(!codes(&sill).contains(&"channel_not_vehicle".to_string()));
}

#[test]
fn neon_padding_cut_and_clean_records() {
    let Some(dir) = recorded("neon_padding_cut_and_clean_records") else {
        return;
    };
    let neon = evaluate(&[dir.join(NEON).to_str().unwrap(), "--cfc", "60"]);
    let fl = flag(&neon, "padding_cut");
    assert_eq!(fl["severity"], "info");
    // The shared data folder's README: zero padding from 0.30992 s, i.e. the sample after the
    // last one kept (12.5 kHz).
    let at = f(&fl["value"]);
    assert!((at - 0.31).abs() < 1e-4, "{at}");
    assert!((at - (f(&neon["t_last_s"]) + 1.0 / 12_500.0)).abs() < 1e-9);
    assert_eq!(neon["padding_cut"]["samples"], 252);
    // The IIHS pulse (filtered at CFC 60 already) raises nothing.
    let iihs = evaluate(&[dir.join(IIHS).to_str().unwrap(), "--v0", "64km/h"]);
    assert_eq!(codes(&iihs), Vec::<String>::new());
}

#[test]
fn pre_trigger_offset_and_its_removal() {
    let dir = tempfile::tempdir().unwrap();
    let mut g = halfsine(25.0, 0.08, 0.02, 0.1);
    for x in &mut g {
        *x += 0.3;
    }
    let file = csv(dir.path(), "offset.csv", &["v0_mps: 15"], -0.02, 1e-4, &g);
    let e = evaluate(&[&file]);
    let fl = flag(&e, "pre_trigger_offset");
    assert!((f(&fl["value"]) - 0.3 * G0).abs() < 1e-9);
    assert!((f(&fl["threshold"]) - 0.1 * G0).abs() < 1e-12);
    let removed = evaluate(&[&file, "--remove-bias"]);
    assert!(!codes(&removed).contains(&"pre_trigger_offset".to_string()));
    assert_eq!(removed["pre_trigger_samples"], 200);
    assert_eq!(removed["bias_removed"], true);
}

#[test]
fn saturation_is_a_flat_top() {
    let dir = tempfile::tempdir().unwrap();
    let clipped: Vec<f64> = halfsine(40.0, 0.08, 0.0, 0.1)
        .into_iter()
        .map(|g| g.max(-30.0))
        .collect();
    let run = clipped.iter().filter(|&&g| g == -30.0).count();
    let file = csv(dir.path(), "clip.csv", &["v0_mps: 15"], 0.0, 1e-4, &clipped);
    let fl = flag(&evaluate(&[&file]), "saturation");
    assert_eq!(f(&fl["value"]), run as f64);
    assert!(run > 100);
    // Unclipped: the extreme is one sample (or two, symmetric about the
    // middle): no flag.
    let clean = csv(
        dir.path(),
        "clean.csv",
        &["v0_mps: 15"],
        0.0,
        1e-4,
        &halfsine(40.0, 0.08, 0.0, 0.1),
    );
    assert!(!codes(&evaluate(&[&clean])).contains(&"saturation".to_string()));
}

#[test]
fn non_uniform_time_axis() {
    let dir = tempfile::tempdir().unwrap();
    let g = halfsine(25.0, 0.08, 0.0, 0.1);
    let mut s = String::from("# v0_mps: 15\ntime_s,accel_g\n");
    // Every tenth step 0.5 % long, the next one 0.5 % short: the axis stays
    // within the reader's 1 %, each such step 0.5 % off the period.
    let mut t = 0.0;
    for (i, a) in g.iter().enumerate() {
        let _ = writeln!(s, "{t:.9},{a}");
        t += 1e-4
            * match i % 10 {
                0 => 1.005,
                1 => 0.995,
                _ => 1.0,
            };
    }
    let file = dir.path().join("jitter.csv");
    std::fs::write(&file, s).unwrap();
    let fl = flag(&evaluate(&[file.to_str().unwrap()]), "non_uniform_time");
    // The reader measures against the first step (1.005 T): the short one is
    // 0.01 T off it, a fraction of the mean period just below 1 %.
    let v = f(&fl["value"]);
    assert!((v - 0.01).abs() < 2e-4, "{v}");
    assert_eq!(f(&fl["threshold"]), 1e-3);
}

#[test]
fn record_cut_at_its_dynamic_crush() {
    let dir = tempfile::tempdir().unwrap();
    // A half sine of 80 ms comes to rest (dv = v0) at its end; cut 40 ms in,
    // the record's dynamic crush is its last sample.
    let g = halfsine(30.0, 0.08, 0.0, 0.0);
    let dv: f64 = 2.0 * 30.0 * G0 * 0.08 / std::f64::consts::PI;
    let v0 = format!("v0_mps: {dv}");
    let cut = csv(dir.path(), "cut.csv", &[&v0], 0.0, 1e-4, &g[..399]);
    let e = evaluate(&[&cut]);
    let fl = flag(&e, "record_too_short");
    assert_eq!(fl["severity"], "error");
    assert!((f(&fl["value"]) - 0.0398).abs() < 1e-9);
    let whole = csv(
        dir.path(),
        "whole.csv",
        &[&v0],
        0.0,
        1e-4,
        &halfsine(30.0, 0.08, 0.0, 0.05),
    );
    assert!(!codes(&evaluate(&[&whole])).contains(&"record_too_short".to_string()));
}

#[test]
fn velocity_drop_and_rebound_bound() {
    let dir = tempfile::tempdir().unwrap();
    // A 30 g, 80 ms half sine (dv 15.0 m/s), then +100 g for 5 ms at 100 ms:
    // dv falls 100 g x 5 ms = 4.9 m/s (the Taurus VECG's artefact).
    let mut g = halfsine(30.0, 0.08, 0.0, 0.1);
    for x in &mut g[1000..1050] {
        *x = 100.0;
    }
    let file = csv(dir.path(), "drop.csv", &["v0_mps: 15"], 0.0, 1e-4, &g);
    let e = evaluate(&[&file]);
    let fl = flag(&e, "velocity_drop");
    // Trapezoids: the ramps in and out of the 50 samples are half steps.
    let expect = 100.0 * G0 * 50.0 * 1e-4;
    assert!((f(&fl["value"]) - expect).abs() < 1e-6, "{}", fl["value"]);
    // A rebound of e = 1.3 (dv overshoots v0 by 130 %: impossible).
    let v0 = 2.0 * 30.0 * G0 * 0.08 / std::f64::consts::PI / 2.3;
    let meta = format!("v0_mps: {v0}");
    let file = csv(
        dir.path(),
        "rebound.csv",
        &[&meta],
        0.0,
        1e-4,
        &halfsine(30.0, 0.08, 0.0, 0.1),
    );
    let fl = flag(&evaluate(&[&file]), "rebound_beyond_bound");
    assert!((f(&fl["value"]) - 1.3).abs() < 1e-3, "{}", fl["value"]);
}

#[test]
fn crush_below_the_static_crush() {
    let dir = tempfile::tempdir().unwrap();
    // 25 g half sine, 80 ms, v0 = dv: c is the half sine's travel at its
    // end, v0 tm / 2 = 0.5 * 12.49 * 0.08 = 0.50 m; the file says 700 mm.
    let g = halfsine(25.0, 0.08, 0.0, 0.1);
    let v0 = 0.999 * 2.0 * 25.0 * G0 * 0.08 / std::f64::consts::PI;
    let meta = format!("v0_mps: {v0}");
    let file = csv(
        dir.path(),
        "static.csv",
        &[&meta, "static_crush_mm: 700"],
        0.0,
        1e-4,
        &g,
    );
    let e = evaluate(&[&file]);
    let fl = flag(&e, "crush_below_static");
    assert!(
        (f(&fl["value"]) - v0 * 0.08 / 2.0).abs() < 2e-3,
        "{}",
        fl["value"]
    );
    assert!((f(&fl["threshold"]) - 0.7).abs() < 1e-12);
}

#[test]
fn struck_vehicle_of_a_two_vehicle_test() {
    let dir = tempfile::tempdir().unwrap();
    let ev5 = dir.path().join("t.ev5");
    sim()
        .args(["synth", "esw", "--delta-v", "8m/s", "--duration", "80ms"])
        .arg("-o")
        .arg(&ev5)
        .assert()
        .success();
    // Vehicle 2 at rest (VEHSPD 0), its channel the same curve as curve 2.
    let header = std::fs::read_to_string(&ev5).unwrap();
    let vehicle1 = header
        .lines()
        .find(|l| l.starts_with("1||"))
        .unwrap()
        .to_string();
    let vehicle2 = vehicle1.replacen("1|", "2|", 1).replace("|28.8|", "|0|");
    assert_ne!(vehicle1.replacen("1|", "2|", 1), vehicle2, "{vehicle1}");
    let inst1 = header
        .lines()
        .find(|l| l.starts_with("1|1|AC"))
        .unwrap()
        .to_string();
    let inst2 = inst1.replacen("1|1|", "2|2|", 1);
    let header = header
        .replace(&vehicle1, &format!("{vehicle1}\n{vehicle2}"))
        .replace(&inst1, &format!("{inst1}\n{inst2}"));
    std::fs::write(&ev5, header).unwrap();
    std::fs::copy(dir.path().join("t.001"), dir.path().join("t.002")).unwrap();
    let e = evaluate(&[ev5.to_str().unwrap(), "--vehicle", "2"]);
    assert_eq!(e["v0_source"], "max_delta_v");
    let fl = flag(&e, "struck_vehicle");
    assert_eq!(fl["severity"], "error");
    let striking = evaluate(&[ev5.to_str().unwrap(), "--vehicle", "1"]);
    assert!(!codes(&striking).contains(&"struck_vehicle".to_string()));
}

#[test]
fn batch_counts_the_flags_per_file() {
    let dir = tempfile::tempdir().unwrap();
    let mut g = halfsine(25.0, 0.08, 0.02, 0.1);
    for x in &mut g {
        *x += 0.3;
    }
    csv(dir.path(), "a.csv", &["v0_mps: 15"], -0.02, 1e-4, &g);
    csv(
        dir.path(),
        "b.csv",
        &["v0_mps: 12.5"],
        0.0,
        1e-4,
        &halfsine(25.0, 0.08, 0.0, 0.1),
    );
    let out = sim().arg("batch").arg(dir.path()).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut rows = csv::Reader::from_reader(text.as_bytes());
    let header = rows.headers().unwrap().clone();
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    let counts: Vec<(String, String, String)> = rows
        .records()
        .map(|r| {
            let r = r.unwrap();
            (
                r[at("file")].to_string(),
                r[at("quality_flags")].to_string(),
                r[at("quality_codes")].to_string(),
            )
        })
        .collect();
    assert!(counts[0].0.ends_with("a.csv") && counts[0].1 == "1");
    assert_eq!(counts[0].2, "pre_trigger_offset");
    assert!(counts[1].0.ends_with("b.csv") && counts[1].1 == "0");
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("1 data-quality flags on 1 results"), "{err}");
}

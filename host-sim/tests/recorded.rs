//! The real crash tests in the shared data folder (see its README): an IIHS
//! small-overlap pulse (CSV), NHTSA NCAP test 10146 (a 2018 Camry, EV5 as
//! NHTSA's database downloads it) and NHTSA test 2320 (a 1996 Neon, a
//! per-curve TSV download). They are never copied into the repository: these
//! tests read them in place. Where the folder is absent (a user's clone) each
//! test skips with a printed reason; with `RTTF_REQUIRE_SHARED_DATA` set (CI
//! sets it) a missing folder fails the run.
//!
//! Every figure is held against an independent value: docs/verification.md's
//! "Validated on real tests" table (so the table cannot go stale), a plain
//! trapezoid integration of the curve file's own columns written here, and
//! the figures `crashmetrics` (Python) computes for the Neon curve.

use std::path::Path;

use rttf_core::cfc::CfcClass;
use rttf_core::units::G0;
use rttf_sim::filter::{CfcFilter, filter_pulse};
use rttf_sim::input::channel_rule::Place;
use rttf_sim::input::{ReadOptions, read_pulse};
use rttf_sim::pulse::BiasRemoval;
use serde_json::Value;

mod common;
use common::{columns, json, recorded, sim};

const IIHS: &str = "iihs_CEP1705_2017_honda_accord_small_overlap_passenger_ACXD.csv";
const CAMRY: &str = "nhtsa-10146-camry-2018-ncap/v10146.EV5";
const NEON: &str = "nhtsa-2320-neon-1996-ncap/v02320tsv.078";

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Plain trapezoid integration from the first sample at `t >= 0` up to
/// `t < end`: `dv` by the trapezoid rule on the deceleration, `s` by the
/// trapezoid rule on `dv`, and the first time `s` reaches `delta`
/// interpolated linearly. Returns that time (s) and the largest `dv` (m/s).
fn trapezoid(points: &[(f64, f64)], end: f64, delta: f64) -> (Option<f64>, f64) {
    let p: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|&(t, _)| t >= -1e-9 && t < end)
        .collect();
    let (mut dv, mut s, mut max_dv, mut hit) = (0.0_f64, 0.0_f64, 0.0_f64, None);
    for w in p.windows(2) {
        let h = w[1].0 - w[0].0;
        let dv_b = dv - 0.5 * h * (w[0].1 + w[1].1) * G0;
        let s_b = s + 0.5 * h * (dv + dv_b);
        if hit.is_none() && s_b >= delta {
            hit = Some(w[0].0 + h * (delta - s) / (s_b - s));
        }
        (dv, s) = (dv_b, s_b);
        max_dv = max_dv.max(dv);
    }
    (hit, max_dv)
}

/// One row of docs/verification.md's "Validated on real tests" table.
struct Row {
    file: &'static str,
    args: &'static [&'static str],
    channel: &'static str,
    t127_ms: f64,
    rttf_ms: f64,
    dv_mps: f64,
    c_mm: Option<f64>,
    tm_ms: Option<f64>,
    olc_g: f64,
    e: f64,
}

/// The docs/verification.md table's rows (`rttf-sim evaluate FILE ARGS`), to the digits
/// it prints.
const TABLE: [Row; 3] = [
    Row {
        file: CAMRY,
        args: &[],
        channel: "093 AC NA FLLR XG",
        t127_ms: 47.34,
        rttf_ms: 17.34,
        dv_mps: 18.37,
        c_mm: Some(750.8),
        tm_ms: Some(74.17),
        olc_g: 29.3,
        e: 0.158,
    },
    Row {
        file: NEON,
        args: &["--v0", "56.5km/h"],
        channel: "078",
        t127_ms: 47.41,
        rttf_ms: 17.41,
        dv_mps: 18.24,
        c_mm: Some(740.7),
        tm_ms: Some(78.04),
        olc_g: 29.3,
        e: 0.162,
    },
    Row {
        file: IIHS,
        args: &["--v0", "64.4km/h"],
        channel: "accel_x_g",
        t127_ms: 58.66,
        rttf_ms: 28.66,
        dv_mps: 13.46,
        c_mm: None,
        tm_ms: None,
        olc_g: 16.1,
        e: 0.0,
    },
];

fn near(got: f64, want: f64, digits: f64, what: &str) {
    assert!(
        (got - want).abs() <= 0.5 * digits + 1e-12,
        "{what}: {got} is not docs/verification.md's {want}"
    );
}

#[test]
fn every_recorded_test_evaluates_as_the_readme_table_says() {
    let Some(dir) = recorded("every_recorded_test_evaluates_as_the_readme_table_says") else {
        return;
    };
    for row in &TABLE {
        let path = dir.join(row.file);
        let mut args = vec!["evaluate", s(&path)];
        args.extend(row.args);
        let e = &json(&args)[0];
        let c = &e["clearances"][0];
        assert_eq!(e["channel"], row.channel, "{}", row.file);
        near(f(&c["t_clearance_s"]) * 1e3, row.t127_ms, 0.01, "t(127 mm)");
        near(f(&c["rttf_s"]) * 1e3, row.rttf_ms, 0.01, "RTTF");
        near(f(&e["delta_v_mps"]), row.dv_mps, 0.01, "dv");
        if let (Some(cm), Some(tm)) = (row.c_mm, row.tm_ms) {
            near(f(&e["dynamic_crush_m"]) * 1e3, cm, 0.1, "c");
            near(f(&e["t_dynamic_crush_s"]) * 1e3, tm, 0.01, "tm");
        } else {
            assert!(e["dynamic_crush_m"].is_null(), "{}", row.file);
            assert!(e["t_dynamic_crush_s"].is_null(), "{}", row.file);
        }
        near(f(&e["olc_g"]), row.olc_g, 0.1, "OLC");
        near(f(&e["restitution"]), row.e, 0.001, "e");
        // RTTF = t(127 mm) - 30 ms, as the core computes it in f32.
        assert!((f(&c["rttf_s"]) - (f(&c["t_clearance_s"]) - 0.030)).abs() < 1e-8);
    }
}

#[test]
fn time_to_127_mm_agrees_with_a_plain_trapezoid_integration() {
    let Some(dir) = recorded("time_to_127_mm_agrees_with_a_plain_trapezoid_integration") else {
        return;
    };
    let camry_curve = dir.join("nhtsa-10146-camry-2018-ncap/v10146.093");
    // The Neon's record ends at 0.31 s (zero padding after it).
    for (file, curve, end) in [
        (dir.join(CAMRY), camry_curve, f64::INFINITY),
        (dir.join(NEON), dir.join(NEON), 0.31),
        (dir.join(IIHS), dir.join(IIHS), f64::INFINITY),
    ] {
        let (t_ref, dv_ref) = trapezoid(&columns(&curve), end, 0.127);
        let e = &json(&["evaluate", s(&file)])[0];
        let t = f(&e["clearances"][0]["t_clearance_s"]);
        // The trapezoid rule on dv differs from the core's exact cubic by
        // O(h^2): measured 0.3 us here.
        assert!(
            (t - t_ref.unwrap()).abs() < 5e-6,
            "{}: streamed {t} s, trapezoid {t_ref:?} s",
            file.display()
        );
        assert!((f(&e["delta_v_mps"]) - dv_ref).abs() < 1e-3 * dv_ref);
    }
}

#[test]
fn neon_agrees_with_crashmetrics() {
    // crashmetrics 0.6.0 (Python) on the same curve, CFC 60, from t = 0,
    // v0 = 56.5 km/h (`pulse_summary`, `olc` with g = 9.80665): peak
    // 35.251 g, maximum displacement 0.74036 m at 77.950 ms, restitution
    // 0.16216, mean deceleration v0/t(v = 0) 201.34 m/s^2, OLC 29.315 g.
    // Its documentation rounds them to 35.2 g, 740 mm at 78 ms, 0.162, 29 g.
    let Some(dir) = recorded("neon_agrees_with_crashmetrics") else {
        return;
    };
    let e = &json(&[
        "evaluate",
        s(&dir.join(NEON)),
        "--cfc",
        "60",
        "--v0",
        "56.5km/h",
    ])[0];
    let within = |got: f64, want: f64, what: &str| {
        assert!(
            (got / want - 1.0).abs() <= 0.005,
            "{what}: {got}, crashmetrics {want} (0.5 %)"
        );
    };
    within(f(&e["peak_decel_mps2"]) / G0, 35.251, "peak");
    within(f(&e["dynamic_crush_m"]), 0.74036, "dynamic crush");
    within(f(&e["t_dynamic_crush_s"]), 0.077950, "its time");
    within(f(&e["restitution"]), 0.16216, "restitution");
    within(f(&e["mean_decel_mps2"]), 201.34, "mean deceleration");
    within(f(&e["olc_g"]), 29.315, "OLC");
    // Rebound velocity e v0, and the padding was cut with a warning.
    within(
        f(&e["rebound_velocity_mps"]),
        0.16216 * 56.5 / 3.6,
        "rebound",
    );
    let w = e["warnings"].to_string();
    assert!(w.contains("zero padding from 0.31000 s cut"), "{w}");
    assert!(w.contains("no EV5 header of test 2320"), "{w}");
    // The contact figures of the first clearance: V* = dv(t_clearance),
    // V*/v0 and delta/c (delta < c, so ridedown exists: V* < v0).
    let c = &e["clearances"][0];
    let v = f(&c["v_contact_mps"]);
    assert!((f(&c["v_contact_ratio"]) - v / (56.5 / 3.6)).abs() < 1e-12);
    assert!((f(&c["clearance_crush_ratio"]) - 0.127 / f(&e["dynamic_crush_m"])).abs() < 1e-12);
    assert!(v > 0.0 && v < 56.5 / 3.6);
}

#[test]
fn neon_keeps_its_padding_when_asked() {
    let Some(dir) = recorded("neon_keeps_its_padding_when_asked") else {
        return;
    };
    let cut = read_pulse(dir.join(NEON), &ReadOptions::default()).unwrap();
    let kept = read_pulse(
        dir.join(NEON),
        &ReadOptions {
            keep_padding: true,
            ..ReadOptions::default()
        },
    )
    .unwrap();
    // 4378 lines from -0.02008 s to 0.33 s at 12.5 kHz; the cut at 0.31 s
    // keeps 4126.
    assert_eq!(kept.len(), 4378);
    assert_eq!(cut.len(), 4126);
    assert!((cut.sample_period_s - 8.0e-5).abs() < 1e-12);
    assert!((cut.t_end_s() - 0.30992).abs() < 1e-9);
    assert!(
        kept.warnings
            .iter()
            .any(|w| w.contains("kept (--keep-padding)")),
        "{:?}",
        kept.warnings
    );
}

#[test]
fn camry_channel_rule_metadata_and_layouts() {
    let Some(dir) = recorded("camry_channel_rule_metadata_and_layouts") else {
        return;
    };
    let ev5 = dir.join(CAMRY);
    let p = read_pulse(&ev5, &ReadOptions::default()).unwrap();
    // No VECG in this test: the left rear seat crossmember, primary.
    assert_eq!(p.channel, "093 AC NA FLLR XG");
    assert_eq!(p.channel_description, "LEFT REAR SEAT CROSSMEMBER X");
    assert_eq!(p.channel_place, Some(Place::RearSeatCrossmember));
    assert_eq!(p.vehicle, Some(1));
    assert_eq!(p.static_crush_m, Some(0.518));
    assert_eq!(p.meta("VEHICLE.VEHTWT"), Some("1719"));
    // DELT 100 us, NFP -500, NLP 2999.
    assert_eq!(p.len(), 3500);
    assert!((p.sample_period_s - 1.0e-4).abs() < 1e-12);
    assert!((p.t0_s + 0.05).abs() < 1e-12);
    assert!((p.v0_mps.unwrap() - 57.09 / 3.6).abs() < 1e-12);

    // The same test as a folder, as NHTSA's download zip, and one curve
    // file given directly (read through its header beside it).
    let folder = read_pulse(ev5.parent().unwrap(), &ReadOptions::default()).unwrap();
    assert_eq!(folder.samples_mps2, p.samples_mps2);
    let tmp = tempfile::tempdir().unwrap();
    let zip_path = tmp.path().join("v10146.zip");
    {
        use std::io::Write as _;
        let mut z = zip::ZipWriter::new(std::fs::File::create(&zip_path).unwrap());
        let opts = zip::write::SimpleFileOptions::default();
        for e in std::fs::read_dir(ev5.parent().unwrap()).unwrap() {
            let e = e.unwrap();
            z.start_file(e.file_name().to_string_lossy(), opts).unwrap();
            z.write_all(&std::fs::read(e.path()).unwrap()).unwrap();
        }
        z.finish().unwrap();
    }
    let zipped = read_pulse(&zip_path, &ReadOptions::default()).unwrap();
    assert_eq!(zipped.samples_mps2, p.samples_mps2);
    let right = read_pulse(
        dir.join("nhtsa-10146-camry-2018-ncap/v10146.094"),
        &ReadOptions::default(),
    )
    .unwrap();
    assert_eq!(right.channel, "094 AC NA FLRR XG");
    let by_words = read_pulse(&ev5, &ReadOptions::with_channel("FLRR XR")).unwrap();
    assert_eq!(by_words.channel, "100 AC NA FLRR XG");

    // A vehicle the test does not have.
    let e = read_pulse(
        &ev5,
        &ReadOptions {
            vehicle: Some(2),
            ..ReadOptions::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.ends_with("no vehicle 2 in this test (its vehicles: 1)"),
        "{e}"
    );
}

#[test]
fn camry_header_time_fields_are_checked_against_the_curve() {
    let Some(dir) = recorded("camry_header_time_fields_are_checked_against_the_curve") else {
        return;
    };
    let src = dir.join("nhtsa-10146-camry-2018-ncap");
    let tmp = tempfile::tempdir().unwrap();
    let edit = |from: &str, to: &str| {
        let text = std::fs::read_to_string(src.join("v10146.EV5")).unwrap();
        let curve93 = "1|93|AC|NA|FLLR|XG|SEC|G'S|2800|MFG: PCB MODEL: 3641A122KG SN: PCB842|12/APR/2017|800|21|57.09|-500|2999|100|";
        assert!(text.contains(curve93));
        let t = text.replace(curve93, &curve93.replace(from, to));
        std::fs::write(tmp.path().join("v10146.EV5"), t).unwrap();
        std::fs::copy(src.join("v10146.093"), tmp.path().join("v10146.093")).unwrap();
        read_pulse(tmp.path().join("v10146.EV5"), &ReadOptions::default())
            .unwrap_err()
            .to_string()
    };
    // DELT of a 12.5 kHz test on a 10 kHz curve: both values named.
    let e = edit("|2999|100|", "|2999|80|");
    assert!(e.contains("v10146.EV5:"), "{e}");
    assert!(
        e.contains("header field DELT: 80 us (0.000080 s), but the curve file")
            && e.contains("v10146.093 steps by 0.000100 s (100.000 us)"),
        "{e}"
    );
    let e = edit("|-500|2999|", "|-400|3099|");
    assert!(
        e.contains("header field NFP: -400 (x DELT 100 us: t = -0.040000 s)")
            && e.contains("has its first sample at -0.050000 s"),
        "{e}"
    );
}

#[test]
fn a_tsv_curve_beside_its_ev5_header_takes_units_channel_and_speed_from_it() {
    let Some(dir) = recorded("a_tsv_curve_beside_its_ev5_header") else {
        return;
    };
    let src = dir.join("nhtsa-10146-camry-2018-ncap");
    let tmp = tempfile::tempdir().unwrap();
    std::fs::copy(src.join("v10146.EV5"), tmp.path().join("v10146.EV5")).unwrap();
    // The per-curve download of the same curve: CRLF line ends.
    let crlf = std::fs::read_to_string(src.join("v10146.093"))
        .unwrap()
        .replace('\n', "\r\n");
    let tsv = tmp.path().join("v10146tsv.093");
    std::fs::write(&tsv, crlf).unwrap();
    let p = read_pulse(&tsv, &ReadOptions::default()).unwrap();
    let q = read_pulse(src.join("v10146.EV5"), &ReadOptions::default()).unwrap();
    assert_eq!(p.samples_mps2, q.samples_mps2);
    assert_eq!(p.channel, q.channel);
    assert_eq!(p.channel_description, "LEFT REAR SEAT CROSSMEMBER X");
    assert_eq!(p.v0_mps, q.v0_mps);
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    // Alone, it is read in g with a warning.
    std::fs::remove_file(tmp.path().join("v10146.EV5")).unwrap();
    let alone = read_pulse(&tsv, &ReadOptions::default()).unwrap();
    assert_eq!(alone.samples_mps2, q.samples_mps2);
    assert_eq!(alone.v0_mps, None);
    assert!(
        alone.warnings[0].contains("values as g"),
        "{:?}",
        alone.warnings
    );
}

#[test]
fn batch_and_check_take_the_whole_folder() {
    let Some(dir) = recorded("batch_and_check_take_the_whole_folder") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("summary.json");
    let run = sim()
        .args(["batch", s(&dir), "--out", s(&out)])
        .assert()
        .success();
    let stderr = String::from_utf8(run.get_output().stderr.clone()).unwrap();
    // The folder's README is named as passed over, not silently dropped.
    assert!(stderr.contains("passed over 1 files"), "{stderr}");
    assert!(
        stderr.contains("3 files, 3 results: 3 evaluated, 0 failed"),
        "{stderr}"
    );
    let items: Vec<Value> = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let mut names: Vec<String> = items
        .iter()
        .map(|i| {
            Path::new(i["file"].as_str().unwrap())
                .file_name()
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    assert_eq!(names, [IIHS, "v02320tsv.078", "v10146.EV5"]);
    // The CSV summary has the new columns (the data-quality flags last).
    let csv = sim().args(["batch", s(&dir)]).assert().success();
    let text = String::from_utf8(csv.get_output().stdout.clone()).unwrap();
    assert!(
        text.lines()
            .next()
            .unwrap()
            .ends_with("clearance_crush_ratio,quality_flags,quality_codes,error,warnings")
    );
    assert_eq!(text.lines().count(), 4);

    // `check --closed-form` judges each recorded file against the closed
    // form of its own samples, at several clearances and filters.
    for cfc in ["none", "60", "180"] {
        let files = [dir.join(CAMRY), dir.join(NEON), dir.join(IIHS)];
        let mut args = vec!["check", "--closed-form", "--cfc", cfc];
        args.extend(files.iter().map(|p| s(p)));
        args.extend([
            "--clearance",
            "50mm",
            "--clearance",
            "127mm",
            "--clearance",
            "200mm",
        ]);
        for v in json(&args) {
            assert_eq!(v["check"]["reference"], "record");
            assert_eq!(v["check"]["pass"], true, "{v}");
            for c in v["check"]["clearances"].as_array().unwrap() {
                assert!(f(&c["error_s"]).abs() < 1e-6, "{c}");
            }
        }
    }
}

#[test]
fn iihs_cep1705_reads_and_filters() {
    let Some(dir) = recorded("iihs_cep1705_reads_and_filters") else {
        return;
    };
    let path = dir.join(IIHS);
    let mut p = read_pulse(&path, &ReadOptions::default()).unwrap();
    assert_eq!(p.len(), 6000);
    assert!((p.sample_period_s - 1.0e-4).abs() < 1e-12);
    assert!((p.t0_s + 0.0999).abs() < 1e-12);
    assert!((p.t_end_s() - 0.5).abs() < 1e-9);
    assert_eq!(p.channel, "accel_x_g");
    assert_eq!(p.index_of_time_zero(), Some(999));
    // Pre-trigger mean about +0.003 g (the shared data folder's README).
    let BiasRemoval::Removed { bias_mps2, samples } = p.remove_bias_pre_trigger() else {
        panic!("the record has pre-trigger data");
    };
    assert_eq!(samples, 999);
    assert!(
        (bias_mps2 / G0 - 0.003).abs() < 0.002,
        "{} g",
        bias_mps2 / G0
    );
    // Frontal: the x acceleration is mostly negative, tens of g at peak.
    let peak = p.samples_mps2.iter().copied().fold(f64::INFINITY, f64::min) / G0;
    assert!((-60.0..-10.0).contains(&peak), "peak {peak} g");
    // The data are CFC 60 already (channel suffix D): CFC 60 again moves
    // the peak by a few percent at most.
    let before = p.clone();
    filter_pulse(&mut p, Some(CfcFilter::j211(CfcClass::Cfc60))).unwrap();
    let peak2 = p.samples_mps2.iter().copied().fold(f64::INFINITY, f64::min) / G0;
    assert!((peak2 / peak - 1.0).abs() < 0.1, "{peak} g -> {peak2} g");
    assert_eq!(p.len(), before.len());
}

//! Every option a command accepts has an effect, or the command refuses
//! it; errors say what to do instead. Each test here failed before its fix
//! (the list of what a new user ran into).

use std::path::{Path, PathBuf};

use predicates::prelude::*;

mod common;
use common::{json, recorded, repo, sim};

fn example(name: &str) -> PathBuf {
    repo().join("examples/pulses").join(name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr_of(args: &[&str]) -> (Option<i32>, String) {
    let out = sim().args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8(out.stderr).unwrap_or_default(),
    )
}

/// A temporary folder holding one example pulse, `a.csv`.
fn folder_with_example() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        example("barrier_14mph_c10in_sine.csv"),
        dir.path().join("a.csv"),
    )
    .unwrap();
    dir
}

const V2V: [&str; 13] = [
    "v2v",
    "--mass1",
    "1500kg",
    "--mass2",
    "1500kg",
    "--closing-speed",
    "50km/h",
    "--damping1",
    "0.2",
    "--frequency1",
    "10Hz",
    "--damping2",
    "0.2",
];

#[test]
fn text_only_commands_refuse_format_csv() {
    let file = example("barrier_14mph_c10in_sine.csv");
    let mut v2v: Vec<&str> = V2V.to_vec();
    v2v.extend(["--frequency2", "10Hz"]);
    let cases: Vec<Vec<&str>> = vec![
        vec!["fit", s(&file)],
        vec!["sensitivity", "--v0", "35mph", "--crush", "750mm"],
        v2v,
        vec!["check", s(&file)],
        vec![
            "ridedown",
            "--delta-v",
            "50km/h",
            "--duration",
            "80ms",
            "--slack",
            "50mm",
            "--frequency",
            "8Hz",
        ],
    ];
    for args in cases {
        // Text and JSON work, CSV is refused with the formats it has.
        sim().args(&args).assert().success();
        let mut with_csv = args.clone();
        with_csv.extend(["--format", "csv"]);
        let (code, err) = stderr_of(&with_csv);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(
            err.contains("invalid value 'csv'") && err.contains("[possible values: text, json]"),
            "{args:?}: {err}"
        );
    }
    // `evaluate` writes CSV, so it takes it.
    sim()
        .args(["evaluate", s(&file), "--format", "csv"])
        .assert()
        .success()
        .stdout(predicate::str::starts_with("file,channel,samples"));
}

#[test]
fn options_a_command_does_not_use_are_refused() {
    let file = example("barrier_14mph_c10in_sine.csv");
    for args in [
        vec![
            "sensitivity",
            "--v0",
            "35mph",
            "--crush",
            "750mm",
            "--fire-at",
            "20ms",
        ],
        vec!["fit", s(&file), "--fire-gate", "3m/s"],
    ] {
        let (code, err) = stderr_of(&args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains("unexpected argument '--fire-"), "{err}");
    }
}

#[test]
fn cfc_classes_outside_j211_warn_and_unrealisable_ones_say_why() {
    let file = example("barrier_14mph_c10in_sine.csv");
    let warned = |cfc: &str| -> bool {
        json(&["evaluate", s(&file), "--cfc", cfc])[0]["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| {
                w.as_str().unwrap().contains(&format!(
                    "CFC {cfc} is not a class SAE J211-1 defines (60, 180, 600, 1000)"
                ))
            })
    };
    assert!(warned("6"));
    assert!(warned("90"));
    for class in ["60", "180", "600", "1000"] {
        assert!(!warned(class), "CFC {class} is a J211 class");
    }
    // At 10 kHz the design frequency 2.0775 CFC must stay below 90 % of
    // 5 kHz: the highest class is 0.9 * 5000 / 2.0775 = 2166.06.
    let (code, err) = stderr_of(&["evaluate", s(&file), "--cfc", "100000"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("CFC 100000 cannot be realised at 10000 Hz")
            && err.contains("the highest class at this rate is CFC 2166;")
            && err.contains("SAE J211-1 defines 60, 180, 600, 1000\n"),
        "{err}"
    );
    // At 1 kHz the highest is 0.9 * 500 / 2.0775 = 216.6: CFC 600 cannot
    // be realised, 60 and 180 can.
    let dir = tempfile::tempdir().unwrap();
    let slow = dir.path().join("slow.csv");
    sim()
        .args([
            "synth", "sine", "--v0", "14mph", "--crush", "10in", "--rate", "1kHz", "-o",
        ])
        .arg(&slow)
        .assert()
        .success();
    let (code, err) = stderr_of(&["evaluate", s(&slow), "--cfc", "600"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("CFC 600 cannot be realised at 1000 Hz")
            && err.contains("highest class at this rate is CFC 216;")
            && err
                .contains("SAE J211-1 defines 60, 180, 600, 1000 (of those, 60, 180 at this rate)"),
        "{err}"
    );
}

#[test]
fn scale_without_a_ratio_or_speed_names_both() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    let file = example("barrier_14mph_c10in_sine.csv");
    let (code, err) = stderr_of(&["scale", s(&file), "-o", s(&out)]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("give --mass-ratio R") && err.contains("--speed SPEED"),
        "{err}"
    );
    assert!(!err.contains("required arguments"), "{err}");
    // `--speed` alone works.
    sim()
        .args(["scale", s(&file), "--speed", "20mph", "-o", s(&out)])
        .assert()
        .success();
}

/// `sensitivity` of a barrier test: v0 35 mph, C 750 mm, tm 74 ms.
const CAMRY_LIKE_TEST: [&str; 7] = [
    "sensitivity",
    "--v0",
    "35mph",
    "--crush",
    "750mm",
    "--tm",
    "74ms",
];

#[test]
fn a_barrier_test_no_kelvin_model_has_suggests_tesw() {
    let args = CAMRY_LIKE_TEST;
    // tc/tm = C/(v0 tm) = 0.75/(15.6464 * 0.074) = 0.648, above Kelvin's
    // 2/pi = 0.637.
    let (code, err) = stderr_of(&args);
    assert_eq!(code, Some(2));
    assert!(err.contains("try --model tesw"), "{err}");
    let mut tesw = args.to_vec();
    tesw.extend(["--model", "tesw"]);
    let v = json(&tesw);
    assert_eq!(v[0]["model"], "tesw");
}

#[test]
fn a_model_given_parameters_it_does_not_take_says_which_it_takes() {
    let mut args = CAMRY_LIKE_TEST.to_vec();
    args.extend(["--model", "sine"]);
    let (code, err) = stderr_of(&args);
    assert_eq!(code, Some(2));
    assert!(
        err.contains(
            "sine is not defined by --v0 15.6464 m/s, --crush 750 mm, --tm 74 ms: it takes --v0 --crush"
        ),
        "{err}"
    );
}

#[test]
fn an_unknown_channel_lists_the_channels_that_can_be_read_one_a_line() {
    let Some(dir) = recorded("an_unknown_channel_lists_the_channels_that_can_be_read") else {
        return;
    };
    let camry = dir.join("nhtsa-10146-camry-2018-ncap/v10146.EV5");
    let (code, err) = stderr_of(&["evaluate", s(&camry), "--channel", "bogus"]);
    assert_eq!(code, Some(2));
    // The ten curves beside the header, each on its own line; not the 96
    // others of the header, whose curve files are absent.
    assert!(
        err.contains("no channel matches \"bogus\"; the channels here:\n"),
        "{err}"
    );
    for curve in [
        "001", "013", "016", "019", "020", "093", "094", "095", "099", "100",
    ] {
        assert!(err.contains(&format!("\n  {curve} ")), "{curve}: {err}");
    }
    assert!(!err.contains("002 AC 01 HDCG"), "{err}");
    assert_eq!(
        err.lines().filter(|l| l.starts_with("  ")).count(),
        10,
        "{err}"
    );
}

#[test]
fn batch_takes_a_path_given_twice_once() {
    let dir = folder_with_example();
    let d = s(dir.path());
    let out = sim().args(["batch", d, d]).output().unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.contains("1 given more than once, taken once"), "{err}");
    assert!(
        err.contains("1 files, 1 results: 1 evaluated, 0 failed"),
        "{err}"
    );
    assert_eq!(String::from_utf8(out.stdout).unwrap().lines().count(), 2);
}

#[test]
fn batch_passes_over_nhtsa_metadata_archives_with_a_note() {
    let dir = folder_with_example();
    std::fs::write(dir.path().join("v02320json.zip"), b"PK\x05\x06 not a pulse").unwrap();
    let out = sim().args(["batch", s(dir.path())]).output().unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(
        err.contains("passed over 1 NHTSA metadata archives (vNNNNNjson.zip"),
        "{err}"
    );
    assert!(err.contains("1 evaluated, 0 failed"), "{err}");
}

#[test]
fn a_folder_of_one_csv_or_tsv_reads_as_that_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("barrier_14mph_c10in_sine.csv");
    std::fs::copy(&file, dir.path().join("only.csv")).unwrap();
    std::fs::write(dir.path().join("notes.txt"), "not a pulse").unwrap();
    let folder = json(&["evaluate", s(dir.path())]);
    let direct = json(&["evaluate", s(&file)]);
    assert_eq!(folder[0]["delta_v_mps"], direct[0]["delta_v_mps"]);
    assert_eq!(folder[0]["clearances"], direct[0]["clearances"]);
    // The real Neon test: a folder that holds one NHTSA per-curve TSV.
    if let Some(rec) = recorded("a_folder_of_one_csv_or_tsv_reads_as_that_file") {
        let neon = rec.join("nhtsa-2320-neon-1996-ncap");
        let v = json(&["evaluate", s(&neon)]);
        assert_eq!(v[0]["channel"], "078");
    }
}

#[test]
fn the_batch_csv_summary_has_a_warnings_column() {
    let dir = folder_with_example();
    let out = sim()
        .args(["batch", s(dir.path()), "--cfc", "90"])
        .assert()
        .success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let mut rows = csv::Reader::from_reader(text.as_bytes());
    let header = rows.headers().unwrap().clone();
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(at("warnings"), header.len() - 1);
    let row = rows.records().next().unwrap().unwrap();
    assert_eq!(&row[at("error")], "");
    assert!(
        row[at("warnings")].contains("CFC 90 is not a class SAE J211-1 defines"),
        "{row:?}"
    );
}

#[test]
fn a_class_without_a_margin_says_so_plainly() {
    let dir = tempfile::tempdir().unwrap();
    let file = example("barrier_14mph_c10in_sine.csv");
    let matrix = dir.path().join("matrix.csv");
    std::fs::write(
        &matrix,
        format!(
            "file,mode,impact_speed_mps,class,fire_s\n{},barrier,6.25856,must,\n",
            file.display()
        ),
    )
    .unwrap();
    let out = sim().args(["score", s(&matrix)]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(1), "a missed must-fire fails");
    assert!(
        text.contains("must-fire 1: 0 on time, 0 late, 1 missed; worst margin: none (no must-fire event fired)"),
        "{text}"
    );
    assert!(
        text.contains("may-fire 0: 0 late fires; worst margin: none (no may-fire event fired)"),
        "{text}"
    );
    assert!(!text.contains("worst margin - ms"), "{text}");
}

#[test]
fn numbers_for_people_carry_no_rounding_noise() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m");
    let run = sim()
        .args(["matrix", "-o", s(&out), "--rate", "12.5kHz"])
        .assert()
        .success();
    let err = String::from_utf8(run.get_output().stderr.clone()).unwrap();
    assert!(err.contains("samples each at 12500 Hz"), "{err}");
    let event = std::fs::read_dir(out.join("events"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let text = std::fs::read_to_string(event).unwrap();
    // 1 / (1 / 12500) is 12499.999999999998 in f64.
    assert!(text.contains("# rate_hz: 12500\n"), "{}", &text[..400]);
}

#[test]
fn the_clearance_count_is_checked_by_the_core_and_named() {
    let file = example("barrier_14mph_c10in_sine.csv");
    let mut args = vec!["evaluate", s(&file)];
    for _ in 0..9 {
        args.extend(["--clearance", "100mm"]);
    }
    let (code, err) = stderr_of(&args);
    assert_eq!(code, Some(2));
    assert!(
        err.contains(
            "more clearances than the evaluator's capacity (at most 8 for any evaluator); 9 given"
        ),
        "{err}"
    );
}

#[test]
fn a_scorecard_refuses_a_second_clearance_it_would_not_use() {
    let dir = tempfile::tempdir().unwrap();
    let matrix = dir.path().join("matrix.csv");
    std::fs::write(
        &matrix,
        format!(
            "file,mode,impact_speed_mps,class,fire_s\n{},barrier,6.25856,must,0.01\n",
            example("barrier_14mph_c10in_sine.csv").display()
        ),
    )
    .unwrap();
    let (code, err) = stderr_of(&[
        "score",
        s(&matrix),
        "--clearance",
        "127mm",
        "--clearance",
        "200mm",
    ]);
    assert_eq!(code, Some(2));
    assert!(err.contains("--clearance given 2 times"), "{err}");
    sim()
        .args(["score", s(&matrix), "--clearance", "127mm"])
        .assert()
        .success();
}

#[test]
fn reading_options_without_a_file_or_for_every_vehicle_are_refused() {
    let (code, err) = stderr_of(&[
        "sensitivity",
        "--v0",
        "35mph",
        "--crush",
        "750mm",
        "--cfc",
        "60",
        "--channel",
        "x",
    ]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("sensitivity: --cfc, --channel say how to read a FILE, and none is given"),
        "{err}"
    );
    let file = example("barrier_14mph_c10in_sine.csv");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    for args in [
        vec!["sensitivity", s(&file), "--vehicle", "all"],
        vec![
            "scale",
            s(&file),
            "--speed",
            "20mph",
            "-o",
            s(&out),
            "--vehicle",
            "all",
        ],
    ] {
        let (code, err) = stderr_of(&args);
        assert_eq!(code, Some(2), "{args:?}");
        assert!(
            err.contains("reads one record: give --vehicle N, not all"),
            "{err}"
        );
    }
}

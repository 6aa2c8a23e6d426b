//! Issue 20's input rules: a per-event requirement (`clearance_m`,
//! `inflation_s` in the matrix), `matrix --from` refusing or warning on a
//! test that is not a full-width rigid barrier test and naming each
//! event's model, a `fire_s` beyond the record's end, and a no-fire file's
//! `v0_mps: 0`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rttf_core::models::{Esw, PulseModel};
use rttf_core::units::G0;
use serde_json::Value;

mod common;
use common::{recorded, sim};

/// Writes `model` as a canonical CSV, 10 kHz for 200 ms, with `header`.
fn write_model(dir: &Path, name: &str, model: &dyn PulseModel, header: &str) -> PathBuf {
    let mut s = format!("{header}time_s,accel_g\n");
    for i in 0..2000 {
        let t = i as f64 * 1e-4;
        let _ = writeln!(s, "{t:.4},{}", -model.sampled_decel(t) / G0);
    }
    let path = dir.join(name);
    std::fs::write(&path, s).unwrap();
    path
}

fn lines(out: &[u8]) -> Vec<Value> {
    String::from_utf8(out.to_vec())
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// A row's own `clearance_m` / `inflation_s` give its RTTF: an ESW of 20 g
/// (8 m/s) judged for 127 mm / 30 ms (the options), 100 mm / 30 ms and
/// 100 mm / 20 ms has the closed form's RTTF for each, and the report says
/// where each value came from.
#[test]
fn each_event_is_judged_by_its_own_requirement() {
    let dir = tempfile::tempdir().unwrap();
    let esw = Esw::new(8.0, 64.0 / (2.0 * 20.0 * G0)).unwrap();
    write_model(dir.path(), "mild.csv", &esw, "# v0_mps: 8\n");
    let matrix = dir.path().join("matrix.csv");
    std::fs::write(
        &matrix,
        "file,mode,impact_speed_mps,class,clearance_m,inflation_s,fire_s\n\
         mild.csv,barrier,8,must,,,0.001\n\
         mild.csv,barrier,8,must,0.1,,0.001\n\
         mild.csv,barrier,8,must,0.1,0.02,0.001\n",
    )
    .unwrap();
    let out = sim()
        .arg("score")
        .arg(&matrix)
        .args(["--format", "json"])
        .output()
        .unwrap();
    let v = lines(&out.stdout);
    let cases = [
        (0.127, 0.030, "options", "options"),
        (0.100, 0.030, "matrix", "options"),
        (0.100, 0.020, "matrix", "matrix"),
    ];
    for (e, (c, tf, cs, is)) in v.iter().zip(cases) {
        // Constant deceleration A = 196.1 m/s^2: t = sqrt(2 c / A).
        let hand = (2.0 * c / (20.0 * G0)).sqrt() - tf;
        assert!((hand - esw.required_time_to_fire(c, tf).unwrap()).abs() < 1e-12);
        let rttf = e["rttf_s"].as_f64().unwrap();
        assert!((rttf - hand).abs() < 0.05e-3, "{e}: {rttf} vs {hand}");
        assert_eq!(e["clearance_m"].as_f64(), Some(c));
        assert_eq!(e["inflation_s"].as_f64(), Some(tf));
        assert_eq!(
            (
                e["clearance_source"].as_str(),
                e["inflation_source"].as_str()
            ),
            (Some(cs), Some(is))
        );
    }
    let text = sim().arg("score").arg(&matrix).output().unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(text.contains("requirement per event"), "{text}");
    assert!(
        text.contains("127mm 30ms")
            && text.contains("100mm* 30ms")
            && text.contains("100mm* 20ms*"),
        "{text}"
    );
    // A bad value names the file, the line and the column.
    std::fs::write(
        &matrix,
        "file,mode,impact_speed_mps,class,clearance_m\nmild.csv,barrier,8,must,\nmild.csv,barrier,8,must,12\n",
    )
    .unwrap();
    let out = sim().arg("score").arg(&matrix).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!(
            "{}:3: column clearance_m: 12: at least one clearance",
            matrix.display()
        )),
        "{err}"
    );
}

/// A `fire_s` beyond the record's end (15, ms typed as s) is an error
/// naming the matrix line; one inside it is scored.
#[test]
fn a_fire_time_beyond_the_record_is_an_error_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let esw = Esw::new(8.0, 64.0 / (2.0 * 20.0 * G0)).unwrap();
    write_model(dir.path(), "mild.csv", &esw, "# v0_mps: 8\n");
    let matrix = dir.path().join("matrix.csv");
    std::fs::write(
        &matrix,
        "file,mode,impact_speed_mps,class,fire_s\nmild.csv,barrier,8,must,0.015\nmild.csv,barrier,8,must,15\n",
    )
    .unwrap();
    let out = sim().arg("score").arg(&matrix).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!(
            "{}:3: column fire_s: 15 s is beyond the end of the record (0.1999 s",
            matrix.display()
        )),
        "{err}"
    );
    // The last sample's time is still a fire time.
    std::fs::write(
        &matrix,
        "file,mode,impact_speed_mps,class,fire_s\nmild.csv,barrier,8,must,0.1999\n",
    )
    .unwrap();
    let out = sim().arg("score").arg(&matrix).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `# v0_mps: 0` in a misuse file means no impact speed: the matrix is
/// scored (it was refused whole with "impact speed must be positive").
#[test]
fn a_zero_impact_speed_in_a_no_fire_file_means_none() {
    let dir = tempfile::tempdir().unwrap();
    let blow = Esw::new(1.0, 1.0 / (2.0 * 10.0 * G0)).unwrap();
    write_model(dir.path(), "blow.csv", &blow, "# v0_mps: 0\n");
    let matrix = dir.path().join("matrix.csv");
    std::fs::write(
        &matrix,
        "file,mode,impact_speed_mps,class\nblow.csv,misuse,0,no\n",
    )
    .unwrap();
    let out = sim()
        .arg("score")
        .arg(&matrix)
        .args(["--algorithm", "combined", "--format", "json"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(lines(&out.stdout)[0]["verdict"], "ok");
    // A negative one is still an error.
    write_model(dir.path(), "blow.csv", &blow, "# v0_mps: -1\n");
    let out = sim()
        .arg("score")
        .arg(&matrix)
        .args(["--algorithm", "combined"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("impact speed must be positive (or 0"));
}

/// `matrix --from`: the Camry's EV5 (an NCAP full-width rigid barrier test,
/// `TSTCFN VTB`, load-cell barrier) is taken, its angled event named as
/// the test's Kelvin fit; the same test said to be vehicle-to-vehicle is
/// refused; the IIHS small-overlap CSV, whose file does not say its test
/// type, is taken with a warning, and its angle named as the default
/// vehicle's.
#[test]
fn matrix_from_checks_the_test_type_and_names_each_model() {
    let Some(data) = recorded("matrix_from_checks_the_test_type_and_names_each_model") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let camry = data.join("nhtsa-10146-camry-2018-ncap/v10146.EV5");
    let out = sim()
        .args(["matrix", "-o"])
        .arg(dir.path().join("camry"))
        .arg("--from")
        .arg(&camry)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
    let m = std::fs::read_to_string(dir.path().join("camry/matrix.csv")).unwrap();
    let angle = m.lines().find(|l| l.contains("angle30")).unwrap();
    assert!(angle.contains("model: the Kelvin fit of"), "{angle}");
    let barrier = m.lines().find(|l| l.contains("barrier_35mph")).unwrap();
    assert!(barrier.contains("v10146.EV5 scaled by speed"), "{barrier}");
    // The same test, its header edited to vehicle-to-vehicle (a copy in a
    // temporary folder, never in the repository).
    let copy = dir.path().join("v2v");
    std::fs::create_dir_all(&copy).unwrap();
    for f in std::fs::read_dir(camry.parent().unwrap()).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, copy.join(f.file_name().unwrap())).unwrap();
    }
    let header = std::fs::read_to_string(&camry).unwrap();
    assert!(header.contains("|NCA|VTB|"));
    std::fs::write(
        copy.join("v10146.EV5"),
        header.replace("|NCA|VTB|", "|NCA|VTV|"),
    )
    .unwrap();
    let out = sim()
        .args(["matrix", "-o"])
        .arg(dir.path().join("refused"))
        .arg("--from")
        .arg(copy.join("v10146.EV5"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("not a full-width rigid barrier test (test configuration TSTCFN VTV"),
        "{err}"
    );
    assert!(!dir.path().join("refused/matrix.csv").exists());
    // The IIHS small overlap: a CSV that does not say what test it is.
    let iihs = data.join("iihs_CEP1705_2017_honda_accord_small_overlap_passenger_ACXD.csv");
    let out = sim()
        .args(["matrix", "-o"])
        .arg(dir.path().join("iihs"))
        .arg("--from")
        .arg(&iihs)
        .args(["--from-v0", "64kmh"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("does not say its test type"), "{err}");
    let m = std::fs::read_to_string(dir.path().join("iihs/matrix.csv")).unwrap();
    let angle = m.lines().find(|l| l.contains("angle30")).unwrap();
    assert!(
        angle.contains("model: the default vehicle") || angle.contains("model: the Kelvin fit"),
        "{angle}"
    );
}

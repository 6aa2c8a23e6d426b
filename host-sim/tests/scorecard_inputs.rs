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

/// `rttf-sim score MATRIX ARGS...`.
fn score_out(matrix: &Path, args: &[&str]) -> std::process::Output {
    sim().arg("score").arg(matrix).args(args).output().unwrap()
}

/// The JSON lines of `score MATRIX --format json ARGS...`, which must
/// succeed.
fn score_json(matrix: &Path, args: &[&str]) -> Vec<Value> {
    let out = score_out(matrix, &[&["--format", "json"], args].concat());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    lines(&out.stdout)
}

/// The first clearance of `evaluate FILE --format json ARGS...`.
fn evaluate_clearance(file: &Path, args: &[&str]) -> Value {
    let out = sim()
        .arg("evaluate")
        .arg(file)
        .args(["--format", "json"])
        .args(args)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    lines(&out.stdout)[0]["clearances"][0].clone()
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

/// The `occupant` column: a belted row's RTTF is the closed form of a
/// spring with no slack under a constant deceleration `A`,
/// `x = A/w^2 (1 - cos w t)`, so `t = acos(1 - c w^2 / A) / w`, and equals
/// `evaluate --occupant ... --format json`'s `rttf_belted_s` on the same
/// file; a blank cell takes `--occupant`; the report names each row's
/// occupant and its source.
#[test]
fn each_event_is_judged_for_its_own_occupant() {
    let dir = tempfile::tempdir().unwrap();
    // 20 g from 10 m/s: the vehicle stops at 51 ms.
    let a = 20.0 * G0;
    let esw = Esw::new(10.0, 100.0 / (2.0 * a)).unwrap();
    let file = write_model(dir.path(), "hard.csv", &esw, "# v0_mps: 10\n");
    let belted = "belted:slack=0mm,frequency=5Hz";
    let matrix = dir.path().join("matrix.csv");
    std::fs::write(
        &matrix,
        format!(
            "file,mode,impact_speed_mps,class,occupant,fire_s\n\
             hard.csv,barrier,10,must,,0.001\n\
             hard.csv,barrier,10,must,\"{belted}\",0.001\n\
             hard.csv,barrier,10,must,unbelted,0.001\n"
        ),
    )
    .unwrap();
    let belted_rttf = |occupant: &str| {
        evaluate_clearance(&file, &["--occupant", occupant])["rttf_belted_s"]
            .as_f64()
            .unwrap()
    };
    let w = 2.0 * std::f64::consts::PI * 5.0;
    let hand_belted = (1.0 - 0.127 * w * w / a).acos() / w - 0.030;
    let hand_free = (2.0 * 0.127 / a).sqrt() - 0.030;
    // The crossing is before the stop, where the closed form holds.
    assert!(hand_belted + 0.030 < 10.0 / a);
    let from_evaluate = belted_rttf(belted);
    assert!(
        (from_evaluate - hand_belted).abs() < 0.05e-3,
        "{from_evaluate} vs {hand_belted}"
    );
    let v = score_json(&matrix, &[]);
    let rttf = |e: &Value| e["rttf_s"].as_f64().unwrap();
    assert!((rttf(&v[0]) - hand_free).abs() < 0.05e-3, "{}", v[0]);
    assert_eq!(rttf(&v[1]), from_evaluate, "{}", v[1]);
    assert!((rttf(&v[2]) - hand_free).abs() < 0.05e-3);
    assert!(rttf(&v[1]) > rttf(&v[0]) + 0.002, "the belt holds it back");
    let sources: Vec<(&str, &str)> = v[..3]
        .iter()
        .map(|e| {
            (
                e["occupant"].as_str().unwrap(),
                e["occupant_source"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        sources,
        [
            ("unbelted", "options"),
            ("belted:slack=0m,frequency=5Hz,damping=0", "matrix"),
            ("unbelted", "matrix")
        ]
    );
    // Blank takes --occupant; a row's own cell still wins.
    let other = "belted:slack=0mm,frequency=5Hz,damping=0.3";
    let v = score_json(&matrix, &["--occupant", other]);
    assert_eq!(rttf(&v[0]), belted_rttf(other));
    assert_eq!(v[0]["occupant_source"], "options");
    assert_eq!(rttf(&v[1]), from_evaluate);
    assert!((rttf(&v[2]) - hand_free).abs() < 0.05e-3);
    // Text and CSV say which requirement applied.
    let text = String::from_utf8(score_out(&matrix, &[]).stdout).unwrap();
    assert!(
        [
            "127mm 30ms unbelted",
            "127mm 30ms belted:slack=0m,frequency=5Hz,damping=0*",
            "127mm 30ms unbelted*"
        ]
        .iter()
        .all(|r| text.lines().any(|l| l.ends_with(&format!("  {r}")))),
        "{text}"
    );
    let html = dir.path().join("card.html");
    let out = score_out(&matrix, &["--html", html.to_str().unwrap()]);
    assert!(out.status.success());
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("<th>event file, <span class=\"req\">requirement</span></th>"));
    for r in ["unbelted", "belted*", "unbelted*"] {
        let cell = format!("<br><span class=\"req\">127mm 30ms {r}</span></td>");
        assert!(page.contains(&cell), "{cell}");
    }
    assert!(page.contains("<code>belted:slack=0m,frequency=5Hz,damping=0</code> (lines 3)."));
    let csv = String::from_utf8(score_out(&matrix, &["--format", "csv"]).stdout).unwrap();
    let mut rows = csv.lines();
    assert!(rows.next().unwrap().ends_with(",occupant,occupant_source"));
    assert!(
        rows.nth(1)
            .unwrap()
            .ends_with(",\"belted:slack=0m,frequency=5Hz,damping=0\",matrix"),
        "{csv}"
    );
}

/// A bad `occupant` cell, or a `dummy:` on a file without that dummy, is an
/// error naming the matrix, the line and the column; a no-fire row's
/// `dummy:` must parse but is not resolved (no requirement, no RTTF).
#[test]
fn bad_occupants_name_the_matrix_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let esw = Esw::new(8.0, 64.0 / (2.0 * 20.0 * G0)).unwrap();
    write_model(dir.path(), "mild.csv", &esw, "# v0_mps: 8\n");
    let matrix = dir.path().join("matrix.csv");
    let score = |rows: &str, extra: &[&str]| {
        let header = "file,mode,impact_speed_mps,class,occupant,fire_s";
        std::fs::write(&matrix, format!("{header}\n{rows}")).unwrap();
        score_out(&matrix, extra)
    };
    let name = matrix.display().to_string();
    for (rows, line, what) in [
        (
            "mild.csv,barrier,8,must,,0.001\nmild.csv,barrier,8,must,strapped,0.001\n",
            3,
            "occupant \"strapped\": expected `unbelted`",
        ),
        (
            "mild.csv,barrier,8,must,\"belted:slack=5mm,frequency=200Hz\",0.001\n",
            2,
            "frequency",
        ),
        ("mild.csv,barrier,2,no,dummy:rear,\n", 2, "occupant dummy: "),
        (
            "mild.csv,barrier,8,must,dummy:driver,0.001\n",
            2,
            "mild.csv: occupant dummy:driver:chest: ",
        ),
    ] {
        let out = score(rows, &[]);
        assert_eq!(out.status.code(), Some(2), "{rows}");
        let err = String::from_utf8_lossy(&out.stderr);
        let at = format!("{name}:{line}: column occupant: ");
        assert!(err.contains(&at) && err.contains(what), "{err}");
    }
    // The same dummy from --occupant: the error says so.
    let out = score(
        "mild.csv,barrier,8,must,,0.001\n",
        &["--occupant", "dummy:driver"],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!(
            "{name}:2: column occupant: mild.csv: occupant dummy:driver"
        )) && err.contains("(the command's --occupant)"),
        "{err}"
    );
    // A no-fire row: parsed, not resolved, no RTTF; scored.
    std::fs::write(
        &matrix,
        "file,mode,impact_speed_mps,class,occupant,fire_s\n\
         mild.csv,barrier,2,no,dummy:passenger,\nmild.csv,barrier,8,must,,0.001\n",
    )
    .unwrap();
    let v = score_json(&matrix, &[]);
    assert_eq!(v[0]["rttf_s"], Value::Null, "{}", v[0]);
    assert_eq!(v[0]["occupant"], "dummy:passenger:chest");
    assert_eq!(v[0]["verdict"], "ok");
    assert!(v[1]["rttf_s"].as_f64().is_some());
}

/// On the Camry's own test, a row's `dummy:driver` and a row's `belted:`
/// with the identified values give `evaluate`'s `rttf_belted_s`.
#[test]
fn camry_rows_take_the_dummy_and_the_belted_occupant() {
    let Some(data) = recorded("camry_rows_take_the_dummy_and_the_belted_occupant") else {
        return;
    };
    let camry = data.join("nhtsa-10146-camry-2018-ncap/v10146.EV5");
    let dir = tempfile::tempdir().unwrap();
    let matrix = dir.path().join("matrix.csv");
    let belted = "belted:slack=0mm,frequency=7.85Hz";
    std::fs::write(
        &matrix,
        format!(
            "file,mode,impact_speed_mps,class,occupant,fire_s\n\
             {c},barrier,15.6,must,dummy:driver,0.001\n\
             {c},barrier,15.6,must,\"{belted}\",0.001\n",
            c = camry.display()
        ),
    )
    .unwrap();
    let v = score_json(&matrix, &[]);
    for (e, occupant) in v.iter().zip(["dummy:driver", belted]) {
        let c = evaluate_clearance(&camry, &["--v0", "15.6m/s", "--occupant", occupant]);
        let want = c["rttf_belted_s"].as_f64().unwrap();
        assert_eq!(e["rttf_s"].as_f64(), Some(want), "{occupant}: {e}");
        // Later than free flight's (the belt holds the occupant back).
        assert!(want > c["rttf_s"].as_f64().unwrap(), "{occupant}");
    }
}

/// FNV-1a (64 bit) of the files' bytes, in order.
fn fnv1a(files: &[PathBuf]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for f in files {
        for b in std::fs::read(f).unwrap() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// `matrix.csv` then `events/*.csv` by name.
fn matrix_files(dir: &Path) -> Vec<PathBuf> {
    let mut events: Vec<PathBuf> = std::fs::read_dir(dir.join("events"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    events.sort();
    [vec![dir.join("matrix.csv")], events].concat()
}

/// `matrix --requirement unbelted` writes the matrix as it was before the
/// requirement per event, byte for byte (the digest of the files the
/// previous release wrote); `field` (the default) writes the same event
/// files and the same rows with an `occupant` column and the header's
/// sources: unbelted to 25 mph and at 30 deg, belted at 30 and 35 mph and
/// the ODB, none for no-fire events.
#[test]
fn the_standard_matrix_follows_field_practice_or_reproduces_the_unbelted_one() {
    let dir = tempfile::tempdir().unwrap();
    let (unbelted, field) = (dir.path().join("unbelted"), dir.path().join("field"));
    for (out, extra) in [
        (&unbelted, &["--requirement", "unbelted"][..]),
        (&field, &[]),
    ] {
        let ok = sim()
            .arg("matrix")
            .arg("-o")
            .arg(out)
            .args(extra)
            .output()
            .unwrap();
        assert!(
            ok.status.success(),
            "{}",
            String::from_utf8_lossy(&ok.stderr)
        );
    }
    let files = matrix_files(&unbelted);
    assert_eq!(files.len(), 21);
    assert_eq!(
        fnv1a(&files),
        0xd3e2_f1dd_0026_89fc,
        "the unbelted matrix changed"
    );
    // The event files are the same under both.
    let field_files = matrix_files(&field);
    assert_eq!(fnv1a(&files[1..]), fnv1a(&field_files[1..]));
    let text = std::fs::read_to_string(&field_files[0]).unwrap();
    let old = std::fs::read_to_string(&files[0]).unwrap();
    let comments: Vec<&str> = text.lines().filter(|l| l.starts_with('#')).collect();
    assert_eq!(comments.len(), 3);
    assert!(comments[1].contains("FMVSS 208") && comments[1].contains("NCAP"));
    assert!(comments[2].contains("an assumption") && comments[2].contains("7.847 Hz"));
    // Each row is the old one with its occupant inserted before the note.
    let rows = |t: &str| -> Vec<Vec<String>> {
        csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_reader(t.as_bytes())
            .records()
            .map(|r| r.unwrap().iter().map(String::from).collect())
            .collect()
    };
    let belted = "belted:slack=0m,frequency=7.85Hz,damping=0";
    for (new, old) in rows(&text).iter().zip(rows(&old)) {
        let mut without = new.clone();
        let occupant = without.remove(4);
        assert_eq!(without, old);
        let (mode, speed, class) = (&new[1], new[2].parse::<f64>().unwrap(), &new[3]);
        let want = match (mode.as_str(), class.as_str()) {
            (_, "no") => "",
            ("odb", _) => belted,
            ("barrier", _) if speed > 25.5 * rttf_core::units::MPH => belted,
            _ => "unbelted",
        };
        assert_eq!(occupant, want, "{new:?}");
    }
    let count = |o: &str| rows(&text).iter().filter(|r| r[4] == o).count();
    assert_eq!((count(belted), count("unbelted"), count("")), (3, 10, 7));
    // Scored, the 35 mph event's RTTF is the belted occupant's on its file
    // (25.87 ms, docs/method.md 8.1), against free flight's 18.64 ms.
    // (window fails some events: exit 1, the report still printed)
    let scored = |m: &Path| {
        let args = ["--algorithm", "window", "--format", "json"];
        lines(&score_out(m, &args).stdout)
    };
    let scores = scored(&field_files[0]);
    let b35 = scores
        .iter()
        .find(|e| e["file"] == "events/barrier_35mph.csv")
        .unwrap();
    let file = field.join("events/barrier_35mph.csv");
    let c = evaluate_clearance(&file, &["--v0", "15.6464m/s", "--occupant", belted]);
    let rttf = b35["rttf_s"].as_f64().unwrap();
    assert_eq!(Some(rttf), c["rttf_belted_s"].as_f64());
    assert!((rttf - 0.02587).abs() < 0.005e-3, "{rttf}");
    let free = c["rttf_s"].as_f64().unwrap();
    assert!((free - 0.01864).abs() < 0.005e-3, "{free}");
    let old_scores = scored(&files[0]);
    assert_eq!(old_scores[11]["rttf_s"].as_f64(), Some(free));
}

//! The findings of trying the outputs as a new user (issue: the review
//! report), each fixed and held here: a malformed ISO-MME channel code, plot
//! files that shared a stem, plot scales that hid the point.

use std::path::Path;

use assert_cmd::Command;

fn sim() -> Command {
    Command::cargo_bin("rttf-sim").unwrap()
}

/// An ISO-MME test of one ESW channel (`synth`), its code replaced by
/// `code`, and `extra` header lines added to its channel file.
fn iso_test(dir: &Path, code: &str, extra: &str) -> std::path::PathBuf {
    let mme = dir.join("t.mme");
    sim()
        .args([
            "synth",
            "esw",
            "--delta-v",
            "15m/s",
            "--duration",
            "80ms",
            "-o",
        ])
        .arg(&mme)
        .assert()
        .success();
    for f in ["Channel/t.chn", "Channel/t.001"] {
        let p = dir.join(f);
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains("10VEHCCG0000ACX0"));
        let mut text = text.replace("10VEHCCG0000ACX0", code);
        if f.ends_with(".001") {
            text = text.replacen("Unit ", &format!("{extra}Unit "), 1);
        }
        std::fs::write(&p, text).unwrap();
    }
    mme
}

#[test]
fn malformed_iso_mme_code_is_named_and_its_own_fields_used() {
    let dir = tempfile::tempdir().unwrap();
    // 18 characters: two fine-location characters too many.
    let bad = "10VEHC0000CG00ACXP";
    let mme = iso_test(dir.path(), bad, "");
    let out = sim().arg("evaluate").arg(&mme).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!err.contains("no acceleration channel"), "{err}");
    assert!(
        err.contains(&format!("malformed code {bad}: 18 characters, not 16")),
        "{err}"
    );

    // With `Dimension: AC` and `Direction: X` in its own header, the
    // channel is read as an x acceleration, with a warning.
    let dir = tempfile::tempdir().unwrap();
    let mme = iso_test(
        dir.path(),
        bad,
        "Dimension                   :AC\nDirection                   :X\n",
    );
    let out = sim()
        .arg("evaluate")
        .arg(&mme)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let e: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(e["channel"], bad);
    let warnings = e["warnings"].to_string();
    assert!(
        warnings.contains("malformed code") && warnings.contains("Dimension AC, Direction X"),
        "{warnings}"
    );
    // The synth ESW: dv 15 m/s (the record's own).
    assert!((e["delta_v_mps"].as_f64().unwrap() - 15.0).abs() < 0.01);

    // A well-formed code is read as before, without the warning.
    let dir = tempfile::tempdir().unwrap();
    let mme = iso_test(dir.path(), "10VEHCCG0000ACX0", "");
    let out = sim().arg("evaluate").arg(&mme).output().unwrap();
    assert!(out.status.success());
    assert!(!String::from_utf8(out.stdout).unwrap().contains("malformed"));
}

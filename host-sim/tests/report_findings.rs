//! The findings of trying the outputs as a new user (issue: the review
//! report), each fixed and held here: a malformed ISO-MME channel code, plot
//! files that shared a stem, plot scales that hid the point.

use std::path::Path;

mod common;
use common::{V2V_TWO_FRONTS, sim};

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

/// The numbers written as text in an SVG by plotters (each `<text ...>`
/// element's content is on the line after it).
fn svg_numbers(svg: &str) -> Vec<f64> {
    let lines: Vec<&str> = svg.lines().collect();
    lines
        .windows(2)
        .filter(|w| w[0].trim_start().starts_with("<text"))
        .filter_map(|w| w[1].trim().parse::<f64>().ok())
        .collect()
}

#[test]
fn plots_of_files_that_share_a_stem_are_all_written() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    std::fs::create_dir_all(&a).unwrap();
    std::fs::create_dir_all(&b).unwrap();
    for (folder, dv) in [(&a, "14m/s"), (&b, "10m/s")] {
        for name in ["pulse.csv", "pulse.ev5"] {
            sim()
                .args(["synth", "sine", "--delta-v", dv, "--duration", "90ms", "-o"])
                .arg(folder.join(name))
                .assert()
                .success();
        }
    }
    let plots = dir.path().join("plots");
    // Same stem, two extensions; the same names in two folders.
    let out = sim()
        .arg("evaluate")
        .args([
            a.join("pulse.csv"),
            a.join("pulse.ev5"),
            b.join("pulse.csv"),
            b.join("pulse.ev5"),
        ])
        .arg("--plot")
        .arg(&plots)
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    let mut wrote: Vec<&str> = err.lines().filter(|l| l.contains("wrote")).collect();
    assert_eq!(wrote.len(), 4, "{err}");
    wrote.sort_unstable();
    wrote.dedup();
    assert_eq!(wrote.len(), 4, "{err}");
    assert_eq!(std::fs::read_dir(&plots).unwrap().count(), 4);
    // A batch over both folders writes four more (none overwritten).
    let batch = dir.path().join("batch");
    sim()
        .arg("batch")
        .arg(&a)
        .arg(&b)
        .arg("--plot")
        .arg(&batch)
        .assert()
        .success();
    assert_eq!(std::fs::read_dir(&batch).unwrap().count(), 4);
}

#[test]
fn plot_scales_show_the_clearances_and_the_cfc60_pulse() {
    let dir = tempfile::tempdir().unwrap();
    // A 25 g half sine with +-150 g of noise: unfiltered, it swamps the
    // pulse; its dynamic crush (about 500 mm) would stretch the
    // displacement panel to 1000 mm.
    let pulse = dir.path().join("noisy.csv");
    sim()
        .args([
            "synth",
            "halfsine",
            "--delta-v",
            "13m/s",
            "--duration",
            "80ms",
            "--noise",
            "50g",
            "--pre",
            "20ms",
            "-o",
        ])
        .arg(&pulse)
        .assert()
        .success();
    let plots = dir.path().join("plots");
    sim()
        .arg("evaluate")
        .arg(&pulse)
        .arg("--plot")
        .arg(&plots)
        .assert()
        .success();
    let only = std::fs::read_dir(&plots)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let svg = std::fs::read_to_string(only).unwrap();
    let numbers = svg_numbers(&svg);
    let (lo, hi) = numbers
        .iter()
        .fold((0.0_f64, 0.0_f64), |(a, b), &x| (a.min(x), b.max(x)));
    // The displacement axis stops at 1.6 x 127 mm (ticks to 200); the
    // time axis at 1.5 tm + 5 ms (under 150 ms).
    assert!(numbers.contains(&200.0) && hi < 210.0, "{numbers:?}");
    // The pulse axis is the CFC 60 trace's and the models' (under 60 g),
    // not the noise's (150 g).
    assert!(
        lo >= -60.0 && numbers.iter().take(8).all(|x| x.abs() <= 60.0),
        "{numbers:?}"
    );
    assert!(svg.contains("the unfiltered trace is clipped"));
}

/// The text elements of a plotters SVG (content on the line after each).
fn svg_texts(svg: &str) -> Vec<String> {
    let lines: Vec<&str> = svg.lines().collect();
    lines
        .windows(2)
        .filter(|w| w[0].trim_start().starts_with("<text"))
        .map(|w| w[1].trim().to_string())
        .collect()
}

#[test]
fn fit_plot_has_distinct_colours_and_the_clearance() {
    let dir = tempfile::tempdir().unwrap();
    let pulse = dir.path().join("k.csv");
    sim()
        .args([
            "synth", "kelvin", "--v0", "35mph", "--crush", "600mm", "--tm", "75ms", "-o",
        ])
        .arg(&pulse)
        .assert()
        .success();
    let plots = dir.path().join("plots");
    sim()
        .arg("fit")
        .arg(&pulse)
        .args(["--clearance", "127mm", "--plot"])
        .arg(&plots)
        .assert()
        .success();
    let svg = std::fs::read_to_string(plots.join("k_fit.svg")).unwrap();
    assert!(svg_texts(&svg).iter().any(|t| t == "clearance 127.0 mm"));
    // Nine fits, each its own colour, any two at least 80 apart (RGB).
    let mut colours: Vec<(i32, i32, i32)> = rttf_sim::plot::PALETTE
        .iter()
        .map(|c| (i32::from(c.0), i32::from(c.1), i32::from(c.2)))
        .collect();
    colours.truncate(9);
    for &(r, g, b) in &colours {
        assert!(svg.contains(&format!("stroke=\"#{r:02X}{g:02X}{b:02X}\"")));
    }
    for (i, a) in colours.iter().enumerate() {
        for b in &colours[i + 1..] {
            let d = f64::from((a.0 - b.0).pow(2) + (a.1 - b.1).pow(2) + (a.2 - b.2).pow(2)).sqrt();
            assert!(d > 80.0, "{a:?} {b:?}: {d}");
        }
    }
}

#[test]
fn v2v_plot_names_masses_speed_and_rttf_values() {
    let dir = tempfile::tempdir().unwrap();
    let args = V2V_TWO_FRONTS;
    let out = sim()
        .args(args)
        .args(["--format", "json", "--plot"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let svg = std::fs::read_to_string(dir.path().join("v2v.svg")).unwrap();
    let texts = svg_texts(&svg);
    assert!(
        texts
            .iter()
            .any(|t| t.contains("m1 1500 kg, m2 1000 kg, closing speed 16.67 m/s (60.0 km/h)")),
        "{texts:?}"
    );
    for (j, v) in json["vehicles"].as_array().unwrap().iter().enumerate() {
        let c = &v["clearances"][0];
        let want = format!(
            "vehicle {} RTTF {:.1} ms (127 mm at {:.1} ms)",
            j + 1,
            c["rttf_s"].as_f64().unwrap() * 1e3,
            c["t_clearance_s"].as_f64().unwrap() * 1e3
        );
        assert!(texts.contains(&want), "{want} not in {texts:?}");
    }
}

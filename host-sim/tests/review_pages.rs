//! `fit --html` and `v2v --html`: one self-contained page each, holding the
//! numbers of the same run's JSON output as the page formats them. (The
//! test report and the scorecard page are checked in a real browser in
//! `browser.rs`.)

use rttf_sim::review::format::Quantity;
use serde_json::Value;

mod common;
use common::repo;
use common::{V2V_TWO_FRONTS, sim};

fn self_contained(html: &str) {
    for bad in ["http:", "https:", "<script", "<link", "src=", "@import"] {
        assert!(!html.contains(bad), "{bad} in the page");
    }
}

#[test]
fn fit_page_holds_each_fit() {
    let dir = tempfile::tempdir().unwrap();
    let pulse = repo().join("examples/pulses/kelvin_35mph_c600mm_tm75ms.csv");
    let page = dir.path().join("fit.html");
    sim()
        .arg("fit")
        .arg(&pulse)
        .arg("--html")
        .arg(&page)
        .assert()
        .success();
    let out = sim()
        .arg("fit")
        .arg(&pulse)
        .args(["--format", "json"])
        .output()
        .unwrap();
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    let html = std::fs::read_to_string(&page).unwrap();
    self_contained(&html);
    let fits = json["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 10);
    for f in fits {
        let model = f["model"].as_str().unwrap();
        assert!(html.contains(&format!("<td>{model}</td>")), "{model}");
        for (key, q) in [
            ("rms_delta_v_mps", Quantity::Speed),
            ("rms_sled_m", Quantity::Length),
        ] {
            let text = q.text(f[key].as_f64().unwrap());
            assert!(html.contains(&format!(">{text}<")), "{model} {key} {text}");
        }
        let rttf = Quantity::Time.text(f["clearances"][0]["rttf_s"].as_f64().unwrap());
        assert!(html.contains(&format!(">{rttf}<")), "{model} RTTF {rttf}");
        // The ISO/TS 18571 ratings, pulse and dv, as the JSON has them.
        for curve in ["pulse", "delta_v"] {
            let g = &f["rating"][curve];
            let text = format!(
                ">{:.3} {}<",
                g["overall"].as_f64().unwrap(),
                g["grade"].as_str().unwrap()
            );
            assert!(html.contains(&text), "{model} {curve} {text}");
        }
    }
    assert_eq!(html.matches("<svg").count(), 2);
}

#[test]
fn v2v_page_holds_both_vehicles() {
    let dir = tempfile::tempdir().unwrap();
    let args = V2V_TWO_FRONTS;
    let page = dir.path().join("v2v.html");
    sim().args(args).arg("--html").arg(&page).assert().success();
    let out = sim()
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    let html = std::fs::read_to_string(&page).unwrap();
    self_contained(&html);
    assert!(html.contains("1500 kg and 1000 kg at 16.667 m/s closing"));
    for v in json["vehicles"].as_array().unwrap() {
        for (key, q) in [
            ("delta_v_mps", Quantity::Speed),
            ("peak_decel_mps2", Quantity::Accel),
            ("crush_m", Quantity::Length),
            ("barrier_restitution", Quantity::Ratio),
        ] {
            let text = q.text(v[key].as_f64().unwrap());
            assert!(html.contains(&format!(">{text}<")), "{key} {text}");
        }
        let rttf = Quantity::Time.text(v["clearances"][0]["rttf_s"].as_f64().unwrap());
        assert!(html.contains(&format!("RTTF {rttf}")), "RTTF {rttf}");
    }
    assert_eq!(html.matches("<svg").count(), 3);
}

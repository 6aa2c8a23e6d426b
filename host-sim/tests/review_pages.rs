//! `fit --html` and `v2v --html`: one self-contained page each, holding the
//! numbers of the same run's JSON output as the page formats them; and the
//! test report with `--occupant` (the belted occupant's numbers of
//! `evaluate --occupant ... --format json` on the page), and without it
//! (the page as it was before the option). (The test report and the
//! scorecard page are checked in a real browser in `browser.rs`.)

use std::fmt::Write as _;
use std::path::Path;

use rttf_sim::review::format::Quantity;
use serde_json::Value;

mod common;
use common::{V2V_TWO_FRONTS, has_number, recorded, sim};
use common::{json, repo};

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

/// `rttf-sim report ARGS -o PAGE` run in `dir` (so that the page names the
/// files as given), and the page.
fn report_in(dir: &Path, args: &[&str]) -> String {
    let out = tempfile::tempdir().unwrap();
    let page = out.path().join("report.html");
    sim()
        .current_dir(dir)
        .arg("report")
        .args(args)
        .arg("-o")
        .arg(&page)
        .assert()
        .success();
    std::fs::read_to_string(&page).unwrap()
}

/// The page with its head's command line and the version made fixed.
fn fixed_head(html: &str) -> String {
    let start = html.find("Command: ").unwrap() + "Command: ".len();
    let end = start + html[start..].find('<').unwrap();
    format!("{}(the command line){}", &html[..start], &html[end..]).replace(
        &format!("rttf-sim {} (", env!("CARGO_PKG_VERSION")),
        "rttf-sim VERSION (",
    )
}

/// Without `--occupant` (and with `--occupant unbelted`) the report is,
/// byte for byte, the page `report` wrote before the option existed
/// (`fixtures/report/`, written then; only the command line and version
/// are made fixed), and names no belted occupant.
#[test]
fn report_without_occupant_is_the_page_it_was() {
    let dir = repo().join("host-sim/tests/fixtures/csv");
    let want = std::fs::read_to_string(
        repo().join("host-sim/tests/fixtures/report/halfsine_2khz_unbelted.html"),
    )
    .unwrap();
    let args = [
        "halfsine_2khz.csv",
        "--clearance",
        "5mm",
        "--clearance",
        "20mm",
        "--fire-at",
        "12ms",
    ];
    let plain = report_in(&dir, &args);
    let unbelted = report_in(&dir, &[&args[..], &["--occupant", "unbelted"]].concat());
    assert_eq!(fixed_head(&plain), want);
    assert_eq!(fixed_head(&unbelted), want);
    assert!(!plain.contains("belted RTTF") && !plain.contains("The belted occupant"));
    // The check can fail: the page with a restraint is another page.
    let belted = report_in(
        &dir,
        &[&args[..], &["--occupant", "belted:slack=5mm,frequency=8Hz"]].concat(),
    );
    assert_ne!(fixed_head(&belted), want);
}

/// The belted numbers of one `evaluate --occupant ... --format json`
/// result missing from `html`: each clearance's row of the belted table
/// (every column as the page writes it) and the occupant summary's numbers.
fn belted_missing(e: &Value, html: &str) -> Vec<String> {
    let text = |v: &Value, key: &str| {
        v[key]
            .as_f64()
            .map_or_else(|| "–".to_string(), |x| Quantity::of_key(key).text(x))
    };
    let mut gone = Vec::new();
    for c in e["clearances"].as_array().unwrap() {
        // The belted keys of a clearance are the table's.
        let belted = c
            .as_object()
            .unwrap()
            .keys()
            .filter(|k| k.contains("belted") || k.as_str() == "contact_velocity_mps")
            .count();
        assert_eq!(belted, 5, "{c}");
        let mut row = String::new();
        for k in [
            "clearance_m",
            "t_clearance_s",
            "t_belted_s",
            "rttf_s",
            "rttf_belted_s",
            "rttf_belted_known_step",
            "margin_belted_s",
            "v_contact_mps",
            "contact_velocity_mps",
        ] {
            let _ = write!(row, "<td class=\"n\">{}</td>", text(c, k));
        }
        if !html.contains(&format!("<tr>{row}</tr>")) {
            gone.push(row);
        }
        // The travel plot's markers.
        for (key, label) in [("t_belted_s", "belted "), ("rttf_belted_s", "belted RTTF ")] {
            if c[key].is_number() {
                let marker = format!("{label}{} ms</text>", text(c, key));
                if !html.contains(&marker) {
                    gone.push(marker);
                }
            }
        }
    }
    let o = &e["occupant"];
    let keys = [
        "slack_m",
        "frequency_hz",
        "damping",
        "t_contact_s",
        "peak_decel_mps2",
        "t_peak_s",
        "ridedown_efficiency",
    ];
    // Every number of the occupant is one of these (a new key fails here).
    let mut all: Vec<&str> = o.as_object().unwrap().keys().map(String::as_str).collect();
    all.sort_unstable();
    let mut want = [&keys[..], &["model"]].concat();
    want.sort_unstable();
    assert_eq!(all, want);
    for key in keys {
        if o[key].is_number() && !has_number(html, &text(o, key)) {
            gone.push(format!("{key} {}", text(o, key)));
        }
    }
    for (key, at) in [
        ("t_contact_s", ""),
        ("peak_decel_mps2", ""),
        ("t_peak_s", "at "),
    ] {
        if !o[key].is_number() {
            continue;
        }
        let cell = format!(">{at}{}<", text(o, key));
        let cell = if at.is_empty() {
            cell
        } else {
            format!("{} ms<", &cell[..cell.len() - 1])
        };
        if !html.contains(&cell) {
            gone.push(cell);
        }
    }
    gone
}

/// The report and `evaluate --format json` with the same options: every
/// belted number of the JSON on the page, the check able to fail, and the
/// occupant named in the head, the provenance, the table and the plot.
fn assert_belted_page(dir: &Path, files: &[&str], options: &[&str], head: &str) -> (String, Value) {
    let html = report_in(dir, &[files, options].concat());
    let e = json(&[&["evaluate"], files, options].concat())
        .pop()
        .unwrap();
    // evaluate runs in the current directory: the files are absolute.
    assert!(e["occupant"].is_object(), "{e}");
    let gone = belted_missing(&e, &html);
    assert!(gone.is_empty(), "not on the page: {gone:#?}");
    let mut wrong = e.clone();
    let c = &mut wrong["clearances"][0];
    c["t_belted_s"] = (c["t_belted_s"].as_f64().unwrap() + 1.234e-3).into();
    assert_eq!(
        belted_missing(&wrong, &html).len(),
        2,
        "t_belted off by 1.234 ms"
    );
    let mut wrong = e.clone();
    wrong["occupant"]["ridedown_efficiency"] =
        (e["occupant"]["ridedown_efficiency"].as_f64().unwrap() + 0.0123).into();
    assert_eq!(
        belted_missing(&wrong, &html).len(),
        1,
        "efficiency off by 0.0123"
    );
    // Belted and free flight are two answers here, not one number twice.
    let c = &e["clearances"][0];
    assert_ne!(
        Quantity::Time.text(c["t_belted_s"].as_f64().unwrap()),
        Quantity::Time.text(c["t_clearance_s"].as_f64().unwrap())
    );
    let head = rttf_sim::review::format::esc(head);
    assert!(html.contains(&head), "head: {head}");
    assert!(!html.contains("The classic criterion"));
    let model = e["occupant"]["model"].as_str().unwrap();
    assert!(html.contains(&format!(
        "<th>occupant</th><td class=\"w\">--occupant {model}: "
    )));
    assert!(html.contains("<i class=\"s0\"></i>free flight (record)</span>"));
    assert!(html.contains("<i class=\"s2\"></i>belted occupant"));
    // Its travel is the plot's second line: one path more than without.
    let plain = report_in(dir, files);
    assert_eq!(
        html.matches("<path class=\"s2\"").count(),
        plain.matches("<path class=\"s2\"").count() + 1
    );
    (html, e)
}

/// A shipped example with `belted:slack=5mm,frequency=8Hz`, two clearances
/// (the belted occupant reaches the second one never) and `--fire-at`.
#[test]
fn report_shows_the_belted_occupant_of_an_example() {
    let file = repo().join("examples/pulses/kelvin_35mph_c600mm_tm75ms.csv");
    let file = file.to_str().unwrap();
    let (html, e) = assert_belted_page(
        &repo(),
        &[file],
        &[
            &["--occupant", "belted:slack=5mm,frequency=8Hz"][..],
            &common::TWO_CLEARANCES_FIRE_AT,
        ]
        .concat(),
        "the belted occupant's travel relative to the vehicle (--occupant belted: slack 5.0 mm, frequency 8.000 Hz, damping ratio 0.000), the requirement the core computes",
    );
    assert!(e["clearances"][1]["t_belted_s"].is_null());
    assert!(e["clearances"][0]["margin_belted_s"].is_number());
    assert!(html.contains("<h4>The belted occupant beside free flight</h4>"));
}

/// The Camry with `dummy:driver`: its parameters, and where they came from:
/// the identification `rttf-sim occupant` prints on the same test.
#[test]
fn report_shows_the_dummy_occupant_on_the_camry() {
    let Some(dir) = recorded("report_shows_the_dummy_occupant_on_the_camry") else {
        return;
    };
    let camry = dir.join("nhtsa-10146-camry-2018-ncap/v10146.EV5");
    let camry = camry.to_str().unwrap();
    let (html, _) = assert_belted_page(
        &repo(),
        &[camry],
        &["--occupant", "dummy:driver"],
        "the belted occupant's travel relative to the vehicle (--occupant dummy:driver:chest: the restraint identified from each test's own dummy",
    );
    let id = &json(&["occupant", camry])[0];
    let from = format!(
        "identified from the driver dummy's chest channel {} against the vehicle pulse {}: fitted from 0 to {} ms, RMS {} mm",
        id["channel"].as_str().unwrap(),
        id["vehicle_channel"].as_str().unwrap(),
        Quantity::Time.text(id["until_s"].as_f64().unwrap()),
        Quantity::Length.text(id["rms_m"].as_f64().unwrap())
    );
    assert!(html.contains(&from), "{from}");
    assert!(html.contains("<h4>The belted occupant (dummy:driver:chest) beside free flight</h4>"));
}

/// The belted travel the plot draws is the core's restrained occupant's,
/// integrated in the same pass: it first reaches the clearance at the
/// sample the core reports its crossing at; free flight has none.
#[test]
fn the_belted_trace_crosses_where_the_core_says() {
    let file = repo().join("examples/pulses/kelvin_35mph_c600mm_tm75ms.csv");
    let pulse =
        || rttf_sim::evaluate::load(&file, &rttf_sim::input::ReadOptions::default()).unwrap();
    let options = rttf_sim::evaluate::EvalOptions {
        occupant: "belted:slack=5mm,frequency=8Hz".parse().unwrap(),
        ..Default::default()
    };
    let (e, tr) = rttf_sim::evaluate::evaluate_with_traces(pulse(), &options, true).unwrap();
    assert_eq!(tr.belted_travel_m.len(), tr.t_s.len());
    let c = e.clearances[0].clearance_m;
    let t = e.clearances[0].belted.unwrap().t_belted_s.unwrap();
    let k = tr.belted_travel_m.iter().position(|&x| x >= c).unwrap();
    let h = tr.t_s[1] - tr.t_s[0];
    assert!(
        tr.t_s[k] - h <= t + 1e-9 && t <= tr.t_s[k] + 1e-9,
        "{t} vs {}",
        tr.t_s[k]
    );
    // Not free flight's.
    assert!(tr.belted_travel_m[k] < tr.travel_m[k]);
    let (_, plain) = rttf_sim::evaluate::evaluate_with_traces(
        pulse(),
        &rttf_sim::evaluate::EvalOptions::default(),
        true,
    )
    .unwrap();
    assert!(plain.belted_travel_m.is_empty());
}

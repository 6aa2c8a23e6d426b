//! A vehicle-to-vehicle EV5 test at 12.5 kHz (`DELT` 80 us), made up here:
//! two vehicles, each with a CG accelerometer and a dummy's head channel,
//! and halfsine pulses whose velocity changes are known by hand
//! (`dv = 2/pi A T` for a halfsine of amplitude `A` over `T`).

use std::fmt::Write as _;
use std::path::Path;

use rttf_core::units::G0;

mod common;
use common::{json, sim};

const T: f64 = 0.08; // pulse length, s
const RATE: f64 = 12_500.0;

/// Writes `V2V.EV5` and its curves: vehicle 1 (CG 20 g, head 40 g),
/// vehicle 2 (CG 30 g, head 50 g), from -10 ms to 150 ms.
fn write_test(dir: &Path) {
    let h = 1.0 / RATE;
    let (nfp, nlp) = (-125_i64, 1875_i64);
    let curve = |amp_g: f64| {
        let mut s = String::new();
        for k in nfp..=nlp {
            let t = k as f64 * h;
            let a = if (0.0..=T).contains(&t) {
                -amp_g * (std::f64::consts::PI * t / T).sin()
            } else {
                0.0
            };
            let _ = writeln!(s, "{t:.6}\t{a:.9}");
        }
        s
    };
    let mut header = String::from(
        "# made up for rttf's tests: not a real test\n----- EV5 -----\n----- TEST -----\n",
    );
    header.push_str("V5|RTTF V2V FIXTURE|VEHICLE|01/JAN/2024|RTTF|NONE|V2V|RES|VTV|CON|DRY|20|OTH|OTH|100.0|0|0|0|4|MADE UP\n");
    header.push_str("----- VEHICLE -----\n");
    for (n, speed) in [(1, "50.0"), (2, "50.0")] {
        let _ = writeln!(header, "{n}{}|{speed}|", "|".repeat(40));
    }
    header.push_str("----- INSTRUMENTATION -----\n");
    let mut curno = 0;
    for veh in [1, 2] {
        for (loc, att, desc, amp) in [
            (
                "01",
                "HDCG",
                "DRIVER HEAD X",
                20.0 + 10.0 * f64::from(veh) + 20.0,
            ),
            ("NA", "VECG", "VEHICLE CG X", 10.0 + 10.0 * f64::from(veh)),
        ] {
            curno += 1;
            let _ = writeln!(
                header,
                "{veh}|{curno}|AC|{loc}|{att}|XG|SEC|G'S|2800|MADE UP|01/JAN/2024|1000|1|50.0|{nfp}|{nlp}|80|AM|P|{desc}"
            );
            std::fs::write(dir.join(format!("V2V.{curno:03}")), curve(amp)).unwrap();
        }
    }
    header.push_str("----- END -----\n");
    std::fs::write(dir.join("V2V.EV5"), header).unwrap();
}

fn halfsine_dv(amp_g: f64) -> f64 {
    2.0 / std::f64::consts::PI * amp_g * G0 * T
}

#[test]
fn each_vehicle_is_read_on_its_own() {
    let tmp = tempfile::tempdir().unwrap();
    write_test(tmp.path());
    let ev5 = tmp.path().join("V2V.EV5");
    let ev5 = ev5.to_str().unwrap();
    let one = &json(&["evaluate", ev5])[0];
    assert_eq!(one["vehicle"], 1);
    assert_eq!(one["channel"], "002 AC NA VECG XG");
    assert_eq!(one["channel_place"], "vehicle-cg");
    assert_eq!(one["sample_rate_hz"].as_f64().unwrap().round(), RATE);
    let two = &json(&["evaluate", ev5, "--vehicle", "2"])[0];
    assert_eq!(two["channel"], "004 AC NA VECG XG");
    // Each vehicle's own VEHSPD (50 km/h), not the closing speed (100).
    assert!(
        (two["v0_mps"].as_f64().unwrap() - 50.0 / 3.6).abs() < 1e-12,
        "{two}"
    );
    for (e, amp) in [(one, 20.0), (two, 30.0)] {
        let dv = e["delta_v_mps"].as_f64().unwrap();
        // The first-order hold of a sampled halfsine: dv within 1e-5.
        assert!(
            (dv / halfsine_dv(amp) - 1.0).abs() < 1e-5,
            "{dv} vs {}",
            halfsine_dv(amp)
        );
    }
    // `--vehicle all`: one result per vehicle, in order.
    let all = json(&["evaluate", ev5, "--vehicle", "all"]);
    assert_eq!(all.len(), 2);
    assert_eq!(all[0]["vehicle"], 1);
    assert_eq!(all[1]["vehicle"], 2);
    assert_eq!(all[1]["delta_v_mps"], two["delta_v_mps"]);
}

#[test]
fn batch_vehicle_all_gives_a_row_per_vehicle() {
    let tmp = tempfile::tempdir().unwrap();
    write_test(tmp.path());
    let out = sim()
        .args(["batch", tmp.path().to_str().unwrap(), "--vehicle", "all"])
        .assert()
        .success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let stderr = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(
        stderr.contains("1 files, 2 results: 2 evaluated, 0 failed"),
        "{stderr}"
    );
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let headers = rdr.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 2);
    for (row, (veh, amp)) in rows.iter().zip([(1, 20.0), (2, 30.0)]) {
        assert_eq!(row[col("vehicle")], veh.to_string());
        let dv: f64 = row[col("delta_v_mps")].parse().unwrap();
        assert!((dv / halfsine_dv(amp) - 1.0).abs() < 1e-5);
        assert_eq!(&row[col("channel_description")], "VEHICLE CG X");
    }
    // A vehicle the test does not have is an error that lists its vehicles.
    sim()
        .args([
            "evaluate",
            tmp.path().join("V2V.EV5").to_str().unwrap(),
            "--vehicle",
            "3",
        ])
        .assert()
        .code(2)
        .stderr(predicates::str::contains(
            "no vehicle 3 in this test (its vehicles: 1, 2)",
        ));
}

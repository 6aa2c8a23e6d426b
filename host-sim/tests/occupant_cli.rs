//! `--occupant`: the belted occupant through `evaluate` (text and JSON),
//! held on the shared Camry (NHTSA 10146, curve 093) against a Runge–Kutta
//! integration of the tension-only restraint written here; the option on
//! every evaluating command; the unbelted output unchanged; the errors.

use rttf_core::units::G0;
use serde_json::Value;

mod common;
use common::{columns, json, recorded, sim};

const CAMRY: &str = "nhtsa-10146-camry-2018-ncap/v10146.EV5";

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// What the independent integration finds.
struct Reference {
    t_cross: Option<f64>,
    u_cross: f64,
    peak: f64,
    eta: f64,
}

/// RK4 on `s'' = d(t) - a_o`, `a_o = max(w^2 x + c u, 0)` for `x = s - slack
/// > 0`, else 0 (the tension-only restraint of docs/method.md 5.1), `d` the
/// deceleration held linear between the curve's samples from `t = 0`, 40
/// sub-steps a sample; the first crossing of `delta` interpolated linearly;
/// the efficiency `integral a_o max(v0 - dv, 0) dt / (v0^2/2)` by trapezoid.
fn rk4(points: &[(f64, f64)], slack: f64, f_hz: f64, zeta: f64, delta: f64, v0: f64) -> Reference {
    let p: Vec<(f64, f64)> = points
        .iter()
        .filter(|&&(t, _)| t >= -1e-9)
        .map(|&(t, g)| (t, -g * G0))
        .collect();
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let (w2, c) = (w * w, 2.0 * zeta * w);
    let pull = |s: f64, u: f64| {
        let x = s - slack;
        if x > 0.0 {
            (w2 * x + c * u).max(0.0)
        } else {
            0.0
        }
    };
    let (mut s, mut u, mut dv) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut r = Reference {
        t_cross: None,
        u_cross: 0.0,
        peak: 0.0,
        eta: 0.0,
    };
    let m = 40;
    for win in p.windows(2) {
        let ((ta, da), (tb, db)) = (win[0], win[1]);
        let h = (tb - ta) / f64::from(m);
        let d = |t: f64| da + (db - da) * (t - ta) / (tb - ta);
        for k in 0..m {
            let t = ta + f64::from(k) * h;
            let acc = |t: f64, s: f64, u: f64| d(t) - pull(s, u);
            let (k1s, k1u) = (u, acc(t, s, u));
            let (k2s, k2u) = (
                u + 0.5 * h * k1u,
                acc(t + 0.5 * h, s + 0.5 * h * k1s, u + 0.5 * h * k1u),
            );
            let (k3s, k3u) = (
                u + 0.5 * h * k2u,
                acc(t + 0.5 * h, s + 0.5 * h * k2s, u + 0.5 * h * k2u),
            );
            let (k4s, k4u) = (u + h * k3u, acc(t + h, s + h * k3s, u + h * k3u));
            let s_b = s + h / 6.0 * (k1s + 2.0 * k2s + 2.0 * k3s + k4s);
            let u_b = u + h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
            let dv_b = dv + 0.5 * h * (d(t) + d(t + h));
            let (a_a, a_b) = (pull(s, u), pull(s_b, u_b));
            r.eta += 0.5 * h * (a_a * (v0 - dv).max(0.0) + a_b * (v0 - dv_b).max(0.0));
            r.peak = r.peak.max(a_b);
            if r.t_cross.is_none() && s_b >= delta {
                let q = (delta - s) / (s_b - s);
                r.t_cross = Some(t + q * h);
                r.u_cross = u + q * (u_b - u);
            }
            (s, u, dv) = (s_b, u_b, dv_b);
        }
    }
    r.eta /= 0.5 * v0 * v0;
    r
}

/// The check: the Camry's vehicle pulse with a pretensioned belt
/// (slack 0) of 7.8 Hz, undamped and damped, against RK4; the belted
/// requirement later than free flight's, which is unchanged.
#[test]
fn camry_belted_agrees_with_a_runge_kutta_integration() {
    let Some(dir) = recorded("camry_belted_agrees_with_a_runge_kutta_integration") else {
        return;
    };
    let file = dir.join(CAMRY);
    let curve = columns(&dir.join("nhtsa-10146-camry-2018-ncap/v10146.093"));
    let free = &json(&["evaluate", file.to_str().unwrap()])[0];
    for (spec, zeta) in [
        ("belted:slack=0mm,frequency=7.8Hz", 0.0),
        ("belted:slack=0mm,frequency=7.8Hz,damping=0.2", 0.2),
    ] {
        let e = &json(&["evaluate", file.to_str().unwrap(), "--occupant", spec])[0];
        let c = &e["clearances"][0];
        let o = &e["occupant"];
        let v0 = f(&e["v0_mps"]);
        let r = rk4(&curve, 0.0, 7.8, zeta, 0.127, v0);
        let t = f(&c["t_belted_s"]);
        let t_ref = r.t_cross.unwrap();
        eprintln!(
            "{spec}: t_belted {:.3} ms (RK4 {:.3} ms), free {:.3} ms, contact velocity {:.3} m/s, \
             peak {:.1} g at {:.2} ms, efficiency {:.3}",
            t * 1e3,
            t_ref * 1e3,
            f(&c["t_clearance_s"]) * 1e3,
            f(&c["contact_velocity_mps"]),
            f(&o["peak_decel_mps2"]) / G0,
            f(&o["t_peak_s"]) * 1e3,
            f(&o["ridedown_efficiency"])
        );
        assert!(
            (t - t_ref).abs() < 2.0e-5,
            "{spec}: {t} s against RK4 {t_ref} s"
        );
        assert!((f(&c["rttf_belted_s"]) - (t - 0.030)).abs() < 1e-6);
        assert!(
            (f(&c["contact_velocity_mps"]) - r.u_cross).abs() < 2.0e-3,
            "{spec}"
        );
        let peak = f(&o["peak_decel_mps2"]);
        assert!(
            (peak - r.peak).abs() < 5e-3 * r.peak,
            "{spec}: peak {peak} against {}",
            r.peak
        );
        let eta = f(&o["ridedown_efficiency"]);
        assert!(
            (eta - r.eta).abs() < 2e-3,
            "{spec}: efficiency {eta} against {}",
            r.eta
        );
        // Free flight beside it is the unbelted evaluation's, bit for bit.
        assert_eq!(c["t_clearance_s"], free["clearances"][0]["t_clearance_s"]);
        assert_eq!(c["rttf_s"], free["clearances"][0]["rttf_s"]);
        assert!(t > f(&c["t_clearance_s"]) + 5e-3, "{spec}");
        assert_eq!(o["model"], "belted");
        assert_eq!(f(&o["frequency_hz"]), 7.8);
        assert_eq!(f(&o["slack_m"]), 0.0);
        assert_eq!(f(&o["damping"]), zeta);
    }
    // The text report shows the belted section.
    let out = sim()
        .args([
            "evaluate",
            file.to_str().unwrap(),
            "--occupant",
            "belted:slack=0mm,frequency=7.8Hz",
        ])
        .assert()
        .success();
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(
        text.contains("occupant           belted: slack 0.0 mm, frequency 7.8 Hz"),
        "{text}"
    );
    assert!(text.contains("RTTF belted"), "{text}");
}

fn example() -> String {
    common::repo()
        .join("examples/pulses/kelvin_35mph_c600mm_tm75ms.csv")
        .to_str()
        .unwrap()
        .to_string()
}

/// Without `--occupant` (or with `unbelted`) the JSON has no occupant key,
/// and is the same line either way.
#[test]
fn unbelted_output_has_no_occupant_keys() {
    let file = example();
    let plain = sim()
        .args(["evaluate", &file, "--format", "json"])
        .assert()
        .success();
    let unbelted = sim()
        .args([
            "evaluate",
            &file,
            "--format",
            "json",
            "--occupant",
            "unbelted",
        ])
        .assert()
        .success();
    let a = String::from_utf8_lossy(&plain.get_output().stdout).to_string();
    assert_eq!(a, String::from_utf8_lossy(&unbelted.get_output().stdout));
    for key in [
        "occupant",
        "t_belted_s",
        "rttf_belted_s",
        "contact_velocity_mps",
    ] {
        assert!(!a.contains(&format!("\"{key}\"")), "{key} in {a}");
    }
}

/// An infinite slack is free flight: the belted figures equal free flight's.
#[test]
fn infinite_slack_is_free_flight() {
    let file = example();
    let e = &json(&[
        "evaluate",
        &file,
        "--occupant",
        "belted:slack=1000m,frequency=8Hz",
    ])[0];
    let c = &e["clearances"][0];
    assert_eq!(c["t_belted_s"], c["t_clearance_s"]);
    assert_eq!(c["rttf_belted_s"], c["rttf_s"]);
    assert_eq!(
        c["contact_velocity_mps"]
            .as_f64()
            .map(|v| (v * 1e3).round()),
        c["v_contact_mps"].as_f64().map(|v| (v * 1e3).round())
    );
    assert_eq!(e["occupant"]["t_contact_s"], Value::Null);
}

/// The option is on every command that evaluates for an RTTF.
#[test]
fn the_option_is_on_every_evaluating_command() {
    for cmd in [
        "evaluate",
        "batch",
        "check",
        "score",
        "calibrate",
        "replay",
        "report",
    ] {
        let out = sim().args([cmd, "--help"]).assert().success();
        let help = String::from_utf8_lossy(&out.get_output().stdout).to_string();
        assert!(help.contains("--occupant <SPEC>"), "{cmd}: {help}");
    }
}

/// Bad specs, and a dummy in a file without one, are clear errors.
#[test]
fn bad_occupants_are_clear_errors() {
    let file = example();
    let out = sim()
        .args([
            "evaluate",
            &file,
            "--occupant",
            "belted:slack=5mm,frequency=300Hz",
        ])
        .assert()
        .failure();
    let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        err.contains("restraint frequency must be finite, 0.5 to 100 Hz"),
        "{err}"
    );
    let out = sim()
        .args(["evaluate", &file, "--occupant", "dummy:driver:chest"])
        .assert()
        .failure();
    let err = String::from_utf8_lossy(&out.get_output().stderr).to_string();
    assert!(
        err.contains("occupant dummy:driver:chest: ")
            && err.contains("kelvin_35mph_c600mm_tm75ms.csv"),
        "a CSV has no dummy; the file is named: {err}"
    );
}

/// `dummy:driver` takes the restraint `rttf-sim occupant` identifies on the
/// same test, and evaluates the vehicle pulse with it as `belted:` with
/// those parameters does.
#[test]
fn dummy_driver_is_the_identified_restraint_on_the_camry() {
    let Some(dir) = recorded("dummy_driver_is_the_identified_restraint") else {
        return;
    };
    let camry = dir.join(CAMRY);
    let camry = camry.to_str().unwrap();
    let id = &json(&["occupant", camry])[0];
    let dummy = &json(&["evaluate", camry, "--occupant", "dummy:driver"])[0];
    let occ = &dummy["occupant"];
    assert_eq!(occ["model"], "dummy:driver:chest", "{occ}");
    // The core holds the restraint in f32: the identified values, rounded so.
    for (key, idk) in [("slack_m", "slack_m"), ("frequency_hz", "frequency_hz")] {
        let (a, b) = (f(&occ[key]), f(&id[idk]));
        assert!(
            (a - b).abs() <= 1e-6 * b.abs().max(1e-3),
            "{key}: {a} vs {b}"
        );
    }
    let spec = format!(
        "belted:slack={}m,frequency={}Hz",
        f(&id["slack_m"]),
        f(&id["frequency_hz"])
    );
    let belted = &json(&["evaluate", camry, "--occupant", &spec])[0];
    let (a, b) = (
        &dummy["clearances"][0]["t_belted_s"],
        &belted["clearances"][0]["t_belted_s"],
    );
    assert!((f(a) - f(b)).abs() < 1e-6, "{a} vs {b}");
    // The belted requirement is later than free flight's, as the issue
    // measured (about 12 ms on this test).
    let free = f(&dummy["clearances"][0]["t_clearance_s"]);
    assert!(f(a) > free + 0.005, "belted {a} vs free {free}");
}

//! `rttf-sim occupant` and `rttf_sim::occupant`: the dummy's measured
//! travel, the restraint fit, the report, against values computed here
//! independently: a trapezoid double integration of the curve files read by
//! hand, a Runge–Kutta integration of the tension-only restrained occupant
//! on the same first-order hold, and a CFC 180 written from SAE J211's
//! formulas.

mod common;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use common::{json, recorded, sim};
use rttf_sim::occupant::{IdentifyOptions, fit_restraint, identify};

const G0: f64 = 9.80665;

/// `time<TAB>value` lines.
fn curve(path: &Path) -> (Vec<f64>, Vec<f64>) {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let mut it = l.split_whitespace().map(|x| x.parse::<f64>().ok());
            Some((it.next()??, it.next()??))
        })
        .unzip()
}

/// The Camry's vehicle pulse (curve 093) and driver chest x (013) from
/// time zero, m/s^2 (SAE J211), and the period.
fn camry(dir: &Path) -> (f64, Vec<f64>, Vec<f64>) {
    let test = dir.join("nhtsa-10146-camry-2018-ncap");
    let (t, v) = curve(&test.join("v10146.093"));
    let (t2, o) = curve(&test.join("v10146.013"));
    assert_eq!(t, t2);
    let h = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let zero = t.iter().position(|&x| x > -0.5 * h).unwrap();
    assert!(t[zero].abs() < 1e-9);
    let si = |x: &[f64]| x[zero..].iter().map(|g| g * G0).collect::<Vec<_>>();
    (h, si(&v), si(&o))
}

/// Trapezoid double integral of `x` from rest.
fn trapezoid_travel(x: &[f64], h: f64) -> Vec<f64> {
    let (mut v, mut s) = (0.0, 0.0);
    let mut out = vec![0.0];
    for k in 1..x.len() {
        let v_new = v + 0.5 * h * (x[k - 1] + x[k]);
        s += 0.5 * h * (v + v_new);
        v = v_new;
        out.push(s);
    }
    out
}

/// First time `s` reaches `level`, linear between samples.
fn linear_crossing(s: &[f64], h: f64, level: f64) -> Option<f64> {
    let k = s.iter().position(|&x| x >= level)?;
    Some(if k == 0 {
        0.0
    } else {
        (k - 1) as f64 * h + h * (level - s[k - 1]) / (s[k] - s[k - 1])
    })
}

/// The tension-only restrained occupant integrated by RK4 at `h/sub` on the
/// deceleration `decel` held linear between samples: travel and pull at
/// each sample, the crossing of each level, the peak pull, the ridedown
/// efficiency.
struct Rk4 {
    travel: Vec<f64>,
    pull: Vec<f64>,
    crossings: Vec<Option<f64>>,
    peak: f64,
    efficiency: Option<f64>,
}

fn rk4(
    decel: &[f64],
    h: f64,
    (slack, f, zeta): (f64, f64, f64),
    levels: &[f64],
    v0: Option<f64>,
) -> Rk4 {
    let sub = 20;
    let w = 2.0 * std::f64::consts::PI * f;
    let pull = |s: f64, u: f64| {
        let x = s - slack;
        if x > 0.0 {
            (w * w * x + 2.0 * zeta * w * u).max(0.0)
        } else {
            0.0
        }
    };
    let dt = h / f64::from(sub);
    let (mut s, mut u, mut dv) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut out = Rk4 {
        travel: vec![0.0],
        pull: vec![0.0],
        crossings: vec![None; levels.len()],
        peak: 0.0,
        efficiency: None,
    };
    let mut energy = 0.0;
    for k in 1..decel.len() {
        let (da, db) = (decel[k - 1], decel[k]);
        let d = |tau: f64| da + (db - da) * tau / h;
        for j in 0..sub {
            let t0 = f64::from(j) * dt;
            let rhs = |tau: f64, s: f64, u: f64| (u, d(tau) - pull(s, u));
            let (k1s, k1u) = rhs(t0, s, u);
            let (k2s, k2u) = rhs(t0 + 0.5 * dt, s + 0.5 * dt * k1s, u + 0.5 * dt * k1u);
            let (k3s, k3u) = rhs(t0 + 0.5 * dt, s + 0.5 * dt * k2s, u + 0.5 * dt * k2u);
            let (k4s, k4u) = rhs(t0 + dt, s + dt * k3s, u + dt * k3u);
            let (s_old, a_old, v_old) = (s, pull(s, u), v0.map(|v| (v - dv).max(0.0)));
            s += dt / 6.0 * (k1s + 2.0 * k2s + 2.0 * k3s + k4s);
            u += dt / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
            dv += 0.5 * dt * (d(t0) + d(t0 + dt));
            let a = pull(s, u);
            out.peak = out.peak.max(a);
            if let (Some(v0), Some(v_old)) = (v0, v_old) {
                energy += 0.5 * dt * (a_old * v_old + a * (v0 - dv).max(0.0));
            }
            let t = (k - 1) as f64 * h + t0;
            for (c, &level) in out.crossings.iter_mut().zip(levels) {
                if c.is_none() && s >= level {
                    *c = Some(t + dt * (level - s_old) / (s - s_old));
                }
            }
        }
        out.travel.push(s);
        out.pull.push(pull(s, u));
    }
    out.efficiency = v0.map(|v| energy / (0.5 * v * v));
    out
}

/// SAE J211-1 CFC filter (its Appendix C formulas), forward then backward
/// with the first and last samples held before and after.
fn cfc_j211(x: &[f64], h: f64, cfc: f64) -> Vec<f64> {
    let wd = 2.0 * std::f64::consts::PI * cfc * 2.0775;
    let wa = (wd * h / 2.0).tan();
    let r2 = std::f64::consts::SQRT_2;
    let den = 1.0 + r2 * wa + wa * wa;
    let a0 = wa * wa / den;
    let (a1, a2) = (2.0 * a0, a0);
    let b1 = -2.0 * (wa * wa - 1.0) / den;
    let b2 = (-1.0 + r2 * wa - wa * wa) / den;
    let pass = |x: &[f64]| -> Vec<f64> {
        let (mut x1, mut x2, mut y1, mut y2) = (x[0], x[0], x[0], x[0]);
        x.iter()
            .map(|&x0| {
                let y0 = a0 * x0 + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2;
                (x2, x1, y2, y1) = (x1, x0, y1, y0);
                y0
            })
            .collect()
    };
    let mut y = pass(x);
    y.reverse();
    let mut y = pass(&y);
    y.reverse();
    y
}

fn camry_ev5(dir: &Path) -> PathBuf {
    dir.join("nhtsa-10146-camry-2018-ncap/v10146.EV5")
}

#[test]
fn camry_measured_travel_reaches_127_mm_as_a_trapezoid_integration_does() {
    let Some(dir) = recorded("camry_measured_travel") else {
        return;
    };
    let (h, a_v, a_o) = camry(&dir);
    let rel: Vec<f64> = a_o.iter().zip(&a_v).map(|(o, v)| o - v).collect();
    let t_indep = linear_crossing(&trapezoid_travel(&rel, h), h, 0.127).unwrap();
    let free: Vec<f64> = a_v.iter().map(|a| -a).collect();
    let t_free_indep = linear_crossing(&trapezoid_travel(&free, h), h, 0.127).unwrap();
    let out = json(&[
        "occupant",
        camry_ev5(&dir).to_str().unwrap(),
        "--until",
        "80ms",
    ]);
    let c = &out[0]["clearances"][0];
    let t = c["t_measured_s"].as_f64().unwrap();
    let t_free = c["t_free_flight_s"].as_f64().unwrap();
    assert!((t - t_indep).abs() < 3e-4, "{t} against {t_indep}");
    // The issue's figures: 59.6 ms belted, 47.4 ms free.
    assert!((t - 0.0596).abs() < 3e-4, "{t}");
    assert!(
        (t_free - t_free_indep).abs() < 1e-4,
        "{t_free} against {t_free_indep}"
    );
    assert!((t_free - 0.0474).abs() < 3e-4, "{t_free}");
    let rttf = c["rttf_measured_s"].as_f64().unwrap();
    assert!((rttf - (t - 0.030)).abs() < 1e-12);
    assert_eq!(out[0]["channel"], "013 AC 01 CHST XL  DRIVER CHEST X");
}

#[test]
fn camry_passenger_channels_are_not_in_the_download_and_the_error_names_the_curve_file() {
    let Some(dir) = recorded("camry_passenger") else {
        return;
    };
    let out = sim()
        .args([
            "occupant",
            camry_ev5(&dir).to_str().unwrap(),
            "--seat",
            "passenger",
        ])
        .assert()
        .code(2);
    let err = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    // The rule's choice is curve 059, PASSENGER CHEST X (line 79 of the
    // header); the shared download holds the driver's curves only.
    assert!(err.contains("v10146.EV5:79: names curve file"), "{err}");
    assert!(err.contains("v10146.059, which does not exist"), "{err}");
}

#[test]
fn camry_fit_to_80_ms_has_the_issues_parameters_and_checks_out_independently() {
    let Some(dir) = recorded("camry_fit") else {
        return;
    };
    let options = IdentifyOptions {
        until_s: Some(0.080),
        ..IdentifyOptions::default()
    };
    let id = identify(&camry_ev5(&dir), &options).unwrap();
    let r = &id.report;
    // The issue: about 5 mm at slack about 0 and about 7.8 Hz.
    assert!(r.rms_m < 0.008, "RMS {}", r.rms_m);
    assert!(r.slack_m < 0.002, "slack {}", r.slack_m);
    assert!((r.frequency_hz - 7.8).abs() < 0.15, "f {}", r.frequency_hz);
    assert!(r.frequency_se_hz.unwrap() > 0.0 && r.frequency_se_hz.unwrap() < 0.1);
    assert_eq!(
        (id.restraint.slack_m(), id.restraint.frequency_hz()),
        (r.slack_m as f32, r.frequency_hz as f32)
    );
    // Independently: the RK4 occupant with the reported parameters on the
    // vehicle pulse, against the trapezoid travel.
    let (h, a_v, a_o) = camry(&dir);
    let decel: Vec<f64> = a_v.iter().map(|a| -a).collect();
    let v0 = 57.09 / 3.6;
    let model = rk4(
        &decel,
        h,
        (r.slack_m, r.frequency_hz, 0.0),
        &[0.127],
        Some(v0),
    );
    let rel: Vec<f64> = a_o.iter().zip(&a_v).map(|(o, v)| o - v).collect();
    let measured = trapezoid_travel(&rel, h);
    let k = (r.until_s / h).round() as usize;
    let rms = ((0..=k)
        .map(|i| (model.travel[i] - measured[i]).powi(2))
        .sum::<f64>()
        / (k + 1) as f64)
        .sqrt();
    assert!((rms - r.rms_m).abs() < 2e-4, "{rms} against {}", r.rms_m);
    let t_model = r.clearances[0].t_model_s.unwrap();
    assert!(
        (t_model - model.crossings[0].unwrap()).abs() < 5e-5,
        "{t_model}"
    );
    let peak = r.peak_decel_model_mps2;
    assert!(
        (peak - model.peak).abs() < 5e-3 * model.peak,
        "{peak} against {}",
        model.peak
    );
    let eta = r.ridedown_efficiency.unwrap();
    assert!((eta - model.efficiency.unwrap()).abs() < 5e-3, "{eta}");
    // The measured peak at CFC 180.
    let test = dir.join("nhtsa-10146-camry-2018-ncap");
    let (t, chest_g) = curve(&test.join("v10146.013"));
    let filtered = cfc_j211(&chest_g, h, 180.0);
    let zero = t.iter().position(|&x| x > -0.5 * h).unwrap();
    let (k_peak, peak_g) = filtered[zero..]
        .iter()
        .enumerate()
        .map(|(k, g)| (k, -g))
        .fold((0, f64::MIN), |b, x| if x.1 > b.1 { x } else { b });
    let measured_peak = r.peak_decel_measured_mps2.unwrap();
    assert!(
        (measured_peak - peak_g * G0).abs() < 5e-3 * measured_peak,
        "{measured_peak} against {}",
        peak_g * G0
    );
    assert!((r.t_peak_decel_measured_s.unwrap() - k_peak as f64 * h).abs() < 2.5e-4);
}

/// A 15 m/s halfsine of 100 ms at 10 kHz, with 20 ms at rest after it.
fn halfsine() -> (f64, Vec<f64>) {
    let (h, v0, dur) = (1.0e-4, 15.0, 0.1);
    let peak = std::f64::consts::PI * v0 / (2.0 * dur);
    let d = (0..1200)
        .map(|k| {
            let t = f64::from(k) * h;
            if t < dur {
                peak * (std::f64::consts::PI * t / dur).sin()
            } else {
                0.0
            }
        })
        .collect();
    (h, d)
}

#[test]
fn the_fit_recovers_known_slack_frequency_and_damping() {
    let (h, d) = halfsine();
    let decel: Vec<f32> = d.iter().map(|&x| x as f32).collect();
    let file = Path::new("synthetic");
    for (truth, fit_damping) in [((0.04, 9.0, 0.0), false), ((0.02, 6.0, 0.3), true)] {
        let measured = rk4(&d, h, truth, &[], None).travel;
        let until = (0.09 / h) as usize;
        let fit = fit_restraint(file, &decel, h, &measured[..=until], fit_damping).unwrap();
        let r = fit.restraint;
        assert!(
            (f64::from(r.slack_m()) - truth.0).abs() < 2e-4,
            "{truth:?}: {r:?}"
        );
        assert!(
            (f64::from(r.frequency_hz()) - truth.1).abs() < 0.01,
            "{truth:?}: {r:?}"
        );
        assert!(
            (f64::from(r.damping()) - truth.2).abs() < 0.005,
            "{truth:?}: {r:?}"
        );
        assert!(fit.rms_m < 2e-5, "{truth:?}: RMS {}", fit.rms_m);
        assert!(!fit.slack_at_bound);
        let se = fit.standard_errors;
        assert!(se[0].unwrap() < 1e-4 && se[1].unwrap() < 1e-2, "{se:?}");
        assert_eq!(se[2].is_some(), fit_damping);
    }
}

/// An EV5 test written here: the halfsine as the vehicle CG (curve 001)
/// and, unless `chest` is false, the driver chest x (002) of the RK4
/// occupant with `truth`, and a driver head x (003) and pelvis x (004).
fn synthetic_ev5(dir: &Path, truth: (f64, f64, f64), chest: bool) -> PathBuf {
    let (h, d) = halfsine();
    let occ = rk4(&d, h, truth, &[], None);
    let pre = 100;
    let n = pre + d.len();
    let at = |v: &[f64], i: usize| if i < pre { 0.0 } else { v[i - pre] };
    let mut header = String::from(
        "----- EV5 -----\nEV5 ASCII|TEST\n----- TEST -----\n\
         1|SYNTHETIC OCCUPANT|VEHICLE|||NONE|S1|NCAP|VTB|CON|DRY|20|ACT|RIGID BARRIER|54|0|0|CENTER|4|X\n\
         ----- VEHICLE -----\n",
    );
    let _ = writeln!(header, "1{}|54|", "|".repeat(40));
    header.push_str("----- INSTRUMENTATION -----\n");
    let mut channels = vec![(1, "NA", "VECG", "XG", "VEHICLE CG X")];
    if chest {
        channels.push((2, "01", "CHST", "XL", "DRIVER CHEST X"));
    }
    channels.push((3, "01", "HDCG", "XL", "DRIVER HEAD X"));
    channels.push((4, "01", "PVCN", "XL", "DRIVER PELVIS X"));
    for (curve, loc, att, axis, what) in channels {
        let _ = writeln!(
            header,
            "1|{curve}|AC|{loc}|{att}|{axis}|SEC|G'S||||||54|-{pre}|{}|100|AM|P|{what}",
            n - pre - 1
        );
        let mut text = String::new();
        for i in 0..n {
            let t = (i as f64 - pre as f64) * h;
            // SAE J211: the vehicle's acceleration is -d, the chest's -pull.
            let g = if curve == 1 {
                -at(&d, i)
            } else {
                -at(&occ.pull, i)
            } / G0;
            let _ = writeln!(text, "{t:.6}\t{g:.9}");
        }
        std::fs::write(dir.join(format!("S1.{curve:03}")), text).unwrap();
    }
    header.push_str("----- END -----\n");
    let path = dir.join("S1.EV5");
    std::fs::write(&path, header).unwrap();
    path
}

#[test]
fn cli_identifies_a_synthetic_ev5_test_with_every_json_key() {
    let tmp = tempfile::tempdir().unwrap();
    let file = synthetic_ev5(tmp.path(), (0.03, 8.0, 0.0), true);
    let out = json(&["occupant", file.to_str().unwrap()]);
    let r = &out[0];
    let keys = [
        "seat",
        "segment",
        "channel",
        "slack_m",
        "frequency_hz",
        "damping",
        "slack_se_m",
        "frequency_se_hz",
        "rms_m",
        "clearances",
        "peak_decel_measured_mps2",
        "peak_decel_model_mps2",
        "ridedown_efficiency",
    ];
    for k in keys {
        assert!(r.get(k).is_some(), "no key {k}: {r}");
    }
    let c = &r["clearances"][0];
    for k in [
        "clearance_m",
        "t_measured_s",
        "t_model_s",
        "t_free_flight_s",
        "rttf_measured_s",
        "rttf_model_s",
    ] {
        assert!(c.get(k).is_some(), "no key {k}: {c}");
    }
    assert_eq!(r["seat"], "driver");
    assert_eq!(r["segment"], "chest");
    assert_eq!(r["channel"], "002 AC 01 CHST XL  DRIVER CHEST X");
    // The measured chest is the RK4 occupant's, sampled: the fit finds its
    // restraint back to the sampling error of the contact's kink.
    let slack = r["slack_m"].as_f64().unwrap();
    let f = r["frequency_hz"].as_f64().unwrap();
    assert!((slack - 0.03).abs() < 5e-4, "{slack}");
    assert!((f - 8.0).abs() < 0.03, "{f}");
    assert_eq!(r["damping"], 0.0);
    assert!(r["rms_m"].as_f64().unwrap() < 2e-4, "{r}");
    // The default window: the measured travel's maximum, at most 100 ms.
    let until = r["until_s"].as_f64().unwrap();
    assert!(until > 0.05 && until <= 0.1, "{until}");
    // The measured and model times agree; free flight is earlier.
    let (tm, tf) = (
        c["t_measured_s"].as_f64().unwrap(),
        c["t_free_flight_s"].as_f64().unwrap(),
    );
    assert!((tm - c["t_model_s"].as_f64().unwrap()).abs() < 2e-4, "{c}");
    assert!(tf < tm - 0.001, "{c}");
    // The free flight of a halfsine (15 m/s over 100 ms) reaches 127 mm
    // where s(t) = (v0 / 2)(t - sin(w t) / w) with w = pi / T does.
    let w = std::f64::consts::PI / 0.1;
    let s = |t: f64| 0.5 * 15.0 * (t - (w * t).sin() / w);
    let (mut lo, mut hi) = (0.0, 0.1);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if s(mid) < 0.127 { lo = mid } else { hi = mid }
    }
    assert!((tf - lo).abs() < 1e-5, "{tf} against {lo}");
    // The v0 in the file (54 km/h) gives the efficiency.
    assert_eq!(r["v0_mps"], 15.0);
    let eta = r["ridedown_efficiency"].as_f64().unwrap();
    let (h, d) = halfsine();
    let indep = rk4(&d, h, (slack, f, 0.0), &[], Some(15.0))
        .efficiency
        .unwrap();
    assert!((eta - indep).abs() < 2e-3, "{eta} against {indep}");

    // Text and the plot.
    let plots = tmp.path().join("plots");
    let text = sim()
        .args([
            "occupant",
            file.to_str().unwrap(),
            "--plot",
            plots.to_str().unwrap(),
        ])
        .assert()
        .success();
    let stdout = String::from_utf8(text.get_output().stdout.clone()).unwrap();
    assert!(stdout.contains("frequency 8.0"), "{stdout}");
    assert!(stdout.contains("RTTF measured"), "{stdout}");
    let svg = std::fs::read_to_string(plots.join("S1_EV5_occupant.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("clearance 127.0 mm"));
}

#[test]
fn cli_identifies_a_synthetic_isomme_test_by_its_codes() {
    let tmp = tempfile::tempdir().unwrap();
    let (h, d) = halfsine();
    let occ = rk4(&d, h, (0.03, 8.0, 0.0), &[], None);
    let pre = 100;
    let n = pre + d.len();
    let line = |s: &mut String, k: &str, v: &str| {
        let _ = writeln!(s, "{k:<28}:{v}");
    };
    let test = tmp.path().join("T01");
    std::fs::create_dir_all(test.join("Channel")).unwrap();
    let mut mme = String::new();
    line(&mut mme, "Data format edition number", "1.6");
    line(&mut mme, "Number of test objects", "1");
    line(&mut mme, "Velocity test object 1", "15 m/s");
    std::fs::write(test.join("T01.mme"), mme).unwrap();
    // The passenger's chest, the driver's head, the vehicle CG, the
    // driver's chest: the rule takes position 1, CHST, AC, X.
    let channels = [
        ("13CHST0000H3ACXP", "passenger chest x"),
        ("11HEAD0000H3ACXP", "driver head x"),
        ("10VEHCCG0000ACXP", "vehicle CG x"),
        ("11CHST0000H3ACXP", "driver chest x"),
    ];
    let mut chn = String::new();
    line(&mut chn, "Instrumentation standard", "ISO 13499");
    line(&mut chn, "Number of channels", &channels.len().to_string());
    for (i, (code, name)) in channels.iter().enumerate() {
        line(
            &mut chn,
            &format!("Name of channel {:03}", i + 1),
            &format!("{code} / {name}"),
        );
        let mut ch = String::new();
        line(&mut ch, "Name of the channel", name);
        line(&mut ch, "Channel code", code);
        line(&mut ch, "Unit", "m/s**2");
        line(
            &mut ch,
            "Time of first sample",
            &format!("{}", -(pre as f64) * h),
        );
        line(&mut ch, "Sampling interval", &format!("{h}"));
        line(&mut ch, "Number of samples", &n.to_string());
        for k in 0..n {
            let v = match k.checked_sub(pre) {
                None => 0.0,
                Some(j) if code.starts_with("10") => -d[j],
                Some(j) => -occ.pull[j],
            };
            let _ = writeln!(ch, "{v:.9}");
        }
        std::fs::write(test.join(format!("Channel/T01.{:03}", i + 1)), ch).unwrap();
    }
    std::fs::write(test.join("Channel/T01.chn"), chn).unwrap();
    let out = json(&["occupant", test.to_str().unwrap()]);
    let r = &out[0];
    assert_eq!(r["channel"], "004 11CHST0000H3ACXP  driver chest x");
    assert!(
        r["vehicle_channel"]
            .as_str()
            .unwrap()
            .starts_with("10VEHCCG0000ACXP"),
        "{r}"
    );
    assert!((r["slack_m"].as_f64().unwrap() - 0.03).abs() < 5e-4, "{r}");
    assert!(
        (r["frequency_hz"].as_f64().unwrap() - 8.0).abs() < 0.03,
        "{r}"
    );
    let passenger = sim()
        .args(["occupant", test.to_str().unwrap(), "--seat", "passenger"])
        .assert()
        .success();
    let text = String::from_utf8(passenger.get_output().stdout.clone()).unwrap();
    assert!(text.contains("channel 001 13CHST0000H3ACXP"), "{text}");
}

#[test]
fn a_test_without_the_seats_dummy_channel_lists_the_dummy_channels_it_has() {
    let tmp = tempfile::tempdir().unwrap();
    let file = synthetic_ev5(tmp.path(), (0.03, 8.0, 0.0), false);
    let out = sim()
        .args(["occupant", file.to_str().unwrap()])
        .assert()
        .code(2);
    let err = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(
        err.contains("S1.EV5: no driver chest x acceleration"),
        "{err}"
    );
    assert!(
        err.contains("\n  003 AC 01 HDCG XL  DRIVER HEAD X"),
        "{err}"
    );
    assert!(
        err.contains("\n  004 AC 01 PVCN XL  DRIVER PELVIS X"),
        "{err}"
    );
    assert!(!err.contains("VECG"), "{err}");
    // The pelvis is there, and the passenger is not.
    sim()
        .args(["occupant", file.to_str().unwrap(), "--segment", "pelvis"])
        .assert()
        .stdout(predicates::str::contains("004 AC 01 PVCN XL"));
    let out = sim()
        .args(["occupant", file.to_str().unwrap(), "--seat", "passenger"])
        .assert()
        .code(2);
    let err = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(err.contains("no passenger chest x acceleration"), "{err}");
    let out = sim()
        .args(["occupant", file.to_str().unwrap(), "--seat", "rear"])
        .assert()
        .code(2);
    let err = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(err.contains("expected driver, passenger"), "{err}");
}

#[test]
fn a_bad_until_is_an_error() {
    let tmp = tempfile::tempdir().unwrap();
    let file = synthetic_ev5(tmp.path(), (0.03, 8.0, 0.0), true);
    for (until, says) in [
        ("0ms", "must be a positive time"),
        (
            "10s",
            "past the end of the record (0.1199 s from time zero)",
        ),
        ("1ms", "shorter than 20 samples"),
    ] {
        let out = sim()
            .args(["occupant", file.to_str().unwrap(), "--until", until])
            .assert()
            .code(2);
        let err = String::from_utf8(out.get_output().stderr.clone()).unwrap();
        assert!(
            err.contains("--until") && err.contains(says),
            "{until}: {err}"
        );
    }
}

#[test]
fn a_fit_that_runs_out_of_range_says_so_with_its_best_point() {
    // A "measured" travel the belt pulls back harder than 100 Hz can: the
    // occupant held at zero travel while the car decelerates.
    let (h, d) = halfsine();
    let decel: Vec<f32> = d.iter().map(|&x| x as f32).collect();
    let measured = vec![0.0; 900];
    let e = fit_restraint(Path::new("held.EV5"), &decel, h, &measured, false)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("held.EV5: the restraint fit"), "{e}");
    assert!(
        e.contains("frequency limit") && e.contains("best point: slack"),
        "{e}"
    );
}

//! Pulse summary on sampled closed-form pulses, and the OLC against hand
//! derivations.

use rttf_core::models::{Esw, Halfsine, PulseModel, SpringMass};
use rttf_core::summary::{
    OLC_FREE_TRAVEL_M, OLC_RESTRAINED_TRAVEL_M, PulseSummary, SummaryError, olc, summarize,
};
use rttf_core::units::{G0, INCH, MPH};
use rttf_core::{AccelUnit, Config, Evaluator, SignConvention};
use std::f64::consts::PI;

/// `n + extra + 1` samples of `m` at `t_k = end * k / n` (so `t_n = end`
/// exactly).
fn sample<M: PulseModel>(m: &M, end: f64, n: usize, extra: usize) -> (Vec<f64>, f64) {
    let samples = (0..=n + extra)
        .map(|k| m.decel(end * (k as f64 / n as f64)))
        .collect();
    (samples, end / n as f64)
}

fn summary_of<M: PulseModel>(m: &M, n: usize, extra: usize) -> PulseSummary {
    let (d, h) = sample(m, m.duration(), n, extra);
    summarize(&d, h, Some(m.impact_speed())).unwrap()
}

#[test]
fn sampled_esw_is_integrated_exactly() {
    // A piecewise-constant pulse sampled at its corners (with d(tm) = A) is
    // integrated exactly by the first-order hold up to tm: only rounding.
    let m = Esw::new(15.0, 0.6).unwrap();
    let (a, tm, c) = (m.level(), m.duration(), m.dynamic_crush().unwrap());
    let n = 800;
    let h = tm / n as f64;
    let s = summary_of(&m, n, 400);
    assert_eq!(s.samples, 1201);
    assert!((s.t_dynamic_crush_s.unwrap() - tm).abs() < 1e-12);
    assert!((s.dynamic_crush_m.unwrap() - c).abs() < 1e-12);
    assert!((s.t_centroid_s.unwrap() - c / 15.0).abs() < 1e-12);
    assert!((s.centroid_ratio.unwrap() - 0.5).abs() < 1e-10);
    assert!((s.max_vehicle_displacement_m.unwrap() - c).abs() < 1e-12);
    assert_eq!(s.peak_decel_mps2, a);
    assert_eq!(s.t_peak_decel_s, 0.0);
    // The hold smears the final step over one period: dv overshoots by A h/2.
    assert!((s.max_delta_v_mps - (15.0 + 0.5 * a * h)).abs() < 1e-11);
    assert!((s.t_max_delta_v_s - (tm + h)).abs() < 1e-12);
    assert!((s.final_delta_v_mps - s.max_delta_v_mps).abs() < 1e-11);
}

#[test]
fn sampled_halfsine_matches_closed_form_to_the_step_size() {
    // Halfsine, dv = 15 m/s over T = 0.1 s, impact speed 0.9 dv (so the
    // vehicle stops at tm < T, where d > 0 and tm is well conditioned).
    let t_end = 0.1;
    let m = Halfsine::new(15.0, t_end)
        .unwrap()
        .with_impact_speed(13.5)
        .unwrap();
    let n = 1000;
    let h = t_end / n as f64;
    let s = summary_of(&m, n, 100);
    let tm = m.t_dynamic_crush().unwrap();
    let c = m.dynamic_crush().unwrap();
    // Hold error bounds over [0, t]: |e_dv| <= t h^2 max|d''| / 12 and
    // |e_s| <= t^2 h^2 max|d''| / 24, max|d''| = D w^2; at tm, x is
    // stationary, so e_c = e_s(tm), and e_tm = e_dv / d(tm).
    let d2 = m.amplitude() * (PI / t_end).powi(2);
    let e_dv = tm * h * h * d2 / 12.0;
    let e_s = tm * tm * h * h * d2 / 24.0;
    let e_tm = e_dv / m.decel(tm);
    let got_tm = s.t_dynamic_crush_s.unwrap();
    let got_c = s.dynamic_crush_m.unwrap();
    assert!(
        (got_tm - tm).abs() <= e_tm,
        "tm {got_tm} vs {tm} (bound {e_tm})"
    );
    assert!((got_c - c).abs() <= e_s, "c {got_c} vs {c} (bound {e_s})");
    assert!((s.t_centroid_s.unwrap() - c / 13.5).abs() <= e_s / 13.5);
    // And the bound is not vacuous: the error is a sizeable part of it.
    assert!((got_c - c).abs() > 0.01 * e_s);
    // The whole pulse: dv(T) = dv.
    assert!((s.max_delta_v_mps - 15.0).abs() <= t_end * h * h * d2 / 12.0);
    assert!((s.t_max_delta_v_s - t_end).abs() < 1e-12);
}

#[test]
fn sampled_sine_has_tc_over_tm_two_over_pi() {
    let m = SpringMass::new(14.0 * MPH, 10.0 * INCH).unwrap();
    let n = 1300; // 0.1 ms
    let s = summary_of(&m, n, 200);
    let tm = m.t_dynamic_crush().unwrap();
    let c = m.dynamic_crush().unwrap();
    // Bounds as for the halfsine, max|d''| = v0 w^3, d(tm) = v0 w.
    let h = m.duration() / n as f64;
    let d2 = m.impact_speed() * m.omega().powi(3);
    let e_tm = tm * h * h * d2 / 12.0 / m.peak_decel();
    let e_s = tm * tm * h * h * d2 / 24.0;
    assert!((s.t_dynamic_crush_s.unwrap() - tm).abs() <= e_tm);
    assert!((s.dynamic_crush_m.unwrap() - c).abs() <= e_s);
    assert!((s.centroid_ratio.unwrap() - 2.0 / PI).abs() < 1e-7);
    // The rebound: the total velocity change is 2 v0.
    let e_dv = m.duration() * h * h * d2 / 12.0;
    assert!((s.max_delta_v_mps - 2.0 * m.impact_speed()).abs() <= e_dv);
}

/// OLC for a constant deceleration `A` (an ESW that lasts past `t2`):
///
/// `s = A t^2/2` and `dv = A t`, so `t1 = sqrt(2 a / A)` with `a = 65 mm`, and
/// `g(t2) = s(t2) - dv(t2)(t2 - t1)/2 - b = A t2^2/2 - A t2 (t2 - t1)/2 - b
/// = A t1 t2 / 2 - b` with `b = 300 mm`, so `t2 = 2b / (A t1)`,
/// `t1/t2 = A t1^2 / (2b) = a/b`, and
/// `OLC = dv(t2)/(t2 - t1) = A / (1 - t1/t2) = A b / (b - a) = (60/47) A`.
#[test]
fn olc_of_a_square_wave_is_60_over_47_of_it() {
    let a_g = 20.0;
    let a = a_g * G0;
    let m = Esw::from_duration(30.0, 30.0 / a).unwrap(); // tm = 153 ms
    let (d, h) = sample(&m, m.duration(), 1530, 50);
    let o = olc(&d, h).unwrap().unwrap();
    let t1 = (2.0 * OLC_FREE_TRAVEL_M / a).sqrt();
    let b = OLC_FREE_TRAVEL_M + OLC_RESTRAINED_TRAVEL_M;
    let t2 = t1 * b / OLC_FREE_TRAVEL_M;
    assert!(t2 < m.duration());
    assert!((o.t1_s - t1).abs() < 1e-12, "{} {t1}", o.t1_s);
    assert!((o.t2_s - t2).abs() < 1e-12, "{} {t2}", o.t2_s);
    assert!((o.olc_mps2 - 60.0 / 47.0 * a).abs() < 1e-9 * a);
    assert!((o.olc_g() - 60.0 / 47.0 * a_g).abs() < 1e-9);
    assert!((o.delta_v_t2_mps - a * t2).abs() < 1e-10);
    // The same through the summary, with or without v0.
    let s = summarize(&d, h, Some(30.0)).unwrap();
    assert_eq!(s.olc, Some(o));
}

/// OLC when the vehicle stops before `t2` (ESW `A`, `v0`, `tm`, `c`, and
/// `t1 < tm < t2`): after `tm`, `dv = v0` and `s = c + v0 (t - tm)`, so
/// `g(t2) = c + v0 (t2 - tm) - v0 (t2 - t1)/2 - b = 0` gives
/// `t2 = 2 (b - c)/v0 + 2 tm - t1`, and `OLC = v0 / (t2 - t1)`.
#[test]
fn olc_when_the_vehicle_stops_first() {
    let (v0, c) = (10.0, 0.25);
    let m = Esw::new(v0, c).unwrap(); // A = 200 m/s^2, tm = 50 ms
    let (a, tm) = (m.level(), m.duration());
    let b = OLC_FREE_TRAVEL_M + OLC_RESTRAINED_TRAVEL_M;
    let t1 = (2.0 * OLC_FREE_TRAVEL_M / a).sqrt();
    let t2 = 2.0 * (b - c) / v0 + 2.0 * tm - t1;
    let expect = v0 / (t2 - t1);
    assert!(t1 < tm && tm < t2);
    let n = 500;
    let (mut d, h) = sample(&m, tm, n, 500);
    // Sampled as it is (d(tm) = A), the hold adds A h/2 to dv after tm: the
    // OLC is off by about that share of v0, h / (2 tm) = 1e-3.
    let o = olc(&d, h).unwrap().unwrap();
    assert!((o.t1_s - t1).abs() < 1e-12);
    assert!(
        (o.olc_mps2 / expect - 1.0).abs() < h / tm,
        "{} vs {expect}",
        o.olc_mps2
    );
    assert!((o.olc_mps2 / expect - 1.0).abs() > 0.1 * h / tm);
    // With the step sampled at its mean value A/2, dv is exact after tm + h
    // and s is off by A h^2/6 only.
    d[n] = 0.5 * a;
    let o = olc(&d, h).unwrap().unwrap();
    assert!((o.t2_s - t2).abs() < 1e-6, "{} vs {t2}", o.t2_s);
    assert!(
        (o.olc_mps2 / expect - 1.0).abs() < 1e-5,
        "{} vs {expect}",
        o.olc_mps2
    );
}

#[test]
fn short_records_and_no_rest() {
    let m = Esw::new(15.0, 0.6).unwrap();
    // Cut before tm: no rest, no OLC, but the largest displacement is known.
    let (d, h) = sample(&m, m.duration(), 800, 0);
    let s = summarize(&d[..400], h, Some(15.0)).unwrap();
    assert_eq!(s.t_dynamic_crush_s, None);
    assert_eq!(s.dynamic_crush_m, None);
    assert_eq!(s.t_centroid_s, None);
    assert_eq!(s.centroid_ratio, None);
    assert_eq!(s.olc, None);
    let t = 399.0 * h;
    assert!((s.max_vehicle_displacement_m.unwrap() - m.vehicle_displacement(t)).abs() < 1e-12);
    assert!((s.final_travel_m - m.sled_displacement(t)).abs() < 1e-12);
    assert!((s.duration_s - t).abs() < 1e-15);
    // A faster impact than the pulse's dv: never at rest.
    let s = summarize(&d, h, Some(20.0)).unwrap();
    assert_eq!(s.t_dynamic_crush_s, None);
    // Without v0: no vehicle displacement at all.
    let s = summarize(&d, h, None).unwrap();
    assert_eq!(s.max_vehicle_displacement_m, None);
    assert_eq!(s.t_dynamic_crush_s, None);
    // One sample: time zero only.
    let s = summarize(&[3.0_f64], h, Some(15.0)).unwrap();
    assert_eq!(
        (s.duration_s, s.max_delta_v_mps, s.final_travel_m),
        (0.0, 0.0, 0.0)
    );
}

#[test]
fn max_delta_v_between_samples() {
    // d = +1, -1: on the hold, d crosses zero at h/2, where dv = h/4.
    let s = summarize(&[1.0_f64, -1.0], 1e-3, None).unwrap();
    assert!((s.max_delta_v_mps - 0.25e-3).abs() < 1e-15);
    assert!((s.t_max_delta_v_s - 0.5e-3).abs() < 1e-15);
}

#[test]
fn f32_samples_agree_with_f64() {
    let m = Halfsine::new(15.0, 0.1).unwrap();
    let (d, h) = sample(&m, 0.1, 1000, 100);
    let d32: Vec<f32> = d.iter().map(|&x| x as f32).collect();
    let a = summarize(&d, h, Some(15.0)).unwrap();
    let b = summarize(&d32, h, Some(15.0)).unwrap();
    assert!((a.final_travel_m - b.final_travel_m).abs() < 1e-6 * a.final_travel_m);
    let (oa, ob) = (a.olc.unwrap(), b.olc.unwrap());
    assert!((oa.olc_mps2 - ob.olc_mps2).abs() < 1e-5 * oa.olc_mps2);
}

#[test]
fn agrees_with_the_streaming_core() {
    // Same samples, same hold: the f32 core's travel and velocity change
    // match the f64 summary to f32 accumulation error.
    let m = Halfsine::new(15.0, 0.1).unwrap();
    let (d, h) = sample(&m, 0.1, 1000, 50);
    let config = Config::<1>::new(h as f32)
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_sign(SignConvention::DecelerationPositive)
        .with_impact_speed(15.0);
    let mut ev = Evaluator::new(&config).unwrap();
    for &x in &d {
        ev.step(x as f32);
    }
    let s = summarize(&d, h, Some(15.0)).unwrap();
    let k = ev.kinematics();
    assert!((f64::from(k.travel) - s.final_travel_m).abs() < 1e-5 * s.final_travel_m);
    assert!((f64::from(k.delta_v) - s.final_delta_v_mps).abs() < 1e-5 * 15.0);
}

#[test]
fn invalid_inputs() {
    let d = [1.0_f64, 2.0, 3.0];
    assert_eq!(summarize::<f64>(&[], 1e-4, None), Err(SummaryError::Empty));
    for p in [0.0, -1e-4, f64::NAN, f64::INFINITY, 2.0] {
        assert_eq!(
            summarize(&d, p, None),
            Err(SummaryError::SamplePeriod),
            "{p}"
        );
    }
    for v in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e4] {
        assert_eq!(
            summarize(&d, 1e-4, Some(v)),
            Err(SummaryError::ImpactSpeed),
            "{v}"
        );
    }
    assert_eq!(
        summarize(&[1.0, f64::NAN, 3.0], 1e-4, None),
        Err(SummaryError::NonFiniteSample(1))
    );
    assert_eq!(
        summarize(&[1.0_f32, 2.0, f32::NEG_INFINITY], 1e-4, None),
        Err(SummaryError::NonFiniteSample(2))
    );
}

#[test]
fn sae_j211_samples_are_read_as_their_negation() {
    use rttf_core::summary::{ImpactSpeed, summarize_signed};
    // A halfsine with noise and a rebound, as recorded (J211: negative) and
    // as deceleration: the same summary to the bit, for every impact speed
    // source, and the same errors (the index of a NaN, a bad v0).
    let m = Halfsine::new(15.6, 0.1).unwrap();
    let h = 1.0e-4;
    let decel: Vec<f64> = (0..2500)
        .map(|i| {
            let t = f64::from(i) * h;
            m.decel(t) - if t > 0.1 { 40.0 } else { 0.0 } + 3.0 * (t * 7.3e3).sin()
        })
        .collect();
    let accel: Vec<f64> = decel.iter().map(|d| -d).collect();
    for impact in [
        ImpactSpeed::Unknown,
        ImpactSpeed::Known(15.6),
        ImpactSpeed::LargestDeltaV,
    ] {
        let a = summarize_signed(&accel, SignConvention::SaeJ211, h, impact).unwrap();
        let d = summarize_signed(&decel, SignConvention::DecelerationPositive, h, impact);
        assert_eq!(a, d.unwrap(), "{impact:?}");
        assert!(a.peak_decel_mps2 > 200.0);
    }
    let known = summarize(&decel, h, Some(15.6)).unwrap();
    let signed = summarize_signed(&accel, SignConvention::SaeJ211, h, ImpactSpeed::Known(15.6));
    assert_eq!(signed.unwrap(), known);
    let mut bad = accel.clone();
    bad[7] = f64::NAN;
    assert_eq!(
        summarize_signed(&bad, SignConvention::SaeJ211, h, ImpactSpeed::Unknown),
        Err(SummaryError::NonFiniteSample(7))
    );
    assert_eq!(
        summarize_signed(&accel, SignConvention::SaeJ211, h, ImpactSpeed::Known(-1.0)),
        Err(SummaryError::ImpactSpeed)
    );
}

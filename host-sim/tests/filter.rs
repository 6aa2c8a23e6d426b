//! The phaseless CFC filter: coefficients, magnitude response against the
//! SAE J211-1 corridor, zero phase, padding, and the ISO 6487 variant.

use std::f64::consts::PI;

use rttf_core::cfc::{Biquad, CfcClass, CfcCoefficients, CfcVariant, ISO6487_FACTOR, J211_FACTOR};
use rttf_sim::filter::{CfcFilter, apply_cfc, filter_phaseless, filter_pulse};
use rttf_sim::pulse::{RecordedPulse, RecordedUnit};

const T: f64 = 1.0e-4;

/// Amplitude (relative to 1) and phase (rad) of the phaseless filter's
/// response to a unit sine of frequency `f`: filter a long sine and project
/// the output onto sin and cos over whole periods in the middle of the
/// record, far from the ends.
fn response(filter: CfcFilter, f: f64) -> (f64, f64) {
    // At least 0.4 s and 4 periods in the middle third.
    let len_s = (4.0 / f).max(0.4);
    let n = (3.0 * len_s / T).round() as usize;
    let x: Vec<f64> = (0..n)
        .map(|i| (2.0 * PI * f * i as f64 * T).sin())
        .collect();
    let y = filter_phaseless(&x, T, filter).unwrap();
    // Least-squares fit of s sin(w t) + c cos(w t) over the middle third.
    let (lo, hi) = (n / 3, 2 * n / 3);
    let (mut ss, mut cc, mut sc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, &v) in y.iter().enumerate().take(hi).skip(lo) {
        let w = 2.0 * PI * f * i as f64 * T;
        let (si, co) = w.sin_cos();
        ss += si * si;
        cc += co * co;
        sc += si * co;
        ys += v * si;
        yc += v * co;
    }
    let det = ss * cc - sc * sc;
    let s = (ys * cc - yc * sc) / det;
    let c = (yc * ss - ys * sc) / det;
    (s.hypot(c), c.atan2(s))
}

fn db(g: f64) -> f64 {
    20.0 * g.log10()
}

/// The phaseless amplitude response in closed form: one pass squared.
fn expected_gain(filter: CfcFilter, f: f64) -> f64 {
    let c = CfcCoefficients::new(filter.class, filter.variant, T).unwrap();
    c.magnitude(f, T).powi(2)
}

#[test]
fn coefficient_table_of_method_md() {
    // docs/method.md section 6, T = 1e-4 s, to the printed digits.
    let c60 = CfcCoefficients::new(CfcClass::Cfc60, CfcVariant::J211, T).unwrap();
    assert_eq!(format!("{:.6e}", c60.a0), "1.452367e-3");
    assert_eq!(format!("{:.9}", c60.b1), "1.889343224");
    assert_eq!(format!("{:.9}", c60.b2), "-0.895152694");
    let c180 = CfcCoefficients::new(CfcClass::Cfc180, CfcVariant::J211, T).unwrap();
    assert_eq!(format!("{:.6e}", c180.a0), "1.179627e-2");
    assert_eq!(format!("{:.9}", c180.b1), "1.670117463");
    assert_eq!(format!("{:.9}", c180.b2), "-0.717302548");
}

#[test]
fn dc_gain_is_one() {
    for class in [
        CfcClass::Cfc60,
        CfcClass::Cfc180,
        CfcClass::Cfc600,
        CfcClass::Cfc1000,
    ] {
        let x = vec![-7.25; 3000];
        let y = filter_phaseless(&x, T, CfcFilter::j211(class)).unwrap();
        assert_eq!(y.len(), x.len());
        for v in &y {
            assert!((v + 7.25).abs() < 1e-9, "{class}: {v}");
        }
    }
}

/// SAE J211-1 (Rev. 2014, also 1995/2007) section 4 and its figure 1
/// "channel frequency class response corridor", table 1 (the same corridor
/// is in ISO 6487:2015), as recalled here: for CFC 60 / 180 / 600 / 1000
/// the limits are F_H = CFC and F_N = 100 / 300 / 1000 / 1650 Hz
/// (5/3 CFC; 1.65 CFC for CFC 1000); between 0.1 Hz and F_H the gain is
/// within +0.5 / -0.5 dB (at F_H the lower limit is -1 dB), at F_N within
/// +0.5 / -4 dB, and beyond F_N the upper limit falls at -9 then
/// -24 dB/octave to the stop-band floor (-30 dB for CFC 60 and 180,
/// -40 dB for CFC 600 and 1000). The checks below use the limits that do
/// not depend on the slopes' exact corner points: pass band +/-0.5 dB up to
/// CFC, +0.5/-4 dB at F_N, and the -24 dB the corridor has reached well
/// before 5 CFC.
#[test]
fn magnitude_response_within_the_j211_corridor() {
    for (class, f_n) in [(CfcClass::Cfc60, 100.0), (CfcClass::Cfc180, 300.0)] {
        let filter = CfcFilter::j211(class);
        let cfc = class.hz();
        for ratio in [0.05, 0.1, 0.5, 0.8, 1.0] {
            let (g, _) = response(filter, ratio * cfc);
            let g_db = db(g);
            assert!(
                (-0.5..=0.5).contains(&g_db),
                "{class} at {ratio} CFC: {g_db} dB"
            );
            assert!(
                (g - expected_gain(filter, ratio * cfc)).abs() < 1e-4,
                "{class} at {ratio} CFC: {g}"
            );
        }
        let (g_n, _) = response(filter, f_n);
        let g_n_db = db(g_n);
        assert!(
            (-4.0..=0.5).contains(&g_n_db),
            "{class} at F_N: {g_n_db} dB"
        );
        // The J211 factor puts the phaseless -3 dB point at 5/3 CFC.
        assert!((g_n_db + 3.0).abs() < 0.1, "{class} at F_N: {g_n_db} dB");
        let (g_5, _) = response(filter, 5.0 * cfc);
        assert!(db(g_5) < -24.0, "{class} at 5 CFC: {} dB", db(g_5));
        assert!((g_5 - expected_gain(filter, 5.0 * cfc)).abs() < 1e-4);
    }
    // CFC 600 and 1000 at 10 kHz: pass band and F_N only (5 CFC is beyond
    // Nyquist for CFC 1000).
    for (class, f_n) in [(CfcClass::Cfc600, 1000.0), (CfcClass::Cfc1000, 1650.0)] {
        let filter = CfcFilter::j211(class);
        for ratio in [0.1, 0.5, 1.0] {
            let g_db = db(response(filter, ratio * class.hz()).0);
            assert!(
                (-0.5..=0.5).contains(&g_db),
                "{class} at {ratio} CFC: {g_db} dB"
            );
        }
        let g_n_db = db(response(filter, f_n).0);
        assert!(
            (-4.0..=0.5).contains(&g_n_db),
            "{class} at F_N: {g_n_db} dB"
        );
    }
}

#[test]
fn phaseless_response_has_no_phase_shift() {
    let filter = CfcFilter::j211(CfcClass::Cfc60);
    for f in [10.0, 60.0, 100.0, 200.0] {
        let (_, phase) = response(filter, f);
        assert!(phase.abs() < 1e-3, "{f} Hz: phase {phase} rad");
    }
}

fn halfsine(n: usize, start: usize, len: usize, peak: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            if i >= start && i <= start + len {
                -peak * (PI * (i - start) as f64 / len as f64).sin()
            } else {
                0.0
            }
        })
        .collect()
}

fn argmin(y: &[f64]) -> usize {
    y.iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i)
        .unwrap()
}

#[test]
fn symmetric_pulse_keeps_its_peak_time() {
    // A 20 ms, 30 g halfsine with its peak at sample 2000.
    let x = halfsine(4001, 1900, 200, 30.0);
    assert_eq!(argmin(&x), 2000);
    for class in [CfcClass::Cfc60, CfcClass::Cfc180] {
        let y = filter_phaseless(&x, T, CfcFilter::j211(class)).unwrap();
        assert_eq!(argmin(&y), 2000, "{class}");
        // And the output stays symmetric about the peak.
        for k in 1..1000 {
            assert!((y[2000 + k] - y[2000 - k]).abs() < 1e-9, "{class} at {k}");
        }
    }
    // The causal stage alone lags (about 1.8 ms for CFC 60).
    let c = CfcCoefficients::new(CfcClass::Cfc60, CfcVariant::J211, T).unwrap();
    let mut b = Biquad::new(c);
    let causal: Vec<f64> = x.iter().map(|&v| b.step(v)).collect();
    let lag = argmin(&causal) - 2000;
    assert!((10..=30).contains(&lag), "causal lag {lag} samples");
}

#[test]
fn odd_reflection_padding_leaves_a_ramp_unchanged() {
    // A straight line through both ends: no end effect at all.
    // Only the slope's start-up transient, decayed over the 16.7 ms pad to
    // about 1e-4 of slope x group delay, is left.
    let x: Vec<f64> = (0..2000).map(|i| 3.0 - 0.01 * i as f64).collect();
    let span = 20.0;
    let y = filter_phaseless(&x, T, CfcFilter::j211(CfcClass::Cfc60)).unwrap();
    for (a, b) in x.iter().zip(&y) {
        assert!((a - b).abs() < 1e-6 * span, "{a} vs {b}");
    }
}

#[test]
fn record_shorter_than_the_pad() {
    // 5 ms of data, pad 16.7 ms: the whole record is reflected.
    let x = halfsine(50, 10, 30, 5.0);
    let y = filter_phaseless(&x, T, CfcFilter::j211(CfcClass::Cfc180)).unwrap();
    assert_eq!(y.len(), 50);
    assert!(y.iter().all(|v| v.is_finite()));
}

#[test]
fn iso6487_variant_passes_slightly_more() {
    let j = CfcFilter::j211(CfcClass::Cfc180);
    let iso = CfcFilter::iso6487(CfcClass::Cfc180);
    let cj = CfcCoefficients::new(j.class, j.variant, T).unwrap();
    let ci = CfcCoefficients::new(iso.class, iso.variant, T).unwrap();
    // Design frequency 1.25 * 5/3 * 180 = 375 Hz against 373.95 Hz.
    assert!(ci.wa > cj.wa && ci.a0 > cj.a0);
    assert!((ci.wa / cj.wa - 1.0) > 0.002 && (ci.wa / cj.wa - 1.0) < 0.004);
    let f_n = 300.0;
    let (gj, _) = response(j, f_n);
    let (gi, _) = response(iso, f_n);
    assert!(gi > gj, "ISO {gi} vs J211 {gj}");
    assert!((gi - expected_gain(iso, f_n)).abs() < 1e-4);
    // Both inside the corridor, a few hundredths of a dB apart.
    assert!(db(gi) - db(gj) < 0.1);
    // The phaseless -3 dB point: 1 / (1 + r^4) = 1/sqrt(2) at
    // r = tan(pi f T) / wa = (sqrt(2) - 1)^(1/4), near 5/3 * 2.0833/2.0775 CFC.
    let r = (2.0_f64.sqrt() - 1.0).powf(0.25);
    let f3 = (r * ci.wa).atan() / (PI * T);
    assert!(
        (f3 / 180.0 - 5.0 / 3.0 * ISO6487_FACTOR / J211_FACTOR).abs() < 0.01,
        "{f3}"
    );
    let g3 = response(iso, f3).0;
    assert!((db(g3) + 3.0).abs() < 0.05, "{} dB", db(g3));
}

#[test]
fn none_is_a_copy_and_pulses_record_the_class() {
    let x = halfsine(500, 100, 200, 10.0);
    assert_eq!(apply_cfc(&x, T, None).unwrap(), x);
    let mut p = RecordedPulse::new("p.csv", "accel_g", T, 0.0, x.clone(), RecordedUnit::G);
    p.cfc = Some(CfcClass::Cfc60);
    filter_pulse(&mut p, None).unwrap();
    assert_eq!(p.samples_mps2, x);
    filter_pulse(&mut p, Some(CfcFilter::j211(CfcClass::Cfc180))).unwrap();
    assert_eq!(p.cfc, Some(CfcClass::Cfc60), "CFC 60 data stays CFC 60");
    assert_ne!(p.samples_mps2, x);
    p.cfc = None;
    filter_pulse(&mut p, Some(CfcFilter::j211(CfcClass::Cfc180))).unwrap();
    assert_eq!(p.cfc, Some(CfcClass::Cfc180));
    // Too high a class for the rate is an error, not a panic.
    assert!(filter_phaseless(&x, 1.0e-3, CfcFilter::j211(CfcClass::Cfc1000)).is_err());
}

//! The worked cases of docs/method.md (after Huang, *Vehicle Crash Dynamics*,
//! chapter 4), to the 0.1 ms the chapter quotes.

use rttf_core::models::{Esw, Model, ModelKind, PulseModel, SpringMass, Tesw};
use rttf_core::units::{INCH, MPH, MS};
use rttf_core::{AccelUnit, Config, Evaluator, SignConvention};

/// The chapter's figures are quoted to 0.1 ms: a value matches when it is
/// within half of that, i.e. it rounds to the quoted figure.
fn rounds_to_ms(t: f64, quoted_ms: f64) -> bool {
    (t / MS - quoted_ms).abs() < 0.05
}

/// 14 mph rigid barrier test, c = 10 in, spring-mass model: the chapter uses
/// the test's c and v0 (not its tm).
fn sine_14mph() -> SpringMass {
    SpringMass::new(14.0 * MPH, 10.0 * INCH).unwrap()
}

#[test]
fn sine_full_size_bag_5_in() {
    let m = sine_14mph();
    let tc = m.t_centroid().unwrap();
    assert!(rounds_to_ms(tc, 40.6), "tc = {} ms", tc / MS);
    let t = m.time_to_travel(5.0 * INCH).unwrap();
    // p - sin p = 0.5 at p = 1.4973 (docs/method.md quotes 1.498; 1.4973 rounds
    // to 1.497), t = p tc = 60.767 ms.
    let p = t / tc;
    assert!((p - p.sin() - 0.5).abs() < 1e-12);
    assert!((p - 1.4973).abs() < 5e-5, "p = {p}");
    assert!(rounds_to_ms(t, 60.8), "t = {} ms", t / MS);
    let rttf = m.required_time_to_fire(5.0 * INCH, 30.0 * MS).unwrap();
    assert!(rounds_to_ms(rttf, 30.8), "RTTF = {} ms", rttf / MS);
    assert!((t / MS - 60.767).abs() < 1e-3, "t = {} ms", t / MS);
}

#[test]
fn sine_face_bag_6_in() {
    let m = sine_14mph();
    let t = m.time_to_travel(6.0 * INCH).unwrap();
    let p = t / m.t_centroid().unwrap();
    assert!((p - p.sin() - 0.6).abs() < 1e-12);
    assert!((p - 1.600).abs() < 5e-4, "p = {p}");
    // Just after tm (p = pi/2), during the rebound.
    assert!(t > m.t_dynamic_crush().unwrap());
    assert!(rounds_to_ms(t, 64.9), "t = {} ms", t / MS);
    let rttf = m.required_time_to_fire(6.0 * INCH, 30.0 * MS).unwrap();
    assert!(rounds_to_ms(rttf, 34.9), "RTTF = {} ms", rttf / MS);
    assert!((t / MS - 64.918).abs() < 1e-3, "t = {} ms", t / MS);
    // A larger clearance is a later, less stringent requirement.
    assert!(t > m.time_to_travel(5.0 * INCH).unwrap());
}

#[test]
fn sine_case_through_the_model_enum() {
    // What `synth sine --delta-v 14mph --crush 10in` builds.
    let m = Model::from_delta_v_crush(ModelKind::Sine, 14.0 * MPH, 10.0 * INCH).unwrap();
    let t = m.time_to_travel(5.0 * INCH).unwrap();
    assert!(rounds_to_ms(t, 60.8));
}

/// Truck at 35 mph, c = 23 in at tm = 75 ms. Fitted with a TESW, which takes
/// all three of v0, c and tm (r = c/(v0 tm) = 0.4978); an ESW fixes tm by v0
/// and c (74.7 ms) and so cannot match all three.
#[test]
fn truck_35_mph() {
    let v0 = 35.0 * MPH;
    let c = 23.0 * INCH;
    let tm = 75.0 * MS;
    let m = Tesw::new(v0, c, tm).unwrap();
    assert!((m.dynamic_crush().unwrap() - c).abs() < 1e-15);
    assert_eq!(m.t_dynamic_crush(), Some(tm));
    let tc = m.t_centroid().unwrap();
    // tc = 23 / (35 * 17.6) s = 37.338 ms. docs/method.md quotes 37.4 ms; the exact
    // value rounds to 37.3 ms, so the quoted figure is met only to 0.1 ms.
    assert!((tc - 23.0 / (35.0 * 17.6)).abs() < 1e-15);
    assert!((tc / MS - 37.4).abs() < 0.1, "tc = {} ms", tc / MS);
    let r = m.centroid_ratio().unwrap();
    assert!((r - 0.50).abs() < 0.005, "tc/tm = {r}");
    assert!((r - m.ratio()).abs() < 1e-15);
    // s(tm) + c = v0 tm = 46 in (46.2 in exactly).
    let s = m.sled_displacement(tm);
    assert!((s + c - v0 * tm).abs() < 1e-15);
    assert!(((s + c) / INCH - 46.0).abs() < 0.5);
    assert!(((s + c) / INCH - 46.2).abs() < 1e-12);
    // tc/tm is so close to 1/2 that s(tm) is close to c (s(tm) = c iff 1/2).
    assert!(((s - c) / INCH - 0.2).abs() < 1e-12);
    // The ESW from v0 and c has tm = 2c/v0 = 74.7 ms, and s(tm) = c exactly.
    let esw = Esw::new(v0, c).unwrap();
    assert!(rounds_to_ms(esw.duration(), 74.7));
    assert!((esw.sled_displacement(esw.duration()) - c).abs() < 1e-15);
}

/// The f32 streaming core against the f64 model on the sine case, sampled at
/// 10 kHz: agreement to 0.01 ms (the pulse starts without a step).
#[test]
fn streaming_core_agrees_on_the_sine_case() {
    let m = sine_14mph();
    let h = 1.0e-4;
    let config = Config::<2>::new(h as f32)
        .with_clearances(&[0.127, 0.1524])
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_sign(SignConvention::DecelerationPositive);
    let mut ev = Evaluator::new(&config).unwrap();
    for k in 0..1500 {
        ev.step(m.decel(f64::from(k) * h) as f32);
    }
    for (i, delta) in [0.127, 0.1524].into_iter().enumerate() {
        let streamed = f64::from(ev.clearance(i).unwrap().t_clearance_s.unwrap());
        let model = m.time_to_travel(delta).unwrap();
        assert!(
            (streamed - model).abs() < 0.01 * MS,
            "{delta}: {streamed} vs {model}"
        );
    }
}

//! Streaming evaluator against hand calculations: exactness for
//! piecewise-linear pulses, time origins, faults and re-arming.

use rttf_core::{
    AccelUnit, Config, ConfigError, Evaluator, Phase, SignConvention, TimeOrigin, units::G0,
};

const T: f32 = 1.0e-4; // 10 kHz

fn run<const N: usize>(config: &Config<N>, samples: impl IntoIterator<Item = f32>) -> Evaluator<N> {
    let mut ev = Evaluator::new(config).expect("valid config");
    for x in samples {
        ev.step(x);
    }
    ev
}

/// A square wave of `g` g (SAE J211 sign: negative), `n` samples.
fn square(g: f32, n: usize) -> impl Iterator<Item = f32> {
    core::iter::repeat_n(-g, n)
}

#[test]
fn square_wave_reaches_clearance_at_hand_computed_time() {
    // s = A t^2 / 2  ->  t = sqrt(2 delta / A)
    let a = 20.0 * G0;
    let expected = (2.0 * 0.127 / a).sqrt();
    let ev = run(&Config::<1>::new(T), square(20.0, 1000));
    let r = ev.clearance(0).unwrap();
    let t = f64::from(r.t_clearance_s.unwrap());
    assert!((t - expected).abs() < 1e-7, "t = {t}, expected {expected}");
    let rttf = f64::from(r.rttf_s.unwrap());
    assert!((rttf - (expected - 0.030)).abs() < 1e-7);
    // Known at the step whose interval contains the crossing.
    let known = r.known_step.unwrap();
    assert_eq!(known, (expected / f64::from(T)).ceil() as u32);
}

#[test]
fn ramp_is_integrated_exactly() {
    // d = k t (rear-loaded triangle start): s = k t^3 / 6, dv = k t^2 / 2.
    let k = 2000.0 * G0; // 2000 g/s
    let n = 600;
    let samples = (0..=n).map(|i| -((k * f64::from(i) * f64::from(T)) / G0) as f32);
    let ev = run(&Config::<1>::new(T).with_clearances(&[0.05]), samples);
    let t_end = f64::from(n) * f64::from(T);
    let dv = f64::from(ev.delta_v());
    assert!((dv - k * t_end * t_end / 2.0).abs() < 1e-4 * dv, "dv {dv}");
    let s = f64::from(ev.travel());
    assert!((s - k * t_end.powi(3) / 6.0).abs() < 1e-4 * s, "s {s}");
    let t50 = (6.0 * 0.05 / k).cbrt();
    let t = f64::from(ev.clearance(0).unwrap().t_clearance_s.unwrap());
    assert!((t - t50).abs() < 2e-7, "t {t} vs {t50}");
}

#[test]
fn units_and_sign_conventions_agree() {
    let g = run(&Config::<1>::new(T), square(15.0, 900));
    let si = run(
        &Config::<1>::new(T).with_unit(AccelUnit::MetrePerSecondSquared),
        square((15.0 * G0) as f32, 900),
    );
    let pos = run(
        &Config::<1>::new(T).with_sign(SignConvention::DecelerationPositive),
        core::iter::repeat_n(15.0, 900),
    );
    let t = g.clearance(0).unwrap().t_clearance_s.unwrap();
    assert!((si.clearance(0).unwrap().t_clearance_s.unwrap() - t).abs() < 1e-7);
    assert_eq!(pos.clearance(0).unwrap().t_clearance_s.unwrap(), t);
    // Wrong sign: an acceleration pushes the occupant backward, never reaching.
    let wrong = run(&Config::<1>::new(T), core::iter::repeat_n(15.0, 900));
    assert_eq!(wrong.clearance(0).unwrap().t_clearance_s, None);
}

#[test]
fn several_clearances_in_one_pass() {
    let c = Config::<3>::new(T).with_clearances(&[0.127, 0.1524, 0.05]);
    let ev = run(&c, square(20.0, 2000));
    let a = 20.0 * G0;
    for i in 0..3 {
        let r = ev.clearance(i).unwrap();
        let expected = (2.0 * f64::from(r.clearance_m) / a).sqrt();
        assert!((f64::from(r.t_clearance_s.unwrap()) - expected).abs() < 1e-7);
    }
    assert!(ev.clearance(3).is_none());
}

#[test]
fn vehicle_displacement_needs_impact_speed() {
    let ev = run(&Config::<1>::new(T), square(20.0, 100));
    assert_eq!(ev.vehicle_displacement(), None);
    let v0 = 15.0_f32;
    let ev = run(
        &Config::<1>::new(T).with_impact_speed(v0),
        square(20.0, 500),
    );
    let t = ev.time_s();
    let x = ev.vehicle_displacement().unwrap();
    assert!((x + ev.travel() - v0 * t).abs() < 1e-5, "s + x = v0 t");
}

#[test]
fn threshold_origin_starts_time_at_first_sample_over_threshold() {
    // 100 quiet samples, then a 20 g square wave.
    let c = Config::<1>::new(T).with_origin(TimeOrigin::Threshold);
    let samples = core::iter::repeat_n(-0.5, 100).chain(square(20.0, 1000));
    let ev = run(&c, samples);
    let a = 20.0 * G0;
    let expected = (2.0 * 0.127 / a).sqrt();
    let t = f64::from(ev.clearance(0).unwrap().t_clearance_s.unwrap());
    assert!((t - expected).abs() < 1e-7, "{t}");
    assert_eq!(ev.events(), 1);
}

#[test]
fn threshold_debounce_rejects_short_spikes() {
    let c = Config::<1>::new(T).with_origin(TimeOrigin::Threshold);
    let mut ev = Evaluator::new(&c).unwrap();
    // 0.5 ms spikes of 50 g (debounce is 1 ms = 10 samples): never an event.
    for _ in 0..20 {
        for _ in 0..5 {
            ev.step(-50.0);
        }
        for _ in 0..50 {
            ev.step(0.0);
        }
    }
    assert_eq!(ev.events(), 0);
    assert_eq!(ev.phase(), Phase::Armed);
}

#[test]
fn re_arms_after_an_event_that_did_not_reach_the_clearance() {
    let c = Config::<1>::new(T).with_origin(TimeOrigin::Threshold);
    let mut ev = Evaluator::new(&c).unwrap();
    // A 5 ms, 5 g bump: dv = 0.25 m/s, s ~ 0.6 mm. Then quiet.
    for _ in 0..50 {
        ev.step(-5.0);
    }
    assert_eq!(ev.phase(), Phase::InEvent);
    for _ in 0..300 {
        ev.step(0.0);
    }
    assert_eq!(ev.phase(), Phase::Armed, "re-armed after 20 ms quiet");
    assert_eq!(ev.clearance(0).unwrap().t_clearance_s, None);
    // The next event is evaluated from its own time zero.
    for _ in 0..1000 {
        ev.step(-20.0);
    }
    assert_eq!(ev.events(), 2);
    let expected = (2.0 * 0.127 / (20.0 * G0)).sqrt();
    let t = f64::from(ev.clearance(0).unwrap().t_clearance_s.unwrap());
    assert!((t - expected).abs() < 1e-7);
}

#[test]
fn event_reaching_clearance_latches() {
    let mut ev = run(&Config::<1>::new(T), square(20.0, 600));
    for _ in 0..300 {
        ev.step(0.0);
    }
    assert_eq!(ev.phase(), Phase::Latched);
    let latched = ev.clearance(0).unwrap();
    for _ in 0..10_000 {
        ev.step(-30.0);
    }
    assert_eq!(ev.clearance(0).unwrap(), latched);
    ev.reset();
    assert_eq!(ev.phase(), Phase::AwaitingFirstSample);
    assert_eq!(ev.clearance(0).unwrap().t_clearance_s, None);
}

#[test]
fn non_finite_samples_are_held_counted_and_degrade() {
    let clean = run(&Config::<1>::new(T), square(20.0, 800));
    let mut ev = Evaluator::new(&Config::<1>::new(T)).unwrap();
    for i in 0..800 {
        let x = match i {
            100 => f32::NAN,
            200 => f32::INFINITY,
            300 => f32::NEG_INFINITY,
            _ => -20.0,
        };
        ev.step(x);
    }
    let f = ev.faults();
    assert_eq!((f.nan, f.infinite), (1, 2));
    assert!(ev.degraded());
    // Held samples equal the true ones for a square wave: same result.
    assert_eq!(
        ev.clearance(0).unwrap().t_clearance_s,
        clean.clearance(0).unwrap().t_clearance_s
    );
    assert!(!clean.degraded());
}

#[test]
fn saturated_samples_are_clipped_and_counted() {
    let c = Config::<1>::new(T).with_full_scale(10.0);
    let ev = run(&c, square(20.0, 1000));
    assert_eq!(ev.faults().saturated, 1000);
    assert!(ev.degraded());
    // Clipped to 10 g: reaches 127 mm as a 10 g square wave would.
    let expected = (2.0 * 0.127 / (10.0 * G0)).sqrt();
    let t = f64::from(ev.clearance(0).unwrap().t_clearance_s.unwrap());
    assert!((t - expected).abs() < 1e-6);
}

/// A faulty sample that begins the event degrades it, even when it is the
/// only fault; a fault while armed, before an event, does not.
#[test]
fn the_sample_that_begins_an_event_can_degrade_it() {
    // Time zero at the first sample, which is NaN (held at rest) or saturated.
    for first in [f32::NAN, f32::NEG_INFINITY, -500.0] {
        let mut ev = Evaluator::new(&Config::<1>::new(T).with_full_scale(100.0)).unwrap();
        ev.step(first);
        assert_eq!(ev.phase(), Phase::InEvent, "{first}");
        for _ in 0..100 {
            ev.step(-20.0);
        }
        assert!(ev.degraded(), "first sample {first}");
    }
    // Threshold origin (3 g, 1 ms debounce): a saturated sample is the first
    // over the threshold, the rest of the event is clean.
    let c = Config::<1>::new(T)
        .with_full_scale(100.0)
        .with_origin(TimeOrigin::Threshold);
    let mut ev = Evaluator::new(&c).unwrap();
    for _ in 0..50 {
        ev.step(-0.5);
    }
    ev.step(-150.0);
    for _ in 0..200 {
        ev.step(-20.0);
    }
    assert_eq!(ev.phase(), Phase::InEvent);
    assert_eq!(ev.faults().saturated, 1);
    assert!(ev.degraded());
    // A NaN and a saturated knock while armed that do not begin the event
    // (the knock's debounce fails), then a clean event: not degraded.
    let mut ev = Evaluator::new(&c).unwrap();
    for x in [-0.5, f32::NAN, -0.5, -150.0, -0.5, -0.5] {
        ev.step(x);
    }
    assert_eq!(ev.phase(), Phase::Armed);
    for _ in 0..200 {
        ev.step(-20.0);
    }
    assert_eq!(ev.phase(), Phase::InEvent);
    assert_eq!((ev.faults().nan, ev.faults().saturated), (1, 1));
    assert!(!ev.degraded());
}

#[test]
fn reported_gap_holds_the_last_sample_and_keeps_time() {
    let clean = run(&Config::<1>::new(T), square(20.0, 1000));
    let mut ev = Evaluator::new(&Config::<1>::new(T)).unwrap();
    for _ in 0..100 {
        ev.step(-20.0);
    }
    ev.report_gap(250);
    for _ in 0..650 {
        ev.step(-20.0);
    }
    assert_eq!(ev.step_index(), clean.step_index());
    assert_eq!(ev.faults().gaps, 1);
    assert_eq!(ev.faults().missing_samples, 250);
    let t_gap = ev.clearance(0).unwrap().t_clearance_s.unwrap();
    let t_clean = clean.clearance(0).unwrap().t_clearance_s.unwrap();
    assert!((t_gap - t_clean).abs() < 1e-6, "{t_gap} vs {t_clean}");
    assert!(ev.degraded());
}

#[test]
fn counters_saturate_instead_of_wrapping() {
    let mut ev = Evaluator::new(&Config::<1>::new(T).with_event_end(0.02, 60.0)).unwrap();
    ev.step(-1.0);
    ev.report_gap(u32::MAX);
    ev.report_gap(u32::MAX);
    assert_eq!(ev.faults().missing_samples, u32::MAX);
    assert_eq!(ev.faults().gaps, 2);
    // The gap (-1 g held for 2^32 periods) saturated the step counter and
    // carried the travel past the clearance: the event ended as too long and
    // stays latched; the evaluator keeps counting faults.
    assert_eq!(ev.phase(), Phase::Latched);
    assert_eq!(ev.step_index(), u32::MAX);
    for _ in 0..10 {
        ev.step(f32::NAN);
    }
    assert_eq!(ev.faults().nan, 10);
}

#[test]
fn fire_margin_is_rttf_minus_fire_time() {
    let mut ev = Evaluator::new(&Config::<1>::new(T)).unwrap();
    for i in 0..1000 {
        ev.step(-20.0);
        if i == 50 {
            assert!(ev.command_fire());
        }
    }
    let r = ev.clearance(0).unwrap();
    assert_eq!(ev.fire_step(), Some(50));
    let margin = r.margin_s.unwrap();
    let expected = r.rttf_s.unwrap() - 50.0 * T;
    assert!((margin - expected).abs() < 1e-7);
    // A fire command before any event is counted and ignored.
    let mut ev = Evaluator::new(&Config::<1>::new(T).with_origin(TimeOrigin::Threshold)).unwrap();
    assert!(!ev.command_fire());
    assert_eq!(ev.fire_step(), None);
}

#[test]
fn reference_predictor_flags_as_soon_as_the_gate_opens_on_a_severe_pulse() {
    // 30 g square wave: RTTF = 29.4 - 30 ms < 0, so fire is required from
    // time zero; the gate (3.7 m/s, exceeded at step 126) holds the flag
    // until then, and the projection raises it at that very step.
    let ev = run(&Config::<1>::new(T), square(30.0, 1000));
    let flag = ev.clearance(0).unwrap().fire_required_step.unwrap();
    let gate = f64::from(rttf_core::config::DEFAULT_FIRE_GATE_MPS);
    let gate_step = (gate / (30.0 * G0) / f64::from(T)).ceil() as u32;
    assert!(
        flag == gate_step || flag == gate_step + 1,
        "flag {flag}, gate opens at {gate_step}"
    );
    // Without a gate the same pulse is flagged at the first step.
    let ev = run(&Config::<1>::new(T).with_fire_gate(0.0), square(30.0, 1000));
    assert_eq!(ev.clearance(0).unwrap().fire_required_step, Some(1));
    // A 2 m/s pulse never flags.
    let ev = run(
        &Config::<1>::new(T),
        square(20.0, 102).chain(core::iter::repeat_n(0.0, 2000)),
    );
    assert!(ev.delta_v() < 2.1);
    assert!(!ev.fire_required());
}

#[test]
fn invalid_configurations_are_typed_errors() {
    let bad_rate = Config::<1>::new(1.0e-6);
    assert_eq!(
        Evaluator::new(&bad_rate).err(),
        Some(ConfigError::SamplePeriod)
    );
    let nan_rate = Config::<1>::new(f32::NAN);
    assert_eq!(
        Evaluator::new(&nan_rate).err(),
        Some(ConfigError::SamplePeriod)
    );
    let too_many = Config::<1>::new(T).with_clearances(&[0.1, 0.2]);
    assert_eq!(
        Evaluator::new(&too_many).err(),
        Some(ConfigError::TooManyClearances)
    );
    let none = Config::<2>::new(T).with_clearances(&[]);
    assert_eq!(Evaluator::new(&none).err(), Some(ConfigError::Clearance));
    let negative = Config::<1>::new(T).with_clearances(&[-0.1]);
    assert_eq!(
        Evaluator::new(&negative).err(),
        Some(ConfigError::Clearance)
    );
    let v0 = Config::<1>::new(T).with_impact_speed(f32::INFINITY);
    assert_eq!(Evaluator::new(&v0).err(), Some(ConfigError::ImpactSpeed));
    let inflation = Config::<1>::new(T).with_inflation(-0.01);
    assert_eq!(
        Evaluator::new(&inflation).err(),
        Some(ConfigError::InflationTime)
    );
    let fs = Config::<1>::new(T).with_full_scale(0.0);
    assert_eq!(Evaluator::new(&fs).err(), Some(ConfigError::FullScale));
    let gate = Config::<1>::new(T).with_fire_gate(f32::NAN);
    assert_eq!(Evaluator::new(&gate).err(), Some(ConfigError::FireGate));
    let end = Config::<1>::new(T).with_event_end(0.5, 0.1);
    assert_eq!(Evaluator::new(&end).err(), Some(ConfigError::EventTiming));
}

#[test]
fn a_huge_finite_sample_is_clipped_and_counted_not_integrated_to_infinity() {
    // -1e38 g is finite in f32 but overflows to -inf in m/s^2: with the
    // default (infinite) full scale it must still be clipped at
    // MAX_DECEL_MPS2 and counted, in both the single-step and block paths.
    use rttf_core::evaluator::MAX_DECEL_MPS2;
    let config = rttf_core::Config::<1>::new(1.0e-4);
    for block in [false, true] {
        let mut ev = rttf_core::Evaluator::new(&config).unwrap();
        let mut samples = vec![-20.0_f32; 300];
        samples[100] = -1.0e38;
        if block {
            ev.step_block(&samples);
        } else {
            for &x in &samples {
                ev.step(x);
            }
        }
        let k = ev.kinematics();
        assert!(k.delta_v.is_finite() && k.travel.is_finite(), "{k:?}");
        assert_eq!(ev.faults().saturated, 1);
        assert!(ev.degraded());
        // One sample of MAX_DECEL_MPS2 adds h * MAX to dv (two half-steps
        // of the hold), on top of the 20 g square wave.
        let expected =
            299.0 * 1.0e-4 * 20.0 * 9.806_65 + 1.0e-4 * (MAX_DECEL_MPS2 - 20.0 * 9.806_65);
        assert!(
            (k.delta_v - expected).abs() < 1e-3 * expected,
            "{} vs {expected}",
            k.delta_v
        );
    }
}

#[test]
fn config_error_codes_are_stable() {
    use rttf_core::ConfigError as E;
    // The wire and C codes: renumbering one breaks a deployed peer.
    let codes = [
        (E::SamplePeriod, 0),
        (E::Clearance, 1),
        (E::TooManyClearances, 2),
        (E::InflationTime, 3),
        (E::FullScale, 4),
        (E::ImpactSpeed, 5),
        (E::EventThreshold, 6),
        (E::EventTiming, 7),
        (E::FireGate, 8),
        (E::RestraintSlack, 9),
        (E::RestraintFrequency, 10),
        (E::RestraintDamping, 11),
    ];
    assert_eq!(codes.len(), E::ALL.len());
    for (e, code) in codes {
        assert_eq!(e.code(), code);
        assert_eq!(E::from_code(code), Some(e));
    }
    assert_eq!(E::from_code(12), None);
}

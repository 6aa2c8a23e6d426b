//! The belted occupant through the `Evaluator` (`Config::occupant`): the
//! requirement follows it, free flight is reported beside it, the
//! kinematics' event cycle (time origin, gaps, NaN holds, re-arm) drives it,
//! and an infinite slack is the unbelted evaluator exactly.

use proptest::prelude::*;
use rttf_core::occupant::{RestrainedOccupant, Restraint};
use rttf_core::{AccelUnit, Config, ConfigError, Evaluator, SignConvention, TimeOrigin};

const H: f32 = 1.0e-4;

/// A configuration in m/s^2, deceleration positive, two clearances.
fn config() -> Config<2> {
    Config::<2>::new(H)
        .with_clearances(&[0.127, 0.1524])
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_sign(SignConvention::DecelerationPositive)
        .with_impact_speed(15.0)
        .with_event_end(1.0, 1.0)
}

fn belt(slack: f32, f: f32, zeta: f32) -> Restraint {
    Restraint::new(slack, f, zeta).unwrap()
}

/// A 15 m/s halfsine of 100 ms at 10 kHz, then rest, m/s^2.
fn halfsine(n: usize) -> Vec<f32> {
    let (dv, t_p) = (15.0_f64, 0.1_f64);
    let peak = dv * core::f64::consts::PI / (2.0 * t_p);
    (0..n)
        .map(|i| {
            let t = f64::from(i as u32) * f64::from(H);
            if t < t_p {
                (peak * (core::f64::consts::PI * t / t_p).sin()) as f32
            } else {
                0.0
            }
        })
        .collect()
}

/// The evaluator's belted results are the standalone occupant's, streamed
/// on the same samples from the same time zero (the first sample here),
/// bit for bit; the free-flight figures beside them are the unbelted
/// evaluator's.
#[test]
fn the_requirement_is_the_belted_occupants() {
    let r = belt(0.02, 7.8, 0.2);
    let samples = halfsine(2500);
    let mut belted = Evaluator::new(&config().with_occupant(Some(r))).unwrap();
    let mut free = Evaluator::new(&config()).unwrap();
    let mut occ = RestrainedOccupant::<2>::new(&r, H, &[0.127, 0.1524], Some(15.0)).unwrap();
    occ.reset(samples[0]);
    let mut known = [None; 2];
    for (k, &x) in samples.iter().enumerate() {
        let out = belted.step(x);
        free.step(x);
        if k > 0 {
            occ.step(x);
        }
        for (i, slot) in known.iter_mut().enumerate() {
            if out.reached & (1 << i) != 0 {
                assert!(slot.is_none(), "clearance {i} reported twice");
                *slot = Some(k as u32);
            }
        }
        assert_eq!(belted.reached_mask(), occ.reached_mask());
    }
    let o = belted.occupant().unwrap();
    assert_eq!(o.travel().to_bits(), occ.travel().to_bits());
    assert_eq!(o.peak_decel(), occ.peak_decel());
    assert_eq!(o.ridedown_efficiency(), occ.ridedown_efficiency());
    for (i, &known_i) in known.iter().enumerate() {
        let b = belted.clearance(i).unwrap();
        let f = free.clearance(i).unwrap();
        let c = occ.crossing(i).unwrap();
        assert_eq!(b.t_clearance_s, c.t_s);
        assert_eq!(b.contact_velocity_mps, c.velocity_mps);
        assert_eq!(b.rttf_s, c.t_s.map(|t| t - 0.030));
        assert_eq!(b.known_step, known_i);
        // The step at which it became known follows the crossing.
        let t = b.t_clearance_s.unwrap();
        assert_eq!(b.known_step, Some((t / H).floor() as u32 + 1), "{t}");
        // Free flight beside it.
        assert_eq!(b.free_flight_t_s, f.t_clearance_s);
        assert_eq!(b.free_flight_rttf_s, f.rttf_s);
        assert_eq!(b.free_flight_known_step, f.known_step);
        assert_eq!(f.free_flight_known_step, f.known_step);
        assert_eq!(f.free_flight_t_s, f.t_clearance_s);
        // The belt holds the occupant back.
        assert!(t > f.t_clearance_s.unwrap() + 1.0e-3, "{t}");
        assert!(b.contact_velocity_mps.unwrap() < f.contact_velocity_mps.unwrap());
        // The reference predictor projects free flight in both.
        assert_eq!(b.fire_required_step, f.fire_required_step);
    }
    assert_eq!(belted.fire_required_mask(), free.fire_required_mask());
    assert_eq!(
        belted.free_flight_reached_mask(),
        free.reached_mask(),
        "free flight's mask beside"
    );
}

/// The free-flight contact velocity is the travel rate at the crossing:
/// under a square wave `A t` at `t = sqrt(2 delta / A)`.
#[test]
fn free_flight_contact_velocity_is_the_rate_at_the_crossing() {
    let a = 20.0 * 9.806_65_f32;
    let mut ev = Evaluator::new(&config()).unwrap();
    for _ in 0..600 {
        ev.step(a);
    }
    let r = ev.clearance(0).unwrap();
    let t = (2.0 * 0.127 / f64::from(a)).sqrt();
    assert!((f64::from(r.t_clearance_s.unwrap()) - t).abs() < 1.0e-6);
    let v = f64::from(a) * t;
    assert!((f64::from(r.contact_velocity_mps.unwrap()) - v).abs() < 1.0e-4 * v);
}

/// The margin is the belted RTTF less the fire command's time.
#[test]
fn the_margin_is_against_the_belted_rttf() {
    let mut ev = Evaluator::new(&config().with_occupant(Some(belt(0.0, 7.8, 0.0)))).unwrap();
    for (k, x) in halfsine(2000).into_iter().enumerate() {
        ev.step(x);
        if k == 100 {
            assert!(ev.command_fire());
        }
    }
    let r = ev.clearance(0).unwrap();
    let want = r.rttf_s.unwrap() - 100.0 * H;
    assert_eq!(r.margin_s, Some(want));
}

/// With the threshold origin the occupant starts at the evaluator's time
/// zero (the first sample over the threshold, the debounce integrated), and
/// a second event starts it afresh: the results of an event are those of a
/// fresh evaluator given that event alone.
#[test]
fn time_origin_and_rearm_follow_the_kinematics() {
    let r = belt(0.01, 4.0, 0.3);
    let cfg = config()
        .with_origin(TimeOrigin::Threshold)
        .with_event_end(0.02, 1.0)
        .with_occupant(Some(r));
    let pulse = halfsine(1500);
    let mut quiet = vec![0.0_f32; 400];
    quiet.extend_from_slice(&pulse);
    let mut ev = Evaluator::new(&cfg).unwrap();
    let mut alone = Evaluator::new(&cfg).unwrap();
    for &x in &quiet {
        alone.step(x);
    }
    // A first event that reaches nothing and ends (a 4 g, 5 ms bump), then
    // quiet, then the pulse.
    let mut stream = vec![0.0_f32; 50];
    stream.extend(core::iter::repeat_n(4.0 * 9.81, 50));
    stream.extend(core::iter::repeat_n(0.0, 500));
    stream.extend_from_slice(&quiet);
    for &x in &stream {
        ev.step(x);
    }
    assert_eq!(ev.events(), 2);
    assert_eq!(ev.clearance(0), alone.clearance(0));
    assert_eq!(ev.clearance(1), alone.clearance(1));
    assert_eq!(
        ev.occupant().unwrap().peak_decel(),
        alone.occupant().unwrap().peak_decel()
    );
    assert!(ev.clearance(0).unwrap().t_clearance_s.is_some());
}

/// A gap is held in the occupant as in the kinematics (`RestrainedOccupant::hold`),
/// and a NaN sample is the last deceleration held.
#[test]
fn gaps_and_nan_are_held_as_the_kinematics_hold_them() {
    let r = belt(0.0, 7.8, 0.1);
    let samples = halfsine(1200);
    let mut ev = Evaluator::new(&config().with_occupant(Some(r))).unwrap();
    let mut occ = RestrainedOccupant::<2>::new(&r, H, &[0.127, 0.1524], Some(15.0)).unwrap();
    occ.reset(samples[0]);
    ev.step(samples[0]);
    for (k, &x) in samples.iter().enumerate().skip(1) {
        if k == 300 {
            ev.report_gap(7);
            occ.hold(7);
        }
        if k == 500 {
            ev.step(f32::NAN);
            occ.step(f32::NAN);
        }
        ev.step(x);
        occ.step(x);
    }
    let o = ev.occupant().unwrap();
    assert_eq!(o.travel().to_bits(), occ.travel().to_bits());
    assert_eq!(o.time_s(), ev.time_s());
    assert_eq!(
        ev.clearance(0).unwrap().t_clearance_s,
        occ.crossing(0).unwrap().t_s
    );
    assert!(ev.degraded());
}

/// The restraint's errors are configuration errors with their own codes
/// and the occupant's texts; `resized` carries the restraint.
#[test]
fn the_restraint_is_validated_and_carried() {
    assert!(Restraint::new(0.0, 200.0, 0.0).is_err());
    for (e, code) in [
        (ConfigError::RestraintSlack, 9),
        (ConfigError::RestraintFrequency, 10),
        (ConfigError::RestraintDamping, 11),
    ] {
        assert_eq!(e.code(), code);
        assert_eq!(ConfigError::from_code(code), Some(e));
    }
    assert!(
        ConfigError::RestraintFrequency
            .message()
            .contains("0.5 to 100 Hz")
    );
    let r = belt(0.005, 7.8, 0.0);
    let cfg = config().with_occupant(Some(r));
    assert_eq!(cfg.validate(), Ok(()));
    assert_eq!(cfg.resized::<8>().occupant, Some(r));
    assert_eq!(cfg.resized::<8>().resized::<2>(), cfg);
    assert!(Evaluator::new(&cfg).unwrap().occupant().is_some());
    assert!(Evaluator::new(&config()).unwrap().occupant().is_none());
}

fn sample() -> impl Strategy<Value = f32> {
    prop_oneof![
        8 => -50.0f32..500.0,
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => -1.0e30f32..1.0e30,
        1 => any::<f32>(),
    ]
}

/// One input to the evaluator: a sample, or a gap of some samples.
#[derive(Clone, Debug)]
enum Input {
    Sample(f32),
    Gap(u32),
}

fn input() -> impl Strategy<Value = Input> {
    prop_oneof![
        30 => sample().prop_map(Input::Sample),
        1 => (0u32..2000).prop_map(Input::Gap),
    ]
}

fn feed(ev: &mut Evaluator<2>, x: &Input) -> rttf_core::StepOutcome {
    match *x {
        Input::Sample(s) => ev.step(s),
        Input::Gap(n) => ev.report_gap(n),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// An infinite slack through the evaluator is the unbelted evaluator
    /// exactly: every outcome and every result, on any input (faults, gaps,
    /// either origin, events ending and re-arming).
    #[test]
    fn infinite_slack_is_free_flight_through_the_evaluator(
        inputs in proptest::collection::vec(input(), 1..1500),
        threshold in any::<bool>(),
        f in 0.5f32..100.0,
        zeta in 0.0f32..1.99,
        block in 1usize..64,
    ) {
        let origin = if threshold { TimeOrigin::Threshold } else { TimeOrigin::FirstSample };
        let base = config().with_origin(origin).with_event_end(0.005, 0.2);
        let mut free = Evaluator::new(&base).unwrap();
        let belted_cfg = base.with_occupant(Some(belt(f32::INFINITY, f, zeta)));
        let mut belted = Evaluator::new(&belted_cfg).unwrap();
        let mut blocked = Evaluator::new(&belted_cfg).unwrap();
        for x in &inputs {
            prop_assert_eq!(feed(&mut free, x), feed(&mut belted, x));
            prop_assert_eq!(free.reached_mask(), belted.reached_mask());
            prop_assert_eq!(free.kinematics(), belted.kinematics());
        }
        for i in 0..2 {
            prop_assert_eq!(free.clearance(i), belted.clearance(i));
        }
        prop_assert_eq!(free.phase(), belted.phase());
        // The block path with a restraint is the sample path.
        let samples: Vec<f32> = inputs
            .iter()
            .filter_map(|x| match x { Input::Sample(s) => Some(*s), Input::Gap(_) => None })
            .collect();
        let mut one = Evaluator::new(&belted_cfg).unwrap();
        for &s in &samples {
            one.step(s);
        }
        for chunk in samples.chunks(block) {
            blocked.step_block(chunk);
        }
        for i in 0..2 {
            prop_assert_eq!(one.clearance(i), blocked.clearance(i));
        }
    }

    /// No panic and a bounded state on any input with any valid restraint.
    #[test]
    fn no_panic_and_bounded_state(
        inputs in proptest::collection::vec(input(), 1..1500),
        slack in prop_oneof![Just(0.0f32), 0.0f32..0.5, Just(f32::INFINITY)],
        f in 0.5f32..100.0,
        zeta in 0.0f32..1.99,
        threshold in any::<bool>(),
        make_clean in any::<bool>(),
    ) {
        let inputs: Vec<Input> = if make_clean {
            inputs
                .iter()
                .map(|x| match *x {
                    Input::Sample(s) if s.is_finite() => Input::Sample(s.clamp(-50.0, 499.0)),
                    _ => Input::Sample(100.0),
                })
                .collect()
        } else {
            inputs
        };
        let origin = if threshold { TimeOrigin::Threshold } else { TimeOrigin::FirstSample };
        let cfg = config()
            .with_origin(origin)
            .with_occupant(Some(belt(slack, f, zeta)));
        let mut ev = Evaluator::new(&cfg).unwrap();
        // A gap, or samples beyond a crash pulse's range, can make a
        // crossing solve find a later root of several (a fault: docs of
        // `RestrainedOccupant::hold`); the order of the two crossings is
        // held on clean input.
        let clean = inputs
            .iter()
            .all(|x| matches!(x, Input::Sample(s) if (-50.0..500.0).contains(s)));
        for x in &inputs {
            feed(&mut ev, x);
            let o = ev.occupant().unwrap();
            prop_assert!(o.travel().is_finite() && o.velocity().is_finite());
            prop_assert!(o.occupant_decel().is_finite() && o.occupant_decel() >= 0.0);
            prop_assert!(o.peak_decel().value.is_finite());
        }
        for i in 0..2 {
            let r = ev.clearance(i).unwrap();
            prop_assert!(r.t_clearance_s.is_none_or(f32::is_finite));
            prop_assert!(r.contact_velocity_mps.is_none_or(f32::is_finite));
            prop_assert_eq!(r.t_clearance_s.is_some(), r.known_step.is_some());
            if let (true, Some(b), Some(f)) = (clean, r.t_clearance_s, r.free_flight_t_s) {
                // The belt never beats free flight (to a rounding).
                prop_assert!(b >= f - 1.0e-6, "{} {}", b, f);
            }
        }
    }
}

/// The occupant's state, bit for bit, for comparisons (f32 fields as bits:
/// NaN-safe and exact).
fn occupant_bits<const N: usize>(o: &RestrainedOccupant<N>) -> [u32; 10] {
    let peak = o.peak_decel();
    let eta = o.ridedown_efficiency().map_or(u32::MAX, f32::to_bits);
    [
        o.travel().to_bits(),
        o.velocity().to_bits(),
        o.vehicle_delta_v().to_bits(),
        o.occupant_decel().to_bits(),
        peak.value.to_bits(),
        peak.t_s.to_bits(),
        eta,
        o.time_s().to_bits(),
        u32::from(o.reached_mask()) | (u32::from(o.in_contact()) << 8),
        o.contact().map_or(u32::MAX, |c| c.t_s.to_bits()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The evaluator steps its occupant with what the step has computed
    /// (the conditioned deceleration, the vehicle's velocity change, the
    /// step count): the state is the standalone occupant's stepped on the
    /// evaluator's conditioned decelerations, bit for bit, after every
    /// sample and gap, on any input, in either unit and sign, with or
    /// without a full scale. So the evaluator's conditioning leaves nothing
    /// for the occupant's own to do: finite, magnitude at most
    /// `MAX_DECEL_MPS2` (the saturated sample included).
    #[test]
    fn the_evaluators_occupant_is_the_standalone_one_on_its_decelerations(
        inputs in proptest::collection::vec(
            prop_oneof![30 => sample().prop_map(Input::Sample), 1 => (0u32..50).prop_map(Input::Gap)],
            1..1500,
        ),
        g in any::<bool>(),
        full_scale in prop_oneof![Just(f32::INFINITY), 1.0f32..2.0e5],
        slack in prop_oneof![Just(0.0f32), 0.0f32..0.1],
        f in 0.5f32..100.0,
        zeta in 0.0f32..1.99,
    ) {
        use rttf_core::evaluator::MAX_DECEL_MPS2;
        let base = if g {
            config().with_unit(AccelUnit::G).with_sign(SignConvention::SaeJ211)
        } else {
            config()
        };
        let r = belt(slack, f, zeta);
        let cfg = base.with_full_scale(full_scale).with_occupant(Some(r));
        let mut ev = Evaluator::new(&cfg).unwrap();
        let mut occ = RestrainedOccupant::<2>::new(&r, H, &[0.127, 0.1524], Some(15.0)).unwrap();
        let mut started = false;
        for x in &inputs {
            match *x {
                Input::Sample(s) => {
                    ev.step(s);
                    let d = ev.kinematics().decel;
                    prop_assert!(d.is_finite() && d.abs() <= MAX_DECEL_MPS2, "{} from {}", d, s);
                    if started {
                        occ.step(d);
                    } else {
                        occ.reset(d);
                        started = true;
                    }
                }
                Input::Gap(n) => {
                    ev.report_gap(n);
                    if started {
                        occ.hold(n);
                    }
                }
            }
            let o = ev.occupant().unwrap();
            prop_assert_eq!(occupant_bits(o), occupant_bits(&occ));
        }
    }
}

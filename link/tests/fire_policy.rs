//! The link's software device applies the fire policy the `Configure`
//! carries, the reference predictor included, by the same rule as the
//! firmware (core's `FireLogic`): checked against the evaluator's own
//! record of where the predictor first flagged.

use rttf_core::sensing::Algorithm;
use rttf_core::{Config, Evaluator};
use rttf_link::{
    EvaluatorApp, FirePolicy, HostSession, LinkConfig, Loopback, ReplayOptions, SessionPolicy,
    Status,
};

const T: f32 = 1.0e-4;

/// A 20 g square pulse (SAE J211: negative), 80 ms.
fn pulse() -> Vec<f32> {
    vec![-20.0; 800]
}

fn replay(policy: FirePolicy, algorithm: Option<&Algorithm>, fire_after: Option<u32>) -> Status {
    let core = Config::<2>::new(T);
    let mut config = LinkConfig::from_config(&core)
        .unwrap()
        .with_fire_policy(policy);
    if let Some(a) = algorithm {
        config = config.with_algorithm(a);
    }
    let app = EvaluatorApp::<2>::new();
    let mut session = HostSession::new(Loopback::new(app), SessionPolicy::default(), 7);
    let options = ReplayOptions {
        block_len: 32,
        fire_after,
    };
    session
        .replay(&config, &pulse(), &options, |_, _| {})
        .unwrap()
}

/// Where the reference predictor first flags on the pulse, by the core
/// alone.
fn predictor_step() -> u32 {
    let mut ev = Evaluator::new(&Config::<2>::new(T)).unwrap();
    for &x in &pulse() {
        ev.step(x);
    }
    ev.clearance(0).unwrap().fire_required_step.unwrap()
}

#[test]
fn the_software_device_fires_on_the_predictor_when_the_policy_says_so() {
    let want = predictor_step();
    // s = A t^2 / 2 with A = 196.13 m/s^2: the travel projected over 30 ms
    // reaches 127 mm well inside the pulse.
    assert!(want > 0 && want < 400, "{want}");
    let s = replay(FirePolicy::default(), None, None);
    assert!(s.fired);
    assert_eq!(s.fire_step, Some(want));
    assert_eq!(s.fire_pulses, 1, "once");
}

#[test]
fn without_the_predictor_in_the_policy_it_does_not_fire() {
    let policy = FirePolicy {
        on_predictor: false,
        on_command: true,
    };
    let s = replay(policy, None, None);
    assert!(!s.fired);
    assert_eq!(s.fire_step, None);
    assert_eq!(s.fire_pulses, 0);
    // The predictor still flags: only the line does not follow it.
    assert_eq!(s.clearances()[0].fire_required_step, Some(predictor_step()));
}

#[test]
fn a_command_fires_only_when_the_policy_allows_it() {
    let on = FirePolicy {
        on_predictor: false,
        on_command: true,
    };
    let s = replay(on, None, Some(100));
    // Time zero is the first sample: sample 100 is step 100.
    assert_eq!(s.fire_step, Some(100));
    assert_eq!(s.fire_ignored, 0);
    let off = FirePolicy {
        on_predictor: false,
        on_command: false,
    };
    let s = replay(off, None, Some(100));
    assert_eq!(s.fire_step, None);
    assert_eq!(s.fire_ignored, 1);
}

#[test]
fn the_algorithm_fires_first_and_once() {
    // dv = A t reaches 1.0 m/s after 5.099 ms: step 51, before the
    // predictor; the predictor's later flag fires nothing more.
    let a: Algorithm = "window:window=0.01,threshold=1.0".parse().unwrap();
    let s = replay(FirePolicy::default(), Some(&a), None);
    assert_eq!(s.sensor_fire_step, Some(51));
    assert_eq!(s.fire_step, Some(51));
    assert_eq!(s.fire_pulses, 1);
}

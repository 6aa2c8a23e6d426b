//! The replay application behind the link, end to end on the host: the
//! same `ReplayApp` the `replay` binary runs, through a `HostSession`.

mod common;

use common::{LogPin, spring_mass};
use rttf_core::{Config, Evaluator};
use rttf_firmware::{FireSettings, Firmware, ReplayApp};
use rttf_link::{
    ErrorCode, FirePolicy, HostSession, LinkConfig, LinkPhase, Loopback, ReplayOptions,
    SessionError, SessionPolicy, Status,
};

fn device(log: &LogPin) -> Loopback<ReplayApp<8, LogPin>> {
    let fw = Firmware::new(
        &Config::<8>::new(1.0e-4),
        log.clone(),
        FireSettings::default(),
    )
    .unwrap();
    Loopback::new(ReplayApp::new(fw))
}

#[test]
fn replay_matches_the_core_and_fires_on_command() {
    let samples = spring_mass(14.0 * 0.447_04, 0.254, 1600);
    let core = Config::<2>::new(1.0e-4).with_clearances(&[0.127, 0.1524]);
    let mut ev = Evaluator::new(&core).unwrap();
    for &x in &samples {
        ev.step(x);
    }
    let want = Status::from_evaluator(&ev);

    let log = LogPin::default();
    let mut session = HostSession::new(device(&log), SessionPolicy::default(), 42);
    // Not configured yet: refused.
    assert!(matches!(
        session.samples(0, &[0.0]),
        Err(SessionError::Refused(e)) if e.code == ErrorCode::NotConfigured
    ));
    // The host's algorithm fires at sample 250 (25 ms); the predictor may not.
    let config = LinkConfig::from_config(&core)
        .unwrap()
        .with_fire_policy(FirePolicy {
            on_predictor: false,
            on_command: true,
        });
    let options = ReplayOptions {
        block_len: 32,
        fire_after: Some(250),
    };
    let got = session
        .replay(&config, &samples, &options, |_, _| {})
        .unwrap();
    assert_eq!(got.clearances(), want.clearances());
    assert_eq!(got.travel_m.to_bits(), want.travel_m.to_bits());
    assert_eq!(got.phase, LinkPhase::Latched);
    assert_eq!(got.session, 42);
    assert_eq!(got.fire_step, Some(250));
    assert_eq!(got.fire_pulses, 1);
    assert_eq!(*log.0.borrow(), vec![false, true, false]);
    assert_eq!(got.link.faults(), 0);
    assert_eq!(got.next_sample as usize, samples.len());
    // A rejected configuration is reported with the core's reason.
    let mut bad = config;
    bad.core.sample_period_s = 1.0;
    assert!(matches!(
        session.configure(&bad),
        Err(SessionError::Refused(e)) if e.code == ErrorCode::ConfigRejected
    ));
}

/// With a restraint in the `Configure` the device streams the belted
/// occupant: every status, frame after frame, equals the host's evaluator
/// on the samples sent so far (the belted travel and the belted
/// requirement included), and the last is the core's result.
#[test]
fn replay_streams_the_belted_occupant_step_for_step() {
    use rttf_core::occupant::Restraint;
    let samples = spring_mass(35.0 * 0.447_04, 0.6, 1600);
    let restraint = Restraint::new(0.0, 7.8, 0.1).unwrap();
    let core = Config::<2>::new(1.0e-4)
        .with_clearances(&[0.127, 0.1524])
        .with_impact_speed(15.6)
        .with_occupant(Some(restraint));
    let mut ev = Evaluator::new(&core).unwrap();
    let log = LogPin::default();
    let mut session = HostSession::new(device(&log), SessionPolicy::default(), 7);
    let config = LinkConfig::from_config(&core).unwrap();
    let options = ReplayOptions {
        block_len: 32,
        fire_after: None,
    };
    let mut sent = 0usize;
    let mut frames = 0;
    let got = session
        .replay(&config, &samples, &options, |_, status| {
            // The device's status after the samples it has applied.
            let next = status.next_sample as usize;
            for &x in &samples[sent..next] {
                ev.step(x);
            }
            sent = next;
            let want = Status::from_evaluator(&ev);
            assert_eq!(
                status.occupant_travel_m.map(f32::to_bits),
                want.occupant_travel_m.map(f32::to_bits)
            );
            assert_eq!(status.clearances(), want.clearances());
            assert_eq!(status.reached_mask, want.reached_mask);
            frames += 1;
        })
        .unwrap();
    assert!(frames > 10, "{frames} statuses compared");
    let mut alone = Evaluator::new(&core).unwrap();
    for &x in &samples {
        alone.step(x);
    }
    let want = Status::from_evaluator(&alone);
    assert_eq!(got.clearances(), want.clearances());
    assert_eq!(got.occupant_travel_m, want.occupant_travel_m);
    assert!(got.occupant_travel_m.is_some());
    // The belted requirement is later than free flight's.
    let r = alone.clearance(0).unwrap();
    assert!(r.t_clearance_s.unwrap() > r.free_flight_t_s.unwrap());
    assert_eq!(got.clearances()[0].t_clearance_s, r.t_clearance_s);
}

/// The configured fire algorithm runs on the device, latched, and drives
/// the fire line once; its fire step is the host's `Sensor` over the same
/// evaluator, for every built-in.
#[test]
fn configured_algorithm_drives_the_fire_line() {
    use rttf_core::sensing::{Algorithm, AlgorithmKind, Sensor};
    let samples = spring_mass(14.0 * 0.447_04, 0.254, 1600);
    let core = Config::<2>::new(1.0e-4).with_clearances(&[0.127, 0.1524]);
    for kind in AlgorithmKind::ALL {
        let algorithm = Algorithm::new(kind);
        let mut ev = Evaluator::new(&core).unwrap();
        let mut sensor = Sensor::new(algorithm.clone());
        for &x in &samples {
            ev.step(x);
            if sensor.update(&ev) && ev.fire_step().is_none() {
                ev.command_fire();
            }
        }
        let log = LogPin::default();
        let mut session = HostSession::new(device(&log), SessionPolicy::default(), 7);
        let config = LinkConfig::from_config(&core)
            .unwrap()
            .with_fire_policy(FirePolicy {
                on_predictor: false,
                on_command: false,
            })
            .with_algorithm(&algorithm);
        let got = session
            .replay(&config, &samples, &ReplayOptions::default(), |_, _| {})
            .unwrap();
        assert_eq!(got.algorithm, Some(kind));
        assert_eq!(got.sensor_fire_step, sensor.fire_step(), "{kind}");
        assert!(got.sensor_fire_step.is_some(), "{kind} never fired");
        assert_eq!(got.fire_step, got.sensor_fire_step, "{kind}");
        assert_eq!(got.fire_pulses, 1, "{kind}");
        assert_eq!(*log.0.borrow(), vec![false, true, false], "{kind}");
        assert_eq!(got.clearances(), Status::from_evaluator(&ev).clearances());
    }
    // A parameter out of range is refused with its index.
    let log = LogPin::default();
    let mut session = HostSession::new(device(&log), SessionPolicy::default(), 8);
    let mut wire = rttf_link::LinkAlgorithm::defaults(AlgorithmKind::Immunity);
    wire.values[1] = f32::NAN;
    let mut config = LinkConfig::from_config(&core).unwrap();
    config.algorithm = Some(wire);
    assert!(matches!(
        session.configure(&config),
        Err(SessionError::Refused(e)) if e.code == ErrorCode::AlgorithmRejected && e.detail == 1
    ));
}

/// The firmware and the link's software device (`EvaluatorApp`) apply one
/// fire policy (core's `FireLogic`): for every policy, with and without an
/// algorithm and a `Fire` command, their statuses are equal, the fire line's
/// pulses, hold and ignored commands included (link counters aside).
#[test]
fn firmware_and_software_device_fire_alike() {
    use rttf_core::sensing::{Algorithm, AlgorithmKind};
    use rttf_link::EvaluatorApp;
    let samples = spring_mass(14.0 * 0.447_04, 0.254, 1600);
    let core = Config::<2>::new(1.0e-4).with_clearances(&[0.127, 0.1524]);
    let mut fired = 0;
    for (on_predictor, on_command) in [(true, true), (true, false), (false, true), (false, false)] {
        for algorithm in [None, Some(Algorithm::new(AlgorithmKind::ALL[1]))] {
            for fire_after in [None, Some(300)] {
                let mut config =
                    LinkConfig::from_config(&core)
                        .unwrap()
                        .with_fire_policy(FirePolicy {
                            on_predictor,
                            on_command,
                        });
                if let Some(a) = &algorithm {
                    config = config.with_algorithm(a);
                }
                let options = ReplayOptions {
                    block_len: 16,
                    fire_after,
                };
                let log = LogPin::default();
                let mut fw = HostSession::new(device(&log), SessionPolicy::default(), 9);
                let mut sw = HostSession::new(
                    Loopback::new(EvaluatorApp::<8>::new()),
                    SessionPolicy::default(),
                    9,
                );
                let mut a = fw.replay(&config, &samples, &options, |_, _| {}).unwrap();
                let b = sw.replay(&config, &samples, &options, |_, _| {}).unwrap();
                a.link = b.link;
                let case = (on_predictor, on_command, algorithm.is_some(), fire_after);
                assert_eq!(a, b, "{case:?}");
                fired += usize::from(a.fired);
            }
        }
    }
    // The cases are not all "no fire".
    assert!(fired >= 8, "{fired}");
}

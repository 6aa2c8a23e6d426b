//! The fire-algorithm interface (`rttf_core::sensing`) against the
//! evaluator: `dv-gate` is the reference predictor step for step, the
//! built-ins fire at hand-computed steps, and the parameter tables reject
//! what they should, by name.

use rttf_core::models::{Model, ModelKind, PulseModel};
use rttf_core::sensing::{
    Algorithm, AlgorithmKind, DvGate, FireAlgorithm, Immunity, ParamError, Predicted, Sensor,
    Window,
};
use rttf_core::units::G0;
use rttf_core::{AccelUnit, Config, Evaluator, SignConvention};

const T: f32 = 1.0e-4; // 10 kHz

/// Runs `samples` (m/s^2, deceleration positive) through an evaluator and a
/// sensor; returns the sensor's fire step, the first step at which the
/// evaluator's reference predictor flagged clearance 0, and the evaluator.
fn run<const N: usize, A: FireAlgorithm>(
    config: &Config<N>,
    algorithm: A,
    samples: impl IntoIterator<Item = f32>,
) -> (Option<u32>, Option<u32>, Evaluator<N>) {
    let config = config
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_sign(SignConvention::DecelerationPositive);
    let mut ev = Evaluator::new(&config).unwrap();
    let mut sensor = Sensor::new(algorithm);
    let mut flag = None;
    for x in samples {
        let out = ev.step(x);
        if out.fire_required & 1 != 0 && flag.is_none() {
            flag = Some(ev.step_index());
        }
        sensor.update(&ev);
    }
    (sensor.fire_step(), flag, ev)
}

fn model(kind: ModelKind, dv: f64, duration: f64) -> Model {
    // The sine model's pulse lasts `duration` with impact speed dv / 2.
    let v = if kind == ModelKind::Sine {
        dv / 2.0
    } else {
        dv
    };
    Model::from_delta_v_duration(kind, v, duration).unwrap()
}

fn sampled(m: &Model, period: f64) -> impl Iterator<Item = f32> + '_ {
    let n = ((m.duration() + 0.05) / period).ceil() as usize;
    (0..n).map(move |i| m.sampled_decel(i as f64 * period) as f32)
}

#[test]
fn dv_gate_fires_at_the_reference_predictors_step_over_the_closed_form_grid() {
    let (mut runs, mut fired) = (0, 0);
    for kind in ModelKind::ALL {
        for dv in [4.0, 8.0, 12.0, 16.0, 20.0] {
            for duration in [0.040, 0.070, 0.100, 0.150] {
                let m = model(kind, dv, duration);
                for rate in [2_000.0, 10_000.0, 20_000.0] {
                    let period = 1.0 / rate;
                    for gate in [0.0, 2.0, 3.7, 6.0] {
                        for (clearance, inflation) in [(0.127, 0.030), (0.200, 0.020)] {
                            // Two clearances: the algorithm is the first one's.
                            let config = Config::<2>::new(period as f32)
                                .with_clearances(&[clearance, 0.3])
                                .with_inflation(inflation)
                                .with_fire_gate(gate);
                            let a = DvGate::from_config(&config).unwrap();
                            let (fire, flag, ev) = run(&config, a, sampled(&m, period));
                            assert_eq!(
                                fire, flag,
                                "{kind} dv {dv} T {duration} at {rate} Hz, gate {gate}, {clearance} m"
                            );
                            if let Some(r) = ev.clearance(0)
                                && r.fire_required_step.is_some()
                            {
                                assert_eq!(r.fire_required_step, fire);
                            }
                            runs += 1;
                            fired += usize::from(fire.is_some());
                        }
                    }
                }
            }
        }
    }
    // Not vacuous: most of the grid fires, some does not (the 6 m/s gate
    // holds the 4 m/s pulses).
    assert!(fired > runs / 2 && fired < runs, "{fired} of {runs}");
}

#[test]
fn dv_gate_on_a_30_g_square_wave_fires_when_the_gate_opens() {
    // dv = A n T with A = 30 g = 294.2 m/s^2 (time zero at the first
    // sample, held): dv > 3.7 m/s from n = 3.7 / 0.029420 = 125.8, so step
    // 126; the projection is far past 127 mm by then.
    let a = 30.0 * G0 as f32;
    let config = Config::<1>::new(T);
    let (fire, flag, _) = run(&config, DvGate::default(), core::iter::repeat_n(a, 500));
    assert_eq!(fire, Some(126));
    assert_eq!(flag, Some(126));
}

#[test]
fn window_on_a_square_wave_and_a_ramp_fires_at_the_hand_computed_step() {
    // 20 g square: dv = A n T = 1.0 m/s at n = 1 / 0.0196133 = 50.99: 51.
    let a = 20.0 * G0 as f32;
    let config = Config::<1>::new(T);
    let (fire, ..) = run(&config, Window::default(), core::iter::repeat_n(a, 500));
    assert_eq!(fire, Some(51));
    // Ramp d = k t, k = 1.2e4 m/s^3 (exact on the first-order hold):
    // dv = k t^2 / 2, so dv_W = k W (t - W/2) = 120 (t - 0.005) for t > W,
    // = 1.0 m/s at t = 13.33 ms: step 134 (133: 0.996 m/s).
    let k = 1.2e4_f32;
    let ramp = (0..400).map(|n| k * n as f32 * T);
    let (fire, ..) = run(&config, Window::default(), ramp);
    assert_eq!(fire, Some(134));
}

/// A hammer blow: 100 g for 1 ms (ten samples at 10 kHz), then nothing.
fn hammer() -> impl Iterator<Item = f32> {
    core::iter::repeat_n(100.0 * G0 as f32, 10).chain(core::iter::repeat_n(0.0, 2000))
}

#[test]
fn no_built_in_fires_on_a_hammer_blow_with_its_defaults() {
    // dv = A T (9 + 1/2) = 0.93 m/s (the hold ramps the last sample down).
    // window: 0.93 < 1.0. dv-gate: 0.93 < 3.7. immunity: 0.93 < 1.6.
    // predicted: dv_W = 0.93 >= 0.5, but s_pred <= s + 0.93 T_f +
    // (0.93 / W) T_f^2 / 2 = 0.0005 + 0.028 + 0.042 = 0.07 m < 0.127 m, and
    // falls once the blow leaves the window.
    let (_, _, ev) = run(&Config::<1>::new(T), DvGate::default(), hammer().take(20));
    assert!((ev.delta_v() - 0.9316).abs() < 1e-3, "{}", ev.delta_v());
    for kind in AlgorithmKind::ALL {
        let (fire, ..) = run(&Config::<1>::new(T), Algorithm::new(kind), hammer());
        assert_eq!(fire, None, "{kind}");
    }
}

#[test]
fn predicted_on_a_square_wave_fires_at_the_hand_computed_step() {
    // 20 g: s_pred = A (t^2/2 + 0.075 t) for t < W reaches 0.127 m at
    // t = -0.075 + sqrt(0.075^2 + 2 * 0.127 / A) = 8.19 ms: step 82.
    let a = 20.0 * G0 as f32;
    let (fire, ..) = run(
        &Config::<1>::new(T),
        Predicted::default(),
        core::iter::repeat_n(a, 500),
    );
    assert_eq!(fire, Some(82));
    // A 0.1 ms horizon (no projection to speak of) fires when the travel
    // itself is at the clearance: s = A t^2 / 2 + A t T_f + ... ~ 0.127 m at
    // t = 35.9 ms; with a severity above the pulse's dv_W (1.96 m/s) never.
    let p = Predicted::new(0.127, 0.0001, 0.010, 0.5).unwrap();
    let (fire, ..) = run(&Config::<1>::new(T), p, core::iter::repeat_n(a, 500));
    let n = fire.unwrap();
    assert!((358..=360).contains(&n), "{n}");
    let p = Predicted::new(0.127, 0.030, 0.010, 2.0).unwrap();
    let (fire, ..) = run(&Config::<1>::new(T), p, core::iter::repeat_n(a, 500));
    assert_eq!(fire, None);
}

#[test]
fn immunity_fires_through_the_velocity_edge_only() {
    // Ramp d = k t: dv = k t^2 / 2, s = k t^3 / 6. k = 1e4 m/s^3: dv = 1.6
    // m/s at t = sqrt(3.2e-4) = 17.89 ms, s = 9.5 mm < 20 mm: step 179.
    let config = Config::<1>::new(T);
    let ramp = |k: f32| (0..1500).map(move |n| k * n as f32 * T);
    let (fire, ..) = run(&config, Immunity::default(), ramp(1.0e4));
    assert_eq!(fire, Some(179));
    // k = 1e3: dv = 1.6 m/s at 56.6 ms with s = 30 mm: through the travel
    // edge (at 49.3 ms), never fired.
    let (fire, ..) = run(&config, Immunity::default(), ramp(1.0e3));
    assert_eq!(fire, None);
}

#[test]
fn a_fire_is_latched_for_the_event_and_cleared_by_the_next() {
    use rttf_core::TimeOrigin;
    // Two 20 g blocks of 15 ms, 100 ms apart, threshold origin. Each block
    // moves the occupant 22 mm + 2.9 m/s * 20 ms = 81 mm before its event
    // ends (20 ms quiet), short of 127 mm, so the evaluator re-arms and
    // sees the second block as a second event (a block that reached the
    // clearance would latch the evaluator until reset).
    let a = 20.0 * G0 as f32;
    let block = || core::iter::repeat_n(a, 150).chain(core::iter::repeat_n(0.0, 1000));
    let config = Config::<1>::new(T).with_origin(TimeOrigin::Threshold);
    let config = config
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_sign(SignConvention::DecelerationPositive);
    let mut ev = Evaluator::new(&config).unwrap();
    let mut sensor = Sensor::new(Window::default());
    let mut fires = Vec::new();
    let mut was = false;
    for x in block().chain(block()) {
        let o = ev.step(x);
        let now = sensor.update(&ev);
        if o.event_started {
            was = false;
        }
        assert!(now || !was, "un-fired inside an event");
        if now && !was {
            fires.push((ev.events(), sensor.fire_step().unwrap()));
        }
        was = now;
    }
    // Threshold origin: time zero at the first sample over 3 g, the event
    // starts after the 1 ms debounce (step 9); dv = 1 m/s at step 51 again.
    assert_eq!(fires, [(1, 51), (2, 51)]);
}

#[test]
fn parameter_tables_are_consistent_and_validated_by_name() {
    for kind in AlgorithmKind::ALL {
        assert_eq!(AlgorithmKind::from_name(kind.name()), Some(kind));
        let a = Algorithm::new(kind);
        assert_eq!(a.kind(), kind);
        let params = kind.params();
        assert!(!params.is_empty());
        for (i, p) in params.iter().enumerate() {
            assert!(
                params[..i].iter().all(|q| q.name != p.name),
                "{kind}: {} twice",
                p.name
            );
            assert!(
                p.min <= p.default && p.default <= p.max,
                "{kind}: {}",
                p.name
            );
            assert!(p.accepts(p.default) && p.accepts(p.min) && p.accepts(p.max));
            assert_eq!(a.get(p.name), Some(p.default));
            assert!(!p.doc.is_empty());
            for bad in [
                p.min - (p.max - p.min) * 0.01 - 1e-6,
                p.max * 1.01 + 1e-6,
                f32::NAN,
                f32::INFINITY,
            ] {
                let mut b = a.clone();
                let e = b.set(p.name, bad).unwrap_err();
                assert!(
                    matches!(e, ParamError::OutOfRange { algorithm, param, .. } if algorithm == kind && param.name == p.name),
                    "{kind} {} = {bad}: {e:?}",
                    p.name
                );
                assert_eq!(b, a, "an error changes nothing");
                let msg = e.to_string();
                assert!(
                    msg.contains(p.name) && msg.contains(p.unit.symbol()),
                    "{msg}"
                );
            }
            let mut b = a.clone();
            b.set(p.name, p.max).unwrap();
            assert_eq!(b.get(p.name), Some(p.max));
        }
        assert_eq!(
            a.clone().set("nope", 1.0),
            Err(ParamError::UnknownParameter { algorithm: kind })
        );
        assert_eq!(a.get("nope"), None);
    }
    // Typed constructors check the same table.
    assert!(matches!(
        Window::new(0.010, 50.0),
        Err(ParamError::OutOfRange { param, .. }) if param.name == "threshold"
    ));
    assert!(DvGate::new(-1.0, 0.127, 0.03).is_err());
    assert!(Predicted::new(0.127, 0.03, 0.0, 0.5).is_err());
    assert!(Immunity::new(1.6, f32::NAN).is_err());
    // Specifications.
    let a: Algorithm = "dv-gate:gate=2.5, inflation=0.02".parse().unwrap();
    assert_eq!(a, DvGate::new(2.5, 0.127, 0.02).unwrap().into());
    assert_eq!(
        "dv-gate".parse::<Algorithm>(),
        Ok(Algorithm::new(AlgorithmKind::DvGate))
    );
    assert_eq!(
        "window:".parse::<Algorithm>(),
        Ok(Algorithm::new(AlgorithmKind::Window))
    );
    assert_eq!(
        "gate".parse::<Algorithm>(),
        Err(ParamError::UnknownAlgorithm)
    );
    assert_eq!(
        "window:window".parse::<Algorithm>(),
        Err(ParamError::Syntax {
            algorithm: AlgorithmKind::Window
        })
    );
    assert!(matches!(
        "window:window=10ms".parse::<Algorithm>(),
        Err(ParamError::InvalidValue { param, .. }) if param.name == "window"
    ));
    assert_eq!(
        ParamError::UnknownParameter {
            algorithm: AlgorithmKind::Immunity
        }
        .to_string(),
        "immunity has no such parameter; it has velocity [m/s], travel [m]"
    );
    // The dv-gate's defaults are the evaluator's.
    assert_eq!(
        DvGate::from_config(&Config::<1>::new(T)),
        Ok(DvGate::default())
    );
}

/// The parameter tables are a contract: the replay link carries the values
/// in table order after the kind's code, the C interface indexes them, and
/// the fuzz seeds and the scorecard were made with these defaults. Every
/// row is pinned here, written out by hand, so a change to any of them
/// (order, name, unit, default, range, the text an error quotes) fails.
#[test]
fn parameter_tables_are_pinned_row_by_row() {
    use Unit::{Metre as M, MetrePerSecond as Mps, Second as S};
    use rttf_core::sensing::{Combined, Unit, VtBoundary};
    type Row = (&'static str, Unit, f32, f32, f32, &'static str);
    let expected: [(AlgorithmKind, u8, &str, &[Row]); 6] = [
        (
            AlgorithmKind::DvGate,
            1,
            "dv-gate",
            &[
                (
                    "gate",
                    Mps,
                    3.7,
                    0.0,
                    50.0,
                    "velocity change that must be exceeded before any fire",
                ),
                (
                    "clearance",
                    M,
                    0.127,
                    0.001,
                    10.0,
                    "free travel to the deployed bag",
                ),
                (
                    "inflation",
                    S,
                    0.030,
                    0.0,
                    1.0,
                    "projection horizon: the bag's inflation time",
                ),
            ],
        ),
        (
            AlgorithmKind::Window,
            2,
            "window",
            &[
                ("window", S, 0.010, 0.0005, 0.1, "moving window length"),
                (
                    "threshold",
                    Mps,
                    1.0,
                    0.01,
                    20.0,
                    "velocity change over the window that fires",
                ),
            ],
        ),
        (
            AlgorithmKind::Predicted,
            3,
            "predicted",
            &[
                (
                    "clearance",
                    M,
                    0.127,
                    0.001,
                    10.0,
                    "free travel to the deployed bag",
                ),
                (
                    "horizon",
                    S,
                    0.030,
                    0.0,
                    0.1,
                    "projection horizon: the bag's inflation time",
                ),
                (
                    "window",
                    S,
                    0.010,
                    0.0005,
                    0.1,
                    "window of the severity and the mean deceleration",
                ),
                (
                    "severity",
                    Mps,
                    0.5,
                    0.0,
                    20.0,
                    "velocity change over the window needed to fire",
                ),
            ],
        ),
        (
            AlgorithmKind::Immunity,
            4,
            "immunity",
            &[
                (
                    "velocity",
                    Mps,
                    1.6,
                    0.01,
                    20.0,
                    "velocity edge of the immunity box",
                ),
                (
                    "travel",
                    M,
                    0.020,
                    0.001,
                    1.0,
                    "travel edge of the immunity box",
                ),
            ],
        ),
        (
            AlgorithmKind::VtBoundary,
            5,
            "vt-boundary",
            &[
                (
                    "floor",
                    Mps,
                    1.0,
                    0.01,
                    20.0,
                    "floor of the velocity-time boundary",
                ),
                (
                    "knee",
                    S,
                    0.030,
                    0.001,
                    0.5,
                    "time the boundary's parabola leaves the floor",
                ),
                (
                    "start",
                    S,
                    0.0,
                    0.0,
                    0.1,
                    "no fire before this time from time zero",
                ),
            ],
        ),
        (
            AlgorithmKind::Combined,
            6,
            "combined",
            &[
                (
                    "floor",
                    Mps,
                    0.8,
                    0.01,
                    20.0,
                    "floor of the velocity-time boundary",
                ),
                (
                    "knee",
                    S,
                    0.028,
                    0.001,
                    0.5,
                    "time the boundary's parabola leaves the floor",
                ),
                (
                    "start",
                    S,
                    0.0175,
                    0.0,
                    0.1,
                    "no fire before this time from time zero",
                ),
                ("window", S, 0.0015, 0.0005, 0.1, "window of the severity"),
                (
                    "severity",
                    Mps,
                    0.11,
                    0.0,
                    20.0,
                    "velocity change over the window needed to fire",
                ),
            ],
        ),
    ];
    assert_eq!(AlgorithmKind::ALL.len(), expected.len());
    for ((kind, code, name, rows), listed) in expected.iter().zip(AlgorithmKind::ALL) {
        assert_eq!((*kind, kind.code(), kind.name()), (listed, *code, *name));
        let table = kind.params();
        assert_eq!(table.len(), rows.len(), "{kind}");
        for (p, &(n, unit, default, min, max, doc)) in table.iter().zip(rows.iter()) {
            assert_eq!(
                (p.name, p.unit, p.default, p.min, p.max, p.doc),
                (n, unit, default, min, max, doc),
                "{kind}"
            );
        }
        // The defaults are the values of a default algorithm, in order.
        let defaults: Vec<f32> = rows.iter().map(|r| r.2).collect();
        assert_eq!(
            Algorithm::new(*kind).param_values(),
            &defaults[..],
            "{kind}"
        );
    }
    assert_eq!(AlgorithmKind::MAX_PARAMS, 5);
    // The typed constructors take the parameters in table order, and each
    // accessor reads its own row.
    let v = DvGate::new(1.0, 0.2, 0.01).unwrap();
    assert_eq!(
        (v.gate_mps(), v.clearance_m(), v.inflation_s()),
        (1.0, 0.2, 0.01)
    );
    let v = Window::new(0.02, 2.0).unwrap();
    assert_eq!((v.window_s(), v.threshold_mps()), (0.02, 2.0));
    let v = Predicted::new(0.2, 0.02, 0.005, 1.0).unwrap();
    assert_eq!(
        (
            v.clearance_m(),
            v.horizon_s(),
            v.window_s(),
            v.severity_mps()
        ),
        (0.2, 0.02, 0.005, 1.0)
    );
    let v = Immunity::new(2.0, 0.03).unwrap();
    assert_eq!((v.velocity_mps(), v.travel_m()), (2.0, 0.03));
    let v = VtBoundary::new(2.0, 0.04, 0.001).unwrap();
    assert_eq!((v.floor_mps(), v.knee_s(), v.start_s()), (2.0, 0.04, 0.001));
    let v = Combined::new(2.0, 0.04, 0.001, 0.002, 0.3).unwrap();
    assert_eq!(
        (
            v.floor_mps(),
            v.knee_s(),
            v.start_s(),
            v.window_s(),
            v.severity_mps()
        ),
        (2.0, 0.04, 0.001, 0.002, 0.3)
    );
    // A constructor reports the first parameter out of range, in order.
    assert!(matches!(
        Combined::new(0.0, 0.0, 0.001, 0.002, 0.3),
        Err(ParamError::OutOfRange { algorithm: AlgorithmKind::Combined, param, value })
            if param.name == "floor" && value == 0.0
    ));
    assert!(matches!(
        Predicted::new(0.2, 0.02, 0.005, 21.0),
        Err(ParamError::OutOfRange { param, .. }) if param.name == "severity"
    ));
}

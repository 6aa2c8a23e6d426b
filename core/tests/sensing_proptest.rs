//! Property tests of the fire-algorithm interface: a sensor's fire is never
//! before its algorithm's own decision step, it stays latched for the rest
//! of the event, a new event clears it, and no input (NaN, infinities,
//! saturation, gaps, through the evaluator's conditioning) panics.

use proptest::prelude::*;
use rttf_core::sensing::{Algorithm, AlgorithmKind, FireAlgorithm, SensingInput, Sensor};
use rttf_core::{Config, Evaluator, TimeOrigin};

const T: f32 = 1.0e-4;

/// One thing fed to the evaluator.
#[derive(Clone, Copy, Debug)]
enum Feed {
    Sample(f32),
    Gap(u32),
}

/// A crash-like pulse in g (SAE J211: negative), as runs of levels with
/// quiet stretches between them (so events end and new ones start), up to
/// 4000 samples; `faults` mixes in NaN, infinities, huge values and gaps.
fn feed(faults: bool) -> impl Strategy<Value = Vec<Feed>> {
    let level = prop_oneof![
        6 => (0.0f32..60.0).prop_map(|g| -g),
        1 => Just(0.0f32),
    ];
    let special = prop_oneof![
        Just(Feed::Sample(f32::NAN)),
        Just(Feed::Sample(f32::INFINITY)),
        Just(Feed::Sample(f32::NEG_INFINITY)),
        Just(Feed::Sample(-1.0e30)),
        Just(Feed::Sample(-500.0)),
        (1u32..400).prop_map(Feed::Gap),
    ];
    let run = (level, 1usize..400).prop_map(|(g, n)| vec![Feed::Sample(g); n]);
    let chunk = if faults {
        prop_oneof![4 => run, 1 => special.prop_map(|f| vec![f])].boxed()
    } else {
        run.boxed()
    };
    prop::collection::vec(chunk, 1..30).prop_map(|v| v.into_iter().flatten().take(4000).collect())
}

/// A built-in with every parameter drawn from its valid range.
fn algorithm() -> impl Strategy<Value = Algorithm> {
    let kind = prop::sample::select(AlgorithmKind::ALL.to_vec());
    (
        kind,
        prop::collection::vec(0.0f32..=1.0, AlgorithmKind::MAX_PARAMS),
    )
        .prop_map(|(kind, u)| {
            let mut a = Algorithm::new(kind);
            for (p, u) in kind.params().iter().zip(u) {
                // Log-uniform for positive ranges: small windows and gates too.
                let x = if p.min > 0.0 {
                    p.min * (p.max / p.min).powf(u)
                } else {
                    p.min + (p.max - p.min) * u
                };
                a.set(p.name, x.clamp(p.min, p.max)).unwrap();
            }
            a
        })
}

fn config() -> impl Strategy<Value = Config<1>> {
    (
        any::<bool>(),
        prop_oneof![Just(f32::INFINITY), 50.0f32..200.0],
    )
        .prop_map(|(threshold, full_scale)| {
            let origin = if threshold {
                TimeOrigin::Threshold
            } else {
                TimeOrigin::FirstSample
            };
            Config::<1>::new(T)
                .with_origin(origin)
                .with_full_scale(full_scale)
        })
}

/// Feeds `feed` through an evaluator and a sensor, next to a reference: the
/// bare algorithm, reset at each new event, whose first "fire" of the event
/// the sensor must report at exactly that step, and hold.
fn check(config: &Config<1>, algorithm: Algorithm, feed: &[Feed]) -> Result<u32, TestCaseError> {
    let mut ev = Evaluator::new(config).unwrap();
    let mut sensor = Sensor::new(algorithm.clone());
    let mut bare = algorithm;
    let mut last: Option<SensingInput> = None;
    let mut first: Option<u32> = None;
    let mut fires = 0;
    for &f in feed {
        match f {
            Feed::Sample(x) => ev.step(x),
            Feed::Gap(n) => ev.report_gap(n),
        };
        let before = (sensor.fired(), sensor.fire_step());
        let fired = sensor.update(&ev);
        prop_assert_eq!(fired, sensor.fired());
        let Some(input) = ev.sensing_input() else {
            // Outside an event nothing changes: the last event's latch holds.
            prop_assert_eq!((fired, sensor.fire_step()), before);
            continue;
        };
        let new_event = last.is_none_or(|l| l.event != input.event || input.step < l.step);
        if new_event {
            bare.reset();
            first = None;
        } else {
            prop_assert!(input.step > last.unwrap().step, "steps only go forward");
            // Latched: once fired in this event, fired at the same step.
            if before.0 {
                prop_assert!(fired);
                prop_assert_eq!(sensor.fire_step(), before.1);
            }
        }
        if first.is_none() && bare.decide(&input) {
            first = Some(input.step);
            fires += 1;
        }
        // The fire is the algorithm's first decision of the event: never
        // earlier (nor later) than the step it decided at.
        prop_assert_eq!(sensor.fire_step(), first);
        if let Some(s) = sensor.fire_step() {
            prop_assert!(s <= input.step);
        }
        // Observing the same step again changes nothing.
        prop_assert_eq!(sensor.update(&ev), fired);
        prop_assert_eq!(sensor.fire_step(), first);
        last = Some(input);
    }
    Ok(fires)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn a_fire_is_the_algorithms_first_decision_and_stays_latched(
        config in config(),
        algorithm in algorithm(),
        feed in feed(false),
    ) {
        check(&config, algorithm, &feed)?;
    }

    #[test]
    fn faulty_input_never_panics_and_keeps_the_latch(
        config in config(),
        algorithm in algorithm(),
        feed in feed(true),
    ) {
        check(&config, algorithm, &feed)?;
    }

    #[test]
    fn every_built_in_decides_on_any_input_without_panicking(
        kind in prop::sample::select(AlgorithmKind::ALL.to_vec()),
        steps in prop::collection::vec(any::<u32>(), 1..50),
        values in prop::collection::vec(
            prop_oneof![any::<f32>(), Just(f32::NAN), Just(f32::INFINITY), Just(0.0f32)],
            5,
        ),
    ) {
        // Inputs no evaluator would give: any step order, any period.
        let mut a = Algorithm::new(kind);
        for &step in &steps {
            let mut i = SensingInput::at(step, values[0], values[1], values[2], values[3]);
            i.t_s = values[4];
            let _ = a.decide(&i);
        }
    }
}

#[test]
fn the_property_tests_see_fires() {
    // The properties above are about fires: make sure a plain severe pulse
    // fires every built-in with its defaults, through `check`.
    let feed: Vec<Feed> = core::iter::repeat_n(Feed::Sample(-40.0), 1000)
        .chain(core::iter::repeat_n(Feed::Sample(0.0), 500))
        .collect();
    for kind in AlgorithmKind::ALL {
        let fires = check(&Config::<1>::new(T), Algorithm::new(kind), &feed).unwrap();
        assert_eq!(fires, 1, "{kind}");
    }
}

//! Property tests of the streaming evaluator: each property can fail.

use proptest::prelude::*;
use rttf_core::{Config, Evaluator, TimeOrigin};

const T: f32 = 1.0e-4;

/// A random crash-like pulse: piecewise-constant levels of 0 to 60 g
/// deceleration (SAE J211: negative), 200 to 2000 samples.
fn pulse() -> impl Strategy<Value = Vec<f32>> {
    prop::collection::vec((0.0f32..60.0, 1usize..200), 1..20).prop_map(|levels| {
        levels
            .into_iter()
            .flat_map(|(g, n)| core::iter::repeat_n(-g, n))
            .take(2000)
            .collect()
    })
}

fn run<const N: usize>(config: &Config<N>, samples: &[f32]) -> Evaluator<N> {
    let mut ev = Evaluator::new(config).unwrap();
    ev.step_block(samples);
    ev
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn larger_clearance_is_never_reached_earlier(
        samples in pulse(),
        a in 0.01f32..0.5,
        extra in 0.0f32..0.3,
    ) {
        let b = a + extra;
        let ev = run(&Config::<2>::new(T).with_clearances(&[b, a]), &samples);
        let rb = ev.clearance(0).unwrap();
        let ra = ev.clearance(1).unwrap();
        if let Some(tb) = rb.t_clearance_s {
            let ta = ra.t_clearance_s.expect("the smaller clearance is reached first");
            prop_assert!(ta <= tb, "{a} m at {ta} s, {b} m at {tb} s");
            prop_assert!(ra.known_step.unwrap() <= rb.known_step.unwrap());
        }
    }

    #[test]
    fn scaling_the_pulse_by_k_scales_the_travel_by_k(samples in pulse(), k in 0.1f32..4.0) {
        let config = Config::<1>::new(T).with_event_end(0.3, 0.5);
        let base = run(&config, &samples);
        let scaled: Vec<f32> = samples.iter().map(|x| x * k).collect();
        let ev = run(&config, &scaled);
        // Rounding differs between the two runs: bound it by half an ulp
        // per accumulation step (2000 steps at most).
        let tol = 2000.0 * f32::EPSILON / 2.0;
        let (s, sk) = (base.travel(), ev.travel());
        prop_assert!((sk - k * s).abs() <= tol * (k * s).abs() + 1e-9, "{sk} vs {k} * {s}");
        let (dv, dvk) = (base.delta_v(), ev.delta_v());
        prop_assert!((dvk - k * dv).abs() <= tol * (k * dv).abs() + 1e-9);
    }

    #[test]
    fn scaling_by_a_power_of_two_is_bit_exact(samples in pulse(), m in -3i32..4) {
        let k = 2.0f32.powi(m);
        let config = Config::<1>::new(T).with_event_end(0.3, 0.5).with_clearances(&[9.0]);
        let base = run(&config, &samples);
        let scaled: Vec<f32> = samples.iter().map(|x| x * k).collect();
        let ev = run(&config, &scaled);
        prop_assert_eq!(ev.travel(), k * base.travel());
        prop_assert_eq!(ev.delta_v(), k * base.delta_v());
    }

    #[test]
    fn chunking_the_stream_gives_bit_identical_results(
        samples in pulse(),
        cuts in prop::collection::vec(0usize..2000, 0..10),
        threshold_origin in any::<bool>(),
    ) {
        let origin = if threshold_origin { TimeOrigin::Threshold } else { TimeOrigin::FirstSample };
        let config = Config::<2>::new(T).with_clearances(&[0.127, 0.1524]).with_origin(origin);
        let mut one = Evaluator::new(&config).unwrap();
        for &x in &samples {
            one.step(x);
        }
        let mut cuts: Vec<usize> = cuts.into_iter().map(|c| c.min(samples.len())).collect();
        cuts.sort_unstable();
        let mut chunked = Evaluator::new(&config).unwrap();
        let mut start = 0;
        for c in cuts.into_iter().chain(core::iter::once(samples.len())) {
            chunked.step_block(&samples[start..c]);
            start = c;
        }
        prop_assert_eq!(one.kinematics(), chunked.kinematics());
        for i in 0..2 {
            prop_assert_eq!(one.clearance(i), chunked.clearance(i));
        }
        prop_assert_eq!(one.phase(), chunked.phase());
        prop_assert_eq!(one.step_index(), chunked.step_index());
    }

    #[test]
    fn vehicle_displacement_matches_an_f64_reference_integration(
        samples in pulse(),
        v0 in 1.0f32..30.0,
    ) {
        // x = integral of the vehicle velocity v0 - dv, by the trapezoid rule
        // on a first-order hold in f64 (an independent integration of x, not
        // of s): the core's x = v0 t - s must agree to f32 accumulation.
        let config = Config::<1>::new(T).with_impact_speed(v0).with_event_end(0.3, 0.5);
        let ev = run(&config, &samples);
        let h = f64::from(T);
        let (mut dv, mut x) = (0.0_f64, 0.0_f64);
        let g0 = rttf_core::units::G0;
        for w in samples.windows(2) {
            let (a, b) = (-f64::from(w[0]) * g0, -f64::from(w[1]) * g0);
            // v is quadratic on the segment: Simpson's rule is exact.
            let dv_mid = dv + h / 2.0 * a + (b - a) * h / 8.0;
            let dv_end = dv + h * (a + b) / 2.0;
            let v0 = f64::from(v0);
            x += h / 6.0 * ((v0 - dv) + 4.0 * (v0 - dv_mid) + (v0 - dv_end));
            dv = dv_end;
        }
        let got = f64::from(ev.vehicle_displacement().unwrap());
        let scale = f64::from(v0) * f64::from(ev.time_s()) + f64::from(ev.travel()).abs();
        prop_assert!((got - x).abs() <= 2000.0 * f64::from(f32::EPSILON) * scale + 1e-6, "{got} vs {x}");
    }

    #[test]
    fn arbitrary_samples_never_panic(
        samples in prop::collection::vec(any::<f32>(), 0..3000),
        gaps in prop::collection::vec((0usize..3000, any::<u32>()), 0..4),
        full_scale in prop_oneof![Just(f32::INFINITY), 1.0f32..500.0],
    ) {
        let config = Config::<3>::new(T)
            .with_clearances(&[0.05, 0.127, 0.3])
            .with_full_scale(full_scale)
            .with_impact_speed(15.0);
        let mut ev = Evaluator::new(&config).unwrap();
        for (i, &x) in samples.iter().enumerate() {
            for &(at, n) in &gaps {
                if at == i {
                    ev.report_gap(n);
                }
            }
            ev.step(x);
            if i == 100 {
                ev.command_fire();
            }
        }
        // Every sample is conditioned and counted, whatever the phase: each
        // NaN and infinity once, and each finite sample at or beyond the
        // full scale the evaluator applies (the configured one, or
        // MAX_DECEL_MPS2 in g) once.
        let f = ev.faults();
        let count = |p: &dyn Fn(f32) -> bool| samples.iter().filter(|&&x| p(x)).count() as u32;
        prop_assert_eq!(f.nan, count(&|x: f32| x.is_nan()));
        prop_assert_eq!(f.infinite, count(&|x: f32| x.is_infinite()));
        let limit = full_scale.min(rttf_core::evaluator::MAX_DECEL_MPS2 / rttf_core::units::G0_F32);
        prop_assert_eq!(f.saturated, count(&|x: f32| x.is_finite() && x.abs() >= limit));
        prop_assert_eq!(f.gaps, gaps.iter().filter(|&&(at, n)| at < samples.len() && n > 0).count() as u32);
        for i in 0..3 {
            let r = ev.clearance(i).unwrap();
            if let Some(t) = r.t_clearance_s {
                prop_assert!(t.is_finite() || ev.degraded());
            }
        }
    }

    #[test]
    fn arbitrary_configurations_never_panic(
        period in any::<f32>(),
        clearances in prop::collection::vec(any::<f32>(), 0..5),
        inflation in any::<f32>(),
        full_scale in any::<f32>(),
        v0 in any::<f32>(),
        threshold in any::<f32>(),
        debounce in any::<f32>(),
        quiet in any::<f32>(),
        longest in any::<f32>(),
        gate in any::<f32>(),
        samples in prop::collection::vec(any::<f32>(), 0..200),
    ) {
        let config = Config::<4>::new(period)
            .with_clearances(&clearances)
            .with_inflation(inflation)
            .with_full_scale(full_scale)
            .with_impact_speed(v0)
            .with_event_threshold(threshold, debounce)
            .with_event_end(quiet, longest)
            .with_fire_gate(gate);
        if let Ok(mut ev) = Evaluator::new(&config) {
            for &x in &samples {
                ev.step(x);
            }
            let _ = ev.clearance(0);
        }
    }

    #[test]
    fn step_block_equals_step_on_faulty_streams(
        samples in pulse(),
        faults in prop::collection::vec(
            (0usize..2000, prop_oneof![
                Just(f32::NAN),
                Just(f32::INFINITY),
                Just(f32::NEG_INFINITY),
                Just(-1.0e38_f32),
                Just(-250.0_f32),
                Just(250.0_f32),
            ]),
            0..12,
        ),
        gaps in prop::collection::vec((0usize..2000, 1u32..50), 0..4),
        cuts in prop::collection::vec(0usize..2000, 0..8),
        threshold_origin in any::<bool>(),
    ) {
        // The block path's fault exits (NaN, infinities, saturation, a
        // sample that would overflow) and reported gaps must give exactly
        // what sample-by-sample stepping gives.
        let mut samples = samples;
        for &(at, x) in &faults {
            if let Some(s) = samples.get_mut(at) {
                *s = x;
            }
        }
        let origin = if threshold_origin { TimeOrigin::Threshold } else { TimeOrigin::FirstSample };
        let config = Config::<2>::new(T)
            .with_clearances(&[0.127, 0.1524])
            .with_full_scale(200.0)
            .with_origin(origin);
        // Gaps land before the sample at their index, in both runs; the
        // block run is also cut at each gap and at random places.
        let mut marks: Vec<usize> = gaps.iter().map(|&(at, _)| at.min(samples.len())).collect();
        marks.extend(cuts.iter().map(|&c| c.min(samples.len())));
        marks.push(samples.len());
        marks.sort_unstable();
        marks.dedup();
        let gap_at = |i: usize| gaps.iter().filter(|&&(at, _)| at == i).map(|&(_, n)| n).collect::<Vec<_>>();
        let mut one = Evaluator::new(&config).unwrap();
        let mut seen_one = Vec::new();
        for (i, &x) in samples.iter().enumerate() {
            for n in gap_at(i) {
                seen_one.push(one.report_gap(n));
            }
            seen_one.push(one.step(x));
        }
        let mut block = Evaluator::new(&config).unwrap();
        let mut start = 0;
        let mut union_block = rttf_core::StepOutcome::default();
        for &m in &marks {
            union_block |= block.step_block(&samples[start..m]);
            if m < samples.len() {
                for n in gap_at(m) {
                    union_block |= block.report_gap(n);
                }
            }
            start = m;
        }
        let union_one = seen_one.into_iter().fold(rttf_core::StepOutcome::default(), |a, b| a | b);
        prop_assert_eq!(union_one, union_block);
        prop_assert_eq!(one.kinematics(), block.kinematics());
        prop_assert_eq!(one.faults(), block.faults());
        prop_assert_eq!(one.degraded(), block.degraded());
        prop_assert_eq!(one.phase(), block.phase());
        prop_assert_eq!(one.step_index(), block.step_index());
        prop_assert_eq!(one.events(), block.events());
        for i in 0..2 {
            prop_assert_eq!(one.clearance(i), block.clearance(i));
        }
    }
}

//! Criterion benchmark of the restrained occupant's step against the
//! evaluator's, in nanoseconds per sample over the same 6000-sample 10 kHz
//! record as `step.rs` (a 15 m/s halfsine of 100 ms, then rest), samples in
//! m/s^2:
//!
//! * `evaluator_in_event`: the evaluator, one clearance, every sample in the
//!   event (the `step.rs` worst case);
//! * `occupant_belted`: zero slack, 7.8 Hz, damping 0.3, two clearances:
//!   in contact from the first step to the unloading, then free flight
//!   rearward (one unloading solve, two clearance solves in contact);
//! * `occupant_slack`: 50 mm slack (one contact solve besides);
//! * `occupant_free_flight`: infinite slack (the free-flight path alone).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rttf_core::occupant::{RestrainedOccupant, Restraint};
use rttf_core::{AccelUnit, Config, Evaluator, SignConvention};
use std::hint::black_box;

fn pulse() -> Vec<f32> {
    let t_pulse = 0.1_f64;
    let dv = 15.0_f64;
    let peak = dv * core::f64::consts::PI / (2.0 * t_pulse);
    (0..6000)
        .map(|i| {
            let t = f64::from(i) * 1.0e-4;
            if t < t_pulse {
                (peak * (core::f64::consts::PI * t / t_pulse).sin()) as f32
            } else {
                0.0
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let samples = pulse();
    let mut group = c.benchmark_group("occupant");
    group.throughput(Throughput::Elements(samples.len() as u64));
    let config = Config::<1>::new(1.0e-4)
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_sign(SignConvention::DecelerationPositive)
        .with_event_end(0.7, 0.7);
    group.bench_function("evaluator_in_event", |b| {
        b.iter(|| {
            let mut ev = Evaluator::new(&config).unwrap();
            for &x in &samples {
                ev.step(black_box(x));
            }
            black_box(ev.clearance(0))
        });
    });
    for (name, slack, zeta) in [
        ("occupant_belted", 0.0, 0.3),
        ("occupant_slack", 0.05, 0.3),
        ("occupant_free_flight", f32::INFINITY, 0.0),
    ] {
        let r = Restraint::new(slack, 7.8, zeta).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut occ =
                    RestrainedOccupant::<2>::new(&r, 1.0e-4, &[0.127, 0.1524], Some(15.0)).unwrap();
                occ.reset(samples[0]);
                for &x in &samples[1..] {
                    occ.step(black_box(x));
                }
                black_box(occ.crossing(1))
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Where evaluation's time goes, stage by stage, on one 6000-sample 10 kHz
//! record (the shape of the batch benchmark's files): the CFC 180 phaseless
//! filter, the pulse summary, the streaming core, and the whole
//! `evaluate` (all three, with the closed forms and the report struct),
//! with the impact speed from the file and without it (then taken from
//! the largest velocity change: one more pass).
//! Divide a time by 6000 for the cost per sample.
//!
//! `cargo bench -p rttf-sim --bench evaluate_stages`
//!
//! The group `unfiltered_kelvin_6000` is the Python package's benchmark
//! case (`python/benches/bench.py`): a 6000-sample Kelvin barrier pulse
//! with noise evaluated without a filter, `v0` known, whole and by part
//! (the quality measurements, the summary, the core, the JSON line).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Bencher, Criterion, criterion_group, criterion_main};
use rttf_core::cfc::CfcClass;
use rttf_core::models::ModelKind;
use rttf_core::summary::{ImpactSpeed, summarize, summarize_signed};
use rttf_core::{AccelUnit, Config, Evaluator};
use rttf_sim::commands::synth::sample;
use rttf_sim::evaluate::{EvalOptions, evaluate};
use rttf_sim::filter::{CfcFilter, filter_phaseless};
use rttf_sim::output::ModelSpec;
use rttf_sim::pulse::{RecordedPulse, RecordedUnit};
use rttf_sim::quality::{RawFacts, VELOCITY_DROP_MPS, largest_velocity_drop, velocity_drop_above};
use rttf_sim::report::json_line;

const N: usize = 6000;
const T: f64 = 1.0e-4;

/// A 15.6 m/s halfsine of 120 ms from `t = 0`, 100 ms of pre-trigger, with
/// 0.3 g of noise on every sample, as `scripts/bench-data.py` writes (the
/// noise matters: it makes the deceleration change sign all the time).
fn record() -> RecordedPulse {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let samples: Vec<f64> = (0..N)
        .map(|i| {
            let t = -0.0999 + i as f64 * T;
            let pulse = if (0.0..0.12).contains(&t) {
                -15.6 / 0.12 * std::f64::consts::FRAC_PI_2 * (std::f64::consts::PI * t / 0.12).sin()
            } else {
                0.0
            };
            // Sum of 12 uniforms less 6: unit variance, near enough normal.
            let noise = (0..12).map(|_| uniform()).sum::<f64>() - 6.0;
            pulse + 0.3 * noise * rttf_core::units::G0
        })
        .collect();
    let mut p = RecordedPulse::new(
        "bench.csv",
        "accel_x_g",
        T,
        -0.0999,
        samples,
        RecordedUnit::G,
    );
    p.v0_mps = Some(15.6);
    p
}

fn bench(c: &mut Criterion) {
    let pulse = record();
    let cfc = CfcFilter::j211(CfcClass::Cfc180);
    let decel: Vec<f64> = pulse.samples_mps2[999..].iter().map(|a| -a).collect();
    let stream: Vec<f32> = pulse.samples_mps2[999..]
        .iter()
        .map(|&a| a as f32)
        .collect();
    let config = Config::<8>::new(T as f32)
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_impact_speed(15.6)
        .with_event_end(1.0, 1.0);
    let options = EvalOptions {
        cfc: Some(cfc),
        ..EvalOptions::default()
    };

    let mut g = c.benchmark_group("stages_6000");
    g.bench_function("cfc180_phaseless", |b| {
        b.iter(|| filter_phaseless(black_box(&pulse.samples_mps2), T, cfc).unwrap());
    });
    g.bench_function("summary", |b| {
        b.iter(|| summarize(black_box(&decel[..]), T, Some(15.6)).unwrap());
    });
    g.bench_function("summary_v0_from_max_delta_v", |b| {
        b.iter(|| {
            summarize_signed(
                black_box(&decel[..]),
                rttf_core::SignConvention::DecelerationPositive,
                T,
                ImpactSpeed::LargestDeltaV,
            )
            .unwrap()
        });
    });
    g.bench_function("core_step_block", |b| {
        b.iter(|| {
            let mut ev = Evaluator::new(&config).unwrap();
            ev.step_block(black_box(&stream));
            ev
        });
    });
    g.bench_function("evaluate_cfc180", |b| {
        b.iter(|| evaluate(black_box(pulse.clone()), &options).unwrap());
    });
    let mut no_v0 = pulse.clone();
    no_v0.v0_mps = None;
    g.bench_function("evaluate_cfc180_no_v0", |b| {
        b.iter(|| evaluate(black_box(no_v0.clone()), &options).unwrap());
    });
    g.bench_function("clone_only", |b| {
        b.iter(|| black_box(pulse.clone()));
    });
    g.finish();
}

/// The Python benchmark's pulse: a Kelvin barrier model (35 mph, 600 mm,
/// 75 ms) with 0.5 g of noise, the first 6000 samples at 10 kHz from time
/// zero, as `rttf.models.kelvin(15.6464, crush=0.6, tm=0.075, post=0.6,
/// noise=0.5 * G0, seed=7)` samples it.
fn kelvin_record() -> RecordedPulse {
    let spec = ModelSpec {
        v0_mps: Some(15.6464),
        crush_m: Some(0.6),
        tm_s: Some(0.075),
        ..ModelSpec::new(ModelKind::Kelvin)
    };
    let model = spec.build().unwrap();
    let (_, period, mut accel) = sample(
        &model,
        10_000.0,
        0.0,
        0.6,
        Some(0.5 * rttf_core::units::G0),
        7,
    )
    .unwrap();
    accel.truncate(N);
    let mut p = RecordedPulse::new(
        "kelvin.csv",
        "accel",
        period,
        0.0,
        accel,
        RecordedUnit::MetrePerSecondSquared,
    );
    p.v0_mps = Some(15.6464);
    p
}

/// The calling thread's CPU time.
fn thread_cpu_time() -> Duration {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    Duration::new(t.tv_sec.unsigned_abs(), t.tv_nsec as u32)
}

/// `f` timed on the thread's CPU clock, not the wall clock: on a loaded
/// machine the wall clock also counts the time the thread waits for a core.
fn on_cpu_clock<R>(b: &mut Bencher<'_>, mut f: impl FnMut() -> R) {
    b.iter_custom(|iters| {
        let start = thread_cpu_time();
        for _ in 0..iters {
            black_box(f());
        }
        // The thread's CPU clock is monotonic.
        thread_cpu_time().saturating_sub(start)
    });
}

/// Timed on the thread's CPU clock ([`on_cpu_clock`]).
fn bench_unfiltered(c: &mut Criterion) {
    let pulse = kelvin_record();
    let options = EvalOptions::default();
    let h = pulse.sample_period_s;
    let mut g = c.benchmark_group("unfiltered_kelvin_6000");
    g.bench_function("evaluate", |b| {
        on_cpu_clock(b, || evaluate(black_box(pulse.clone()), &options).unwrap());
    });
    g.bench_function("evaluate_json", |b| {
        on_cpu_clock(b, || {
            json_line(&evaluate(black_box(pulse.clone()), &options).unwrap())
        });
    });
    g.bench_function("raw_facts", |b| {
        on_cpu_clock(b, || RawFacts::measure(black_box(&pulse), false));
    });
    g.bench_function("summary", |b| {
        on_cpu_clock(b, || {
            summarize_signed(
                black_box(&pulse.samples_mps2[..]),
                rttf_core::SignConvention::SaeJ211,
                h,
                ImpactSpeed::Known(15.6464),
            )
            .unwrap()
        });
    });
    g.bench_function("peak", |b| {
        on_cpu_clock(b, || {
            rttf_sim::quality::Peak::of_biased(black_box(&pulse.samples_mps2), h, 0.0)
        });
    });
    g.bench_function("largest_velocity_drop", |b| {
        on_cpu_clock(b, || {
            largest_velocity_drop(black_box(&pulse.samples_mps2), h)
        });
    });
    g.bench_function("velocity_drop_above", |b| {
        on_cpu_clock(b, || {
            velocity_drop_above(black_box(&pulse.samples_mps2), h, VELOCITY_DROP_MPS)
        });
    });
    let config = Config::<8>::new(h as f32)
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_impact_speed(15.6464)
        .with_event_end(1.0, 1.0);
    let stream: Vec<f32> = pulse.samples_mps2.iter().map(|&a| a as f32).collect();
    g.bench_function("core_step_block", |b| {
        on_cpu_clock(b, || {
            let mut ev = Evaluator::new(&config).unwrap();
            ev.step_block(black_box(&stream));
            ev
        });
    });
    let e = evaluate(pulse.clone(), &options).unwrap();
    g.bench_function("json_line", |b| {
        on_cpu_clock(b, || json_line(black_box(&e)));
    });
    g.finish();
}

criterion_group!(benches, bench, bench_unfiltered);
criterion_main!(benches);

//! The perturbation sweep's throughput: 100 000 event runs (a 30-event
//! matrix x 3 300 perturbations, 3 000 samples each) through the core and
//! a calibrated `predicted` sensor, on all cores (rayon).
//!
//! The matrix is the default vehicle's standard matrix (20 events) and 10
//! more must-fire barriers (15 to 34 mph); the perturbations are
//! `gain=0.9..1.1/11,noise=0.5g,seeds=300` (3 300, the nominal case
//! included in place of one).
//!
//! Then calibration: `combined` calibrated on the default vehicle's standard
//! matrix (1512 settings, 263 088 event runs), the recorded path
//! (`calibrate`: each run's sensing inputs recorded once, every setting
//! replayed over them) beside the reference that steps the core for every
//! run (`calibrate_stepping`), in one run, and their ratio printed.
//!
//! `cargo bench -p rttf-sim --bench scorecard_sweep`

use criterion::{Criterion, criterion_group, criterion_main};
use rttf_core::units::MPH;
use rttf_sim::scorecard::standard::{self, BarrierSource, StandardEvent, Vehicle};
use rttf_sim::scorecard::{Class, Event, calibrate, parse_algorithm, perturb, read_matrix, run};

fn matrix() -> (tempfile::TempDir, Vec<Event>) {
    let vehicle = Vehicle::camry_10146();
    let mut events = standard::events(&vehicle, &BarrierSource::Model, 3000, 1e-4).unwrap();
    for mph in [15.0, 17.0, 18.0, 19.0, 21.0, 22.0, 23.0, 27.0, 32.0, 34.0] {
        let p = vehicle.barrier(mph * MPH);
        events.push(StandardEvent {
            name: format!("extra_{mph:02}mph.csv"),
            mode: "barrier",
            impact_speed_mps: mph * MPH,
            class: Class::Must,
            note: "extra barrier".into(),
            decel_mps2: (0..3000).map(|i| p.decel(i as f64 * 1e-4)).collect(),
            occupant: None,
        });
    }
    assert_eq!(events.len(), 30);
    let dir = tempfile::tempdir().unwrap();
    let path = standard::write(dir.path(), &events, 1e-4, "bench").unwrap();
    let m = read_matrix(&path).unwrap();
    let loaded = run::load_events(&m, &run::ScoreOptions::default()).unwrap();
    (dir, loaded)
}

fn sweep(c: &mut Criterion) {
    let (_dir, events) = matrix();
    let refs: Vec<&Event> = events.iter().collect();
    let mut perts = perturb::expand(&["gain=0.9..1.1/11,noise=0.5g,seeds=300".into()]).unwrap();
    perts.truncate(3300);
    assert_eq!(perts.len() * refs.len(), 99_000);
    let algorithm =
        parse_algorithm("predicted:clearance=95mm,horizon=30ms,window=5ms,severity=0.4244423m/s")
            .unwrap();
    let mut g = c.benchmark_group("scorecard");
    g.sample_size(10);
    g.bench_function("sweep_30_events_x_3300_perturbations", |b| {
        b.iter(|| run::fire_times(&refs, &algorithm, &perts));
    });
    g.finish();
}

fn calibration(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let events =
        standard::events(&Vehicle::camry_10146(), &BarrierSource::Model, 3000, 1e-4).unwrap();
    let path = standard::write(dir.path(), &events, 1e-4, "bench").unwrap();
    let options = run::ScoreOptions::default();
    let loaded = run::load_events(&read_matrix(&path).unwrap(), &options).unwrap();
    let combined = parse_algorithm("combined").unwrap();
    let mut mean = [0.0_f64; 2];
    let mut g = c.benchmark_group("calibrate");
    g.sample_size(10);
    for (k, name) in [
        "combined_standard_matrix_recorded",
        "combined_standard_matrix_stepping",
    ]
    .into_iter()
    .enumerate()
    {
        let (mut total, mut n) = (std::time::Duration::ZERO, 0u64);
        g.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let t0 = std::time::Instant::now();
                for _ in 0..iters {
                    let c = if k == 0 {
                        calibrate::calibrate(&loaded, &combined, &options)
                    } else {
                        calibrate::calibrate_stepping(&loaded, &combined, &options)
                    };
                    assert_eq!(c.runs, 263_088);
                }
                let dt = t0.elapsed();
                total += dt;
                n += iters;
                dt
            });
        });
        mean[k] = total.as_secs_f64() / n.max(1) as f64;
    }
    g.finish();
    println!(
        "calibrate combined, standard matrix: recorded {:.3} s, stepping {:.3} s a calibration (means over every iteration): {:.1}x faster",
        mean[0],
        mean[1],
        mean[1] / mean[0]
    );
}

criterion_group!(benches, sweep, calibration);
criterion_main!(benches);

//! `rttf-sim matrix`: writes the standard test matrix of one vehicle (the
//! events are in [`crate::scorecard::standard`]).

use std::path::PathBuf;
use std::process::ExitCode;

use crate::scorecard::standard::{self, BarrierSource, Vehicle};

/// The vehicle of a matrix.
#[derive(Clone, Debug, PartialEq)]
pub enum VehicleSpec {
    /// The default: fitted to NHTSA 10146.
    Default,
    /// A barrier test: impact speed (m/s), dynamic crush (m), its time (s).
    Barrier {
        /// Impact speed, m/s.
        v0_mps: f64,
        /// Dynamic crush, m.
        crush_m: f64,
        /// Time of dynamic crush, s.
        tm_s: f64,
    },
    /// Structural parameters: natural frequency (Hz), damping factor.
    Structure {
        /// Natural frequency, Hz.
        frequency_hz: f64,
        /// Damping factor.
        damping: f64,
    },
}

/// What `matrix` is asked.
#[derive(Clone, Debug)]
pub struct MatrixArgs {
    /// Output folder.
    pub output: PathBuf,
    /// The vehicle.
    pub vehicle: VehicleSpec,
    /// A recorded barrier pulse to scale by speed instead of the model.
    pub from: Option<PathBuf>,
    /// The recorded pulse's impact speed, m/s (default: the file's).
    pub from_v0_mps: Option<f64>,
    /// Restitution at 35 mph (default: the test's).
    pub restitution: Option<f64>,
    /// Restitution at 8 mph.
    pub low_speed_restitution: f64,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Record length, s.
    pub duration_s: f64,
}

/// Runs `matrix`.
pub fn run(args: &MatrixArgs) -> anyhow::Result<ExitCode> {
    if !(args.rate_hz.is_finite() && (1_000.0..=100_000.0).contains(&args.rate_hz)) {
        anyhow::bail!("--rate must be 1 kHz to 100 kHz");
    }
    if !(args.duration_s > 0.05 && args.duration_s <= 10.0) {
        anyhow::bail!("--duration must be 50 ms to 10 s");
    }
    let period = 1.0 / args.rate_hz;
    let samples = (args.duration_s / period).round() as usize;
    let e = args.restitution.unwrap_or(standard::CAMRY_RESTITUTION);
    let (mut vehicle, mut note) = match args.vehicle {
        VehicleSpec::Default => (
            Vehicle::camry_10146(),
            "default vehicle: spring-mass fitted to NHTSA 10146 (2018 Camry, v0 15.858 m/s, c 750.8 mm, tm 74.17 ms)".to_string(),
        ),
        VehicleSpec::Barrier {
            v0_mps,
            crush_m,
            tm_s,
        } => (
            Vehicle::from_barrier(v0_mps, crush_m, tm_s, e)?,
            format!(
                "Kelvin fit of a barrier test: v0 {v0_mps:.3} m/s, c {:.1} mm, tm {:.2} ms",
                crush_m * 1e3,
                tm_s * 1e3
            ),
        ),
        VehicleSpec::Structure {
            frequency_hz,
            damping,
        } => (
            Vehicle::from_structure(frequency_hz, damping, e)?,
            format!("structure: f {frequency_hz} Hz, z {damping}"),
        ),
    };
    let barriers = match &args.from {
        None => BarrierSource::Model,
        Some(path) => {
            let pulse = crate::evaluate::load(path, &crate::input::ReadOptions::default())?;
            let opts = crate::evaluate::EvalOptions {
                v0_mps: args.from_v0_mps,
                ..crate::evaluate::EvalOptions::default()
            };
            let p = crate::evaluate::prepare(pulse, &opts)?;
            if p.v0_source == crate::evaluate::V0Source::MaxDeltaV {
                anyhow::bail!(
                    "{}: the file gives no impact speed: give it with --from-v0",
                    path.display()
                );
            }
            let s = &p.summary;
            if let (Some(c), Some(tm), VehicleSpec::Default) =
                (s.dynamic_crush_m, s.t_dynamic_crush_s, &args.vehicle)
            {
                let rest = args
                    .restitution
                    .unwrap_or(((s.max_delta_v_mps - p.v0) / p.v0).clamp(0.01, 1.0));
                vehicle = Vehicle::from_barrier(p.v0, c, tm, rest)?;
                note = format!(
                    "barriers scaled from {} (v0 {:.3} m/s); angle from its Kelvin fit (c {:.1} mm, tm {:.2} ms)",
                    path.display(),
                    p.v0,
                    c * 1e3,
                    tm * 1e3
                );
            }
            BarrierSource::Recorded {
                decel_mps2: p.pulse.samples_mps2[p.zero..].iter().map(|a| -a).collect(),
                period_s: p.pulse.sample_period_s,
                v0_mps: p.v0,
                name: path.file_name().map_or_else(
                    || path.display().to_string(),
                    |n| n.to_string_lossy().into(),
                ),
            }
        }
    };
    if !(args.low_speed_restitution > 0.0 && args.low_speed_restitution <= 1.0) {
        anyhow::bail!("--low-speed-restitution must be in (0, 1]");
    }
    vehicle.low_speed_restitution = args.low_speed_restitution;
    let events = standard::events(&vehicle, &barriers, samples, period)?;
    let path = standard::write(&args.output, &events, period, &note)?;
    eprintln!(
        "rttf-sim: wrote {} ({} events, {} samples each at {} Hz; {note})",
        path.display(),
        events.len(),
        samples,
        args.rate_hz
    );
    Ok(ExitCode::SUCCESS)
}

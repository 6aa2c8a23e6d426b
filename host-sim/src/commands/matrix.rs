//! `rttf-sim matrix`: writes the standard test matrix of one vehicle (the
//! events are in [`crate::scorecard::standard`]).

use std::path::PathBuf;
use std::process::ExitCode;

use crate::quantity::{Duration, Frequency, Length, Speed};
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
    /// The requirement each event is given (its occupant).
    pub requirement: standard::RequirementSet,
}

/// `rttf-sim matrix`: a synthetic test matrix of one vehicle.
#[derive(Debug, clap::Args)]
pub struct MatrixCli {
    /// Output folder: DIR/matrix.csv and DIR/events/*.csv.
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// The vehicle's barrier test: impact speed (with --crush and --tm).
    #[arg(long, value_name = "SPEED", requires_all = ["crush", "tm"], conflicts_with = "frequency")]
    pub v0: Option<Speed>,
    /// The barrier test's dynamic crush.
    #[arg(long, value_name = "LEN", requires = "v0")]
    pub crush: Option<Length>,
    /// The barrier test's time of dynamic crush.
    #[arg(long, value_name = "DUR", requires = "v0")]
    pub tm: Option<Duration>,
    /// Structure: natural frequency of the front structure (with --damping).
    #[arg(long, value_name = "FREQ", requires = "damping")]
    pub frequency: Option<Frequency>,
    /// Structure: damping factor, 0 to 1.
    #[arg(long, value_name = "Z", requires = "frequency")]
    pub damping: Option<f64>,
    /// Restitution at 35 mph (default: the NHTSA 10146 test's 0.158, or
    /// the --from file's).
    #[arg(long, value_name = "E")]
    pub restitution: Option<f64>,
    /// Restitution at 8 mph (an assumption: low-speed tests rebound more).
    #[arg(long, value_name = "E", default_value_t = standard::LOW_SPEED_RESTITUTION)]
    pub low_speed_restitution: f64,
    /// Scale this recorded barrier pulse by speed (linear structure,
    /// a' = (v'/v) a) for the barrier events, instead of the model.
    #[arg(long, value_name = "FILE")]
    pub from: Option<PathBuf>,
    /// The --from file's impact speed (default: the file's).
    #[arg(long, value_name = "SPEED", requires = "from")]
    pub from_v0: Option<Speed>,
    /// Sample rate.
    #[arg(long, value_name = "FREQ", default_value = "10kHz")]
    pub rate: Frequency,
    /// Record length of each event.
    #[arg(long, value_name = "DUR", default_value = "300ms")]
    pub duration: Duration,
    /// Each event's requirement: `field` gives it the occupant the field
    /// judges that crash by (unbelted to 25 mph at 0 and 30 deg, FMVSS 208;
    /// belted at 30 and 35 mph and the ODB, NCAP; the belted restraint an
    /// assumption stated in the file), in an `occupant` column; `unbelted`
    /// writes no such column (every event the command's --occupant).
    #[arg(long, value_name = "SET", value_enum, default_value_t = standard::RequirementSet::Field)]
    pub requirement: standard::RequirementSet,
}

impl MatrixCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        let vehicle = match (self.v0, self.crush, self.tm, self.frequency, self.damping) {
            (Some(v), Some(c), Some(t), _, _) => VehicleSpec::Barrier {
                v0_mps: v.si(),
                crush_m: c.si(),
                tm_s: t.si(),
            },
            (_, _, _, Some(f), Some(z)) => VehicleSpec::Structure {
                frequency_hz: f.si(),
                damping: z,
            },
            _ => VehicleSpec::Default,
        };
        run(&MatrixArgs {
            output: self.output,
            vehicle,
            from: self.from,
            from_v0_mps: self.from_v0.map(Speed::si),
            restitution: self.restitution,
            low_speed_restitution: self.low_speed_restitution,
            rate_hz: self.rate.si(),
            duration_s: self.duration.si(),
            requirement: self.requirement,
        })
    }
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
            format!(
                "structure: f {} Hz, z {}",
                crate::quantity::readable(frequency_hz),
                crate::quantity::readable(damping)
            ),
        ),
    };
    // The vehicle model the angled event comes from (with --from, the
    // barriers come from the file; the angle needs a model).
    let mut angle_model = match args.vehicle {
        VehicleSpec::Default => "the default vehicle (NHTSA 10146 fit)".to_string(),
        _ => format!("the given vehicle ({note})"),
    };
    let barriers = match &args.from {
        None => BarrierSource::Model,
        Some(path) => {
            let pulse = crate::evaluate::load(path, &crate::input::ReadOptions::default())?;
            match standard::barrier_test(&pulse.metadata) {
                standard::BarrierTest::FullWidthRigid => {}
                standard::BarrierTest::Unknown => eprintln!(
                    "rttf-sim: warning: {} does not say its test type: --from takes it as a \
                     full-width rigid barrier test (a small-overlap, offset, angled, pole or \
                     vehicle-to-vehicle test scaled by speed is not the vehicle's barrier matrix)",
                    path.display()
                ),
                standard::BarrierTest::Other(why) => anyhow::bail!(
                    "{}: not a full-width rigid barrier test ({why}): --from scales a \
                     full-width rigid barrier pulse by speed",
                    path.display()
                ),
            }
            let opts = crate::evaluate::EvalOptions {
                v0_mps: args.from_v0_mps,
                ..crate::evaluate::EvalOptions::default()
            };
            let p = crate::evaluate::prepare(pulse, &opts)?;
            if p.v0_source.is_guess() {
                anyhow::bail!(
                    "{}: the file gives no impact speed (or says its own was guessed): give it with --from-v0",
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
                angle_model = format!("the Kelvin fit of {}", path.display());
                note = format!(
                    "barriers scaled from {} (v0 {:.3} m/s); angle from its Kelvin fit (c {:.1} mm, tm {:.2} ms)",
                    path.display(),
                    p.v0,
                    c * 1e3,
                    tm * 1e3
                );
            } else {
                note = format!(
                    "barriers scaled from {} (v0 {:.3} m/s); angle from {note}",
                    path.display(),
                    p.v0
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
    let mut events = standard::events(&vehicle, &barriers, samples, period)?;
    standard::apply_requirement(&mut events, args.requirement);
    for e in events.iter_mut().filter(|e| e.mode == "angle") {
        e.note = format!("{}; model: {angle_model}", e.note);
    }
    if args.from.is_some() && !angle_model.starts_with("the Kelvin fit") {
        eprintln!(
            "rttf-sim: note: the barriers come from the --from file, the angled event from {angle_model}"
        );
    }
    let path = standard::write(&args.output, &events, period, &note)?;
    eprintln!(
        "rttf-sim: wrote {} ({} events, {} samples each at {} Hz; {note}; requirement {})",
        path.display(),
        events.len(),
        samples,
        crate::quantity::readable(args.rate_hz),
        match args.requirement {
            standard::RequirementSet::Field => "field (an occupant per event)",
            standard::RequirementSet::Unbelted => "unbelted (the command's --occupant)",
        }
    );
    Ok(ExitCode::SUCCESS)
}

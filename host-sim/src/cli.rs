//! Command-line definitions (clap) and dispatch to [`crate::commands`].

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use rttf_core::models::ModelKind;

use crate::evaluate::{EvalOptions, EvalPlan, MAX_CLEARANCES};
use crate::filter::{CfcFilter, parse_cfc};
use crate::quantity::{
    Acceleration, DampingCoefficient, Duration, Frequency, Length, Mass, Speed, Stiffness,
};
use crate::report::OutputFormat;

/// The rttf host simulator: crash pulses in, checked required time to fire
/// (RTTF) out, through the same `rttf-core` the firmware runs.
///
/// Lengths, times and speeds take units: `127mm`, `5in`, `30ms`, `14mph`,
/// `22.5km/h`, `10kHz`. Input accelerations follow SAE J211-1 (frontal
/// deceleration negative); times are from the file's time zero.
#[derive(Debug, Parser)]
#[command(name = "rttf-sim", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evaluate crash pulse files: RTTF per clearance, pulse summary,
    /// closed-form estimates.
    Evaluate {
        /// Pulse files: CSV, ISO-MME test folders or .mme files (or .zip),
        /// NHTSA EV5 headers.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Evaluation options.
        #[command(flatten)]
        eval: EvalArgs,
        /// Output format.
        #[arg(long, value_enum, default_value_t = FormatArg::Text)]
        format: FormatArg,
        /// Write one SVG plot per file into this folder.
        #[arg(long, value_name = "DIR")]
        plot: Option<PathBuf>,
    },
    /// Write a closed-form pulse (any model of the core) as canonical CSV,
    /// ISO-MME or NHTSA EV5, with its parameters recorded in the file.
    Synth {
        /// Model: sine, esw, tesw, halfsine, haversine, front-triangle,
        /// rear-triangle, kelvin, maxwell, standard-solid.
        #[arg(value_parser = parse_model)]
        model: ModelKind,
        /// Velocity change (for `sine`, `esw`, `tesw` and the impact models,
        /// the impact speed v0).
        #[arg(
            long,
            value_name = "SPEED",
            required_unless_present = "v0",
            conflicts_with = "v0"
        )]
        delta_v: Option<Speed>,
        /// Pulse duration (for `sine`, to leaving the barrier; for `esw` and
        /// `tesw`, tm).
        #[arg(long, value_name = "DUR")]
        duration: Option<Duration>,
        /// Dynamic crush c (instead of, or for `tesw` and `kelvin` with, the
        /// duration or tm).
        #[arg(long, value_name = "LEN")]
        crush: Option<Length>,
        /// Sample rate.
        #[arg(long, value_name = "FREQ", default_value = "10kHz")]
        rate: Frequency,
        /// Pre-trigger time (zero samples before time zero).
        #[arg(long, value_name = "DUR", default_value = "0ms")]
        pre: Duration,
        /// Time after the pulse.
        #[arg(long, value_name = "DUR", default_value = "50ms")]
        post: Duration,
        /// Gaussian noise, standard deviation (e.g. 0.5g); seeded, repeatable.
        #[arg(long, value_name = "ACCEL")]
        noise: Option<Acceleration>,
        /// Noise seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output file: `.csv`, `.mme` for an ISO-MME test folder around it,
        /// or `.ev5` for an NHTSA EV5 header with its curve file beside it.
        #[arg(short, long, value_name = "FILE")]
        output: PathBuf,
        /// The impact models' parameters (and `--v0`, `--tm`).
        #[command(flatten)]
        impact: SynthImpactArgs,
    },
    /// Compare the streamed result with the closed form; for a file written
    /// by `synth` it knows the model and fails (exit 1) beyond tolerance.
    Check {
        /// Pulse files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Evaluation options.
        #[command(flatten)]
        eval: EvalArgs,
        /// Output format.
        #[arg(long, value_enum, default_value_t = FormatArg::Text)]
        format: FormatArg,
        /// Judge every file: one without a synth model against the closed
        /// form of its own samples (the exact double integral of the
        /// first-order hold, in f64).
        #[arg(long)]
        closed_form: bool,
    },
    /// Evaluate every pulse file under the paths, in parallel.
    Batch {
        /// Files or folders (searched recursively).
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Evaluation options.
        #[command(flatten)]
        eval: EvalArgs,
        /// Worker threads (default: all cores).
        #[arg(long, short = 'j')]
        jobs: Option<usize>,
        /// Summary file: `.csv` or `.json` (default: CSV on standard output).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Write one SVG plot per file into this folder.
        #[arg(long, value_name = "DIR")]
        plot: Option<PathBuf>,
        /// Only read and validate the files (no filter, no evaluation): the
        /// baseline the benchmark compares evaluation against.
        #[arg(long, conflicts_with = "plot")]
        parse_only: bool,
    },
    /// The restrained occupant under an ESW pulse (docs/method.md section 5).
    Ridedown {
        /// Velocity change (the impact speed v0).
        #[arg(long, value_name = "SPEED")]
        delta_v: Speed,
        /// ESW duration tm.
        #[arg(long, value_name = "DUR")]
        duration: Duration,
        /// Restraint slack (free travel before the restraint acts).
        #[arg(long, value_name = "LEN")]
        slack: Length,
        /// Restraint natural frequency.
        #[arg(long, value_name = "FREQ")]
        frequency: Frequency,
        /// Output format (text or json).
        #[arg(long, value_enum, default_value_t = FormatArg::Text)]
        format: FormatArg,
    },
    /// Write the HTML review report of pulse files: one self-contained page
    /// (provenance, summary with units, data-quality flags, RTTF table,
    /// plots), one section per test.
    Report(crate::commands::report::ReportArgs),
    /// Stream recorded pulses to a device (QEMU, serial port or TCP) and
    /// compare its results with the host's, step for step.
    Replay(ReplayCli),
    /// Two vehicles head-on, each front a Kelvin element (from its barrier
    /// test or its damping and frequency): each vehicle's pulse and RTTF.
    V2v(V2vCli),
    /// Fit the models to recorded pulses: each fit's parameters, RMS errors
    /// on dv and s up to tm, and RTTF beside the record's.
    Fit(FitCli),
    /// The partial derivatives of the RTTF with respect to a model's
    /// parameters, the clearance and the inflation time (chapter 4.3.4).
    Sensitivity(SensitivityCli),
    /// Scale a recorded pulse to another test weight and/or speed (assumes
    /// a linear structure), written as canonical CSV.
    Scale(ScaleCli),
    /// Judge fire times over a vehicle's test matrix: each event's class,
    /// RTTF, fire time, margin and verdict (exit 1 on a false fire, a miss
    /// or a late must-fire).
    Score {
        /// The matrix and scoring options.
        #[command(flatten)]
        card: ScorecardArgs,
        /// Fire times from a built-in algorithm: `NAME[:k=v,...]` (dv-gate,
        /// window, predicted, immunity, vt-boundary, combined), values with
        /// units (`window=10ms`);
        /// with `--qemu`, the algorithm the device runs.
        #[arg(long, value_name = "NAME[:k=v,...]", value_parser = parse_algorithm_arg,
              conflicts_with = "algorithm_lib")]
        algorithm: Option<rttf_core::sensing::Algorithm>,
        /// Fire times from a C plug-in algorithm: a shared library of the
        /// ABI in `ffi/include/rttf_algorithm.h`, `PATH.so[:v1,v2,...]`
        /// with its parameters (SI, the plug-in's order).
        #[arg(long, value_name = "LIB[:v,...]", conflicts_with = "qemu")]
        algorithm_lib: Option<String>,
        /// Fire times from the firmware in QEMU (the `replay` binary),
        /// every event replayed; the device runs `--algorithm`.
        #[arg(long, value_name = "ELF", requires = "algorithm")]
        qemu: Option<PathBuf>,
    },
    /// Choose a built-in algorithm's thresholds over a matrix: no no-fire
    /// violation first, then the largest worst must-fire margin; prints the
    /// parameters and their scorecard.
    Calibrate {
        /// The matrix and scoring options.
        #[command(flatten)]
        card: ScorecardArgs,
        /// The algorithm: `NAME[:k=v,...]`; given parameters that are not
        /// calibrated keep their values.
        #[arg(long, value_name = "NAME[:k=v,...]", value_parser = parse_algorithm_arg)]
        algorithm: rttf_core::sensing::Algorithm,
    },
    /// Write a synthetic test matrix of one vehicle (barriers 8 to 35 mph,
    /// angle, pole, offset deformable barrier, misuse) with its matrix.csv.
    Matrix {
        /// Output folder: DIR/matrix.csv and DIR/events/*.csv.
        #[arg(short, long, value_name = "DIR")]
        output: PathBuf,
        /// The vehicle's barrier test: impact speed (with --crush and --tm).
        #[arg(long, value_name = "SPEED", requires_all = ["crush", "tm"], conflicts_with = "frequency")]
        v0: Option<Speed>,
        /// The barrier test's dynamic crush.
        #[arg(long, value_name = "LEN", requires = "v0")]
        crush: Option<Length>,
        /// The barrier test's time of dynamic crush.
        #[arg(long, value_name = "DUR", requires = "v0")]
        tm: Option<Duration>,
        /// Structure: natural frequency of the front structure (with --damping).
        #[arg(long, value_name = "FREQ", requires = "damping")]
        frequency: Option<Frequency>,
        /// Structure: damping factor, 0 to 1.
        #[arg(long, value_name = "Z", requires = "frequency")]
        damping: Option<f64>,
        /// Restitution at 35 mph (default: the NHTSA 10146 test's 0.158, or
        /// the --from file's).
        #[arg(long, value_name = "E")]
        restitution: Option<f64>,
        /// Restitution at 8 mph (an assumption: low-speed tests rebound more).
        #[arg(long, value_name = "E", default_value_t = crate::scorecard::standard::LOW_SPEED_RESTITUTION)]
        low_speed_restitution: f64,
        /// Scale this recorded barrier pulse by speed (linear structure,
        /// a' = (v'/v) a) for the barrier events, instead of the model.
        #[arg(long, value_name = "FILE")]
        from: Option<PathBuf>,
        /// The --from file's impact speed (default: the file's).
        #[arg(long, value_name = "SPEED", requires = "from")]
        from_v0: Option<Speed>,
        /// Sample rate.
        #[arg(long, value_name = "FREQ", default_value = "10kHz")]
        rate: Frequency,
        /// Record length of each event.
        #[arg(long, value_name = "DUR", default_value = "300ms")]
        duration: Duration,
    },
}

/// The matrix and the options `score` and `calibrate` share.
#[derive(Debug, Clone, Args)]
pub struct ScorecardArgs {
    /// The matrix: a CSV with columns file, mode, impact_speed_mps and
    /// optionally class and fire_s.
    pub matrix: PathBuf,
    /// Events with no class at or below this impact speed are no-fire.
    #[arg(long, value_name = "SPEED")]
    pub no_fire_below: Option<Speed>,
    /// Events with no class at or above this impact speed are must-fire.
    #[arg(long, value_name = "SPEED")]
    pub must_fire_above: Option<Speed>,
    /// Repeat every event under perturbations and score its worst case,
    /// e.g. `gain=0.9..1.1,noise=0.5g,seeds=10` (keys: gain, offset, noise,
    /// rate, saturation, drop, wake, seeds, seed); repeatable.
    #[arg(long = "perturb", value_name = "SPEC")]
    pub perturb: Vec<String>,
    /// Clearance of the RTTF (the first is used).
    #[arg(long = "clearance", value_name = "LEN", default_value = "127mm")]
    pub clearances: Vec<Length>,
    /// Bag inflation time.
    #[arg(long, value_name = "DUR", default_value = "30ms")]
    pub inflation: Duration,
    /// CFC filter before evaluation (as for `evaluate`).
    #[arg(long, value_name = "CLASS", default_value = "none", value_parser = parse_cfc_arg)]
    pub cfc: CfcChoice,
    /// A must-fire event is on time up to this long after its RTTF.
    #[arg(long, value_name = "DUR", default_value = "0ms")]
    pub tolerance: Duration,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Text)]
    pub format: FormatArg,
    /// Write the scatter of fire time against RTTF as DIR/scorecard.svg.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Write the scorecard's HTML review report (one self-contained page).
    #[arg(long, value_name = "OUT.html")]
    pub html: Option<PathBuf>,
}

impl ScorecardArgs {
    /// The scoring options.
    pub fn options(&self) -> anyhow::Result<crate::scorecard::ScoreOptions> {
        let perturbations =
            crate::scorecard::perturb::expand(&self.perturb).map_err(|e| anyhow::anyhow!(e))?;
        let tolerance = self.tolerance.si();
        if !(tolerance >= 0.0) {
            anyhow::bail!("--tolerance must not be negative");
        }
        Ok(crate::scorecard::ScoreOptions {
            clearance_m: self.clearances.first().map_or(0.127, |c| c.si()),
            inflation_s: self.inflation.si(),
            cfc: self.cfc.0,
            tolerance_s: tolerance,
            rules: crate::scorecard::ClassRules {
                no_fire_below_mps: self.no_fire_below.map(Speed::si),
                must_fire_above_mps: self.must_fire_above.map(Speed::si),
            },
            perturbations,
        })
    }
}

fn parse_algorithm_arg(s: &str) -> Result<rttf_core::sensing::Algorithm, String> {
    crate::scorecard::parse_algorithm(s).map_err(|e| e.to_string())
}

/// The evaluation options shared by `evaluate`, `check`, `batch`, `replay`.
#[derive(Debug, Clone, Args)]
pub struct EvalArgs {
    /// Clearance (free travel to the deployed bag); repeat for several.
    #[arg(long = "clearance", value_name = "LEN", default_value = "127mm")]
    pub clearances: Vec<Length>,
    /// Bag inflation time.
    #[arg(long, value_name = "DUR", default_value = "30ms")]
    pub inflation: Duration,
    /// CFC filter before evaluation: 60, 180, 600, 1000, `iso:180` for the
    /// ISO 6487 variant, or `none`.
    #[arg(long, value_name = "CLASS", default_value = "none", value_parser = parse_cfc_arg)]
    pub cfc: CfcChoice,
    /// Impact speed (default: the file's, else the largest velocity change).
    #[arg(long, value_name = "SPEED")]
    pub v0: Option<Speed>,
    /// Channel: ISO-MME channel code pattern, EV5 curve number or words,
    /// CSV column.
    #[arg(long, value_name = "CODE")]
    pub channel: Option<String>,
    /// Vehicle of a test with several (EV5 `VEHNO`, ISO-MME test object):
    /// a number (default 1), or `all` for each vehicle as its own result.
    #[arg(long, value_name = "N|all", value_parser = parse_vehicle)]
    pub vehicle: Option<VehicleArg>,
    /// Keep trailing zero padding (NHTSA files) instead of cutting it.
    #[arg(long)]
    pub keep_padding: bool,
    /// Subtract the mean of the pre-trigger samples first.
    #[arg(long)]
    pub remove_bias: bool,
    /// The sensing algorithm's fire time, for its timing margin.
    #[arg(long, value_name = "DUR")]
    pub fire_at: Option<Duration>,
    /// The reference predictor's velocity-change gate.
    #[arg(long, value_name = "SPEED", default_value = "3.7m/s")]
    pub fire_gate: Speed,
}

/// `--format`: the command line's face of [`OutputFormat`] (clap lives
/// here only).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// A readable table.
    Text,
    /// One JSON object per line.
    Json,
    /// CSV.
    Csv,
}

impl From<FormatArg> for OutputFormat {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Text => OutputFormat::Text,
            FormatArg::Json => OutputFormat::Json,
            FormatArg::Csv => OutputFormat::Csv,
        }
    }
}

/// A parsed `--vehicle` value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleArg {
    /// One vehicle, numbered from 1.
    One(u32),
    /// Every vehicle of the test.
    All,
}

fn parse_vehicle(s: &str) -> Result<VehicleArg, String> {
    if s.eq_ignore_ascii_case("all") {
        return Ok(VehicleArg::All);
    }
    match s.parse::<u32>() {
        Ok(n) if n >= 1 => Ok(VehicleArg::One(n)),
        _ => Err(format!("{s:?}: a vehicle number from 1, or `all`")),
    }
}

/// A parsed `--cfc` value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CfcChoice(pub Option<CfcFilter>);

fn parse_cfc_arg(s: &str) -> Result<CfcChoice, String> {
    parse_cfc(s).map(CfcChoice)
}

fn parse_model(s: &str) -> Result<ModelKind, String> {
    ModelKind::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = ModelKind::ALL
            .iter()
            .chain(&ModelKind::IMPACT)
            .map(|k| k.name())
            .collect();
        format!("unknown model {s:?}: one of {}", names.join(", "))
    })
}

impl EvalArgs {
    /// The evaluation options.
    pub fn options(&self) -> anyhow::Result<EvalOptions> {
        if self.clearances.len() > MAX_CLEARANCES {
            anyhow::bail!("at most {MAX_CLEARANCES} clearances in one pass");
        }
        Ok(EvalOptions {
            clearances_m: self.clearances.iter().map(|c| c.si()).collect(),
            inflation_s: self.inflation.si(),
            cfc: self.cfc.0,
            v0_mps: self.v0.map(Speed::si),
            remove_bias: self.remove_bias,
            fire_at_s: self.fire_at.map(Duration::si),
            fire_gate_mps: self.fire_gate.si(),
        })
    }

    /// The plan every file command takes: the evaluation options, the
    /// reader options, and whether each vehicle of a test is its own result.
    pub fn plan(&self) -> anyhow::Result<EvalPlan> {
        Ok(EvalPlan {
            options: self.options()?,
            read: self.read_options(),
            every_vehicle: self.vehicle == Some(VehicleArg::All),
        })
    }

    /// The reader options (for `--vehicle all`, those of vehicle 1: see
    /// [`EvalPlan::jobs`]).
    pub fn read_options(&self) -> crate::input::ReadOptions {
        crate::input::ReadOptions {
            channel: self.channel.clone(),
            vehicle: match self.vehicle {
                Some(VehicleArg::One(n)) => Some(n),
                _ => None,
            },
            keep_padding: self.keep_padding,
        }
    }
}

/// Runs a parsed command line; `Err` is a usage or input error (exit 2).
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    use crate::commands;
    match cli.command {
        Command::Evaluate {
            files,
            eval,
            format,
            plot,
        } => commands::evaluate::run(&files, &eval.plan()?, format.into(), plot.as_deref()),
        Command::Synth {
            model,
            delta_v,
            duration,
            crush,
            rate,
            pre,
            post,
            noise,
            seed,
            output,
            impact,
        } => commands::synth::run(&commands::synth::SynthArgs {
            spec: impact.spec(model, delta_v, duration, crush),
            rate_hz: rate.si(),
            pre_s: pre.si(),
            post_s: post.si(),
            noise_mps2: noise.map(Acceleration::si),
            seed,
            output,
        }),
        Command::Check {
            files,
            eval,
            format,
            closed_form,
        } => commands::check::run(&files, &eval.plan()?, format.into(), closed_form),
        Command::Batch {
            paths,
            eval,
            jobs,
            out,
            plot,
            parse_only,
        } => commands::batch::run(
            &paths,
            &eval.plan()?,
            &commands::batch::BatchOutput {
                jobs,
                out: out.as_deref(),
                plot: plot.as_deref(),
                parse_only,
            },
        ),
        Command::Ridedown {
            delta_v,
            duration,
            slack,
            frequency,
            format,
        } => commands::ridedown::run(
            delta_v.si(),
            duration.si(),
            slack.si(),
            frequency.si(),
            format.into(),
        ),
        Command::Replay(args) => commands::replay::run(&args.to_args()?),
        Command::Report(args) => commands::report::run(&args),
        Command::V2v(args) => commands::v2v::run(&args.to_args()?),
        Command::Scale(args) => commands::scale::run(
            &commands::scale::ScaleArgs {
                file: args.file,
                mass_ratio: args.mass_ratio,
                speed_mps: args.speed.map(Speed::si),
                output: args.output,
            },
            &args.eval.plan()?,
        ),
        Command::Sensitivity(args) => {
            let a = args.into_args()?;
            commands::sensitivity::run(&a.0, &a.1.plan()?)
        }
        Command::Fit(args) => commands::fit::run(
            &commands::fit::FitArgs {
                files: args.files,
                models: args.model,
                normalized: args.normalized,
                plot: args.plot,
                html: args.html,
                format: args.format.into(),
            },
            &args.eval.plan()?,
        ),
        Command::Score {
            card,
            algorithm,
            algorithm_lib,
            qemu,
        } => {
            use crate::scorecard::FireSource;
            let source = match (algorithm, algorithm_lib, qemu) {
                (Some(a), _, Some(elf)) => Some(FireSource::Qemu {
                    elf,
                    algorithm: Box::new(a),
                }),
                (Some(a), _, None) => Some(FireSource::Builtin(Box::new(a))),
                (None, Some(spec), _) => {
                    let (path, params) =
                        crate::plugin::parse_lib_spec(&spec).map_err(|e| anyhow::anyhow!(e))?;
                    Some(FireSource::Plugin { path, params })
                }
                _ => None,
            };
            commands::score::run(&commands::score::ScoreArgs {
                options: card.options()?,
                matrix: card.matrix,
                source,
                format: card.format.into(),
                plot: card.plot,
                html: card.html,
            })
        }
        Command::Matrix {
            output,
            v0,
            crush,
            tm,
            frequency,
            damping,
            restitution,
            low_speed_restitution,
            from,
            from_v0,
            rate,
            duration,
        } => {
            use commands::matrix::VehicleSpec;
            let vehicle = match (v0, crush, tm, frequency, damping) {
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
            commands::matrix::run(&commands::matrix::MatrixArgs {
                output,
                vehicle,
                from,
                from_v0_mps: from_v0.map(Speed::si),
                restitution,
                low_speed_restitution,
                rate_hz: rate.si(),
                duration_s: duration.si(),
            })
        }
        Command::Calibrate { card, algorithm } => {
            commands::calibrate::run(&commands::calibrate::CalibrateArgs {
                options: card.options()?,
                matrix: card.matrix,
                algorithm,
                format: card.format.into(),
                plot: card.plot,
                html: card.html,
            })
        }
    }
}

/// `rttf-sim v2v` options.
#[derive(Debug, Args)]
pub struct V2vCli {
    /// Mass of vehicle 1 (e.g. 1500kg, 3300lb).
    #[arg(long, value_name = "M")]
    mass1: Mass,
    /// Mass of vehicle 2.
    #[arg(long, value_name = "M")]
    mass2: Mass,
    /// Closing speed.
    #[arg(long, value_name = "SPEED")]
    closing_speed: Speed,
    /// Vehicle 1's barrier test: dynamic crush.
    #[arg(long, value_name = "LEN", requires_all = ["tm1", "test_speed1"], conflicts_with_all = ["damping1", "frequency1"])]
    crush1: Option<Length>,
    /// Vehicle 1's barrier test: time of dynamic crush.
    #[arg(long, value_name = "DUR")]
    tm1: Option<Duration>,
    /// Vehicle 1's barrier test: speed.
    #[arg(long, value_name = "SPEED")]
    test_speed1: Option<Speed>,
    /// Vehicle 1's front: damping ratio z (instead of a barrier test).
    #[arg(long, value_name = "Z", requires = "frequency1")]
    damping1: Option<f64>,
    /// Vehicle 1's front: natural frequency.
    #[arg(long, value_name = "FREQ")]
    frequency1: Option<Frequency>,
    /// Vehicle 2's barrier test: dynamic crush.
    #[arg(long, value_name = "LEN", requires_all = ["tm2", "test_speed2"], conflicts_with_all = ["damping2", "frequency2"])]
    crush2: Option<Length>,
    /// Vehicle 2's barrier test: time of dynamic crush.
    #[arg(long, value_name = "DUR")]
    tm2: Option<Duration>,
    /// Vehicle 2's barrier test: speed.
    #[arg(long, value_name = "SPEED")]
    test_speed2: Option<Speed>,
    /// Vehicle 2's front: damping ratio z.
    #[arg(long, value_name = "Z", requires = "frequency2")]
    damping2: Option<f64>,
    /// Vehicle 2's front: natural frequency.
    #[arg(long, value_name = "FREQ")]
    frequency2: Option<Frequency>,
    /// Clearance; repeat for several (default 127mm).
    #[arg(long, value_name = "LEN")]
    clearance: Vec<Length>,
    /// Inflation time.
    #[arg(long, value_name = "DUR", default_value = "30ms")]
    inflation: Duration,
    /// Sample rate of the written pulses.
    #[arg(long, value_name = "FREQ", default_value = "10kHz")]
    rate: Frequency,
    /// Write each vehicle's pulse (vehicle1.csv, vehicle2.csv) here.
    #[arg(short, long, value_name = "DIR")]
    output: Option<PathBuf>,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = FormatArg::Text)]
    format: FormatArg,
    /// Vehicle 1's front from its recorded barrier test: v0, C, tm of the
    /// pulse summary, Kelvin identification (as `fit --model kelvin`).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["crush1", "damping1"])]
    vehicle1_from: Option<PathBuf>,
    /// The impact speed of --vehicle1-from's test (default: the file's).
    #[arg(long, value_name = "SPEED", requires = "vehicle1_from")]
    vehicle1_v0: Option<Speed>,
    /// Vehicle 2's front from its recorded barrier test.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["crush2", "damping2"])]
    vehicle2_from: Option<PathBuf>,
    /// The impact speed of --vehicle2-from's test (default: the file's).
    #[arg(long, value_name = "SPEED", requires = "vehicle2_from")]
    vehicle2_v0: Option<Speed>,
    /// Write `v2v.svg` (both pulses, dv and occupant travel) here.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// Write the crash's HTML review report (one self-contained page).
    #[arg(long, value_name = "OUT.html")]
    html: Option<PathBuf>,
}

/// The Kelvin front of a recorded barrier test (`v2v --vehicleN-from`).
fn front_from_record(
    n: usize,
    file: &std::path::Path,
    v0: Option<Speed>,
) -> anyhow::Result<crate::commands::v2v::Front> {
    let options = EvalOptions {
        v0_mps: v0.map(Speed::si),
        ..EvalOptions::default()
    };
    let (record, _) =
        crate::commands::fit::read_record(file, &crate::input::ReadOptions::default(), &options)
            .map_err(|e| anyhow::anyhow!("--vehicle{n}-from: {e}"))?;
    let (k, method) = crate::fit::kelvin_front(&record)
        .map_err(|e| anyhow::anyhow!("--vehicle{n}-from {}: {e}", file.display()))?;
    eprintln!(
        "rttf-sim: vehicle {n} from {}: v0 {:.3} m/s, C {:.1} mm, tm {:.2} ms -> z {:.4}, f {:.3} Hz ({method})",
        file.display(),
        record.v0,
        record.crush * 1e3,
        record.tm * 1e3,
        k.damping_ratio(),
        k.frequency_hz()
    );
    Ok(crate::commands::v2v::Front::Kelvin {
        damping: k.damping_ratio(),
        frequency_hz: k.frequency_hz(),
    })
}

impl V2vCli {
    fn to_args(&self) -> anyhow::Result<crate::commands::v2v::V2vArgs> {
        use crate::commands::v2v::{Front, V2vArgs};
        let front = |n: usize,
                     test: (Option<Length>, Option<Duration>, Option<Speed>),
                     kelvin: (Option<f64>, Option<Frequency>)|
         -> anyhow::Result<Front> {
            match (test, kelvin) {
                _ if n == 1 && self.vehicle1_from.is_some() => front_from_record(
                    1,
                    self.vehicle1_from
                        .as_deref()
                        .unwrap_or(std::path::Path::new("")),
                    self.vehicle1_v0,
                ),
                _ if n == 2 && self.vehicle2_from.is_some() => front_from_record(
                    2,
                    self.vehicle2_from
                        .as_deref()
                        .unwrap_or(std::path::Path::new("")),
                    self.vehicle2_v0,
                ),
                ((Some(c), Some(tm), Some(v)), _) => Ok(Front::BarrierTest {
                    speed_mps: v.si(),
                    crush_m: c.si(),
                    tm_s: tm.si(),
                }),
                (_, (Some(z), Some(f))) => Ok(Front::Kelvin {
                    damping: z,
                    frequency_hz: f.si(),
                }),
                _ => anyhow::bail!(
                    "vehicle {n}: give --crush{n} --tm{n} --test-speed{n}, --damping{n} --frequency{n}, or --vehicle{n}-from FILE"
                ),
            }
        };
        Ok(V2vArgs {
            masses_kg: [self.mass1.si(), self.mass2.si()],
            fronts: [
                front(
                    1,
                    (self.crush1, self.tm1, self.test_speed1),
                    (self.damping1, self.frequency1),
                )?,
                front(
                    2,
                    (self.crush2, self.tm2, self.test_speed2),
                    (self.damping2, self.frequency2),
                )?,
            ],
            closing_speed_mps: self.closing_speed.si(),
            clearances_m: self.clearance.iter().map(|c| c.si()).collect(),
            inflation_s: self.inflation.si(),
            rate_hz: self.rate.si(),
            output: self.output.clone(),
            format: self.format.into(),
            plot: self.plot.clone(),
            html: self.html.clone(),
        })
    }
}

/// `rttf-sim synth`'s impact-model options (kelvin, maxwell,
/// standard-solid), and `--v0` and `--tm` for every model.
#[derive(Debug, Clone, Args)]
pub struct SynthImpactArgs {
    /// Impact speed v0 (instead of --delta-v; for the shapes, their
    /// velocity change).
    #[arg(long, value_name = "SPEED")]
    v0: Option<Speed>,
    /// Time of dynamic crush tm (kelvin with --crush; for esw and tesw the
    /// same as --duration).
    #[arg(long, value_name = "DUR", conflicts_with = "duration")]
    tm: Option<Duration>,
    /// Damping ratio z (kelvin: c/(2 sqrt(k m)); maxwell: sqrt(k m)/(2 c)),
    /// 0 <= z < 1.
    #[arg(long, value_name = "Z", requires = "frequency")]
    damping: Option<f64>,
    /// Natural frequency sqrt(k/m)/(2 pi) (kelvin, maxwell).
    #[arg(long, value_name = "FREQ", requires = "damping")]
    frequency: Option<Frequency>,
    /// Vehicle mass (with the elements).
    #[arg(long, value_name = "M")]
    mass: Option<Mass>,
    /// Spring of a kelvin or maxwell element (e.g. 800kN/m).
    #[arg(long, value_name = "K", requires_all = ["mass", "damper"])]
    stiffness: Option<Stiffness>,
    /// Standard solid: the spring parallel to the Maxwell element.
    #[arg(long, value_name = "K", requires_all = ["mass", "k2", "damper"])]
    k1: Option<Stiffness>,
    /// Standard solid: the Maxwell element's spring.
    #[arg(long, value_name = "K", requires_all = ["mass", "k1", "damper"])]
    k2: Option<Stiffness>,
    /// Damper coefficient (e.g. 20kNs/m).
    #[arg(long, value_name = "C", requires = "mass")]
    damper: Option<DampingCoefficient>,
}

impl SynthImpactArgs {
    fn spec(
        &self,
        kind: ModelKind,
        delta_v: Option<Speed>,
        duration: Option<Duration>,
        crush: Option<Length>,
    ) -> crate::commands::synth::ModelSpec {
        crate::commands::synth::ModelSpec {
            delta_v_mps: delta_v.map(Speed::si),
            v0_mps: self.v0.map(Speed::si),
            duration_s: duration.map(Duration::si),
            crush_m: crush.map(Length::si),
            tm_s: self.tm.map(Duration::si),
            damping: self.damping,
            frequency_hz: self.frequency.map(Frequency::si),
            mass_kg: self.mass.map(Mass::si),
            stiffness_n_per_m: self.stiffness.map(Stiffness::si),
            k1_n_per_m: self.k1.map(Stiffness::si),
            k2_n_per_m: self.k2.map(Stiffness::si),
            damper_n_s_per_m: self.damper.map(DampingCoefficient::si),
            ..crate::commands::synth::ModelSpec::new(kind)
        }
    }
}

/// `rttf-sim fit` options.
#[derive(Debug, Args)]
pub struct FitCli {
    /// Recorded pulse files (several tests of one vehicle for
    /// `--normalized`).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Model to fit; repeat for several (default: sine, esw, tesw, kelvin,
    /// maxwell, halfsine, haversine, front-triangle, rear-triangle).
    #[arg(long, value_name = "MODEL", value_parser = parse_model)]
    model: Vec<ModelKind>,
    /// The chapter's normalized view: x/c against p = t/tc per file, and
    /// the largest spread between the files' curves.
    #[arg(long)]
    normalized: bool,
    /// Write `<stem>_fit.svg` per file (and `normalized.svg`) here.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// Write the fits' HTML review report (one self-contained page).
    #[arg(long, value_name = "OUT.html")]
    html: Option<PathBuf>,
    /// Evaluation options (v0, channel, filter, clearances, inflation).
    #[command(flatten)]
    eval: EvalArgs,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = FormatArg::Text)]
    format: FormatArg,
}

/// `rttf-sim sensitivity` options.
#[derive(Debug, Args)]
pub struct SensitivityCli {
    /// A recorded pulse: the model fitted to its v0, C, tm.
    file: Option<PathBuf>,
    /// Model (default: sine for --v0 --crush, kelvin for the others; for a
    /// file, kelvin where it identifies, else tesw).
    #[arg(long, value_name = "MODEL", value_parser = parse_model)]
    model: Option<ModelKind>,
    /// Dynamic crush C (with --v0).
    #[arg(long, value_name = "LEN", conflicts_with_all = ["file", "damping"])]
    crush: Option<Length>,
    /// Time of dynamic crush tm (with --v0 --crush: tesw, kelvin).
    #[arg(long, value_name = "DUR", requires = "crush")]
    tm: Option<Duration>,
    /// Damping ratio z (kelvin, maxwell; with --v0 --frequency).
    #[arg(
        long,
        value_name = "Z",
        requires = "frequency",
        conflicts_with = "file"
    )]
    damping: Option<f64>,
    /// Natural frequency (with --damping).
    #[arg(long, value_name = "FREQ", requires = "damping")]
    frequency: Option<Frequency>,
    /// Clearances, inflation time, and for a file how to read it.
    #[command(flatten)]
    eval: EvalArgs,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = FormatArg::Text)]
    format: FormatArg,
}

impl SensitivityCli {
    fn into_args(
        self,
    ) -> anyhow::Result<(crate::commands::sensitivity::SensitivityArgs, EvalArgs)> {
        use crate::commands::sensitivity::{Params, SensitivityArgs};
        let v0 = self.eval.v0.map(Speed::si);
        let params = match (self.crush, self.tm, self.damping, self.frequency) {
            (None, None, None, None) => None,
            (c, tm, z, f) => {
                let v0 = v0.ok_or_else(|| {
                    anyhow::anyhow!("sensitivity: give --v0 with the model's parameters")
                })?;
                Some(match (c, tm, z, f) {
                    (Some(c), None, _, _) => Params::SpeedCrush(v0, c.si()),
                    (Some(c), Some(tm), _, _) => Params::SpeedCrushTm(v0, c.si(), tm.si()),
                    (None, _, Some(z), Some(f)) => Params::SpeedDampingFrequency(v0, z, f.si()),
                    _ => {
                        anyhow::bail!("sensitivity: give --crush [--tm], or --damping --frequency")
                    }
                })
            }
        };
        Ok((
            SensitivityArgs {
                file: self.file,
                model: self.model,
                params,
                format: self.format.into(),
            },
            self.eval,
        ))
    }
}

/// `rttf-sim scale` options.
#[derive(Debug, Args)]
pub struct ScaleCli {
    /// The recorded pulse.
    file: PathBuf,
    /// Test weight ratio m'/m.
    #[arg(long, value_name = "R", required_unless_present = "speed")]
    mass_ratio: Option<f64>,
    /// The new impact speed (the record's is its file's, or --v0).
    #[arg(long, value_name = "SPEED")]
    speed: Option<Speed>,
    /// Output CSV.
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// How to read the record (--v0, --channel, --cfc, ...).
    #[command(flatten)]
    eval: EvalArgs,
}

/// `rttf-sim replay` options.
#[derive(Debug, Args)]
pub struct ReplayCli {
    /// Pulse files.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Boot this firmware ELF in QEMU (mps2-an386) and replay over its UART.
    #[arg(long, value_name = "FIRMWARE_ELF", group = "device")]
    pub qemu: Option<PathBuf>,
    /// Replay over this serial port.
    #[arg(long, value_name = "PORT", group = "device")]
    pub serial: Option<String>,
    /// Serial baud rate.
    #[arg(long, default_value_t = 115_200)]
    pub baud: u32,
    /// Replay to a device listening on this TCP address.
    #[arg(long, value_name = "ADDR", group = "device")]
    pub tcp: Option<String>,
    /// Replay to an in-process software device (the core behind the link).
    #[arg(long, group = "device")]
    pub loopback: bool,
    /// Send a frame, wait for its status (deterministic; the default).
    #[arg(long, conflicts_with = "realtime")]
    pub lockstep: bool,
    /// Pace the frames at the file's sample rate.
    #[arg(long)]
    pub realtime: bool,
    /// Samples per frame (1 to 32).
    #[arg(long, default_value_t = 16)]
    pub block: usize,
    /// Evaluation options.
    #[command(flatten)]
    pub eval: EvalArgs,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = FormatArg::Text)]
    pub format: FormatArg,
    /// The fire algorithm the device runs (and the host beside it):
    /// `NAME[:k=v,...]`, NAME one of dv-gate, window, predicted, immunity,
    /// vt-boundary, combined, values with units
    /// (`window:window=10ms,threshold=1.5m/s`). Its
    /// latched decision drives the device's fire line.
    #[arg(long, value_name = "NAME[:k=v,...]")]
    pub algorithm: Option<String>,
}

impl ReplayCli {
    /// The plain options of [`commands::replay::run`](crate::commands::replay::run).
    pub fn to_args(&self) -> anyhow::Result<crate::commands::replay::ReplayArgs> {
        use crate::commands::replay::Device;
        let device = match (&self.qemu, &self.serial, &self.tcp, self.loopback) {
            (Some(elf), _, _, _) => Device::Qemu(elf.clone()),
            (_, Some(port), _, _) => Device::Serial {
                port: port.clone(),
                baud: self.baud,
            },
            (_, _, Some(addr), _) => Device::Tcp(addr.clone()),
            (_, _, _, true) => Device::Loopback,
            _ => anyhow::bail!(
                "replay needs a device: --qemu ELF, --serial PORT, --tcp ADDR or --loopback"
            ),
        };
        let algorithm = match &self.algorithm {
            Some(spec) => Some(
                crate::hil::parse_algorithm(spec)
                    .map_err(|e| anyhow::anyhow!("--algorithm: {e}"))?,
            ),
            None => None,
        };
        Ok(crate::commands::replay::ReplayArgs {
            files: self.files.clone(),
            device,
            realtime: self.realtime,
            block: self.block,
            plan: self.eval.plan()?,
            format: self.format.into(),
            algorithm,
        })
    }
}

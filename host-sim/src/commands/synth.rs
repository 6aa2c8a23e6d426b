//! `rttf-sim synth`: closed-form pulses written as canonical CSV or ISO-MME.
//!
//! Samples are taken at `t = t0 + i T`; at a step that ends a pulse (ESW,
//! TESW, rear-loaded triangle) the sample is the mean of the two sides, as an
//! ideal anti-aliased sensor gives, so that the first-order hold of the core
//! integrates the step exactly. The parameters go into the file (CSV `#
//! key: value` lines; ISO-MME `.mme` fields), and `rttf-sim check` reads
//! them back to rebuild the model.
//!
//! The forms each model takes are listed in [`crate::output::model_spec`].

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use rand::SeedableRng as _;
use rand_distr::{Distribution as _, Normal};
use rttf_core::models::{Model, ModelKind, PulseModel};
use rttf_core::units::G0;

use clap::Args;

use crate::args::parse_model;
use crate::output::{ModelSpec, time_text, write_pulse};
use crate::quantity::{
    Acceleration, DampingCoefficient, Duration, Frequency, Length, Mass, Speed, Stiffness,
};

/// `rttf-sim synth`: a closed-form pulse written as canonical CSV,
/// ISO-MME or NHTSA EV5, with its parameters recorded in the file.
#[derive(Debug, Args)]
pub struct SynthCli {
    /// Model: sine, esw, tesw, halfsine, haversine, front-triangle,
    /// rear-triangle, kelvin, maxwell, standard-solid.
    #[arg(value_parser = parse_model)]
    pub model: ModelKind,
    /// Velocity change (for `sine`, `esw`, `tesw` and the impact models,
    /// the impact speed v0).
    #[arg(
        long,
        value_name = "SPEED",
        required_unless_present = "v0",
        conflicts_with = "v0"
    )]
    pub delta_v: Option<Speed>,
    /// Pulse duration (for `sine`, to leaving the barrier; for `esw` and
    /// `tesw`, tm).
    #[arg(long, value_name = "DUR")]
    pub duration: Option<Duration>,
    /// Dynamic crush c (instead of, or for `tesw` and `kelvin` with, the
    /// duration or tm).
    #[arg(long, value_name = "LEN")]
    pub crush: Option<Length>,
    /// Sample rate.
    #[arg(long, value_name = "FREQ", default_value = "10kHz")]
    pub rate: Frequency,
    /// Pre-trigger time (zero samples before time zero).
    #[arg(long, value_name = "DUR", default_value = "0ms")]
    pub pre: Duration,
    /// Time after the pulse.
    #[arg(long, value_name = "DUR", default_value = "50ms")]
    pub post: Duration,
    /// Gaussian noise, standard deviation (e.g. 0.5g); seeded, repeatable.
    #[arg(long, value_name = "ACCEL")]
    pub noise: Option<Acceleration>,
    /// Noise seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output file: `.csv`, `.mme` for an ISO-MME test folder around it,
    /// or `.ev5` for an NHTSA EV5 header with its curve file beside it.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// The impact models' parameters (and `--v0`, `--tm`).
    #[command(flatten)]
    pub impact: SynthImpactArgs,
}

impl SynthCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        run(&SynthArgs {
            spec: self
                .impact
                .spec(self.model, self.delta_v, self.duration, self.crush),
            rate_hz: self.rate.si(),
            pre_s: self.pre.si(),
            post_s: self.post.si(),
            noise_mps2: self.noise.map(Acceleration::si),
            seed: self.seed,
            output: self.output,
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
    pub v0: Option<Speed>,
    /// Time of dynamic crush tm (kelvin with --crush; for esw and tesw the
    /// same as --duration).
    #[arg(long, value_name = "DUR", conflicts_with = "duration")]
    pub tm: Option<Duration>,
    /// Damping ratio z (kelvin: c/(2 sqrt(k m)); maxwell: sqrt(k m)/(2 c)),
    /// 0 <= z < 1.
    #[arg(long, value_name = "Z", requires = "frequency")]
    pub damping: Option<f64>,
    /// Natural frequency sqrt(k/m)/(2 pi) (kelvin, maxwell).
    #[arg(long, value_name = "FREQ", requires = "damping")]
    pub frequency: Option<Frequency>,
    /// Vehicle mass (with the elements).
    #[arg(long, value_name = "M")]
    pub mass: Option<Mass>,
    /// Spring of a kelvin or maxwell element (e.g. 800kN/m).
    #[arg(long, value_name = "K", requires_all = ["mass", "damper"])]
    pub stiffness: Option<Stiffness>,
    /// Standard solid: the spring parallel to the Maxwell element.
    #[arg(long, value_name = "K", requires_all = ["mass", "k2", "damper"])]
    pub k1: Option<Stiffness>,
    /// Standard solid: the Maxwell element's spring.
    #[arg(long, value_name = "K", requires_all = ["mass", "k1", "damper"])]
    pub k2: Option<Stiffness>,
    /// Damper coefficient (e.g. 20kNs/m).
    #[arg(long, value_name = "C", requires = "mass")]
    pub damper: Option<DampingCoefficient>,
}

impl SynthImpactArgs {
    /// The model spec of `kind` with the shape options beside these.
    pub fn spec(
        &self,
        kind: ModelKind,
        delta_v: Option<Speed>,
        duration: Option<Duration>,
        crush: Option<Length>,
    ) -> ModelSpec {
        ModelSpec {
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
            ..ModelSpec::new(kind)
        }
    }
}

/// What to synthesise.
#[derive(Debug, Clone)]
pub struct SynthArgs {
    /// The model and its parameters.
    pub spec: ModelSpec,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Pre-trigger time, s.
    pub pre_s: f64,
    /// Time after the pulse, s.
    pub post_s: f64,
    /// Noise standard deviation, m/s^2.
    pub noise_mps2: Option<f64>,
    /// Noise seed.
    pub seed: u64,
    /// Output path (`.csv` or `.mme`).
    pub output: PathBuf,
}

/// The samples `synth` writes for `model`: SAE J211 accelerations, m/s^2,
/// at `t = first * T, (first + 1) * T, ...` (`T = 1 / rate_hz`) from `pre_s`
/// before time zero to `post_s` after the pulse, with Gaussian noise of
/// `noise_mps2` (seeded) where given. Returns `(first, T, samples)`; the
/// rate must be 1 to 100 kHz and `pre_s + post_s` at most 60 s.
pub fn sample(
    model: &Model,
    rate_hz: f64,
    pre_s: f64,
    post_s: f64,
    noise_mps2: Option<f64>,
    seed: u64,
) -> anyhow::Result<(i64, f64, Vec<f64>)> {
    if !(rate_hz.is_finite() && (1_000.0..=100_000.0).contains(&rate_hz)) {
        anyhow::bail!("--rate must be 1 kHz to 100 kHz, not {rate_hz} Hz");
    }
    if !(pre_s >= 0.0 && post_s >= 0.0 && pre_s + post_s <= 60.0) {
        anyhow::bail!("--pre and --post must be non-negative and at most 60 s in all");
    }
    let period = 1.0 / rate_hz;
    let first = -(pre_s / period).round() as i64;
    let last = ((model.duration() + post_s) / period).ceil() as i64;
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let noise = match noise_mps2 {
        Some(sigma) if sigma > 0.0 => Some(Normal::new(0.0, sigma).context("--noise")?),
        Some(_) | None => None,
    };
    let samples = (first..=last)
        .map(|i| {
            let t = i as f64 * period;
            let mut a = -model.sampled_decel(t);
            if let Some(n) = &noise {
                a += n.sample(&mut rng);
            }
            a
        })
        .collect();
    Ok((first, period, samples))
}

/// Writes the pulse; prints what it wrote.
pub fn run(args: &SynthArgs) -> anyhow::Result<ExitCode> {
    let model = args.spec.build()?;
    let (first, period, accel) = sample(
        &model,
        args.rate_hz,
        args.pre_s,
        args.post_s,
        args.noise_mps2,
        args.seed,
    )?;
    // `+ 0.0` turns -0 into 0.
    let samples: Vec<(String, f64)> = accel
        .iter()
        .enumerate()
        .map(|(k, &a)| (time_text(first + k as i64, period), a / G0 + 0.0))
        .collect();
    let mut params: Vec<(&str, String)> = vec![("model", args.spec.kind.name().to_string())];
    params.extend(args.spec.params());
    params.push(("v0_mps", format!("{}", model.impact_speed())));
    params.push(("rate_hz", format!("{}", args.rate_hz)));
    params.push((
        "noise_g",
        format!("{}", args.noise_mps2.unwrap_or(0.0) / G0),
    ));
    params.push(("seed", format!("{}", args.seed)));
    if let Some(c) = model.dynamic_crush() {
        params.push(("model_dynamic_crush_m", format!("{c}")));
    }
    if let Some(tm) = model.t_dynamic_crush() {
        params.push(("model_t_dynamic_crush_s", format!("{tm}")));
    }
    if let Some(e) = model
        .restitution()
        .filter(|_| ModelKind::IMPACT.contains(&args.spec.kind))
    {
        params.push(("model_restitution", format!("{e}")));
    }
    let written = write_pulse(
        &args.output,
        &params,
        &samples,
        (first, period),
        model.impact_speed(),
    )?;
    eprintln!(
        "rttf-sim: wrote {} ({} samples, {} at {} Hz)",
        written.display(),
        samples.len(),
        args.spec.kind,
        crate::quantity::readable(args.rate_hz)
    );
    Ok(ExitCode::SUCCESS)
}

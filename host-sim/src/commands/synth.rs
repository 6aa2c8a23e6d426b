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
use rttf_core::models::{ModelKind, PulseModel};
use rttf_core::units::G0;

use crate::output::{ModelSpec, time_text, write_pulse};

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

/// Writes the pulse; prints what it wrote.
pub fn run(args: &SynthArgs) -> anyhow::Result<ExitCode> {
    let model = args.spec.build()?;
    if !(args.rate_hz.is_finite() && (1_000.0..=100_000.0).contains(&args.rate_hz)) {
        anyhow::bail!("--rate must be 1 kHz to 100 kHz, not {} Hz", args.rate_hz);
    }
    if !(args.pre_s >= 0.0 && args.post_s >= 0.0 && args.pre_s + args.post_s <= 60.0) {
        anyhow::bail!("--pre and --post must be non-negative and at most 60 s in all");
    }
    let period = 1.0 / args.rate_hz;
    let first = -(args.pre_s / period).round() as i64;
    let last = ((model.duration() + args.post_s) / period).ceil() as i64;
    let mut rng = rand::rngs::StdRng::seed_from_u64(args.seed);
    let noise = match args.noise_mps2 {
        Some(sigma) if sigma > 0.0 => Some(Normal::new(0.0, sigma).context("--noise")?),
        Some(_) | None => None,
    };
    let samples: Vec<(String, f64)> = (first..=last)
        .map(|i| {
            let t = i as f64 * period;
            let mut a = -model.sampled_decel(t);
            if let Some(n) = &noise {
                a += n.sample(&mut rng);
            }
            // `+ 0.0` turns -0 into 0.
            (time_text(i, period), a / G0 + 0.0)
        })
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
        args.rate_hz
    );
    Ok(ExitCode::SUCCESS)
}

//! `rttf-sim scale`: a recorded pulse scaled to another test weight and/or
//! impact speed ([`rttf_core::models::scaling::scale_pulse`]), written as
//! canonical CSV with its parameters recorded. **An approximation**: it
//! holds only for a linear structure (docs/method.md section 7), and says so.
//!
//! `a'(t) = (v'/v) a(t / sqrt(r)) / sqrt(r)` from time zero (pre-trigger
//! samples are not carried over): `dv' = (v'/v) dv`, the crush and `tm`
//! scale by `(v'/v) sqrt(r)` and `sqrt(r)`.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use rttf_core::models::scaling::{scale_pulse, scaled_pulse_len};
use rttf_core::units::G0;

use crate::args::RecordArgs;
use crate::evaluate::EvalPlan;
use crate::quantity::Speed;

/// The warning `scale` prints and records.
pub const LINEAR_WARNING: &str = "scaled on the assumption of a linear structure (a' = (v'/v) a(t/sqrt(r)) / sqrt(r)); a real structure is not linear: use it for what-if studies, not in place of a test";

/// The `scale` inputs.
#[derive(Clone, Debug)]
pub struct ScaleArgs {
    /// The recorded pulse.
    pub file: PathBuf,
    /// Mass ratio `m'/m` (default 1).
    pub mass_ratio: Option<f64>,
    /// The new impact speed, m/s (default: the record's).
    pub speed_mps: Option<f64>,
    /// Output CSV.
    pub output: PathBuf,
}

/// `rttf-sim scale` options.
#[derive(Debug, clap::Args)]
pub struct ScaleCli {
    /// The recorded pulse.
    pub file: PathBuf,
    /// Test weight ratio m'/m.
    #[arg(long, value_name = "R")]
    pub mass_ratio: Option<f64>,
    /// The new impact speed (the record's is its file's, or --v0).
    #[arg(long, value_name = "SPEED")]
    pub speed: Option<Speed>,
    /// Output CSV.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// How to read the record (--v0, --channel, --cfc, ...).
    #[command(flatten)]
    pub record: RecordArgs,
}

impl ScaleCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        self.record.one_vehicle("scale")?;
        let plan = self.record.plan(None, None);
        run(
            &ScaleArgs {
                file: self.file,
                mass_ratio: self.mass_ratio,
                speed_mps: self.speed.map(Speed::si),
                output: self.output,
            },
            &plan,
        )
    }
}

/// Writes the scaled pulse.
pub fn run(args: &ScaleArgs, plan: &EvalPlan) -> anyhow::Result<ExitCode> {
    if args.mass_ratio.is_none() && args.speed_mps.is_none() {
        anyhow::bail!(
            "scale: give --mass-ratio R (test weight ratio m'/m), --speed SPEED (the new impact speed), or both"
        );
    }
    let options = plan.options.clone();
    let pulse = crate::evaluate::load(&args.file, &plan.read)?;
    let prepared = crate::evaluate::prepare(pulse, &options)?;
    let v0 = prepared.v0;
    let r = args.mass_ratio.unwrap_or(1.0);
    let v1 = args.speed_mps.unwrap_or(v0);
    let q = v1 / v0;
    let range = |what: &str, x: f64| {
        anyhow::anyhow!(
            "scale {what}: {x} is outside 1e-6 to 1e6 (the ratio must be finite and positive)"
        )
    };
    let src = &prepared.pulse.samples_mps2[prepared.zero..];
    let n = scaled_pulse_len(src.len(), r).ok_or_else(|| range("--mass-ratio", r))?;
    if !(q.is_finite() && (1e-6..=1e6).contains(&q)) {
        return Err(range("--speed (as v'/v0)", q));
    }
    let mut out = vec![0.0; n];
    scale_pulse(src, r, q, &mut out).map_err(|e| anyhow::anyhow!("scale: {e}"))?;
    let h = prepared.pulse.sample_period_s;
    let mut s = String::with_capacity(n * 24 + 512);
    s.push_str("# rttf-sim scale: scaled crash pulse, SAE J211 sign (deceleration negative)\n");
    let _ = writeln!(s, "# source: {}", args.file.display());
    let _ = writeln!(s, "# channel: {}", prepared.pulse.channel);
    let _ = writeln!(s, "# mass_ratio: {r}");
    let _ = writeln!(s, "# speed_ratio: {q}");
    let _ = writeln!(s, "# source_v0_mps: {v0}");
    let _ = writeln!(s, "# v0_mps: {v1}");
    // A guessed source v0 makes the output's a guess too (its pulse was
    // scaled by v'/v0 with that v0): the next read must not take it as
    // measured.
    let guess = crate::evaluate::v0_guess_warning(v0, prepared.v0_source);
    if let Some(w) = &guess {
        let _ = writeln!(s, "# v0_source: guess");
        let _ = writeln!(s, "# warning: source v0 guessed: {w}");
    }
    let _ = writeln!(s, "# warning: {LINEAR_WARNING}");
    s.push_str("time_s,accel_g\n");
    for (k, a) in out.iter().enumerate() {
        let t = format!("{:.9}", k as f64 * h);
        let t = t.trim_end_matches('0').trim_end_matches('.');
        let _ = writeln!(s, "{},{}", if t.is_empty() { "0" } else { t }, a / G0 + 0.0);
    }
    if let Some(dir) = args.output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    std::fs::write(&args.output, s)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    eprintln!("rttf-sim: warning: {LINEAR_WARNING}");
    if let Some(w) = &guess {
        eprintln!(
            "rttf-sim: warning: {}: {w} (recorded in the output as `# v0_source: guess`)",
            args.file.display()
        );
    }
    eprintln!(
        "rttf-sim: wrote {} ({n} samples; mass ratio {r}, speed {v0:.3} -> {v1:.3} m/s)",
        args.output.display()
    );
    Ok(ExitCode::SUCCESS)
}

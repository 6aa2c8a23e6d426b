//! `rttf-sim synth`: closed-form pulses written as canonical CSV or ISO-MME.
//!
//! Samples are taken at `t = t0 + i T`; at a step that ends a pulse (ESW,
//! TESW, rear-loaded triangle) the sample is the mean of the two sides, as an
//! ideal anti-aliased sensor gives, so that the first-order hold of the core
//! integrates the step exactly. The parameters go into the file (CSV `#
//! key: value` lines; ISO-MME `.mme` fields), and `rttf-sim check` reads
//! them back to rebuild the model.

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context as _;
use rand::SeedableRng as _;
use rand_distr::{Distribution as _, Normal};
use rttf_core::models::{Model, ModelKind, PulseModel};
use rttf_core::units::G0;

/// What to synthesise.
#[derive(Debug, Clone)]
pub struct SynthArgs {
    /// Model.
    pub model: ModelKind,
    /// Velocity change (for `sine`, v0), m/s.
    pub delta_v_mps: f64,
    /// Duration, s.
    pub duration_s: Option<f64>,
    /// Dynamic crush, m.
    pub crush_m: Option<f64>,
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

/// Builds the model from the synth parameters (also used by `check`).
pub fn build_model(
    kind: ModelKind,
    delta_v: f64,
    duration: Option<f64>,
    crush: Option<f64>,
) -> anyhow::Result<Model> {
    let m = match (duration, crush) {
        (Some(t), Some(c)) => Model::from_delta_v_crush_duration(kind, delta_v, c, t),
        (Some(t), None) => Model::from_delta_v_duration(kind, delta_v, t),
        (None, Some(c)) => Model::from_delta_v_crush(kind, delta_v, c),
        (None, None) => anyhow::bail!("{kind}: give --duration or --crush"),
    };
    m.map_err(|e| anyhow::anyhow!("{kind}: {e}"))
}

/// Formats a time on the sample grid without binary noise (`0.0001`, not
/// `0.00010000000000000002`).
pub(crate) fn time_text(i: i64, period: f64) -> String {
    let t = i as f64 * period;
    let s = format!("{t:.9}");
    let s = s.trim_end_matches('0');
    let s = s.strip_suffix('.').unwrap_or(s);
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Writes the pulse; prints what it wrote.
pub fn run(args: &SynthArgs) -> anyhow::Result<ExitCode> {
    let model = build_model(args.model, args.delta_v_mps, args.duration_s, args.crush_m)?;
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
    let mut params: Vec<(&str, String)> = vec![
        ("model", args.model.name().to_string()),
        ("delta_v_mps", format!("{}", args.delta_v_mps)),
    ];
    if let Some(t) = args.duration_s {
        params.push(("duration_s", format!("{t}")));
    }
    if let Some(c) = args.crush_m {
        params.push(("crush_m", format!("{c}")));
    }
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
    let written = match args.output.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("mme") => {
            write_isomme(&args.output, &params, &samples, first, period)?
        }
        Some(e) if e.eq_ignore_ascii_case("ev5") => write_ev5(
            &args.output,
            &params,
            &samples,
            (first, period),
            model.impact_speed(),
        )?,
        _ => write_csv(&args.output, &params, &samples)?,
    };
    eprintln!(
        "rttf-sim: wrote {} ({} samples, {} at {} Hz)",
        written.display(),
        samples.len(),
        args.model,
        args.rate_hz
    );
    Ok(ExitCode::SUCCESS)
}

fn create_parent(path: &Path) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    Ok(())
}

pub(crate) fn write_csv(
    path: &Path,
    params: &[(&str, String)],
    samples: &[(String, f64)],
) -> anyhow::Result<PathBuf> {
    let mut s = String::with_capacity(samples.len() * 24 + 512);
    s.push_str(
        "# rttf-sim synth: closed-form crash pulse, SAE J211 sign (deceleration negative)\n",
    );
    for (k, v) in params {
        let _ = writeln!(s, "# {k}: {v}");
    }
    s.push_str("time_s,accel_g\n");
    for (t, a) in samples {
        let _ = writeln!(s, "{t},{a}");
    }
    create_parent(path)?;
    fs::write(path, s).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path.to_path_buf())
}

/// Writes an NHTSA EV5 ASCII test: the header `NAME.EV5` at `path` and the
/// curve file `NAME.001` beside it, as NHTSA writes them: one channel, the
/// vehicle CG x acceleration (`AC`, `NA`, `VECG`, `XG`, primary) in g over
/// seconds, `NFP`/`NLP` the first and last sample numbers and `DELT` the
/// period in microseconds; the closing speed `CLSSPD` and the vehicle's
/// `VEHSPD` are `v0` in km/h, and the parameters go into the test title.
fn write_ev5(
    path: &Path,
    params: &[(&str, String)],
    samples: &[(String, f64)],
    (first, period): (i64, f64),
    v0_mps: f64,
) -> anyhow::Result<PathBuf> {
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .context("the .ev5 output needs a file name")?;
    create_parent(path)?;
    let title: Vec<String> = params.iter().map(|(k, v)| format!("{k}={v}")).collect();
    let kmh = v0_mps * 3.6;
    let delt_us = period * 1.0e6;
    let n = samples.len() as i64;
    let mut h = String::new();
    h.push_str("----- EV5 -----\nEV5 ASCII|RTTF-SIM SYNTH\n");
    h.push_str("----- TEST -----\n");
    let _ = writeln!(
        h,
        "1|RTTF-SIM SYNTH {}|VEHICLE|||NONE|{name}|NCAP|VTB|CON|DRY|20|ACT|RIGID BARRIER|{kmh}|0|0|CENTER|1|CLOSED-FORM PULSE",
        title.join(" ")
    );
    h.push_str("----- VEHICLE -----\n");
    let _ = writeln!(h, "1{}|{kmh}|", "|".repeat(40));
    h.push_str("----- INSTRUMENTATION -----\n");
    let _ = writeln!(
        h,
        "1|1|AC|NA|VECG|XG|SEC|G'S||||||{kmh}|{first}|{}|{delt_us}|AM|P|VEHICLE CG X",
        first + n - 1
    );
    h.push_str("----- END -----\n");
    fs::write(path, h).with_context(|| format!("cannot write {}", path.display()))?;
    let mut curve = String::with_capacity(samples.len() * 24);
    for (t, a) in samples {
        let _ = writeln!(curve, "{t}\t{a}");
    }
    let curve_path = path.with_file_name(format!("{name}.001"));
    fs::write(&curve_path, curve)
        .with_context(|| format!("cannot write {}", curve_path.display()))?;
    Ok(path.to_path_buf())
}

/// Writes an ISO 13499 test folder: `NAME.mme` at `path`, and
/// `Channel/NAME.chn` and `Channel/NAME.001` beside it, one channel
/// `10VEHCCG0000ACX0` (vehicle CG, x acceleration, unfiltered) in g.
fn write_isomme(
    path: &Path,
    params: &[(&str, String)],
    samples: &[(String, f64)],
    first: i64,
    period: f64,
) -> anyhow::Result<PathBuf> {
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .context("the .mme output needs a file name")?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let channel_dir = dir.join("Channel");
    fs::create_dir_all(&channel_dir)
        .with_context(|| format!("cannot create {}", channel_dir.display()))?;
    let v0 = params
        .iter()
        .find(|(k, _)| *k == "v0_mps")
        .map_or("NOVALUE", |(_, v)| v.as_str());
    let mut mme = String::new();
    let field = |s: &mut String, k: &str, v: &str| {
        let _ = writeln!(s, "{k:<28}:{v}");
    };
    field(&mut mme, "Data format edition number", "1.6");
    field(&mut mme, "Laboratory name", "rttf-sim synth");
    field(&mut mme, "Title", "closed-form crash pulse");
    field(&mut mme, "Number of test objects", "1");
    field(&mut mme, "Velocity test object 1", &format!("{v0} m/s"));
    for (k, v) in params {
        field(&mut mme, k, v);
    }
    fs::write(path, mme).with_context(|| format!("cannot write {}", path.display()))?;
    let code = "10VEHCCG0000ACX0";
    let mut chn = String::new();
    field(&mut chn, "Instrumentation standard", "ISO 13499");
    field(&mut chn, "Number of channels", "1");
    field(
        &mut chn,
        "Name of channel 001",
        &format!("{code} / vehicle CG x acceleration"),
    );
    let chn_path = channel_dir.join(format!("{name}.chn"));
    fs::write(&chn_path, chn).with_context(|| format!("cannot write {}", chn_path.display()))?;
    let mut ch = String::with_capacity(samples.len() * 20 + 512);
    field(&mut ch, "Name of the channel", "vehicle CG x acceleration");
    field(&mut ch, "Channel code", code);
    field(&mut ch, "Unit", "g");
    field(&mut ch, "Time of first sample", &time_text(first, period));
    field(&mut ch, "Sampling interval", &format!("{period}"));
    field(&mut ch, "Number of samples", &samples.len().to_string());
    field(&mut ch, "Channel frequency class", "NOVALUE");
    for (_, a) in samples {
        let _ = writeln!(ch, "{a}");
    }
    let ch_path = channel_dir.join(format!("{name}.001"));
    fs::write(&ch_path, ch).with_context(|| format!("cannot write {}", ch_path.display()))?;
    Ok(path.to_path_buf())
}

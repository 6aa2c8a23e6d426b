//! `rttf-sim synth`: closed-form pulses written as canonical CSV or ISO-MME.
//!
//! Samples are taken at `t = t0 + i T`; at a step that ends a pulse (ESW,
//! TESW, rear-loaded triangle) the sample is the mean of the two sides, as an
//! ideal anti-aliased sensor gives, so that the first-order hold of the core
//! integrates the step exactly. The parameters go into the file (CSV `#
//! key: value` lines; ISO-MME `.mme` fields), and `rttf-sim check` reads
//! them back to rebuild the model.
//!
//! The forms each model takes (speeds, lengths and times with units):
//!
//! | model | flags |
//! |---|---|
//! | `sine`, `esw` | `--v0 SPEED` (or `--delta-v`) and `--crush LEN` or `--duration DUR` (`--tm` for `esw`) |
//! | `tesw` | `--v0`, and two of `--crush`, `--duration`/`--tm` (the ratio 0.6 when one is missing) |
//! | `halfsine`, `haversine`, `front-triangle`, `rear-triangle` | `--delta-v SPEED` and `--duration DUR` or `--crush LEN` |
//! | `kelvin` | `--v0 SPEED` and `--crush LEN --tm DUR` (its barrier test), `--damping Z --frequency FREQ`, or `--mass M --stiffness K --damper C` |
//! | `maxwell` | `--v0 SPEED` and `--damping Z --frequency FREQ`, or `--mass M --stiffness K --damper C` |
//! | `standard-solid` | `--v0 SPEED --mass M --k1 K --k2 K --damper C` (`k1` parallel to the Maxwell element `k2`, `c`) |

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context as _;
use rand::SeedableRng as _;
use rand_distr::{Distribution as _, Normal};
use rttf_core::models::{Kelvin, Maxwell, Model, ModelError, ModelKind, PulseModel, StandardSolid};
use rttf_core::units::G0;

/// The parameters that define a model, as `synth` takes them and records
/// them in the file (SI units; `None` where not given). `check` reads them
/// back ([`ModelSpec::from_meta`]) and rebuilds the model with
/// [`ModelSpec::build`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSpec {
    /// Model.
    pub kind: ModelKind,
    /// Velocity change, m/s (for `sine`, `esw`, `tesw` and the impact
    /// models: the impact speed).
    pub delta_v_mps: Option<f64>,
    /// Impact speed `v0`, m/s (for the shapes, their velocity change).
    pub v0_mps: Option<f64>,
    /// Duration, s.
    pub duration_s: Option<f64>,
    /// Dynamic crush, m.
    pub crush_m: Option<f64>,
    /// Time of dynamic crush `tm`, s.
    pub tm_s: Option<f64>,
    /// Damping ratio `z` (Kelvin `c / (2 sqrt(k m))`, Maxwell
    /// `sqrt(k m) / (2 c)`).
    pub damping: Option<f64>,
    /// Natural frequency `sqrt(k/m) / (2 pi)`, Hz.
    pub frequency_hz: Option<f64>,
    /// Vehicle mass, kg.
    pub mass_kg: Option<f64>,
    /// Kelvin or Maxwell spring, N/m.
    pub stiffness_n_per_m: Option<f64>,
    /// Standard solid: parallel spring `k1`, N/m.
    pub k1_n_per_m: Option<f64>,
    /// Standard solid: Maxwell spring `k2`, N/m.
    pub k2_n_per_m: Option<f64>,
    /// Damper coefficient, N s/m.
    pub damper_n_s_per_m: Option<f64>,
}

/// The recorded key of each optional [`ModelSpec`] field, in file order.
const SPEC_KEYS: [&str; 12] = [
    "delta_v_mps",
    "duration_s",
    "crush_m",
    "tm_s",
    "damping_ratio",
    "frequency_hz",
    "mass_kg",
    "stiffness_n_per_m",
    "k1_n_per_m",
    "k2_n_per_m",
    "damper_n_s_per_m",
    "v0_mps",
];

impl ModelSpec {
    /// A spec of `kind` with nothing given.
    pub const fn new(kind: ModelKind) -> Self {
        Self {
            kind,
            delta_v_mps: None,
            v0_mps: None,
            duration_s: None,
            crush_m: None,
            tm_s: None,
            damping: None,
            frequency_hz: None,
            mass_kg: None,
            stiffness_n_per_m: None,
            k1_n_per_m: None,
            k2_n_per_m: None,
            damper_n_s_per_m: None,
        }
    }

    fn fields(&self) -> [Option<f64>; 12] {
        [
            self.delta_v_mps,
            self.duration_s,
            self.crush_m,
            self.tm_s,
            self.damping,
            self.frequency_hz,
            self.mass_kg,
            self.stiffness_n_per_m,
            self.k1_n_per_m,
            self.k2_n_per_m,
            self.damper_n_s_per_m,
            self.v0_mps,
        ]
    }

    fn fields_mut(&mut self) -> [&mut Option<f64>; 12] {
        [
            &mut self.delta_v_mps,
            &mut self.duration_s,
            &mut self.crush_m,
            &mut self.tm_s,
            &mut self.damping,
            &mut self.frequency_hz,
            &mut self.mass_kg,
            &mut self.stiffness_n_per_m,
            &mut self.k1_n_per_m,
            &mut self.k2_n_per_m,
            &mut self.damper_n_s_per_m,
            &mut self.v0_mps,
        ]
    }

    /// The given parameters as `(key, value)`, the keys the file records
    /// (`v0_mps` is left to the writer, which records the model's own).
    pub fn params(&self) -> Vec<(&'static str, String)> {
        SPEC_KEYS
            .iter()
            .zip(self.fields())
            .filter(|(k, _)| **k != "v0_mps")
            .filter_map(|(k, v)| v.map(|v| (*k, format!("{v}"))))
            .collect()
    }

    /// The spec recorded by `synth` in a file's metadata (`meta(key)`),
    /// `None` without a `model` key.
    pub fn from_meta<'a>(meta: impl Fn(&str) -> Option<&'a str>) -> Result<Option<Self>, String> {
        let Some(name) = meta("model") else {
            return Ok(None);
        };
        let kind = ModelKind::from_name(name).ok_or_else(|| format!("unknown model {name:?}"))?;
        let mut spec = Self::new(kind);
        for (key, field) in SPEC_KEYS.iter().zip(spec.fields_mut()) {
            if let Some(v) = meta(key) {
                *field = Some(
                    v.trim()
                        .parse::<f64>()
                        .map_err(|_| format!("{key}: {v:?} is not a number"))?,
                );
            }
        }
        Ok(Some(spec))
    }

    /// The impact speed (`v0`) or velocity change given, m/s.
    fn speed(&self) -> anyhow::Result<f64> {
        match (self.delta_v_mps, self.v0_mps) {
            (Some(v), _) | (None, Some(v)) => Ok(v),
            (None, None) => anyhow::bail!("{}: give --v0 (or --delta-v)", self.kind),
        }
    }

    /// Builds the model (module docs of [`crate::commands::synth`] list the
    /// forms each model takes); a parameter out of range is named with its
    /// valid range.
    pub fn build(&self) -> anyhow::Result<Model> {
        let kind = self.kind;
        let v = self.speed()?;
        let err = |e: ModelError| anyhow::anyhow!("{kind} {}: {e}", flag_of(kind, e));
        let extra = |names: &str| anyhow::anyhow!("{kind}: {names}");
        let elements = (self.mass_kg, self.stiffness_n_per_m, self.damper_n_s_per_m);
        match kind {
            ModelKind::Kelvin => {
                let tm = self.tm_s.or(self.duration_s);
                match (self.crush_m, tm, self.damping, self.frequency_hz, elements) {
                    (Some(c), Some(tm), None, None, (None, None, None)) => {
                        Kelvin::from_barrier_test(v, c, tm)
                            .map(Model::from)
                            .map_err(err)
                    }
                    (None, None, Some(z), Some(f), (None, None, None)) => {
                        Kelvin::new(v, z, f).map(Model::from).map_err(err)
                    }
                    (None, None, None, None, (Some(m), Some(k), Some(c))) => {
                        Kelvin::from_elements(v, m, k, c)
                            .map(Model::from)
                            .map_err(err)
                    }
                    _ => Err(extra(
                        "give --crush LEN --tm DUR (its barrier test), --damping Z --frequency FREQ, \
                         or --mass M --stiffness K --damper C",
                    )),
                }
            }
            ModelKind::Maxwell => match (self.damping, self.frequency_hz, elements) {
                (Some(z), Some(f), (None, None, None)) => {
                    Maxwell::new(v, z, f).map(Model::from).map_err(err)
                }
                (None, None, (Some(m), Some(k), Some(c))) => Maxwell::from_elements(v, m, k, c)
                    .map(Model::from)
                    .map_err(err),
                _ => Err(extra(
                    "give --damping Z --frequency FREQ, or --mass M --stiffness K --damper C",
                )),
            },
            ModelKind::StandardSolid => match (
                self.mass_kg,
                self.k1_n_per_m,
                self.k2_n_per_m,
                self.damper_n_s_per_m,
            ) {
                (Some(m), Some(k1), Some(k2), Some(c)) => {
                    StandardSolid::from_elements(v, m, k1, k2, c)
                        .map(Model::from)
                        .map_err(err)
                }
                _ => Err(extra("give --mass M --k1 K --k2 K --damper C")),
            },
            _ => {
                if self.damping.is_some()
                    || self.frequency_hz.is_some()
                    || self.k1_n_per_m.is_some()
                    || self.k2_n_per_m.is_some()
                    || elements != (None, None, None)
                {
                    return Err(extra(
                        "--damping, --frequency, --mass, --stiffness, --k1, --k2 and --damper \
                         are for kelvin, maxwell and standard-solid",
                    ));
                }
                let duration = self.duration_s.or(self.tm_s);
                build_model(kind, v, duration, self.crush_m)
            }
        }
    }
}

/// The command-line flag a model error is about (for the message).
pub fn flag_of(kind: ModelKind, e: ModelError) -> &'static str {
    match e {
        ModelError::Speed => "--v0",
        ModelError::Crush => "--crush",
        ModelError::Duration => "--tm",
        ModelError::DampingRatio => "--damping",
        ModelError::Frequency => "--frequency",
        ModelError::Mass => "--mass",
        ModelError::Stiffness if kind == ModelKind::StandardSolid => "--k1/--k2",
        ModelError::Stiffness => "--stiffness",
        ModelError::DampingCoefficient => "--damper",
        ModelError::KelvinCentroidRatio => "--crush/--tm",
        ModelError::CentroidRatio => "--crush/--duration",
        _ => "parameters",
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

/// Builds a pulse-shape model from a velocity change and a duration and/or
/// crush (the `--delta-v` forms; also used by `check` through
/// [`ModelSpec::build`]).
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
        args.spec.kind,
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

//! One recorded pulse through the very same `rttf-core` evaluator the
//! firmware runs, with the pulse summary and the closed-form estimates.
//!
//! Time zero is the file's time zero: the core is fed from the sample at
//! `t = 0` on (pre-trigger samples are kept for bias removal, filtering and
//! plots, not integrated), so every time in an [`Evaluation`] is seconds from
//! the file's time zero.

use serde::Serialize;

use rttf_core::models::{Esw, PulseModel, SpringMass};
use rttf_core::summary::{ImpactSpeed, PulseSummary, summarize_signed};
use rttf_core::{AccelUnit, Config, ConfigError, Evaluator, FaultCounters, SignConvention};

use crate::filter::{CfcFilter, filter_pulse};
use crate::pulse::{BiasRemoval, RecordedPulse};

/// Most clearances evaluated in one pass: all an evaluator holds (core's).
pub use rttf_core::MAX_CLEARANCES;

/// How a file is evaluated: the options `evaluate`, `batch`, `check` and
/// `replay` share.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalOptions {
    /// Clearances, m (1 to [`MAX_CLEARANCES`]).
    pub clearances_m: Vec<f64>,
    /// Bag inflation time, s.
    pub inflation_s: f64,
    /// CFC filter to apply before evaluation; `None` for none.
    pub cfc: Option<CfcFilter>,
    /// Impact speed, m/s, overriding the file's.
    pub v0_mps: Option<f64>,
    /// Subtract the pre-trigger mean first.
    pub remove_bias: bool,
    /// The sensing algorithm's fire time, s from time zero.
    pub fire_at_s: Option<f64>,
    /// The reference predictor's velocity-change gate, m/s.
    pub fire_gate_mps: f64,
    /// The occupant (`--occupant`): free flight by default; a restraint
    /// makes the core's requirement the belted occupant's, and the report
    /// gains the belted figures beside free flight's.
    pub occupant: crate::occupant_spec::OccupantSpec,
}

impl Default for EvalOptions {
    fn default() -> Self {
        Self {
            clearances_m: vec![f64::from(rttf_core::config::DEFAULT_CLEARANCE_M)],
            inflation_s: f64::from(rttf_core::config::DEFAULT_INFLATION_S),
            cfc: None,
            v0_mps: None,
            remove_bias: false,
            fire_at_s: None,
            fire_gate_mps: f64::from(rttf_core::config::DEFAULT_FIRE_GATE_MPS),
            occupant: crate::occupant_spec::OccupantSpec::Unbelted,
        }
    }
}

/// What a file command reads and how it evaluates it: the plain options
/// `cli.rs` builds from the command line (the commands know no clap).
#[derive(Clone, Debug, Default)]
pub struct EvalPlan {
    /// How each record is evaluated.
    pub options: EvalOptions,
    /// How each file is read (channel, vehicle, padding).
    pub read: crate::input::ReadOptions,
    /// `--vehicle all`: each vehicle of a test is its own result.
    pub every_vehicle: bool,
}

impl EvalPlan {
    /// The reader options for each result `file` gives: one, or with
    /// [`EvalPlan::every_vehicle`] one per vehicle of the test
    /// ([`crate::input::vehicles`]).
    pub fn read_options_for(
        &self,
        file: &std::path::Path,
    ) -> Result<Vec<crate::input::ReadOptions>, crate::input::InputError> {
        if !self.every_vehicle {
            return Ok(vec![self.read.clone()]);
        }
        Ok(crate::input::vehicles(file)?
            .into_iter()
            .map(|v| crate::input::ReadOptions {
                vehicle: v,
                ..self.read.clone()
            })
            .collect())
    }

    /// What to read for each result: a file and its reader options, one
    /// per file, or one per vehicle (a file whose vehicles cannot be listed
    /// gives its error in place of options).
    pub fn jobs<'a>(
        &self,
        files: &'a [std::path::PathBuf],
    ) -> Vec<(
        &'a std::path::Path,
        Result<crate::input::ReadOptions, crate::input::InputError>,
    )> {
        let mut jobs = Vec::new();
        for file in files {
            match self.read_options_for(file) {
                Ok(reads) => jobs.extend(reads.into_iter().map(|r| (file.as_path(), Ok(r)))),
                Err(e) => jobs.push((file.as_path(), Err(e))),
            }
        }
        jobs
    }
}

/// Where the impact speed came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum V0Source {
    /// `--v0` on the command line.
    Option,
    /// The file's metadata (ISO-MME test object velocity, EV5 closing speed,
    /// CSV `# v0_mps:`).
    File,
    /// The file's `v0`, which the file itself says was guessed (CSV
    /// `# v0_source: guess`, which `scale` writes when its record had no
    /// impact speed).
    FileGuess,
    /// The largest velocity change of the record: overestimates `v0` when
    /// the vehicle rebounds (docs/method.md section 1).
    MaxDeltaV,
}

impl V0Source {
    /// Whether `v0` is a guess (not a measured or given impact speed).
    pub fn is_guess(self) -> bool {
        matches!(self, Self::FileGuess | Self::MaxDeltaV)
    }

    /// Where it came from, in words (the reports' text).
    pub fn describe(self) -> &'static str {
        match self {
            Self::Option => "from --v0",
            Self::File => "from the file",
            Self::FileGuess => "from the file, which says it was guessed",
            Self::MaxDeltaV => "taken as the largest velocity change",
        }
    }
}

/// The impact speed's rule, the one every command follows
/// (docs/cli.md, "Units, signs and time"): `--v0`, else the file's (marked
/// a guess where the file says it was one), else the record's largest
/// velocity change, a guess. `Err(())` is the last case: the caller takes
/// the largest `dv` from the summary ([`ImpactSpeed::LargestDeltaV`]).
#[allow(clippy::result_unit_err)]
pub fn resolve_v0(
    option: Option<f64>,
    file: Option<f64>,
    file_guessed: bool,
) -> Result<(f64, V0Source), ()> {
    match (option, file) {
        (Some(v), _) => Ok((v, V0Source::Option)),
        (None, Some(v)) if file_guessed => Ok((v, V0Source::FileGuess)),
        (None, Some(v)) => Ok((v, V0Source::File)),
        (None, None) => Err(()),
    }
}

/// The warning every command gives when `v0` is a guess, `None` when it
/// is not.
pub fn v0_guess_warning(v0: f64, source: V0Source) -> Option<String> {
    match source {
        V0Source::Option | V0Source::File => None,
        V0Source::FileGuess => Some(format!(
            "the file's impact speed, {v0:.3} m/s, was itself guessed (the file says so): give the test's --v0"
        )),
        V0Source::MaxDeltaV => Some(format!(
            "no impact speed in the file or --v0: using the largest velocity change, {v0:.3} m/s, \
             which overestimates v0 if the vehicle rebounds: give the test's --v0"
        )),
    }
}

/// Evaluation errors: they name the file.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// The options cannot configure the core.
    #[error("{file}: {what}")]
    Config {
        /// The file.
        file: String,
        /// What is wrong.
        what: String,
    },
    /// The record has no sample at time zero.
    #[error("{file}: no sample at time zero (record from {t0:.6} s to {t_end:.6} s)")]
    NoTimeZero {
        /// The file.
        file: String,
        /// First sample time, s.
        t0: f64,
        /// Last sample time, s.
        t_end: f64,
    },
}

/// A closed-form model's estimate for one clearance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModelEstimate {
    /// Time to the clearance, s; `None` when the model never reaches it.
    pub t_clearance_s: Option<f64>,
    /// `t_clearance - inflation`, s.
    pub rttf_s: Option<f64>,
    /// Model minus streamed time to clearance, s.
    pub difference_s: Option<f64>,
}

/// The sine (spring-mass) and ESW models fitted to the record's `v0` and
/// dynamic crush `c`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ClosedForm {
    /// Spring-mass model `x = (v0/w) sin(wt)`, `w = v0/c`.
    pub sine: ModelEstimate,
    /// Equivalent square wave `A = v0^2 / (2c)`.
    pub esw: ModelEstimate,
}

/// Results for one clearance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ClearanceReport {
    /// Clearance, m.
    pub clearance_m: f64,
    /// Streamed time the unbelted occupant's travel reaches it, s.
    pub t_clearance_s: Option<f64>,
    /// Required time to fire, s (negative: too late even at time zero).
    pub rttf_s: Option<f64>,
    /// Step (sample index from time zero) at which the RTTF became known.
    pub rttf_known_step: Option<u32>,
    /// Step of the reference predictor's fire-required flag.
    pub fire_required_step: Option<u32>,
    /// Time of that flag, s.
    pub fire_required_s: Option<f64>,
    /// `rttf - fire time` of `--fire-at`, s (negative: late).
    pub margin_s: Option<f64>,
    /// The occupant's velocity relative to the vehicle when it reaches the
    /// clearance, `V* = dv(t_clearance)`, m/s (chapter 4.3).
    pub v_contact_mps: Option<f64>,
    /// `V* / v0`: below 1 only when the clearance is less than the dynamic
    /// crush (the ridedown existence criterion `delta < c`; for an ESW
    /// `V*/v0 = sqrt(delta/c)`).
    pub v_contact_ratio: Option<f64>,
    /// `delta / c`, the clearance over the dynamic crush.
    pub clearance_crush_ratio: Option<f64>,
    /// Closed-form estimates.
    pub closed_form: ClosedForm,
    /// The belted occupant's crossing, with `--occupant` other than
    /// `unbelted` (its keys are absent otherwise).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub belted: Option<BeltedClearance>,
}

/// The belted occupant at one clearance (the core's requirement when a
/// restraint is configured; docs/core.md "The occupant").
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BeltedClearance {
    /// Time the belted occupant's travel reaches the clearance, s; `None`
    /// when it never does in the record.
    pub t_belted_s: Option<f64>,
    /// Its required time to fire, `t_belted - inflation`, s (the core's).
    pub rttf_belted_s: Option<f64>,
    /// Step at which it became known.
    pub rttf_belted_known_step: Option<u32>,
    /// `rttf_belted - fire time` of `--fire-at`, s (negative: late).
    pub margin_belted_s: Option<f64>,
    /// The belted occupant's velocity relative to the vehicle then, m/s
    /// (the speed it meets the bag at).
    pub contact_velocity_mps: Option<f64>,
}

/// The belted occupant over the record, with `--occupant` other than
/// `unbelted`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OccupantReport {
    /// `belted`, or `dummy:SEAT:SEGMENT` for a restraint identified from
    /// the test's dummy.
    pub model: String,
    /// Restraint slack, m (`null` for an infinite slack).
    pub slack_m: Option<f64>,
    /// Restraint natural frequency, Hz.
    pub frequency_hz: f64,
    /// Restraint damping ratio.
    pub damping: f64,
    /// Time the slack is first taken up, s; `None` if never.
    pub t_contact_s: Option<f64>,
    /// Peak occupant deceleration (the model's chest x deceleration),
    /// m/s^2, at the samples and switch instants.
    pub peak_decel_mps2: f64,
    /// Its time, s.
    pub t_peak_s: f64,
    /// Ridedown efficiency `integral a_o v dt / (v0^2 / 2)` over the record.
    pub ridedown_efficiency: Option<f64>,
    /// For `dummy:`, the identification the restraint came from (channels,
    /// fit window, residual, standard errors), for the review page; not in
    /// the JSON (`rttf-sim occupant` prints it).
    #[serde(skip)]
    pub identification: Option<Box<crate::occupant::OccupantReport>>,
}

/// Everything `evaluate` reports for one file (SI units, times from the
/// file's time zero). The JSON form of this struct is the contract other
/// tools rely on: keys are never renamed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Evaluation {
    /// The file, as given.
    pub file: String,
    /// The channel evaluated.
    pub channel: String,
    /// What the file says the channel is (EV5 `INSCOM`, ISO-MME channel
    /// name); `null` where it says nothing.
    pub channel_description: Option<String>,
    /// Where the vehicle-pulse rule found the channel (`vehicle-cg`,
    /// `rear-seat-crossmember`, `occupant-compartment`); `null` when it was
    /// asked for or the file has one.
    pub channel_place: Option<crate::pulse::Place>,
    /// The vehicle (EV5 `VEHNO`, ISO-MME test object), where the file says.
    pub vehicle: Option<u32>,
    /// Samples in the record (pre-trigger included).
    pub samples: usize,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Time of the first sample, s.
    pub t_first_s: f64,
    /// Time of the last sample, s.
    pub t_last_s: f64,
    /// CFC filter applied here (`none`, `cfc60`, `iso6487-cfc180`, ...).
    pub filter: String,
    /// Impact speed used, m/s.
    pub v0_mps: f64,
    /// Where it came from.
    pub v0_source: V0Source,
    /// Largest velocity change, m/s.
    pub delta_v_mps: f64,
    /// Time of the largest velocity change, s.
    pub t_delta_v_s: f64,
    /// Dynamic crush `c`, m; `None` when the vehicle never comes to rest.
    pub dynamic_crush_m: Option<f64>,
    /// Time of dynamic crush `tm`, s.
    pub t_dynamic_crush_s: Option<f64>,
    /// Centroid time `tc = c / v0`, s.
    pub t_centroid_s: Option<f64>,
    /// `tc / tm`.
    pub centroid_ratio: Option<f64>,
    /// Occupant load criterion, g; `None` when the record ends first.
    pub olc_g: Option<f64>,
    /// Peak deceleration, m/s^2 (positive slowing).
    pub peak_decel_mps2: f64,
    /// Time of the peak deceleration, s.
    pub t_peak_decel_s: f64,
    /// Rebound velocity, `max dv - v0` (0 without rebound), m/s.
    pub rebound_velocity_mps: f64,
    /// Coefficient of restitution `e = rebound velocity / v0`.
    pub restitution: f64,
    /// Mean deceleration `v0 / tm` (the equivalent square wave's level),
    /// m/s^2; `None` when the vehicle never comes to rest.
    pub mean_decel_mps2: Option<f64>,
    /// Static (residual) crush, m, where the file states it.
    pub static_crush_m: Option<f64>,
    /// Inflation time, s.
    pub inflation_s: f64,
    /// `--fire-at`, s.
    pub fire_at_s: Option<f64>,
    /// Per clearance.
    pub clearances: Vec<ClearanceReport>,
    /// Input faults the core counted (its own counters: NaN, infinite,
    /// saturated samples, gaps and the samples missing in them).
    pub faults: FaultCounters,
    /// Whether a fault touched the result.
    pub degraded: bool,
    /// Things the user should know (`v0` guessed, bias, ...).
    pub warnings: Vec<String>,
    /// The test's number or name, where the file says (EV5 and TSV: the
    /// NHTSA test number; CSV: a `# test:` line).
    pub test: Option<String>,
    /// The test's title, where the file says (EV5 `TITLE`).
    pub title: Option<String>,
    /// The peak deceleration of the record before the evaluation's filter
    /// (as recorded, bias removed when asked), from time zero.
    pub peak_decel_unfiltered: crate::quality::Peak,
    /// The peak deceleration at CFC 60 (SAE J211 practice), whatever filter
    /// the evaluation used; `None` when CFC 60 cannot run at the rate.
    pub peak_decel_cfc60: Option<crate::quality::Peak>,
    /// The filter the file says was applied before (`none` when it says
    /// nothing).
    pub file_filter: String,
    /// Pre-trigger samples (`t < 0`), the bias window of `--remove-bias`.
    pub pre_trigger_samples: usize,
    /// Whether their mean was subtracted (`--remove-bias`).
    pub bias_removed: bool,
    /// The trailing zero padding the reader cut.
    pub padding_cut: Option<crate::pulse::PaddingCut>,
    /// The redundant partner of the channel (its `--channel` selector),
    /// which [`evaluate_file`] compares with it.
    pub redundant_channel: Option<String>,
    /// Data-quality flags ([`crate::quality`]).
    pub quality: Vec<crate::quality::Flag>,
    /// The belted occupant, with `--occupant` other than `unbelted` (the key
    /// is absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub occupant: Option<OccupantReport>,
}

/// Kinematic traces from time zero, for plots (SI units).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Traces {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Acceleration as evaluated (filtered), g, SAE J211 sign.
    pub accel_g: Vec<f64>,
    /// Deceleration as the core conditioned it (non-finite samples held,
    /// saturated ones clipped), m/s^2, positive slowing.
    pub decel_mps2: Vec<f64>,
    /// Velocity change, m/s.
    pub delta_v_mps: Vec<f64>,
    /// Occupant travel (sled displacement), m.
    pub travel_m: Vec<f64>,
    /// The belted occupant's travel relative to the vehicle, m, as the
    /// core's restrained occupant integrates it in the same pass; empty
    /// without `--occupant` (free flight).
    pub belted_travel_m: Vec<f64>,
    /// Vehicle displacement (crush), m.
    pub crush_m: Vec<f64>,
    /// The samples as evaluated, filtered at CFC 60 (SAE J211 practice for
    /// a vehicle pulse), g; empty where CFC 60 cannot run at the rate.
    pub accel_cfc60_g: Vec<f64>,
}

/// The name of a filter choice as reports print it: `none`, `CFC 180`,
/// `CFC 180 (ISO 6487)`.
pub fn filter_name(filter: Option<CfcFilter>) -> String {
    match filter {
        None => "none".to_string(),
        Some(f) => {
            let iso = matches!(f.variant, rttf_core::cfc::CfcVariant::Iso6487);
            format!("{}{}", f.class, if iso { " (ISO 6487)" } else { "" })
        }
    }
}

/// Reads the pulse at `path` as the user named it: reports name `path`
/// (an ISO-MME `.mme` or EV5 header), not the channel file read through it.
pub fn load(
    path: &std::path::Path,
    read: &crate::input::ReadOptions,
) -> Result<RecordedPulse, crate::input::InputError> {
    let mut pulse = crate::input::read_pulse(path, read)?;
    pulse.source = path.to_path_buf();
    Ok(pulse)
}

/// Evaluates `pulse` (consumed: it is filtered in place).
pub fn evaluate(pulse: RecordedPulse, options: &EvalOptions) -> Result<Evaluation, EvalError> {
    evaluate_with_traces(pulse, options, false).map(|(e, _)| e)
}

fn config_error(file: &str, what: impl Into<String>) -> EvalError {
    EvalError::Config {
        file: file.to_string(),
        what: what.into(),
    }
}

/// A pulse made ready for the core: bias removed and filtered as asked,
/// the impact speed settled, the summary taken and the core configured.
/// [`evaluate_with_traces`] and `replay` both start from here, so the host
/// and a device see the very same samples and configuration.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The file, as given.
    pub file: String,
    /// The pulse, filtered.
    pub pulse: RecordedPulse,
    /// Index of the sample at time zero.
    pub zero: usize,
    /// Warnings so far.
    pub warnings: Vec<String>,
    /// Impact speed, m/s.
    pub v0: f64,
    /// Where it came from.
    pub v0_source: V0Source,
    /// Pulse summary from time zero.
    pub summary: PulseSummary,
    /// The core's configuration (samples in m/s^2, SAE J211).
    pub config: Config<MAX_CLEARANCES>,
    /// Step of `--fire-at`.
    pub fire_step: Option<usize>,
    /// What was measured on the record as read (quality flags, peaks).
    pub raw: crate::quality::RawFacts,
    /// For `--occupant dummy:`, the identification the restraint in
    /// `config` came from.
    pub identification: Option<Box<crate::occupant::OccupantReport>>,
}

impl Prepared {
    /// The samples the core is fed: from time zero, m/s^2, as `f32`.
    pub fn stream(&self) -> Vec<f32> {
        self.pulse.samples_mps2[self.zero..]
            .iter()
            .map(|&a| a as f32)
            .collect()
    }
}

/// Prepares `pulse` for the core (see [`Prepared`]).
pub fn prepare(mut pulse: RecordedPulse, options: &EvalOptions) -> Result<Prepared, EvalError> {
    let file = pulse.source.display().to_string();
    let mut warnings = std::mem::take(&mut pulse.warnings);
    // Evaluated at CFC 60 with the bias kept, the evaluation's filter pass
    // is the quality measures' CFC 60 pass: it runs once, and the CFC 60
    // peak is taken on its output below.
    let at_cfc60 = !options.remove_bias
        && options.cfc == Some(CfcFilter::j211(rttf_core::cfc::CfcClass::Cfc60));
    let mut raw = if at_cfc60 {
        crate::quality::RawFacts::measure_but_cfc60(&pulse, false)
    } else {
        crate::quality::RawFacts::measure(&pulse, options.remove_bias)
    };
    if options.remove_bias {
        match pulse.remove_bias_pre_trigger() {
            BiasRemoval::Removed { bias_mps2, samples } => warnings.push(format!(
                "removed a bias of {:.4} g (mean of {samples} pre-trigger samples)",
                bias_mps2 / rttf_core::units::G0
            )),
            BiasRemoval::NoPreTrigger => {
                warnings.push("no pre-trigger samples: bias not removed".into());
            }
        }
    }
    if let Some(w) = options.cfc.and_then(|f| f.class_warning()) {
        warnings.push(w);
    }
    let period = pulse.sample_period_s;
    filter_pulse(&mut pulse, options.cfc).map_err(|e| {
        let text = options
            .cfc
            .map_or_else(|| e.to_string(), |f| f.error_text(period, e));
        config_error(&file, text)
    })?;
    let pulse_v0 = pulse.v0_mps;
    let zero = pulse
        .index_of_time_zero()
        .ok_or_else(|| EvalError::NoTimeZero {
            file: file.clone(),
            t0: pulse.t0_s,
            t_end: pulse.t_end_s(),
        })?;
    let period = pulse.sample_period_s;
    if at_cfc60 {
        raw.cfc60 = Some(crate::quality::Peak::of(
            &pulse.samples_mps2[zero..],
            period,
        ));
    }
    let stream_len = pulse.samples_mps2.len() - zero;
    // The summary reads the record as recorded (SAE J211 accelerations).
    let accel = &pulse.samples_mps2[zero..];

    // Impact speed: the one rule (resolve_v0); the largest velocity change
    // is found in the summary's own pass.
    let given = resolve_v0(options.v0_mps, pulse_v0, pulse.v0_guessed).ok();
    let impact = match given {
        Some((v, _)) if v > 0.0 => ImpactSpeed::Known(v),
        Some(_) => ImpactSpeed::Unknown,
        None => ImpactSpeed::LargestDeltaV,
    };
    let summary = summarize_signed(accel, SignConvention::SaeJ211, period, impact);
    let summary: PulseSummary = summary.map_err(|e| config_error(&file, e.to_string()))?;
    let (v0, v0_source) = given.unwrap_or((summary.max_delta_v_mps, V0Source::MaxDeltaV));
    warnings.extend(v0_guess_warning(v0, v0_source));

    // The streaming core: the whole record is one event.
    let duration = (stream_len as f64 * period) as f32 + 1.0;
    let clearances: Vec<f32> = options.clearances_m.iter().map(|&c| c as f32).collect();
    let mut config = Config::<MAX_CLEARANCES>::new(period as f32)
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_clearances(&clearances)
        .with_inflation(options.inflation_s as f32)
        .with_fire_gate(options.fire_gate_mps as f32)
        .with_event_end(duration.min(60.0), duration.min(60.0));
    if v0 > 0.0 {
        config = config.with_impact_speed(v0 as f32);
    }
    // `dummy:` is identified once: its restraint for the core, its fit
    // for the report's provenance.
    let identified = options
        .occupant
        .identification(&pulse.source)
        .transpose()
        .map_err(|e| config_error(&file, e))?;
    let restraint = match &identified {
        Some(id) => Some(id.restraint),
        None => options
            .occupant
            .resolve(&pulse.source)
            .map_err(|e| config_error(&file, e))?,
    };
    config = config.with_occupant(restraint);
    // The clearance count is checked here, by core, with every other field.
    config.validate().map_err(|e| {
        let what = match e {
            ConfigError::Clearance | ConfigError::TooManyClearances => {
                format!("{e}; {} given", options.clearances_m.len())
            }
            _ => e.to_string(),
        };
        config_error(&file, what)
    })?;
    let fire_step = options
        .fire_at_s
        .map(|t| (t / period - 1e-9).ceil().max(0.0) as usize);
    Ok(Prepared {
        file,
        pulse,
        zero,
        warnings,
        v0,
        v0_source,
        summary,
        config,
        fire_step,
        raw,
        identification: identified.map(|id| Box::new(id.report)),
    })
}

/// A parameter held as `f32` by the core, as the `f64` of its shortest
/// decimal (`7.8`, not `7.800000190734863`): the value as it was given.
pub(crate) fn as_written(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(f64::from(x))
}

/// Evaluates `pulse`, and returns the traces too when `traces` is set.
pub fn evaluate_with_traces(
    pulse: RecordedPulse,
    options: &EvalOptions,
    traces: bool,
) -> Result<(Evaluation, Traces), EvalError> {
    let Prepared {
        file,
        pulse,
        zero,
        mut warnings,
        v0,
        v0_source,
        summary,
        config,
        fire_step,
        raw,
        identification,
    } = prepare(pulse, options)?;
    let period = pulse.sample_period_s;
    let stream = &pulse.samples_mps2[zero..];
    let clearances = config.clearances().to_vec();
    let mut tr = Traces::default();
    if traces {
        let cfc60 = CfcFilter::j211(rttf_core::cfc::CfcClass::Cfc60);
        if let Ok(f) = crate::filter::filter_phaseless(&pulse.samples_mps2, period, cfc60) {
            tr.accel_cfc60_g = f[zero..].iter().map(|a| a / rttf_core::units::G0).collect();
        }
    }
    let mut ev = Evaluator::new(&config).map_err(|e| config_error(&file, e.to_string()))?;
    if traces {
        for (i, &a) in stream.iter().enumerate() {
            ev.step(a as f32);
            if fire_step == Some(i) {
                ev.command_fire();
            }
            let k = ev.kinematics();
            tr.t_s.push(pulse.time_of(zero + i));
            tr.accel_g.push(a / rttf_core::units::G0);
            tr.decel_mps2.push(f64::from(k.decel));
            tr.delta_v_mps.push(f64::from(k.delta_v));
            tr.travel_m.push(f64::from(k.travel));
            if let Some(o) = ev.occupant() {
                tr.belted_travel_m.push(f64::from(o.travel()));
            }
            tr.crush_m
                .push(ev.vehicle_displacement().map_or(f64::NAN, f64::from));
        }
    } else {
        // Blocks (bit-identical to single steps, faster) through a small
        // buffer, cut after the fire command's sample.
        let cut = fire_step.map_or(stream.len(), |n| (n + 1).min(stream.len()));
        let (head, tail) = stream.split_at(cut);
        let mut buf = [0.0_f32; 256];
        let mut feed = |ev: &mut Evaluator<MAX_CLEARANCES>, part: &[f64]| {
            for chunk in part.chunks(buf.len()) {
                for (b, &a) in buf.iter_mut().zip(chunk) {
                    *b = a as f32;
                }
                ev.step_block(&buf[..chunk.len()]);
            }
        };
        feed(&mut ev, head);
        if fire_step.is_some_and(|n| n < stream.len()) {
            ev.command_fire();
        }
        feed(&mut ev, tail);
    }
    if let Some(t) = options.fire_at_s
        && fire_step.is_some_and(|n| n >= stream.len())
    {
        warnings.push(format!(
            "--fire-at {} s is after the end of the record",
            crate::quantity::readable(t)
        ));
    }

    // The fire command's time as the core computes a margin (`f32`), so
    // that free flight's margin is the core's own without a restraint.
    let fire_s = ev.fire_step().map(|n| n as f32 * ev.sample_period_s());
    let margin =
        |rttf: Option<f32>, fire: Option<f32>| rttf.zip(fire).map(|(r, f)| f64::from(r - f));
    let occupant = match (ev.occupant(), config.occupant) {
        (Some(o), Some(r)) => Some(OccupantReport {
            model: options.occupant.model_name().unwrap_or_default(),
            slack_m: Some(as_written(r.slack_m())).filter(|s| s.is_finite()),
            frequency_hz: as_written(r.frequency_hz()),
            damping: as_written(r.damping()),
            t_contact_s: o.contact().map(|c| f64::from(c.t_s)),
            peak_decel_mps2: f64::from(o.peak_decel().value),
            t_peak_s: f64::from(o.peak_decel().t_s),
            ridedown_efficiency: o.ridedown_efficiency().map(f64::from),
            identification,
        }),
        _ => None,
    };
    let models = summary
        .dynamic_crush_m
        .map(|c| (SpringMass::new(v0, c).ok(), Esw::new(v0, c).ok()));
    let inflation = options.inflation_s;
    // Clearances are reported as asked (f64), not as their f32 in the core.
    let clearances = (0..clearances.len())
        .filter_map(|i| Some((options.clearances_m[i], ev.clearance(i)?)))
        .map(|(asked, r)| {
            // The free flight's figures, whatever the occupant: the core's
            // requirement is the belted occupant's when one is configured.
            let t = r.free_flight_t_s.map(f64::from);
            let estimate = |m: Option<&dyn PulseModel>| {
                let tm = m.and_then(|m| m.time_to_travel(asked));
                ModelEstimate {
                    t_clearance_s: tm,
                    rttf_s: tm.map(|x| x - inflation),
                    difference_s: tm.zip(t).map(|(a, b)| a - b),
                }
            };
            let (sine, esw) = match &models {
                Some((s, e)) => (
                    estimate(s.as_ref().map(|m| m as &dyn PulseModel)),
                    estimate(e.as_ref().map(|m| m as &dyn PulseModel)),
                ),
                None => (estimate(None), estimate(None)),
            };
            let v_contact = t.and_then(|t| {
                rttf_core::summary::delta_v_at(stream, SignConvention::SaeJ211, period, t)
            });
            ClearanceReport {
                v_contact_mps: v_contact,
                v_contact_ratio: v_contact.map(|v| v / v0),
                clearance_crush_ratio: summary.dynamic_crush_m.map(|c| asked / c),
                clearance_m: asked,
                t_clearance_s: t,
                // The product's answer is the core's own (f32) RTTF, as the
                // firmware computes it; `check --closed-form` holds it to the
                // f64 closed form of the record.
                rttf_s: r.free_flight_rttf_s.map(f64::from),
                rttf_known_step: r.free_flight_known_step,
                fire_required_step: r.fire_required_step,
                fire_required_s: r.fire_required_step.map(|n| f64::from(n) * period),
                margin_s: margin(r.free_flight_rttf_s, fire_s),
                closed_form: ClosedForm { sine, esw },
                belted: config.occupant.map(|_| BeltedClearance {
                    t_belted_s: r.t_clearance_s.map(f64::from),
                    rttf_belted_s: r.rttf_s.map(f64::from),
                    rttf_belted_known_step: r.known_step,
                    margin_belted_s: r.margin_s.map(f64::from),
                    contact_velocity_mps: r.contact_velocity_mps.map(f64::from),
                }),
            }
        })
        .collect();

    let evaluation = Evaluation {
        file,
        channel: pulse.channel.clone(),
        channel_description: Some(pulse.channel_description.clone()).filter(|d| !d.is_empty()),
        channel_place: pulse.channel_place,
        vehicle: pulse.vehicle,
        samples: pulse.len(),
        sample_rate_hz: pulse.sample_rate_hz(),
        t_first_s: pulse.t0_s,
        t_last_s: pulse.t_end_s(),
        filter: filter_name(options.cfc),
        v0_mps: v0,
        v0_source,
        delta_v_mps: summary.max_delta_v_mps,
        t_delta_v_s: summary.t_max_delta_v_s,
        dynamic_crush_m: summary.dynamic_crush_m,
        t_dynamic_crush_s: summary.t_dynamic_crush_s,
        t_centroid_s: summary.t_centroid_s,
        centroid_ratio: summary.centroid_ratio,
        olc_g: summary.olc.map(|o| o.olc_g()),
        peak_decel_mps2: summary.peak_decel_mps2,
        t_peak_decel_s: summary.t_peak_decel_s,
        rebound_velocity_mps: (summary.max_delta_v_mps - v0).max(0.0),
        restitution: (summary.max_delta_v_mps - v0).max(0.0) / v0,
        mean_decel_mps2: summary.t_dynamic_crush_s.map(|tm| v0 / tm),
        static_crush_m: pulse.static_crush_m,
        inflation_s: inflation,
        fire_at_s: options.fire_at_s,
        clearances,
        faults: *ev.faults(),
        degraded: ev.degraded(),
        warnings,
        test: pulse.meta("test").map(str::to_owned),
        title: pulse.meta("TEST.TITLE").map(str::to_owned),
        peak_decel_unfiltered: raw.unfiltered,
        peak_decel_cfc60: raw.cfc60,
        file_filter: raw
            .file_cfc
            .map_or_else(|| "none".to_string(), |c| c.to_string()),
        pre_trigger_samples: raw.pre_trigger_samples,
        bias_removed: options.remove_bias && raw.pre_trigger_samples > 0,
        padding_cut: pulse.padding_cut,
        redundant_channel: pulse.redundant_channel.clone(),
        quality: Vec::new(),
        occupant,
    };
    let mut evaluation = evaluation;
    evaluation.quality =
        crate::quality::flags(&raw, &pulse, zero, &evaluation, options.remove_bias);
    Ok((evaluation, tr))
}

/// Reads and evaluates `path` as [`load`] and [`evaluate_with_traces`] do,
/// then compares a primary channel the rule chose with its redundant
/// partner (the quality flags of [`crate::quality::redundant`]); a partner
/// that cannot be read or evaluated is a warning, not a failure.
pub fn evaluate_file(
    path: &std::path::Path,
    read: &crate::input::ReadOptions,
    options: &EvalOptions,
    traces: bool,
) -> anyhow::Result<(Evaluation, Traces)> {
    let (mut e, tr) = evaluate_with_traces(load(path, read)?, options, traces)?;
    compare_redundant(&mut e, path, read, options);
    Ok((e, tr))
}

/// Adds the primary/redundant channel comparison to `e`, the evaluation of
/// the channel that `read` chose in the test at `path`, where the test has
/// a redundant partner (`e.redundant_channel`): the partner is read with
/// the same options, evaluated, and compared (`quality::redundant`). A
/// partner that cannot be read or evaluated is a warning, never an error.
/// `evaluate_file` calls it; so does the Python package for a pulse read
/// from a file, so that both carry the same flags.
pub fn compare_redundant(
    e: &mut Evaluation,
    path: &std::path::Path,
    read: &crate::input::ReadOptions,
    options: &EvalOptions,
) {
    if let Some(partner) = e.redundant_channel.clone() {
        let read = crate::input::ReadOptions {
            channel: Some(partner.clone()),
            ..read.clone()
        };
        let other = load(path, &read)
            .map_err(anyhow::Error::from)
            .and_then(|p| Ok(evaluate(p, options)?));
        match other {
            Ok(r) => e.quality.extend(crate::quality::redundant(e, &r)),
            Err(err) => e.warnings.push(format!(
                "the redundant channel {partner} could not be compared: {err}"
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quality::RawFacts;
    use rttf_core::cfc::CfcClass;

    /// A 120 ms halfsine of 25 g at 10 kHz with 20 ms of pre-trigger and a
    /// deterministic ripple (so that filtering changes the peak).
    fn pulse() -> RecordedPulse {
        let h = 1e-4;
        let samples = (0..2000)
            .map(|i| {
                let t = -0.02 + f64::from(i) * h;
                let crash = if (0.0..0.12).contains(&t) {
                    -25.0 * (std::f64::consts::PI * t / 0.12).sin()
                } else {
                    0.0
                };
                (crash + 0.2 + 3.0 * (f64::from(i) * 1.3).sin()) * rttf_core::units::G0
            })
            .collect();
        let mut p = RecordedPulse::new("p.csv", "a", h, -0.02, samples, crate::RecordedUnit::G);
        p.v0_mps = Some(15.0);
        p
    }

    #[test]
    fn cfc60_peak_is_the_quality_pass_whatever_the_evaluation_filter() {
        let p = pulse();
        let at = |cfc, remove_bias| {
            let options = EvalOptions {
                cfc,
                remove_bias,
                ..EvalOptions::default()
            };
            evaluate(p.clone(), &options).unwrap().peak_decel_cfc60
        };
        for remove_bias in [false, true] {
            let measured = RawFacts::measure(&p, remove_bias).cfc60;
            assert!(measured.is_some_and(|m| m.decel_mps2 > 20.0 * rttf_core::units::G0));
            // Bit for bit: at CFC 60 without bias removal the evaluation's
            // own pass gives it, otherwise the quality measures' pass.
            for cfc in [None, Some(CfcClass::Cfc60), Some(CfcClass::Cfc180)] {
                assert_eq!(
                    at(cfc.map(CfcFilter::j211), remove_bias),
                    measured,
                    "{cfc:?}"
                );
            }
        }
        // The peak of the record evaluated at CFC 60 is that peak.
        let options = EvalOptions {
            cfc: Some(CfcFilter::j211(CfcClass::Cfc60)),
            ..EvalOptions::default()
        };
        let e = evaluate(p.clone(), &options).unwrap();
        let c60 = e.peak_decel_cfc60.unwrap();
        assert_eq!(e.peak_decel_mps2, c60.decel_mps2);
        assert_eq!(e.t_peak_decel_s, c60.t_s);
    }
}

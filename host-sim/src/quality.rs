//! Data-quality flags: what looks wrong in a record, computed once here and
//! carried by every output (`evaluate --format json` as `quality`, `batch`
//! counts them, the review report shows them).
//!
//! Each flag is a [`Code`] with a documented threshold ([`Code::threshold`],
//! in the unit of [`Code::unit`]); a flag carries the measured value beside
//! it. Values and thresholds are SI (m/s^2, s, m, m/s) or plain ratios.
//!
//! | code | severity | raised when |
//! |---|---|---|
//! | `pre_trigger_offset` | warning | the mean of the pre-trigger samples exceeds 0.1 g in magnitude and `--remove-bias` was not given |
//! | `crush_below_static` | error | the dynamic crush is below the file's static (residual) crush: impossible, integration drift or a wrong `v0` |
//! | `crush_beyond_bound` | warning | the dynamic crush exceeds 1.5 m |
//! | `rebound_beyond_bound` | warning | the restitution `e` exceeds 1.01: the vehicle would leave faster than it came (drift, or a wrong `v0`) |
//! | `saturation` | warning | the record's extreme value repeats in 3 or more consecutive samples (a flat top) |
//! | `redundant_dv` | warning | the redundant channel's largest velocity change differs by more than 0.3 m/s |
//! | `redundant_t_clearance` | warning | the redundant channel's time to the first clearance differs by more than 0.5 ms (or only one reaches it) |
//! | `non_uniform_time` | warning | a time step deviates from the sample period by more than 0.1 % (readers reject 1 %) |
//! | `padding_cut` | info | trailing zero padding (a run of at least 5 ms of exact zeros) was cut |
//! | `unfiltered_peak` | warning | the unfiltered peak deceleration exceeds 1.5 times the CFC 60 peak (not raised when the record is evaluated at CFC 60 or below, or says it was filtered so) |
//! | `record_too_short` | error | the dynamic crush is at the record's last samples (within 1.5 periods of its end), or the record ends before both `tm` and the clearance |
//! | `velocity_drop` | warning | the velocity change falls by more than 1 m/s within 10 ms |
//! | `channel_not_vehicle` | error | the channel asked for with `--channel` is one the vehicle-pulse rule never chooses (a dummy, a load cell, a crush-zone channel) |
//! | `struck_vehicle` | error | the file gives the vehicle an impact speed of 0 (the struck vehicle of a vehicle-to-vehicle test) and `v0` was guessed: crush, `tm`, `tc`, `e` and OLC mean nothing |

use serde::Serialize;

use rttf_core::units::G0;

use crate::evaluate::{Evaluation, V0Source};
use crate::pulse::RecordedPulse;

/// How much a flag matters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    /// Worth knowing; the result stands.
    Info,
    /// The result may be wrong; look at the data.
    Warning,
    /// The result, or part of it, means nothing as it stands.
    Error,
}

impl Severity {
    /// The name JSON and reports use.
    pub const fn name(self) -> &'static str {
        match self {
            Severity::Info => "info",
            Severity::Warning => "warning",
            Severity::Error => "error",
        }
    }
}

/// The unit of a flag's value and threshold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Unit {
    /// m/s^2.
    #[serde(rename = "m/s^2")]
    Mps2,
    /// s.
    #[serde(rename = "s")]
    Second,
    /// m.
    #[serde(rename = "m")]
    Metre,
    /// m/s.
    #[serde(rename = "m/s")]
    Mps,
    /// A ratio or a count (no unit).
    #[serde(rename = "1")]
    One,
}

/// The flags, one code each (the table in the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Code {
    /// Pre-trigger mean beyond [`PRE_TRIGGER_OFFSET_MPS2`].
    PreTriggerOffset,
    /// Dynamic crush below the static crush.
    CrushBelowStatic,
    /// Dynamic crush beyond [`CRUSH_BOUND_M`].
    CrushBeyondBound,
    /// Restitution beyond [`RESTITUTION_BOUND`].
    ReboundBeyondBound,
    /// A flat top: the extreme value in [`SATURATION_RUN`] samples or more.
    Saturation,
    /// The redundant channel's velocity change disagrees.
    RedundantDv,
    /// The redundant channel's time to the clearance disagrees.
    RedundantTClearance,
    /// A non-uniform time axis.
    NonUniformTime,
    /// Zero padding cut.
    PaddingCut,
    /// A peak that appears only unfiltered.
    UnfilteredPeak,
    /// The record ends before `tm` or the clearance.
    RecordTooShort,
    /// The velocity change falls sharply.
    VelocityDrop,
    /// A `--channel` the rule never chooses.
    ChannelNotVehicle,
    /// The struck vehicle of a vehicle-to-vehicle test.
    StruckVehicle,
}

/// `pre_trigger_offset`: largest pre-trigger mean, m/s^2 (0.1 g: integrated
/// over 100 ms it is a velocity error of 0.1 m/s and 5 mm of travel).
pub const PRE_TRIGGER_OFFSET_MPS2: f64 = 0.1 * G0;
/// `crush_beyond_bound`: largest plausible dynamic crush, m.
pub const CRUSH_BOUND_M: f64 = 1.5;
/// `rebound_beyond_bound`: largest possible coefficient of restitution: above
/// 1 the vehicle would leave faster than it came (1 % is left for the
/// rounding of a stated `v0`; the elastic spring-mass model has exactly 1).
pub const RESTITUTION_BOUND: f64 = 1.01;
/// `saturation`: consecutive samples at the extreme value that make a flat top.
pub const SATURATION_RUN: usize = 3;
/// `redundant_dv`: largest disagreement of the velocity change, m/s.
pub const REDUNDANT_DV_MPS: f64 = 0.3;
/// `redundant_t_clearance`: largest disagreement of `t_clearance`, s.
pub const REDUNDANT_T_CLEARANCE_S: f64 = 0.5e-3;
/// `non_uniform_time`: largest step deviation, a fraction of the period.
pub const TIME_STEP_DEVIATION: f64 = 1.0e-3;
/// `unfiltered_peak`: largest ratio of the unfiltered to the CFC 60 peak.
pub const UNFILTERED_PEAK_RATIO: f64 = 1.5;
/// `record_too_short`: `tm` this many periods or fewer before the end is
/// the record's end, not the vehicle at rest.
pub const END_PERIODS: f64 = 1.5;
/// `velocity_drop`: largest fall of the velocity change, m/s ...
pub const VELOCITY_DROP_MPS: f64 = 1.0;
/// ... within this window, s.
pub const VELOCITY_DROP_WINDOW_S: f64 = 10.0e-3;

impl Code {
    /// Every code, in the order of the module's table.
    pub const ALL: [Code; 14] = [
        Code::PreTriggerOffset,
        Code::CrushBelowStatic,
        Code::CrushBeyondBound,
        Code::ReboundBeyondBound,
        Code::Saturation,
        Code::RedundantDv,
        Code::RedundantTClearance,
        Code::NonUniformTime,
        Code::PaddingCut,
        Code::UnfilteredPeak,
        Code::RecordTooShort,
        Code::VelocityDrop,
        Code::ChannelNotVehicle,
        Code::StruckVehicle,
    ];

    /// The code as JSON writes it.
    pub const fn name(self) -> &'static str {
        match self {
            Code::PreTriggerOffset => "pre_trigger_offset",
            Code::CrushBelowStatic => "crush_below_static",
            Code::CrushBeyondBound => "crush_beyond_bound",
            Code::ReboundBeyondBound => "rebound_beyond_bound",
            Code::Saturation => "saturation",
            Code::RedundantDv => "redundant_dv",
            Code::RedundantTClearance => "redundant_t_clearance",
            Code::NonUniformTime => "non_uniform_time",
            Code::PaddingCut => "padding_cut",
            Code::UnfilteredPeak => "unfiltered_peak",
            Code::RecordTooShort => "record_too_short",
            Code::VelocityDrop => "velocity_drop",
            Code::ChannelNotVehicle => "channel_not_vehicle",
            Code::StruckVehicle => "struck_vehicle",
        }
    }

    /// Its severity.
    pub const fn severity(self) -> Severity {
        match self {
            Code::PaddingCut => Severity::Info,
            Code::CrushBelowStatic
            | Code::RecordTooShort
            | Code::ChannelNotVehicle
            | Code::StruckVehicle => Severity::Error,
            _ => Severity::Warning,
        }
    }

    /// The unit of its value and threshold.
    pub const fn unit(self) -> Unit {
        match self {
            Code::PreTriggerOffset => Unit::Mps2,
            Code::CrushBelowStatic | Code::CrushBeyondBound => Unit::Metre,
            Code::RedundantDv | Code::VelocityDrop => Unit::Mps,
            Code::RedundantTClearance | Code::PaddingCut | Code::RecordTooShort => Unit::Second,
            Code::ReboundBeyondBound
            | Code::Saturation
            | Code::NonUniformTime
            | Code::UnfilteredPeak
            | Code::ChannelNotVehicle
            | Code::StruckVehicle => Unit::One,
        }
    }

    /// Its fixed threshold (`crush_below_static` and `record_too_short`
    /// compare with the record's own static crush or `tm`; the last two
    /// have none).
    pub const fn threshold(self) -> Option<f64> {
        match self {
            Code::PreTriggerOffset => Some(PRE_TRIGGER_OFFSET_MPS2),
            Code::CrushBeyondBound => Some(CRUSH_BOUND_M),
            Code::ReboundBeyondBound => Some(RESTITUTION_BOUND),
            Code::Saturation => Some(SATURATION_RUN as f64),
            Code::RedundantDv => Some(REDUNDANT_DV_MPS),
            Code::RedundantTClearance => Some(REDUNDANT_T_CLEARANCE_S),
            Code::NonUniformTime => Some(TIME_STEP_DEVIATION),
            Code::PaddingCut => Some(crate::input::padding::MIN_PADDING_S),
            Code::UnfilteredPeak => Some(UNFILTERED_PEAK_RATIO),
            Code::VelocityDrop => Some(VELOCITY_DROP_MPS),
            Code::CrushBelowStatic
            | Code::RecordTooShort
            | Code::ChannelNotVehicle
            | Code::StruckVehicle => None,
        }
    }
}

/// One flag raised on one record.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Flag {
    /// What it is.
    pub code: Code,
    /// How much it matters.
    pub severity: Severity,
    /// What was found, in words, with the numbers.
    pub message: String,
    /// The measured value, in `unit` (`None` for a fact with no number).
    pub value: Option<f64>,
    /// The threshold it was held to, in `unit`.
    pub threshold: Option<f64>,
    /// The unit of `value` and `threshold`.
    pub unit: Unit,
}

impl Flag {
    /// A flag of `code` with its fixed threshold.
    pub fn new(code: Code, value: Option<f64>, message: String) -> Self {
        Self::against(code, value, code.threshold(), message)
    }

    /// A flag of `code` held to a threshold of the record's own.
    pub fn against(
        code: Code,
        value: Option<f64>,
        threshold: Option<f64>,
        message: String,
    ) -> Self {
        Self {
            code,
            severity: code.severity(),
            message,
            value,
            threshold,
            unit: code.unit(),
        }
    }
}

/// A peak deceleration (positive slowing, m/s^2) and its time (s from time
/// zero).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Peak {
    /// Peak deceleration, m/s^2.
    pub decel_mps2: f64,
    /// Its time, s.
    pub t_s: f64,
}

impl Peak {
    /// The largest deceleration of SAE J211 samples `accel` (m/s^2) whose
    /// first sample is at time zero, period `h`.
    pub fn of(accel: &[f64], h: f64) -> Self {
        Self::of_biased(accel, h, 0.0)
    }

    /// [`Peak::of`] the samples minus `bias` (m/s^2): the largest positive
    /// `bias - a` and the time of its first sample (0 at 0 s when none is
    /// positive). The largest value is found first (independent chains,
    /// exact: a maximum does not round), then its first sample.
    pub fn of_biased(accel: &[f64], h: f64, bias: f64) -> Self {
        let largest = largest_of(accel, |a| bias - a);
        if !(largest > 0.0) {
            return Self::default();
        }
        // The very subtraction the maximum was taken on: it is found.
        let i = first_where(accel, 0, |a| bias - a == largest).unwrap_or(0);
        Self {
            decel_mps2: largest,
            t_s: i as f64 * h,
        }
    }
}

/// The largest `f(x)` over `x` (a NaN ignored; `-inf` for none), by eight
/// independent running maxima, so that the comparisons do not wait on each
/// other (they vectorise). Exact: a maximum does not round. Of two equal
/// values it may return either, which differ only for zeros of opposite
/// sign: its callers look for the first sample of a value above zero.
fn largest_of(x: &[f64], f: impl Fn(f64) -> f64) -> f64 {
    let mut lanes = [f64::NEG_INFINITY; 8];
    let chunks = x.chunks_exact(lanes.len());
    let rest = chunks.remainder();
    for chunk in chunks {
        for (lane, &v) in lanes.iter_mut().zip(chunk) {
            let v = f(v);
            *lane = if v > *lane { v } else { *lane };
        }
    }
    for &v in rest {
        let v = f(v);
        lanes[0] = if v > lanes[0] { v } else { lanes[0] };
    }
    lanes
        .into_iter()
        .fold(f64::NEG_INFINITY, |m, v| if v > m { v } else { m })
}

/// The first index from `from` on whose sample satisfies `test`: eight
/// samples at a time tested branch-free (so that the tests vectorise), and
/// only a block with a hit searched sample by sample.
fn first_where(x: &[f64], from: usize, test: impl Fn(f64) -> bool) -> Option<usize> {
    const BLOCK: usize = 8;
    let rest = x.get(from..)?;
    let mut start = from;
    for block in rest.chunks(BLOCK) {
        if block.iter().fold(false, |hit, &v| hit | test(v)) {
            return block.iter().position(|&v| test(v)).map(|i| start + i);
        }
        start += block.len();
    }
    None
}

/// What is measured on the record as read, before bias removal and the
/// evaluation's filter.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawFacts {
    /// Mean of the pre-trigger samples, m/s^2 (`None` without any).
    pub pre_trigger_mean_mps2: Option<f64>,
    /// Pre-trigger samples.
    pub pre_trigger_samples: usize,
    /// The extreme (largest magnitude) sample, m/s^2.
    pub extreme_mps2: f64,
    /// The longest run of consecutive samples equal to it.
    pub extreme_run: usize,
    /// Time of the run's first sample, s.
    pub t_extreme_run_s: f64,
    /// Peak deceleration from time zero, unfiltered (bias removed when
    /// asked).
    pub unfiltered: Peak,
    /// The same at CFC 60 (SAE J211 practice), `None` when the filter
    /// cannot run at the record's rate.
    pub cfc60: Option<Peak>,
    /// The filter the file says was already applied.
    pub file_cfc: Option<rttf_core::cfc::CfcClass>,
}

impl RawFacts {
    /// Measures `pulse` as read; `remove_bias` says whether the evaluation
    /// subtracts the pre-trigger mean (the peaks are taken after it).
    pub fn measure(pulse: &RecordedPulse, remove_bias: bool) -> Self {
        let mut facts = Self::measure_but_cfc60(pulse, remove_bias);
        let h = pulse.sample_period_s;
        facts.cfc60 = pulse.index_of_time_zero().and_then(|zero| {
            // No copy but the filter's: the bias is taken off the peak
            // (the filter passes a constant unchanged).
            let filter = crate::filter::CfcFilter::j211(rttf_core::cfc::CfcClass::Cfc60);
            crate::filter::filter_phaseless(&pulse.samples_mps2, h, filter)
                .ok()
                .map(|f| Peak::of_biased(&f[zero..], h, facts.bias(remove_bias)))
        });
        facts
    }

    /// [`RawFacts::measure`] but for the CFC 60 peak, left `None`: for an
    /// evaluation that filters the record at CFC 60 itself (bias kept), whose
    /// filtered samples are the very ones the CFC 60 peak is taken on.
    pub fn measure_but_cfc60(pulse: &RecordedPulse, remove_bias: bool) -> Self {
        let x = &pulse.samples_mps2;
        let n_pre = pulse.pre_trigger_len().min(x.len());
        let mean = (n_pre > 0).then(|| x[..n_pre].iter().sum::<f64>() / n_pre as f64);
        // The first sample of the largest magnitude (0 for none above 0).
        let magnitude = largest_of(x, f64::abs);
        let extreme = if magnitude > 0.0 {
            first_where(x, 0, |v| v.abs() == magnitude).map_or(0.0, |i| x[i])
        } else {
            0.0
        };
        // The longest run of the extreme value (the first of the longest):
        // from each sample equal to it, the run that starts there.
        let (mut best, mut best_at) = (0usize, 0usize);
        let mut from = 0;
        while let Some(start) = first_where(x, from, |v| v == extreme) {
            let run = x[start..].iter().take_while(|&&v| v == extreme).count();
            if run > best {
                (best, best_at) = (run, start);
            }
            from = start + run;
        }
        let mut facts = Self {
            pre_trigger_mean_mps2: mean,
            pre_trigger_samples: n_pre,
            extreme_mps2: extreme,
            extreme_run: best,
            t_extreme_run_s: pulse.time_of(best_at),
            unfiltered: Peak::default(),
            cfc60: None,
            file_cfc: pulse.cfc,
        };
        if let Some(zero) = pulse.index_of_time_zero() {
            let bias = facts.bias(remove_bias);
            facts.unfiltered = Peak::of_biased(&x[zero..], pulse.sample_period_s, bias);
        }
        facts
    }

    /// The bias the evaluation subtracts, m/s^2: the pre-trigger mean with
    /// `remove_bias` (0 without pre-trigger samples), else 0.
    fn bias(&self, remove_bias: bool) -> f64 {
        if remove_bias {
            self.pre_trigger_mean_mps2.unwrap_or(0.0)
        } else {
            0.0
        }
    }
}

/// The largest fall of the velocity change within
/// [`VELOCITY_DROP_WINDOW_S`]: `(fall m/s, time the fall starts s, time it
/// ends s)`, from SAE J211 samples `accel` (m/s^2, time zero at index 0,
/// period `h`), integrated as the core does (first-order hold). The fall
/// at a sample is the largest dv of the window of `w` samples before it
/// and itself less its dv; the largest fall is the first sample's where
/// there are several, and it starts at the last sample of that largest dv
/// (`(0, 0, 0)` when dv never falls).
///
/// The window maxima are the van Herk / Gil-Werman ones: blocks of `w + 1`
/// samples, the running maximum of dv from each block's start forward and
/// from its end backward; a window spans at most two blocks, so its
/// maximum is the larger of the two running maxima that meet in it. No
/// branch depends on the data (a monotone deque's do, on a noisy record
/// all the time), and a maximum does not round: the result is the one of a
/// sample-by-sample scan (a test holds it to one).
pub fn largest_velocity_drop(accel: &[f64], h: f64) -> (f64, f64, f64) {
    let n = accel.len();
    let w = ((VELOCITY_DROP_WINDOW_S / h).round() as usize).clamp(1, n.max(1));
    let span = w + 1;
    let mut dv = Vec::with_capacity(n);
    let mut d = 0.0_f64;
    for i in 0..n {
        if i > 0 {
            d -= 0.5 * h * (accel[i - 1] + accel[i]);
        }
        dv.push(d);
    }
    // The running maximum of dv from each sample to its block's end.
    let mut to_end = vec![0.0_f64; n];
    for (block, out) in dv.chunks(span).zip(to_end.chunks_mut(span)) {
        let mut top = f64::NEG_INFINITY;
        for (&d, o) in block.iter().zip(out).rev() {
            top = if d > top { d } else { top };
            *o = top;
        }
    }
    // Forward, the running maximum from each block's start, and the
    // window's largest dv at sample `i` (over `i - w ..= i`): the larger of
    // the two maxima that meet in it. A new largest fall is rare, so its
    // branch is one the processor predicts.
    let mut best = (0.0_f64, 0_usize, 0.0_f64);
    for (block_start, block) in (0..n).step_by(span).zip(dv.chunks(span)) {
        let mut from_start = f64::NEG_INFINITY;
        for (k, &d) in block.iter().enumerate() {
            from_start = if d > from_start { d } else { from_start };
            let i = block_start + k;
            let top = match i.checked_sub(w) {
                Some(j) if to_end[j] > from_start => to_end[j],
                _ => from_start,
            };
            let fall = top - d;
            if fall > best.0 {
                best = (fall, i, top);
            }
        }
    }
    let (fall, i, top) = best;
    if !(fall > 0.0) {
        return (0.0, 0.0, 0.0);
    }
    let from = (i.saturating_sub(w)..=i)
        .rev()
        .find(|&j| dv[j] == top)
        .unwrap_or(i);
    (fall, from as f64 * h, i as f64 * h)
}

/// [`largest_velocity_drop`] where its fall exceeds `limit` (m/s), else
/// `None`: the same result, after a screen that settles most records
/// without the window scan.
///
/// Between samples `j < i` dv falls by the sum of the segments' `u_k =
/// h (a_{k-1} + a_k) / 2`, so a fall within the window of `w` segments
/// ending at `i` is at most the sum of `max(u_k, 0)` over those segments.
/// With the segments cut into blocks of `w`, such a window lies in at most
/// two neighbouring blocks: the largest sum of two neighbours' positive
/// parts bounds every fall (one branch-free pass, no prefix sum). The exact
/// scan runs only when that bound, widened by the worst rounding of the
/// scan's prefix sums (`2 n eps sum |u_k|`), exceeds `limit`: a fall the
/// scan would find above `limit` is never screened out. A noisy record
/// whose velocity change never falls by much is settled by the bound
/// (about 6 us for 6000 samples against 38 us for the scan, criterion
/// `unfiltered_kelvin_6000`).
pub fn velocity_drop_above(accel: &[f64], h: f64, limit: f64) -> Option<(f64, f64, f64)> {
    let n = accel.len();
    if n < 2 {
        return None;
    }
    let w = ((VELOCITY_DROP_WINDOW_S / h).round() as usize).clamp(1, n);
    // Segment k (1..n) joins samples k - 1 and k; a block is `w` segments.
    let (mut previous, mut pairs, mut magnitude) = (0.0_f64, 0.0_f64, 0.0_f64);
    for start in (1..n).step_by(w) {
        let end = (start + w).min(n);
        let (positive, absolute) =
            positive_and_absolute_sums(&accel[start - 1..end - 1], &accel[start..end]);
        pairs = pairs.max(previous + positive);
        previous = positive;
        magnitude += absolute;
    }
    let bound = 0.5 * h * pairs;
    let rounding = 2.0 * n as f64 * f64::EPSILON * 0.5 * h * magnitude;
    if bound * (1.0 + 1e-12) + rounding <= limit {
        return None;
    }
    let drop = largest_velocity_drop(accel, h);
    (drop.0 > limit).then_some(drop)
}

/// `(sum max(x_k + y_k, 0), sum |x_k + y_k|)` by four independent chains of
/// each (the adds do not wait on each other).
fn positive_and_absolute_sums(x: &[f64], y: &[f64]) -> (f64, f64) {
    const LANES: usize = 4;
    let (mut positive, mut absolute) = ([0.0_f64; LANES], [0.0_f64; LANES]);
    let (xs, ys) = (x.chunks_exact(LANES), y.chunks_exact(LANES));
    let (x_rest, y_rest) = (xs.remainder(), ys.remainder());
    for (xc, yc) in xs.zip(ys) {
        for l in 0..LANES {
            let u = xc[l] + yc[l];
            positive[l] += if u > 0.0 { u } else { 0.0 };
            absolute[l] += u.abs();
        }
    }
    for (&a, &b) in x_rest.iter().zip(y_rest) {
        let u = a + b;
        positive[0] += if u > 0.0 { u } else { 0.0 };
        absolute[0] += u.abs();
    }
    (positive.iter().sum(), absolute.iter().sum())
}

/// The flags of one evaluated record: `raw` measured on it as read,
/// `pulse` as evaluated (filtered), `zero` its time-zero index, `e` its
/// evaluation (without the redundant channel's, see [`redundant`]).
pub fn flags(
    raw: &RawFacts,
    pulse: &RecordedPulse,
    zero: usize,
    e: &Evaluation,
    remove_bias: bool,
) -> Vec<Flag> {
    let mut out = Vec::new();
    let ms = |s: f64| s * 1e3;
    let mm = |m: f64| m * 1e3;
    if let Some(mean) = raw.pre_trigger_mean_mps2
        && !remove_bias
        && mean.abs() > PRE_TRIGGER_OFFSET_MPS2
    {
        out.push(Flag::new(
            Code::PreTriggerOffset,
            Some(mean.abs()),
            format!(
                "the {} pre-trigger samples average {:+.3} g (limit {:.1} g): an offset that integrates to a velocity ramp; --remove-bias subtracts it",
                raw.pre_trigger_samples,
                mean / G0,
                PRE_TRIGGER_OFFSET_MPS2 / G0
            ),
        ));
    }
    let struck = e.v0_source == V0Source::MaxDeltaV
        && pulse
            .meta("VEHICLE.VEHSPD")
            .and_then(|s| s.trim().parse::<f64>().ok())
            .is_some_and(|v| v == 0.0);
    if struck {
        out.push(Flag::new(
            Code::StruckVehicle,
            None,
            format!(
                "the file gives vehicle {} an impact speed of 0 (the struck vehicle): v0 {:.3} m/s is only its largest velocity change, so its crush, tm, tc, e and OLC mean nothing",
                e.vehicle.unwrap_or(0),
                e.v0_mps
            ),
        ));
    }
    if let (Some(c), Some(s)) = (e.dynamic_crush_m, e.static_crush_m)
        && c < s
        && !struck
    {
        out.push(Flag::against(
            Code::CrushBelowStatic,
            Some(c),
            Some(s),
            format!(
                "dynamic crush {:.1} mm is below the file's static crush {:.1} mm: impossible (integration drift, or a wrong v0)",
                mm(c),
                mm(s)
            ),
        ));
    }
    if let Some(c) = e.dynamic_crush_m
        && c > CRUSH_BOUND_M
    {
        out.push(Flag::new(
            Code::CrushBeyondBound,
            Some(c),
            format!(
                "dynamic crush {:.1} mm is beyond {:.0} mm: integration drift, or a wrong v0",
                mm(c),
                mm(CRUSH_BOUND_M)
            ),
        ));
    }
    if !e.v0_source.is_guess() && e.restitution > RESTITUTION_BOUND {
        out.push(Flag::new(
            Code::ReboundBeyondBound,
            Some(e.restitution),
            format!(
                "restitution e = {:.3} is beyond {RESTITUTION_BOUND}: the velocity change overshoots v0 by {:.3} m/s (drift, or a wrong v0)",
                e.restitution, e.rebound_velocity_mps
            ),
        ));
    }
    if raw.extreme_run >= SATURATION_RUN {
        out.push(Flag::new(
            Code::Saturation,
            Some(raw.extreme_run as f64),
            format!(
                "the extreme value {:.2} g holds for {} consecutive samples from {:.2} ms: a flat top (the sensor or recorder at its range)",
                raw.extreme_mps2 / G0,
                raw.extreme_run,
                ms(raw.t_extreme_run_s)
            ),
        ));
    }
    if let Some(d) = pulse.time_step_deviation
        && d > TIME_STEP_DEVIATION
    {
        out.push(Flag::new(
            Code::NonUniformTime,
            Some(d),
            format!(
                "a time step deviates from the {:.3} ms period by {:.2} % (limit {:.1} %): the samples are evaluated at a uniform rate",
                ms(pulse.sample_period_s),
                d * 100.0,
                TIME_STEP_DEVIATION * 100.0
            ),
        ));
    }
    if let Some(p) = pulse.padding_cut {
        out.push(Flag::new(
            Code::PaddingCut,
            Some(p.at_s),
            format!(
                "zero padding cut from {:.2} ms: {} samples dropped ({} of them not zero)",
                ms(p.at_s),
                p.samples,
                p.not_zero
            ),
        ));
    }
    // Evaluated at CFC 60 or below, the reported peak is not the spike.
    let filtered_60 = pulse.cfc.is_some_and(|c| c.hz() <= 60.0 + 1e-9);
    if let Some(c60) = raw.cfc60
        && c60.decel_mps2 > 0.0
        && !filtered_60
    {
        let ratio = raw.unfiltered.decel_mps2 / c60.decel_mps2;
        if ratio > UNFILTERED_PEAK_RATIO {
            out.push(Flag::new(
                Code::UnfilteredPeak,
                Some(ratio),
                format!(
                    "the unfiltered peak {:.1} g at {:.2} ms is {ratio:.2} times the CFC 60 peak {:.1} g at {:.2} ms: a spike, not the crash",
                    raw.unfiltered.decel_mps2 / G0,
                    ms(raw.unfiltered.t_s),
                    c60.decel_mps2 / G0,
                    ms(c60.t_s)
                ),
            ));
        }
    }
    let h = pulse.sample_period_s;
    match e.t_dynamic_crush_s {
        Some(tm) if e.t_last_s - tm <= END_PERIODS * h => out.push(Flag::against(
            Code::RecordTooShort,
            Some(e.t_last_s),
            Some(tm),
            format!(
                "the record ends at {:.2} ms, at its dynamic crush (tm = {:.2} ms): the vehicle may not have come to rest, so c, tm and what follows from them are the record's end",
                ms(e.t_last_s),
                ms(tm)
            ),
        )),
        None if e.clearances.iter().all(|c| c.t_clearance_s.is_none()) => {
            out.push(Flag::against(
                Code::RecordTooShort,
                Some(e.t_last_s),
                None,
                format!(
                    "the record ends at {:.2} ms before the vehicle comes to rest and before the occupant reaches the clearance",
                    ms(e.t_last_s)
                ),
            ));
        }
        _ => {}
    }
    let stream = &pulse.samples_mps2[zero.min(pulse.len())..];
    if let Some((fall, from, to)) = velocity_drop_above(stream, h, VELOCITY_DROP_MPS) {
        let lands = e
            .clearances
            .iter()
            .filter_map(|c| c.t_clearance_s.map(|t| (c.clearance_m, t)))
            .find(|&(_, t)| t >= from - VELOCITY_DROP_WINDOW_S && t <= to + VELOCITY_DROP_WINDOW_S);
        let mut message = format!(
            "the velocity change falls by {fall:.2} m/s between {:.2} and {:.2} ms (limit {VELOCITY_DROP_MPS} m/s in {:.0} ms): an artefact of the channel, not the vehicle",
            ms(from),
            ms(to),
            ms(VELOCITY_DROP_WINDOW_S)
        );
        if let Some((c, t)) = lands {
            use std::fmt::Write as _;
            let _ = write!(
                message,
                "; t({:.0} mm) = {:.2} ms lands on it",
                mm(c),
                ms(t)
            );
        }
        out.push(Flag::new(Code::VelocityDrop, Some(fall), message));
    }
    if pulse.channel_qualifies == Some(false) {
        out.push(Flag::new(
            Code::ChannelNotVehicle,
            None,
            format!(
                "channel {}{} is not one the vehicle-pulse rule would choose ({}): it was evaluated as a vehicle pulse because --channel asked for it",
                e.channel,
                e.channel_description
                    .as_deref()
                    .map_or(String::new(), |d| format!(" ({d})")),
                crate::input::channel_rule::RULE
            ),
        ));
    }
    out
}

/// The flags from comparing a primary channel's evaluation `e` with its
/// redundant partner's `r` (same options).
pub fn redundant(e: &Evaluation, r: &Evaluation) -> Vec<Flag> {
    let mut out = Vec::new();
    let d = (e.delta_v_mps - r.delta_v_mps).abs();
    if d > REDUNDANT_DV_MPS {
        out.push(Flag::new(
            Code::RedundantDv,
            Some(d),
            format!(
                "the redundant channel {} gives a largest velocity change of {:.3} m/s, the primary {} {:.3} m/s: {d:.3} m/s apart (limit {REDUNDANT_DV_MPS} m/s)",
                r.channel, r.delta_v_mps, e.channel, e.delta_v_mps
            ),
        ));
    }
    if let (Some(p), Some(q)) = (e.clearances.first(), r.clearances.first()) {
        let mm = p.clearance_m * 1e3;
        let fmt = |t: Option<f64>| {
            t.map_or_else(|| "never".to_string(), |t| format!("{:.2} ms", t * 1e3))
        };
        let apart = match (p.t_clearance_s, q.t_clearance_s) {
            (Some(a), Some(b)) => Some((a - b).abs()),
            (None, None) => Some(0.0),
            _ => None,
        };
        if apart.is_none_or(|x| x > REDUNDANT_T_CLEARANCE_S) {
            out.push(Flag::new(
                Code::RedundantTClearance,
                apart,
                format!(
                    "t({mm:.0} mm) is {} on the primary channel {} and {} on the redundant {} (limit {:.1} ms apart)",
                    fmt(p.t_clearance_s),
                    e.channel,
                    fmt(q.t_clearance_s),
                    r.channel,
                    REDUNDANT_T_CLEARANCE_S * 1e3
                ),
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_their_json_names() {
        for c in Code::ALL {
            let json = serde_json::to_string(&c).unwrap();
            assert_eq!(json, format!("\"{}\"", c.name()));
        }
    }

    /// The sample-by-sample scan `largest_velocity_drop` must equal: the
    /// window maximum kept in a monotone deque of `(index, dv)`.
    fn velocity_drop_by_deque(accel: &[f64], h: f64) -> (f64, f64, f64) {
        let w = ((VELOCITY_DROP_WINDOW_S / h).round() as usize).max(1);
        let mut window: std::collections::VecDeque<(usize, f64)> =
            std::collections::VecDeque::new();
        let mut best = (0.0, 0.0, 0.0);
        let mut d = 0.0;
        for i in 0..accel.len() {
            if i > 0 {
                d -= 0.5 * h * (accel[i - 1] + accel[i]);
            }
            while window.back().is_some_and(|&(_, v)| v <= d) {
                window.pop_back();
            }
            window.push_back((i, d));
            while window.front().is_some_and(|&(j, _)| j + w < i) {
                window.pop_front();
            }
            let (top, v) = window.front().copied().unwrap_or((i, d));
            let fall = v - d;
            if fall > best.0 {
                best = (fall, top as f64 * h, i as f64 * h);
            }
        }
        best
    }

    /// The first sample of the largest `bias - a` above 0, by one fold.
    fn peak_by_fold(accel: &[f64], h: f64, bias: f64) -> Peak {
        accel
            .iter()
            .enumerate()
            .fold(Peak::default(), |best, (i, &a)| {
                let d = bias - a;
                if d > best.decel_mps2 {
                    Peak {
                        decel_mps2: d,
                        t_s: i as f64 * h,
                    }
                } else {
                    best
                }
            })
    }

    proptest::proptest! {
        /// Noisy records with plateaus, repeated values (ties for the
        /// window maximum and the peak), falls and rises, at rates from
        /// 1 to 20 kHz: the fast forms equal the plain scans bit for bit.
        #[test]
        fn fast_scans_equal_the_plain_ones(
            steps in proptest::collection::vec((-3i32..=3, 0usize..40), 1..60),
            rate in proptest::sample::select(vec![1_000.0, 2_000.0, 9_999.0, 10_000.0, 20_000.0]),
            bias in -2.0f64..2.0,
        ) {
            let h = 1.0 / rate;
            // Runs of a level (in g, 40 g steps): plateaus and exact ties.
            let accel: Vec<f64> = steps
                .iter()
                .flat_map(|&(level, run)| std::iter::repeat_n(f64::from(level) * 40.0 * G0, run + 1))
                .collect();
            proptest::prop_assert_eq!(
                largest_velocity_drop(&accel, h),
                velocity_drop_by_deque(&accel, h)
            );
            // The screened form, with limits on both sides of the fall.
            let drop = largest_velocity_drop(&accel, h);
            for limit in [0.0, 0.5 * drop.0, drop.0, 0.999_999 * drop.0, 1.5 * drop.0, 1.0] {
                proptest::prop_assert_eq!(
                    velocity_drop_above(&accel, h, limit),
                    (drop.0 > limit).then_some(drop)
                );
            }
            proptest::prop_assert_eq!(
                Peak::of_biased(&accel, h, bias * G0),
                peak_by_fold(&accel, h, bias * G0)
            );
            let extreme = accel
                .iter()
                .copied()
                .fold(0.0_f64, |m, v| if v.abs() > m.abs() { v } else { m });
            let p = RecordedPulse::new("a", "c", h, 0.0, accel, crate::pulse::RecordedUnit::G);
            // The longest run of the extreme, by the plain running count.
            let (mut run, mut longest, mut longest_at) = (0usize, 0usize, 0usize);
            for (i, &v) in p.samples_mps2.iter().enumerate() {
                run = if v == extreme { run + 1 } else { 0 };
                if run > longest {
                    (longest, longest_at) = (run, i + 1 - run);
                }
            }
            let raw = RawFacts::measure(&p, false);
            proptest::prop_assert_eq!(raw.extreme_mps2, extreme);
            proptest::prop_assert_eq!(raw.extreme_run, longest);
            proptest::prop_assert_eq!(raw.t_extreme_run_s, p.time_of(longest_at));
        }
    }

    #[test]
    fn velocity_drop_of_a_constructed_pulse() {
        // 1 kHz: 20 ms of -10 g (dv rises 1.96 m/s), then +50 g for 4 ms
        // (dv falls 1.96 m/s, trapezoid edges included by hand below).
        let h = 1e-3;
        let mut a = vec![-10.0 * G0; 20];
        a.extend(vec![50.0 * G0; 4]);
        a.extend(vec![0.0; 20]);
        let (fall, from, to) = largest_velocity_drop(&a, h);
        // Samples 19..=23 ramp -10 g -> 50 g then hold: the fall from the
        // peak at index 19 to index 24 is h*(0.5*(-10+50) + 3*50 + 0.5*50)
        // g = 0.195 s*g ... in m/s:
        let expect = h * G0 * (0.5 * (-10.0 + 50.0) + 3.0 * 50.0 + 0.5 * 50.0);
        assert!((fall - expect).abs() < 1e-9, "{fall} {expect}");
        assert!((from - 0.019).abs() < 1e-12 && (to - 0.024).abs() < 1e-12);
    }

    #[test]
    fn peak_and_saturation_of_a_constructed_pulse() {
        let mut x = vec![0.5 * G0; 10]; // pre-trigger, +0.5 g offset
        x.extend([-5.0, -20.0, -30.0, -30.0, -30.0, -10.0].map(|g| g * G0));
        let p = RecordedPulse::new("a", "c", 1e-3, -0.010, x, crate::pulse::RecordedUnit::G);
        let raw = RawFacts::measure(&p, false);
        assert_eq!(raw.pre_trigger_samples, 10);
        assert!((raw.pre_trigger_mean_mps2.unwrap() - 0.5 * G0).abs() < 1e-12);
        assert_eq!(raw.extreme_run, 3);
        assert!((raw.t_extreme_run_s - 0.002).abs() < 1e-12);
        assert!((raw.unfiltered.decel_mps2 - 30.0 * G0).abs() < 1e-9);
        assert!((raw.unfiltered.t_s - 0.002).abs() < 1e-12);
    }
}

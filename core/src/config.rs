//! Evaluator configuration, validated once by [`Config::validate`].
//!
//! A configuration is built with [`Config::new`] and the `with_*` setters,
//! which never fail; [`crate::Evaluator::new`] validates it and returns a
//! [`ConfigError`] naming the first field that is out of range.

use crate::occupant::{OccupantError, Restraint};
use crate::units::G0_F32;

/// Lowest accepted sample rate, Hz.
pub const MIN_SAMPLE_RATE_HZ: f32 = 1_000.0;
/// Highest accepted sample rate, Hz.
pub const MAX_SAMPLE_RATE_HZ: f32 = 100_000.0;
/// Most clearances an evaluator holds (its capacity `N`): 8, one bit each
/// in the `u8` masks of [`crate::StepOutcome`] and
/// [`crate::Evaluator::reached_mask`]. The one definition; narrower limits
/// (the C interface's 4, a replay's 2) are defined from it where they are
/// needed, with their reasons.
pub const MAX_CLEARANCES: usize = 8;
/// Default clearance (free travel to the deployed bag): 5 in = 127 mm.
pub const DEFAULT_CLEARANCE_M: f32 = 0.127;
/// Default bag inflation time: 30 ms.
pub const DEFAULT_INFLATION_S: f32 = 0.030;
/// Default fire gate of the reference predictor: 3.7 m/s. The no-fire limit
/// is a velocity change of 8 mph (3.58 m/s, rounded to 3.6 m/s); the gate
/// sits 3 % above 3.6 m/s because a sampled pulse that ends in a step gains
/// up to half a sample of deceleration (`A T / 2`) on the first-order hold,
/// and accelerometers carry a gain tolerance of a few per cent.
pub const DEFAULT_FIRE_GATE_MPS: f32 = 3.7;

/// Unit of the acceleration samples given to the evaluator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AccelUnit {
    /// Multiples of standard gravity, 1 g = 9.80665 m/s^2.
    #[default]
    G,
    /// Metres per second squared.
    MetrePerSecondSquared,
}

impl AccelUnit {
    /// Metres per second squared per input unit.
    pub const fn to_si(self) -> f32 {
        match self {
            AccelUnit::G => G0_F32,
            AccelUnit::MetrePerSecondSquared => 1.0,
        }
    }
}

/// Sign convention of the acceleration samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SignConvention {
    /// SAE J211-1: vehicle x axis forward, so frontal deceleration is negative.
    #[default]
    SaeJ211,
    /// Deceleration positive (data recorded the other way, or a sled pulse).
    DecelerationPositive,
}

/// Where time zero is, for every time the evaluator reports.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum TimeOrigin {
    /// Time zero is the first sample given (recorded data aligned to first
    /// contact). After that event ends, later events are detected as with
    /// [`TimeOrigin::Threshold`].
    #[default]
    FirstSample,
    /// Time zero is the first sample of a run of `debounce_s` over the
    /// event threshold (what an ECU's wake-up does). The deceleration before
    /// that sample is not integrated.
    Threshold,
}

/// Errors from [`Config::validate`]; each names one out-of-range field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum ConfigError {
    /// Sample period not finite or outside 10 us to 1 ms (100 kHz to 1 kHz).
    SamplePeriod = 0,
    /// No clearance, or a clearance not finite and positive (or above 10 m).
    Clearance = 1,
    /// More clearances than the evaluator's capacity `N`.
    TooManyClearances = 2,
    /// Inflation time not finite or outside 0 to 1 s.
    InflationTime = 3,
    /// Full scale not positive (use `f32::INFINITY` for none).
    FullScale = 4,
    /// Impact speed not finite or outside 0 to 100 m/s.
    ImpactSpeed = 5,
    /// Event threshold not finite or not positive.
    EventThreshold = 6,
    /// Debounce, end-quiet time or maximum event length out of range.
    EventTiming = 7,
    /// Fire gate (velocity change) not finite or negative.
    FireGate = 8,
    /// Restraint slack NaN, negative, or finite above
    /// [`crate::occupant::MAX_SLACK_M`].
    RestraintSlack = 9,
    /// Restraint natural frequency not finite or outside
    /// [`crate::occupant::MIN_FREQUENCY_HZ`] to
    /// [`crate::occupant::MAX_FREQUENCY_HZ`].
    RestraintFrequency = 10,
    /// Restraint damping ratio not finite or outside `0..`[`crate::occupant::MAX_DAMPING`].
    RestraintDamping = 11,
}

impl ConfigError {
    /// Every variant, in code order.
    pub const ALL: [ConfigError; 12] = [
        ConfigError::SamplePeriod,
        ConfigError::Clearance,
        ConfigError::TooManyClearances,
        ConfigError::InflationTime,
        ConfigError::FullScale,
        ConfigError::ImpactSpeed,
        ConfigError::EventThreshold,
        ConfigError::EventTiming,
        ConfigError::FireGate,
        ConfigError::RestraintSlack,
        ConfigError::RestraintFrequency,
        ConfigError::RestraintDamping,
    ];

    /// The error's stable code (its explicit discriminant, 0 to 11): what
    /// the replay link and the C interface carry. Codes are never reused
    /// or renumbered; a new variant takes the next code.
    pub const fn code(self) -> u8 {
        self as u8
    }

    /// The error of a code, `None` for a code no variant has.
    pub fn from_code(code: u8) -> Option<Self> {
        Self::ALL.iter().copied().find(|e| e.code() == code)
    }
}

impl ConfigError {
    /// What is wrong, in words: the one text of each error, which
    /// [`Display`](core::fmt::Display) writes and the C interface's
    /// `rttf_status_message` returns (a `const fn`, so that a C library can
    /// hold the texts as static NUL-terminated strings).
    pub const fn message(self) -> &'static str {
        match self {
            ConfigError::SamplePeriod => "sample period must be 10 us to 1 ms (100 kHz to 1 kHz)",
            ConfigError::Clearance => {
                "at least one clearance, each finite, positive and at most 10 m"
            }
            ConfigError::TooManyClearances => {
                "more clearances than the evaluator's capacity (at most 8 for any evaluator)"
            }
            ConfigError::InflationTime => "inflation time must be 0 to 1 s",
            ConfigError::FullScale => "sensor full scale must be positive",
            ConfigError::ImpactSpeed => "impact speed must be 0 to 100 m/s",
            ConfigError::EventThreshold => "event threshold must be finite and positive",
            ConfigError::EventTiming => {
                "debounce must be 0 to 0.5 s, end-quiet time and maximum event length 0 to 60 s, in order"
            }
            ConfigError::FireGate => "fire gate velocity change must be finite and non-negative",
            ConfigError::RestraintSlack => OccupantError::Slack.message(),
            ConfigError::RestraintFrequency => OccupantError::Frequency.message(),
            ConfigError::RestraintDamping => OccupantError::Damping.message(),
        }
    }
}

impl core::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.message())
    }
}

impl core::error::Error for ConfigError {}

impl From<OccupantError> for ConfigError {
    /// The configuration field an occupant's error names.
    fn from(e: OccupantError) -> Self {
        match e {
            OccupantError::Slack => ConfigError::RestraintSlack,
            OccupantError::Frequency => ConfigError::RestraintFrequency,
            OccupantError::Damping => ConfigError::RestraintDamping,
            OccupantError::SamplePeriod => ConfigError::SamplePeriod,
            OccupantError::Clearance => ConfigError::Clearance,
            OccupantError::ImpactSpeed => ConfigError::ImpactSpeed,
        }
    }
}

/// Evaluator configuration for up to `N` clearances.
///
/// Defaults: SAE J211 signs, samples in g, one clearance of 127 mm, 30 ms
/// inflation, no full scale, no impact speed, time zero at the first sample,
/// event threshold 3 g for 1 ms, event end after 20 ms below it or 300 ms in
/// all, fire gate [`DEFAULT_FIRE_GATE_MPS`], no restraint (the unbelted
/// occupant in free flight).
///
/// ```
/// use rttf_core::{AccelUnit, Config, ConfigError, TimeOrigin};
/// // 20 kHz, samples in m/s^2, a full-size bag and a face bag, an ECU's
/// // threshold origin, a +/-200 g sensor.
/// let config = Config::<2>::from_rate_hz(20_000.0)
///     .with_unit(AccelUnit::MetrePerSecondSquared)
///     .with_clearances(&[0.127, 0.1524])
///     .with_origin(TimeOrigin::Threshold)
///     .with_full_scale(200.0 * 9.806_65);
/// assert_eq!(config.validate(), Ok(()));
/// // Each field out of range is its own error.
/// assert_eq!(config.with_clearances(&[-0.1]).validate(), Err(ConfigError::Clearance));
/// assert_eq!(config.with_inflation(2.0).validate(), Err(ConfigError::InflationTime));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config<const N: usize> {
    /// Sample period, s (10 us to 1 ms).
    pub sample_period_s: f32,
    /// Unit of the samples.
    pub unit: AccelUnit,
    /// Sign convention of the samples.
    pub sign: SignConvention,
    /// Clearances, m; the first `clearance_count` are used.
    pub clearances_m: [f32; N],
    /// Number of clearances in use (1 to `N`).
    pub clearance_count: usize,
    /// Bag inflation time, s.
    pub inflation_s: f32,
    /// Sensor full scale in the input unit: a sample whose magnitude is at or
    /// beyond it counts as saturated. `f32::INFINITY` for none (the evaluator
    /// still clips at [`crate::evaluator::MAX_DECEL_MPS2`]).
    pub full_scale: f32,
    /// Impact speed, m/s, for the vehicle displacement; `None` to skip it.
    pub impact_speed_mps: Option<f32>,
    /// Time origin.
    pub origin: TimeOrigin,
    /// Event threshold on the deceleration, m/s^2 (positive).
    pub event_threshold_mps2: f32,
    /// Time over the threshold before an event starts, s (0 to 0.5 s).
    pub debounce_s: f32,
    /// Time below the threshold that ends an event, s.
    pub end_quiet_s: f32,
    /// Longest event, s; the event ends then in any case.
    pub max_event_s: f32,
    /// Velocity change, m/s, the reference predictor must see exceeded
    /// before it flags: a pulse whose velocity change stays at or below it
    /// never flags.
    pub fire_gate_mps: f32,
    /// The occupant's restraint: `None` for the unbelted occupant in free
    /// flight (the classic criterion); `Some` for the belted occupant of
    /// [`crate::occupant`], whose travel then gives the requirement (the
    /// clearance times, RTTFs and reached masks the evaluator reports; the
    /// free-flight figures are reported beside them: docs/core.md).
    pub occupant: Option<Restraint>,
}

impl<const N: usize> Config<N> {
    /// Default configuration for the given sample period, s.
    pub const fn new(sample_period_s: f32) -> Self {
        let mut clearances_m = [0.0; N];
        if N > 0 {
            clearances_m[0] = DEFAULT_CLEARANCE_M;
        }
        Self {
            sample_period_s,
            unit: AccelUnit::G,
            sign: SignConvention::SaeJ211,
            clearances_m,
            clearance_count: if N > 0 { 1 } else { 0 },
            inflation_s: DEFAULT_INFLATION_S,
            full_scale: f32::INFINITY,
            impact_speed_mps: None,
            origin: TimeOrigin::FirstSample,
            event_threshold_mps2: 3.0 * G0_F32,
            debounce_s: 1.0e-3,
            end_quiet_s: 20.0e-3,
            max_event_s: 0.3,
            fire_gate_mps: DEFAULT_FIRE_GATE_MPS,
            occupant: None,
        }
    }

    /// Default configuration for the given sample rate, Hz.
    pub fn from_rate_hz(rate_hz: f32) -> Self {
        Self::new(1.0 / rate_hz)
    }

    /// Sets the clearances, m. More than `N` is reported by validation.
    #[must_use]
    pub fn with_clearances(mut self, clearances_m: &[f32]) -> Self {
        let n = clearances_m.len().min(N);
        self.clearances_m[..n].copy_from_slice(&clearances_m[..n]);
        self.with_clearance_count(clearances_m.len())
    }

    /// Sets how many of `clearances_m` are in use. A count over `N` is
    /// kept as `N + 1`, which [`Config::validate`] reports as
    /// [`ConfigError::TooManyClearances`] (and 0 as
    /// [`ConfigError::Clearance`]): the count is checked there, once.
    #[must_use]
    pub const fn with_clearance_count(mut self, count: usize) -> Self {
        self.clearance_count = if count > N { N + 1 } else { count };
        self
    }

    /// The same configuration for an evaluator of capacity `M`: every
    /// field, the clearances in use copied. A count that does not fit
    /// `min(N, M)` becomes `M + 1`, so validation reports it as too many.
    ///
    /// This is the one conversion between capacities (the replay link's
    /// `LinkConfig` carries a `Config<MAX_CLEARANCES>` through it). It
    /// names every field with no `..`: a new field does not compile here
    /// until it is carried, and the wire codec and the C conversion, which
    /// build a `Config` field by field, do not compile either.
    ///
    /// ```
    /// use rttf_core::{Config, ConfigError};
    /// let wide = Config::<8>::new(1.0e-4).with_clearances(&[0.127, 0.2, 0.3]);
    /// assert_eq!(wide.resized::<4>().clearances(), &[0.127, 0.2, 0.3]);
    /// assert_eq!(wide.resized::<2>().validate(), Err(ConfigError::TooManyClearances));
    /// ```
    #[must_use]
    pub fn resized<const M: usize>(&self) -> Config<M> {
        let Config {
            sample_period_s,
            unit,
            sign,
            clearances_m: _,
            clearance_count,
            inflation_s,
            full_scale,
            impact_speed_mps,
            origin,
            event_threshold_mps2,
            debounce_s,
            end_quiet_s,
            max_event_s,
            fire_gate_mps,
            occupant,
        } = *self;
        let mut clearances_m = [0.0; M];
        for (d, s) in clearances_m.iter_mut().zip(self.clearances()) {
            *d = *s;
        }
        Config {
            sample_period_s,
            unit,
            sign,
            clearances_m,
            clearance_count: if clearance_count > N.min(M) {
                M + 1
            } else {
                clearance_count
            },
            inflation_s,
            full_scale,
            impact_speed_mps,
            origin,
            event_threshold_mps2,
            debounce_s,
            end_quiet_s,
            max_event_s,
            fire_gate_mps,
            occupant,
        }
    }

    /// Sets the input unit.
    #[must_use]
    pub fn with_unit(mut self, unit: AccelUnit) -> Self {
        self.unit = unit;
        self
    }

    /// Sets the sign convention.
    #[must_use]
    pub fn with_sign(mut self, sign: SignConvention) -> Self {
        self.sign = sign;
        self
    }

    /// Sets the inflation time, s.
    #[must_use]
    pub fn with_inflation(mut self, inflation_s: f32) -> Self {
        self.inflation_s = inflation_s;
        self
    }

    /// Sets the sensor full scale in the input unit.
    #[must_use]
    pub fn with_full_scale(mut self, full_scale: f32) -> Self {
        self.full_scale = full_scale;
        self
    }

    /// Sets the impact speed, m/s.
    #[must_use]
    pub fn with_impact_speed(mut self, v0_mps: f32) -> Self {
        self.impact_speed_mps = Some(v0_mps);
        self
    }

    /// Sets the time origin.
    #[must_use]
    pub fn with_origin(mut self, origin: TimeOrigin) -> Self {
        self.origin = origin;
        self
    }

    /// Sets the event threshold (m/s^2) and its debounce time (s).
    #[must_use]
    pub fn with_event_threshold(mut self, threshold_mps2: f32, debounce_s: f32) -> Self {
        self.event_threshold_mps2 = threshold_mps2;
        self.debounce_s = debounce_s;
        self
    }

    /// Sets the event end: quiet time below threshold and longest event, s.
    #[must_use]
    pub fn with_event_end(mut self, end_quiet_s: f32, max_event_s: f32) -> Self {
        self.end_quiet_s = end_quiet_s;
        self.max_event_s = max_event_s;
        self
    }

    /// Sets the reference predictor's velocity-change gate, m/s.
    #[must_use]
    pub fn with_fire_gate(mut self, gate_mps: f32) -> Self {
        self.fire_gate_mps = gate_mps;
        self
    }

    /// Sets the occupant's restraint (`None`: unbelted, free flight).
    #[must_use]
    pub fn with_occupant(mut self, occupant: Option<Restraint>) -> Self {
        self.occupant = occupant;
        self
    }

    /// The clearances in use, m.
    pub fn clearances(&self) -> &[f32] {
        &self.clearances_m[..self.clearance_count.min(N)]
    }

    /// Checks every field; the first one out of range is returned.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let t = self.sample_period_s;
        if !(t.is_finite() && (1.0 / MAX_SAMPLE_RATE_HZ..=1.0 / MIN_SAMPLE_RATE_HZ).contains(&t)) {
            return Err(ConfigError::SamplePeriod);
        }
        if self.clearance_count > N {
            return Err(ConfigError::TooManyClearances);
        }
        if self.clearance_count == 0
            || self
                .clearances()
                .iter()
                .any(|c| !(c.is_finite() && *c > 0.0 && *c <= 10.0))
        {
            return Err(ConfigError::Clearance);
        }
        if !(self.inflation_s.is_finite() && (0.0..=1.0).contains(&self.inflation_s)) {
            return Err(ConfigError::InflationTime);
        }
        if self.full_scale.is_nan() || self.full_scale <= 0.0 {
            return Err(ConfigError::FullScale);
        }
        if let Some(v0) = self.impact_speed_mps
            && !(v0.is_finite() && (0.0..=100.0).contains(&v0))
        {
            return Err(ConfigError::ImpactSpeed);
        }
        if !(self.event_threshold_mps2.is_finite() && self.event_threshold_mps2 > 0.0) {
            return Err(ConfigError::EventThreshold);
        }
        let timing_ok = |x: f32| x.is_finite() && (0.0..=60.0).contains(&x);
        if !(timing_ok(self.debounce_s)
            && self.debounce_s <= 0.5
            && timing_ok(self.end_quiet_s)
            && timing_ok(self.max_event_s)
            && self.end_quiet_s >= t
            && self.max_event_s >= self.end_quiet_s)
        {
            return Err(ConfigError::EventTiming);
        }
        if !(self.fire_gate_mps.is_finite() && self.fire_gate_mps >= 0.0) {
            return Err(ConfigError::FireGate);
        }
        if let Some(r) = self.occupant {
            // A `Restraint` is checked when it is built; checked again here
            // (the one place the configuration is), so that every field of
            // a configuration is validated by `validate`.
            Restraint::new(r.slack_m(), r.frequency_hz(), r.damping())?;
        }
        Ok(())
    }

    /// Multiplier from an input sample to deceleration in m/s^2 (positive
    /// when the vehicle slows down).
    pub(crate) fn deceleration_factor(&self) -> f32 {
        let unit = self.unit.to_si();
        match self.sign {
            SignConvention::SaeJ211 => -unit,
            SignConvention::DecelerationPositive => unit,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_capacity_text_states_max_clearances() {
        let text = ConfigError::TooManyClearances.to_string();
        assert!(
            text.contains(&format!("at most {MAX_CLEARANCES}")),
            "{text}"
        );
    }

    #[test]
    fn the_clearance_count_is_checked_by_validate() {
        let c = Config::<2>::new(1.0e-4);
        assert_eq!(
            c.with_clearance_count(0).validate(),
            Err(ConfigError::Clearance)
        );
        assert_eq!(c.with_clearance_count(3).clearance_count, 3);
        assert_eq!(
            c.with_clearance_count(usize::MAX).validate(),
            Err(ConfigError::TooManyClearances)
        );
        // Through a narrower capacity and back: too many stays too many.
        let three = Config::<4>::new(1.0e-4).with_clearances(&[0.1, 0.2, 0.3]);
        let narrow = three.resized::<2>();
        assert_eq!(narrow.validate(), Err(ConfigError::TooManyClearances));
        assert_eq!(
            narrow.resized::<8>().validate(),
            Err(ConfigError::TooManyClearances)
        );
        // Every other field survives.
        let back = three.resized::<8>().resized::<4>();
        assert_eq!(back, three);
    }
}

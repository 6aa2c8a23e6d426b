//! A recorded crash pulse: one acceleration channel read from a test file.

use std::path::PathBuf;

use rttf_core::cfc::CfcClass;
use rttf_core::units::G0;

/// Unit the samples were recorded in (they are held in m/s^2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RecordedUnit {
    /// Multiples of standard gravity, 1 g = 9.80665 m/s^2.
    G,
    /// Metres per second squared.
    MetrePerSecondSquared,
}

impl RecordedUnit {
    /// Metres per second squared per recorded unit.
    pub const fn to_si(self) -> f64 {
        match self {
            RecordedUnit::G => G0,
            RecordedUnit::MetrePerSecondSquared => 1.0,
        }
    }

    /// Short name, as in a CSV header unit.
    pub const fn name(self) -> &'static str {
        match self {
            RecordedUnit::G => "g",
            RecordedUnit::MetrePerSecondSquared => "m/s^2",
        }
    }
}

/// Outcome of [`RecordedPulse::remove_bias_pre_trigger`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[must_use]
pub enum BiasRemoval {
    /// The mean of `samples` pre-trigger samples, `bias_mps2`, was
    /// subtracted from every sample.
    Removed {
        /// The subtracted mean, m/s^2.
        bias_mps2: f64,
        /// Number of samples with `t < 0` it was taken over.
        samples: usize,
    },
    /// No sample has `t < 0`: nothing was changed. A caller should warn
    /// that the record has no pre-trigger data to zero it on.
    NoPreTrigger,
}

/// Why a time axis given as an array cannot carry a [`RecordedPulse`]
/// ([`RecordedPulse::from_time_series`]): each names the sample index
/// (0-based) where the array first goes wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TimeAxisError {
    /// Fewer than two samples: no sample period.
    #[error("{0} samples: at least two are needed for the sample period")]
    TooShort(usize),
    /// The time and acceleration arrays differ in length.
    #[error("{times} times but {samples} accelerations")]
    LengthMismatch {
        /// Length of the time array.
        times: usize,
        /// Length of the acceleration array.
        samples: usize,
    },
    /// A time that is NaN or infinite.
    #[error("time at index {index} is {value}, not a finite number")]
    NonFiniteTime {
        /// Index of the sample.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// An acceleration that is NaN or infinite (a file with one is refused
    /// too).
    #[error("acceleration at index {index} is {value}, not a finite number")]
    NonFiniteSample {
        /// Index of the sample.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// A time not after the previous one.
    #[error(
        "time at index {index} ({time} s) is not after the previous one ({previous} s): time must increase"
    )]
    NotIncreasing {
        /// Index of the sample.
        index: usize,
        /// Its time, s.
        time: f64,
        /// The previous time, s.
        previous: f64,
    },
    /// A step more than 1 % away from the median step.
    #[error(
        "non-uniform time step at index {index}: {step} s, but the median step is {median} s (tolerance 1 %)"
    )]
    NonUniformStep {
        /// Index of the sample that ends the step.
        index: usize,
        /// This step, s.
        step: f64,
        /// The median step, s.
        median: f64,
    },
}

/// One acceleration channel of a crash test, in SI units and SAE J211-1
/// signs (vehicle x forward: a frontal deceleration is negative).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedPulse {
    /// The file the samples came from (as given to the reader, so relative
    /// paths stay relative in messages).
    pub source: PathBuf,
    /// Channel name or code: a CSV column header, an ISO 13499 channel code,
    /// an EV5 curve description.
    pub channel: String,
    /// Sample period, s.
    pub sample_period_s: f64,
    /// Time of the first sample, s from the test's time zero; negative with
    /// pre-trigger data.
    pub t0_s: f64,
    /// Acceleration samples, m/s^2, SAE J211-1 signs.
    pub samples_mps2: Vec<f64>,
    /// The unit of the samples in the file (they were converted on read).
    pub recorded_unit: RecordedUnit,
    /// The CFC filter the file says was already applied, if it says so.
    pub cfc: Option<CfcClass>,
    /// Impact speed, m/s, from the test's metadata, if it has one.
    pub v0_mps: Option<f64>,
    /// Whether the file says its `v0_mps` was itself a guess (CSV
    /// `# v0_source: guess`, as `scale` writes it).
    pub v0_guessed: bool,
    /// Free-form metadata (test number, vehicle, ...), in file order.
    pub metadata: Vec<(String, String)>,
    /// What the channel measures, as the file describes it (EV5 `INSCOM`,
    /// ISO-MME `Name of the channel`); empty where the file says nothing
    /// more than [`RecordedPulse::channel`].
    pub channel_description: String,
    /// How the channel was chosen: `Some` when the vehicle-pulse rule
    /// (`input::channel_rule`) picked it among many, `None` when it was
    /// asked for or is the file's only acceleration.
    pub channel_place: Option<Place>,
    /// The vehicle the channel is on (EV5 `VEHNO`), where the file says.
    pub vehicle: Option<u32>,
    /// Static (residual) crush, m, where the file states it (EV5
    /// `CRHDST`).
    pub static_crush_m: Option<f64>,
    /// What the reader assumed or changed that a user should know (units
    /// taken as g, zero padding cut, ...).
    pub warnings: Vec<String>,
    /// The trailing zero padding the reader cut ([`crate::input::padding`]),
    /// `None` when it cut nothing.
    pub padding_cut: Option<PaddingCut>,
    /// The largest deviation of one time step from the sample period, as a
    /// fraction of the period (readers reject more than 0.01); `None` where
    /// the format has no time column (ISO-MME states its interval).
    pub time_step_deviation: Option<f64>,
    /// For a channel asked for by `--channel`: whether the vehicle-pulse
    /// rule ([`crate::input::channel_rule`]) would ever choose it (`false`
    /// for a dummy, a load cell, a crush-zone channel); `None` when the rule
    /// chose it or the format has no rule.
    pub channel_qualifies: Option<bool>,
    /// The redundant partner of a primary channel the rule chose (EV5
    /// `CHSTAT` `R`, same place and side): its `--channel` selector.
    pub redundant_channel: Option<String>,
}

/// Trailing zero padding cut from a record.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PaddingCut {
    /// Time of the first sample cut, s.
    pub at_s: f64,
    /// Samples cut.
    pub samples: usize,
    /// How many of them were not zero.
    pub not_zero: usize,
}

impl RecordedPulse {
    /// A pulse of `samples_mps2` (m/s^2, SAE J211) from `t0_s` at
    /// `sample_period_s`, with nothing else known.
    pub fn new(
        source: impl Into<PathBuf>,
        channel: impl Into<String>,
        sample_period_s: f64,
        t0_s: f64,
        samples_mps2: Vec<f64>,
        recorded_unit: RecordedUnit,
    ) -> Self {
        Self {
            source: source.into(),
            channel: channel.into(),
            sample_period_s,
            t0_s,
            samples_mps2,
            recorded_unit,
            cfc: None,
            v0_mps: None,
            v0_guessed: false,
            metadata: Vec::new(),
            channel_description: String::new(),
            channel_place: None,
            vehicle: None,
            static_crush_m: None,
            warnings: Vec::new(),
            padding_cut: None,
            time_step_deviation: None,
            channel_qualifies: None,
            redundant_channel: None,
        }
    }

    /// A pulse from a time axis and its samples (m/s^2, SAE J211), with the
    /// readers' rules for a time axis: finite, strictly increasing, each
    /// step within 1 % of the median step, and finite samples. The sample
    /// period is `(t_last - t_first) / (n - 1)` and `t0` the first time,
    /// exactly as the CSV reader takes them, so the same numbers from a
    /// file or from arrays give the very same pulse.
    pub fn from_time_series(
        source: impl Into<PathBuf>,
        channel: impl Into<String>,
        times_s: &[f64],
        samples_mps2: Vec<f64>,
        recorded_unit: RecordedUnit,
    ) -> Result<Self, TimeAxisError> {
        let n = times_s.len();
        if n != samples_mps2.len() {
            return Err(TimeAxisError::LengthMismatch {
                times: n,
                samples: samples_mps2.len(),
            });
        }
        if n < 2 {
            return Err(TimeAxisError::TooShort(n));
        }
        // Branch-free screens first (they vectorise); the index of a fault
        // is looked for only when a screen finds one.
        let all_finite = |x: &[f64]| x.iter().fold(true, |ok, v| ok & v.is_finite());
        if !all_finite(times_s)
            && let Some((index, &value)) = times_s.iter().enumerate().find(|(_, t)| !t.is_finite())
        {
            return Err(TimeAxisError::NonFiniteTime { index, value });
        }
        if !all_finite(&samples_mps2)
            && let Some((index, &value)) = samples_mps2
                .iter()
                .enumerate()
                .find(|(_, a)| !a.is_finite())
        {
            return Err(TimeAxisError::NonFiniteSample { index, value });
        }
        // The CSV reader's rule (`csv::TimeAxis`): increasing, each step
        // within 1 % of the first; an axis that strays is checked exactly
        // against the median step. An axis the branch-free screen passes
        // is one the step-by-step rule passes without a stray step.
        if !crate::input::csv::TimeAxis::uniform(times_s) {
            let mut axis = crate::input::csv::TimeAxis::default();
            let mut strays = false;
            for (i, &t) in times_s.iter().enumerate() {
                match axis.push(i, t) {
                    crate::input::csv::Step::Uniform => {}
                    crate::input::csv::Step::Strays => strays = true,
                    crate::input::csv::Step::NotAfter => {
                        return Err(TimeAxisError::NotIncreasing {
                            index: i,
                            time: t,
                            previous: times_s[i - 1],
                        });
                    }
                }
            }
            if strays {
                crate::input::uniform_step(times_s).map_err(|(index, step, median)| {
                    TimeAxisError::NonUniformStep {
                        index,
                        step,
                        median,
                    }
                })?;
            }
        }
        let period = (times_s[n - 1] - times_s[0]) / (n - 1) as f64;
        Ok(Self::new(
            source,
            channel,
            period,
            times_s[0],
            samples_mps2,
            recorded_unit,
        ))
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples_mps2.len()
    }

    /// `true` when there is no sample (readers never return such a pulse).
    pub fn is_empty(&self) -> bool {
        self.samples_mps2.is_empty()
    }

    /// Sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        1.0 / self.sample_period_s
    }

    /// Time of sample `i`, s: `t0 + i T`.
    pub fn time_of(&self, i: usize) -> f64 {
        self.t0_s + i as f64 * self.sample_period_s
    }

    /// Time of the last sample, s (`t0` when empty).
    pub fn t_end_s(&self) -> f64 {
        self.time_of(self.len().saturating_sub(1))
    }

    /// Index of the sample at time zero: the first sample with
    /// `t >= -T/2`, provided it is within half a period of zero. `None` when
    /// the record starts more than half a period after zero or ends before
    /// it.
    pub fn index_of_time_zero(&self) -> Option<usize> {
        let t = self.sample_period_s;
        if self.is_empty() || t.is_nan() || t <= 0.0 {
            return None;
        }
        // t0 + i T >= -T/2  <=>  i >= -t0/T - 1/2
        let i = (-self.t0_s / t - 0.5).ceil().max(0.0);
        if !i.is_finite() || i >= self.len() as f64 {
            return None;
        }
        let i = i as usize;
        // Guard the rounding of the division at the boundary.
        let i = if i > 0 && self.time_of(i - 1) >= -0.5 * t {
            i - 1
        } else {
            i
        };
        if self.time_of(i).abs() <= 0.5 * t * (1.0 + 1e-9) {
            Some(i)
        } else {
            None
        }
    }

    /// Number of samples with `t < 0` (pre-trigger): those before
    /// [`RecordedPulse::index_of_time_zero`], or all samples whose time is
    /// below `-T/2` when there is no sample at zero.
    pub fn pre_trigger_len(&self) -> usize {
        match self.index_of_time_zero() {
            Some(i) => i,
            None => (0..self.len())
                .take_while(|&i| self.time_of(i) < -0.5 * self.sample_period_s)
                .count(),
        }
    }

    /// Subtracts the mean of the pre-trigger samples (`t < 0`) from every
    /// sample: the sensor's zero offset, which would otherwise integrate to
    /// a velocity ramp. With no pre-trigger sample this is a no-op that
    /// returns [`BiasRemoval::NoPreTrigger`] (not an error: a record that
    /// starts at zero is common; the caller decides whether to warn).
    pub fn remove_bias_pre_trigger(&mut self) -> BiasRemoval {
        let n = self.pre_trigger_len();
        if n == 0 {
            return BiasRemoval::NoPreTrigger;
        }
        let bias = self.samples_mps2[..n].iter().sum::<f64>() / n as f64;
        for x in &mut self.samples_mps2 {
            *x -= bias;
        }
        BiasRemoval::Removed {
            bias_mps2: bias,
            samples: n,
        }
    }

    /// The samples in g (a new vector).
    pub fn samples_g(&self) -> Vec<f64> {
        self.samples_mps2.iter().map(|x| x / G0).collect()
    }

    /// The first metadata value whose key equals `key`, ignoring ASCII case.
    pub fn meta(&self, key: &str) -> Option<&str> {
        self.metadata
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(key))
            .map(|(_, v)| v.as_str())
    }
}

/// Where on the vehicle a record's channel is, in the order of the channel
/// rule (`input::channel_rule`, which picks the vehicle pulse).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Place {
    /// The vehicle's centre of gravity.
    VehicleCg,
    /// The rear-seat crossmember.
    RearSeatCrossmember,
    /// Other occupant-compartment structure (sill, pillar, floor, seat).
    OccupantCompartment,
}

impl Place {
    /// How reports name it.
    pub const fn name(self) -> &'static str {
        match self {
            Place::VehicleCg => "vehicle CG",
            Place::RearSeatCrossmember => "rear-seat crossmember",
            Place::OccupantCompartment => "occupant-compartment structure",
        }
    }
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pulse(t0: f64, n: usize) -> RecordedPulse {
        RecordedPulse::new(
            "x.csv",
            "accel_g",
            1.0e-4,
            t0,
            vec![1.0; n],
            RecordedUnit::G,
        )
    }

    #[test]
    fn time_zero_index() {
        assert_eq!(pulse(-0.0999, 6000).index_of_time_zero(), Some(999));
        assert_eq!(pulse(0.0, 10).index_of_time_zero(), Some(0));
        // Within half a period either side.
        assert_eq!(pulse(-0.00014, 10).index_of_time_zero(), Some(1));
        assert_eq!(pulse(0.00004, 10).index_of_time_zero(), Some(0));
        assert_eq!(pulse(0.001, 10).index_of_time_zero(), None);
        assert_eq!(pulse(-0.01, 10).index_of_time_zero(), None);
    }

    #[test]
    fn bias_removal() {
        let mut p = pulse(-0.0002, 5);
        p.samples_mps2 = vec![1.0, 3.0, 10.0, 10.0, 10.0];
        assert_eq!(
            p.remove_bias_pre_trigger(),
            BiasRemoval::Removed {
                bias_mps2: 2.0,
                samples: 2
            }
        );
        assert_eq!(p.samples_mps2, vec![-1.0, 1.0, 8.0, 8.0, 8.0]);
        let mut q = pulse(0.0, 3);
        assert_eq!(q.remove_bias_pre_trigger(), BiasRemoval::NoPreTrigger);
        assert_eq!(q.samples_mps2, vec![1.0; 3]);
    }

    #[test]
    fn time_series_is_checked_and_named_by_index() {
        let t: Vec<f64> = (0..100).map(|i| f64::from(i) * 1e-4).collect();
        let a = vec![-9.80665; 100];
        let p = RecordedPulse::from_time_series("x", "a", &t, a.clone(), RecordedUnit::G).unwrap();
        // The CSV reader's period and start: (t_last - t_first) / (n - 1).
        assert_eq!(p.sample_period_s, t[99] / 99.0);
        assert_eq!(p.t0_s, 0.0);
        let err = |t: &[f64], a: Vec<f64>| {
            RecordedPulse::from_time_series("x", "a", t, a, RecordedUnit::G).unwrap_err()
        };
        let mut nan = t.clone();
        nan[37] = f64::NAN;
        assert!(matches!(
            err(&nan, a.clone()),
            TimeAxisError::NonFiniteTime { index: 37, .. }
        ));
        let mut back = t.clone();
        back[50] = back[49];
        assert!(matches!(
            err(&back, a.clone()),
            TimeAxisError::NotIncreasing { index: 50, .. }
        ));
        let mut jump = t.clone();
        for x in &mut jump[60..] {
            *x += 5e-5;
        }
        assert!(matches!(
            err(&jump, a.clone()),
            TimeAxisError::NonUniformStep { index: 60, .. }
        ));
        let mut inf = a.clone();
        inf[12] = f64::INFINITY;
        assert!(matches!(
            err(&t, inf),
            TimeAxisError::NonFiniteSample { index: 12, .. }
        ));
        assert_eq!(
            err(&t, a[..99].to_vec()),
            TimeAxisError::LengthMismatch {
                times: 100,
                samples: 99
            }
        );
        assert_eq!(err(&t[..1], a[..1].to_vec()), TimeAxisError::TooShort(1));
        assert!(
            err(&nan, a.clone())
                .to_string()
                .starts_with("time at index 37 is NaN")
        );
    }

    #[test]
    fn rate_and_times() {
        let p = pulse(-0.001, 11);
        assert!((p.sample_rate_hz() - 10_000.0).abs() < 1e-9);
        assert!((p.time_of(10) - 0.0).abs() < 1e-15);
        assert!((p.t_end_s() - 0.0).abs() < 1e-15);
    }
}

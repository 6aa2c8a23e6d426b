//! The configuration a `Configure` carries: [`LinkConfig`], the mirror of
//! core's [`Config`] (with the fire policy and the fire algorithm), and
//! [`LinkAlgorithm`], an algorithm as kind and parameter values.

use rttf_core::Config;
use rttf_core::sensing::{Algorithm, AlgorithmKind, ParamError};
use rttf_core::{AccelUnit, SignConvention, TimeOrigin};

use super::{FirePolicy, MAX_ALGORITHM_PARAMS, MAX_CLEARANCES};

/// `LinkConfig::from_config` could not carry the configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkConfigError {
    /// More than [`MAX_CLEARANCES`] clearances (or none).
    ClearanceCount,
}

impl core::fmt::Display for LinkConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("the link carries 1 to 8 clearances")
    }
}

impl core::error::Error for LinkConfigError {}

/// A fire algorithm on the wire: its kind and its parameters in table
/// order ([`AlgorithmKind::params`]), SI units.
///
/// The link holds no copy of the parameter tables: the count and order are
/// the table's, and the values are range-checked by [`Algorithm::set_index`]
/// when the device builds the algorithm ([`LinkAlgorithm::to_algorithm`]).
///
/// ```
/// use rttf_core::sensing::Algorithm;
/// use rttf_link::LinkAlgorithm;
/// let a: Algorithm = "window:window=0.01,threshold=1.5".parse().unwrap();
/// let wire = LinkAlgorithm::from_algorithm(&a);
/// assert_eq!(wire.params(), &[0.01, 1.5]);
/// assert_eq!(wire.to_algorithm().unwrap(), a);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkAlgorithm {
    /// Which built-in.
    pub kind: AlgorithmKind,
    /// The values, in table order; the first `kind.params().len()` are used.
    pub values: [f32; MAX_ALGORITHM_PARAMS],
}

/// [`LinkAlgorithm::to_algorithm`] refused a value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlgorithmRejected {
    /// Index of the parameter in the table.
    pub index: u8,
    /// Why (its range, from the table).
    pub error: ParamError,
}

impl LinkAlgorithm {
    /// The kind with its default parameters.
    pub fn defaults(kind: AlgorithmKind) -> Self {
        Self::from_algorithm(&Algorithm::new(kind))
    }

    /// The kind and parameters of `algorithm`.
    pub fn from_algorithm(algorithm: &Algorithm) -> Self {
        let mut values = [0.0; MAX_ALGORITHM_PARAMS];
        for (d, s) in values.iter_mut().zip(algorithm.param_values()) {
            *d = *s;
        }
        Self {
            kind: algorithm.kind(),
            values,
        }
    }

    /// The parameters in use, in table order.
    pub fn params(&self) -> &[f32] {
        let n = self.kind.params().len().min(MAX_ALGORITHM_PARAMS);
        self.values.get(..n).unwrap_or(&[])
    }

    /// Builds the algorithm, checking every value against its table row.
    pub fn to_algorithm(&self) -> Result<Algorithm, AlgorithmRejected> {
        let mut a = Algorithm::new(self.kind);
        for (i, &v) in self.params().iter().enumerate() {
            a.set_index(i, v).map_err(|error| AlgorithmRejected {
                index: i as u8,
                error,
            })?;
        }
        Ok(a)
    }
}

/// Everything needed to build the same [`Config`] on both ends (`Configure`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkConfig {
    /// Sample period, s.
    pub sample_period_s: f32,
    /// Unit of the samples.
    pub unit: AccelUnit,
    /// Sign convention of the samples.
    pub sign: SignConvention,
    /// Time origin.
    pub origin: TimeOrigin,
    /// Clearances in use (1 to [`MAX_CLEARANCES`]).
    pub clearance_count: u8,
    /// Clearances, m; the first `clearance_count` are used.
    pub clearances_m: [f32; MAX_CLEARANCES],
    /// Bag inflation time, s.
    pub inflation_s: f32,
    /// Sensor full scale in the input unit (`f32::INFINITY` for none).
    pub full_scale: f32,
    /// Impact speed, m/s, if known.
    pub impact_speed_mps: Option<f32>,
    /// Event threshold, m/s^2.
    pub event_threshold_mps2: f32,
    /// Debounce time, s.
    pub debounce_s: f32,
    /// Quiet time that ends an event, s.
    pub end_quiet_s: f32,
    /// Longest event, s.
    pub max_event_s: f32,
    /// Reference predictor's velocity-change gate, m/s.
    pub fire_gate_mps: f32,
    /// What drives the device's fire line.
    pub fire_policy: FirePolicy,
    /// The fire algorithm the device runs beside the evaluator
    /// (`Sensor<Algorithm>`, latched per event); when given, its decision
    /// drives the fire line too, and every `Status` carries its fire step.
    pub algorithm: Option<LinkAlgorithm>,
}

impl LinkConfig {
    /// Carries `config` (every field), with the default fire policy.
    pub fn from_config<const N: usize>(config: &Config<N>) -> Result<Self, LinkConfigError> {
        let used = config.clearances();
        if used.is_empty() || used.len() > MAX_CLEARANCES || config.clearance_count > N {
            return Err(LinkConfigError::ClearanceCount);
        }
        let mut clearances_m = [0.0; MAX_CLEARANCES];
        for (dst, src) in clearances_m.iter_mut().zip(used) {
            *dst = *src;
        }
        // Every field by name, no `..`: a new core field does not compile
        // here until the link carries it.
        let Config {
            sample_period_s,
            unit,
            sign,
            clearances_m: _,
            clearance_count: _,
            inflation_s,
            full_scale,
            impact_speed_mps,
            origin,
            event_threshold_mps2,
            debounce_s,
            end_quiet_s,
            max_event_s,
            fire_gate_mps,
        } = *config;
        Ok(Self {
            sample_period_s,
            unit,
            sign,
            origin,
            clearance_count: used.len() as u8,
            clearances_m,
            inflation_s,
            full_scale,
            impact_speed_mps,
            event_threshold_mps2,
            debounce_s,
            end_quiet_s,
            max_event_s,
            fire_gate_mps,
            fire_policy: FirePolicy::default(),
            algorithm: None,
        })
    }

    /// Sets the fire algorithm the device runs.
    #[must_use]
    pub fn with_algorithm(mut self, algorithm: &Algorithm) -> Self {
        self.algorithm = Some(LinkAlgorithm::from_algorithm(algorithm));
        self
    }

    /// Sets the fire policy.
    #[must_use]
    pub fn with_fire_policy(mut self, policy: FirePolicy) -> Self {
        self.fire_policy = policy;
        self
    }

    /// The clearances in use, m.
    pub fn clearances(&self) -> &[f32] {
        let n = (self.clearance_count as usize).min(MAX_CLEARANCES);
        self.clearances_m.get(..n).unwrap_or(&[])
    }

    /// The same [`Config`] for an evaluator of capacity `N`. Not validated
    /// here: [`rttf_core::Evaluator::new`] does (more clearances than `N` is its
    /// `TooManyClearances`).
    pub fn to_config<const N: usize>(&self) -> Config<N> {
        // The clearances as the builder records them (a count over `N` is
        // kept for validation to report); every other field by name, with
        // no `..`: a new core field does not compile here.
        let with = Config::<N>::new(self.sample_period_s).with_clearances(self.clearances());
        Config {
            sample_period_s: self.sample_period_s,
            unit: self.unit,
            sign: self.sign,
            clearances_m: with.clearances_m,
            clearance_count: with.clearance_count,
            inflation_s: self.inflation_s,
            full_scale: self.full_scale,
            impact_speed_mps: self.impact_speed_mps,
            origin: self.origin,
            event_threshold_mps2: self.event_threshold_mps2,
            debounce_s: self.debounce_s,
            end_quiet_s: self.end_quiet_s,
            max_event_s: self.max_event_s,
            fire_gate_mps: self.fire_gate_mps,
        }
    }
}

//! The configuration a `Configure` carries: [`LinkConfig`], the mirror of
//! core's [`Config`] (with the fire policy and the fire algorithm), and
//! [`LinkAlgorithm`], an algorithm as kind and parameter values.

use rttf_core::sensing::{Algorithm, AlgorithmKind, ParamError};
use rttf_core::{Config, ConfigError};

use super::{FirePolicy, MAX_ALGORITHM_PARAMS, MAX_CLEARANCES};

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
///
/// The evaluator's part is core's own [`Config`] at the link's capacity
/// ([`MAX_CLEARANCES`], core's): the link keeps no copy of its fields.
/// [`LinkConfig::from_config`] and [`LinkConfig::to_config`] go through
/// [`Config::resized`], the one conversion between capacities, and the
/// codec builds the `Config` field by field with no `..`, so a new core
/// field breaks the build in those two places until the wire carries it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkConfig {
    /// The evaluator's configuration (1 to [`MAX_CLEARANCES`] clearances).
    pub core: Config<MAX_CLEARANCES>,
    /// What drives the device's fire line.
    pub fire_policy: FirePolicy,
    /// The fire algorithm the device runs beside the evaluator
    /// (`Sensor<Algorithm>`, latched per event); when given, its decision
    /// drives the fire line too, and every `Status` carries its fire step.
    pub algorithm: Option<LinkAlgorithm>,
}

impl LinkConfig {
    /// Carries `config` (every field), with the default fire policy.
    /// Validated by core ([`Config::validate`], at the link's capacity):
    /// the link carries only what a device can build, and its error is
    /// core's (too many clearances for the link is
    /// [`ConfigError::TooManyClearances`]).
    pub fn from_config<const N: usize>(config: &Config<N>) -> Result<Self, ConfigError> {
        let core = config.resized::<MAX_CLEARANCES>();
        core.validate()?;
        Ok(Self {
            core,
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
        self.core.clearances()
    }

    /// The same [`Config`] for an evaluator of capacity `N`. Not validated
    /// here: [`rttf_core::Evaluator::new`] does (more clearances than `N`
    /// is its `TooManyClearances`).
    pub fn to_config<const N: usize>(&self) -> Config<N> {
        self.core.resized::<N>()
    }
}

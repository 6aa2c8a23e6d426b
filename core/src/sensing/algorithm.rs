//! [`Algorithm`]: any of the built-in fire algorithms, chosen and
//! configured by name, and what needs every algorithm known: each kind's
//! parameter table ([`AlgorithmKind::params`]) and the message of a
//! [`ParamError`], which lists that table.

use super::{
    AlgorithmKind, Combined, DvGate, FireAlgorithm, Immunity, Param, ParamError, Predicted,
    SensingInput, VtBoundary, Window,
};

/// `match` over the variants of an [`Algorithm`], with the same body for
/// each (they differ in type only): `each_builtin!(algorithm, a => body)`
/// binds `a` to the concrete algorithm, so `body` is compiled once per
/// built-in with its `decide` inlined (a host replaying recorded inputs
/// uses it to leave the kind's `match` out of its inner loop).
#[macro_export]
macro_rules! each_builtin {
    ($algorithm:expr, $a:ident => $body:expr) => {
        match $algorithm {
            $crate::sensing::Algorithm::DvGate($a) => $body,
            $crate::sensing::Algorithm::Window($a) => $body,
            $crate::sensing::Algorithm::Predicted($a) => $body,
            $crate::sensing::Algorithm::Immunity($a) => $body,
            $crate::sensing::Algorithm::VtBoundary($a) => $body,
            $crate::sensing::Algorithm::Combined($a) => $body,
        }
    };
}

impl AlgorithmKind {
    /// Most parameters any built-in has (the longest table).
    pub const MAX_PARAMS: usize = max_params();

    /// The parameter table.
    ///
    /// ```
    /// use rttf_core::sensing::{AlgorithmKind, Unit};
    /// for p in AlgorithmKind::Window.params() {
    ///     println!("{} [{}] default {} ({} to {}): {}", p.name, p.unit.symbol(), p.default, p.min, p.max, p.doc);
    /// }
    /// let gate = &AlgorithmKind::DvGate.params()[0];
    /// assert_eq!((gate.name, gate.unit, gate.default), ("gate", Unit::MetrePerSecond, 3.7));
    /// ```
    pub const fn params(self) -> &'static [Param] {
        match self {
            AlgorithmKind::DvGate => &DvGate::PARAMS,
            AlgorithmKind::Window => &Window::PARAMS,
            AlgorithmKind::Predicted => &Predicted::PARAMS,
            AlgorithmKind::Immunity => &Immunity::PARAMS,
            AlgorithmKind::VtBoundary => &VtBoundary::PARAMS,
            AlgorithmKind::Combined => &Combined::PARAMS,
        }
    }

    /// The row of the parameter named `name`.
    pub fn param(self, name: &str) -> Option<&'static Param> {
        self.params().iter().find(|p| p.name == name)
    }
}

const fn max_params() -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < AlgorithmKind::ALL.len() {
        let k = AlgorithmKind::ALL[i].params().len();
        if k > n {
            n = k;
        }
        i += 1;
    }
    n
}

impl core::fmt::Display for ParamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let list = |f: &mut core::fmt::Formatter<'_>, k: AlgorithmKind| {
            for (i, p) in k.params().iter().enumerate() {
                let sep = if i == 0 { "" } else { ", " };
                write!(f, "{sep}{} [{}]", p.name, p.unit.symbol())?;
            }
            Ok(())
        };
        match *self {
            ParamError::UnknownAlgorithm => {
                f.write_str("unknown fire algorithm (")?;
                for (i, k) in AlgorithmKind::ALL.iter().enumerate() {
                    let sep = if i == 0 { "" } else { ", " };
                    write!(f, "{sep}{k}")?;
                }
                f.write_str(")")
            }
            ParamError::UnknownParameter { algorithm } => {
                write!(f, "{algorithm} has no such parameter; it has ")?;
                list(f, algorithm)
            }
            ParamError::OutOfRange {
                algorithm,
                param,
                value,
            } => write!(
                f,
                "{algorithm}: {} = {value} {u} is outside {} to {} {u} ({})",
                param.name,
                param.min,
                param.max,
                param.doc,
                u = param.unit.symbol()
            ),
            ParamError::InvalidValue { algorithm, param } => write!(
                f,
                "{algorithm}: {} needs a number in {} ({} to {})",
                param.name,
                param.unit.symbol(),
                param.min,
                param.max
            ),
            ParamError::Syntax { algorithm } => {
                write!(
                    f,
                    "{algorithm}: parameters are written name=value, comma-separated: "
                )?;
                list(f, algorithm)
            }
        }
    }
}

impl core::error::Error for ParamError {}

/// Any of the built-in fire algorithms, chosen and configured by name.
///
/// ```
/// use rttf_core::sensing::{Algorithm, AlgorithmKind, ParamError};
///
/// let mut a = Algorithm::new(AlgorithmKind::Predicted); // the defaults
/// a.set("horizon", 0.025).unwrap();
/// assert_eq!(a.get("horizon"), Some(0.025));
/// // Out of range: a typed error that names the parameter and its range.
/// let e = a.set("horizon", 2.0).unwrap_err();
/// assert!(matches!(e, ParamError::OutOfRange { param, .. } if param.name == "horizon"));
/// assert_eq!(
///     e.to_string(),
///     "predicted: horizon = 2 s is outside 0 to 0.1 s (projection horizon: the bag's inflation time)"
/// );
/// // The same from a specification, numbers in SI:
/// let b: Algorithm = "predicted:horizon=0.025".parse().unwrap();
/// assert_eq!(a, b);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Algorithm {
    /// `dv-gate`.
    DvGate(DvGate),
    /// `window`.
    Window(Window),
    /// `predicted`.
    Predicted(Predicted),
    /// `immunity`.
    Immunity(Immunity),
    /// `vt-boundary`.
    VtBoundary(VtBoundary),
    /// `combined`.
    Combined(Combined),
}

impl Algorithm {
    /// The algorithm `kind` with its default parameters.
    pub fn new(kind: AlgorithmKind) -> Self {
        match kind {
            AlgorithmKind::DvGate => Algorithm::DvGate(DvGate::default()),
            AlgorithmKind::Window => Algorithm::Window(Window::default()),
            AlgorithmKind::Predicted => Algorithm::Predicted(Predicted::default()),
            AlgorithmKind::Immunity => Algorithm::Immunity(Immunity::default()),
            AlgorithmKind::VtBoundary => Algorithm::VtBoundary(VtBoundary::default()),
            AlgorithmKind::Combined => Algorithm::Combined(Combined::default()),
        }
    }

    /// Which algorithm this is.
    pub fn kind(&self) -> AlgorithmKind {
        match self {
            Algorithm::DvGate(_) => AlgorithmKind::DvGate,
            Algorithm::Window(_) => AlgorithmKind::Window,
            Algorithm::Predicted(_) => AlgorithmKind::Predicted,
            Algorithm::Immunity(_) => AlgorithmKind::Immunity,
            Algorithm::VtBoundary(_) => AlgorithmKind::VtBoundary,
            Algorithm::Combined(_) => AlgorithmKind::Combined,
        }
    }

    fn values(&self) -> &[f32] {
        each_builtin!(self, a => a.values())
    }

    /// The values of the parameters, in table order ([`AlgorithmKind::params`]).
    pub fn param_values(&self) -> &[f32] {
        self.values()
    }

    /// Sets the parameter at `index` of the table (value in its SI unit)
    /// after checking its range; resets the algorithm. On an error nothing
    /// changes.
    pub fn set_index(&mut self, index: usize, value: f32) -> Result<(), ParamError> {
        each_builtin!(self, a => a.set_index(index, value))?;
        self.reset();
        Ok(())
    }

    /// The value of parameter `name`, in its SI unit.
    pub fn get(&self, name: &str) -> Option<f32> {
        let i = self.kind().params().iter().position(|p| p.name == name)?;
        self.values().get(i).copied()
    }

    /// Sets parameter `name` (value in its SI unit) after checking its
    /// range; resets the algorithm. On an error nothing changes.
    pub fn set(&mut self, name: &str, value: f32) -> Result<(), ParamError> {
        let kind = self.kind();
        let i = kind
            .params()
            .iter()
            .position(|p| p.name == name)
            .ok_or(ParamError::UnknownParameter { algorithm: kind })?;
        self.set_index(i, value)
    }

    /// An algorithm from a specification `NAME` or `NAME:k=v,k=v,...`
    /// (unset parameters keep their defaults; spaces around names and
    /// values are ignored). `value` reads one value's text for a parameter
    /// and returns it in the parameter's SI unit, or `None` when it cannot:
    /// a host passes its unit-aware reader here; [`str::parse`] into an
    /// [`Algorithm`] uses plain SI numbers.
    ///
    /// ```
    /// use rttf_core::sensing::{Algorithm, ParamError};
    /// // A reader that takes milliseconds for durations, SI otherwise.
    /// let ms = |p: &rttf_core::sensing::Param, text: &str| {
    ///     let (num, scale) = match text.strip_suffix("ms") {
    ///         Some(n) => (n, 1e-3),
    ///         None => (text, 1.0),
    ///     };
    ///     num.parse::<f32>().ok().map(|x| x * scale)
    /// };
    /// let a = Algorithm::from_spec("window: window=20ms, threshold=1.5", ms).unwrap();
    /// assert_eq!(a.get("window"), Some(20.0 * 1e-3));
    /// let e = Algorithm::from_spec("window:threshold=fast", ms).unwrap_err();
    /// assert!(matches!(e, ParamError::InvalidValue { param, .. } if param.name == "threshold"));
    /// assert_eq!(Algorithm::from_spec("rocket", ms), Err(ParamError::UnknownAlgorithm));
    /// ```
    pub fn from_spec<F>(spec: &str, mut value: F) -> Result<Self, ParamError>
    where
        F: FnMut(&Param, &str) -> Option<f32>,
    {
        let (name, rest) = match spec.split_once(':') {
            Some((n, r)) => (n.trim(), Some(r)),
            None => (spec.trim(), None),
        };
        let kind = AlgorithmKind::from_name(name).ok_or(ParamError::UnknownAlgorithm)?;
        let mut algorithm = Self::new(kind);
        let items = rest.into_iter().flat_map(|r| r.split(','));
        for item in items.map(str::trim).filter(|s| !s.is_empty()) {
            let (k, v) = item
                .split_once('=')
                .ok_or(ParamError::Syntax { algorithm: kind })?;
            let (k, v) = (k.trim(), v.trim());
            let param = kind
                .param(k)
                .ok_or(ParamError::UnknownParameter { algorithm: kind })?;
            let x = value(param, v).ok_or(ParamError::InvalidValue {
                algorithm: kind,
                param,
            })?;
            algorithm.set(k, x)?;
        }
        Ok(algorithm)
    }
}

impl core::str::FromStr for Algorithm {
    type Err = ParamError;

    /// `NAME` or `NAME:k=v,...` with plain SI numbers ([`Algorithm::from_spec`]).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::from_spec(s, |_, text| text.parse::<f32>().ok())
    }
}

impl FireAlgorithm for Algorithm {
    fn reset(&mut self) {
        each_builtin!(self, a => a.reset());
    }

    fn decide(&mut self, input: &SensingInput) -> bool {
        each_builtin!(self, a => a.decide(input))
    }
}

macro_rules! from_builtin {
    ($($variant:ident),+) => {$(
        impl From<$variant> for Algorithm {
            fn from(a: $variant) -> Self {
                Algorithm::$variant(a)
            }
        }
    )+};
}
from_builtin!(DvGate, Window, Predicted, Immunity, VtBoundary, Combined);

//! The built-in algorithms by name, and their parameter tables.
//!
//! One table per algorithm, defined once here: a host command line
//! (`--algorithm NAME:k=v,...`), the C interface and a firmware all take the
//! same names and are validated against the same ranges. Values are SI
//! (m, s, m/s); a host that reads `10ms` converts before it sets.

use super::{
    Combined, DvGate, FireAlgorithm, Immunity, Predicted, SensingInput, VtBoundary, Window,
};

/// The SI unit of a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// Metre (a length: clearance, displacement).
    Metre,
    /// Second (a duration: window, inflation time).
    Second,
    /// Metre per second (a velocity change).
    MetrePerSecond,
}

impl Unit {
    /// The unit's symbol: `m`, `s` or `m/s`.
    pub const fn symbol(self) -> &'static str {
        match self {
            Unit::Metre => "m",
            Unit::Second => "s",
            Unit::MetrePerSecond => "m/s",
        }
    }
}

/// One row of an algorithm's parameter table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Param {
    /// Name, as written in `NAME:k=v` (lower case, ASCII).
    pub name: &'static str,
    /// SI unit of the value.
    pub unit: Unit,
    /// Default value, in `unit`.
    pub default: f32,
    /// Smallest valid value, in `unit` (inclusive).
    pub min: f32,
    /// Largest valid value, in `unit` (inclusive).
    pub max: f32,
    /// What the parameter is, in a few words.
    pub doc: &'static str,
}

impl Param {
    /// Whether `value` is finite and within `[min, max]`.
    pub fn accepts(&self, value: f32) -> bool {
        value.is_finite() && value >= self.min && value <= self.max
    }
}

/// A built-in algorithm's name.
///
/// The discriminants are the algorithm's stable code
/// ([`AlgorithmKind::code`]): the byte the replay link carries in its
/// `Configure` and the `RTTF_ALGORITHM_*` value of the C interface. 0 is
/// never a kind ("no algorithm" on the link); a new kind takes the next
/// free code, and no code is ever reused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum AlgorithmKind {
    /// `dv-gate`: the evaluator's reference predictor ([`DvGate`]). Code 1.
    DvGate = 1,
    /// `window`: moving-window velocity change threshold ([`Window`]). Code 2.
    Window = 2,
    /// `predicted`: predicted displacement gated by severity ([`Predicted`]). Code 3.
    Predicted = 3,
    /// `immunity`: velocity–displacement immunity box ([`Immunity`]). Code 4.
    Immunity = 4,
    /// `vt-boundary`: velocity–time boundary ([`VtBoundary`]). Code 5.
    VtBoundary = 5,
    /// `combined`: velocity–time boundary gated by the windowed velocity
    /// change ([`Combined`]). Code 6.
    Combined = 6,
}

impl AlgorithmKind {
    /// Every built-in, in the order of the module docs.
    pub const ALL: [AlgorithmKind; 6] = [
        AlgorithmKind::DvGate,
        AlgorithmKind::Window,
        AlgorithmKind::Predicted,
        AlgorithmKind::Immunity,
        AlgorithmKind::VtBoundary,
        AlgorithmKind::Combined,
    ];

    /// Most parameters any built-in has (the longest table).
    pub const MAX_PARAMS: usize = max_params();

    /// The stable code (the discriminant): 1 `dv-gate`, 2 `window`,
    /// 3 `predicted`, 4 `immunity`, 5 `vt-boundary`, 6 `combined`.
    ///
    /// ```
    /// use rttf_core::sensing::AlgorithmKind;
    /// for k in AlgorithmKind::ALL {
    ///     assert_eq!(AlgorithmKind::from_code(k.code()), Some(k));
    /// }
    /// assert_eq!(AlgorithmKind::from_code(0), None);
    /// ```
    pub const fn code(self) -> u8 {
        self as u8
    }

    /// The kind of a code, `None` for 0 and unknown codes.
    pub const fn from_code(code: u8) -> Option<Self> {
        match code {
            1 => Some(AlgorithmKind::DvGate),
            2 => Some(AlgorithmKind::Window),
            3 => Some(AlgorithmKind::Predicted),
            4 => Some(AlgorithmKind::Immunity),
            5 => Some(AlgorithmKind::VtBoundary),
            6 => Some(AlgorithmKind::Combined),
            _ => None,
        }
    }

    /// The name: `dv-gate`, `window`, `predicted`, `immunity`,
    /// `vt-boundary` or `combined`.
    pub const fn name(self) -> &'static str {
        match self {
            AlgorithmKind::DvGate => "dv-gate",
            AlgorithmKind::Window => "window",
            AlgorithmKind::Predicted => "predicted",
            AlgorithmKind::Immunity => "immunity",
            AlgorithmKind::VtBoundary => "vt-boundary",
            AlgorithmKind::Combined => "combined",
        }
    }

    /// The kind with this name (exact, lower case).
    ///
    /// ```
    /// use rttf_core::sensing::AlgorithmKind;
    /// assert_eq!(AlgorithmKind::from_name("window"), Some(AlgorithmKind::Window));
    /// assert_eq!(AlgorithmKind::from_name("Window"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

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

    /// One line on what the algorithm does.
    pub const fn summary(self) -> &'static str {
        match self {
            AlgorithmKind::DvGate => {
                "reference predictor: dv above a gate and the travel projected over the inflation time reaches the clearance"
            }
            AlgorithmKind::Window => "velocity change over a moving window reaches a threshold",
            AlgorithmKind::Predicted => {
                "travel projected over the inflation time reaches the clearance, gated by the windowed velocity change"
            }
            AlgorithmKind::Immunity => {
                "velocity change leaves the velocity-displacement immunity box before the travel does"
            }
            AlgorithmKind::VtBoundary => {
                "velocity change since time zero crosses a floor-and-parabola velocity-time boundary"
            }
            AlgorithmKind::Combined => {
                "velocity-time boundary crossed while the velocity change over a short window reaches a severity"
            }
        }
    }
}

impl core::fmt::Display for AlgorithmKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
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

/// A parameter or algorithm specification that cannot be used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamError {
    /// The algorithm name is none of [`AlgorithmKind::ALL`].
    UnknownAlgorithm,
    /// The algorithm has no parameter of that name.
    UnknownParameter {
        /// The algorithm.
        algorithm: AlgorithmKind,
    },
    /// The value is not finite or outside the parameter's range.
    OutOfRange {
        /// The algorithm.
        algorithm: AlgorithmKind,
        /// The parameter's row: its name, unit and range.
        param: &'static Param,
        /// The value given, in the parameter's unit.
        value: f32,
    },
    /// The value's text could not be read as a number.
    InvalidValue {
        /// The algorithm.
        algorithm: AlgorithmKind,
        /// The parameter's row.
        param: &'static Param,
    },
    /// A `k=v` item without `=`, or an empty name.
    Syntax {
        /// The algorithm.
        algorithm: AlgorithmKind,
    },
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

/// Checks `value` against row `index` of `kind`'s table.
pub(crate) fn check(kind: AlgorithmKind, index: usize, value: f32) -> Result<f32, ParamError> {
    match kind.params().get(index) {
        Some(param) if param.accepts(value) => Ok(value),
        Some(param) => Err(ParamError::OutOfRange {
            algorithm: kind,
            param,
            value,
        }),
        // Only reachable by a wrong index inside this crate.
        None => Err(ParamError::UnknownParameter { algorithm: kind }),
    }
}

/// The defaults of a table, as an array.
pub(crate) const fn defaults<const K: usize>(table: &[Param; K]) -> [f32; K] {
    let mut out = [0.0; K];
    let mut i = 0;
    while i < K {
        out[i] = table[i].default;
        i += 1;
    }
    out
}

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
        match self {
            Algorithm::DvGate(a) => a.values(),
            Algorithm::Window(a) => a.values(),
            Algorithm::Predicted(a) => a.values(),
            Algorithm::Immunity(a) => a.values(),
            Algorithm::VtBoundary(a) => a.values(),
            Algorithm::Combined(a) => a.values(),
        }
    }

    /// The values of the parameters, in table order ([`AlgorithmKind::params`]).
    pub fn param_values(&self) -> &[f32] {
        self.values()
    }

    /// Sets the parameter at `index` of the table (value in its SI unit)
    /// after checking its range; resets the algorithm. On an error nothing
    /// changes.
    pub fn set_index(&mut self, index: usize, value: f32) -> Result<(), ParamError> {
        let kind = self.kind();
        let value = check(kind, index, value)?;
        match self {
            Algorithm::DvGate(a) => a.set_value(index, value),
            Algorithm::Window(a) => a.set_value(index, value),
            Algorithm::Predicted(a) => a.set_value(index, value),
            Algorithm::Immunity(a) => a.set_value(index, value),
            Algorithm::VtBoundary(a) => a.set_value(index, value),
            Algorithm::Combined(a) => a.set_value(index, value),
        }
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
        match self {
            Algorithm::DvGate(a) => a.reset(),
            Algorithm::Window(a) => a.reset(),
            Algorithm::Predicted(a) => a.reset(),
            Algorithm::Immunity(a) => a.reset(),
            Algorithm::VtBoundary(a) => a.reset(),
            Algorithm::Combined(a) => a.reset(),
        }
    }

    fn decide(&mut self, input: &SensingInput) -> bool {
        match self {
            Algorithm::DvGate(a) => a.decide(input),
            Algorithm::Window(a) => a.decide(input),
            Algorithm::Predicted(a) => a.decide(input),
            Algorithm::Immunity(a) => a.decide(input),
            Algorithm::VtBoundary(a) => a.decide(input),
            Algorithm::Combined(a) => a.decide(input),
        }
    }
}

impl From<DvGate> for Algorithm {
    fn from(a: DvGate) -> Self {
        Algorithm::DvGate(a)
    }
}

impl From<Window> for Algorithm {
    fn from(a: Window) -> Self {
        Algorithm::Window(a)
    }
}

impl From<Predicted> for Algorithm {
    fn from(a: Predicted) -> Self {
        Algorithm::Predicted(a)
    }
}

impl From<Immunity> for Algorithm {
    fn from(a: Immunity) -> Self {
        Algorithm::Immunity(a)
    }
}

impl From<VtBoundary> for Algorithm {
    fn from(a: VtBoundary) -> Self {
        Algorithm::VtBoundary(a)
    }
}

impl From<Combined> for Algorithm {
    fn from(a: Combined) -> Self {
        Algorithm::Combined(a)
    }
}

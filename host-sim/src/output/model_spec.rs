//! The parameters that define a closed-form or impact model ([`ModelSpec`]),
//! as `rttf-sim synth` takes them and records them in the file, and as
//! `check` and the scorecard rebuild the model from them.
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

use rttf_core::models::{Kelvin, Maxwell, Model, ModelError, ModelKind, StandardSolid};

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

    /// Builds the model (the [module docs](self) list the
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

/// Builds a pulse-shape model from a velocity change and a duration and/or
/// crush (the `--delta-v` forms; [`ModelSpec::build`] uses it for the
/// pulse shapes).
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

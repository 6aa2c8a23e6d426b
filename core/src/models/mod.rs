//! Closed-form crash pulse models, in `f64`.
//!
//! These are the reference the `f32` streaming core is judged against: each
//! model gives the deceleration `d(t)`, the velocity change `dv(t)`, the
//! vehicle displacement `x(t)` and the sled displacement (unbelted occupant
//! free-flight travel relative to the vehicle) `s(t)` in closed form, and
//! inverts `s(t) = delta` with the bracketed solve of [`crate::solve`].
//!
//! Conventions, for every model and every method:
//!
//! * SI units: s, m, m/s, m/s^2. Time zero is first contact (the start of the
//!   pulse).
//! * Deceleration `d >= 0` slows the vehicle (`d = -a_x` of SAE J211-1);
//!   `dv(t) = integral_0^t d`, vehicle velocity `v = v0 - dv`,
//!   `x(t) = integral_0^t v`, `s(t) = integral_0^t dv = v0 t - x(t)`.
//! * `x` and `s` are each evaluated from their own closed form, so
//!   `s(t) + x(t) = v0 t` is a check of the arithmetic, not a definition.
//! * For `t < 0` there is no motion (every quantity is 0). The pulse occupies
//!   the closed interval `[0, T]`, `T` = [`PulseModel::duration`]: at both
//!   ends `d` takes the pulse's own one-sided limit (so a step pulse sampled
//!   with `T` on the sample grid is integrated exactly by a first-order hold
//!   up to `T`). For `t > T`, `d = 0` and the kinematics continue with the
//!   velocity reached at `T`: `dv = dv(T)`, `s = s(T) + dv(T) (t - T)`,
//!   `x = x(T) + v(T) (t - T)`.
//! * A NaN time gives NaN; `t = +inf` gives the limits (0, `dv(T)`, and
//!   `s = +inf`, `x` constant or infinite).
//!
//! Parameters are validated by the constructors, which return a
//! [`ModelError`] and never panic: speeds in
//! [[`MIN_SPEED_MPS`], [`MAX_SPEED_MPS`]], lengths in
//! [[`MIN_LENGTH_M`], [`MAX_LENGTH_M`]], times (given or derived) in
//! [[`MIN_TIME_S`], [`MAX_TIME_S`]]. Within these ranges every derived
//! quantity is finite and positive.
//!
//! | model | type | parameters | `c` | `tm` | `tc/tm` | step at 0 |
//! |---|---|---|---|---|---|---|
//! | spring-mass (sine) | [`SpringMass`] | `v0`, `c` or `tm` | `v0/w` | `pi/(2w)` | `2/pi` | no |
//! | equivalent square wave | [`Esw`] | `v0`, `c` or `tm` | `v0 tm/2` | `2c/v0` | `1/2` | yes |
//! | tipped ESW | [`Tesw`] | `v0`, `c`, `tm` | `r v0 tm` | given | `r` | if `r < 2/3` |
//! | halfsine | [`Halfsine`] | `dv`, `T` or `c` | `dv T/2` | `T` | `1/2` | no |
//! | haversine | [`Haversine`] | `dv`, `T` or `c` | `dv T/2` | `T` | `1/2` | no |
//! | front-loaded triangle | [`FrontTriangle`] | `dv`, `T` or `c` | `dv T/3` | `T` | `1/3` | yes |
//! | rear-loaded triangle | [`RearTriangle`] | `dv`, `T` or `c` | `2 dv T/3` | `T` | `2/3` | no |
//!
//! (`c`, `tm` and `tc/tm` for the last four with the default `v0 = dv`.)
//!
//! Lumped-parameter impact models (docs/method.md section 7): a vehicle of mass
//! `m` against a rigid barrier through a massless linear structure, the
//! contact ending when the force returns to zero, with a rebound of
//! restitution `e` ([`PulseModel::restitution`]) at the separation time
//! ([`PulseModel::separation_time`]):
//!
//! | model | type | parameters | pulse | `tc/tm` | step at 0 |
//! |---|---|---|---|---|---|
//! | Kelvin (spring, damper in parallel) | [`Kelvin`] | `v0, z, f` or `v0, C, tm` | closed form | `0.368..0.637` | if `z > 0` |
//! | Maxwell (spring, damper in series) | [`Maxwell`] | `v0, z, f` or `m, k, c` | exact state space | below `2/pi` | no |
//! | standard solid (`k1` parallel to Maxwell `k2, c`) | [`StandardSolid`] | `v0, m, k1, k2, c` | exact state space | | no |
//! | two vehicles head-on (two Kelvin in series) | [`V2v`], [`V2vPulse`] | `m1, m2`, two fronts, `vr` | exact state space | | if `c1 c2 > 0` |
//!
//! [`scaling`] has the test weight and speed scaling of a recorded pulse.
//!
//! [`Model`] wraps the barrier models, with [`ModelKind`] naming them on a
//! command line.

mod esw;
mod kelvin;
mod maxwell;
pub mod scaling;
mod shapes;
mod solid;
mod spring_mass;
mod state_space;
mod v2v;

pub use esw::{Esw, Tesw};
pub use kelvin::{
    Kelvin, MAX_DAMPING_RATIO, MAX_FREQUENCY_HZ, MIN_FREQUENCY_HZ, kelvin_centroid_ratio,
};
pub use maxwell::Maxwell;
pub use shapes::{FrontTriangle, Halfsine, Haversine, RearTriangle};
pub use solid::StandardSolid;
pub use spring_mass::SpringMass;
pub use v2v::{V2v, V2vPulse, V2vResultant, V2vVehicle};

use crate::solve::bracketed_root;

/// Lowest accepted speed or velocity change, m/s.
pub const MIN_SPEED_MPS: f64 = 1.0e-6;
/// Highest accepted speed or velocity change, m/s.
pub const MAX_SPEED_MPS: f64 = 1.0e3;
/// Lowest accepted length (crush), m.
pub const MIN_LENGTH_M: f64 = 1.0e-6;
/// Highest accepted length (crush), m.
pub const MAX_LENGTH_M: f64 = 1.0e3;
/// Lowest accepted time (duration, `tm`), s.
pub const MIN_TIME_S: f64 = 1.0e-6;
/// Highest accepted time (duration, `tm`), s.
pub const MAX_TIME_S: f64 = 1.0e3;
/// Centroid ratio `r = tc/tm` the TESW takes when [`Model`] builds one
/// from only two of `dv`, `c`, `T`: 0.6, a mildly rear-loaded pulse between
/// the square wave's 1/2 and the sine's `2/pi = 0.64`.
pub const DEFAULT_TESW_RATIO: f64 = 0.6;
/// Slack on the TESW ratio bounds `[1/3, 2/3]` for rounding in `c/(v0 tm)`;
/// a ratio within it of a bound is clamped to the bound.
pub const TESW_RATIO_SLACK: f64 = 1.0e-12;
/// Lowest centroid ratio `tc/tm` of an underdamped Kelvin model, `1/e`
/// (its limit as `z -> 1`; not attained).
pub const KELVIN_RATIO_MIN: f64 = 0.367_879_441_171_442_33;
/// Highest centroid ratio `tc/tm` of a Kelvin model, `2/pi` (at `z = 0`).
pub const KELVIN_RATIO_MAX: f64 = core::f64::consts::FRAC_2_PI;
/// Lowest accepted mass, kg.
pub const MIN_MASS_KG: f64 = 1.0e-6;
/// Highest accepted mass, kg (large enough to stand for a rigid, immovable
/// partner).
pub const MAX_MASS_KG: f64 = 1.0e15;
/// Lowest accepted scaling ratio (mass or speed).
pub const MIN_RATIO: f64 = 1.0e-6;
/// Highest accepted scaling ratio (mass or speed).
pub const MAX_RATIO: f64 = 1.0e6;

/// Why a model could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelError {
    /// Impact speed or velocity change not finite or outside
    /// [`MIN_SPEED_MPS`]..=[`MAX_SPEED_MPS`].
    Speed,
    /// Dynamic crush not finite or outside [`MIN_LENGTH_M`]..=[`MAX_LENGTH_M`].
    Crush,
    /// Duration or `tm` (given or derived) not finite or outside
    /// [`MIN_TIME_S`]..=[`MAX_TIME_S`].
    Duration,
    /// TESW centroid ratio `tc/tm` not finite or outside `[1/3, 2/3]`.
    CentroidRatio,
    /// The model kind is not defined by these parameters (e.g. a crush and a
    /// duration for anything but the TESW).
    Overdetermined,
    /// Unknown model name (see [`ModelKind::name`]).
    UnknownKind,
    /// Mass not finite or outside [`MIN_MASS_KG`]..=[`MAX_MASS_KG`].
    Mass,
    /// Damping ratio `z` not finite or outside
    /// `0..=`[`MAX_DAMPING_RATIO`]: the model needs an underdamped
    /// structure (`z < 1`).
    DampingRatio,
    /// Natural frequency not finite or outside
    /// [`MIN_FREQUENCY_HZ`]..=[`MAX_FREQUENCY_HZ`].
    Frequency,
    /// Stiffness not finite or not positive (a standard solid's parallel
    /// spring `k1` may be 0).
    Stiffness,
    /// Damping coefficient not finite or negative (a Maxwell or standard
    /// solid damper: not positive).
    DampingCoefficient,
    /// A barrier test's `tc/tm = C/(v0 tm)` outside
    /// ([`KELVIN_RATIO_MIN`], [`KELVIN_RATIO_MAX`]] = (0.368, 0.637]: no
    /// underdamped Kelvin model has it.
    KelvinCentroidRatio,
    /// The contact force never returns to zero within the search horizon:
    /// the structure is too heavily damped to let go.
    NoSeparation,
    /// Scaling ratio (mass or speed) not finite or outside
    /// [`MIN_RATIO`]..=[`MAX_RATIO`].
    Ratio,
    /// The output buffer is shorter than the scaled pulse.
    Buffer,
}

impl core::fmt::Display for ModelError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            ModelError::Speed => "speed or velocity change must be finite, 1e-6 to 1e3 m/s",
            ModelError::Crush => "dynamic crush must be finite, 1e-6 to 1e3 m",
            ModelError::Duration => "duration must be finite, 1e-6 to 1e3 s",
            ModelError::CentroidRatio => "TESW centroid ratio tc/tm must lie in [1/3, 2/3]",
            ModelError::Overdetermined => "this model is not defined by these parameters",
            ModelError::UnknownKind => {
                "unknown model (sine, esw, tesw, halfsine, haversine, front-triangle, rear-triangle, kelvin, maxwell, standard-solid)"
            }
            ModelError::Mass => "mass must be finite, 1e-6 to 1e15 kg",
            ModelError::DampingRatio => {
                "damping ratio z must be finite, 0 <= z < 1 (the model needs an underdamped structure)"
            }
            ModelError::Frequency => "natural frequency must be finite, 1e-6 to 1e6 Hz",
            ModelError::Stiffness => "stiffness must be finite and positive (N/m)",
            ModelError::DampingCoefficient => {
                "damping coefficient must be finite and non-negative (N s/m; positive for a Maxwell damper)"
            }
            ModelError::KelvinCentroidRatio => {
                "tc/tm = C/(v0 tm) must lie in (0.368, 0.637] (1/e to 2/pi): no underdamped Kelvin model has this crush and time"
            }
            ModelError::NoSeparation => {
                "the contact force never returns to zero: the structure is too heavily damped to separate"
            }
            ModelError::Ratio => "scaling ratio must be finite, 1e-6 to 1e6",
            ModelError::Buffer => "output buffer is shorter than the scaled pulse",
        })
    }
}

impl core::error::Error for ModelError {}

/// A crash pulse with closed-form kinematics (module docs for the
/// conventions shared by every method).
pub trait PulseModel {
    /// Deceleration `d(t)`, m/s^2 (>= 0 slows the vehicle); 0 for `t < 0`
    /// and `t > T`.
    fn decel(&self, t: f64) -> f64;

    /// Velocity change `dv(t) = integral_0^t d`, m/s.
    fn delta_v(&self, t: f64) -> f64;

    /// Vehicle displacement `x(t)` with the model's impact speed, m (the
    /// crush against a rigid barrier), from its own closed form.
    fn vehicle_displacement(&self, t: f64) -> f64;

    /// Sled displacement `s(t) = integral_0^t dv`, m: the unbelted
    /// occupant's free-flight travel relative to the vehicle. Independent of
    /// the impact speed, non-decreasing, and strictly increasing for `t > 0`.
    fn sled_displacement(&self, t: f64) -> f64;

    /// Vehicle velocity `v(t) = v0 - dv(t)`, m/s.
    fn vehicle_velocity(&self, t: f64) -> f64 {
        self.impact_speed() - self.delta_v(t)
    }

    /// Impact speed `v0`, m/s.
    fn impact_speed(&self) -> f64;

    /// Pulse length `T`, s: `d = 0` after it.
    fn duration(&self) -> f64;

    /// Velocity change over the whole pulse `dv(T)`, m/s (`2 v0` for the
    /// spring-mass model, which rebounds).
    fn total_delta_v(&self) -> f64;

    /// Largest deceleration of the pulse, m/s^2.
    fn peak_decel(&self) -> f64;

    /// Dynamic crush `c = x(tm)`, m; `None` when the vehicle never comes to
    /// rest (`dv` never reaches `v0`).
    fn dynamic_crush(&self) -> Option<f64>;

    /// Time of dynamic crush `tm` (first `t` with `dv(t) = v0`), s; `None`
    /// when the vehicle never comes to rest.
    fn t_dynamic_crush(&self) -> Option<f64>;

    /// Centroid time `tc = c / v0`, s.
    fn t_centroid(&self) -> Option<f64> {
        self.dynamic_crush().map(|c| c / self.impact_speed())
    }

    /// Relative centroid location `tc / tm` (dimensionless).
    fn centroid_ratio(&self) -> Option<f64> {
        match (self.t_centroid(), self.t_dynamic_crush()) {
            (Some(tc), Some(tm)) => Some(tc / tm),
            _ => None,
        }
    }

    /// Whether the pulse starts with a step (`d(0) > 0`): a sampled stream
    /// then has a timing error of up to half a sample period.
    fn starts_with_step(&self) -> bool;

    /// Whether the pulse ends with a step (`d(T) > 0`, then 0).
    fn ends_with_step(&self) -> bool;

    /// The first time `t >= 0` with `s(t) = delta`, s, for a clearance
    /// `delta` in m; `None` for a negative, NaN or infinite `delta`.
    ///
    /// Inside the pulse (`delta <= s(T)`) by [`bracketed_root`] on `[0, T]`
    /// with tolerance `4 f64::EPSILON T` (at most 51 evaluations);
    /// after it, exactly, from the linear growth of `s`.
    fn time_to_travel(&self, delta: f64) -> Option<f64> {
        if !(delta >= 0.0 && delta.is_finite()) {
            return None;
        }
        if delta == 0.0 {
            return Some(0.0);
        }
        let t_end = self.duration();
        let s_end = self.sled_displacement(t_end);
        if delta <= s_end {
            bracketed_root(
                |t| self.sled_displacement(t) - delta,
                0.0,
                t_end,
                4.0 * f64::EPSILON * t_end,
            )
            .ok()
            .map(|r| r.x)
        } else {
            let rate = self.total_delta_v();
            if rate.is_nan() || rate <= 0.0 {
                return None;
            }
            let t = t_end + (delta - s_end) / rate;
            t.is_finite().then_some(t)
        }
    }

    /// Required time to fire for clearance `delta` (m) and inflation time
    /// `inflation` (s): `time_to_travel(delta) - inflation`, s from time zero
    /// (negative when the bag would be late even if fired at zero).
    fn required_time_to_fire(&self, delta: f64, inflation: f64) -> Option<f64> {
        if !inflation.is_finite() {
            return None;
        }
        self.time_to_travel(delta).map(|t| t - inflation)
    }

    /// End of contact, s: the time after which `d = 0`. By default the
    /// pulse length [`PulseModel::duration`]; the impact models give the
    /// time the contact force returns to zero.
    fn separation_time(&self) -> Option<f64> {
        Some(self.duration())
    }

    /// Coefficient of restitution `e = -v(ts) / v0` (the rebound speed over
    /// the impact speed), in `[0, 1]`; `None` when the vehicle never comes
    /// to rest (`dv(T) < v0`). By default `dv(T)/v0 - 1`: 0 for a pulse that
    /// just stops the vehicle (ESW, and the shapes with `v0 = dv`), 1 for
    /// the spring-mass model.
    fn restitution(&self) -> Option<f64> {
        let v0 = self.impact_speed();
        let e = self.total_delta_v() / v0 - 1.0;
        if e >= -1.0e-12 {
            Some(libm::fmax(e, 0.0))
        } else {
            None
        }
    }

    /// The deceleration a sampled record of the pulse holds at `t`, m/s^2:
    /// [`PulseModel::decel`], except exactly at an end step, where it is the
    /// mean of the two sides (what an ideal anti-aliased sensor gives), so
    /// that a first-order hold integrates the step exactly.
    fn sampled_decel(&self, t: f64) -> f64 {
        let end = self.duration();
        if self.ends_with_step() && (t - end).abs() < 1e-9 * libm::fmax(end, 1e-3) {
            0.5 * (self.decel(end * (1.0 - 1e-9)) + self.decel(end * (1.0 + 1e-9)))
        } else {
            self.decel(t)
        }
    }
}

/// How closely the streaming core's time to a clearance, reached at `t_s`,
/// agrees with the closed form for the pulse sampled at `period_s` with
/// [`PulseModel::sampled_decel`] (the bound `rttf-sim check` and the
/// agreement tests hold the core to), s:
///
/// * a continuous pulse: `0.01 ms (T / 0.1 ms)^2` (the first-order hold's
///   error scales with `T^2`), never below 0.01 ms (the `f32` floor at high
///   rates) nor above `T / 2`;
/// * a pulse that starts with a step, or ends with one off the sample grid:
///   `T / 2`;
/// * after an end step off the grid, also the drift it causes: the hold
///   shifts the step by up to `T / 2`, a velocity error of up to `A T / 2`
///   that moves a later crossing by that times `t - end` over the travel
///   rate.
pub fn streaming_tolerance_s<M: PulseModel + ?Sized>(model: &M, period_s: f64, t_s: f64) -> f64 {
    let end = model.duration();
    let steps = end / period_s;
    let on_grid = libm::fabs(steps - libm::round(steps)) < 1e-6;
    let off_grid_end = model.ends_with_step() && !on_grid;
    if off_grid_end && t_s > end {
        let a = model.decel(end * (1.0 - 1e-9));
        period_s / 2.0 + 0.5 * a * period_s * (t_s - end) / model.delta_v(t_s)
    } else if model.starts_with_step() || off_grid_end {
        period_s / 2.0
    } else {
        libm::fmin(
            libm::fmax(1.0e-5 * (period_s / 1.0e-4) * (period_s / 1.0e-4), 1.0e-5),
            period_s / 2.0,
        )
    }
}

/// The pulse models by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// Spring-mass model ([`SpringMass`]), `sine`.
    Sine,
    /// Equivalent square wave ([`Esw`]), `esw`.
    Esw,
    /// Tipped equivalent square wave ([`Tesw`]), `tesw`.
    Tesw,
    /// Halfsine ([`Halfsine`]), `halfsine`.
    Halfsine,
    /// Haversine ([`Haversine`]), `haversine`.
    Haversine,
    /// Front-loaded triangle ([`FrontTriangle`]), `front-triangle`.
    FrontTriangle,
    /// Rear-loaded triangle ([`RearTriangle`]), `rear-triangle`.
    RearTriangle,
    /// Kelvin barrier model ([`Kelvin`]), `kelvin`.
    Kelvin,
    /// Maxwell barrier model ([`Maxwell`]), `maxwell`.
    Maxwell,
    /// Standard solid barrier model ([`StandardSolid`]), `standard-solid`.
    StandardSolid,
}

impl ModelKind {
    /// Every pulse-shape kind, in a stable order: the kinds built from two
    /// of `dv`, `c`, `T` (the grids, tables and tests that iterate over it
    /// rely on that). The impact models are in [`ModelKind::IMPACT`].
    pub const ALL: [ModelKind; 7] = [
        ModelKind::Sine,
        ModelKind::Esw,
        ModelKind::Tesw,
        ModelKind::Halfsine,
        ModelKind::Haversine,
        ModelKind::FrontTriangle,
        ModelKind::RearTriangle,
    ];

    /// The lumped-parameter impact kinds: `kelvin` (built from a barrier
    /// test's `v0`, `C`, `tm` by [`Model::from_delta_v_crush_duration`]),
    /// `maxwell` and `standard-solid` (built from their own parameters:
    /// [`Maxwell::new`], [`StandardSolid::from_elements`]).
    pub const IMPACT: [ModelKind; 3] = [
        ModelKind::Kelvin,
        ModelKind::Maxwell,
        ModelKind::StandardSolid,
    ];

    /// The stable lower-case command-line name: `sine`, `esw`, `tesw`,
    /// `halfsine`, `haversine`, `front-triangle`, `rear-triangle`, `kelvin`,
    /// `maxwell`, `standard-solid`.
    pub const fn name(self) -> &'static str {
        match self {
            ModelKind::Sine => "sine",
            ModelKind::Esw => "esw",
            ModelKind::Tesw => "tesw",
            ModelKind::Halfsine => "halfsine",
            ModelKind::Haversine => "haversine",
            ModelKind::FrontTriangle => "front-triangle",
            ModelKind::RearTriangle => "rear-triangle",
            ModelKind::Kelvin => "kelvin",
            ModelKind::Maxwell => "maxwell",
            ModelKind::StandardSolid => "standard-solid",
        }
    }

    /// The kind with this name (ASCII case-insensitive), or `None`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .chain(Self::IMPACT)
            .find(|k| k.name().eq_ignore_ascii_case(name))
    }
}

impl core::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

impl core::str::FromStr for ModelKind {
    type Err = ModelError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::from_name(s).ok_or(ModelError::UnknownKind)
    }
}

/// Any of the pulse models.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Model {
    /// Spring-mass (sine) model.
    Sine(SpringMass),
    /// Equivalent square wave.
    Esw(Esw),
    /// Tipped equivalent square wave.
    Tesw(Tesw),
    /// Halfsine.
    Halfsine(Halfsine),
    /// Haversine.
    Haversine(Haversine),
    /// Front-loaded triangle.
    FrontTriangle(FrontTriangle),
    /// Rear-loaded triangle.
    RearTriangle(RearTriangle),
    /// Kelvin barrier model.
    Kelvin(Kelvin),
    /// Maxwell barrier model.
    Maxwell(Maxwell),
    /// Standard solid barrier model.
    StandardSolid(StandardSolid),
}

macro_rules! each_model {
    ($self:expr, $m:ident => $body:expr) => {
        match $self {
            Model::Sine($m) => $body,
            Model::Esw($m) => $body,
            Model::Tesw($m) => $body,
            Model::Halfsine($m) => $body,
            Model::Haversine($m) => $body,
            Model::FrontTriangle($m) => $body,
            Model::RearTriangle($m) => $body,
            Model::Kelvin($m) => $body,
            Model::Maxwell($m) => $body,
            Model::StandardSolid($m) => $body,
        }
    };
}

impl Model {
    /// The kind of this model.
    pub const fn kind(&self) -> ModelKind {
        match self {
            Model::Sine(_) => ModelKind::Sine,
            Model::Esw(_) => ModelKind::Esw,
            Model::Tesw(_) => ModelKind::Tesw,
            Model::Halfsine(_) => ModelKind::Halfsine,
            Model::Haversine(_) => ModelKind::Haversine,
            Model::FrontTriangle(_) => ModelKind::FrontTriangle,
            Model::RearTriangle(_) => ModelKind::RearTriangle,
            Model::Kelvin(_) => ModelKind::Kelvin,
            Model::Maxwell(_) => ModelKind::Maxwell,
            Model::StandardSolid(_) => ModelKind::StandardSolid,
        }
    }

    /// A model from a velocity change `dv` (m/s) and a duration (s).
    ///
    /// * `sine`: `dv` is the impact speed `v0` and the pulse (to leaving the
    ///   barrier) lasts `duration = pi/w`, so `tm = duration/2` and the total
    ///   velocity change is `2 dv` ([`SpringMass::from_pulse_duration`]).
    /// * `esw`: `v0 = dv`, `tm = duration` ([`Esw::from_duration`]).
    /// * `tesw`: `v0 = dv`, `tm = duration`, `r = `[`DEFAULT_TESW_RATIO`]
    ///   ([`Tesw::from_ratio`]).
    /// * the others: `dv` over `duration`, `v0 = dv` (`new`).
    /// * `kelvin`, `maxwell`, `standard-solid`: not defined by two values,
    ///   [`ModelError::Overdetermined`].
    pub fn from_delta_v_duration(
        kind: ModelKind,
        delta_v: f64,
        duration: f64,
    ) -> Result<Self, ModelError> {
        Ok(match kind {
            ModelKind::Sine => Model::Sine(SpringMass::from_pulse_duration(delta_v, duration)?),
            ModelKind::Esw => Model::Esw(Esw::from_duration(delta_v, duration)?),
            ModelKind::Tesw => {
                Model::Tesw(Tesw::from_ratio(delta_v, duration, DEFAULT_TESW_RATIO)?)
            }
            ModelKind::Halfsine => Model::Halfsine(Halfsine::new(delta_v, duration)?),
            ModelKind::Haversine => Model::Haversine(Haversine::new(delta_v, duration)?),
            ModelKind::FrontTriangle => {
                Model::FrontTriangle(FrontTriangle::new(delta_v, duration)?)
            }
            ModelKind::RearTriangle => Model::RearTriangle(RearTriangle::new(delta_v, duration)?),
            ModelKind::Kelvin | ModelKind::Maxwell | ModelKind::StandardSolid => {
                return Err(ModelError::Overdetermined);
            }
        })
    }

    /// A model from a velocity change `dv` (m/s) and a dynamic crush `c` (m).
    ///
    /// * `sine`: `v0 = dv`, `w = v0/c` ([`SpringMass::new`]).
    /// * `esw`: `v0 = dv` ([`Esw::new`]).
    /// * `tesw`: `v0 = dv`, `r = `[`DEFAULT_TESW_RATIO`], so
    ///   `tm = c / (r v0)` ([`Tesw::new`]).
    /// * the others: `v0 = dv`, duration solved from `c` (`from_crush`).
    /// * `kelvin`, `maxwell`, `standard-solid`: not defined by two values,
    ///   [`ModelError::Overdetermined`].
    pub fn from_delta_v_crush(
        kind: ModelKind,
        delta_v: f64,
        crush: f64,
    ) -> Result<Self, ModelError> {
        Ok(match kind {
            ModelKind::Sine => Model::Sine(SpringMass::new(delta_v, crush)?),
            ModelKind::Esw => Model::Esw(Esw::new(delta_v, crush)?),
            ModelKind::Tesw => {
                Model::Tesw(Tesw::from_crush_ratio(delta_v, crush, DEFAULT_TESW_RATIO)?)
            }
            ModelKind::Halfsine => Model::Halfsine(Halfsine::from_crush(delta_v, crush)?),
            ModelKind::Haversine => Model::Haversine(Haversine::from_crush(delta_v, crush)?),
            ModelKind::FrontTriangle => {
                Model::FrontTriangle(FrontTriangle::from_crush(delta_v, crush)?)
            }
            ModelKind::RearTriangle => {
                Model::RearTriangle(RearTriangle::from_crush(delta_v, crush)?)
            }
            ModelKind::Kelvin | ModelKind::Maxwell | ModelKind::StandardSolid => {
                return Err(ModelError::Overdetermined);
            }
        })
    }

    /// From `v0 = dv` (m/s), crush `c` (m) and `tm = duration` (s):
    ///
    /// * `tesw`: [`Tesw::new`];
    /// * `kelvin`: identified from the barrier test
    ///   ([`Kelvin::from_barrier_test`]; [`ModelError::KelvinCentroidRatio`]
    ///   when `c/(v0 tm)` is outside (0.368, 0.637]).
    ///
    /// Any other kind is fixed by two of these (or by other parameters) and
    /// gives [`ModelError::Overdetermined`].
    pub fn from_delta_v_crush_duration(
        kind: ModelKind,
        delta_v: f64,
        crush: f64,
        duration: f64,
    ) -> Result<Self, ModelError> {
        match kind {
            ModelKind::Tesw => Ok(Model::Tesw(Tesw::new(delta_v, crush, duration)?)),
            ModelKind::Kelvin => Ok(Model::Kelvin(Kelvin::from_barrier_test(
                delta_v, crush, duration,
            )?)),
            _ => Err(ModelError::Overdetermined),
        }
    }
}

impl PulseModel for Model {
    fn decel(&self, t: f64) -> f64 {
        each_model!(self, m => m.decel(t))
    }
    fn delta_v(&self, t: f64) -> f64 {
        each_model!(self, m => m.delta_v(t))
    }
    fn vehicle_displacement(&self, t: f64) -> f64 {
        each_model!(self, m => m.vehicle_displacement(t))
    }
    fn sled_displacement(&self, t: f64) -> f64 {
        each_model!(self, m => m.sled_displacement(t))
    }
    fn vehicle_velocity(&self, t: f64) -> f64 {
        each_model!(self, m => m.vehicle_velocity(t))
    }
    fn impact_speed(&self) -> f64 {
        each_model!(self, m => m.impact_speed())
    }
    fn duration(&self) -> f64 {
        each_model!(self, m => m.duration())
    }
    fn total_delta_v(&self) -> f64 {
        each_model!(self, m => m.total_delta_v())
    }
    fn peak_decel(&self) -> f64 {
        each_model!(self, m => m.peak_decel())
    }
    fn dynamic_crush(&self) -> Option<f64> {
        each_model!(self, m => m.dynamic_crush())
    }
    fn t_dynamic_crush(&self) -> Option<f64> {
        each_model!(self, m => m.t_dynamic_crush())
    }
    fn t_centroid(&self) -> Option<f64> {
        each_model!(self, m => m.t_centroid())
    }
    fn centroid_ratio(&self) -> Option<f64> {
        each_model!(self, m => m.centroid_ratio())
    }
    fn starts_with_step(&self) -> bool {
        each_model!(self, m => m.starts_with_step())
    }
    fn ends_with_step(&self) -> bool {
        each_model!(self, m => m.ends_with_step())
    }
    fn time_to_travel(&self, delta: f64) -> Option<f64> {
        each_model!(self, m => m.time_to_travel(delta))
    }
    fn separation_time(&self) -> Option<f64> {
        each_model!(self, m => m.separation_time())
    }
    fn restitution(&self) -> Option<f64> {
        each_model!(self, m => m.restitution())
    }
}

macro_rules! impl_from_model {
    ($($ty:ident => $variant:ident),* $(,)?) => {
        $(impl From<$ty> for Model {
            fn from(m: $ty) -> Self {
                Model::$variant(m)
            }
        })*
    };
}

impl_from_model!(
    SpringMass => Sine,
    Esw => Esw,
    Tesw => Tesw,
    Halfsine => Halfsine,
    Haversine => Haversine,
    FrontTriangle => FrontTriangle,
    RearTriangle => RearTriangle,
    Kelvin => Kelvin,
    Maxwell => Maxwell,
    StandardSolid => StandardSolid,
);

/// `PulseModel` for a model whose kinematics are a `state_space::Contact3`
/// in the field `sys`.
macro_rules! contact3_pulse_model {
    ($ty:ty) => {
        impl PulseModel for $ty {
            fn decel(&self, t: f64) -> f64 {
                self.sys.decel(t)
            }
            fn delta_v(&self, t: f64) -> f64 {
                self.sys.delta_v(t)
            }
            fn vehicle_displacement(&self, t: f64) -> f64 {
                self.sys.displacement(t)
            }
            fn sled_displacement(&self, t: f64) -> f64 {
                self.sys.sled(t)
            }
            fn impact_speed(&self) -> f64 {
                self.sys.v0()
            }
            fn duration(&self) -> f64 {
                self.sys.separation()
            }
            fn total_delta_v(&self) -> f64 {
                let [_, _, _, dv, _] = self.sys.end_state();
                dv
            }
            fn peak_decel(&self) -> f64 {
                self.sys.peak().0
            }
            fn dynamic_crush(&self) -> Option<f64> {
                self.sys.tm().map(|t| self.sys.displacement(t))
            }
            fn t_dynamic_crush(&self) -> Option<f64> {
                self.sys.tm()
            }
            fn starts_with_step(&self) -> bool {
                self.sys.decel(0.0) > 0.0
            }
            fn ends_with_step(&self) -> bool {
                false
            }
            fn separation_time(&self) -> Option<f64> {
                Some(self.sys.separation())
            }
            fn restitution(&self) -> Option<f64> {
                let [_, v_end, _, _, _] = self.sys.end_state();
                (v_end <= 0.0).then(|| -v_end / self.sys.v0())
            }
        }
    };
}
pub(crate) use contact3_pulse_model;

// ---------------------------------------------------------------------------
// Shared helpers.

/// Checks `x` is finite and in `[lo, hi]`.
pub(crate) fn check(x: f64, lo: f64, hi: f64, err: ModelError) -> Result<f64, ModelError> {
    if x.is_finite() && x >= lo && x <= hi {
        Ok(x)
    } else {
        Err(err)
    }
}

pub(crate) fn check_speed(v: f64) -> Result<f64, ModelError> {
    check(v, MIN_SPEED_MPS, MAX_SPEED_MPS, ModelError::Speed)
}

pub(crate) fn check_length(c: f64) -> Result<f64, ModelError> {
    check(c, MIN_LENGTH_M, MAX_LENGTH_M, ModelError::Crush)
}

pub(crate) fn check_time(t: f64) -> Result<f64, ModelError> {
    check(t, MIN_TIME_S, MAX_TIME_S, ModelError::Duration)
}

pub(crate) fn check_mass(m: f64) -> Result<f64, ModelError> {
    check(m, MIN_MASS_KG, MAX_MASS_KG, ModelError::Mass)
}

pub(crate) fn check_ratio(r: f64) -> Result<f64, ModelError> {
    check(r, MIN_RATIO, MAX_RATIO, ModelError::Ratio)
}

/// Where a time falls relative to a pulse on `[0, end]`.
pub(crate) enum Span {
    /// NaN time.
    Nan,
    /// `t < 0`.
    Before,
    /// `0 <= t <= end`, with `t`.
    During(f64),
    /// `t > end`, with `t - end`.
    After(f64),
}

pub(crate) fn span(t: f64, end: f64) -> Span {
    if t.is_nan() {
        Span::Nan
    } else if t < 0.0 {
        Span::Before
    } else if t <= end {
        Span::During(t)
    } else {
        Span::After(t - end)
    }
}

/// `base + slope * dt`, exactly `base` for a zero slope (so that an infinite
/// `dt` never gives `0 * inf`).
pub(crate) fn extend(base: f64, slope: f64, dt: f64) -> f64 {
    if slope == 0.0 {
        base
    } else {
        base + slope * dt
    }
}

/// `1 - cos(x)`, without cancellation near 0.
pub(crate) fn one_minus_cos(x: f64) -> f64 {
    let h = libm::sin(0.5 * x);
    2.0 * h * h
}

/// `x - sin(x)`, without cancellation near 0 (Taylor series for
/// `|x| < 1`, to the `x^19` term: relative error below `10^-16`).
pub(crate) fn x_minus_sin(x: f64) -> f64 {
    if libm::fabs(x) < 1.0 {
        // x^3/3! - x^5/5! + ... = sum_k (-1)^(k+1) x^(2k+1)/(2k+1)!, k >= 1
        let x2 = x * x;
        let mut term = x * x2 / 6.0;
        let mut sum = 0.0;
        let mut k = 1.0;
        for _ in 0..9 {
            sum += term;
            let n = 2.0 * k + 2.0;
            term *= -x2 / (n * (n + 1.0));
            k += 1.0;
        }
        sum
    } else {
        x - libm::sin(x)
    }
}

/// `x^2/2 - (1 - cos(x))`, without cancellation near 0 (Taylor series for
/// `|x| < 1`, to the `x^20` term).
pub(crate) fn half_sq_minus_one_minus_cos(x: f64) -> f64 {
    if libm::fabs(x) < 1.0 {
        // x^4/4! - x^6/6! + ... = sum_k (-1)^k x^(2k)/(2k)!, k >= 2
        let x2 = x * x;
        let mut term = x2 * x2 / 24.0;
        let mut sum = 0.0;
        let mut k = 2.0;
        for _ in 0..9 {
            sum += term;
            let n = 2.0 * k + 1.0;
            term *= -x2 / (n * (n + 1.0));
            k += 1.0;
        }
        sum
    } else {
        0.5 * x * x - one_minus_cos(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_match_direct_forms_where_both_are_good() {
        for &x in &[0.5_f64, 0.9, 0.999, -0.7] {
            let d1 = x - x.sin();
            assert!((x_minus_sin(x) - d1).abs() <= 1e-14 * d1.abs(), "{x}");
            let d2 = 0.5 * x * x - (1.0 - x.cos());
            assert!(
                (half_sq_minus_one_minus_cos(x) - d2).abs() <= 1e-13 * d2.abs(),
                "{x}"
            );
        }
        // Continuity at the switch.
        let a = x_minus_sin(1.0 - 1e-15);
        let b = x_minus_sin(1.0);
        assert!((a - b).abs() < 1e-15);
        let a = half_sq_minus_one_minus_cos(1.0 - 1e-15);
        let b = half_sq_minus_one_minus_cos(1.0);
        assert!((a - b).abs() < 1e-15);
        // Small arguments: leading terms.
        let x = 1e-4;
        assert!((x_minus_sin(x) / (x * x * x / 6.0) - 1.0).abs() < 1e-8);
        assert!((half_sq_minus_one_minus_cos(x) / (x.powi(4) / 24.0) - 1.0).abs() < 1e-8);
        assert!((one_minus_cos(x) / (x * x / 2.0) - 1.0).abs() < 1e-8);
    }

    #[test]
    fn kind_names_round_trip() {
        for k in ModelKind::ALL.into_iter().chain(ModelKind::IMPACT) {
            assert_eq!(k.name().parse::<ModelKind>(), Ok(k));
            assert_eq!(ModelKind::from_name(&k.name().to_uppercase()), Some(k));
            assert_eq!(format!("{k}"), k.name());
        }
        assert_eq!("square".parse::<ModelKind>(), Err(ModelError::UnknownKind));
    }
}

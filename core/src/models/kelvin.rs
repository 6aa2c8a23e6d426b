//! The Kelvin (spring and damper in parallel) barrier model.

use super::{
    KELVIN_RATIO_MAX, KELVIN_RATIO_MIN, ModelError, PulseModel, Span, check, check_length,
    check_mass, check_speed, check_time, extend, one_minus_cos, span, x_minus_sin,
};
use crate::solve::bracketed_root;
use core::f64::consts::PI;

/// Highest accepted damping ratio of an underdamped model, just below 1
/// (above it `acos(z) / sqrt(1 - z^2)` loses its digits to rounding).
pub const MAX_DAMPING_RATIO: f64 = 1.0 - 1.0e-9;
/// Lowest accepted natural frequency, Hz.
pub const MIN_FREQUENCY_HZ: f64 = 1.0e-6;
/// Highest accepted natural frequency, Hz.
pub const MAX_FREQUENCY_HZ: f64 = 1.0e6;

/// `acos(z) / sqrt(1 - z^2)` for `0 <= z < 1` (tends to 1 as `z -> 1`).
pub(crate) fn acos_ratio(z: f64) -> f64 {
    libm::acos(z) / libm::sqrt((1.0 - z) * (1.0 + z))
}

/// The relative centroid location `tc/tm` of a Kelvin barrier model with
/// damping ratio `z` in `[0, 1]`:
/// `sqrt(1 - z^2) exp(-z acos z / sqrt(1 - z^2)) / acos z`, falling from
/// `2/pi` at `z = 0` to `1/e` at `z = 1` (its limit).
pub fn kelvin_centroid_ratio(z: f64) -> f64 {
    if z >= 1.0 {
        return libm::exp(-1.0);
    }
    let q = acos_ratio(z);
    libm::exp(-z * q) / q
}

/// Kelvin model: the vehicle front is a spring `k` and a damper `c` in
/// parallel against a rigid barrier, vehicle mass `m`, impact speed `v0`.
/// With `wn = sqrt(k/m)` (rad/s), damping ratio `z = c / (2 sqrt(k m))`
/// (underdamped: `0 <= z < 1`), `wd = wn sqrt(1 - z^2)`, `sigma = z wn` and
/// `phi = acos z`, the crush `x` solves `m x'' + c x' + k x = 0`,
/// `x(0) = 0`, `x'(0) = v0`, while the contact force `k x + c x'` is
/// positive:
///
/// ```text
/// x(t)  = (v0/wd) exp(-sigma t) sin(wd t)                      m
/// d(t)  = wn^2 x + 2 sigma x'
///       = (v0 wn^2/wd) exp(-sigma t) sin(2 phi - wd t)         m/s^2
/// dv(t) = v0 - x'(t)                                           m/s
/// s(t)  = v0 t - x(t)                                          m
/// tm    = phi / wd,   C = x(tm) = (v0/wn) exp(-z phi / sqrt(1 - z^2))
/// ts    = 2 tm                       separation: d(ts) = 0
/// e     = -x'(ts)/v0 = exp(-2 z phi / sqrt(1 - z^2)),   dv(ts) = (1 + e) v0
/// peak  = v0 wn exp(-sigma tp),  wd tp = 3 phi - pi,  for z <= 1/2;
///         d(0) = 2 z wn v0 (the step at contact) for z > 1/2
/// ```
///
/// `tc/tm = `[`kelvin_centroid_ratio`]`(z)`, between `1/e = 0.368` and
/// `2/pi = 0.637`. `dv` and `s` are summed from non-negative terms
/// (`expm1`, `1 - cos`, `x - sin`), so they keep their digits at small `t`.
/// After `ts` the vehicle leaves the barrier at `-e v0` (`d = 0`). With
/// `z = 0` it is the spring-mass model ([`super::SpringMass`]).
///
/// ```
/// use rttf_core::models::{Kelvin, PulseModel};
/// // docs/method.md: 35 mph barrier test, C = 600 mm at tm = 75 ms.
/// let m = Kelvin::from_barrier_test(35.0 * 0.447_04, 0.600, 0.075).unwrap();
/// assert!((m.damping_ratio() - 0.2835).abs() < 5e-5);
/// assert!((m.frequency_hz() - 2.840).abs() < 5e-4);
/// assert!((m.restitution().unwrap() - 0.468).abs() < 5e-4);
/// assert!((m.total_delta_v() - 22.97).abs() < 5e-3);
/// assert!((m.time_to_travel(0.127).unwrap() - 0.03656).abs() < 5e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kelvin {
    v0: f64,
    z: f64,
    wn: f64,
    wd: f64,
    sigma: f64,
    tm: f64,
    ts: f64,
    crush: f64,
    e: f64,
    peak: f64,
    s_end: f64,
    x_end: f64,
}

/// Checks a lumped front's damping ratio `z` (in `[0, `[`MAX_DAMPING_RATIO`]`]`,
/// else [`ModelError::DampingRatio`]) and natural frequency (Hz, in
/// [`MIN_FREQUENCY_HZ`]`..=`[`MAX_FREQUENCY_HZ`], else
/// [`ModelError::Frequency`]), in that order; returns `z` and `wn = 2 pi f`
/// (rad/s). Kelvin and Maxwell fronts share it.
pub(super) fn check_structure(z: f64, frequency_hz: f64) -> Result<(f64, f64), ModelError> {
    let z = check(z, 0.0, MAX_DAMPING_RATIO, ModelError::DampingRatio)?;
    let f = check(
        frequency_hz,
        MIN_FREQUENCY_HZ,
        MAX_FREQUENCY_HZ,
        ModelError::Frequency,
    )?;
    Ok((z, 2.0 * PI * f))
}

impl Kelvin {
    /// From the impact speed `v0` (m/s), the damping ratio `z` (in
    /// `[0, `[`MAX_DAMPING_RATIO`]`]`) and the undamped natural frequency `f`
    /// (Hz, `wn = 2 pi f`).
    pub fn new(v0: f64, z: f64, frequency_hz: f64) -> Result<Self, ModelError> {
        let v0 = check_speed(v0)?;
        let (z, wn) = check_structure(z, frequency_hz)?;
        Self::build(v0, z, wn)
    }

    /// Identified from a rigid barrier test: impact speed `v0` (m/s),
    /// dynamic crush `C` (m) and its time `tm` (s). `z` is the one root of
    /// [`kelvin_centroid_ratio`]`(z) = C / (v0 tm)`, then
    /// `wn = acos(z) / (tm sqrt(1 - z^2))`.
    ///
    /// A ratio `C/(v0 tm)` outside `(1/e, 2/pi]` = (0.368, 0.637] is no
    /// underdamped Kelvin model: [`ModelError::KelvinCentroidRatio`] (a ratio
    /// within [`super::TESW_RATIO_SLACK`] above `2/pi` is taken as `2/pi`).
    pub fn from_barrier_test(v0: f64, crush: f64, tm: f64) -> Result<Self, ModelError> {
        let v0 = check_speed(v0)?;
        let c = check_length(crush)?;
        let tm = check_time(tm)?;
        let r = c / (v0 * tm);
        if !(r > KELVIN_RATIO_MIN && r <= KELVIN_RATIO_MAX * (1.0 + super::TESW_RATIO_SLACK)) {
            return Err(ModelError::KelvinCentroidRatio);
        }
        let z = if r >= KELVIN_RATIO_MAX {
            0.0
        } else {
            bracketed_root(|z| kelvin_centroid_ratio(z) - r, 0.0, 1.0, 0.0)
                .map_err(|_| ModelError::KelvinCentroidRatio)?
                .x
        };
        if !(z <= MAX_DAMPING_RATIO) {
            return Err(ModelError::KelvinCentroidRatio);
        }
        let wn = acos_ratio(z) / tm;
        Self::build(v0, z, wn)
    }

    /// From the impact speed `v0` (m/s), the vehicle mass `m` (kg), the
    /// stiffness `k` (N/m) and the damping coefficient `c` (N s/m):
    /// `wn = sqrt(k/m)`, `z = c / (2 sqrt(k m))`.
    pub fn from_elements(v0: f64, mass: f64, k: f64, c: f64) -> Result<Self, ModelError> {
        let v0 = check_speed(v0)?;
        let m = check_mass(mass)?;
        if !(k.is_finite() && k > 0.0) {
            return Err(ModelError::Stiffness);
        }
        if !(c.is_finite() && c >= 0.0) {
            return Err(ModelError::DampingCoefficient);
        }
        let wn = libm::sqrt(k / m);
        let (z, wn) = check_structure(c / (2.0 * libm::sqrt(k * m)), wn / (2.0 * PI))?;
        Self::build(v0, z, wn)
    }

    fn build(v0: f64, z: f64, wn: f64) -> Result<Self, ModelError> {
        if !(wn.is_finite() && wn > 0.0) {
            return Err(ModelError::Frequency);
        }
        let q = acos_ratio(z);
        let wd = wn * libm::sqrt((1.0 - z) * (1.0 + z));
        let sigma = z * wn;
        let phi = libm::acos(z);
        let tm = phi / wd;
        let ts = check_time(2.0 * tm)?;
        check_time(tm)?;
        let crush = check_length(v0 / wn * libm::exp(-z * q))?;
        let e = libm::exp(-2.0 * z * q);
        let peak = if z <= 0.5 {
            let tp = (3.0 * phi - PI) / wd;
            v0 * wn * libm::exp(-sigma * libm::fmax(tp, 0.0))
        } else {
            2.0 * sigma * v0
        };
        let mut m = Self {
            v0,
            z,
            wn,
            wd,
            sigma,
            tm,
            ts,
            crush,
            e,
            peak,
            s_end: 0.0,
            x_end: 0.0,
        };
        m.s_end = m.s_raw(ts);
        m.x_end = m.x_raw(ts);
        Ok(m)
    }

    /// Damping ratio `z` (dimensionless).
    pub fn damping_ratio(&self) -> f64 {
        self.z
    }

    /// Undamped natural circular frequency `wn`, rad/s.
    pub fn omega_n(&self) -> f64 {
        self.wn
    }

    /// Undamped natural frequency `wn / (2 pi)`, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.wn / (2.0 * PI)
    }

    /// Damped circular frequency `wd = wn sqrt(1 - z^2)`, rad/s.
    pub fn omega_d(&self) -> f64 {
        self.wd
    }

    /// Stiffness `k = m wn^2` (N/m) for a vehicle of mass `m` (kg).
    pub fn stiffness(&self, mass: f64) -> f64 {
        mass * self.wn * self.wn
    }

    /// Damping coefficient `c = 2 z m wn` (N s/m) for a vehicle of mass `m`
    /// (kg).
    pub fn damping_coefficient(&self, mass: f64) -> f64 {
        2.0 * self.z * mass * self.wn
    }

    /// The same structure at another impact speed (m/s): a linear model's
    /// pulse scales with `v0`, its times do not change.
    pub fn with_impact_speed(&self, v0: f64) -> Result<Self, ModelError> {
        Self::build(check_speed(v0)?, self.z, self.wn)
    }

    /// The same structure (`k`, `c`) carrying the mass `r m` (test weight
    /// change, ratio `r`), same `v0`: `wn' = wn / sqrt(r)`,
    /// `z' = z / sqrt(r)` ([`ModelError::DampingRatio`] if that is not
    /// underdamped).
    pub fn with_mass_ratio(&self, r: f64) -> Result<Self, ModelError> {
        let r = super::check_ratio(r)?;
        let sr = libm::sqrt(r);
        let z = check(
            self.z / sr,
            0.0,
            MAX_DAMPING_RATIO,
            ModelError::DampingRatio,
        )?;
        Self::build(self.v0, z, self.wn / sr)
    }

    fn x_raw(&self, t: f64) -> f64 {
        self.v0 / self.wd * libm::exp(-self.sigma * t) * libm::sin(self.wd * t)
    }

    fn s_raw(&self, t: f64) -> f64 {
        // v0 [t (1 - E) + E (wd t - sin wd t) / wd], E = exp(-sigma t)
        let em1 = -libm::expm1(-self.sigma * t);
        let e = 1.0 - em1;
        self.v0 * (t * em1 + e * x_minus_sin(self.wd * t) / self.wd)
    }

    fn dv_raw(&self, t: f64) -> f64 {
        // v0 [(1 - E) + E (1 - cos wd t) + E (sigma/wd) sin wd t]
        let em1 = -libm::expm1(-self.sigma * t);
        let e = 1.0 - em1;
        let p = self.wd * t;
        self.v0 * (em1 + e * one_minus_cos(p) + e * self.sigma / self.wd * libm::sin(p))
    }
}

impl PulseModel for Kelvin {
    fn decel(&self, t: f64) -> f64 {
        match span(t, self.ts) {
            Span::Nan => f64::NAN,
            Span::Before | Span::After(_) => 0.0,
            Span::During(t) => libm::fmax(
                self.v0 * self.wn * self.wn / self.wd
                    * libm::exp(-self.sigma * t)
                    * libm::sin(2.0 * libm::acos(self.z) - self.wd * t),
                0.0,
            ),
        }
    }

    fn delta_v(&self, t: f64) -> f64 {
        match span(t, self.ts) {
            Span::Nan => f64::NAN,
            Span::Before => 0.0,
            Span::During(t) => self.dv_raw(t),
            Span::After(_) => (1.0 + self.e) * self.v0,
        }
    }

    fn vehicle_displacement(&self, t: f64) -> f64 {
        match span(t, self.ts) {
            Span::Nan => f64::NAN,
            Span::Before => 0.0,
            Span::During(t) => self.x_raw(t),
            Span::After(dt) => extend(self.x_end, -self.e * self.v0, dt),
        }
    }

    fn sled_displacement(&self, t: f64) -> f64 {
        match span(t, self.ts) {
            Span::Nan => f64::NAN,
            Span::Before => 0.0,
            Span::During(t) => self.s_raw(t),
            Span::After(dt) => extend(self.s_end, (1.0 + self.e) * self.v0, dt),
        }
    }

    fn impact_speed(&self) -> f64 {
        self.v0
    }

    fn duration(&self) -> f64 {
        self.ts
    }

    fn total_delta_v(&self) -> f64 {
        (1.0 + self.e) * self.v0
    }

    fn peak_decel(&self) -> f64 {
        self.peak
    }

    fn dynamic_crush(&self) -> Option<f64> {
        Some(self.crush)
    }

    fn t_dynamic_crush(&self) -> Option<f64> {
        Some(self.tm)
    }

    fn starts_with_step(&self) -> bool {
        self.z > 0.0
    }

    fn ends_with_step(&self) -> bool {
        false
    }

    fn separation_time(&self) -> Option<f64> {
        Some(self.ts)
    }

    fn restitution(&self) -> Option<f64> {
        Some(self.e)
    }
}

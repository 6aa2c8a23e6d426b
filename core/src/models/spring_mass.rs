//! The spring-mass (sine) model.

use super::{
    ModelError, PulseModel, Span, check_length, check_speed, check_time, extend, one_minus_cos,
    span, x_minus_sin,
};
use core::f64::consts::{FRAC_PI_2, PI};

/// Spring-mass (sine) model: the vehicle front is a linear spring against a
/// rigid barrier, natural circular frequency `w` (rad/s), impact speed `v0`.
///
/// With `p = w t` (rad), for `0 <= p <= pi`:
///
/// ```text
/// d(t)  = v0 w sin(p)            m/s^2
/// dv(t) = v0 (1 - cos p)         m/s
/// x(t)  = c sin(p)               m,   c = v0/w
/// s(t)  = c (p - sin p)          m
/// ```
///
/// so `c = v0/w`, `tm = pi/(2w)`, `tc = 1/w`, `tc/tm = 2/pi`. The spring is
/// elastic: after `tm` the vehicle rebounds and leaves the barrier at
/// `p = pi` ([`PulseModel::duration`] `= pi/w`) with velocity `-v0`, a total
/// velocity change of `2 v0`; after that `d = 0`, `x = -v0 (t - pi/w)`,
/// `s = pi c + 2 v0 (t - pi/w)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpringMass {
    v0: f64,
    w: f64,
    c: f64,
    t_end: f64,
}

impl SpringMass {
    /// From the impact speed `v0` (m/s) and the dynamic crush `c` (m):
    /// `w = v0 / c`.
    pub fn new(v0: f64, crush: f64) -> Result<Self, ModelError> {
        let v0 = check_speed(v0)?;
        let c = check_length(crush)?;
        Self::build(v0, v0 / c)
    }

    /// From the impact speed `v0` (m/s) and the time of dynamic crush `tm`
    /// (s): `w = pi / (2 tm)`.
    pub fn from_tm(v0: f64, tm: f64) -> Result<Self, ModelError> {
        let v0 = check_speed(v0)?;
        let tm = check_time(tm)?;
        Self::build(v0, FRAC_PI_2 / tm)
    }

    /// From the impact speed `v0` (m/s) and the pulse length (contact with
    /// the barrier) `pi/w` (s): `w = pi / duration`.
    pub fn from_pulse_duration(v0: f64, duration: f64) -> Result<Self, ModelError> {
        let v0 = check_speed(v0)?;
        let t = check_time(duration)?;
        Self::build(v0, PI / t)
    }

    fn build(v0: f64, w: f64) -> Result<Self, ModelError> {
        let c = v0 / w;
        let t_end = PI / w;
        check_length(c)?;
        check_time(t_end)?;
        Ok(Self { v0, w, c, t_end })
    }

    /// Natural circular frequency `w`, rad/s.
    pub fn omega(&self) -> f64 {
        self.w
    }

    /// The same spring carrying the mass `r m` (test weight change), same
    /// `v0`: `w' = w / sqrt(r)`, so `C' = C sqrt(r)`, `tm' = tm sqrt(r)` and
    /// the peak deceleration `/ sqrt(r)`.
    pub fn with_mass_ratio(&self, r: f64) -> Result<Self, ModelError> {
        let r = super::check_ratio(r)?;
        Self::build(self.v0, self.w / libm::sqrt(r))
    }

    /// The same spring at another impact speed `v0` (m/s): `C` scales with
    /// `v0`, the times do not change.
    pub fn with_impact_speed(&self, v0: f64) -> Result<Self, ModelError> {
        Self::build(check_speed(v0)?, self.w)
    }
}

impl PulseModel for SpringMass {
    fn decel(&self, t: f64) -> f64 {
        match span(t, self.t_end) {
            Span::Nan => f64::NAN,
            Span::Before | Span::After(_) => 0.0,
            Span::During(t) => self.v0 * self.w * libm::sin(self.w * t),
        }
    }

    fn delta_v(&self, t: f64) -> f64 {
        match span(t, self.t_end) {
            Span::Nan => f64::NAN,
            Span::Before => 0.0,
            Span::During(t) => self.v0 * one_minus_cos(self.w * t),
            Span::After(_) => 2.0 * self.v0,
        }
    }

    fn vehicle_displacement(&self, t: f64) -> f64 {
        match span(t, self.t_end) {
            Span::Nan => f64::NAN,
            Span::Before => 0.0,
            Span::During(t) => self.c * libm::sin(self.w * t),
            Span::After(dt) => -self.v0 * dt,
        }
    }

    fn sled_displacement(&self, t: f64) -> f64 {
        match span(t, self.t_end) {
            Span::Nan => f64::NAN,
            Span::Before => 0.0,
            Span::During(t) => self.c * x_minus_sin(self.w * t),
            Span::After(dt) => extend(PI * self.c, 2.0 * self.v0, dt),
        }
    }

    fn impact_speed(&self) -> f64 {
        self.v0
    }

    fn duration(&self) -> f64 {
        self.t_end
    }

    fn total_delta_v(&self) -> f64 {
        2.0 * self.v0
    }

    fn peak_decel(&self) -> f64 {
        self.v0 * self.w
    }

    fn dynamic_crush(&self) -> Option<f64> {
        Some(self.c)
    }

    fn t_dynamic_crush(&self) -> Option<f64> {
        Some(FRAC_PI_2 / self.w)
    }

    fn t_centroid(&self) -> Option<f64> {
        Some(1.0 / self.w)
    }

    fn starts_with_step(&self) -> bool {
        false
    }

    fn ends_with_step(&self) -> bool {
        false
    }

    fn separation_time(&self) -> Option<f64> {
        Some(self.t_end)
    }

    fn restitution(&self) -> Option<f64> {
        Some(1.0)
    }
}

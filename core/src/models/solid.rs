//! The standard linear solid (three-parameter) barrier model.

use super::state_space::{Contact3, Scan};
use super::{ModelError, PulseModel, check_mass, check_ratio, check_speed};

/// Grid steps per `1 / sqrt((k1 + k2)/m)` when looking for separation.
const SCAN_STEPS_PER_RADIAN: f64 = 32.0;
/// Most grid steps (the step doubles every 1024).
const SCAN_MAX_STEPS: u32 = 16_384;

/// Standard linear solid: a spring `k1` in parallel with a Maxwell element
/// (spring `k2` in series with a damper `c`), against a rigid barrier,
/// vehicle mass `m`, impact speed `v0`. States: crush `x`, its rate `x'`,
/// and the Maxwell spring's deflection `q`:
///
/// ```text
/// m x'' = -F,   F = k1 x + k2 q,   q' = x' - (k2/c) q
/// x(0) = q(0) = 0,   x'(0) = v0,   contact while F > 0
/// ```
///
/// solved exactly per contact phase (matrix exponential, `state_space`
/// module). The characteristic polynomial is
/// `s^3 + (k2/c) s^2 + ((k1 + k2)/m) s + k1 k2 / (c m)`. No step at contact
/// (`F(0) = 0`, `F'(0) = (k1 + k2) v0`). Separation is the first return of
/// `F` to zero, found on a grid starting at `1/32` of `sqrt(m/(k1 + k2))`
/// (doubling after every 1024 steps) and refined by the bracketed solve; a
/// structure that does not let go within 16384 grid steps or
/// [`super::MAX_TIME_S`] is [`ModelError::NoSeparation`].
///
/// Limits: `k1 = 0` is the Maxwell model, `c -> 0` the spring-mass model
/// with `k1`, `c -> inf` the spring-mass model with `k1 + k2`, and
/// `k2 -> inf` at fixed `c` (a rigid Maxwell spring) the Kelvin model
/// `(k1, c)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StandardSolid {
    sys: Contact3,
    mass: f64,
    k1: f64,
    k2: f64,
    c: f64,
}

impl StandardSolid {
    /// From the impact speed `v0` (m/s), the mass `m` (kg), the parallel
    /// spring `k1 >= 0` (N/m), the Maxwell spring `k2 > 0` (N/m) and its
    /// damper `c > 0` (N s/m).
    pub fn from_elements(v0: f64, mass: f64, k1: f64, k2: f64, c: f64) -> Result<Self, ModelError> {
        let v0 = check_speed(v0)?;
        let m = check_mass(mass)?;
        if !(k1.is_finite() && k1 >= 0.0 && k2.is_finite() && k2 > 0.0) {
            return Err(ModelError::Stiffness);
        }
        if !(c.is_finite() && c > 0.0) {
            return Err(ModelError::DampingCoefficient);
        }
        let w_hi = libm::sqrt((k1 + k2) / m);
        if !(w_hi.is_finite() && w_hi > 0.0) {
            return Err(ModelError::Stiffness);
        }
        let a = [
            [0.0, 1.0, 0.0],
            [-k1 / m, 0.0, -k2 / m],
            [0.0, 1.0, -k2 / c],
        ];
        let sys = Contact3::new(
            a,
            v0,
            Scan {
                step: 1.0 / (SCAN_STEPS_PER_RADIAN * w_hi),
                max_steps: SCAN_MAX_STEPS,
            },
        )?;
        Ok(Self {
            sys,
            mass: m,
            k1,
            k2,
            c,
        })
    }

    /// Mass `m`, kg.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// `(k1, k2, c)`: N/m, N/m, N s/m.
    pub fn elements(&self) -> (f64, f64, f64) {
        (self.k1, self.k2, self.c)
    }

    /// Residual crush (the damper's set `x - q` at separation), m.
    pub fn residual_crush(&self) -> f64 {
        let [x, _, q, _, _] = self.sys.end_state();
        x - q
    }

    /// The same structure at another impact speed (m/s).
    pub fn with_impact_speed(&self, v0: f64) -> Result<Self, ModelError> {
        Self::from_elements(v0, self.mass, self.k1, self.k2, self.c)
    }

    /// The same structure carrying the mass `r m` (test weight change).
    pub fn with_mass_ratio(&self, r: f64) -> Result<Self, ModelError> {
        let r = check_ratio(r)?;
        Self::from_elements(self.sys.v0(), self.mass * r, self.k1, self.k2, self.c)
    }
}

super::contact3_pulse_model!(StandardSolid);

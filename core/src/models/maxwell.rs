//! The Maxwell (spring and damper in series) barrier model.

use super::kelvin::{MAX_DAMPING_RATIO, check_structure};
use super::state_space::{Contact3, Scan};
use super::{ModelError, PulseModel, check, check_mass, check_ratio, check_speed};
use core::f64::consts::PI;

/// Maxwell model: a spring `k` and a damper `c` in series against a rigid
/// barrier, vehicle mass `m`, impact speed `v0`. The node between spring and
/// damper is massless, so the states are the crush `x`, its rate `x'` and the
/// spring's deflection `q = x - y` (`y` the damper's own displacement):
///
/// ```text
/// m x'' = -k q,      c y' = k q,      q' = x' - (k/c) q
/// x(0) = q(0) = 0,   x'(0) = v0,      contact while F = k q > 0
/// ```
///
/// solved exactly per contact phase (matrix exponential, see the
/// `state_space` module). With `wn = sqrt(k/m)`, the Maxwell damping ratio
/// `z = sqrt(k m) / (2 c)` (underdamped: `0 <= z < 1`; `z = 0` is a rigid
/// damper, the spring-mass model), `sigma = z wn`, `wd = wn sqrt(1 - z^2)`,
/// the force obeys `F'' + 2 sigma F' + wn^2 F = 0`, `F(0) = 0`,
/// `F'(0) = k v0`, so in closed form
///
/// ```text
/// d(t)  = F/m = (v0 wn^2/wd) exp(-sigma t) sin(wd t)      m/s^2, no step
/// dv(t) = v0 [1 - exp(-sigma t) (cos wd t + (sigma/wd) sin wd t)]
/// ts    = pi / wd                                          separation
/// tm    = (pi - acos z) / wd                               (dv = v0)
/// e     = exp(-pi z / sqrt(1 - z^2)),      dv(ts) = (1 + e) v0
/// peak  = v0 wn exp(-sigma tp),  wd tp = acos z
/// ```
///
/// (the kinematics are taken from the state-space solution; the tests hold
/// both against an independent integration). After `ts` the spring is
/// relaxed, the damper keeps its set `y` (the residual crush) and the
/// vehicle leaves at `-e v0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Maxwell {
    sys: Contact3,
    z: f64,
    wn: f64,
}

impl Maxwell {
    /// From the impact speed `v0` (m/s), the Maxwell damping ratio
    /// `z = sqrt(k m) / (2 c)` (in `[0, `[`MAX_DAMPING_RATIO`]`]`) and the
    /// natural frequency `f = sqrt(k/m) / (2 pi)` (Hz).
    pub fn new(v0: f64, z: f64, frequency_hz: f64) -> Result<Self, ModelError> {
        let v0 = check_speed(v0)?;
        let (z, wn) = check_structure(z, frequency_hz)?;
        Self::build(v0, z, wn)
    }

    /// From the impact speed `v0` (m/s), the mass `m` (kg), the stiffness
    /// `k` (N/m) and the damping coefficient `c` (N s/m).
    pub fn from_elements(v0: f64, mass: f64, k: f64, c: f64) -> Result<Self, ModelError> {
        let v0 = check_speed(v0)?;
        let m = check_mass(mass)?;
        if !(k.is_finite() && k > 0.0) {
            return Err(ModelError::Stiffness);
        }
        if !(c.is_finite() && c > 0.0) {
            return Err(ModelError::DampingCoefficient);
        }
        let (z, wn) = check_structure(
            libm::sqrt(k * m) / (2.0 * c),
            libm::sqrt(k / m) / (2.0 * PI),
        )?;
        Self::build(v0, z, wn)
    }

    fn build(v0: f64, z: f64, wn: f64) -> Result<Self, ModelError> {
        let wd = wn * libm::sqrt((1.0 - z) * (1.0 + z));
        let ts = PI / wd;
        super::check_time(ts)?;
        let a = [
            [0.0, 1.0, 0.0],
            [0.0, 0.0, -wn * wn],
            [0.0, 1.0, -2.0 * z * wn],
        ];
        let sys = Contact3::new(
            a,
            v0,
            Scan {
                step: ts / 256.0,
                max_steps: 512,
            },
        )?;
        Ok(Self { sys, z, wn })
    }

    /// Maxwell damping ratio `z = sqrt(k m) / (2 c)`.
    pub fn damping_ratio(&self) -> f64 {
        self.z
    }

    /// Natural circular frequency `wn = sqrt(k/m)`, rad/s.
    pub fn omega_n(&self) -> f64 {
        self.wn
    }

    /// Natural frequency `wn / (2 pi)`, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.wn / (2.0 * PI)
    }

    /// Closed-form separation time `pi / wd`, s.
    pub fn separation_closed_form(&self) -> f64 {
        PI / (self.wn * libm::sqrt((1.0 - self.z) * (1.0 + self.z)))
    }

    /// Closed-form coefficient of restitution `exp(-pi z / sqrt(1 - z^2))`.
    pub fn restitution_closed_form(&self) -> f64 {
        libm::exp(-PI * self.z / libm::sqrt((1.0 - self.z) * (1.0 + self.z)))
    }

    /// Residual crush (the damper's set `y = x - q` at separation), m.
    pub fn residual_crush(&self) -> f64 {
        let [x, _, q, _, _] = self.sys.end_state();
        x - q
    }

    /// The same structure at another impact speed (m/s).
    pub fn with_impact_speed(&self, v0: f64) -> Result<Self, ModelError> {
        Self::build(check_speed(v0)?, self.z, self.wn)
    }

    /// The same structure (`k`, `c`) carrying the mass `r m`:
    /// `wn' = wn / sqrt(r)`, `z' = z sqrt(r)`.
    pub fn with_mass_ratio(&self, r: f64) -> Result<Self, ModelError> {
        let sr = libm::sqrt(check_ratio(r)?);
        let z = check(
            self.z * sr,
            0.0,
            MAX_DAMPING_RATIO,
            ModelError::DampingRatio,
        )?;
        Self::build(self.sys.v0(), z, self.wn / sr)
    }
}

super::contact3_pulse_model!(Maxwell);

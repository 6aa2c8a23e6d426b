//! `dv-gate`: the evaluator's reference predictor as a fire algorithm.

use super::params::{AlgorithmKind, Param, ParamError, Unit, check, defaults};
use super::{FireAlgorithm, SensingInput};
use crate::config::{Config, DEFAULT_CLEARANCE_M, DEFAULT_FIRE_GATE_MPS, DEFAULT_INFLATION_S};
use crate::predictor::Projection;

const GATE: usize = 0;
const CLEARANCE: usize = 1;
const INFLATION: usize = 2;

/// `dv-gate`: fire when the velocity change exceeds a gate and the travel
/// projected over the inflation time reaches the clearance.
///
/// ```text
/// fire  <=>  dv > gate  and  (s_pred >= delta  or  s >= delta)
/// s_pred = s + dv T_f + d T_f^2 / 2 + j T_f^3 / 6,   j = max(0, 2 (d t - dv) / t^2)
/// ```
///
/// with `t` from time zero, `d` the deceleration at this step and `j` the
/// slope of the ramp from time zero with the same `d` and `dv`. This is the
/// evaluator's reference predictor (`core/src/predictor.rs`, whose
/// arithmetic it calls), so with the evaluator's gate, first clearance and
/// inflation time ([`DvGate::from_config`]) its first fire is the
/// evaluator's [`crate::ClearanceResult::fire_required_step`] for the first
/// clearance, step for step (a test holds it over the closed-form pulses).
/// One exception: the evaluator's predictor also runs while debouncing
/// ([`crate::TimeOrigin::Threshold`]) and may flag there, before time zero
/// is confirmed; a fire algorithm sees only the event.
///
/// | parameter | unit | default | range | what |
/// |---|---|---|---|---|
/// | `gate` | m/s | 3.7 | 0 to 50 | velocity change that must be exceeded |
/// | `clearance` | m | 0.127 | 0.001 to 10 | free travel to the deployed bag, `delta` |
/// | `inflation` | s | 0.030 | 0 to 1 | projection horizon: the bag's inflation time `T_f` |
///
/// Good: no history and no division, three multiply-adds a step; the
/// projection is exact for a ramp from time zero and early for a falling
/// pulse, so a severe crash is flagged as soon as the gate opens. Bad: a
/// single dv gate cannot separate a soft must-fire crash (a pole, whose dv
/// at its RTTF is small) from a stiff no-fire barrier (whose dv passes the
/// gate late but surely): mild must-fire pulses are flagged late, after
/// their RTTF, because the gate holds them; the instantaneous `d` in the
/// projection makes it sensitive to ringing once the gate is open.
///
/// ```
/// use rttf_core::sensing::{DvGate, FireAlgorithm, SensingInput};
/// let mut a = DvGate::new(3.7, 0.127, 0.030).unwrap();
/// // 30 g held: at step 126 (12.6 ms) dv = 3.708 m/s > 3.7 and the
/// // projection is far past 127 mm.
/// let d = 30.0 * 9.80665;
/// let at = |n: u32| {
///     let t = n as f32 * 1e-4;
///     SensingInput::at(n, 1e-4, d, d * t, 0.5 * d * t * t)
/// };
/// assert!(!a.decide(&at(125)));
/// assert!(a.decide(&at(126)));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct DvGate {
    p: [f32; 3],
}

impl DvGate {
    /// The parameter table (SI units).
    pub const PARAMS: [Param; 3] = [
        Param {
            name: "gate",
            unit: Unit::MetrePerSecond,
            default: DEFAULT_FIRE_GATE_MPS,
            min: 0.0,
            max: 50.0,
            doc: "velocity change that must be exceeded before any fire",
        },
        Param {
            name: "clearance",
            unit: Unit::Metre,
            default: DEFAULT_CLEARANCE_M,
            min: 0.001,
            max: 10.0,
            doc: "free travel to the deployed bag",
        },
        Param {
            name: "inflation",
            unit: Unit::Second,
            default: DEFAULT_INFLATION_S,
            min: 0.0,
            max: 1.0,
            doc: "projection horizon: the bag's inflation time",
        },
    ];

    /// `dv-gate` with gate (m/s), clearance (m) and inflation time (s),
    /// each checked against [`DvGate::PARAMS`].
    pub fn new(gate_mps: f32, clearance_m: f32, inflation_s: f32) -> Result<Self, ParamError> {
        let k = AlgorithmKind::DvGate;
        Ok(Self {
            p: [
                check(k, GATE, gate_mps)?,
                check(k, CLEARANCE, clearance_m)?,
                check(k, INFLATION, inflation_s)?,
            ],
        })
    }

    /// The evaluator's own reference predictor for `config`: its fire gate,
    /// first clearance and inflation time. An error when one of them is
    /// outside the table's ranges (a gate above 50 m/s, a clearance below
    /// 1 mm) or the configuration has no clearance.
    pub fn from_config<const N: usize>(config: &Config<N>) -> Result<Self, ParamError> {
        let clearance = config.clearances().first().copied().unwrap_or(f32::NAN);
        Self::new(config.fire_gate_mps, clearance, config.inflation_s)
    }

    /// The gate, m/s.
    pub fn gate_mps(&self) -> f32 {
        self.p[GATE]
    }

    /// The clearance, m.
    pub fn clearance_m(&self) -> f32 {
        self.p[CLEARANCE]
    }

    /// The inflation time, s.
    pub fn inflation_s(&self) -> f32 {
        self.p[INFLATION]
    }

    pub(crate) fn values(&self) -> &[f32] {
        &self.p
    }

    pub(crate) fn set_value(&mut self, i: usize, value: f32) {
        if let Some(x) = self.p.get_mut(i) {
            *x = value;
        }
    }
}

impl Default for DvGate {
    fn default() -> Self {
        Self {
            p: defaults(&Self::PARAMS),
        }
    }
}

impl FireAlgorithm for DvGate {
    fn reset(&mut self) {}

    #[inline]
    fn decide(&mut self, input: &SensingInput) -> bool {
        // The evaluator's test, operand for operand (`Evaluator::predict`).
        if !(input.delta_v_mps > self.p[GATE]) {
            return false;
        }
        let s = input.travel_m;
        let delta = self.p[CLEARANCE];
        let p = Projection::new(
            s,
            input.delta_v_mps,
            input.decel_mps2,
            input.t_s,
            self.p[INFLATION],
        );
        p.reaches(delta) || s >= delta
    }
}

//! `dv-gate`: the evaluator's reference predictor as a fire algorithm.

use super::param::fire_algorithm;
use super::{FireAlgorithm, ParamError, SensingInput};
use crate::config::{Config, DEFAULT_CLEARANCE_M, DEFAULT_FIRE_GATE_MPS, DEFAULT_INFLATION_S};
use crate::predictor::Projection;

fire_algorithm! {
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
    pub struct DvGate: AlgorithmKind::DvGate {
        params {
            GATE gate: MetrePerSecond = 3.7 (DEFAULT_FIRE_GATE_MPS), 0.0 ..= 50.0,
                "velocity change that must be exceeded before any fire" => gate_mps;
            CLEARANCE clearance: Metre = 0.127 (DEFAULT_CLEARANCE_M), 0.001 ..= 10.0,
                "free travel to the deployed bag" symbol "delta" => clearance_m;
            INFLATION inflation: Second = 0.030 (DEFAULT_INFLATION_S), 0.0 ..= 1.0,
                "projection horizon: the bag's inflation time" symbol "T_f" => inflation_s;
        }
        state {}
    }
}

impl DvGate {
    /// The evaluator's own reference predictor for `config`: its fire gate,
    /// first clearance and inflation time. An error when one of them is
    /// outside the table's ranges (a gate above 50 m/s, a clearance below
    /// 1 mm) or the configuration has no clearance.
    pub fn from_config<const N: usize>(config: &Config<N>) -> Result<Self, ParamError> {
        let clearance = config.clearances().first().copied().unwrap_or(f32::NAN);
        Self::new(config.fire_gate_mps, clearance, config.inflation_s)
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

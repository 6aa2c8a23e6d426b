//! Cross-crate tests of rttf, and the shared pieces they use: sampling a
//! closed-form model into the stream the core consumes, and the grid over
//! which the reference predictor's timing is measured.

#![forbid(unsafe_code)]
use rttf_core::models::{Model, ModelKind, PulseModel};
use rttf_core::units::G0;
use rttf_core::{Config, Evaluator};

/// Samples `model` at period `t` s as SAE J211 accelerations in g, from time
/// zero to `end_s` ([`PulseModel::sampled_decel`], as `rttf-sim synth`).
pub fn sample_model(model: &Model, period_s: f64, end_s: f64) -> Vec<f32> {
    let n = (end_s / period_s).ceil() as usize + 1;
    (0..n)
        .map(|i| (-model.sampled_decel(i as f64 * period_s) / G0) as f32)
        .collect()
}

/// Outcome of one pulse of the predictor timing grid.
#[derive(Clone, Copy, Debug)]
pub struct PredictorCase {
    /// Pulse family.
    pub kind: ModelKind,
    /// Total velocity change of the pulse, m/s.
    pub delta_v_mps: f64,
    /// Pulse duration, s.
    pub duration_s: f64,
    /// Clearance, m.
    pub clearance_m: f64,
    /// True RTTF from the closed form, s (None when never reached).
    pub rttf_s: Option<f64>,
    /// Time of the reference predictor's flag, s (None when it never flags).
    pub flag_s: Option<f64>,
}

impl PredictorCase {
    /// How late the flag is, s: flag time minus the latest acceptable time,
    /// `max(RTTF, 0)` (no algorithm can fire before time zero). Negative is
    /// early. `None` without both a flag and an RTTF.
    pub fn lateness_s(&self) -> Option<f64> {
        Some(self.flag_s? - self.rttf_s?.max(0.0))
    }
}

/// The model of `kind` with total velocity change `dv` over `duration`; for
/// the spring-mass model the impact speed is `dv / 2` (it rebounds with
/// restitution 1) and the halfsine it makes lasts `duration`.
pub fn grid_model(kind: ModelKind, dv: f64, duration: f64) -> Model {
    let v = if kind == ModelKind::Sine {
        dv / 2.0
    } else {
        dv
    };
    Model::from_delta_v_duration(kind, v, duration).expect("grid parameters are valid")
}

/// Runs the reference predictor on one sampled pulse at 10 kHz.
pub fn predictor_case(
    kind: ModelKind,
    dv: f64,
    duration: f64,
    clearance: f64,
    fire_gate_mps: f32,
) -> PredictorCase {
    let period = 1.0e-4;
    let model = grid_model(kind, dv, duration);
    let inflation = 0.030;
    let rttf = model.time_to_travel(clearance).map(|t| t - inflation);
    let end = duration + 0.3;
    let samples = sample_model(&model, period, end);
    let config = Config::<1>::new(period as f32)
        .with_clearances(&[clearance as f32])
        .with_fire_gate(fire_gate_mps)
        .with_event_end(end as f32, end as f32 + 0.1);
    let mut ev = Evaluator::new(&config).expect("valid configuration");
    ev.step_block(&samples);
    let flag = ev
        .clearance(0)
        .and_then(|r| r.fire_required_step)
        .map(|n| f64::from(n) * period);
    PredictorCase {
        kind,
        delta_v_mps: dv,
        duration_s: duration,
        clearance_m: clearance,
        rttf_s: rttf,
        flag_s: flag,
    }
}

/// Velocity changes of the timing grid, m/s.
pub const GRID_DELTA_V: [f64; 10] = [2.0, 3.0, 3.6, 4.0, 5.0, 6.0, 8.0, 11.0, 15.0, 20.0];
/// Pulse durations of the timing grid, s.
pub const GRID_DURATION: [f64; 5] = [0.040, 0.060, 0.080, 0.110, 0.150];
/// Clearances of the timing grid, m.
pub const GRID_CLEARANCE: [f64; 3] = [0.127, 0.1524, 0.200];

//! `rttf.models`: closed-form and impact-model pulses, built by the
//! library's `ModelSpec` (the one `rttf-sim synth` builds from its flags)
//! and sampled by `commands::synth::sample` (the samples `synth` writes);
//! `v2v` is `commands::v2v::solve`, the report `rttf-sim v2v --format json`
//! prints.

use std::sync::Arc;

use pyo3::prelude::*;

use rttf_core::models::{ModelKind, PulseModel};
use rttf_sim::commands::synth::sample;
use rttf_sim::commands::v2v::{Front, V2vArgs, solve};
use rttf_sim::output::ModelSpec;
use rttf_sim::report::OutputFormat;
use rttf_sim::{RecordedPulse, RecordedUnit};

use crate::errors::config_error;
use crate::pulse::Pulse;

/// A model pulse (see `rttf.models.synth`).
#[pyfunction]
#[pyo3(signature = (model, *, v0 = None, delta_v = None, crush = None, duration = None, tm = None,
    damping = None, frequency = None, mass = None, stiffness = None, k1 = None, k2 = None,
    damper = None, rate = 10_000.0, pre = 0.0, post = 0.05, noise = None, seed = 1))]
pub fn synth(
    py: Python<'_>,
    model: &str,
    v0: Option<f64>,
    delta_v: Option<f64>,
    crush: Option<f64>,
    duration: Option<f64>,
    tm: Option<f64>,
    damping: Option<f64>,
    frequency: Option<f64>,
    mass: Option<f64>,
    stiffness: Option<f64>,
    k1: Option<f64>,
    k2: Option<f64>,
    damper: Option<f64>,
    rate: f64,
    pre: f64,
    post: f64,
    noise: Option<f64>,
    seed: u64,
) -> PyResult<Pulse> {
    let kind = ModelKind::from_name(model).ok_or_else(|| {
        let names: Vec<&str> = ModelKind::ALL
            .iter()
            .chain(&ModelKind::IMPACT)
            .map(|k| k.name())
            .collect();
        config_error(format!(
            "unknown model {model:?}: one of {}",
            names.join(", ")
        ))
    })?;
    let spec = ModelSpec {
        v0_mps: v0,
        delta_v_mps: delta_v,
        crush_m: crush,
        duration_s: duration,
        tm_s: tm,
        damping,
        frequency_hz: frequency,
        mass_kg: mass,
        stiffness_n_per_m: stiffness,
        k1_n_per_m: k1,
        k2_n_per_m: k2,
        damper_n_s_per_m: damper,
        ..ModelSpec::new(kind)
    };
    let built = py.detach(|| {
        let m = spec.build()?;
        let (first, period, accel) = sample(&m, rate, pre, post, noise, seed)?;
        Ok::<_, anyhow::Error>((m, first, period, accel))
    });
    let (m, first, period, accel) = built.map_err(|e| config_error(format!("{e:#}")))?;
    let mut p = RecordedPulse::new(
        format!("<{} model>", kind.name()),
        "accel",
        period,
        first as f64 * period,
        accel,
        RecordedUnit::MetrePerSecondSquared,
    );
    p.v0_mps = Some(m.impact_speed());
    p.metadata.push(("model".into(), kind.name().into()));
    p.metadata
        .extend(spec.params().into_iter().map(|(k, v)| (k.to_string(), v)));
    if let Some(c) = m.dynamic_crush() {
        p.metadata
            .push(("model_dynamic_crush_m".into(), c.to_string()));
    }
    if let Some(t) = m.t_dynamic_crush() {
        p.metadata
            .push(("model_t_dynamic_crush_s".into(), t.to_string()));
    }
    Ok(Pulse {
        inner: Arc::new(p),
        origin: None,
    })
}

/// One vehicle's front for `v2v`: its barrier test `(speed, crush, tm)`, or
/// `damping` and `frequency`.
fn front(
    n: usize,
    barrier: Option<(f64, f64, f64)>,
    kelvin: Option<(f64, f64)>,
) -> PyResult<Front> {
    match (barrier, kelvin) {
        (Some((speed_mps, crush_m, tm_s)), None) => Ok(Front::BarrierTest {
            speed_mps,
            crush_m,
            tm_s,
        }),
        (None, Some((damping, frequency_hz))) => Ok(Front::Kelvin {
            damping,
            frequency_hz,
        }),
        _ => Err(config_error(format!(
            "vehicle {n}: give its barrier test (v0, crush, tm) or its damping and frequency"
        ))),
    }
}

/// Two vehicles head-on: the JSON `rttf-sim v2v --format json` prints.
#[pyfunction]
#[pyo3(signature = (masses, closing_speed, barrier1, kelvin1, barrier2, kelvin2, clearances, inflation))]
pub fn v2v(
    masses: (f64, f64),
    closing_speed: f64,
    barrier1: Option<(f64, f64, f64)>,
    kelvin1: Option<(f64, f64)>,
    barrier2: Option<(f64, f64, f64)>,
    kelvin2: Option<(f64, f64)>,
    clearances: Vec<f64>,
    inflation: f64,
) -> PyResult<String> {
    let args = V2vArgs {
        masses_kg: [masses.0, masses.1],
        fronts: [front(1, barrier1, kelvin1)?, front(2, barrier2, kelvin2)?],
        closing_speed_mps: closing_speed,
        clearances_m: clearances,
        inflation_s: inflation,
        rate_hz: 10_000.0,
        output: None,
        format: OutputFormat::Json,
        plot: None,
        html: None,
    };
    let (report, _) = solve(&args).map_err(|e| config_error(format!("{e:#}")))?;
    serde_json::to_string(&report).map_err(|e| config_error(e.to_string()))
}

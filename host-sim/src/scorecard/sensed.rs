//! Sensed runs: what a fire algorithm sees of one event under one
//! perturbation, recorded once.
//!
//! The kinematics of a run (the [`SensingInput`] of every step: time, the
//! conditioned deceleration, `dv`, the travel) come from the core and the
//! perturbation alone, never from the algorithm's parameters. A search
//! over parameters (calibration, the misuse margin) records each run once
//! and replays the recording into a latched [`Sensor`] per setting, which
//! answers what stepping the core again would ([`super::perturb::run`]):
//! the same inputs, in the same order, the same latch.

use rayon::prelude::*;
use rttf_core::sensing::{Algorithm, FireAlgorithm, SensingInput, Sensor};

use super::perturb::{self, Perturbation};
use super::run::Event;

/// One (event, perturbation) run as the sensor sees it.
#[derive(Clone, Debug, Default)]
pub struct SensedRun {
    /// Every input the sensor is fed, in order (the core's steps in an
    /// event, and the steps after a reported gap).
    inputs: Vec<SensingInput>,
    /// Samples lost to the wake-up delay.
    skip: usize,
    /// Sample period, s.
    period_s: f64,
}

impl SensedRun {
    /// Records `event`'s run under `p` (the core stepped to the end of the
    /// stream, as [`perturb::run`] would without a fire).
    pub fn record(event: &Event, p: &Perturbation) -> Self {
        let base = event.base(p.rate_hz);
        let mut inputs = Vec::with_capacity(base.stream.len());
        let skip = perturb::drive(
            &base.config,
            &base.stream,
            base.period_s,
            p,
            event.row.line,
            |ev| {
                inputs.extend(ev.sensing_input());
                false
            },
        );
        Self {
            inputs,
            // A core that cannot be built sees nothing, and never fires.
            skip: skip.unwrap_or(0),
            period_s: base.period_s,
        }
    }

    /// The first fire of `sensor` over the run, s from the event's time
    /// zero: the inputs replayed up to the latch.
    pub fn fire_s<A: FireAlgorithm>(&self, sensor: &mut Sensor<A>) -> Option<f64> {
        sensor.reset();
        for input in &self.inputs {
            if sensor.observe(input) {
                break;
            }
        }
        sensor
            .fire_step()
            .map(|n| (self.skip as f64 + f64::from(n)) * self.period_s)
    }
}

/// Every run of `events` under `perturbations`, `[event][perturbation]`,
/// recorded in parallel (rayon).
pub fn record(events: &[&Event], perturbations: &[Perturbation]) -> Vec<Vec<SensedRun>> {
    events
        .par_iter()
        .map(|e| {
            perturbations
                .par_iter()
                .map(|p| SensedRun::record(e, p))
                .collect()
        })
        .collect()
}

/// `body` with `$a` the concrete algorithm inside `algorithm`: the replay
/// loop is compiled once per built-in, its `decide` inlined, instead of a
/// `match` on the kind at every step.
macro_rules! with_concrete {
    ($algorithm:expr, $a:ident => $body:expr) => {
        match $algorithm {
            Algorithm::DvGate($a) => $body,
            Algorithm::Window($a) => $body,
            Algorithm::Predicted($a) => $body,
            Algorithm::Immunity($a) => $body,
            Algorithm::VtBoundary($a) => $body,
            Algorithm::Combined($a) => $body,
        }
    };
}

/// The fire time of every recorded run under `algorithm`,
/// `[event][perturbation]` (on this thread: the callers parallelise over
/// settings).
pub fn fire_times(runs: &[&[SensedRun]], algorithm: &Algorithm) -> Vec<Vec<Option<f64>>> {
    with_concrete!(algorithm, a => fire_times_of(runs, a))
}

/// Whether `algorithm` fires in any recorded run (stops at the first).
pub fn any_fires(runs: &[&[SensedRun]], algorithm: &Algorithm) -> bool {
    with_concrete!(algorithm, a => any_fires_of(runs, a))
}

/// [`any_fires`] for `algorithm` at `threshold` of a threshold search,
/// where raising the threshold can only make a run fire later or not at
/// all: `quiet[i]` (one per run, grown to the runs' count, `+inf` at first)
/// is the lowest threshold at which run `i` was replayed without firing,
/// and a run quiet at or below `threshold` is not replayed again. The
/// answer is [`any_fires`]'s.
pub fn any_fires_above(
    runs: &[&[SensedRun]],
    algorithm: &Algorithm,
    threshold: f32,
    quiet: &mut Vec<f32>,
) -> bool {
    let all: Vec<&SensedRun> = runs.iter().flat_map(|e| e.iter()).collect();
    quiet.resize(all.len(), f32::INFINITY);
    with_concrete!(algorithm, a => {
        let mut sensor = Sensor::new(a.clone());
        for (run, q) in all.iter().zip(quiet.iter_mut()) {
            if *q <= threshold {
                continue;
            }
            if run.fire_s(&mut sensor).is_some() {
                return true;
            }
            *q = threshold;
        }
        false
    })
}

fn fire_times_of<A: FireAlgorithm + Clone>(
    runs: &[&[SensedRun]],
    algorithm: &A,
) -> Vec<Vec<Option<f64>>> {
    let mut sensor = Sensor::new(algorithm.clone());
    runs.iter()
        .map(|e| e.iter().map(|r| r.fire_s(&mut sensor)).collect())
        .collect()
}

fn any_fires_of<A: FireAlgorithm + Clone>(runs: &[&[SensedRun]], algorithm: &A) -> bool {
    let mut sensor = Sensor::new(algorithm.clone());
    runs.iter()
        .flat_map(|e| e.iter())
        .any(|r| r.fire_s(&mut sensor).is_some())
}

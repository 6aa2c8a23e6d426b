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
//!
//! What of a setting's replay does not depend on the setting is computed
//! once per run too: for `combined`, the velocity change over each window
//! the search uses ([`SensedRun::add_window`]); its replay is then a scan
//! of [`Combined::decides`] over the inputs and that column, with the same
//! first fire as the latched sensor (the run's steps increase and it is
//! one event, as the latch needs for no reset; a run that is not replays
//! through the sensor).

use rayon::prelude::*;
use rttf_core::sensing::{
    Algorithm, Combined, DvGate, FireAlgorithm, Immunity, Predicted, SensingInput, Sensor,
    VtBoundary, Window, WindowedDv,
};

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
    /// Whether the latched sensor sees the inputs as one event without a
    /// reset or a repeated step (steps increasing, one event number): the
    /// condition for the column scans.
    plain: bool,
    /// The windowed velocity change at each input, per window (`f32` bits
    /// of the window, s): [`Self::add_window`].
    windows: Vec<(u32, Vec<f32>)>,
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
        let plain = inputs
            .windows(2)
            .all(|w| w[1].step > w[0].step && w[1].event == w[0].event);
        Self {
            inputs,
            // A core that cannot be built sees nothing, and never fires.
            skip: skip.unwrap_or(0),
            period_s: base.period_s,
            plain,
            windows: Vec::new(),
        }
    }

    /// The same run with its amplitude times `factor` (as
    /// [`Self::fire_s_scaled`] replays it), without the windowed columns.
    #[must_use]
    pub fn scaled(&self, factor: f32) -> Self {
        Self {
            inputs: self.inputs.iter().map(|i| scaled(i, factor)).collect(),
            windows: Vec::new(),
            ..*self
        }
    }

    /// Computes the velocity change over `window_s` (s) at every input, once,
    /// for the scans of `combined` settings of that window.
    pub fn add_window(&mut self, window_s: f32) {
        let key = window_s.to_bits();
        if !self.plain || self.windows.iter().any(|w| w.0 == key) {
            return;
        }
        let mut dv = WindowedDv::new(window_s);
        let column = self.inputs.iter().map(|i| dv.push(i)).collect();
        self.windows.push((key, column));
    }

    /// The velocity change the sensor sees at `t_s` (s from the event's time
    /// zero): the last input at or before it, m/s; 0 before the first.
    pub fn delta_v_at(&self, t_s: f64) -> f64 {
        let n = self.inputs.partition_point(|i| {
            (self.skip as f64 + f64::from(i.step)) * self.period_s <= t_s + 1e-12
        });
        n.checked_sub(1)
            .map_or(0.0, |k| f64::from(self.inputs[k].delta_v_mps))
    }

    /// The time of the input at `index`, s from the event's time zero.
    fn time_of(&self, index: usize) -> f64 {
        let step = self.inputs[index].step.min(u32::MAX - 1);
        (self.skip as f64 + f64::from(step)) * self.period_s
    }

    /// The first fire of `sensor` over the run, s from the event's time
    /// zero: the inputs replayed up to the latch.
    pub fn fire_s<A: FireAlgorithm>(&self, sensor: &mut Sensor<A>) -> Option<f64> {
        self.fire_s_scaled(sensor, 1.0)
    }

    /// [`Self::fire_s`] of the same run with its amplitude times `factor`:
    /// the deceleration, `dv` and the travel of every input scaled (the
    /// core's kinematics are linear in the samples; a saturation or an
    /// offset perturbation, applied before, is scaled with them). A factor
    /// of 1 is the run as recorded.
    pub fn fire_s_scaled<A: FireAlgorithm>(
        &self,
        sensor: &mut Sensor<A>,
        factor: f32,
    ) -> Option<f64> {
        sensor.reset();
        for input in &self.inputs {
            if sensor.observe(&scaled(input, factor)) {
                break;
            }
        }
        sensor
            .fire_step()
            .map(|n| (self.skip as f64 + f64::from(n)) * self.period_s)
    }
}

/// `input` with its deceleration, `dv` and travel times `factor`.
fn scaled(input: &SensingInput, factor: f32) -> SensingInput {
    SensingInput {
        decel_mps2: input.decel_mps2 * factor,
        delta_v_mps: input.delta_v_mps * factor,
        travel_m: input.travel_m * factor,
        ..*input
    }
}

/// How a concrete algorithm is replayed over a run: through its latched
/// sensor, or (`combined`) by a scan over the run's windowed columns.
trait Replay: FireAlgorithm + Clone {
    /// [`SensedRun::fire_s`] of `sensor` over `run`, by the fastest exact way.
    fn fire_on(run: &SensedRun, sensor: &mut Sensor<Self>) -> Option<f64> {
        run.fire_s(sensor)
    }
}

impl Replay for DvGate {}
impl Replay for Window {}
impl Replay for Predicted {}
impl Replay for Immunity {}
impl Replay for VtBoundary {}

impl Replay for Combined {
    fn fire_on(run: &SensedRun, sensor: &mut Sensor<Self>) -> Option<f64> {
        let a = sensor.algorithm();
        let key = a.window_s().to_bits();
        match run.windows.iter().find(|w| w.0 == key) {
            Some((_, column)) => run
                .inputs
                .iter()
                .zip(column)
                .position(|(input, &dv_w)| a.decides(input, dv_w))
                .map(|n| run.time_of(n)),
            None => run.fire_s(sensor),
        }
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

/// Computes once, in every run, what the replay of `settings` needs and no
/// setting changes (the windowed columns of the `combined` settings'
/// windows), in parallel.
pub fn prepare(runs: &mut [Vec<SensedRun>], settings: &[Algorithm]) {
    let mut windows: Vec<f32> = Vec::new();
    for a in settings {
        if let Algorithm::Combined(c) = a
            && !windows
                .iter()
                .any(|w| w.to_bits() == c.window_s().to_bits())
        {
            windows.push(c.window_s());
        }
    }
    if windows.is_empty() {
        return;
    }
    runs.par_iter_mut().flatten().for_each(|run| {
        for &w in &windows {
            run.add_window(w);
        }
    });
}

/// The fire time of every recorded run under `algorithm`,
/// `[event][perturbation]` (on this thread: the callers parallelise over
/// settings).
pub fn fire_times(runs: &[&[SensedRun]], algorithm: &Algorithm) -> Vec<Vec<Option<f64>>> {
    rttf_core::each_builtin!(algorithm, a => fire_times_of(runs, a))
}

/// Whether `algorithm` fires in any recorded run (stops at the first).
pub fn any_fires(runs: &[&[SensedRun]], algorithm: &Algorithm) -> bool {
    rttf_core::each_builtin!(algorithm, a => any_fires_of(runs, a))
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
    rttf_core::each_builtin!(algorithm, a => {
        let mut sensor = Sensor::new(a.clone());
        for (run, q) in all.iter().zip(quiet.iter_mut()) {
            if *q <= threshold {
                continue;
            }
            if Replay::fire_on(run, &mut sensor).is_some() {
                return true;
            }
            *q = threshold;
        }
        false
    })
}

fn fire_times_of<A: Replay>(runs: &[&[SensedRun]], algorithm: &A) -> Vec<Vec<Option<f64>>> {
    let mut sensor = Sensor::new(algorithm.clone());
    runs.iter()
        .map(|e| e.iter().map(|r| A::fire_on(r, &mut sensor)).collect())
        .collect()
}

fn any_fires_of<A: Replay>(runs: &[&[SensedRun]], algorithm: &A) -> bool {
    let mut sensor = Sensor::new(algorithm.clone());
    runs.iter()
        .flat_map(|e| e.iter())
        .any(|r| A::fire_on(r, &mut sensor).is_some())
}

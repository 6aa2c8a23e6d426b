//! Calibration: an algorithm's thresholds chosen over a matrix.
//!
//! Each built-in has one *threshold* (a parameter that, raised, can only
//! make the algorithm fire later or not at all) and a few *shape*
//! parameters searched on a grid:
//!
//! | algorithm | threshold | grid | fixed to the scorecard's |
//! |---|---|---|---|
//! | `dv-gate` | `gate` | — | `clearance`, `inflation` |
//! | `window` | `threshold` | `window` 1 to 30 ms | — |
//! | `predicted` | `severity` | `window` 2 to 20 ms x `horizon` 30 to 50 ms | `clearance` |
//! | `immunity` | `velocity` | `travel` 3 to 60 mm | — |
//! | `vt-boundary` | `floor` | `knee` 14 to 60 ms x `start` 0 to 15 ms | — |
//! | `combined` | `floor` | `knee` 24 to 36 ms x `start` 0 to 18.5 ms x `window` 1.5 to 4 ms x `severity` 0.08 to 0.17 m/s | — |
//!
//! For every grid point the threshold is the lowest that fires no no-fire
//! event in any perturbation (bisection over the parameter's range, to
//! 1e-6 of it: the property is monotone in the threshold), since any
//! higher one only makes must-fire events later. The settings are then
//! ranked by false fires, then misses, then late must-fire events, then
//! the worst must-fire margin (largest first): "no no-fire violation
//! first, then the largest worst must-fire margin", with the count of
//! events on time put before the margin so that one crash no setting can
//! time (a soft pole) does not decide the calibration of all the others.
//!
//! The kinematics of every (event, perturbation) run are recorded once
//! ([`super::sensed`]) and each setting replayed over them: the same fire
//! times as stepping the core for each setting ([`calibrate_stepping`],
//! kept as the reference), at the cost of the algorithm alone.

use rayon::prelude::*;
use rttf_core::sensing::{Algorithm, AlgorithmKind};

use super::class::Class;
use super::run::{Event, EventScore, ScoreOptions, fire_times, score_events};
use super::sensed::{self, SensedRun};

/// The result of a calibration.
#[derive(Clone, Debug)]
pub struct Calibration {
    /// The chosen algorithm.
    pub algorithm: Algorithm,
    /// Its scorecard.
    pub scores: Vec<EventScore>,
    /// Settings searched (grid points).
    pub settings: usize,
    /// Event runs in all.
    pub runs: usize,
    /// Every setting searched with its rank's terms, best first (the chosen
    /// one first).
    pub tried: Vec<Tried>,
}

/// One setting the search tried, and the terms it was ranked by.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Tried {
    /// The setting, as `--algorithm` takes it.
    pub spec: String,
    /// False fires.
    pub false_fires: usize,
    /// Missed must-fire events.
    pub missed: usize,
    /// Late must-fire events.
    pub late: usize,
    /// The worst must-fire margin, s (`None` when no must-fire event fired).
    pub worst_must_margin_s: Option<f64>,
}

/// The calibrated threshold and the grid of an algorithm.
fn plan(kind: AlgorithmKind) -> (&'static str, Vec<(&'static str, Vec<f32>)>) {
    let ms = |v: &[f32]| v.iter().map(|x| x * 1e-3).collect::<Vec<f32>>();
    match kind {
        AlgorithmKind::DvGate => ("gate", vec![]),
        AlgorithmKind::Window => (
            "threshold",
            vec![(
                "window",
                ms(&[
                    1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0, 25.0, 30.0,
                ]),
            )],
        ),
        AlgorithmKind::Predicted => (
            "severity",
            vec![
                (
                    "window",
                    ms(&[2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 15.0]),
                ),
                (
                    "horizon",
                    ms(&[30.0, 33.0, 36.0, 39.0, 42.0, 46.0, 50.0, 55.0, 60.0]),
                ),
                ("clearance", ms(&[127.0, 110.0, 95.0])),
            ],
        ),
        AlgorithmKind::Immunity => (
            "velocity",
            vec![(
                "travel",
                (0..39).map(|i| (3.0 + 1.5 * i as f32) * 1e-3).collect(),
            )],
        ),
        // The floor is raised (the whole boundary with it, the parabola's
        // `k = floor / knee^2` too) until no no-fire event fires.
        AlgorithmKind::VtBoundary => (
            "floor",
            vec![
                (
                    "knee",
                    (0..24).map(|i| (14.0 + 2.0 * i as f32) * 1e-3).collect(),
                ),
                ("start", ms(&[0.0, 5.0, 10.0, 15.0])),
            ],
        ),
        // The start and the severity reject the short misuse pulses (the
        // curb strike), the knee the slow barriers: their grid is fine
        // where the default vehicle's calibration lies (docs/scorecard.md).
        AlgorithmKind::Combined => (
            "floor",
            vec![
                (
                    "knee",
                    ms(&[24.0, 26.0, 28.0, 29.0, 30.0, 31.0, 32.0, 34.0, 36.0]),
                ),
                ("start", ms(&[0.0, 10.0, 15.0, 17.0, 17.5, 18.0, 18.5])),
                ("window", ms(&[1.5, 2.0, 3.0, 4.0])),
                ("severity", vec![0.08, 0.11, 0.13, 0.14, 0.15, 0.17]),
            ],
        ),
    }
}

/// Every grid point of `base`.
fn grid(base: &Algorithm, axes: &[(&'static str, Vec<f32>)]) -> Vec<Algorithm> {
    let mut out = vec![base.clone()];
    for (name, values) in axes {
        out = out
            .iter()
            .flat_map(|a| {
                values.iter().filter_map(move |&v| {
                    let mut b = a.clone();
                    b.set(name, v).ok().map(|()| b)
                })
            })
            .collect();
    }
    out
}

/// Sort key: smaller is better.
fn rank(scores: &[EventScore]) -> (usize, usize, usize, f64) {
    use super::verdict::Verdict;
    let count = |v| scores.iter().filter(|e| e.verdict == v).count();
    let worst = scores
        .iter()
        .filter(|e| e.class == Class::Must)
        .filter_map(|e| e.margin_s)
        .fold(f64::INFINITY, f64::min);
    (
        count(Verdict::FalseFire),
        count(Verdict::Missed),
        count(Verdict::Late),
        -worst,
    )
}

/// What a calibration demands besides the scorecard's verdicts (a
/// must-fire margin is demanded by a negative tolerance in the
/// [`ScoreOptions`]: an event with less to spare is late).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Demands {
    /// No no-fire event may fire with its amplitude times this factor
    /// (`--misuse-margin`; 1: as recorded). The threshold is searched over
    /// the no-fire runs scaled by it ([`super::misuse`]).
    pub misuse_factor: f64,
}

impl Default for Demands {
    fn default() -> Self {
        Self { misuse_factor: 1.0 }
    }
}

/// Calibrates `base`'s kind over `events` (see the module docs): each run
/// recorded once, each setting replayed over the recordings.
pub fn calibrate(events: &[Event], base: &Algorithm, options: &ScoreOptions) -> Calibration {
    calibrate_reporting(events, base, options, Demands::default(), &|_| {})
}

/// The number of settings [`calibrate`] searches for `base`'s kind.
pub fn settings(base: &Algorithm) -> usize {
    grid(base, &plan(base.kind()).1).len()
}

/// [`calibrate`] under `demands`, calling `done(runs)` as each setting is
/// searched, with the event runs it took (from any thread, in any order):
/// a progress bar.
pub fn calibrate_reporting(
    events: &[Event],
    base: &Algorithm,
    options: &ScoreOptions,
    demands: Demands,
    done: &(dyn Fn(usize) + Sync),
) -> Calibration {
    let all: Vec<&Event> = events.iter().collect();
    let settings = grid(base, &plan(base.kind()).1);
    let mut recorded = sensed::record(&all, &options.perturbations);
    sensed::prepare(&mut recorded, &settings);
    // The no-fire runs the threshold is searched over, scaled by the
    // demanded misuse margin.
    let factor = demands.misuse_factor as f32;
    let mut scaled: Vec<Vec<SensedRun>> = events
        .iter()
        .zip(&recorded)
        .filter(|(e, _)| e.class == Class::No && factor != 1.0)
        .map(|(_, r)| r.iter().map(|run| run.scaled(factor)).collect())
        .collect();
    sensed::prepare(&mut scaled, &settings);
    let runs = |class: Option<Class>| -> Vec<&[SensedRun]> {
        events
            .iter()
            .zip(&recorded)
            .filter(|(e, _)| class.is_none_or(|c| e.class == c))
            .map(|(_, r)| r.as_slice())
            .collect()
    };
    let no_fire = if factor == 1.0 {
        runs(Some(Class::No))
    } else {
        scaled.iter().map(Vec::as_slice).collect()
    };
    let every = runs(None);
    search(
        events,
        base,
        options,
        |a, x, quiet| sensed::any_fires_above(&no_fire, a, x, quiet),
        |a| sensed::fire_times(&every, a),
        done,
    )
}

/// [`calibrate`] with the core stepped again for every run of every
/// setting: the reference the recorded path must agree with, and the
/// baseline of its benchmark.
pub fn calibrate_stepping(
    events: &[Event],
    base: &Algorithm,
    options: &ScoreOptions,
) -> Calibration {
    let no_fire: Vec<&Event> = events.iter().filter(|e| e.class == Class::No).collect();
    let all: Vec<&Event> = events.iter().collect();
    let perts = &options.perturbations;
    search(
        events,
        base,
        options,
        |a, _, _| {
            fire_times(&no_fire, a, perts)
                .iter()
                .any(|f| f.iter().any(Option::is_some))
        },
        |a| fire_times(&all, a, perts),
        &|_| {},
    )
}

/// The search of the module docs, with `fires_any` (whether a setting
/// fires any no-fire run) and `fire_times` (every run's fire time,
/// `[event][perturbation]`), calling `done(runs)` after each setting.
/// `fires_any(a, threshold, quiet)` may keep per-setting state in `quiet`
/// (empty at each setting's start).
fn search(
    events: &[Event],
    base: &Algorithm,
    options: &ScoreOptions,
    fires_any: impl Fn(&Algorithm, f32, &mut Vec<f32>) -> bool + Sync,
    fire_times: impl Fn(&Algorithm) -> Vec<Vec<Option<f64>>> + Sync,
    done: &(dyn Fn(usize) + Sync),
) -> Calibration {
    let kind = base.kind();
    let (threshold, axes) = plan(kind);
    let mut base = base.clone();
    // What the scorecard fixes.
    match kind {
        AlgorithmKind::DvGate => {
            let _ = base.set("clearance", options.clearance_m as f32);
            let _ = base.set("inflation", options.inflation_s as f32);
        }
        AlgorithmKind::Predicted => {
            let _ = base.set("clearance", options.clearance_m as f32);
        }
        AlgorithmKind::Window
        | AlgorithmKind::Immunity
        | AlgorithmKind::VtBoundary
        | AlgorithmKind::Combined => {}
    }
    let candidates = grid(&base, &axes);
    let param = kind.param(threshold).copied();
    let (lo0, hi0) = param.map_or((0.0, 1.0), |p| (p.min, p.max));
    let no_fire = events.iter().filter(|e| e.class == Class::No).count();
    let all: Vec<&Event> = events.iter().collect();
    let perts = &options.perturbations;
    let results: Vec<(Algorithm, Vec<EventScore>, usize)> = candidates
        .par_iter()
        .map(|cand| {
            let mut a = cand.clone();
            let mut runs = 0usize;
            let mut quiet = Vec::new();
            let mut at = |x: f32, a: &mut Algorithm, runs: &mut usize| {
                let _ = a.set(threshold, x);
                *runs += no_fire * perts.len();
                fires_any(a, x, &mut quiet)
            };
            let chosen = if !at(lo0, &mut a, &mut runs) {
                lo0
            } else if at(hi0, &mut a, &mut runs) {
                hi0
            } else {
                let (mut lo, mut hi) = (lo0, hi0);
                while hi - lo > 1e-6 * (hi0 - lo0) {
                    let mid = 0.5 * (lo + hi);
                    if at(mid, &mut a, &mut runs) {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                hi
            };
            let _ = a.set(threshold, chosen);
            let fires = fire_times(&a);
            runs += all.len() * perts.len();
            let scores = score_events(&all, &fires, perts, options.tolerance_s);
            done(runs);
            (a, scores, runs)
        })
        .collect();
    let runs = results.iter().map(|r| r.2).sum();
    let settings = results.len();
    let mut ranked: Vec<(_, Tried)> = results
        .iter()
        .map(|(a, scores, _)| {
            let r = rank(scores);
            let tried = Tried {
                spec: super::spec_text(a),
                false_fires: r.0,
                missed: r.1,
                late: r.2,
                worst_must_margin_s: Some(-r.3).filter(|m| m.is_finite()),
            };
            (r, tried)
        })
        .collect();
    ranked.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
    let tried = ranked.into_iter().map(|(_, t)| t).collect();
    let best = results
        .into_iter()
        .min_by(|a, b| {
            rank(&a.1)
                .partial_cmp(&rank(&b.1))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .map(|(a, s, _)| (a, s));
    let (algorithm, mut scores) = best.unwrap_or_else(|| (base.clone(), Vec::new()));
    let margins = super::misuse::margins(&all, &algorithm, perts);
    for (s, m) in scores.iter_mut().zip(margins) {
        s.misuse_margin = m;
    }
    Calibration {
        algorithm,
        scores,
        settings,
        runs,
        tried,
    }
}

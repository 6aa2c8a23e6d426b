//! The misuse margin of a no-fire event: the factor by which its amplitude
//! could grow before the algorithm fires (docs/scorecard.md, "Misuse
//! margin").
//!
//! Each (event, perturbation) run is recorded once ([`SensedRun`]) and
//! replayed with its deceleration, `dv` and travel scaled by a factor `k`
//! (the kinematics are linear in the pulse); the event fires at `k` when
//! any of its perturbation runs does. The margin is the lowest `k` found
//! to fire, by doubling from 1 and then bisection until the quiet and the
//! firing factor are within 1 % ([`RESOLUTION`]): the true value lies in
//! `(margin / 1.01, margin]`. A no-fire event that already fires has a
//! margin below 1 (searched down to 1/[`MAX_FACTOR`]); one that does not
//! fire at [`MAX_FACTOR`] times its amplitude is given [`MAX_FACTOR`]
//! (read "at least"). The
//! search takes firing as monotone in the amplitude, as the threshold
//! search of calibration takes it in the threshold.

use rayon::prelude::*;
use rttf_core::sensing::{FireAlgorithm, Sensor};

use super::class::Class;
use super::perturb::Perturbation;
use super::run::Event;
use super::sensed::SensedRun;

/// The ratio of the firing to the quiet factor at which the search stops.
pub const RESOLUTION: f64 = 1.01;

/// The largest factor searched: above it the event has no margin to report.
pub const MAX_FACTOR: f64 = 100.0;

/// A misuse margin below this is flagged in the reports (a gust, a harder
/// pothole, away from a false fire): 1.2, an assumption of this tool, not
/// a standard's value.
pub const WARN_BELOW: f64 = 1.2;

/// The lowest factor at which `fires` holds, to [`RESOLUTION`] (see the
/// module docs); [`MAX_FACTOR`] when it does not hold there.
pub fn fire_factor(mut fires: impl FnMut(f64) -> bool) -> f64 {
    let (mut quiet, mut firing);
    if fires(1.0) {
        // Already fires: down by halves to a quiet factor.
        firing = 1.0;
        quiet = 0.5;
        while fires(quiet) {
            firing = quiet;
            if quiet <= 1.0 / MAX_FACTOR {
                return firing;
            }
            quiet = (quiet * 0.5).max(1.0 / MAX_FACTOR);
        }
    } else {
        quiet = 1.0;
        firing = 2.0;
        while !fires(firing) {
            if firing >= MAX_FACTOR {
                return MAX_FACTOR;
            }
            quiet = firing;
            firing = (firing * 2.0).min(MAX_FACTOR);
        }
    }
    while firing / quiet > RESOLUTION {
        let mid = (quiet * firing).sqrt();
        if fires(mid) {
            firing = mid;
        } else {
            quiet = mid;
        }
    }
    firing
}

/// The misuse margin of `event` under `sensor`'s algorithm over its runs
/// under `perturbations` (each recorded once): `None` for an event that is
/// not no-fire.
pub fn event_margin<A: FireAlgorithm>(
    event: &Event,
    perturbations: &[Perturbation],
    sensor: &mut Sensor<A>,
) -> Option<f64> {
    if event.class != Class::No {
        return None;
    }
    let runs: Vec<SensedRun> = perturbations
        .iter()
        .map(|p| SensedRun::record(event, p))
        .collect();
    Some(fire_factor(|k| {
        runs.iter()
            .any(|r| r.fire_s_scaled(sensor, k as f32).is_some())
    }))
}

/// The misuse margin of every event (`None` where it is not no-fire),
/// events in parallel, each with its own copy of `algorithm`.
pub fn margins<A>(
    events: &[&Event],
    algorithm: &A,
    perturbations: &[Perturbation],
) -> Vec<Option<f64>>
where
    A: FireAlgorithm + Clone + Send + Sync,
{
    events
        .par_iter()
        .map(|e| event_margin(e, perturbations, &mut Sensor::new(algorithm.clone())))
        .collect()
}

/// [`margins`] through one sensor, event after event: for an algorithm that
/// cannot be copied or shared between threads (a C plug-in).
pub fn margins_sequential<A: FireAlgorithm>(
    events: &[&Event],
    sensor: &mut Sensor<A>,
    perturbations: &[Perturbation],
) -> Vec<Option<f64>> {
    events
        .iter()
        .map(|e| event_margin(e, perturbations, sensor))
        .collect()
}

/// The smallest misuse margin of `margins` (`None` when there is none).
pub fn smallest(margins: impl IntoIterator<Item = Option<f64>>) -> Option<f64> {
    margins.into_iter().flatten().reduce(f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_factor_is_found_to_one_percent_from_either_side() {
        for truth in [0.013, 0.3, 0.999, 1.0, 1.005, 1.2, 3.7, 64.0, 99.5] {
            let mut calls = 0;
            let k = fire_factor(|k| {
                calls += 1;
                k >= truth
            });
            assert!(
                k >= truth && k <= truth * RESOLUTION + 1e-12,
                "{truth}: {k}"
            );
            assert!(calls < 30, "{truth}: {calls} calls");
        }
        // Quiet at the largest factor: reported as it.
        assert_eq!(fire_factor(|k| k >= 150.0), MAX_FACTOR);
        // Fires at any amplitude: the smallest factor searched.
        assert_eq!(fire_factor(|_| true), 1.0 / MAX_FACTOR);
    }
}

/// Why a must-fire event cannot be separated from the misuse by velocity
/// alone: its `dv` at its RTTF against the largest `dv` of a no-fire event
/// at the same time.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Separation {
    /// The must-fire event's `file` cell.
    pub event: String,
    /// Its RTTF, s.
    pub rttf_s: f64,
    /// Its `dv` at the RTTF, m/s.
    pub delta_v_mps: f64,
    /// The no-fire event with the largest `dv` at that time.
    pub no_fire_event: String,
    /// That `dv`, m/s.
    pub no_fire_delta_v_mps: f64,
}

/// For each must-fire event with an RTTF, its `dv` at the RTTF against the
/// largest no-fire `dv` at the same time (nominal runs): where the no-fire
/// `dv` is the larger, no threshold on `dv(t)` fires the one on time and
/// not the other.
pub fn separations(events: &[Event]) -> Vec<Separation> {
    let nominal: Vec<SensedRun> = events
        .par_iter()
        .map(|e| SensedRun::record(e, &Perturbation::NOMINAL))
        .collect();
    let no_fire: Vec<(&Event, &SensedRun)> = events
        .iter()
        .zip(&nominal)
        .filter(|(e, _)| e.class == Class::No)
        .collect();
    events
        .iter()
        .zip(&nominal)
        .filter(|(e, _)| e.class == Class::Must)
        .filter_map(|(e, run)| {
            let rttf = e.rttf_s?;
            let (worst, dv) = no_fire
                .iter()
                .map(|(n, r)| (n, r.delta_v_at(rttf)))
                .max_by(|a, b| a.1.total_cmp(&b.1))?;
            Some(Separation {
                event: e.row.file.clone(),
                rttf_s: rttf,
                delta_v_mps: run.delta_v_at(rttf),
                no_fire_event: worst.row.file.clone(),
                no_fire_delta_v_mps: dv,
            })
        })
        .collect()
}

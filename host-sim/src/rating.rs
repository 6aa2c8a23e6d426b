//! The ISO/TS 18571 objective rating of a model's curve against a
//! record's: corridor, phase, magnitude and slope scores, each in
//! `[0, 1]`, and the overall rating `0.4 Z + 0.2 E_P + 0.2 E_M + 0.2 E_S`
//! (docs/method.md section 9 has the definitions and the worked values).
//!
//! The reference curve `T` is the record's, the comparison `C` the model's,
//! both sampled at 10 kHz over the same interval (the standard's rate;
//! [`rate_fit`] resamples a record taken at another rate linearly). The
//! parameters are the standard's: corridor widths `a0 = 0.05` and
//! `b0 = 0.5` of `max |T|` with exponent `k_z = 2`; phase shift limit
//! `eps_P = 0.2` of the interval, `k_P = 1`; magnitude error limit
//! `eps_M = 0.5`, `k_M = 1`, after dynamic time warping in a Sakoe–Chiba
//! band of 10 % of the shifted length; slope error limit `eps_S = 2`, slope
//! by central differences smoothed by a 9-point moving average (1, 3, 5, 7
//! points at the ends).

use rttf_core::models::PulseModel;
use serde::Serialize;

use crate::fit::Record;

/// Inner corridor half width, a share of `max |T|` (`a0`).
pub const INNER_CORRIDOR: f64 = 0.05;
/// Outer corridor half width, a share of `max |T|` (`b0`).
pub const OUTER_CORRIDOR: f64 = 0.5;
/// Corridor exponent `k_z`.
pub const CORRIDOR_EXPONENT: i32 = 2;
/// Largest time shift the phase score allows, a share of the interval
/// (`eps_P`).
pub const PHASE_SHIFT_LIMIT: f64 = 0.2;
/// Magnitude error at which the magnitude score is 0 (`eps_M`).
pub const MAGNITUDE_LIMIT: f64 = 0.5;
/// Slope error at which the slope score is 0 (`eps_S`).
pub const SLOPE_LIMIT: f64 = 2.0;
/// The dynamic time warping band, a share of the shifted curves' length.
pub const DTW_BAND: f64 = 0.1;
/// Weights of corridor, phase, magnitude and slope in the overall rating.
pub const WEIGHTS: [f64; 4] = [0.4, 0.2, 0.2, 0.2];
/// The sample rate the standard rates at, Hz.
pub const RATE_HZ: f64 = 10_000.0;

/// One curve's rating.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rating {
    /// Corridor score `Z`.
    pub corridor: f64,
    /// Phase score `E_P`.
    pub phase: f64,
    /// Magnitude score `E_M`.
    pub magnitude: f64,
    /// Slope score `E_S`.
    pub slope: f64,
    /// `0.4 Z + 0.2 E_P + 0.2 E_M + 0.2 E_S`.
    pub overall: f64,
    /// The time shift of the best correlation, s (positive: the model
    /// lags the record).
    pub shift_s: f64,
    /// The standard's grade: `excellent` (above 0.94), `good` (above 0.8),
    /// `fair` (above 0.58), `poor`.
    pub grade: &'static str,
}

/// A fit's ratings, on the deceleration pulse and on `dv`, over `[0,
/// t_end]` (the record's largest `dv`, at least `tm`); `None` where a curve
/// cannot be rated (fewer than 10 samples, or a record curve that is 0
/// throughout).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FitRating {
    /// On the deceleration.
    pub pulse: Option<Rating>,
    /// On the velocity change.
    pub delta_v: Option<Rating>,
    /// End of the rated interval, s.
    pub t_end_s: f64,
}

/// The standard's grade of an overall rating.
pub fn grade(overall: f64) -> &'static str {
    if overall > 0.94 {
        "excellent"
    } else if overall > 0.8 {
        "good"
    } else if overall > 0.58 {
        "fair"
    } else {
        "poor"
    }
}

/// Rates `comparison` against `reference`, two curves of equal length
/// sampled at `period` s; `None` when they are shorter than 10 samples,
/// of unequal length, or `reference` is 0 throughout.
pub fn rate(reference: &[f64], comparison: &[f64], period: f64) -> Option<Rating> {
    let n = reference.len();
    if n < 10 || comparison.len() != n {
        return None;
    }
    let t_norm = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if !(t_norm > 0.0 && t_norm.is_finite()) {
        return None;
    }
    let corridor = corridor_score(reference, comparison, t_norm);
    let (lag, (c, t)) = best_shift(reference, comparison);
    let limit = PHASE_SHIFT_LIMIT * n as f64;
    let phase = if lag == 0 {
        1.0
    } else {
        ((limit - lag.unsigned_abs() as f64) / limit).max(0.0)
    };
    let magnitude = {
        let e = magnitude_error(c, t);
        if e > MAGNITUDE_LIMIT {
            0.0
        } else {
            (MAGNITUDE_LIMIT - e) / MAGNITUDE_LIMIT
        }
    };
    let slope = {
        let (dc, dt) = (smoothed_slope(c, period), smoothed_slope(t, period));
        let e = l1_diff(&dc, &dt) / l1(&dt);
        if e.is_nan() || e >= SLOPE_LIMIT {
            0.0
        } else if e <= 0.0 {
            1.0
        } else {
            (SLOPE_LIMIT - e) / SLOPE_LIMIT
        }
    };
    let overall =
        WEIGHTS[0] * corridor + WEIGHTS[1] * phase + WEIGHTS[2] * magnitude + WEIGHTS[3] * slope;
    Some(Rating {
        corridor,
        phase,
        magnitude,
        slope,
        overall,
        shift_s: lag as f64 * period,
        grade: grade(overall),
    })
}

/// The corridor score: each point 1 inside the inner corridor, 0 outside
/// the outer, `((b - d)/(b - a))^k_z` between; their mean.
fn corridor_score(reference: &[f64], comparison: &[f64], t_norm: f64) -> f64 {
    let (a, b) = (INNER_CORRIDOR * t_norm, OUTER_CORRIDOR * t_norm);
    let sum: f64 = reference
        .iter()
        .zip(comparison)
        .map(|(r, c)| {
            let d = (r - c).abs();
            if d < a {
                1.0
            } else if d > b {
                0.0
            } else {
                ((b - d) / (b - a)).powi(CORRIDOR_EXPONENT)
            }
        })
        .sum();
    sum / reference.len() as f64
}

/// Pearson's correlation of two equal-length slices (`NaN` when one is
/// constant).
fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        let (dx, dy) = (x - ma, y - mb);
        sab += dx * dy;
        saa += dx * dx;
        sbb += dy * dy;
    }
    sab / (saa * sbb).sqrt()
}

/// The lag `L` (samples, in `[-W, W - 1]`, `W = floor(0.2 n) + 1`) at which
/// the comparison `C[max(L, 0)..]` best correlates with the reference
/// `T[max(-L, 0)..]` over their overlap, ties to the smaller `|L|`; with
/// the two shifted curves `(C, T)`.
fn best_shift<'a>(reference: &'a [f64], comparison: &'a [f64]) -> (i64, (&'a [f64], &'a [f64])) {
    let n = reference.len();
    let w = (n as f64 * PHASE_SHIFT_LIMIT).floor() as i64 + 1;
    let shifted = |lag: i64| {
        let k = lag.unsigned_abs() as usize;
        if lag >= 0 {
            (&comparison[k..], &reference[..n - k])
        } else {
            (&comparison[..n - k], &reference[k..])
        }
    };
    let mut best = (0_i64, f64::NEG_INFINITY);
    for lag in -w..w {
        if lag.unsigned_abs() as usize + 2 > n {
            continue;
        }
        let (c, t) = shifted(lag);
        let rho = pearson(c, t);
        let better = rho > best.1 || (rho == best.1 && lag.abs() < best.0.abs());
        if rho.is_finite() && better {
            best = (lag, rho);
        }
    }
    (best.0, shifted(best.0))
}

fn l1(a: &[f64]) -> f64 {
    a.iter().map(|v| v.abs()).sum()
}

fn l1_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum()
}

/// The magnitude error `|C_w - T_w|_1 / |T_w|_1` of the two curves warped
/// onto each other ([`warp_path`]).
fn magnitude_error(c: &[f64], t: &[f64]) -> f64 {
    let path = warp_path(c, t);
    let num: f64 = path.iter().map(|&(i, j)| (c[i] - t[j]).abs()).sum();
    let den: f64 = path.iter().map(|&(_, j)| t[j].abs()).sum();
    if num == 0.0 { 0.0 } else { num / den }
}

/// The dynamic time warping of `c` onto `t` (equal lengths `n`): the path
/// from `(0, 0)` to `(n-1, n-1)` by steps `(1, 0)`, `(0, 1)`, `(1, 1)`
/// that minimises the sum of `(c_i - t_j)^2` within the band
/// `|i - j| <= ceil(0.1 n) - 1`; ties go to the diagonal.
pub fn warp_path(c: &[f64], t: &[f64]) -> Vec<(usize, usize)> {
    let n = c.len();
    let band = ((DTW_BAND * n as f64).ceil() as usize).saturating_sub(1);
    let width = 2 * band + 1;
    // acc[i][j - i + band]: the least cost of a path to (i, j).
    let mut acc = vec![f64::INFINITY; n * width];
    let at = |acc: &[f64], i: usize, j: usize| -> f64 {
        if j + band < i || j > i + band {
            f64::INFINITY
        } else {
            acc[i * width + j + band - i]
        }
    };
    // The least costs of the three cells a path reaches (i, j) from:
    // diagonal, up, left (infinite off the grid).
    let before = |acc: &[f64], i: usize, j: usize| -> (f64, f64, f64) {
        let d = if i > 0 && j > 0 {
            at(acc, i - 1, j - 1)
        } else {
            f64::INFINITY
        };
        let up = if i > 0 {
            at(acc, i - 1, j)
        } else {
            f64::INFINITY
        };
        let left = if j > 0 {
            at(acc, i, j - 1)
        } else {
            f64::INFINITY
        };
        (d, up, left)
    };
    for i in 0..n {
        for j in i.saturating_sub(band)..(i + band + 1).min(n) {
            let cost = (c[i] - t[j]).powi(2);
            let prev = if i == 0 && j == 0 {
                0.0
            } else {
                let (d, up, left) = before(&acc, i, j);
                d.min(up).min(left)
            };
            acc[i * width + j + band - i] = cost + prev;
        }
    }
    let mut path = vec![(n - 1, n - 1)];
    let (mut i, mut j) = (n - 1, n - 1);
    while i > 0 || j > 0 {
        let (d, up, left) = before(&acc, i, j);
        if d <= up && d <= left {
            (i, j) = (i - 1, j - 1);
        } else if up <= left {
            i -= 1;
        } else {
            j -= 1;
        }
        path.push((i, j));
    }
    path.reverse();
    path
}

/// The slope the standard compares: central differences (one-sided at the
/// ends) over `period`, then a 9-point moving average, whose first and last
/// 4 points average the first and last 1, 3, 5, 7 differences.
fn smoothed_slope(y: &[f64], period: f64) -> Vec<f64> {
    let n = y.len();
    let d: Vec<f64> = (0..n)
        .map(|k| match k {
            0 => (y[1] - y[0]) / period,
            k if k == n - 1 => (y[n - 1] - y[n - 2]) / period,
            k => (y[k + 1] - y[k - 1]) / (2.0 * period),
        })
        .collect();
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let mut out = vec![0.0; n];
    for (k, o) in out.iter_mut().enumerate().take(n.saturating_sub(4)).skip(4) {
        *o = mean(&d[k - 4..=k + 4]);
    }
    for (k, nr) in [1, 3, 5, 7].into_iter().enumerate() {
        if nr <= n {
            out[k] = mean(&d[..nr]);
            out[n - 1 - k] = mean(&d[n - nr..]);
        }
    }
    out
}

/// The record's curve `y` (one value a sample of `period`) at 10 kHz over
/// `[0, t_end]`, linear between samples.
fn resampled(y: &[f64], period: f64, t_end: f64) -> Vec<f64> {
    let n = (t_end * RATE_HZ + 1e-9).floor() as usize + 1;
    (0..n)
        .map(|k| {
            let x = k as f64 / RATE_HZ / period;
            let i = (x.floor() as usize).min(y.len().saturating_sub(2));
            let w = (x - i as f64).clamp(0.0, 1.0);
            y[i] + w * (y[(i + 1).min(y.len() - 1)] - y[i])
        })
        .collect()
}

/// `model` rated against the record on the pulse and on `dv`, over `[0,
/// t_end]` with `t_end` the time of the record's largest `dv` (at least
/// `tm`): the crash to the end of the rebound.
pub fn rate_fit(r: &Record, model: &dyn PulseModel) -> FitRating {
    let t_end = r
        .t_max_delta_v
        .min((r.delta_v.len().saturating_sub(1)) as f64 * r.period_s);
    let h = 1.0 / RATE_HZ;
    let n = (t_end * RATE_HZ + 1e-9).floor() as usize + 1;
    let times = (0..n).map(|k| k as f64 * h);
    let pulse_model: Vec<f64> = times.clone().map(|t| model.decel(t)).collect();
    let dv_model: Vec<f64> = times.map(|t| model.delta_v(t)).collect();
    FitRating {
        pulse: rate(&resampled(&r.decel, r.period_s, t_end), &pulse_model, h),
        delta_v: rate(&resampled(&r.delta_v, r.period_s, t_end), &dv_model, h),
        t_end_s: t_end,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const H: f64 = 1e-4;

    fn sine(n: usize, shift: f64, scale: f64) -> Vec<f64> {
        (0..n)
            .map(|i| scale * (2.0 * PI * (i as f64 - shift) / 1000.0).sin())
            .collect()
    }

    /// The corridor score of point differences `d` with `max |T| = 1`, as
    /// the standard writes it.
    fn corridor_of(d: impl Iterator<Item = f64>, n: usize) -> f64 {
        d.map(|d| {
            if d < 0.05 {
                1.0
            } else if d > 0.5 {
                0.0
            } else {
                ((0.5 - d) / 0.45).powi(2)
            }
        })
        .sum::<f64>()
            / n as f64
    }

    #[test]
    fn identical_curves_rate_one() {
        let y = sine(1001, 0.0, 1.0);
        let r = rate(&y, &y, H).unwrap();
        for s in [r.corridor, r.phase, r.magnitude, r.slope, r.overall] {
            assert_eq!(s, 1.0, "{r:?}");
        }
        assert_eq!(r.grade, "excellent");
    }

    #[test]
    fn a_shifted_sine_scores_its_shift_by_hand() {
        // T = sin(2 pi i/1000), C the same 50 samples (5 ms) later, over
        // one period (n = 1001). The overlaps at lag 50 are identical
        // (correlation 1): phase (0.2 n - 50)/(0.2 n), magnitude and slope
        // 1. Corridor: |C - T| = 2 sin(phi/2) |cos(theta_i - phi/2)|,
        // phi = 2 pi 50/1000.
        let n = 1001;
        let (t, c) = (sine(n, 0.0, 1.0), sine(n, 50.0, 1.0));
        let r = rate(&t, &c, H).unwrap();
        let phase = (0.2 * n as f64 - 50.0) / (0.2 * n as f64);
        let phi = 2.0 * PI * 50.0 / 1000.0;
        let z = corridor_of(
            (0..n).map(|i| {
                2.0 * (phi / 2.0).sin() * (2.0 * PI * i as f64 / 1000.0 - phi / 2.0).cos().abs()
            }),
            n,
        );
        assert!((r.shift_s - 0.005).abs() < 1e-12, "{r:?}");
        assert!((r.phase - phase).abs() < 1e-12, "{r:?} vs {phase}");
        assert!((r.magnitude - 1.0).abs() < 1e-12, "{r:?}");
        assert!((r.slope - 1.0).abs() < 1e-12, "{r:?}");
        assert!((r.corridor - z).abs() < 1e-9, "{r:?} vs {z}");
        let overall = 0.4 * z + 0.2 * phase + 0.4;
        assert!((r.overall - overall).abs() < 1e-9);
        // The worked value of docs/method.md section 9.
        assert!((phase - 0.750250).abs() < 1e-6, "{phase}");
        assert!((z - 0.48062).abs() < 5e-5, "{z}");
        assert!((overall - 0.74230).abs() < 5e-5, "{overall}");
    }

    /// An independent DTW: the full cost matrix by recursion on
    /// anti-diagonals, the path cost only.
    fn dtw_cost_full(c: &[f64], t: &[f64], band: usize) -> f64 {
        let n = c.len();
        let mut d = vec![vec![f64::INFINITY; n + 1]; n + 1];
        d[0][0] = 0.0;
        for s in 2..=2 * n {
            for i in 1..=n {
                let Some(j) = s.checked_sub(i) else { continue };
                if j == 0 || j > n || i.abs_diff(j) > band {
                    continue;
                }
                let m = d[i - 1][j - 1].min(d[i - 1][j]).min(d[i][j - 1]);
                d[i][j] = (c[i - 1] - t[j - 1]).powi(2) + m;
            }
        }
        d[n][n]
    }

    #[test]
    fn a_scaled_sine_scores_its_scale_by_hand() {
        // C = 1.2 T: correlation 1 at lag 0 (phase 1); every slope 1.2
        // times T's (slope error 0.2, score 0.9); |C - T| = 0.2 |T|.
        let n = 1001;
        let (t, c) = (sine(n, 0.0, 1.0), sine(n, 0.0, 1.2));
        let r = rate(&t, &c, H).unwrap();
        assert_eq!(r.phase, 1.0);
        assert!((r.slope - 0.9).abs() < 1e-9, "{r:?}");
        let z = corridor_of(t.iter().map(|v| 0.2 * v.abs()), n);
        assert!((r.corridor - z).abs() < 1e-12, "{r:?} vs {z}");
        // The warp is the least-cost one: its cost equals an independent
        // full-matrix DTW's, and the magnitude error is taken on it.
        let path = warp_path(&c, &t);
        let cost: f64 = path.iter().map(|&(i, j)| (c[i] - t[j]).powi(2)).sum();
        let band = (0.1 * n as f64).ceil() as usize - 1;
        let full = dtw_cost_full(&c, &t, band);
        assert!(
            (cost - full).abs() < 1e-9 * full.max(1.0),
            "{cost} vs {full}"
        );
        let e: f64 = path.iter().map(|&(i, j)| (c[i] - t[j]).abs()).sum::<f64>()
            / path.iter().map(|&(_, j)| t[j].abs()).sum::<f64>();
        assert!((r.magnitude - (0.5 - e) / 0.5).abs() < 1e-12);
        // Warping can only lower the squared error of the unwarped pair.
        let diag: f64 = c.iter().zip(&t).map(|(a, b)| (a - b).powi(2)).sum();
        assert!(cost <= diag + 1e-12);
    }

    #[test]
    fn curves_that_cannot_be_rated_say_so_and_grades_follow_the_standard() {
        assert!(rate(&[0.0; 20], &[1.0; 20], H).is_none());
        assert!(rate(&[1.0; 5], &[1.0; 5], H).is_none());
        assert!(rate(&[1.0; 20], &[1.0; 19], H).is_none());
        assert_eq!(grade(0.95), "excellent");
        assert_eq!(grade(0.94), "good");
        assert_eq!(grade(0.81), "good");
        assert_eq!(grade(0.8), "fair");
        assert_eq!(grade(0.58), "poor");
    }
}

//! An independent check of [`rttf_core::summary::summarize`] and
//! [`rttf_core::summary::summarize_signed`] with `ImpactSpeed::LargestDeltaV`: every field of the
//! summary is compared with a deliberately naive reference written here
//! (plain `f64`, one loop over the samples, the direct recurrence for the
//! sled displacement `s`, plain bisection for times inside a segment).
//!
//! The records are built to stress the production code's block screening
//! (blocks of 32 samples screened branch-free, `s` held as `h q + r`, the
//! vehicle displacement evaluated only where it may be a maximum): random
//! crash pulses with noise, rebounds, record lengths that end a block
//! anywhere, impact speeds below, above and exactly at the largest velocity
//! change; and fixed records whose events land at the blocks' edges.

use std::cell::Cell;
use std::f64::consts::PI;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use rttf_core::summary::{OLC_FREE_TRAVEL_M, OLC_RESTRAINED_TRAVEL_M, PulseSummary, summarize};
use rttf_core::units::G0;

// ---------------------------------------------------------------------------
// Tolerances.
// ---------------------------------------------------------------------------

/// dv-like quantities (m/s, and the OLC in m/s^2) agree within
/// `DV_TOL (1 + |value|)`. The production code and the reference add the same
/// trapezoid terms, but the interior dv peak and the values inside a segment
/// are evaluated by differently arranged (equivalent) formulas, so they may
/// differ by rounding: at most about `n eps |dv|`, under 1e-12 relative for
/// 3000 samples. 1e-9 leaves a wide margin, yet a real slip (a sample taken
/// twice or skipped, a wrong segment) moves dv by `|d| h`, typically 1e-4
/// m/s or more for these pulses, and shows in the times below in any case.
const DV_TOL: f64 = 1e-9;

/// Displacements (`s`, `x`, the dynamic crush `c`) agree within
/// `S_TOL (1 + |value|)` m. The production code holds `s` as `h q + r`
/// (three running sums), the reference uses the direct recurrence
/// `s += h dv + h^2 (2 d_a + d_b) / 6`: they differ by a few ulp per sample,
/// under 1e-12 relative; a one-sample error in `s` is `dv h`, typically
/// 1e-5 m or more here.
const S_TOL: f64 = 1e-9;

/// Times agree within `T_TOL` s, plus (where a root is solved inside a
/// segment) a few ulp of `h` for the solvers' resolution (the production
/// solver stops within `4 eps h` of a sign change, the reference bisects to
/// the ulp) and the root's conditioning (see [`ROUNDING`]). An index error
/// moves a time by `h >= 1e-5` s, 1e4 times `T_TOL`.
const T_TOL: f64 = 1e-9;

/// The relative rounding the production code and the reference may differ
/// by in a function whose root gives a time (dv - v0, s - 65 mm, the OLC's
/// g): about `n eps` (3000 samples, 7e-13), taken as 1e-12. Used only to
/// bound how far that rounding can move a root: `2 delta / |f'|` where the
/// root is simple, `2 sqrt(delta / |f''|)` where it is nearly a double root
/// (dv just touching v0 at its maximum, the case of v0 = the largest dv).
const ROUNDING: f64 = 1e-12;

fn tol_dv(v: f64) -> f64 {
    DV_TOL * (1.0 + v.abs())
}

fn tol_s(v: f64) -> f64 {
    S_TOL * (1.0 + v.abs())
}

/// How far a rounding of `delta` in `f` can move a root of `f` with slope
/// `slope` and curvature `curv` there (a concave or a convex parabola; the
/// smaller of the two bounds holds).
fn conditioning(delta: f64, slope: f64, curv: f64) -> f64 {
    let simple = 2.0 * delta / slope.abs();
    let double = 2.0 * (delta / curv.abs()).sqrt();
    simple.min(double)
}

/// Time tolerance of a root solved inside a segment of length `h`.
fn tol_solved(h: f64, cond: f64) -> f64 {
    T_TOL + 8.0 * f64::EPSILON * h + cond
}

// ---------------------------------------------------------------------------
// The reference.
// ---------------------------------------------------------------------------

/// Bisection of a "reaching" test: `f(lo) < 0` is assumed and the first
/// point where `f >= 0` is approached from above; 200 halvings (the bracket
/// is at the ulp long before), the upper end returned. If rounding makes
/// `f(hi)` slightly negative, the result is `hi`, which is where the
/// sample-level test said the crossing is.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Deceleration samples and their velocity change and sled displacement at
/// each sample, by the direct recurrences of the first-order hold.
struct Reference {
    h: f64,
    d: Vec<f64>,
    dv: Vec<f64>,
    s: Vec<f64>,
}

impl Reference {
    fn new(d: &[f64], h: f64) -> Self {
        let n = d.len();
        let mut dv = vec![0.0; n];
        let mut s = vec![0.0; n];
        for k in 1..n {
            dv[k] = dv[k - 1] + h / 2.0 * (d[k - 1] + d[k]);
            s[k] = s[k - 1] + h * dv[k - 1] + h * h / 6.0 * (2.0 * d[k - 1] + d[k]);
        }
        Self {
            h,
            d: d.to_vec(),
            dv,
            s,
        }
    }

    fn n(&self) -> usize {
        self.d.len()
    }

    fn time(&self, k: usize) -> f64 {
        k as f64 * self.h
    }

    /// `d'` on segment `k` (from sample `k` to `k + 1`).
    fn d_slope(&self, k: usize) -> f64 {
        (self.d[k + 1] - self.d[k]) / self.h
    }

    fn seg_d(&self, k: usize, tau: f64) -> f64 {
        self.d[k] + self.d_slope(k) * tau
    }

    fn seg_dv(&self, k: usize, tau: f64) -> f64 {
        self.dv[k] + self.d[k] * tau + (self.d[k + 1] - self.d[k]) * tau * tau / (2.0 * self.h)
    }

    fn seg_s(&self, k: usize, tau: f64) -> f64 {
        self.s[k]
            + self.dv[k] * tau
            + self.d[k] * tau * tau / 2.0
            + (self.d[k + 1] - self.d[k]) * tau * tau * tau / (6.0 * self.h)
    }

    /// The segment holding time `t` and the offset into it (`None` for a
    /// single sample, which has no segment).
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // t >= 0, small
    fn locate(&self, t: f64) -> Option<(usize, f64)> {
        let n = self.n();
        if n < 2 {
            return None;
        }
        let k = ((t / self.h).floor().max(0.0) as usize).min(n - 2);
        Some((k, t - self.time(k)))
    }

    fn dv_at(&self, t: f64) -> f64 {
        self.locate(t).map_or(0.0, |(k, tau)| self.seg_dv(k, tau))
    }

    fn s_at(&self, t: f64) -> f64 {
        self.locate(t).map_or(0.0, |(k, tau)| self.seg_s(k, tau))
    }

    fn d_at(&self, t: f64) -> f64 {
        self.locate(t)
            .map_or(self.d[0], |(k, tau)| self.seg_d(k, tau))
    }

    /// dv's maximum inside segment `k` where d falls from > 0 to < 0: offset
    /// `tau = h d_a / (d_a - d_b)`, value `dv_a + d_a tau / 2`.
    fn interior_peak(&self, k: usize) -> Option<(f64, f64)> {
        let (da, db) = (self.d[k], self.d[k + 1]);
        (da > 0.0 && db < 0.0).then(|| {
            let tau = self.h * da / (da - db);
            (tau, self.dv[k] + da * tau / 2.0)
        })
    }
}

/// Where the impact speed comes from.
#[derive(Clone, Copy, Debug)]
enum V0Rule {
    None,
    Given(f64),
    FromMax,
}

/// The first rest (dv reaches v0).
#[derive(Debug)]
struct RefRest {
    tm: f64,
    tol_tm: f64,
    /// Dynamic crush `c = x(tm) = v0 tm - s(tm)`.
    c: f64,
    /// v0 is reached only within rounding (dv just touches it): the
    /// production code may fairly miss it.
    marginal: bool,
}

/// A time where the vehicle displacement `x` may be largest.
#[derive(Debug)]
struct RefCandidate {
    t: f64,
    x: f64,
    tol_t: f64,
}

#[derive(Debug)]
struct RefOlc {
    t1: f64,
    tol_t1: f64,
    t2: f64,
    tol_t2: f64,
    dv2: f64,
    tol_dv2: f64,
    olc: f64,
    tol_olc: f64,
}

#[derive(Debug)]
struct RefSummary {
    peak: f64,
    t_peak: f64,
    max_dv: f64,
    t_max_dv: f64,
    /// Conditioning of `t_max_dv` as the time where dv reaches `max_dv`.
    cond_t_max_dv: f64,
    max_dv_interior: bool,
    final_dv: f64,
    final_s: f64,
    v0: Option<f64>,
    rest: Option<RefRest>,
    x_candidates: Vec<RefCandidate>,
    olc: Option<RefOlc>,
}

impl Reference {
    fn summary(&self, rule: V0Rule) -> RefSummary {
        let n = self.n();
        let h = self.h;

        // Peak: the largest sample, first occurrence.
        let (mut peak, mut k_peak) = (self.d[0], 0);
        for (k, &d) in self.d.iter().enumerate() {
            if d > peak {
                (peak, k_peak) = (d, k);
            }
        }

        // Largest dv, over samples and interior maxima, first occurrence
        // (0 at time zero if it never rises).
        let (mut max_dv, mut t_max_dv, mut s_at_max) = (0.0, 0.0, 0.0);
        let mut max_loc: Option<(usize, f64)> = None;
        let mut max_dv_interior = false;
        for k in 0..n.saturating_sub(1) {
            if let Some((tau, cand)) = self.interior_peak(k)
                && cand > max_dv
            {
                (max_dv, t_max_dv, s_at_max) = (cand, self.time(k) + tau, self.seg_s(k, tau));
                max_loc = Some((k, tau));
                max_dv_interior = true;
            }
            if self.dv[k + 1] > max_dv {
                (max_dv, t_max_dv, s_at_max) = (self.dv[k + 1], self.time(k + 1), self.s[k + 1]);
                max_loc = Some((k, h));
                max_dv_interior = false;
            }
        }
        let cond_t_max_dv = max_loc.map_or(0.0, |(k, tau)| {
            conditioning(
                ROUNDING * (1.0 + max_dv.abs()),
                self.seg_d(k, tau),
                self.d_slope(k),
            )
        });

        let t_end = self.time(n - 1);
        let (v0, rest, x_candidates) = match rule {
            V0Rule::Given(v0) => {
                let (rest, crossings) = self.crossings(v0);
                (Some(v0), rest, crossings)
            }
            V0Rule::FromMax if max_dv > 0.0 => {
                let v0 = max_dv;
                let c = v0 * t_max_dv - s_at_max;
                let rest = RefRest {
                    tm: t_max_dv,
                    tol_tm: T_TOL,
                    c,
                    marginal: false,
                };
                let at_max = RefCandidate {
                    t: t_max_dv,
                    x: c,
                    tol_t: T_TOL,
                };
                (Some(v0), Some(rest), vec![at_max])
            }
            V0Rule::None | V0Rule::FromMax => (None, None, Vec::new()),
        };
        let x_candidates = match v0 {
            None => Vec::new(),
            Some(v0) => {
                let mut all = vec![RefCandidate {
                    t: 0.0,
                    x: 0.0,
                    tol_t: T_TOL,
                }];
                all.extend(x_candidates);
                all.push(RefCandidate {
                    t: t_end,
                    x: v0 * t_end - self.s[n - 1],
                    tol_t: T_TOL,
                });
                all
            }
        };

        RefSummary {
            peak,
            t_peak: self.time(k_peak),
            max_dv,
            t_max_dv,
            cond_t_max_dv,
            max_dv_interior,
            final_dv: self.dv[n - 1],
            final_s: self.s[n - 1],
            v0,
            rest,
            x_candidates,
            olc: self.olc(),
        }
    }

    /// Every segment where dv rises to v0 (from below at its start, by its
    /// end or at its interior peak): the first is the rest, each one a
    /// maximum of `x = v0 t - s`.
    fn crossings(&self, v0: f64) -> (Option<RefRest>, Vec<RefCandidate>) {
        let h = self.h;
        let delta = ROUNDING * (1.0 + v0.abs());
        let mut rest = None;
        let mut candidates = Vec::new();
        for k in 0..self.n().saturating_sub(1) {
            if self.dv[k] >= v0 {
                continue;
            }
            let peak = self.interior_peak(k);
            let reaches = self.dv[k + 1] >= v0 || peak.is_some_and(|(_, cand)| cand >= v0);
            if !reaches {
                continue;
            }
            // dv rises up to an interior peak, so the crossing is before it.
            let hi = peak.map_or(h, |(tau, _)| tau);
            let tau = bisect(|tau| self.seg_dv(k, tau) - v0, 0.0, hi);
            let t = self.time(k) + tau;
            let x = v0 * t - self.seg_s(k, tau);
            let cond = conditioning(delta, self.seg_d(k, tau), self.d_slope(k));
            let tol_t = tol_solved(h, cond);
            let seg_max = peak.map_or(self.dv[k + 1], |(_, cand)| cand.max(self.dv[k + 1]));
            if rest.is_none() {
                rest = Some(RefRest {
                    tm: t,
                    tol_tm: tol_t,
                    c: x,
                    marginal: seg_max - v0 <= delta,
                });
            }
            candidates.push(RefCandidate { t, x, tol_t });
        }
        (rest, candidates)
    }

    /// OLC (module docs of `rttf_core::summary`): `t1` where s first reaches
    /// 65 mm (first sample at or past it, then bisection in its segment),
    /// `t2` the first root after `t1` of `g(t) = s - dv (t - t1) / 2 - 0.3`
    /// (first sample where `g >= 0`, then bisection).
    fn olc(&self) -> Option<RefOlc> {
        let h = self.h;
        let total = OLC_FREE_TRAVEL_M + OLC_RESTRAINED_TRAVEL_M;
        let mut found_t1: Option<(f64, f64)> = None; // (t1, its conditioning)
        for k in 0..self.n().saturating_sub(1) {
            let mut lo = 0.0;
            let (t1, cond_t1) = if let Some(t1) = found_t1 {
                t1
            } else {
                if self.s[k + 1] < OLC_FREE_TRAVEL_M {
                    continue;
                }
                let tau = bisect(|tau| self.seg_s(k, tau) - OLC_FREE_TRAVEL_M, 0.0, h);
                lo = tau;
                let cond = 8.0 * f64::EPSILON * h
                    + conditioning(
                        ROUNDING * (1.0 + OLC_FREE_TRAVEL_M),
                        self.seg_dv(k, tau),
                        self.seg_d(k, tau),
                    );
                *found_t1.insert((self.time(k) + tau, cond))
            };
            let t_a = self.time(k);
            let g_end = self.s[k + 1] - self.dv[k + 1] * (self.time(k + 1) - t1) / 2.0 - total;
            if g_end < 0.0 {
                continue;
            }
            let g = |tau: f64| {
                self.seg_s(k, tau) - self.seg_dv(k, tau) * (t_a + tau - t1) / 2.0 - total
            };
            let tau = bisect(g, lo, h);
            let t2 = t_a + tau;
            let dv2 = self.seg_dv(k, tau);
            let s2 = self.seg_s(k, tau);
            let d2 = self.seg_d(k, tau);
            let w = t2 - t1;
            // g's rounding, including that of t1 (g depends on t1 through
            // dv (t - t1) / 2).
            let delta_g = ROUNDING * (1.0 + s2.abs() + dv2.abs() * w / 2.0 + total)
                + dv2.abs() / 2.0 * cond_t1;
            let slope_g = dv2 / 2.0 - d2 * w / 2.0;
            let curv_g = -self.d_slope(k) * w / 2.0;
            let tol_t1 = T_TOL + cond_t1;
            let tol_t2 = tol_solved(h, conditioning(delta_g, slope_g, curv_g));
            let olc = dv2 / w;
            // dv(t2) moves by d(t2) times an error in t2.
            let tol_dv2 = tol_dv(dv2) + d2.abs() * tol_t2;
            let tol_olc = tol_dv(olc) + (tol_dv2 + olc.abs() * (tol_t1 + tol_t2)) / w;
            return Some(RefOlc {
                t1,
                tol_t1,
                t2,
                tol_t2,
                dv2,
                tol_dv2,
                olc,
                tol_olc,
            });
        }
        None
    }
}

// ---------------------------------------------------------------------------
// The comparison.
// ---------------------------------------------------------------------------

fn close(what: &str, got: f64, want: f64, tol: f64) -> Result<(), String> {
    if (got - want).abs() <= tol {
        Ok(())
    } else {
        Err(format!(
            "{what}: got {got:e}, reference {want:e} (difference {:e}, tolerance {tol:e})",
            got - want
        ))
    }
}

fn check_rest(r: &Reference, want: &RefSummary, got: &PulseSummary) -> Result<(), String> {
    let none = got.t_dynamic_crush_s.is_none()
        && got.dynamic_crush_m.is_none()
        && got.t_centroid_s.is_none()
        && got.centroid_ratio.is_none();
    let Some(v0) = want.v0 else {
        return if none {
            Ok(())
        } else {
            Err("rest found without an impact speed".into())
        };
    };
    let rest = match (&want.rest, got.t_dynamic_crush_s) {
        (None, None) => {
            return if none {
                Ok(())
            } else {
                Err("rest fields without tm".into())
            };
        }
        (Some(rest), None) => {
            // Only where v0 is barely reached and the production code's own
            // largest dv is below it (so by its own reckoning dv never
            // reaches v0).
            return if rest.marginal && got.max_delta_v_mps < v0 && none {
                Ok(())
            } else {
                Err(format!(
                    "tm: production none, reference {:e} (v0 {v0:e}, production max dv {:e})",
                    rest.tm, got.max_delta_v_mps
                ))
            };
        }
        (None, Some(tm)) => {
            // Only where v0 is within rounding above the reference's
            // largest dv, and then at the time of that maximum.
            if want.max_dv >= v0 - ROUNDING * (1.0 + v0) && got.max_delta_v_mps >= v0 {
                return close(
                    "tm (v0 at the largest dv)",
                    tm,
                    want.t_max_dv,
                    tol_solved(r.h, want.cond_t_max_dv),
                );
            }
            return Err(format!("tm: production {tm:e}, reference none (v0 {v0:e})"));
        }
        (Some(rest), Some(_)) => rest,
    };
    let tm = got.t_dynamic_crush_s.unwrap_or(f64::NAN);
    let c = got.dynamic_crush_m.unwrap_or(f64::NAN);
    let tc = got.t_centroid_s.unwrap_or(f64::NAN);
    let ratio = got.centroid_ratio.unwrap_or(f64::NAN);
    close("tm", tm, rest.tm, rest.tol_tm)?;
    // dv is v0 at the production's tm (to its dv tolerance, plus |d| times the
    // solver's resolution).
    close(
        "dv(tm) - v0",
        r.dv_at(tm),
        v0,
        tol_dv(v0) + r.d_at(tm).abs() * 8.0 * f64::EPSILON * r.h,
    )?;
    // x is stationary at tm, so c hardly depends on tm's own error.
    close("c", c, rest.c, tol_s(rest.c))?;
    close("c = x(tm)", c, v0 * tm - r.s_at(tm), tol_s(c))?;
    // tc = c / v0: c's tolerance over v0.
    close("tc", tc, rest.c / v0, tol_s(rest.c) / v0 + T_TOL)?;
    // tc / tm: the relative errors of tc and tm add.
    let want_ratio = rest.c / v0 / rest.tm;
    let tol_ratio = (tol_s(rest.c) / v0 + T_TOL + want_ratio.abs() * rest.tol_tm) / rest.tm;
    close("tc / tm", ratio, want_ratio, tol_ratio)
}

fn check_max_x(r: &Reference, want: &RefSummary, got: &PulseSummary) -> Result<(), String> {
    let (x, tx) = match (
        want.v0,
        got.max_vehicle_displacement_m,
        got.t_max_vehicle_displacement_s,
    ) {
        (None, None, None) => return Ok(()),
        (Some(_), Some(x), Some(tx)) => (x, tx),
        other => return Err(format!("max x presence: {other:?}")),
    };
    let v0 = want.v0.unwrap_or(f64::NAN);
    let xm = want
        .x_candidates
        .iter()
        .map(|c| c.x)
        .fold(f64::NEG_INFINITY, f64::max);
    close("max x", x, xm, tol_s(xm))?;
    close("x at its max time", x, v0 * tx - r.s_at(tx), tol_s(x))?;
    // Its time is that of the reference's maximum, or of a candidate tied
    // with it within rounding (x stays at its maximum when dv stays at v0).
    let near = 2.0 * tol_s(xm);
    if want
        .x_candidates
        .iter()
        .any(|c| c.x >= xm - near && (tx - c.t).abs() <= c.tol_t)
    {
        Ok(())
    } else {
        Err(format!(
            "time of max x {tx:e} (x {x:e}) is at none of the reference's maxima {:?}",
            want.x_candidates
        ))
    }
}

fn check_olc(r: &Reference, want: &RefSummary, got: &PulseSummary) -> Result<(), String> {
    match (&want.olc, &got.olc) {
        (None, None) => Ok(()),
        (Some(w), Some(g)) => {
            close("OLC t1", g.t1_s, w.t1, w.tol_t1)?;
            close("OLC t2", g.t2_s, w.t2, w.tol_t2)?;
            close("OLC dv(t2)", g.delta_v_t2_mps, w.dv2, w.tol_dv2)?;
            close(
                "OLC dv at its own t2",
                g.delta_v_t2_mps,
                r.dv_at(g.t2_s),
                tol_dv(w.dv2) + r.d_at(g.t2_s).abs() * 8.0 * f64::EPSILON * r.h,
            )?;
            close("OLC", g.olc_mps2, w.olc, w.tol_olc)
        }
        (w, g) => Err(format!("OLC: production {g:?}, reference {w:?}")),
    }
}

fn check(r: &Reference, want: &RefSummary, got: &PulseSummary) -> Result<(), String> {
    let n = r.n();
    if got.samples != n || got.period_s.to_bits() != r.h.to_bits() {
        return Err(format!("samples/period {} {}", got.samples, got.period_s));
    }
    if got.duration_s.to_bits() != r.time(n - 1).to_bits() {
        return Err(format!("duration {:e}", got.duration_s));
    }
    // The same f64 samples: the largest and its first index exactly.
    if got.peak_decel_mps2.to_bits() != want.peak.to_bits()
        || got.t_peak_decel_s.to_bits() != want.t_peak.to_bits()
    {
        return Err(format!(
            "peak: production {:e} at {:e} s, reference {:e} at {:e} s",
            got.peak_decel_mps2, got.t_peak_decel_s, want.peak, want.t_peak
        ));
    }
    close(
        "max dv",
        got.max_delta_v_mps,
        want.max_dv,
        tol_dv(want.max_dv),
    )?;
    close("time of max dv", got.t_max_delta_v_s, want.t_max_dv, T_TOL)?;
    close(
        "final dv",
        got.final_delta_v_mps,
        want.final_dv,
        tol_dv(want.final_dv),
    )?;
    close(
        "final travel",
        got.final_travel_m,
        want.final_s,
        tol_s(want.final_s),
    )?;
    match (want.v0, got.impact_speed_mps) {
        (None, None) => {}
        (Some(w), Some(g)) => close("v0", g, w, tol_dv(w))?,
        other => return Err(format!("impact speed: (reference, production) {other:?}")),
    }
    check_rest(r, want, got)?;
    check_max_x(r, want, got)?;
    check_olc(r, want, got)
}

/// What a record exercised (for the coverage counts), one flag for each of
/// [`FEATURES`].
type Outcome = [bool; 5];

const FEATURES: [&str; 5] = [
    "rest (dv reaches v0)",
    "several rests",
    "OLC",
    "dv's maximum between samples",
    "v0 from the largest dv",
];

/// Summarises `samples` with `v0` and with v0 from the largest dv, and checks
/// both against the reference.
fn check_record<S: Copy + Into<f64>>(
    samples: &[S],
    h: f64,
    v0: Option<f64>,
) -> Result<Outcome, String> {
    let d: Vec<f64> = samples.iter().map(|&x| x.into()).collect();
    let r = Reference::new(&d, h);
    let context = |e: String| format!("{e}\n  h = {h:e}, v0 = {v0:?}, n = {}", d.len());

    let want = r.summary(v0.map_or(V0Rule::None, V0Rule::Given));
    let got = summarize(samples, h, v0).map_err(|e| format!("summarize: {e}"))?;
    check(&r, &want, &got).map_err(|e| context(format!("summarize: {e}")))?;

    let want_max = r.summary(V0Rule::FromMax);
    let got_max = from_max(samples, h).map_err(|e| e.to_string())?;
    check(&r, &want_max, &got_max)
        .map_err(|e| context(format!("summarize_signed, LargestDeltaV: {e}")))?;

    Ok([
        want.rest.is_some(),
        want.x_candidates.len() > 3,
        want.olc.is_some(),
        want.max_dv_interior,
        want_max.v0.is_some(),
    ])
}

/// The summary with `v0` taken as the largest velocity change, in its pass.
fn from_max<S: Copy + Into<f64>>(
    samples: &[S],
    h: f64,
) -> Result<PulseSummary, rttf_core::summary::SummaryError> {
    rttf_core::summary::summarize_signed(
        samples,
        rttf_core::SignConvention::DecelerationPositive,
        h,
        rttf_core::summary::ImpactSpeed::LargestDeltaV,
    )
}

/// Disagreements on fixed records, all reported at the end of a test.
#[derive(Default)]
struct Failures(Vec<String>);

impl Failures {
    fn check<S: Copy + Into<f64>>(&mut self, what: &str, samples: &[S], h: f64, v0: Option<f64>) {
        if let Err(e) = check_record(samples, h, v0) {
            self.0.push(format!("{what}: {e}"));
        }
    }

    fn assert_none(self) {
        assert!(
            self.0.is_empty(),
            "{} disagreements:\n{}",
            self.0.len(),
            self.0.join("\n")
        );
    }
}

// ---------------------------------------------------------------------------
// Random records.
// ---------------------------------------------------------------------------

/// A random crash-like record.
#[derive(Clone, Debug)]
struct Case {
    n: usize,
    h: f64,
    square: bool,
    amplitude_g: f64,
    duration_s: f64,
    delay_s: f64,
    noise_g: f64,
    /// Depth (g) and duration (s) of a negative half-sine after the pulse,
    /// and whether a positive one of the same size follows it (so that dv
    /// may reach v0 again).
    rebound: Option<(f64, f64, bool)>,
    seed: u64,
    /// 0: no v0; 1: below the largest dv; 2: above it; 3: exactly it; 4:
    /// just below it (relative 1e-2 to 1e-6); 5: exactly dv at a sample
    /// (`v0_fraction` of the way through the record).
    v0_mode: u8,
    v0_fraction: f64,
    as_f32: bool,
}

fn case() -> impl Strategy<Value = Case> {
    (
        (2usize..=3000, -5.0f64..=-3.0, any::<bool>()),
        (5.0f64..30.0, 0.030f64..0.150, 0.0f64..0.020),
        (
            prop_oneof![1 => Just(0.0), 3 => 0.0f64..1.0],
            proptest::option::of((0.5f64..8.0, 0.010f64..0.100, any::<bool>())),
            any::<u64>(),
        ),
        (0u8..6, 0.0f64..1.0, proptest::bool::weighted(0.2)),
    )
        .prop_map(
            |(
                (n, log10_h, square),
                (amplitude_g, duration_s, delay_s),
                (noise_g, rebound, seed),
                (v0_mode, v0_fraction, as_f32),
            )| Case {
                n,
                h: 10f64.powf(log10_h),
                square,
                amplitude_g,
                duration_s,
                delay_s,
                noise_g,
                rebound,
                seed,
                v0_mode,
                v0_fraction,
                as_f32,
            },
        )
}

/// splitmix64, for the noise.
fn next_u64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Roughly standard normal: the sum of four uniforms, centred and scaled.
fn gaussish(state: &mut u64) -> f64 {
    let u = |state: &mut u64| (next_u64(state) >> 11) as f64 / (1u64 << 53) as f64;
    let sum = u(state) + u(state) + u(state) + u(state);
    (sum - 2.0) * 3.0f64.sqrt()
}

fn samples_of(c: &Case) -> Vec<f64> {
    let mut rng = c.seed;
    (0..c.n)
        .map(|k| {
            let t = k as f64 * c.h - c.delay_s;
            let mut d = 0.0;
            if (0.0..c.duration_s).contains(&t) {
                let shape = if c.square {
                    1.0
                } else {
                    (PI * t / c.duration_s).sin()
                };
                d = c.amplitude_g * G0 * shape;
            } else if let Some((depth_g, length_s, echo)) = c.rebound {
                let u = t - c.duration_s;
                if (0.0..length_s).contains(&u) || (echo && (0.0..2.0 * length_s).contains(&u)) {
                    d = -depth_g * G0 * (PI * u / length_s).sin();
                }
            }
            d + c.noise_g * G0 * gaussish(&mut rng)
        })
        .collect()
}

fn run_case(c: &Case) -> Result<Outcome, String> {
    let d = samples_of(c);
    let d32: Vec<f32> = d.iter().map(|&x| x as f32).collect();
    // The reference sees what the production code sees.
    let d_used: Vec<f64> = if c.as_f32 {
        d32.iter().map(|&x| f64::from(x)).collect()
    } else {
        d
    };
    let r = Reference::new(&d_used, c.h);
    let max_dv = r.summary(V0Rule::None).max_dv;
    let v0 = match c.v0_mode {
        0 => None,
        _ if max_dv <= 0.0 => Some(1.0),
        1 => Some(max_dv * (0.05 + 0.949 * c.v0_fraction)),
        2 => Some(max_dv * (1.001 + c.v0_fraction)),
        3 => Some(max_dv),
        5 => {
            // The sample's dv if positive, else the largest.
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // in 0..n
            let k = ((c.v0_fraction * c.n as f64) as usize).min(c.n - 1);
            Some(if r.dv[k] > 0.0 { r.dv[k] } else { max_dv })
        }
        _ => Some(max_dv * (1.0 - 10f64.powf(-2.0 - 4.0 * c.v0_fraction))),
    };
    if c.as_f32 {
        check_record(&d32, c.h, v0)
    } else {
        check_record(&d_used, c.h, v0)
    }
}

#[test]
fn random_records_match_the_reference() {
    // More with SUMMARY_REFERENCE_CASES=n (for a deeper search in release).
    let cases = std::env::var("SUMMARY_REFERENCE_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1024);
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let counts: [Cell<u32>; 5] = Default::default();
    let result = runner.run(&case(), |c| {
        let o = run_case(&c).map_err(TestCaseError::fail)?;
        for (count, hit) in counts.iter().zip(o) {
            count.set(count.get() + u32::from(hit));
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    // The records must exercise what is checked: each feature in a fair
    // share of the cases (fractions well below those observed).

    let minimum = [0.3, 0.03, 0.2, 0.25, 0.8];
    for ((count, name), min) in counts.iter().zip(FEATURES).zip(minimum) {
        let share = f64::from(count.get()) / f64::from(cases);
        assert!(share >= min, "{name}: only {share} of the cases");
    }
}

// ---------------------------------------------------------------------------
// Fixed records.
// ---------------------------------------------------------------------------

/// The impact speeds to try on a record: none, below, at and above the
/// largest dv, and dv at a few samples (so that dv reaches v0 exactly at a
/// sample).
fn speeds(d: &[f64], h: f64, at: &[usize]) -> Vec<Option<f64>> {
    let r = Reference::new(d, h);
    let max = r.summary(V0Rule::None).max_dv;
    let mut v = vec![None, Some(1.0)];
    if max > 0.0 {
        v.extend([Some(0.5 * max), Some(max), Some(1.5 * max)]);
    }
    for &k in at {
        if k < d.len() && r.dv[k] > 0.0 {
            v.push(Some(r.dv[k]));
        }
    }
    v
}

#[test]
fn dv_maximum_strictly_between_two_samples() {
    let mut failures = Failures::default();
    let h = 1.0e-3;
    let d = [1.0, -1.0];
    // By hand: d falls through zero at h/2, dv = (1 m/s^2)(h/2)/2 there.
    let s = summarize(&d, h, None).unwrap();
    assert!((s.max_delta_v_mps - 2.5e-4).abs() <= 1e-18);
    assert!((s.t_max_delta_v_s - 5.0e-4).abs() <= 1e-18);
    assert_eq!(s.final_delta_v_mps, 0.0);
    for v0 in [None, Some(1.0e-4), Some(2.4e-4), Some(2.5e-4), Some(3.0e-4)] {
        failures.check("d = +1, -1", &d, h, v0);
    }
    // The same crossing, after a flat start, at every place in a block.
    for lead in 0..70 {
        let mut d = vec![0.0; lead];
        d.extend([1.0, -1.0, 0.0]);
        for v0 in speeds(&d, h, &[]) {
            failures.check(&format!("d = +1, -1 after {lead} zeros"), &d, h, v0);
        }
    }
    failures.assert_none();
}

/// Shapes whose event is at sample `k`.
fn edge_shapes(k: usize, n: usize) -> Vec<(&'static str, Vec<f64>)> {
    let f = |rule: &dyn Fn(usize) -> f64| (0..n).map(rule).collect::<Vec<f64>>();
    vec![
        // A unique peak at k, then a fall through zero: dv's maximum
        // inside segment (k, k + 1).
        (
            "ramp to k then negative",
            f(&|i| if i <= k { 10.0 * (i + 1) as f64 } else { -50.0 }),
        ),
        // A spike at k: the peak at k, dv's maximum at k + 1 and held
        // (first occurrence).
        ("spike at k", f(&|i| if i == k { 1000.0 } else { 0.0 })),
        // A doublet: dv's maximum at the middle of segment (k, k + 1).
        (
            "doublet at k",
            f(&|i| match i.checked_sub(k) {
                Some(0) => 1000.0,
                Some(1) => -1000.0,
                _ => 0.0,
            }),
        ),
        // A flat top from k: the first of two equal peaks.
        (
            "flat top at k",
            f(&|i| if i == k || i == k + 1 { 1000.0 } else { 0.0 }),
        ),
        // A step down to zero at k: dv reaches its maximum at sample k with
        // zero slope and holds it.
        ("step to rest at k", f(&|i| if i < k { 200.0 } else { 0.0 })),
        // A step down into rebound at k: dv's maximum inside (k - 1, k).
        (
            "step to rebound at k",
            f(&|i| if i < k { 200.0 } else { -100.0 }),
        ),
    ]
}

#[test]
fn events_at_the_screening_blocks_edges() {
    let mut failures = Failures::default();
    // Block j holds samples 32 j + 1 ..= 32 (j + 1): 32 ends the first, 33
    // begins the second, 64 ends it.
    let h = 1.0e-4;
    for k in [1, 2, 31, 32, 33, 34, 63, 64, 65, 66, 96, 97] {
        for n in [k + 1, k + 2, k + 3, 2 * k + 5, 130] {
            for (name, d) in edge_shapes(k, n) {
                for v0 in speeds(&d, h, &[k - 1, k, k + 1]) {
                    failures.check(&format!("{name}, k = {k}, n = {n}"), &d, h, v0);
                }
                let f32s: Vec<f32> = d.iter().map(|&x| x as f32).collect();
                failures.check(&format!("{name} (f32), k = {k}, n = {n}"), &f32s, h, None);
            }
        }
    }
    failures.assert_none();
}

#[test]
fn olc_times_at_the_screening_blocks_edges() {
    let mut failures = Failures::default();
    // A constant deceleration A from time zero is integrated exactly by the
    // hold: s = A t^2 / 2, t1 = sqrt(0.13 / A), t2 = 0.6 / sqrt(0.13 A),
    // OLC = (60/47) A. Choose A to put t1 or t2 near sample k. (t1 exactly
    // at sample 65 puts t2 = (60/13) t1 exactly at sample 300, where g
    // changes sign within rounding: the summary at commit 2d318d5 loses the
    // OLC there.)
    let h = 2.0e-3;
    let n = 400;
    for k in [31usize, 32, 33, 34, 63, 64, 65, 66] {
        for offset in [-0.5, -1e-6, 0.0, 1e-6, 0.5] {
            let t = (k as f64 + offset) * h;
            for (which, a) in [("t1", 0.13 / (t * t)), ("t2", 0.36 / (0.13 * t * t))] {
                let d = vec![a; n];
                let what = format!("OLC {which} at sample {k} {offset:+}");
                // The reference itself against the closed form.
                let o = Reference::new(&d, h)
                    .summary(V0Rule::None)
                    .olc
                    .unwrap_or_else(|| panic!("{what}: no reference OLC"));
                let (t1, t2) = ((0.13 / a).sqrt(), 0.6 / (0.13 * a).sqrt());
                assert!((o.t1 - t1).abs() <= T_TOL, "{what}: t1 {} vs {t1}", o.t1);
                assert!((o.t2 - t2).abs() <= T_TOL, "{what}: t2 {} vs {t2}", o.t2);
                assert!((o.olc - 60.0 / 47.0 * a).abs() <= tol_dv(a), "{what}: OLC");
                for v0 in speeds(&d, h, &[k - 1, k, k + 1, 2 * k]) {
                    failures.check(&what, &d, h, v0);
                }
            }
        }
    }
    failures.assert_none();
}

#[test]
fn rest_exactly_at_a_sample() {
    let mut failures = Failures::default();
    // A noisy halfsine, 20 g over 80 ms.
    let case = Case {
        n: 1200,
        h: 1.0e-4,
        square: false,
        amplitude_g: 20.0,
        duration_s: 0.08,
        delay_s: 0.002,
        noise_g: 0.5,
        rebound: Some((3.0, 0.03, false)),
        seed: 7,
        v0_mode: 0,
        v0_fraction: 0.0,
        as_f32: false,
    };
    let d = samples_of(&case);
    let r = Reference::new(&d, case.h);
    // v0 = dv at each sample where dv first gets that high: dv reaches v0
    // exactly at that sample.
    let mut running = 0.0;
    for k in 1..d.len() {
        if r.dv[k] > running {
            running = r.dv[k];
            failures.check(&format!("v0 = dv[{k}]"), &d, case.h, Some(r.dv[k]));
        }
    }
    // The record cut while dv still rises: its largest dv is at the last
    // sample, and v0 = that largest dv is reached exactly there.
    for n in 2..400 {
        let cut = &d[..n];
        let max = Reference::new(cut, case.h).summary(V0Rule::None).max_dv;
        if max > 0.0 {
            failures.check(
                &format!("record cut at {n}, v0 = its max dv"),
                cut,
                case.h,
                Some(max),
            );
        }
    }
    // Found by the random test: dv reaches v0 exactly at a sample, and the
    // hold polynomial there (`dv_a + h (d_a + h slope / 2)`) rounds 1 ulp
    // below the trapezoid sum that said so. Two samples of noise, v0 =
    // their largest dv (at the second sample, 5.925020605009448e-4 m/s):
    // the summary at commit 2d318d5 gives no tm.
    let d = [0.614_377_210_997_445, 0.570_626_910_004_444_4];
    let max = Reference::new(&d, 1.0e-3).summary(V0Rule::None).max_dv;
    failures.check("two samples, v0 = max dv", &d, 1.0e-3, Some(max));
    for c in regressions() {
        if let Err(e) = run_case(&c) {
            failures.0.push(format!("{c:?}: {e}"));
        }
    }
    failures.assert_none();
}

/// Records the random test has failed on.
fn regressions() -> [Case; 3] {
    let base = Case {
        n: 0,
        h: 0.0,
        square: false,
        amplitude_g: 0.0,
        duration_s: 0.0,
        delay_s: 0.0,
        noise_g: 0.0,
        rebound: None,
        seed: 0,
        v0_mode: 5,
        v0_fraction: 0.0,
        as_f32: false,
    };
    [
        // Noise-free halfsine; v0 = dv at sample 13.
        Case {
            n: 939,
            h: 0.000_733_112_258_149_612_8,
            amplitude_g: 11.410_205_907_867_693,
            duration_s: 0.056_389_594_310_133_13,
            delay_s: 0.008_537_805_439_165_784,
            v0_fraction: 0.013_849_487_379_937_906,
            ..base.clone()
        },
        // Square pulse, little noise; v0 = dv at sample 81.
        Case {
            n: 2455,
            h: 0.000_392_103_735_313_454_64,
            square: true,
            amplitude_g: 18.228_692_159_685_483,
            duration_s: 0.03,
            delay_s: 0.007_346_051_026_742_861_5,
            noise_g: 0.008_729_821_422_218_998,
            seed: 2_330_676_343_031_067_639,
            v0_fraction: 0.033_003_767_383_775_154,
            ..base.clone()
        },
        // A square pulse's start, cut after 79 samples; v0 = the largest dv
        // (at the last sample).
        Case {
            n: 79,
            h: 0.000_251_263_199_617_941_96,
            square: true,
            amplitude_g: 22.539_743_442_600_65,
            duration_s: 0.03,
            delay_s: 0.019_380_930_144_015_63,
            noise_g: 0.957_317_162_658_164_5,
            seed: 12_087_962_430_497_503_021,
            v0_mode: 3,
            ..base
        },
    ]
}

#[test]
fn degenerate_records() {
    let mut failures = Failures::default();
    let h = 1.0e-4;
    let records: [(&str, Vec<f64>); 5] = [
        ("one sample", vec![5.0]),
        ("one zero", vec![0.0]),
        ("zeros", vec![0.0; 100]),
        ("more zeros", vec![0.0; 1000]),
        ("negative", vec![-5.0; 50]),
    ];
    for (name, d) in &records {
        for v0 in [None, Some(1.0), Some(1e-9)] {
            failures.check(name, d, h, v0);
        }
        // No positive dv: no v0 from it, and no rest.
        let s = from_max(d, h).unwrap();
        assert_eq!(s.max_delta_v_mps, 0.0, "{name}");
        assert_eq!(s.t_max_delta_v_s, 0.0, "{name}");
        assert_eq!(s.impact_speed_mps, None, "{name}");
        assert_eq!(s.t_dynamic_crush_s, None, "{name}");
        assert_eq!(s.max_vehicle_displacement_m, None, "{name}");
    }
    let s = summarize(&[5.0], h, Some(1.0)).unwrap();
    assert_eq!((s.samples, s.duration_s, s.peak_decel_mps2), (1, 0.0, 5.0));
    assert_eq!(s.max_vehicle_displacement_m, Some(0.0));
    failures.assert_none();
}

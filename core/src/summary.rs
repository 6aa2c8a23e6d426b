//! Summary measures of a sampled deceleration pulse.
//!
//! [`summarize`] takes a slice of deceleration samples (m/s^2, positive
//! slowing the vehicle: `d = -a_x` of SAE J211-1), uniformly spaced by
//! `period_s`, with time zero at index 0, and returns a [`PulseSummary`]
//! in one pass, without allocating. Samples may be `f64` or `f32`.
//! [`summarize_signed`] also reads SAE J211 accelerations as recorded, and
//! takes `v0` as known, unknown or the pulse's largest velocity change.
//!
//! Between samples the deceleration is linear in time (first-order hold)
//! and each quantity is integrated exactly over the segment, by the same
//! rule as [`crate::kinematics`] (in `f64` here): over a segment of length
//! `h` from `d_a` to `d_b`, at `tau` into it,
//!
//! ```text
//! dv(tau) = dv_a + d_a tau + (d_b - d_a) tau^2 / (2h)
//! s(tau)  = s_a + dv_a tau + d_a tau^2 / 2 + (d_b - d_a) tau^3 / (6h)
//! x(t)    = v0 t - s(t)
//! ```
//!
//! so a piecewise-linear pulse sampled at its corners is integrated exactly;
//! a smooth one with an error in `dv` of at most `t h^2 max|d''| / 12`.
//! At the samples `s` is held as `h q + r` (`q` sums dv, `r` the hold's
//! cubic terms), which differs from the direct update by rounding only.
//! The vehicle displacement `x` has its maxima where dv rises through `v0`
//! and is evaluated only there and at the end. Times inside a segment
//! (`tm`, the OLC times) are solved on these polynomials with
//! [`crate::solve::bracketed_root`] (tolerance a few ulp of `h`, at most 51
//! evaluations each). Crossings are found where a quantity changes side
//! between two samples (a double crossing inside one segment is not seen),
//! and one the running sums see at a sample is kept even when the
//! polynomial falls an ulp short there.
//!
//! **Speed.** Blocks of 32 samples are integrated and then
//! screened branch-free; only a block that may hold an event (an interior
//! dv peak above the maximum, `v0` reached, an OLC phase ending) is scanned
//! sample by sample. About 6 ns a sample on a noisy record
//! (`cargo bench -p rttf-sim --bench evaluate_stages`).
//!
//! **Occupant load criterion (OLC)**, physics.md section 5: a virtual
//! occupant flies freely (its travel relative to the vehicle is the sled
//! displacement `s`) until `s(t1) = 65 mm`; it then decelerates at a
//! constant rate `a` from `v0` so that its velocity equals the vehicle's,
//! `v0 - a (t2 - t1) = v0 - dv(t2)`, exactly when its relative travel since
//! `t1` is 235 mm. With `a = dv(t2) / (t2 - t1)` the relative travel over
//! `[t1, t2]` is `s(t2) - s(t1) - a (t2 - t1)^2 / 2`, so `t2` is the first
//! root after `t1` of
//!
//! ```text
//! g(t2) = s(t2) - dv(t2) (t2 - t1) / 2 - 0.300 m      (g(t1) = -0.235 m)
//! ```
//!
//! found by scanning the samples for the first sign change of `g` and a
//! bracketed solve inside that segment. `OLC = (v0 - v(t2)) / (t2 - t1) =
//! dv(t2) / (t2 - t1)`, in m/s^2 ([`Olc::olc_g`] in g); it does not need `v0`.
//! For a constant deceleration `A` up to `t2` it is `A 300/235 = (60/47) A`.

use crate::config::SignConvention;
use crate::solve::bracketed_root;
use crate::units::G0;

/// OLC free-flight travel before the virtual restraint acts, m.
pub const OLC_FREE_TRAVEL_M: f64 = 0.065;
/// OLC restrained travel, m.
pub const OLC_RESTRAINED_TRAVEL_M: f64 = 0.235;
/// Shortest accepted sample period, s.
pub const MIN_PERIOD_S: f64 = 1.0e-9;
/// Longest accepted sample period, s.
pub const MAX_PERIOD_S: f64 = 1.0;
/// Largest accepted impact speed, m/s.
pub const MAX_IMPACT_SPEED_MPS: f64 = 1.0e3;

/// Why a pulse could not be summarised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SummaryError {
    /// No samples.
    Empty,
    /// Sample period not finite or outside
    /// [`MIN_PERIOD_S`]..=[`MAX_PERIOD_S`].
    SamplePeriod,
    /// Impact speed not finite, not positive, or above
    /// [`MAX_IMPACT_SPEED_MPS`].
    ImpactSpeed,
    /// The sample at this index is NaN or infinite.
    NonFiniteSample(usize),
}

impl core::fmt::Display for SummaryError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SummaryError::Empty => f.write_str("no samples"),
            SummaryError::SamplePeriod => f.write_str("sample period must be finite, 1 ns to 1 s"),
            SummaryError::ImpactSpeed => {
                f.write_str("impact speed must be finite, positive and at most 1000 m/s")
            }
            SummaryError::NonFiniteSample(i) => write!(f, "sample {i} is not finite"),
        }
    }
}

impl core::error::Error for SummaryError {}

/// The occupant load criterion and its times (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Olc {
    /// OLC, m/s^2.
    pub olc_mps2: f64,
    /// End of free flight (65 mm relative travel), s.
    pub t1_s: f64,
    /// End of the restrained phase (300 mm in all), s.
    pub t2_s: f64,
    /// Vehicle velocity change at `t2`, m/s (`v(t2) = v0 - dv(t2)`).
    pub delta_v_t2_mps: f64,
}

impl Olc {
    /// OLC in g (9.80665 m/s^2).
    pub fn olc_g(&self) -> f64 {
        self.olc_mps2 / G0
    }
}

/// Summary of a sampled pulse; times in s from index 0, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PulseSummary {
    /// Number of samples.
    pub samples: usize,
    /// Sample period, s.
    pub period_s: f64,
    /// Time of the last sample, s.
    pub duration_s: f64,
    /// Largest deceleration sample, m/s^2.
    pub peak_decel_mps2: f64,
    /// Time of the first largest sample, s.
    pub t_peak_decel_s: f64,
    /// Largest velocity change (on the first-order hold, so possibly between
    /// samples), m/s; 0 at time zero if it never rises.
    pub max_delta_v_mps: f64,
    /// Time of the largest velocity change, s.
    pub t_max_delta_v_s: f64,
    /// Velocity change at the last sample, m/s.
    pub final_delta_v_mps: f64,
    /// Sled displacement (unbelted occupant travel) at the last sample, m.
    pub final_travel_m: f64,
    /// The impact speed given, m/s.
    pub impact_speed_mps: Option<f64>,
    /// `tm`: first time the velocity change reaches `v0` (interpolated on
    /// the hold); `None` without `v0` or if the vehicle never comes to rest
    /// in the record.
    pub t_dynamic_crush_s: Option<f64>,
    /// Dynamic crush `c = x(tm)`, m.
    pub dynamic_crush_m: Option<f64>,
    /// Centroid time `tc = c / v0`, s.
    pub t_centroid_s: Option<f64>,
    /// `tc / tm`.
    pub centroid_ratio: Option<f64>,
    /// Largest vehicle displacement in the record, m (with `v0`; defined
    /// even where the vehicle does not quite come to rest).
    pub max_vehicle_displacement_m: Option<f64>,
    /// Time of the largest vehicle displacement, s.
    pub t_max_vehicle_displacement_s: Option<f64>,
    /// Occupant load criterion; `None` if the record ends before `t2`.
    pub olc: Option<Olc>,
}

/// One first-order-hold segment.
#[derive(Clone, Copy, Debug)]
struct Segment {
    dv_a: f64,
    s_a: f64,
    d_a: f64,
    d_b: f64,
    h: f64,
    /// `1 / h`.
    inv_h: f64,
}

impl Segment {
    fn slope(&self) -> f64 {
        (self.d_b - self.d_a) * self.inv_h
    }
    fn dv(&self, tau: f64) -> f64 {
        self.dv_a + tau * (self.d_a + 0.5 * tau * self.slope())
    }
    /// `integral_0^tau (tau - u) d(u) du`.
    fn ds(&self, tau: f64) -> f64 {
        tau * tau * (0.5 * self.d_a + tau * self.slope() * (1.0 / 6.0))
    }
    fn s(&self, tau: f64) -> f64 {
        self.s_a + self.dv_a * tau + self.ds(tau)
    }
}

/// Where `f` reaches 0 from below in `[lo, hi]` of a segment in which the
/// per-sample test (on the running sums) says it does. The hold polynomial
/// can disagree with the sums by an ulp at a sample: when `f(lo) >= 0` the
/// crossing is at `lo` (the sums were just short at the previous sample),
/// and when `f(hi) < 0` it is at `hi` (the sums reached it there). Without
/// these the crossing would be lost, since the next segment starts past it.
fn crossing_in<F: FnMut(f64) -> f64>(mut f: F, lo: f64, hi: f64) -> f64 {
    if f(lo) >= 0.0 {
        return lo;
    }
    if f(hi) < 0.0 {
        return hi;
    }
    bracketed_root(f, lo, hi, 0.0).map_or(hi, |r| r.x)
}

/// Where `d` falls through zero inside a segment (`d_a > 0 > d_b`), dv has
/// a maximum there: its offset `tau` into the segment and the value.
#[inline]
fn interior_peak(seg: &Segment) -> (f64, f64) {
    let tau = seg.h * seg.d_a / (seg.d_a - seg.d_b);
    (tau, seg.dv(tau))
}

/// A segment with only what dv needs (for [`max_delta_v`]).
#[inline]
fn dv_segment(dv_a: f64, d_a: f64, d_b: f64, h: f64, inv_h: f64) -> Segment {
    Segment {
        dv_a,
        s_a: 0.0,
        d_a,
        d_b,
        h,
        inv_h,
    }
}

/// The time of sample `k`, s: `k h` (the conversion through `i64` is one
/// instruction, and exact for any slice index).
#[inline]
fn time_of(k: usize, h: f64) -> f64 {
    k as i64 as f64 * h
}

/// The largest velocity change of a pulse (m/s) and its time (s), exactly as
/// [`summarize`] finds them, in one cheap pass. Samples in m/s^2 (positive
/// slowing) at period `period_s`; `None` for an empty slice. Summarising
/// with `v0` set to this maximum puts `tm` at its time; a summary that is to
/// take its `v0` from here need not call it ([`ImpactSpeed::LargestDeltaV`]
/// finds it in the summary's own pass).
pub fn max_delta_v<S: Copy + Into<f64>>(samples: &[S], period_s: f64) -> Option<(f64, f64)> {
    let (&first, rest) = samples.split_first()?;
    let h = period_s;
    let half_h = 0.5 * h;
    let inv_h = 1.0 / h;
    let (mut dv, mut max, mut t_max) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut d_a: f64 = first.into();
    for (k, &d_b) in rest.iter().enumerate() {
        let d_b: f64 = d_b.into();
        let dv_b = dv + half_h * (d_a + d_b);
        if d_a > 0.0 && d_b < 0.0 {
            let (tau, cand) = interior_peak(&dv_segment(dv, d_a, d_b, h, inv_h));
            if cand > max {
                max = cand;
                t_max = time_of(k, h) + tau;
            }
        }
        if dv_b > max {
            max = dv_b;
            t_max = time_of(k + 1, h);
        }
        dv = dv_b;
        d_a = d_b;
    }
    Some((max, t_max))
}

/// `1 - 1e-12`: what a bound on a segment's interior dv peak is compared
/// against, so that rounding never hides a peak.
const BOUND_MARGIN: f64 = 1.0 - 1e-12;

/// Summarises a deceleration pulse (module docs): `samples` in m/s^2
/// (positive slowing), `period_s` in s, optional impact speed in m/s.
pub fn summarize<S: Copy + Into<f64>>(
    samples: &[S],
    period_s: f64,
    impact_speed_mps: Option<f64>,
) -> Result<PulseSummary, SummaryError> {
    let impact = impact_speed_mps.map_or(ImpactSpeed::Unknown, ImpactSpeed::Known);
    summarize_signed(
        samples,
        SignConvention::DecelerationPositive,
        period_s,
        impact,
    )
}

/// [`summarize`] with the impact speed taken as the pulse's largest velocity
/// change, in the same single pass: `v0 = max dv` (which overestimates
/// `v0` when the vehicle rebounds, physics.md section 3), so `tm` is the
/// time of that maximum. Equal to `summarize(samples, period_s,
/// max_delta_v(samples, period_s))` to rounding; without a positive
/// velocity change it is `summarize(samples, period_s, None)`.
pub fn summarize_v0_from_max_delta_v<S: Copy + Into<f64>>(
    samples: &[S],
    period_s: f64,
) -> Result<PulseSummary, SummaryError> {
    let sign = SignConvention::DecelerationPositive;
    summarize_signed(samples, sign, period_s, ImpactSpeed::LargestDeltaV)
}

/// Where a summary's impact speed `v0` comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImpactSpeed {
    /// None: no `tm`, `c`, `tc` or vehicle displacement.
    Unknown,
    /// Given, m/s (finite, positive, at most [`MAX_IMPACT_SPEED_MPS`]).
    Known(f64),
    /// The pulse's largest velocity change ([`summarize_v0_from_max_delta_v`]).
    LargestDeltaV,
}

/// [`summarize`] for samples in either sign convention: with
/// [`SignConvention::SaeJ211`] the samples are accelerations (a frontal
/// deceleration negative, as recorded) and are negated as they are read, so
/// a caller need not copy or flip the record. The summary is in deceleration
/// terms either way (`peak_decel_mps2` positive for a crash).
pub fn summarize_signed<S: Copy + Into<f64>>(
    samples: &[S],
    sign: SignConvention,
    period_s: f64,
    impact: ImpactSpeed,
) -> Result<PulseSummary, SummaryError> {
    if let ImpactSpeed::Known(v0) = impact
        && !(v0.is_finite() && v0 > 0.0 && v0 <= MAX_IMPACT_SPEED_MPS)
    {
        return Err(SummaryError::ImpactSpeed);
    }
    match sign {
        SignConvention::DecelerationPositive => {
            summarize_with::<S, false>(samples, period_s, impact)
        }
        SignConvention::SaeJ211 => summarize_with::<S, true>(samples, period_s, impact),
    }
}

/// A sample as deceleration (m/s^2, positive slowing): negated when `NEG`.
#[inline(always)]
fn decel<S: Into<f64>, const NEG: bool>(x: S) -> f64 {
    let x: f64 = x.into();
    if NEG { -x } else { x }
}

fn summarize_with<S: Copy + Into<f64>, const NEG: bool>(
    samples: &[S],
    period_s: f64,
    mode: ImpactSpeed,
) -> Result<PulseSummary, SummaryError> {
    if !(period_s.is_finite() && (MIN_PERIOD_S..=MAX_PERIOD_S).contains(&period_s)) {
        return Err(SummaryError::SamplePeriod);
    }
    // A branch-free scan first (it vectorises); the position only on error.
    if samples
        .iter()
        .fold(false, |bad, &d| bad | !Into::<f64>::into(d).is_finite())
        && let Some(i) = samples
            .iter()
            .position(|&d| !Into::<f64>::into(d).is_finite())
    {
        return Err(SummaryError::NonFiniteSample(i));
    }
    let Some(&first) = samples.first() else {
        return Err(SummaryError::Empty);
    };
    let h = period_s;
    let n = samples.len();
    // The rest test `dv < v0 <= dv_b` never passes without a known v0.
    let v0 = match mode {
        ImpactSpeed::Known(v0) => v0,
        _ => f64::INFINITY,
    };
    let c = Consts {
        h,
        // `h^2 / 6`, `h^2 / 3`, `h / 2` and `1 / h` once: no division in
        // the loop.
        h2_6: h * h * (1.0 / 6.0),
        h2_3: h * h * (1.0 / 3.0),
        half_h: 0.5 * h,
        inv_h: 1.0 / h,
        v0,
        v0_with_margin: v0 * BOUND_MARGIN,
    };
    let first = decel::<S, NEG>(first);
    let mut out = PulseSummary {
        samples: n,
        period_s: h,
        duration_s: time_of(n - 1, h),
        peak_decel_mps2: first,
        t_peak_decel_s: 0.0,
        max_delta_v_mps: 0.0,
        t_max_delta_v_s: 0.0,
        final_delta_v_mps: 0.0,
        final_travel_m: 0.0,
        impact_speed_mps: None,
        t_dynamic_crush_s: None,
        dynamic_crush_m: None,
        t_centroid_s: None,
        centroid_ratio: None,
        max_vehicle_displacement_m: None,
        t_max_vehicle_displacement_s: None,
        olc: None,
    };
    let mut st = Scan {
        kin: Kin::ZERO,
        d_a: first,
        peak: Extremum::new(first),
        max_dv: Extremum::new(0.0),
        s_at_max_dv: 0.0,
        max_x: Extremum::new(0.0),
        olc: OlcPhase::FreeFlight,
    };

    // Blocks of samples are first screened by a lean loop that only
    // integrates and asks, branch-free, whether anything in the block may
    // change the summary (against the maxima and phases at the block's
    // start, so it errs on the side of yes). Most blocks say no and keep
    // only their dv and s; the others are scanned in full from the block's
    // start. Both loops do the very same arithmetic, so the result does not
    // depend on the blocking.
    let zeros = [0.0; SCREEN_BLOCK + 1];
    let mut buf = Screen {
        dv: zeros,
        s: zeros,
    };
    let mut k0 = 1;
    while k0 < n {
        let k1 = (k0 + SCREEN_BLOCK).min(n);
        let block = &samples[k0..k1];
        let screened = match st.olc {
            OlcPhase::FreeFlight => {
                screen::<S, NEG, FREE_FLIGHT>(&mut buf, &mut st, &c, block, k0, 0.0)
            }
            OlcPhase::Restrained(t1) => {
                screen::<S, NEG, RESTRAINED>(&mut buf, &mut st, &c, block, k0, t1)
            }
            OlcPhase::Done => screen::<S, NEG, OLC_DONE>(&mut buf, &mut st, &c, block, k0, 0.0),
        };
        if !screened {
            scan::<S, NEG>(&mut st, &mut out, &c, block, k0);
        }
        k0 = k1;
    }

    out.peak_decel_mps2 = st.peak.value;
    out.t_peak_decel_s = st.peak.time(h);
    out.max_delta_v_mps = st.max_dv.value;
    out.t_max_delta_v_s = st.max_dv.time(h);
    out.final_delta_v_mps = st.kin.dv;
    out.final_travel_m = st.kin.s(h);
    let mut max_x = st.max_x;
    let v0 = match mode {
        ImpactSpeed::Known(v0) => Some(v0),
        ImpactSpeed::LargestDeltaV if st.max_dv.value > 0.0 => {
            let v0 = st.max_dv.value;
            let t = st.max_dv.time(h);
            let xc = v0 * t - st.s_at_max_dv;
            set_rest(&mut out, v0, t, xc);
            max_x.offer_between(xc, t);
            Some(v0)
        }
        _ => None,
    };
    if let Some(v0) = v0 {
        // x rises again after its last maximum while dv < v0.
        max_x.offer_at(v0 * out.duration_s - st.kin.s(h), n - 1);
        out.impact_speed_mps = Some(v0);
        out.max_vehicle_displacement_m = Some(max_x.value);
        out.t_max_vehicle_displacement_s = Some(max_x.time(h));
    }
    Ok(out)
}

/// Samples a screening block holds: small, so that a block with an event
/// (a new maximum on a noisy plateau, say) costs little to scan again.
const SCREEN_BLOCK: usize = 32;

/// The OLC phase a screening loop is specialised for.
const FREE_FLIGHT: u8 = 0;
const RESTRAINED: u8 = 1;
const OLC_DONE: u8 = 2;

/// What the per-sample loops share.
struct Consts {
    h: f64,
    h2_6: f64,
    h2_3: f64,
    half_h: f64,
    inv_h: f64,
    /// Impact speed, m/s (`INFINITY` when there is none to test).
    v0: f64,
    /// `v0 BOUND_MARGIN`.
    v0_with_margin: f64,
}

/// The running state of a summary between samples.
struct Scan {
    /// dv and s at the last sample taken, and d there.
    kin: Kin,
    d_a: f64,
    peak: Extremum,
    max_dv: Extremum,
    /// s where dv is largest (for `ImpactSpeed::LargestDeltaV`).
    s_at_max_dv: f64,
    /// x at time zero, then at each maximum (where dv reaches v0).
    max_x: Extremum,
    olc: OlcPhase,
}

/// dv and s at a sample, with s held as `h q + r`: `q` sums dv over the
/// samples before, `r` sums the hold's `ds` terms.
///
/// The kinematics.rs update `s_b = s_a + h dv_a + ds` makes each step's s
/// wait on a multiply and two adds after dv_a; LLVM then packs dv and s into
/// one vector register and the whole loop waits on that chain (10 cycles a
/// sample measured). As three sums, `dv += inc`, `q += dv`, `r += ds`, every
/// chain is one add a sample. Rounding differs from the direct update by a
/// few ulp of s.
#[derive(Clone, Copy, Debug)]
struct Kin {
    dv: f64,
    q: f64,
    r: f64,
}

impl Kin {
    const ZERO: Self = Self {
        dv: 0.0,
        q: 0.0,
        r: 0.0,
    };

    /// Sled displacement, m.
    #[inline(always)]
    fn s(&self, h: f64) -> f64 {
        h * self.q + self.r
    }
}

/// One sample's integration on the first-order hold (the kinematics.rs
/// update, in f64; see [`Kin`]).
#[inline(always)]
fn integrate(c: &Consts, a: Kin, d_a: f64, d_b: f64) -> Kin {
    Kin {
        dv: a.dv + c.half_h * (d_a + d_b),
        q: a.q + a.dv,
        r: a.r + (c.h2_3 * d_a + c.h2_6 * d_b),
    }
}

/// The bound on a segment's interior dv peak: where d falls through zero
/// (`d_a > 0 > d_b`) dv peaks at `dv_a + d_a tau / 2 <= dv_a + h d_a / 2`.
#[inline(always)]
fn interior_bound(c: &Consts, dv: f64, d_a: f64) -> f64 {
    dv + c.half_h * d_a
}

/// Whether the OLC test of `scan` passes for the restrained phase from `t1`.
#[inline(always)]
fn may_end_restraint(s_b: f64, dv_b: f64, t_b: f64, t1: f64) -> bool {
    let total = OLC_FREE_TRAVEL_M + OLC_RESTRAINED_TRAVEL_M;
    // The same test as `scan_olc`'s, with margin for its rounding.
    s_b - 0.5 * dv_b * (t_b - t1) - total >= -1e-9 * total
}

/// The screening loop's arrays: index `j + 1` is the block's sample `j`,
/// index 0 the sample before the block. Made once a summary (zeroing them
/// every block cost 12 %).
struct Screen {
    dv: [f64; SCREEN_BLOCK + 1],
    s: [f64; SCREEN_BLOCK + 1],
}

/// Screens a block (samples `k0..`, at most [`SCREEN_BLOCK`]): takes it
/// into `st` and returns `true` when nothing in it needs [`scan`]; returns
/// `false`, leaving `st` as it was, when it does.
///
/// A first loop only integrates (three one-add chains, see [`Kin`]) into
/// two small arrays (two stores a sample: the store port is the limit); a
/// second, branch-free over the arrays and the block (so that it
/// vectorises), asks whether the block may hold an interior dv peak above
/// the maximum, v0 being reached or an OLC phase ending, and whether d or dv
/// pass their maxima at a sample. The last two, which come every block while
/// a crash pulse builds up, are taken here with a short scan for the first
/// maximum.
// `&` and `|` on the tests keep the loop branch-free (so it vectorises).
#[expect(clippy::needless_bitwise_bool)]
#[inline(always)]
fn screen<S: Copy + Into<f64>, const NEG: bool, const PHASE: u8>(
    buf: &mut Screen,
    st: &mut Scan,
    c: &Consts,
    block: &[S],
    k0: usize,
    t1: f64,
) -> bool {
    let block = &block[..block.len().min(SCREEN_BLOCK)];
    let m = block.len();
    let h = c.h;
    let Screen { dv, s } = buf;
    let mut kin = st.kin;
    let mut d_a = st.d_a;
    (dv[0], s[0]) = (kin.dv, kin.s(h));
    for ((&d_b, dv), s) in block.iter().zip(&mut dv[1..]).zip(&mut s[1..]) {
        let d_b = decel::<S, NEG>(d_b);
        kin = integrate(c, kin, d_a, d_b);
        (*dv, *s) = (kin.dv, kin.s(h));
        d_a = d_b;
    }

    let peak = st.peak.value;
    let max_dv = st.max_dv.value;
    let max_dv_with_margin = max_dv * BOUND_MARGIN;
    let (v0, v0_with_margin) = (c.v0, c.v0_with_margin);
    let k0_f = time_of(k0, 1.0);
    // Sample j of the block: `(event, new peak, new maximum dv)`.
    let test = |j: usize, d_a: f64, d_b: f64| {
        let (dv_a, dv_b, s_b) = (dv[j], dv[j + 1], s[j + 1]);
        let bound = interior_bound(c, dv_a, d_a);
        let falls = (d_a > 0.0) & (d_b < 0.0);
        let olc = match PHASE {
            FREE_FLIGHT => s_b >= OLC_FREE_TRAVEL_M,
            // `(k0 + j) h`, exactly as `time_of` gives it.
            RESTRAINED => may_end_restraint(s_b, dv_b, (k0_f + j as f64) * h, t1),
            _ => false,
        };
        let event = (falls & (bound > max_dv_with_margin))
            | ((dv_a < v0) & ((dv_b >= v0) | (falls & (bound >= v0_with_margin))))
            | olc;
        (event, d_b > peak, dv_b > max_dv)
    };
    let (mut event, mut new_peak, mut new_max) = (false, false, false);
    if let Some(&d0) = block.first() {
        (event, new_peak, new_max) = test(0, st.d_a, decel::<S, NEG>(d0));
    }
    for (j, pair) in block.windows(2).enumerate() {
        let (e, p, x) = test(j + 1, decel::<S, NEG>(pair[0]), decel::<S, NEG>(pair[1]));
        event |= e;
        new_peak |= p;
        new_max |= x;
    }
    if event {
        return false;
    }
    st.kin = kin;
    st.d_a = d_a;
    if new_peak {
        for (j, &d) in block.iter().enumerate() {
            st.peak.offer_at(decel::<S, NEG>(d), k0 + j);
        }
    }
    if new_max {
        for j in 0..m {
            if dv[j + 1] > st.max_dv.value {
                st.max_dv.set_at(dv[j + 1], k0 + j);
                st.s_at_max_dv = s[j + 1];
            }
        }
    }
    true
}

/// Scans a block (samples `k0..`) in full, sample by sample.
#[expect(clippy::needless_bitwise_bool)]
#[inline(never)]
fn scan<S: Copy + Into<f64>, const NEG: bool>(
    st: &mut Scan,
    out: &mut PulseSummary,
    c: &Consts,
    block: &[S],
    k0: usize,
) {
    let h = c.h;
    let v0 = c.v0;
    for (j, &d_b) in block.iter().enumerate() {
        let k = k0 + j;
        let d_b = decel::<S, NEG>(d_b);
        let (a, d_a) = (st.kin, st.d_a);
        let (dv, s) = (a.dv, a.s(h));
        let segment = || Segment {
            dv_a: dv,
            s_a: s,
            d_a,
            d_b,
            h,
            inv_h: c.inv_h,
        };
        let b = integrate(c, a, d_a, d_b);
        let (dv_b, s_b) = (b.dv, b.s(h));

        st.peak.offer_at(d_b, k);
        // dv peaks inside the segment where d falls through zero (taken
        // only when that peak may be a new maximum or reach v0, less a
        // relative 1e-12 for rounding; `max_dv >= 0`).
        let mut inside = None;
        let bound = interior_bound(c, dv, d_a);
        let may_matter =
            (bound > st.max_dv.value * BOUND_MARGIN) | ((dv < v0) & (bound >= c.v0_with_margin));
        if (d_a > 0.0) & (d_b < 0.0) & may_matter {
            let seg = segment();
            let (tau, cand) = interior_peak(&seg);
            if cand > st.max_dv.value {
                st.max_dv.set_between(cand, time_of(k - 1, h) + tau);
                st.s_at_max_dv = seg.s(tau);
            }
            inside = Some((tau, cand));
        }
        if dv_b > st.max_dv.value {
            st.max_dv.set_at(dv_b, k);
            st.s_at_max_dv = s_b;
        }

        // dv reaches v0 in this segment, by its end or at its interior
        // peak: the vehicle comes to rest, x is at a maximum.
        if dv < v0 && (dv_b >= v0 || inside.is_some_and(|(_, cand)| cand >= v0)) {
            let seg = segment();
            // dv rises up to an interior peak: the crossing is before it.
            let tau = rest_in(&seg, v0, inside.map_or(h, |(tau, _)| tau));
            let t = time_of(k - 1, h) + tau;
            let xc = v0 * t - seg.s(tau);
            if out.t_dynamic_crush_s.is_none() {
                set_rest(out, v0, t, xc);
            }
            st.max_x.offer_between(xc, t);
        }

        let olc_may_end = match st.olc {
            OlcPhase::Done => false,
            OlcPhase::FreeFlight => s_b >= OLC_FREE_TRAVEL_M,
            OlcPhase::Restrained(t1) => may_end_restraint(s_b, dv_b, time_of(k, h), t1),
        };
        if olc_may_end {
            st.olc = scan_olc(st.olc, &segment(), time_of(k - 1, h), out);
        }

        (st.kin, st.d_a) = (b, d_b);
    }
}

/// Records the first rest: `tm = t`, `c = x(tm) = xc`, `tc = c / v0`.
fn set_rest(out: &mut PulseSummary, v0: f64, t: f64, xc: f64) {
    out.t_dynamic_crush_s = Some(t);
    out.dynamic_crush_m = Some(xc);
    out.t_centroid_s = Some(xc / v0);
    out.centroid_ratio = (t > 0.0).then(|| xc / v0 / t);
}

/// A running maximum and where it is: at a sample (an index, cheap to keep
/// in the loop) or, rarely, between two (a time).
#[derive(Clone, Copy)]
struct Extremum {
    value: f64,
    /// The sample index; `usize::MAX` when the maximum is at `between`.
    at: usize,
    /// Time of a maximum between samples, s.
    between: f64,
}

impl Extremum {
    fn new(value: f64) -> Self {
        Self {
            value,
            at: 0,
            between: 0.0,
        }
    }

    #[inline]
    fn set_at(&mut self, value: f64, k: usize) {
        self.value = value;
        self.at = k;
    }

    #[inline]
    fn offer_at(&mut self, value: f64, k: usize) {
        if value > self.value {
            self.set_at(value, k);
        }
    }

    #[inline]
    fn set_between(&mut self, value: f64, t: f64) {
        self.value = value;
        self.at = usize::MAX;
        self.between = t;
    }

    #[inline]
    fn offer_between(&mut self, value: f64, t: f64) {
        if value > self.value {
            self.set_between(value, t);
        }
    }

    fn time(&self, h: f64) -> f64 {
        if self.at == usize::MAX {
            self.between
        } else {
            time_of(self.at, h)
        }
    }
}

/// Where the OLC's virtual occupant is.
#[derive(Clone, Copy, Debug, PartialEq)]
enum OlcPhase {
    /// Before `t1`.
    FreeFlight,
    /// After `t1` (s), before `t2`.
    Restrained(f64),
    /// The OLC is known.
    Done,
}

/// OLC over one segment that may end a phase: finds `t1`, then the first
/// sign change of `g` after it; writes the OLC once `t2` is in this segment.
#[inline(never)]
fn scan_olc(phase: OlcPhase, seg: &Segment, t_a: f64, out: &mut PulseSummary) -> OlcPhase {
    let h = seg.h;
    let mut lo = 0.0;
    let t1 = match phase {
        OlcPhase::Done => return phase,
        OlcPhase::Restrained(t1) => t1,
        // Called only when s reaches the free travel in this segment.
        OlcPhase::FreeFlight => {
            lo = crossing_in(|tau| seg.s(tau) - OLC_FREE_TRAVEL_M, 0.0, h);
            t_a + lo
        }
    };
    let total = OLC_FREE_TRAVEL_M + OLC_RESTRAINED_TRAVEL_M;
    let g = |tau: f64| seg.s(tau) - 0.5 * seg.dv(tau) * (t_a + tau - t1) - total;
    // The per-sample test has a margin: here the polynomial decides, except
    // that g already at or above 0 where the segment starts (by an ulp of
    // rounding at the last sample) ends the phase there.
    if g(lo) < 0.0 && g(h) < 0.0 {
        return OlcPhase::Restrained(t1);
    }
    let tau = crossing_in(g, lo, h);
    let t2 = t_a + tau;
    let dv2 = seg.dv(tau);
    if t2 > t1 {
        out.olc = Some(Olc {
            olc_mps2: dv2 / (t2 - t1),
            t1_s: t1,
            t2_s: t2,
            delta_v_t2_mps: dv2,
        });
        OlcPhase::Done
    } else {
        OlcPhase::Restrained(t1)
    }
}

/// Where dv reaches `v0` in `[0, hi]` of a segment: the vehicle comes to
/// rest there and x is at a maximum.
#[inline(never)]
fn rest_in(seg: &Segment, v0: f64, hi: f64) -> f64 {
    crossing_in(|tau| seg.dv(tau) - v0, 0.0, hi)
}

/// The occupant load criterion alone (module docs): `samples` in m/s^2
/// (positive slowing), `period_s` in s; `Ok(None)` if the record ends first.
pub fn olc<S: Copy + Into<f64>>(samples: &[S], period_s: f64) -> Result<Option<Olc>, SummaryError> {
    summarize(samples, period_s, None).map(|s| s.olc)
}

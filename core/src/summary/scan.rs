//! The one pass of the summary: blocks integrated and screened
//! branch-free, and only a block that may hold an event scanned sample by
//! sample (module docs of [`super`]).

use super::olc::{OlcPhase, may_end_restraint, scan_olc};
use super::segment::{Segment, crossing_in, interior_peak, time_of};
use super::{
    ImpactSpeed, MAX_PERIOD_S, MIN_PERIOD_S, OLC_FREE_TRAVEL_M, PulseSummary, SummaryError,
};

/// `1 - 1e-12`: what a bound on a segment's interior dv peak is compared
/// against, so that rounding never hides a peak.
const BOUND_MARGIN: f64 = 1.0 - 1e-12;

/// A sample as deceleration (m/s^2, positive slowing): negated when `NEG`.
#[inline(always)]
fn decel<S: Into<f64>, const NEG: bool>(x: S) -> f64 {
    let x: f64 = x.into();
    if NEG { -x } else { x }
}

pub(super) fn summarize_with<S: Copy + Into<f64>, const NEG: bool>(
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

/// Where dv reaches `v0` in `[0, hi]` of a segment: the vehicle comes to
/// rest there and x is at a maximum.
#[inline(never)]
fn rest_in(seg: &Segment, v0: f64, hi: f64) -> f64 {
    crossing_in(|tau| seg.dv(tau) - v0, 0.0, hi)
}

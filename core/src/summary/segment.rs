//! One first-order-hold segment of a sampled pulse: `dv`, `s` and the
//! crossings inside it (module docs of [`super`] for the rule).

use crate::solve::bracketed_root;

/// One first-order-hold segment.
#[derive(Clone, Copy, Debug)]
pub(super) struct Segment {
    pub(super) dv_a: f64,
    pub(super) s_a: f64,
    pub(super) d_a: f64,
    pub(super) d_b: f64,
    pub(super) h: f64,
    /// `1 / h`.
    pub(super) inv_h: f64,
}

impl Segment {
    pub(super) fn slope(&self) -> f64 {
        (self.d_b - self.d_a) * self.inv_h
    }
    pub(super) fn dv(&self, tau: f64) -> f64 {
        self.dv_a + tau * (self.d_a + 0.5 * tau * self.slope())
    }
    /// `integral_0^tau (tau - u) d(u) du`.
    pub(super) fn ds(&self, tau: f64) -> f64 {
        tau * tau * (0.5 * self.d_a + tau * self.slope() * (1.0 / 6.0))
    }
    pub(super) fn s(&self, tau: f64) -> f64 {
        self.s_a + self.dv_a * tau + self.ds(tau)
    }
}

/// Where `f` reaches 0 from below in `[lo, hi]` of a segment in which the
/// per-sample test (on the running sums) says it does. The hold polynomial
/// can disagree with the sums by an ulp at a sample: when `f(lo) >= 0` the
/// crossing is at `lo` (the sums were just short at the previous sample),
/// and when `f(hi) < 0` it is at `hi` (the sums reached it there). Without
/// these the crossing would be lost, since the next segment starts past it.
pub(super) fn crossing_in<F: FnMut(f64) -> f64>(mut f: F, lo: f64, hi: f64) -> f64 {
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
pub(super) fn interior_peak(seg: &Segment) -> (f64, f64) {
    let tau = seg.h * seg.d_a / (seg.d_a - seg.d_b);
    (tau, seg.dv(tau))
}

/// The time of sample `k`, s: `k h` (the conversion through `i64` is one
/// instruction, and exact for any slice index).
#[inline]
pub(super) fn time_of(k: usize, h: f64) -> f64 {
    k as i64 as f64 * h
}

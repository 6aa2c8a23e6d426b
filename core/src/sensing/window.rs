//! `window`: the moving-window velocity change threshold, and the bounded
//! history of `dv` it (and [`super::Predicted`]) reads the window from.

use super::param::fire_algorithm;
use super::{FireAlgorithm, SensingInput};
use core::num::NonZeroU64;

/// Slots in the `dv` history of [`Window`] and [`super::Predicted`] (a power of two): a window of up to
/// `HISTORY_SLOTS - 2` samples is exact; a longer one is read from every
/// `k`-th sample (module docs of [`Window`]).
pub const HISTORY_SLOTS: usize = 256;
const MASK: u64 = HISTORY_SLOTS as u64 - 1;
/// Largest window in stored samples: the window's start and the stored
/// sample after it must both still be in the ring.
const MAX_SPAN_SLOTS: u64 = HISTORY_SLOTS as u64 - 2;

/// The velocity change of the last `W` of an event, from a fixed ring of
/// past `dv` values: `dv(t) - dv(t - W)`, with `dv = 0` before time zero.
///
/// `W` is rounded to whole samples (at least one) for the sample period the
/// first input of an event carries. Up to `HISTORY_SLOTS - 2` samples the
/// ring holds every sample and the window is exact; beyond, it holds every
/// `k`-th sample (`k` the smallest that fits), `W` is rounded to a multiple
/// of `k`, and `dv(t - W)` is interpolated linearly between the two stored
/// samples around it. Steps the input skipped (a reported gap, over which
/// the evaluator holds the deceleration, so `dv` is linear) are filled in
/// by linear interpolation too.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct DvHistory {
    ring: [f32; HISTORY_SLOTS],
    /// Period the stride and span were derived for, s; 0 before the first.
    period: f32,
    /// Steps between stored samples, `k >= 1`: non-zero by type, so the
    /// divisions by it have no division-by-zero panic path.
    stride: NonZeroU64,
    /// Window length in steps, a multiple of `stride`, at least `stride`.
    span: u64,
    last_step: u64,
    last_dv: f32,
}

/// The windowed velocity change `dv(t) - dv(t - W)` of one event as a
/// stream, the very value [`Window`] and [`super::Combined`] decide on (the
/// same velocity-change history behind it): a host that searches those algorithms'
/// thresholds computes it once per run and window instead of once per
/// setting.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowedDv {
    window_s: f32,
    history: DvHistory,
}

impl WindowedDv {
    /// A window of `window_s` (s; rounded to whole samples as [`Window`]'s).
    pub const fn new(window_s: f32) -> Self {
        Self {
            window_s,
            history: DvHistory::new(),
        }
    }

    /// Forgets the event.
    pub fn reset(&mut self) {
        self.history.reset();
    }

    /// Records `input` and returns the velocity change over the window
    /// ending at it, m/s.
    pub fn push(&mut self, input: &SensingInput) -> f32 {
        self.history.push(self.window_s, input)
    }
}

impl DvHistory {
    pub(crate) const fn new() -> Self {
        Self {
            ring: [0.0; HISTORY_SLOTS],
            period: 0.0,
            stride: NonZeroU64::MIN,
            span: 1,
            last_step: 0,
            last_dv: 0.0,
        }
    }

    /// Forgets the event: `dv = 0` at step 0, nothing stored after it.
    pub(crate) fn reset(&mut self) {
        self.ring = [0.0; HISTORY_SLOTS];
        self.period = 0.0;
        self.last_step = 0;
        self.last_dv = 0.0;
    }

    /// Derives the stride and span of a window of `window_s` at `period_s`.
    fn configure(&mut self, window_s: f32, period_s: f32) {
        let n = window_s / period_s + 0.5;
        // A NaN or non-positive ratio is one sample; `as` saturates.
        let n = if n >= 1.0 { n as u64 } else { 1 };
        let n = n.min(1 << 32);
        let stride = NonZeroU64::new(n.div_ceil(MAX_SPAN_SLOTS)).unwrap_or(NonZeroU64::MIN);
        let slots = ((n + stride.get() / 2) / stride).clamp(1, MAX_SPAN_SLOTS);
        self.stride = stride;
        self.span = slots * stride.get();
        self.period = period_s;
    }

    /// The window length in steps for the last configured period.
    pub(crate) fn span_steps(&self) -> u64 {
        self.span
    }

    /// Records `dv` at `step` and returns `dv(step) - dv(step - W)`.
    pub(crate) fn push(&mut self, window_s: f32, input: &SensingInput) -> f32 {
        // Bit-compare, so a NaN period is configured once, not every step.
        if input.period_s.to_bits() != self.period.to_bits() {
            self.configure(window_s, input.period_s);
        }
        let n = u64::from(input.step);
        let dv = input.delta_v_mps;
        if n < self.last_step {
            // Out of order: only a caller that skipped `reset` does this.
            self.reset();
            self.configure(window_s, input.period_s);
        }
        if self.stride.get() == 1 && n == self.last_step.wrapping_add(1) {
            // The common step, what `fill` and `dv_at` do at stride 1 for
            // the next sample, without their general bookkeeping.
            self.ring[(n & MASK) as usize] = dv;
            self.last_step = n;
            self.last_dv = dv;
            return match n.checked_sub(self.span) {
                Some(q) => dv - self.ring[(q & MASK) as usize],
                None => dv,
            };
        }
        self.fill(n, dv);
        dv - self.dv_at(n, dv)
    }

    /// `step / stride`, without a division at stride 1 (a window of up to
    /// `HISTORY_SLOTS - 2` samples): the same value, at a fraction of the
    /// cost of a 64-bit division a step.
    #[inline]
    fn slot_of(&self, step: u64) -> u64 {
        if self.stride.get() == 1 {
            step
        } else {
            step / self.stride
        }
    }

    /// Stores the samples at multiples of the stride in `(last_step, n]`,
    /// linear between the last input and this one; at most one ring's worth.
    fn fill(&mut self, n: u64, dv: f32) {
        let k = self.stride.get();
        let (n0, dv0) = (self.last_step, self.last_dv);
        let newest = self.slot_of(n) * k;
        let oldest = newest.saturating_sub((HISTORY_SLOTS as u64 - 1) * k);
        let first = if n == n0 && self.slot_of(n0) * k == n0 {
            n0
        } else {
            (self.slot_of(n0) + 1) * k
        };
        let mut j = first.max(oldest);
        while j <= n {
            let v = if j == n {
                dv
            } else {
                let f = (j - n0) as f32 / (n - n0) as f32;
                dv0 + (dv - dv0) * f
            };
            self.ring[(self.slot_of(j) & MASK) as usize] = v;
            j += k;
        }
        self.last_step = n;
        self.last_dv = dv;
    }

    /// `dv` at step `n - span`, given `dv` at the current step `n`.
    fn dv_at(&self, n: u64, dv_now: f32) -> f32 {
        let Some(q) = n.checked_sub(self.span) else {
            return 0.0; // before time zero: at rest
        };
        let k = self.stride.get();
        let lo = self.slot_of(q);
        let v_lo = self.ring[(lo & MASK) as usize];
        let frac = q - lo * k;
        if frac == 0 {
            return v_lo;
        }
        // `(lo + 1) k <= q + k <= n`: stored, or the current sample.
        let hi = (lo + 1) * k;
        let v_hi = if hi == n {
            dv_now
        } else {
            self.ring[((lo + 1) & MASK) as usize]
        };
        v_lo + (v_hi - v_lo) * (frac as f32 / k as f32)
    }
}

fire_algorithm! {
    /// `window`: fire when the velocity change over the last `W` reaches a
    /// threshold (a moving-window velocity boundary).
    ///
    /// ```text
    /// fire  <=>  dv_W(t) = dv(t) - dv(t - W) = integral_{t-W}^t d  >=  v_th
    /// ```
    ///
    /// with `dv = 0` before time zero, so for `t < W` the window holds the
    /// whole event. `W` is rounded to whole samples; beyond
    /// [`HISTORY_SLOTS`]` - 2` samples (25.4 ms at 10 kHz) it is read from a
    /// decimated history and interpolated (see the history's notes in the
    /// source: exact for `dv` linear between stored samples).
    ///
    /// The default fires on a mean deceleration of 10.2 g held for 10 ms.
    ///
    /// Good: a short blow (a hammer, a curb strike, a door slam) carries little
    /// velocity change however high its peak, so it never fills the window: a
    /// 100 g blow of 1 ms gives 0.98 m/s and does not fire the default. It
    /// reads a rate of velocity change, so it is early on stiff crashes.
    /// Bad: it knows nothing of the occupant's travel or time, so it cannot
    /// tell a soft crash that needs a bag (a pole: low deceleration for long)
    /// from a rough-road ride; the threshold trades late fires on soft
    /// must-fire crashes against fires on stiff low-speed barriers (an 8 mph
    /// spring-mass barrier test as stiff as the README's 14 mph one peaks at
    /// 0.88 m/s in 10 ms, the 14 mph one has 0.91 m/s at its RTTF of 30.8 ms);
    /// it needs 1 KB of history
    /// (a ring of [`HISTORY_SLOTS`] `f32`).
    ///
    /// ```
    /// use rttf_core::sensing::{FireAlgorithm, SensingInput, Window};
    /// let mut w = Window::new(0.010, 1.0).unwrap();
    /// // 20 g held from time zero at 10 kHz: dv = 196.13 n 1e-4 m/s reaches
    /// // 1.0 m/s at n = 50.99, so at step 51 (the window holds 100 steps).
    /// let d = 20.0 * 9.80665;
    /// let fired = (0..200u32)
    ///     .find(|&n| w.decide(&SensingInput::at(n, 1e-4, d, d * n as f32 * 1e-4, 0.0)));
    /// assert_eq!(fired, Some(51));
    /// ```
    pub struct Window: AlgorithmKind::Window {
        params {
            WINDOW window: Second = 0.010, 0.0005 ..= 0.1,
                "moving window length" symbol "W" => window_s;
            THRESHOLD threshold: MetrePerSecond = 1.0, 0.01 ..= 20.0,
                "velocity change over the window that fires" symbol "v_th" => threshold_mps;
        }
        state {
            history: DvHistory = DvHistory::new(),
        }
    }
}

impl FireAlgorithm for Window {
    fn reset(&mut self) {
        self.history.reset();
    }

    fn decide(&mut self, input: &SensingInput) -> bool {
        self.history.push(self.p[WINDOW], input) >= self.p[THRESHOLD]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(n: u32, dv: f32) -> SensingInput {
        SensingInput::at(n, 1e-4, 0.0, dv, 0.0)
    }

    #[test]
    fn exact_window_returns_the_difference_w_samples_apart() {
        let mut h = DvHistory::new();
        // W = 10 samples; dv = n^2 (any sequence).
        for n in 0..100u32 {
            let w = h.push(1e-3, &input(n, (n * n) as f32));
            let old = n.checked_sub(10).map_or(0, |m| m * m);
            assert_eq!(w, (n * n - old) as f32, "step {n}");
        }
        assert_eq!(h.span_steps(), 10);
    }

    #[test]
    fn decimated_window_interpolates_between_stored_samples() {
        let mut h = DvHistory::new();
        // 100 ms at 10 kHz = 1000 samples: stride 4, span 1000.
        for n in 0..3000u32 {
            // dv linear in n: the interpolation is exact (to rounding).
            let w = h.push(0.1, &input(n, n as f32 * 1e-3));
            let expected = if n < 1000 { n as f32 * 1e-3 } else { 1.0 };
            assert!((w - expected).abs() < 1e-3, "step {n}: {w}");
        }
        assert_eq!((h.stride.get(), h.span), (4, 1000));
    }

    #[test]
    fn skipped_steps_are_filled_linearly() {
        let mut h = DvHistory::new();
        // Inputs every 7 steps of dv = 0.01 n: the window of 20 steps still
        // sees 0.2 m/s once past its length.
        for n in (0..500u32).step_by(7) {
            let w = h.push(2e-3, &input(n, n as f32 * 0.01));
            let expected = (n.min(20)) as f32 * 0.01;
            assert!((w - expected).abs() < 1e-4, "step {n}: {w}");
        }
    }

    #[test]
    fn a_gap_longer_than_the_ring_leaves_no_stale_sample_in_the_window() {
        let mut h = DvHistory::new();
        h.push(1e-3, &input(0, 0.0));
        h.push(1e-3, &input(5, 5.0));
        // A gap to step 10_000 with dv linear: the window is 10 steps of 1.
        let w = h.push(1e-3, &input(10_000, 10_000.0));
        assert!((w - 10.0).abs() < 1e-2, "{w}");
    }

    #[test]
    fn non_finite_periods_and_values_do_not_panic() {
        let mut h = DvHistory::new();
        for p in [f32::NAN, f32::INFINITY, 0.0, -1.0, 1e-30] {
            let mut i = input(3, f32::NAN);
            i.period_s = p;
            let _ = h.push(0.01, &i);
            i.step = u32::MAX;
            let _ = h.push(0.01, &i);
            h.reset();
        }
    }
}

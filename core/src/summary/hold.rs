//! The first-order-hold kinematics of a sampled pulse at each sample and at
//! any time inside the record, in `f64`: the same rule as the summary's
//! (module docs of [`super`]), for callers that need `dv(t)`, the time the
//! travel reaches a clearance, or the whole `dv` and `s` traces (the host's
//! contact velocity, its `check --closed-form` reference, the model fits).

use super::segment::{Segment, crossing_in, time_of};
use crate::config::SignConvention;

/// The kinematics at one sample, SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HoldState {
    /// Velocity change `dv`, m/s (positive: the occupant moves forward
    /// relative to the vehicle).
    pub delta_v_mps: f64,
    /// Unbelted occupant travel relative to the vehicle (sled displacement
    /// `s`), m, positive forward.
    pub travel_m: f64,
}

/// The [`HoldState`] at every sample of `samples` (m/s^2 in `sign`'s
/// convention, period `period_s` s, time zero at index 0), starting from
/// rest at sample 0: `dv_b = dv_a + h (d_a + d_b) / 2`,
/// `s_b = s_a + h dv_a + h^2 (2 d_a + d_b) / 6`. Yields one state per
/// sample (none for an empty slice).
pub fn hold_states<S: Copy + Into<f64>>(
    samples: &[S],
    sign: SignConvention,
    period_s: f64,
) -> HoldStates<'_, S> {
    HoldStates {
        samples,
        negate: sign == SignConvention::SaeJ211,
        h: period_s,
        next: 0,
        state: HoldState::default(),
    }
}

/// Iterator of [`hold_states`].
#[derive(Clone, Debug)]
pub struct HoldStates<'a, S> {
    samples: &'a [S],
    negate: bool,
    h: f64,
    next: usize,
    state: HoldState,
}

impl<S: Copy + Into<f64>> HoldStates<'_, S> {
    fn decel(&self, k: usize) -> f64 {
        let x: f64 = self.samples[k].into();
        if self.negate { -x } else { x }
    }
}

impl<S: Copy + Into<f64>> Iterator for HoldStates<'_, S> {
    type Item = HoldState;

    fn next(&mut self) -> Option<HoldState> {
        let k = self.next;
        if k >= self.samples.len() {
            return None;
        }
        if k > 0 {
            let (d_a, d_b, h) = (self.decel(k - 1), self.decel(k), self.h);
            let dv_a = self.state.delta_v_mps;
            self.state.travel_m += h * dv_a + h * h * (2.0 * d_a + d_b) / 6.0;
            self.state.delta_v_mps = dv_a + 0.5 * h * (d_a + d_b);
        }
        self.next = k + 1;
        Some(self.state)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.samples.len().saturating_sub(self.next);
        (n, Some(n))
    }
}

impl<S: Copy + Into<f64>> ExactSizeIterator for HoldStates<'_, S> {}

/// The velocity change `dv(t)`, m/s, at time `t_s` (s from sample 0) on
/// the first-order hold of `samples` (m/s^2 in `sign`'s convention, period
/// `period_s` s): exact inside a segment, `dv_a + d_a tau + (d_b - d_a)
/// tau^2 / (2 h)`. Past the last sample the hold is flat, up to one period;
/// `None` before time zero or beyond that.
pub fn delta_v_at<S: Copy + Into<f64>>(
    samples: &[S],
    sign: SignConvention,
    period_s: f64,
    t_s: f64,
) -> Option<f64> {
    let k = libm::floor(t_s / period_s);
    if !(t_s >= 0.0 && k < samples.len() as f64) {
        return None;
    }
    let k = k as usize;
    let states = hold_states(&samples[..=k], sign, period_s);
    let at_k = states.last()?;
    let d_a = decel(samples[k], sign);
    let d_b = samples.get(k + 1).map_or(d_a, |&x| decel(x, sign));
    let seg = Segment {
        dv_a: at_k.delta_v_mps,
        s_a: at_k.travel_m,
        d_a,
        d_b,
        h: period_s,
        inv_h: 1.0 / period_s,
    };
    Some(seg.dv(t_s - k as f64 * period_s))
}

/// A sample as a deceleration, m/s^2 (positive slowing): negated under
/// SAE J211.
fn decel<S: Into<f64>>(x: S, sign: SignConvention) -> f64 {
    let x: f64 = x.into();
    if sign == SignConvention::SaeJ211 {
        -x
    } else {
        x
    }
}

/// The first time, s from sample 0, at which the unbelted occupant's travel
/// `s` on the first-order hold of `samples` (m/s^2 in `sign`'s convention,
/// period `period_s` s, from rest at sample 0) reaches `travel_m` (m,
/// positive): found by the running states of [`hold_states`], then solved
/// in `f64` on the segment's exact cubic `s_a + dv_a tau + tau^2 (d_a / 2 +
/// tau (d_b - d_a) / (6 h))`. `None` when the record ends first. This is
/// the reference the streaming `f32` crossing is judged against.
pub fn time_to_travel<S: Copy + Into<f64>>(
    samples: &[S],
    sign: SignConvention,
    period_s: f64,
    travel_m: f64,
) -> Option<f64> {
    let mut states = hold_states(samples, sign, period_s);
    let mut a = states.next()?;
    for ((k, w), b) in samples.windows(2).enumerate().zip(states) {
        if b.travel_m >= travel_m {
            let seg = Segment {
                dv_a: a.delta_v_mps,
                s_a: a.travel_m,
                d_a: decel(w[0], sign),
                d_b: decel(w[1], sign),
                h: period_s,
                inv_h: 1.0 / period_s,
            };
            let tau = crossing_in(|tau| seg.s(tau) - travel_m, 0.0, period_s);
            return Some(time_of(k, period_s) + tau);
        }
        a = b;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A constant deceleration `A`: `dv = A t`, `s = A t^2 / 2` exactly on
    /// the hold.
    #[test]
    fn constant_deceleration_closed_form() {
        let (a, h) = (100.0_f64, 1.0e-3);
        let samples = [-a; 11];
        let states = hold_states(&samples, SignConvention::SaeJ211, h);
        assert_eq!(states.len(), 11);
        for (k, st) in states.enumerate() {
            let t = k as f64 * h;
            assert!((st.delta_v_mps - a * t).abs() < 1e-12);
            assert!((st.travel_m - 0.5 * a * t * t).abs() < 1e-12);
        }
        let t = 4.5e-3;
        let dv = delta_v_at(&samples, SignConvention::SaeJ211, h, t).unwrap();
        assert!((dv - a * t).abs() < 1e-12);
        assert_eq!(
            delta_v_at(&samples, SignConvention::SaeJ211, h, -1e-6),
            None
        );
        assert_eq!(
            delta_v_at(&samples, SignConvention::SaeJ211, h, 11.0e-3),
            None
        );
    }

    /// The crossing of a constant deceleration `A` is `sqrt(2 delta / A)`,
    /// between samples too; a ramp `d = J t` crosses at
    /// `(6 delta / J)^(1/3)`; a record that ends first gives `None`.
    #[test]
    fn time_to_travel_closed_forms() {
        let (a, h) = (200.0_f64, 1.0e-4);
        let samples = [-a; 1001];
        for delta in [1.0e-6, 0.0123, 0.05, 0.127] {
            let t = time_to_travel(&samples, SignConvention::SaeJ211, h, delta).unwrap();
            let want = libm::sqrt(2.0 * delta / a);
            assert!((t - want).abs() < 1e-12, "{delta}: {t} vs {want}");
        }
        assert_eq!(
            time_to_travel(&samples, SignConvention::SaeJ211, h, 1.5),
            None
        );
        let j = 2.0e5_f64;
        let ramp: [f64; 1001] = core::array::from_fn(|k| j * k as f64 * h);
        for delta in [0.001, 0.0254, 0.127] {
            let t = time_to_travel(&ramp, SignConvention::DecelerationPositive, h, delta).unwrap();
            let want = libm::cbrt(6.0 * delta / j);
            assert!((t - want).abs() < 1e-12, "{delta}: {t} vs {want}");
        }
        let empty: [f64; 0] = [];
        assert_eq!(
            time_to_travel(&empty, SignConvention::SaeJ211, h, 0.1),
            None
        );
    }

    /// A ramp `d = J t` sampled at its corners: `dv = J t^2 / 2` at any
    /// time, inside a segment too.
    #[test]
    fn ramp_is_exact_between_samples() {
        let (j, h) = (2.0e5_f64, 1.0e-4);
        let samples: [f64; 21] = core::array::from_fn(|k| j * k as f64 * h);
        for t in [0.0, 0.35e-4, 7.25e-4, 1.999e-3] {
            let dv = delta_v_at(&samples, SignConvention::DecelerationPositive, h, t).unwrap();
            assert!((dv - 0.5 * j * t * t).abs() < 1e-12, "t {t}: {dv}");
        }
    }
}

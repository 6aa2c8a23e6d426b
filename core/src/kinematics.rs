//! Streaming double integration of the deceleration.
//!
//! Between two samples the deceleration is taken as linear in time (the
//! first-order hold of the samples), and each quantity is integrated exactly
//! over that segment of length `h` from `d_a` to `d_b`:
//!
//! ```text
//! dv(tau) = dv_a + d_a tau + (d_b - d_a) tau^2 / (2 h)
//! s(tau)  = s_a + dv_a tau + d_a tau^2 / 2 + (d_b - d_a) tau^3 / (6 h)
//! ```
//!
//! so `dv_b = dv_a + h (d_a + d_b) / 2` (the trapezoid rule) and
//! `s_b = s_a + h dv_a + h^2 (2 d_a + d_b) / 6`. The rule is exact for any
//! piecewise-linear pulse sampled at its corners; for a smooth pulse its error
//! is `O(h^2)` over a fixed duration: at most `t h^2 max|d''| / 12` in `dv`
//! (m/s) and, integrating that, `t^2 h^2 max|d''| / 24` in `s` (m), at time
//! `t` from the start (s), for a sample period `h` (s) and `d''` in m/s^4.
//! The vehicle displacement is not integrated: it follows from the travel as
//! `x = v0 t - s` (docs/method.md section 2), computed when it is asked for
//! ([`crate::Evaluator::vehicle_displacement`]); an ECU, which does not know
//! `v0`, spends nothing on it.

/// Occupant and vehicle kinematics since time zero, SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
// Field order matters for speed: with `delta_v` and `travel` side by side
// the optimiser packs their two updates into one vector add, which chains
// the velocity update behind the travel increment (measured on x86-64: 26.0
// against 18.3 us for 6000 samples in one criterion run); `decel` between
// them keeps them apart.
pub struct Kinematics {
    /// Velocity change `dv`, m/s: the occupant's speed relative to the
    /// vehicle interior (positive forward, toward the bag).
    pub delta_v: f32,
    /// Deceleration at the last sample, m/s^2 (positive = slowing down).
    pub decel: f32,
    /// Unbelted occupant free-flight travel relative to the vehicle (the sled
    /// displacement `s`), m, positive forward.
    pub travel: f32,
}

/// One integration segment, with the coefficients the crossing solve needs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Segment {
    pub s_a: f32,
    pub dv_a: f32,
    pub d_a: f32,
    pub d_b: f32,
    pub h: f32,
}

impl Segment {
    /// Travel at `tau` into the segment, m, for deceleration slope `slope`.
    #[inline]
    fn travel_at(&self, tau: f32, slope: f32) -> f32 {
        self.s_a + tau * (self.dv_a + tau * (0.5 * self.d_a + tau * (slope * (1.0 / 6.0))))
    }

    /// Travel rate (`dv`) at `tau` into the segment, m/s.
    #[inline]
    pub(crate) fn rate_at(&self, tau: f32, slope: f32) -> f32 {
        self.dv_a + tau * (self.d_a + 0.5 * tau * slope)
    }

    /// The first `tau` in `[0, h]` with `travel_at(tau) = target`, given
    /// `travel_at(0) < target <= travel_at(h)`: a bracketed Newton solve
    /// (bisection where a Newton step leaves the bracket), at most
    /// [`CROSSING_ITERATIONS`] iterations. Error below `h * 2^-20` for the
    /// segments of any pulse with `|d| < 10^4 g`.
    pub fn crossing(&self, target: f32, s_b: f32) -> f32 {
        let slope = (self.d_b - self.d_a) / self.h;
        let mut lo = 0.0_f32;
        let mut hi = self.h;
        let span = s_b - self.s_a;
        // Start from linear interpolation of the travel.
        let mut tau = if span > 0.0 {
            self.h * ((target - self.s_a) / span)
        } else {
            self.h
        };
        for _ in 0..CROSSING_ITERATIONS {
            let f = self.travel_at(tau, slope) - target;
            if f == 0.0 {
                // The root itself: a bisection from here would leave it.
                break;
            }
            if f < 0.0 {
                lo = tau;
            } else {
                hi = tau;
            }
            let fp = self.rate_at(tau, slope);
            let newton = tau - f / fp;
            // The closed bracket: near the root, rounding can put the
            // Newton step exactly on an end, which is still the best value.
            tau = if newton >= lo && newton <= hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
        }
        // `max`/`min`, not `clamp`: `clamp` has a panic path for a NaN bound.
        if tau.is_finite() {
            tau.max(0.0).min(self.h)
        } else {
            self.h
        }
    }
}

/// Iterations of the crossing solve.
pub const CROSSING_ITERATIONS: usize = 6;

impl Kinematics {
    /// State at time zero with the first sample's deceleration, m/s^2.
    pub const fn at_rest(decel: f32) -> Self {
        Self {
            delta_v: 0.0,
            travel: 0.0,
            decel,
        }
    }

    /// Advances over a segment of length `h` s to a deceleration `d_b`
    /// m/s^2; returns the segment for a crossing solve.
    #[inline(always)]
    pub(crate) fn advance(&mut self, d_b: f32, h: f32) -> Segment {
        let d_a = self.decel;
        let seg = Segment {
            s_a: self.travel,
            dv_a: self.delta_v,
            d_a,
            d_b,
            h,
        };
        // Closed-form segment integrals (module docs).
        // Written so that everything that depends on `h` alone (`h^2 / 6`,
        // `h / 2`) is one loop-invariant factor in a block of samples.
        let ds = (2.0 * d_a + d_b) * (h * h * (1.0 / 6.0));
        let dv_a = self.delta_v;
        self.travel += h * dv_a + ds;
        self.delta_v = dv_a + (d_a + d_b) * (0.5 * h);
        self.decel = d_b;
        seg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A segment whose linear first guess is the root to the last bit: the
    /// solve kept bisecting away from it (to 1.6 us off, `h / 64`) before
    /// it stopped at an exact zero.
    #[test]
    fn crossing_keeps_an_exact_first_guess() {
        let seg = Segment {
            s_a: 0.248_760_9,
            dv_a: 19.229_49,
            d_a: 800.983_8,
            d_b: 1_428.530_6,
            h: 1.0e-4,
        };
        let (target, s_b) = (0.250_684_98_f32, 0.250_688_88_f32);
        let tau = seg.crossing(target, s_b);
        let slope = (seg.d_b - seg.d_a) / seg.h;
        // Travel at the solved time within a few ulps of the target (the
        // rate is 19.3 m/s, so 1e-6 m is 5e-8 s).
        assert!((seg.travel_at(tau, slope) - target).abs() < 1.0e-6, "{tau}");
        assert!((tau - 9.979_75e-5).abs() < 1.0e-9, "{tau}");
    }
}

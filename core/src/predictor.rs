//! The reference predictive fire algorithm.
//!
//! At every step of an event it asks: if the pulse went on as it is going,
//! would the occupant reach the clearance `delta` within one inflation time
//! `T_f` from now? It projects the travel over `T_f` by a Taylor expansion of
//! the present kinematics at time `t` from time zero:
//!
//! ```text
//! s_pred = s + dv T_f + d T_f^2 / 2 + j T_f^3 / 6,   j = max(0, 2 (d t - dv) / t^2)
//! ```
//!
//! `j` is the deceleration slope of the ramp from time zero that has the same
//! present deceleration `d` and velocity change `dv` (exact for a ramp: there
//! `dv = d t / 2`). It needs no history, no filter state and no division:
//! the test `s_pred >= delta` is evaluated multiplied through by `t^2 > 0`.
//! A falling deceleration gives `d t < dv` and is projected as constant,
//! which errs early; a rising one is extrapolated along its mean slope.
//!
//! Fire is required for `delta` at the first step where `s_pred >= delta` (or
//! `s >= delta`), provided the velocity change so far is at least the fire
//! gate. The gate keeps the algorithm quiet in events too mild to need a bag:
//! a pulse whose total velocity change is at or below the gate never flags,
//! since `dv` only grows while the vehicle decelerates. It is also what makes
//! the flag late for mild must-fire pulses, whose RTTF comes before their
//! velocity change reaches the gate: docs/core.md's timing table measures it.

/// The two terms of the projection, multiplied by `t^2`: fire is required
/// for a clearance `delta` when `base + rise >= t2 * delta`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Projection {
    /// `t^2 (s + dv T_f + d T_f^2 / 2)`, m s^2.
    pub base: f32,
    /// `t^2 j T_f^3 / 6 = T_f^3 max(0, d t - dv) / 3`, m s^2.
    pub rise: f32,
    /// `t^2`, s^2.
    pub t2: f32,
}

/// The factors of the projection that depend on the inflation time alone,
/// computed once (a streaming evaluator keeps them with its configuration).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Horizon {
    /// `T_f`, s.
    pub tf: f32,
    /// `T_f^3 / 3`, s^3.
    pub rise: f32,
}

impl Horizon {
    /// The factors for an inflation time `tf` (s).
    pub const fn new(tf: f32) -> Self {
        Self {
            tf,
            rise: tf * tf * tf * (1.0 / 3.0),
        }
    }
}

impl Projection {
    /// Projection from travel `s` (m), velocity change `dv` (m/s),
    /// deceleration `d` (m/s^2) at time `t` (s) over inflation time `tf` (s).
    #[inline(always)]
    pub fn new(s: f32, dv: f32, d: f32, t: f32, tf: f32) -> Self {
        Self::over(s, dv, d, t, Horizon::new(tf))
    }

    /// [`Self::new`] with the inflation time's factors `h` already formed
    /// (the same roundings).
    #[inline(always)]
    pub fn over(s: f32, dv: f32, d: f32, t: f32, h: Horizon) -> Self {
        let t2 = t * t;
        let base = t2 * (s + h.tf * (dv + 0.5 * h.tf * d));
        let lead = d * t - dv;
        // `max(0)` without `f32::max`'s NaN handling: a NaN lead (never
        // produced from finite state) would count as no rise.
        let rise = h.rise * if lead > 0.0 { lead } else { 0.0 };
        Self { base, rise, t2 }
    }

    /// Whether the projected travel reaches `delta` (m).
    #[inline(always)]
    pub fn reaches(&self, delta: f32) -> bool {
        self.base + self.rise >= self.t2 * delta
    }
}

//! The restrained occupant streamed on any pulse (docs/method.md section 5.1).
//!
//! The occupant, of unit mass, moves relative to the vehicle by its travel
//! `s` (m, positive forward, toward the restraint) at the rate `u = s'`
//! (m/s). The restraint has slack `delta` (m, free travel) and then acts as
//! a linear spring of natural frequency `f` (Hz, `w = 2 pi f`) with a
//! parallel damper of ratio `zeta`, which only pulls (tension only: belt,
//! bag). With `x = s - delta` the restraint deflection and `d(t)` the vehicle
//! deceleration (m/s^2, positive slowing):
//!
//! ```text
//! free flight:  s'' = d(t)
//! in contact:   x'' + 2 zeta w x' + w^2 x = d(t)
//! a_o = w^2 x + 2 zeta w x'   (in contact; 0 in free flight)
//! ```
//!
//! `a_o` is the restraint's pull per unit mass: the occupant's deceleration,
//! the model's estimate of the chest x deceleration (m/s^2, positive slowing).
//! Contact begins when `x` reaches 0 moving forward (or, with damping after
//! an unloading at `x > 0`, when `a_o` rises through 0 while `x > 0`); it ends
//! when `a_o` falls to 0 (the restraint would have to push). With `zeta = 0`
//! both are `x = 0`, `ridedown.rs`'s model.
//!
//! **Exact step.** Between samples the core holds `d` linear in time (the
//! first-order hold of [`crate::kinematics`]). Free flight is the core's
//! exact cubic (`Kinematics::advance`, the same code). In contact, with
//! `z = [x, u]`, `A = [[0, 1], [-w^2, -2 zeta w]]`, `b = [0, 1]` and `d` going from `d_a`
//! to `d_b` over a length `tau`:
//!
//! ```text
//! z(tau) = Phi z(0) + Gamma0 d_a + Gamma1 (d_b - d_a)
//! Phi    = exp(A tau)
//! Gamma0 = integral_0^tau exp(A r) b dr
//! Gamma1 = (1/tau) integral_0^tau exp(A r) b (tau - r) dr
//! ```
//!
//! [`Transition::over`] computes the three by scaling and squaring the
//! Taylor series of the augmented exponential (the docs of
//! [`Transition`]); [`RestrainedOccupant::new`] does it once, in `f64`, for
//! the sample period, and rounds to `f32`. A step that stays in one mode is
//! then one 2x2 product and two scaled vectors.
//!
//! **Switches inside a step.** The instant the slack is taken up is the free
//! flight cubic's crossing of `delta` (the crossing solve of
//! [`crate::kinematics`], as the core solves a clearance); the instant of unloading is the root of `a_o` on the
//! exact contact motion, by [`bracketed_root`]; a re-contact at `x > 0` the
//! root of `a_o` on the cubic. The rest of the step is integrated in the new
//! mode from that instant with the transition of the remaining length,
//! evaluated in `f32` (at most [`MAX_SWITCHES`] switches a step; a contact
//! shorter than a step, that starts and ends between two samples, is not
//! seen). The crossing of each clearance by the belted travel is solved the
//! same way, on the mode's exact motion.
//!
//! **Ridedown efficiency.** `eta = integral a_o v dt / (v0^2 / 2)`, with the
//! vehicle velocity `v = v0 - dv` taken as 0 once the vehicle has stopped
//! (`dv >= v0`, as `ridedown.rs` integrates to `tm`), is accumulated by the
//! trapezoid rule over every sub-step (error `O(h^2)`), when `v0` is known.
//!
//! **Gaps.** [`RestrainedOccupant::hold`] advances over lost samples with
//! the last deceleration held, one segment as the evaluator integrates a
//! reported gap, switches and crossings solved inside it as in a step (the
//! transition of a gap's length is computed in `f64`, whose squarings stay
//! bounded however long the gap).
//!
//! **Faults.** The type never panics and its state stays finite for any
//! number of steps of any input: a non-finite deceleration is held as the
//! last one and a finite one is clipped to [`MAX_DECEL_MPS2`], as the
//! evaluator conditions its samples (the evaluator counts the faults; this
//! type does not). Every root solve is bracketed and bounded; a solve that
//! fails (rounding at a bracket's end) takes the end of the bracket.

use crate::evaluator::MAX_DECEL_MPS2;
use crate::kinematics::{Kinematics, Segment};
use crate::solve::bracketed_root;
use nalgebra::{Matrix2, RealField, Vector2};

/// Lowest accepted restraint natural frequency, Hz.
pub const MIN_FREQUENCY_HZ: f32 = 0.5;
/// Highest accepted restraint natural frequency, Hz: with the core's
/// longest sample period (1 ms), `w h <= 0.63`.
pub const MAX_FREQUENCY_HZ: f32 = 100.0;
/// Damping ratios accepted are `0 <= zeta <` this (over-damped up to 2;
/// belts and bags are under-damped, `zeta` about 0.1 to 0.5).
pub const MAX_DAMPING: f32 = 2.0;
/// Largest accepted finite slack, m (`+inf` is accepted too: free flight).
pub const MAX_SLACK_M: f32 = 1.0e3;
/// Largest accepted clearance, m (as [`crate::Config`]).
pub const MAX_CLEARANCE_M: f32 = 10.0;
/// Largest accepted impact speed, m/s.
pub const MAX_IMPACT_SPEED_MPS: f32 = 1.0e3;
/// Most mode switches (contact, unloading) solved inside one step; the rest
/// of a step after the last one is integrated in the mode it left.
pub const MAX_SWITCHES: usize = 4;

/// Why a restrained occupant could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OccupantError {
    /// Slack NaN, negative, or finite above [`MAX_SLACK_M`].
    Slack,
    /// Frequency not finite or outside [`MIN_FREQUENCY_HZ`]..=[`MAX_FREQUENCY_HZ`].
    Frequency,
    /// Damping ratio not finite or outside `0..`[`MAX_DAMPING`].
    Damping,
    /// Sample period not finite or outside 10 us..=1 ms (as [`crate::Config`]).
    SamplePeriod,
    /// More clearances than the occupant holds, or one not finite, positive
    /// and at most [`MAX_CLEARANCE_M`].
    Clearance,
    /// Impact speed not finite or outside `0..=`[`MAX_IMPACT_SPEED_MPS`].
    ImpactSpeed,
}

impl OccupantError {
    /// What is wrong, in words: the one text of each error, which
    /// [`Display`](core::fmt::Display) writes and
    /// [`crate::ConfigError::message`] returns for the restraint's errors
    /// (a `const fn`, as that one is).
    pub const fn message(self) -> &'static str {
        match self {
            OccupantError::Slack => {
                "restraint slack must be 0 to 1000 m, or infinite (free flight)"
            }
            OccupantError::Frequency => "restraint frequency must be finite, 0.5 to 100 Hz",
            OccupantError::Damping => {
                "restraint damping ratio must be finite, at least 0 and below 2"
            }
            OccupantError::SamplePeriod => "sample period must be 10 us to 1 ms (100 kHz to 1 kHz)",
            OccupantError::Clearance => {
                "each clearance must be finite, positive and at most 10 m, and no more than the occupant holds"
            }
            OccupantError::ImpactSpeed => "impact speed must be finite, 0 to 1000 m/s",
        }
    }
}

impl core::fmt::Display for OccupantError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.message())
    }
}

impl core::error::Error for OccupantError {}

/// A tension-only linear restraint: slack, natural frequency, damping ratio.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Restraint {
    slack_m: f32,
    frequency_hz: f32,
    damping: f32,
}

impl Restraint {
    /// A restraint with slack `slack_m` (m, `0..=`[`MAX_SLACK_M`], or
    /// `+inf` for free flight), natural frequency `frequency_hz`
    /// ([`MIN_FREQUENCY_HZ`]..=[`MAX_FREQUENCY_HZ`]) and damping ratio
    /// `damping` (`0 <= zeta <` [`MAX_DAMPING`]; 0 is undamped).
    ///
    /// ```
    /// use rttf_core::occupant::{OccupantError, Restraint};
    /// assert!(Restraint::new(0.0, 7.8, 0.0).is_ok());
    /// assert_eq!(Restraint::new(-0.01, 7.8, 0.0), Err(OccupantError::Slack));
    /// assert_eq!(Restraint::new(0.0, 200.0, 0.0), Err(OccupantError::Frequency));
    /// ```
    pub fn new(slack_m: f32, frequency_hz: f32, damping: f32) -> Result<Self, OccupantError> {
        if !(slack_m >= 0.0 && (slack_m <= MAX_SLACK_M || slack_m == f32::INFINITY)) {
            return Err(OccupantError::Slack);
        }
        if !(frequency_hz.is_finite()
            && (MIN_FREQUENCY_HZ..=MAX_FREQUENCY_HZ).contains(&frequency_hz))
        {
            return Err(OccupantError::Frequency);
        }
        if !(0.0..MAX_DAMPING).contains(&damping) {
            return Err(OccupantError::Damping);
        }
        Ok(Self {
            slack_m,
            frequency_hz,
            damping,
        })
    }

    /// No restraint: infinite slack, the unbelted occupant in free flight.
    pub const FREE_FLIGHT: Self = Self {
        slack_m: f32::INFINITY,
        frequency_hz: 10.0,
        damping: 0.0,
    };

    /// Slack, m.
    pub fn slack_m(&self) -> f32 {
        self.slack_m
    }

    /// Natural frequency, Hz.
    pub fn frequency_hz(&self) -> f32 {
        self.frequency_hz
    }

    /// Damping ratio.
    pub fn damping(&self) -> f32 {
        self.damping
    }
}

/// Degree of the Taylor polynomial of the scaled exponential in `f64`
/// (truncation below `0.5^15 / 15! = 2.3e-17` relative).
const DEGREE_F64: usize = 14;
/// Degree in `f32` (truncation below `0.5^11 / 11! = 1.2e-11` relative).
const DEGREE_F32: usize = 10;
/// Most halvings of the length before the series (a length far beyond any
/// step gives a bounded, if inexact, result).
const MAX_SQUARINGS: u32 = 64;

/// The exact transition of the contact motion over one length `tau` (module
/// docs): `z(tau) = phi z(0) + gamma0 d_a + gamma1 (d_b - d_a)`.
///
/// Computed by scaling and squaring: `tau` is halved `j` times until
/// `(w + 2 zeta w) tau / 2^j <= 1/2` (a bound on `A`'s norm in the balanced
/// coordinates `[w x, u]`), the series
/// `Phi = sum P_k`, `Gamma0 = sum P_k b tau / (k + 1)`,
/// `R = sum P_k b tau^2 / ((k + 1)(k + 2))` with `P_k = (A tau)^k / k!` is
/// summed, and the augmented matrix `[[Phi, Gamma0, R], [0, 1, tau],
/// [0, 0, 1]]` (the exponential of `[[A, b, 0], [0, 0, 1], [0, 0, 0]] tau`)
/// is squared `j` times: `Phi <- Phi^2`, `Gamma0 <- Phi Gamma0 + Gamma0`,
/// `R <- Phi R + Gamma0 tau + R`, `tau <- 2 tau`. Then `Gamma1 = R / tau`.
/// No subtraction cancels at small `tau`, and there is no case split on the
/// damping (under-, critically, over-damped alike).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition<T: RealField + Copy> {
    /// `exp(A tau)`.
    pub phi: Matrix2<T>,
    /// Response to a constant unit deceleration: `[m, m/s]` per m/s^2.
    pub gamma0: Vector2<T>,
    /// Response to a unit rise of the deceleration over the length.
    pub gamma1: Vector2<T>,
}

impl<T: RealField + Copy> Transition<T> {
    /// The transition over `tau` (s, `>= 0`) for `w2 = w^2` (1/s^2) and
    /// `c = 2 zeta w` (1/s); `degree` terms of the series (type docs).
    fn series(w2: T, c: T, tau: T, degree: usize) -> Self {
        let zero = T::zero();
        let one = T::one();
        let half: T = nalgebra::convert(0.5);
        let a = Matrix2::new(zero, one, -w2, -c);
        let norm = (w2.sqrt() + c) * tau;
        let mut theta = tau;
        let mut n = norm;
        let mut squarings = 0;
        while n > half && squarings < MAX_SQUARINGS {
            n *= half;
            theta *= half;
            squarings += 1;
        }
        let mut p = Matrix2::identity();
        let mut phi = Matrix2::zeros();
        let mut g0 = Vector2::zeros();
        let mut r = Vector2::zeros();
        for k in 0..=degree {
            let k1: T = nalgebra::convert((k + 1) as f64);
            let k2: T = nalgebra::convert((k + 2) as f64);
            phi += p;
            let col = Vector2::new(p.m12, p.m22);
            g0 += col * (theta / k1);
            r += col * (theta * theta / (k1 * k2));
            p = a * p * (theta / k1);
        }
        for _ in 0..squarings {
            r = phi * r + g0 * theta + r;
            g0 = phi * g0 + g0;
            phi *= phi;
            theta += theta;
        }
        let gamma1 = if tau > zero {
            r / tau
        } else {
            Vector2::zeros()
        };
        Self {
            phi,
            gamma0: g0,
            gamma1,
        }
    }

    /// The state `[x, u]` after the length from `z`, the deceleration
    /// going linearly from `d_a` to `d_b` (m/s^2).
    #[inline(always)]
    pub fn apply(&self, z: Vector2<T>, d_a: T, d_b: T) -> Vector2<T> {
        // Entry by entry, in the order of `phi * z + gamma0 * d_a +
        // gamma1 * (d_b - d_a)` (the same roundings): nalgebra's product
        // goes through a buffer and loops on the target (Cortex-M4F,
        // `opt-level = "s"`), three times the instructions of the step.
        let (p, dd) = (&self.phi, d_b - d_a);
        Vector2::new(
            p.m11 * z.x + p.m12 * z.y + self.gamma0.x * d_a + self.gamma1.x * dd,
            p.m21 * z.x + p.m22 * z.y + self.gamma0.y * d_a + self.gamma1.y * dd,
        )
    }
}

impl Transition<f64> {
    /// The transition over `tau_s` (s) of a restraint of natural frequency
    /// `frequency_hz` and damping ratio `damping`, in `f64` (type docs).
    ///
    /// ```
    /// use rttf_core::occupant::Transition;
    /// // Undamped: Phi = [[cos wt, sin wt / w], [-w sin wt, cos wt]].
    /// let (f, t) = (8.0, 0.01);
    /// let w = 2.0 * core::f64::consts::PI * f;
    /// let tr = Transition::over(f, 0.0, t);
    /// assert!((tr.phi.m11 - (w * t).cos()).abs() < 1e-15);
    /// assert!((tr.phi.m12 - (w * t).sin() / w).abs() < 1e-15);
    /// ```
    pub fn over(frequency_hz: f64, damping: f64, tau_s: f64) -> Self {
        let w = core::f64::consts::TAU * frequency_hz;
        Self::series(w * w, 2.0 * damping * w, tau_s, DEGREE_F64)
    }

    /// Rounded to `f32`.
    fn to_f32(self) -> Transition<f32> {
        Transition {
            phi: self.phi.map(|x| x as f32),
            gamma0: self.gamma0.map(|x| x as f32),
            gamma1: self.gamma1.map(|x| x as f32),
        }
    }
}

/// Where one clearance was reached by the belted travel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OccupantCrossing {
    /// The clearance, m.
    pub clearance_m: f32,
    /// Time the belted travel reached it, s from time zero; `None` while not
    /// reached. The RTTF is this less the inflation time.
    pub t_s: Option<f32>,
    /// Occupant velocity relative to the vehicle then, m/s (the speed it
    /// meets the deployed bag at).
    pub velocity_mps: Option<f32>,
}

/// A value and the time it was reached.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timed {
    /// The value (unit of the accessor).
    pub value: f32,
    /// Time from time zero, s.
    pub t_s: f32,
}

/// The restrained occupant streamed on the vehicle deceleration, for up to
/// `N` clearances (`N` at most 8). Module docs for the model, the exact
/// step and the fault rule. O(1) time and fixed memory a step, no
/// allocation, no panic.
///
/// ```
/// use rttf_core::occupant::{Restraint, RestrainedOccupant};
/// // A 20 g square wave at 10 kHz, 0.05 m slack, an 8 Hz belt, 15 m/s.
/// let r = Restraint::new(0.05, 8.0, 0.0).unwrap();
/// let mut occ = RestrainedOccupant::<1>::new(&r, 1.0e-4, &[0.127], Some(15.0)).unwrap();
/// let a = 20.0 * 9.80665;
/// occ.reset(a);
/// for _ in 0..1000 {
///     occ.step(a);
/// }
/// // Slack taken up at sqrt(2 delta / A) = 22.58 ms, at A t = 4.429 m/s.
/// let c = occ.contact().unwrap();
/// assert!((c.t_s - 0.022_58).abs() < 1e-5);
/// assert!((c.value - 4.429).abs() < 1e-3);
/// // The belt holds the occupant back: 127 mm is reached later than the
/// // 35.99 ms of free flight.
/// assert!(occ.crossing(0).unwrap().t_s.unwrap() > 0.036);
/// ```
#[derive(Clone, Debug)]
pub struct RestrainedOccupant<const N: usize> {
    // Configuration.
    period: f32,
    slack: f32,
    w2: f32,
    c: f32,
    full: Transition<f32>,
    clearances: [f32; N],
    /// Number of clearances (at most `N <= 8`).
    count: u8,
    /// The impact speed, m/s; `-inf` when unknown (the vehicle speed is
    /// then 0: [`Self::vehicle_speed`]).
    v0: f32,
    has_v0: bool,
    // State.
    kin: Kinematics,
    vehicle_dv: f32,
    in_contact: bool,
    decel: f32,
    step: u32,
    /// Largest occupant deceleration so far, m/s^2, and where: `tau` s
    /// into the step that began at sample `peak_step` (the time is formed
    /// when asked for, as `t_a + tau` was).
    peak_value: f32,
    peak_step: u32,
    peak_tau: f32,
    energy: f32,
    /// `a_o v` at the last sample, W/kg (the trapezoid's left end).
    power: f32,
    /// The first take-up of the slack; `t_s` NaN before (an `Option`
    /// would add a tag: the state is held to the target's RAM budget).
    contact: Timed,
    /// Time of the latest unloading, s; NaN before.
    release: f32,
    reached: u8,
    next_clearance: f32,
    t_cross: [f32; N],
    v_cross: [f32; N],
}

/// No contact yet (`t_s` NaN: every contact time is finite).
const NO_CONTACT: Timed = Timed {
    value: 0.0,
    t_s: f32::NAN,
};

/// Relative tolerance (of the sub-step length) of the root solves.
const ROOT_TOL: f64 = 1.0 / 1_048_576.0;

impl<const N: usize> RestrainedOccupant<N> {
    const CAPACITY_OK: () = assert!(N >= 1 && N <= 8, "an occupant holds 1 to 8 clearances");

    /// An occupant with restraint `restraint`, sample period `period_s`
    /// (s, 10 us to 1 ms), clearances `clearances` (m, at most `N`) and the
    /// impact speed `v0` (m/s) if known (for the ridedown efficiency), at
    /// rest at time zero with a zero deceleration ([`Self::reset`]).
    pub fn new(
        restraint: &Restraint,
        period_s: f32,
        clearances: &[f32],
        v0: Option<f32>,
    ) -> Result<Self, OccupantError> {
        let () = Self::CAPACITY_OK;
        if !(period_s.is_finite() && (1.0e-5..=1.0e-3).contains(&period_s)) {
            return Err(OccupantError::SamplePeriod);
        }
        if clearances.len() > N
            || clearances
                .iter()
                .any(|&c| !(c.is_finite() && c > 0.0 && c <= MAX_CLEARANCE_M))
        {
            return Err(OccupantError::Clearance);
        }
        if let Some(v) = v0
            && !(v.is_finite() && (0.0..=MAX_IMPACT_SPEED_MPS).contains(&v))
        {
            return Err(OccupantError::ImpactSpeed);
        }
        let r = Restraint::new(restraint.slack_m, restraint.frequency_hz, restraint.damping)?;
        let w = core::f64::consts::TAU * f64::from(r.frequency_hz);
        let full = Transition::over(
            f64::from(r.frequency_hz),
            f64::from(r.damping),
            f64::from(period_s),
        )
        .to_f32();
        let mut cl = [0.0; N];
        for (d, s) in cl.iter_mut().zip(clearances) {
            *d = *s;
        }
        let mut occ = Self {
            period: period_s,
            slack: r.slack_m,
            w2: (w * w) as f32,
            c: (2.0 * f64::from(r.damping) * w) as f32,
            full,
            clearances: cl,
            count: clearances.len() as u8,
            v0: v0.unwrap_or(f32::NEG_INFINITY),
            has_v0: v0.is_some(),
            kin: Kinematics::at_rest(0.0),
            vehicle_dv: 0.0,
            in_contact: false,
            decel: 0.0,
            step: 0,
            peak_value: 0.0,
            peak_step: 0,
            peak_tau: 0.0,
            energy: 0.0,
            power: 0.0,
            contact: NO_CONTACT,
            release: f32::NAN,
            reached: 0,
            next_clearance: f32::INFINITY,
            t_cross: [0.0; N],
            v_cross: [0.0; N],
        };
        occ.reset(0.0);
        Ok(occ)
    }

    /// Time zero: at rest relative to the vehicle, no travel, the vehicle
    /// deceleration `decel` (m/s^2) at the first sample (conditioned as a
    /// step's: module docs).
    pub fn reset(&mut self, decel: f32) {
        self.kin = Kinematics::at_rest(condition(decel, 0.0));
        self.vehicle_dv = 0.0;
        self.in_contact = false;
        self.decel = 0.0;
        self.step = 0;
        self.peak_value = 0.0;
        self.peak_step = 0;
        self.peak_tau = 0.0;
        self.energy = 0.0;
        self.power = 0.0;
        self.contact = NO_CONTACT;
        self.release = f32::NAN;
        self.reached = 0;
        self.t_cross = [0.0; N];
        self.v_cross = [0.0; N];
        self.next_clearance = self.lowest_pending();
    }

    /// Advances one sample period to the vehicle deceleration `decel`
    /// (m/s^2, positive slowing; non-finite held, clipped: module docs).
    #[inline]
    pub fn step(&mut self, decel: f32) {
        let d_b = condition(decel, self.kin.decel);
        // The vehicle's velocity change, the core's trapezoid
        // (`Kinematics::advance`'s, the same roundings).
        let dv_b = self.vehicle_dv + (self.kin.decel + d_b) * (0.5 * self.period);
        let _ = self.follow(d_b, dv_b, self.step.saturating_add(1));
    }

    /// [`Self::step`] as the evaluator drives it, with what it has already
    /// computed for the sample: `d_b` conditioned as [`Self::step`] would
    /// (finite, magnitude at most [`MAX_DECEL_MPS2`]: the evaluator's
    /// conditioned sample), `dv_b` the vehicle's velocity change at the
    /// step's end (m/s: the evaluator's own `delta_v`, the same trapezoid
    /// from the same samples) and `step_b` the sample count after the step.
    /// The same state as [`Self::step`] after it, bit for bit. Returns
    /// `false` when no crossing can have been reached (the steady step
    /// below every pending clearance): [`Self::reached_mask`] is as it was.
    #[inline(always)]
    #[must_use]
    pub(crate) fn follow(&mut self, d_b: f32, dv_b: f32, step_b: u32) -> bool {
        if let Some(solved) = self.step_in_mode(d_b, dv_b, step_b) {
            solved
        } else {
            self.advance(d_b, self.period, 1);
            true
        }
    }

    /// The common step: one period that stays in its mode (free flight
    /// that does not reach the restraint, or a contact that stays loaded).
    /// Returns `None`, having changed nothing, when the step switches:
    /// then [`Self::advance`] solves it; else whether a crossing was solved. The same arithmetic as `advance`
    /// on such a step; in free flight `a_o` is 0 at both ends (`decel` and
    /// `power` are 0 since the last switch), so the energy and the peak
    /// are left as they are.
    #[inline(always)]
    fn step_in_mode(&mut self, d_b: f32, dv_b: f32, step_b: u32) -> Option<bool> {
        let h = self.period;
        let d_a = self.kin.decel;
        let solved;
        if self.in_contact {
            let z0 = Vector2::new(self.kin.travel - self.slack, self.kin.delta_v);
            let zb = self.full.apply(z0, d_a, d_b);
            let a_b = self.pull(zb.x, zb.y);
            if !(a_b > 0.0) {
                return None;
            }
            let s_b = zb.x + self.slack;
            solved = s_b >= self.next_clearance;
            if solved {
                let t_a = self.step as f32 * h;
                self.contact_crossings(z0, d_a, d_b, h, s_b, 0.0, t_a);
            }
            // The trapezoid of `a_o v` (module docs): the left end is the
            // last step's right end.
            let power = a_b * self.vehicle_speed(dv_b);
            self.energy += 0.5 * (self.power + power) * h;
            self.power = power;
            if a_b > self.peak_value {
                self.peak_value = a_b;
                self.peak_step = self.step;
                self.peak_tau = h;
            }
            self.kin.travel = s_b;
            self.kin.delta_v = zb.y;
            self.decel = a_b;
        } else {
            let mut kin = self.kin;
            let seg = kin.advance(d_b, h);
            let x_a = seg.s_a - self.slack;
            let x_b = kin.travel - self.slack;
            if x_b > 0.0 && (x_a <= 0.0 || self.pull(x_b, kin.delta_v) > 0.0) {
                return None;
            }
            solved = kin.travel >= self.next_clearance;
            if solved {
                let t_a = self.step as f32 * h;
                self.free_crossings(&seg, kin.travel, 0.0, t_a);
            }
            self.kin.travel = kin.travel;
            self.kin.delta_v = kin.delta_v;
        }
        self.kin.decel = d_b;
        self.vehicle_dv = dv_b;
        self.step = step_b;
        Some(solved)
    }

    /// Advances over `missing` lost samples with the last deceleration
    /// held, as the evaluator does over a reported gap: one segment of
    /// `missing` periods, solved as a step is (contact, unloading and
    /// crossings inside it; the transition of the gap's length in `f64`).
    /// A gap is a fault: over one longer than about half the restraint's
    /// period the travel can cross a level more than once, and the solve
    /// then finds a crossing, not always the first (it is bracketed to the
    /// gap's length `2^-20`, and the state stays finite).
    pub fn hold(&mut self, missing: u32) {
        if missing == 0 {
            return;
        }
        let d = self.kin.decel;
        self.advance(d, self.period * missing as f32, missing);
    }

    /// Advances `n` periods (`h` s) to the deceleration `d_b`: a step that
    /// switches mode, or a gap (out of line: the steady step is
    /// [`Self::step_in_mode`]).
    #[cold]
    #[inline(never)]
    fn advance(&mut self, d_b: f32, h: f32, n: u32) {
        let d_a = self.kin.decel;
        let slope = (d_b - d_a) / h;
        let t_a = self.step as f32 * self.period;
        let dv_a = self.vehicle_dv;
        // Vehicle velocity change at `tau` into the step (the hold's
        // quadratic), for the efficiency.
        let dv_at = |tau: f32| dv_a + tau * (d_a + 0.5 * tau * slope);
        let mut tau = 0.0_f32;
        let mut switches = 0;
        loop {
            let can_switch = switches < MAX_SWITCHES;
            let len = h - tau;
            let da = d_a + slope * tau;
            let a_start = self.decel;
            let v_start = self.vehicle_speed(dv_at(tau));
            let end = if self.in_contact {
                self.contact_phase(tau, len, da, d_b, t_a, can_switch)
            } else {
                self.free_phase(tau, len, da, d_b, t_a, can_switch)
            };
            let v_end = self.vehicle_speed(dv_at(end.tau));
            self.energy += 0.5 * (a_start * v_start + end.decel_before * v_end) * (end.tau - tau);
            self.note_peak(end.decel_before, end.tau);
            self.decel = end.decel_after;
            self.note_peak(end.decel_after, end.tau);
            if !end.switched {
                break;
            }
            switches += 1;
            tau = end.tau;
        }
        self.kin.decel = d_b;
        self.vehicle_dv = dv_a + (d_a + d_b) * (0.5 * h);
        self.power = self.decel * self.vehicle_speed(self.vehicle_dv);
        self.step = if n == 1 {
            // In an event the evaluator's step count stays below u32::MAX.
            self.step.saturating_add(1)
        } else {
            self.step.saturating_add(n)
        };
    }

    /// The contact transition over `len` s: the configuration's for a whole
    /// period, else the series in `f32` within a period, in `f64` beyond
    /// (a gap: many squarings, which `f32` would not keep bounded).
    fn transition(&self, len: f32) -> Transition<f32> {
        if len <= self.period {
            Transition::series(self.w2, self.c, len, DEGREE_F32)
        } else {
            let (w2, c) = (f64::from(self.w2), f64::from(self.c));
            Transition::series(w2, c, f64::from(len), DEGREE_F64).to_f32()
        }
    }

    /// Vehicle speed `max(v0 - dv, 0)` when `v0` is known, else 0 (`v0`
    /// is then `-inf`), m/s, for a finite `dv` (m/s).
    #[inline(always)]
    fn vehicle_speed(&self, dv: f32) -> f32 {
        let v = self.v0 - dv;
        // Not `f32::max`: its NaN handling costs instructions a step.
        if v > 0.0 { v } else { 0.0 }
    }

    /// A candidate peak `a` (m/s^2), `tau` s into the current step.
    fn note_peak(&mut self, a: f32, tau: f32) {
        if a > self.peak_value {
            self.peak_value = a;
            self.peak_step = self.step;
            self.peak_tau = tau;
        }
    }

    /// Restraint pull `w^2 x + 2 zeta w u` per unit mass, m/s^2.
    #[inline(always)]
    fn pull(&self, x: f32, u: f32) -> f32 {
        self.w2 * x + self.c * u
    }

    /// Free flight from `tau` over `len` (decel `da` to `d_b`); stops at a
    /// contact when `can_switch`.
    fn free_phase(
        &mut self,
        tau: f32,
        len: f32,
        da: f32,
        d_b: f32,
        t_a: f32,
        can_switch: bool,
    ) -> PhaseEnd {
        let mut kin = Kinematics {
            delta_v: self.kin.delta_v,
            decel: da,
            travel: self.kin.travel,
        };
        let seg = kin.advance(d_b, len);
        let x_a = seg.s_a - self.slack;
        let x_b = kin.travel - self.slack;
        let begins = can_switch && x_b > 0.0 && (x_a <= 0.0 || self.pull(x_b, kin.delta_v) > 0.0);
        if !begins {
            self.free_crossings(&seg, kin.travel, tau, t_a);
            self.kin.travel = kin.travel;
            self.kin.delta_v = kin.delta_v;
            return PhaseEnd::stay(tau + len, 0.0);
        }
        let slope = (d_b - da) / len;
        let tc = if x_a < 0.0 {
            seg.crossing(self.slack, kin.travel)
        } else if x_a == 0.0 {
            0.0
        } else {
            // Re-contact at x > 0 (after a damped unloading): the root of
            // the pull on the cubic.
            let (w2, c) = (f64::from(self.w2), f64::from(self.c));
            let (s, u, d, m) = (
                f64::from(seg.s_a) - f64::from(self.slack),
                f64::from(seg.dv_a),
                f64::from(da),
                f64::from(slope),
            );
            let g = |t: f64| {
                let x = s + t * (u + t * (0.5 * d + t * m / 6.0));
                let v = u + t * (d + 0.5 * t * m);
                w2 * x + c * v
            };
            root(g, f64::from(len))
        };
        let (s_c, u_c) = cubic_at(&seg, slope, tc);
        // The crossing of the slack is the contact: exactly `x = 0` there.
        let s_c = if x_a < 0.0 { self.slack } else { s_c };
        // Crossings up to the contact, on the same cubic.
        let seg_c = Segment {
            h: tc,
            d_b: da + slope * tc,
            ..seg
        };
        self.free_crossings(&seg_c, s_c, tau, t_a);
        self.kin.travel = s_c;
        self.kin.delta_v = u_c;
        self.in_contact = true;
        let t = t_a + tau + tc;
        if self.contact.t_s.is_nan() {
            self.contact = Timed { value: u_c, t_s: t };
        }
        let pull = self.pull(s_c - self.slack, u_c).max(0.0);
        PhaseEnd {
            tau: tau + tc,
            decel_before: 0.0,
            decel_after: pull,
            switched: true,
        }
    }

    fn free_crossings(&mut self, seg: &Segment, s_b: f32, tau: f32, t_a: f32) {
        if s_b < self.next_clearance {
            return;
        }
        let slope = if seg.h > 0.0 {
            (seg.d_b - seg.d_a) / seg.h
        } else {
            0.0
        };
        for i in 0..usize::from(self.count).min(N) {
            let bit = 1u8 << i;
            let delta = self.clearances[i];
            if self.reached & bit == 0 && s_b >= delta {
                let t = if seg.s_a >= delta {
                    0.0
                } else {
                    seg.crossing(delta, s_b)
                };
                self.t_cross[i] = t_a + (tau + t);
                self.v_cross[i] = seg.dv_a + t * (seg.d_a + 0.5 * t * slope);
                self.reached |= bit;
            }
        }
        self.next_clearance = self.lowest_pending();
    }

    /// Contact from `tau` over `len`; stops at an unloading when `can_switch`.
    fn contact_phase(
        &mut self,
        tau: f32,
        len: f32,
        da: f32,
        d_b: f32,
        t_a: f32,
        can_switch: bool,
    ) -> PhaseEnd {
        let tr = if tau == 0.0 && len == self.period {
            self.full
        } else {
            self.transition(len)
        };
        let z0 = Vector2::new(self.kin.travel - self.slack, self.kin.delta_v);
        let zb = tr.apply(z0, da, d_b);
        let pull_b = self.pull(zb.x, zb.y);
        if pull_b > 0.0 || !can_switch {
            self.contact_crossings(z0, da, d_b, len, zb.x + self.slack, tau, t_a);
            self.kin.travel = zb.x + self.slack;
            self.kin.delta_v = zb.y;
            return PhaseEnd::stay(tau + len, pull_b.max(0.0));
        }
        let (w2, c, slope) = (self.w2, self.c, (d_b - da) / len);
        let at = |t: f32| self.transition(t).apply(z0, da, da + slope * t);
        let tu = root(
            |t| {
                let z = at(t as f32);
                f64::from(w2 * z.x + c * z.y)
            },
            f64::from(len),
        );
        let zu = at(tu);
        self.contact_crossings(z0, da, da + slope * tu, tu, zu.x + self.slack, tau, t_a);
        self.kin.travel = zu.x + self.slack;
        self.kin.delta_v = zu.y;
        self.in_contact = false;
        self.release = t_a + tau + tu;
        PhaseEnd {
            tau: tau + tu,
            decel_before: self.pull(zu.x, zu.y).max(0.0),
            decel_after: 0.0,
            switched: true,
        }
    }

    /// Clearance crossings over a contact sub-step from `z0` over `len`
    /// (decel `da` to `db`), ending at travel `s_b`.
    #[allow(clippy::too_many_arguments)]
    fn contact_crossings(
        &mut self,
        z0: Vector2<f32>,
        da: f32,
        db: f32,
        len: f32,
        s_b: f32,
        tau: f32,
        t_a: f32,
    ) {
        if s_b < self.next_clearance {
            return;
        }
        let slack = self.slack;
        let slope = if len > 0.0 { (db - da) / len } else { 0.0 };
        for i in 0..usize::from(self.count).min(N) {
            let bit = 1u8 << i;
            let delta = self.clearances[i];
            if self.reached & bit == 0 && s_b >= delta {
                let at = |t: f32| self.transition(t).apply(z0, da, da + slope * t);
                let t = if z0.x + slack >= delta {
                    0.0
                } else {
                    root(
                        |t| f64::from(at(t as f32).x + slack - delta),
                        f64::from(len),
                    )
                };
                let v = at(t).y;
                self.t_cross[i] = t_a + (tau + t);
                self.v_cross[i] = v;
                self.reached |= bit;
            }
        }
        self.next_clearance = self.lowest_pending();
    }

    fn lowest_pending(&self) -> f32 {
        let mut lowest = f32::INFINITY;
        for i in 0..usize::from(self.count).min(N) {
            if self.reached & (1 << i) == 0 {
                lowest = lowest.min(self.clearances[i]);
            }
        }
        lowest
    }

    /// Travel relative to the vehicle, m, positive forward.
    pub fn travel(&self) -> f32 {
        self.kin.travel
    }

    /// Velocity relative to the vehicle, m/s, positive forward.
    pub fn velocity(&self) -> f32 {
        self.kin.delta_v
    }

    /// Vehicle velocity change since time zero, m/s (the core's trapezoid).
    pub fn vehicle_delta_v(&self) -> f32 {
        self.vehicle_dv
    }

    /// Restraint deflection `max(s - delta, 0)` while in contact, else 0, m.
    pub fn deflection(&self) -> f32 {
        if self.in_contact {
            (self.kin.travel - self.slack).max(0.0)
        } else {
            0.0
        }
    }

    /// Whether the restraint is loaded.
    pub fn in_contact(&self) -> bool {
        self.in_contact
    }

    /// Occupant deceleration `a_o` at the last sample, m/s^2 (the model's
    /// chest x deceleration, positive slowing).
    pub fn occupant_decel(&self) -> f32 {
        self.decel
    }

    /// Largest occupant deceleration so far (m/s^2) and its time, at the
    /// samples and switch instants (the peak between samples is higher by
    /// at most about `(w h)^2 / 8` relative).
    pub fn peak_decel(&self) -> Timed {
        Timed {
            value: self.peak_value,
            t_s: self.peak_step as f32 * self.period + self.peak_tau,
        }
    }

    /// The first take-up of the slack: its time and the relative velocity
    /// then (m/s); `None` before.
    pub fn contact(&self) -> Option<Timed> {
        (!self.contact.t_s.is_nan()).then_some(self.contact)
    }

    /// Time of the latest unloading of the restraint, s; `None` if none.
    pub fn release_s(&self) -> Option<f32> {
        (!self.release.is_nan()).then_some(self.release)
    }

    /// Ridedown efficiency so far, `integral a_o v dt / (v0^2 / 2)`, when the
    /// impact speed is known and positive (module docs).
    pub fn ridedown_efficiency(&self) -> Option<f32> {
        (self.has_v0 && self.v0 > 0.0).then(|| self.energy / (0.5 * self.v0 * self.v0))
    }

    /// Time of the last sample from time zero, s.
    pub fn time_s(&self) -> f32 {
        self.step as f32 * self.period
    }

    /// Number of clearances.
    pub fn clearance_count(&self) -> usize {
        usize::from(self.count)
    }

    /// Bit `i` set when clearance `i` has been reached by the belted travel.
    pub fn reached_mask(&self) -> u8 {
        self.reached
    }

    /// Crossing of clearance `i` by the belted travel; `None` past the end.
    pub fn crossing(&self, i: usize) -> Option<OccupantCrossing> {
        if i >= usize::from(self.count).min(N) {
            return None;
        }
        let hit = self.reached & (1 << i) != 0;
        Some(OccupantCrossing {
            clearance_m: self.clearances[i],
            t_s: hit.then_some(self.t_cross[i]),
            velocity_mps: hit.then_some(self.v_cross[i]),
        })
    }
}

/// How a phase ended.
#[derive(Clone, Copy, Debug)]
struct PhaseEnd {
    /// Where in the step, s.
    tau: f32,
    /// Occupant deceleration just before, m/s^2.
    decel_before: f32,
    /// Just after (differs at a damped contact's start).
    decel_after: f32,
    /// Whether the mode changed there.
    switched: bool,
}

impl PhaseEnd {
    fn stay(tau: f32, decel: f32) -> Self {
        Self {
            tau,
            decel_before: decel,
            decel_after: decel,
            switched: false,
        }
    }
}

/// The input rule: non-finite held as `last`, else clipped to
/// `±`[`MAX_DECEL_MPS2`].
#[inline(always)]
// `max`/`min`, not `clamp`: `clamp` keeps a panic path for its bounds.
#[allow(clippy::manual_clamp)]
fn condition(d: f32, last: f32) -> f32 {
    if d.is_finite() {
        d.max(-MAX_DECEL_MPS2).min(MAX_DECEL_MPS2)
    } else {
        last
    }
}

/// Free-flight travel and rate at `t` into `seg` for deceleration slope `slope`.
fn cubic_at(seg: &Segment, slope: f32, t: f32) -> (f32, f32) {
    let s = seg.s_a + t * (seg.dv_a + t * (0.5 * seg.d_a + t * (slope * (1.0 / 6.0))));
    let u = seg.dv_a + t * (seg.d_a + 0.5 * t * slope);
    (s, u)
}

/// The sign change of `f` on `[0, len]` (bounded ITP solve to
/// `len * 2^-20`), as `f32`; the end `len` if the bracket fails.
fn root<F: FnMut(f64) -> f64>(f: F, len: f64) -> f32 {
    match bracketed_root(f, 0.0, len, len * ROOT_TOL) {
        Ok(r) => (r.x as f32).max(0.0).min(len as f32),
        Err(_) => len as f32,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form of `Phi`, `Gamma0`, `R = tau Gamma1` from `phi11`,
    /// `phi12` (which hold for any damping): `Phi21 = -w^2 phi12`,
    /// `Phi22 = phi11 - c phi12`, `Gamma0 = [(1 - phi11)/w^2, phi12]`,
    /// `R = [tau/w^2 - c/w^4 + c phi11/w^4 - phi12/w^2, (1 - phi11)/w^2]`.
    fn closed(w2: f64, c: f64, tau: f64, p11: f64, p12: f64) -> ([f64; 4], [f64; 2], [f64; 2]) {
        let phi = [p11, p12, -w2 * p12, p11 - c * p12];
        let g0 = [(1.0 - p11) / w2, p12];
        let r = [
            tau / w2 - c / (w2 * w2) + c * p11 / (w2 * w2) - p12 / w2,
            (1.0 - p11) / w2,
        ];
        (phi, g0, [r[0] / tau, r[1] / tau])
    }

    fn phi_closed(w: f64, zeta: f64, t: f64) -> (f64, f64) {
        let sigma = zeta * w;
        let e = libm::exp(-sigma * t);
        if zeta < 1.0 {
            let wd = w * libm::sqrt(1.0 - zeta * zeta);
            let (s, co) = (libm::sin(wd * t), libm::cos(wd * t));
            (e * (co + sigma / wd * s), e * s / wd)
        } else if zeta == 1.0 {
            (e * (1.0 + w * t), e * t)
        } else {
            let q = w * libm::sqrt(zeta * zeta - 1.0);
            let (l1, l2) = (-sigma + q, -sigma - q);
            let (e1, e2) = (libm::exp(l1 * t), libm::exp(l2 * t));
            ((l1 * e2 - l2 * e1) / (l1 - l2), (e1 - e2) / (l1 - l2))
        }
    }

    #[test]
    fn transition_matches_the_closed_form_for_every_damping() {
        for &f in &[0.5, 7.8, 30.0, 100.0] {
            for &zeta in &[0.0, 0.2, 0.7, 1.0, 1.5, 1.99] {
                for &tau in &[1.0e-4, 1.0e-3, 0.02, 0.3] {
                    let w = core::f64::consts::TAU * f;
                    let tr = Transition::over(f, zeta, tau);
                    let (p11, p12) = phi_closed(w, zeta, tau);
                    let (phi, g0, g1) = closed(w * w, 2.0 * zeta * w, tau, p11, p12);
                    // Scales: Phi entries relative to [1, 1/w, w, 1]; Gamma0
                    // to [1/w^2, 1/w]; the closed Gamma forms cancel at
                    // small w tau, so they are held to 1e-9 of their scale.
                    let got = [tr.phi.m11, tr.phi.m12, tr.phi.m21, tr.phi.m22];
                    let scale = [1.0, 1.0 / w, w, 1.0];
                    for k in 0..4 {
                        assert!(
                            (got[k] - phi[k]).abs() < 1e-12 * scale[k],
                            "{f} {zeta} {tau} phi{k}"
                        );
                    }
                    let tol = 1e-9 / (w * w) + 1e-12 * tau;
                    assert!((tr.gamma0.x - g0[0]).abs() < tol, "{f} {zeta} {tau} g0");
                    assert!((tr.gamma0.y - g0[1]).abs() < 1e-9 / w, "{f} {zeta} {tau}");
                    assert!(
                        (tr.gamma1.x - g1[0]).abs() < tol / tau.min(1.0) * 1e-3 + tol,
                        "{f} {zeta} {tau} g1"
                    );
                    assert!(
                        (tr.gamma1.y - g1[1]).abs() < tol / tau.min(1.0) * 1e-3 + 1e-9 / w,
                        "{f} {zeta} {tau}"
                    );
                }
            }
        }
    }

    /// A naive series of the augmented 3x3-block exponential, 200 terms
    /// without scaling, at a small `w tau` where it converges plainly.
    #[test]
    fn transition_matches_a_naive_series() {
        let (f, zeta, tau) = (20.0, 0.3, 2.0e-3);
        let w = core::f64::consts::TAU * f;
        let (w2, c) = (w * w, 2.0 * zeta * w);
        // M = [[0,1,0,0],[-w2,-c,1,0],[0,0,0,1],[0,0,0,0]] tau.
        let m = [
            [0.0, tau, 0.0, 0.0],
            [-w2 * tau, -c * tau, tau, 0.0],
            [0.0, 0.0, 0.0, tau],
            [0.0, 0.0, 0.0, 0.0],
        ];
        let mut e = [[0.0; 4]; 4];
        let mut p = [[0.0; 4]; 4];
        for i in 0..4 {
            e[i][i] = 1.0;
            p[i][i] = 1.0;
        }
        for k in 1..200 {
            let mut q = [[0.0; 4]; 4];
            for i in 0..4 {
                for j in 0..4 {
                    for l in 0..4 {
                        q[i][j] += p[i][l] * m[l][j] / k as f64;
                    }
                }
            }
            p = q;
            for i in 0..4 {
                for j in 0..4 {
                    e[i][j] += p[i][j];
                }
            }
        }
        let tr = Transition::over(f, zeta, tau);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * b.abs().max(1e-30);
        assert!(close(tr.phi.m11, e[0][0]) && close(tr.phi.m12, e[0][1]));
        assert!(close(tr.phi.m21, e[1][0]) && close(tr.phi.m22, e[1][1]));
        assert!(close(tr.gamma0.x, e[0][2]) && close(tr.gamma0.y, e[1][2]));
        assert!(close(tr.gamma1.x, e[0][3] / tau) && close(tr.gamma1.y, e[1][3] / tau));
    }

    #[test]
    fn f32_sub_step_agrees_with_f64() {
        for &(f, zeta) in &[(8.0_f32, 0.0_f32), (100.0, 1.9), (30.0, 0.4)] {
            for &tau in &[0.0_f32, 1.0e-7, 3.7e-5, 1.0e-3] {
                let w = core::f32::consts::TAU * f;
                let a = Transition::series(w * w, 2.0 * zeta * w, tau, DEGREE_F32);
                let b = Transition::over(f64::from(f), f64::from(zeta), f64::from(tau)).to_f32();
                let wf = w;
                assert!((a.phi.m11 - b.phi.m11).abs() < 1e-6);
                assert!((a.phi.m12 - b.phi.m12).abs() < 1e-6 / wf);
                assert!((a.phi.m21 - b.phi.m21).abs() < 1e-6 * wf);
                assert!((a.phi.m22 - b.phi.m22).abs() < 1e-6);
                assert!((a.gamma0 - b.gamma0).abs().max() <= 1e-6 * b.gamma0.abs().max() + 1e-20);
                assert!((a.gamma1 - b.gamma1).abs().max() <= 1e-6 * b.gamma1.abs().max() + 1e-20);
            }
        }
    }

    type O = RestrainedOccupant<2>;

    #[test]
    fn restraint_validation() {
        assert!(Restraint::new(f32::INFINITY, 8.0, 0.0).is_ok());
        assert_eq!(
            Restraint::new(f32::NAN, 8.0, 0.0),
            Err(OccupantError::Slack)
        );
        assert_eq!(Restraint::new(1.0e4, 8.0, 0.0), Err(OccupantError::Slack));
        assert_eq!(Restraint::new(0.0, 0.4, 0.0), Err(OccupantError::Frequency));
        assert_eq!(
            Restraint::new(0.0, f32::NAN, 0.0),
            Err(OccupantError::Frequency)
        );
        assert_eq!(Restraint::new(0.0, 8.0, 2.0), Err(OccupantError::Damping));
        assert_eq!(Restraint::new(0.0, 8.0, -0.1), Err(OccupantError::Damping));
        let r = Restraint::new(0.0, 8.0, 0.0).unwrap();
        assert_eq!(
            O::new(&r, 1.0e-2, &[0.127], None).err(),
            Some(OccupantError::SamplePeriod)
        );
        assert_eq!(
            O::new(&r, 1.0e-4, &[0.1, 0.2, 0.3], None).err(),
            Some(OccupantError::Clearance)
        );
        assert_eq!(
            O::new(&r, 1.0e-4, &[-0.1], None).err(),
            Some(OccupantError::Clearance)
        );
        assert_eq!(
            O::new(&r, 1.0e-4, &[0.1], Some(f32::NAN)).err(),
            Some(OccupantError::ImpactSpeed)
        );
        assert!(OccupantError::Damping.to_string().contains("below 2"));
    }
}

//! Fire algorithms: the sensing side of the scorecard.
//!
//! The [`Evaluator`] is the judge: it integrates the conditioned pulse and
//! knows, after the fact, the required time to fire. A *fire algorithm* is
//! the sensor being judged: at every step of an event it sees what the
//! evaluator knows at that step ([`SensingInput`]: time from time zero, the
//! conditioned deceleration, the velocity change `dv` and the occupant
//! travel `s`) and answers fire or not ([`FireAlgorithm::decide`]).
//! [`Sensor`] latches the first fire of an event, as the firmware's fire
//! line does, and records its step.
//!
//! The built-in algorithms, each in its own module with its equation,
//! parameters and what it is good and bad at:
//!
//! | name | type | fires when |
//! |---|---|---|
//! | `dv-gate` | [`DvGate`] | `dv > gate` and the travel projected over `T_f` reaches the clearance (the evaluator's reference predictor) |
//! | `window` | [`Window`] | the velocity change over the last `W` reaches a threshold |
//! | `predicted` | [`Predicted`] | the travel projected over `T_f` with the window-mean deceleration reaches the clearance, and the windowed `dv` (severity) reaches a threshold |
//! | `immunity` | [`Immunity`] | `dv` leaves the velocity–displacement immunity box through its velocity edge |
//! | `vt-boundary` | [`VtBoundary`] | `dv` crosses a velocity–time boundary: a floor, then a parabola `k t^2` (after a start time) |
//! | `combined` | [`Combined`] | `dv` crosses the velocity–time boundary while the windowed `dv` (the pulse still on) reaches a severity |
//!
//! [`Algorithm`] is the enum over them, with one parameter table per
//! algorithm ([`AlgorithmKind::params`]): the names, SI units, defaults and
//! valid ranges that a host command line, the C interface and a firmware
//! all validate against. Every parameter is SI (m, s, m/s).
//!
//! All of it is `no_std`, allocation-free and panic-free on any input (a
//! NaN or infinite state only ever answers "no fire" or "fire"), `f32`,
//! with maths called by path.
//!
//! # A firmware's loop
//!
//! ```
//! use rttf_core::sensing::{Algorithm, Sensor};
//! use rttf_core::{Config, Evaluator};
//!
//! let config = Config::<1>::new(1.0e-4); // 10 kHz, 127 mm, 30 ms, samples in g
//! let mut ev = Evaluator::new(&config).unwrap();
//! let algorithm: Algorithm = "window:window=0.01,threshold=1.0".parse().unwrap();
//! let mut sensor = Sensor::new(algorithm);
//! for _ in 0..600 {
//!     ev.step(-20.0); // a 20 g square wave (SAE J211: negative)
//!     if sensor.update(&ev) {
//!         ev.command_fire(); // drive the fire line; only the first counts
//!     }
//! }
//! // Time zero is the first sample, so dv = A t: 1.0 m/s at
//! // t = 1.0 / 196.13 = 5.099 ms, step 51 (within the first window).
//! assert_eq!(sensor.fire_step(), Some(51));
//! assert_eq!(ev.fire_step(), Some(51));
//! // RTTF = sqrt(2 * 0.127 / A) - 30 ms = 5.987 ms: fired 0.887 ms before it.
//! let margin = ev.clearance(0).unwrap().margin_s.unwrap();
//! assert!((margin - 0.000_887).abs() < 1e-6);
//! ```

// Layers, each using only those above it: the kinds and the parameter
// tables' types (with the macro each algorithm declares its table with),
// then the algorithms, then the `Algorithm` enum over them.
mod kind;
mod param;

mod combined;
mod dv_gate;
mod immunity;
mod policy;
mod predicted;
mod vt_boundary;
mod window;

mod algorithm;

pub use algorithm::Algorithm;
pub use combined::Combined;
pub use dv_gate::DvGate;
pub use immunity::Immunity;
pub use kind::AlgorithmKind;
pub use param::{Param, ParamError, Unit};
pub use policy::{DEFAULT_FIRE_HOLD_S, FireLine, FireLogic, FireOutput, FirePolicy, FireState};
pub use predicted::Predicted;
pub use vt_boundary::VtBoundary;
pub use window::{HISTORY_SLOTS, Window, WindowedDv};

use crate::evaluator::{Evaluator, Phase};

/// What the evaluator knows at one step of an event, in SI units, with
/// deceleration positive when the vehicle slows (whatever the sensor's sign
/// convention). Built by [`Evaluator::sensing_input`] after a step; a test
/// or a replay may fill it in by hand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensingInput {
    /// Sample index from time zero, 0 at time zero. Increases by one a
    /// sample, by more over a reported gap.
    pub step: u32,
    /// Time from time zero, s: `step * period_s`.
    pub t_s: f32,
    /// Sample period, s.
    pub period_s: f32,
    /// Conditioned deceleration at this step, m/s^2 (a non-finite sample
    /// held at the last value, a saturated one clipped to full scale).
    pub decel_mps2: f32,
    /// Velocity change since time zero, m/s.
    pub delta_v_mps: f32,
    /// Unbelted occupant travel relative to the vehicle since time zero, m.
    pub travel_m: f32,
    /// Events started since the evaluator was built or reset (saturating):
    /// a different value from the last input means a new event.
    pub event: u32,
    /// A fault (non-finite or saturated sample, gap) touched this event.
    pub degraded: bool,
}

impl SensingInput {
    /// An input at step `step` of period `period_s` (s), with `t_s` computed
    /// as the evaluator does (`step as f32 * period_s`), in event 1, clean.
    ///
    /// ```
    /// use rttf_core::sensing::SensingInput;
    /// let i = SensingInput::at(100, 1.0e-4, 196.1, 0.98, 0.0049);
    /// assert_eq!(i.t_s, 100.0 * 1.0e-4);
    /// ```
    pub fn at(step: u32, period_s: f32, decel_mps2: f32, delta_v_mps: f32, travel_m: f32) -> Self {
        Self {
            step,
            t_s: step as f32 * period_s,
            period_s,
            decel_mps2,
            delta_v_mps,
            travel_m,
            event: 1,
            degraded: false,
        }
    }
}

impl<const N: usize> Evaluator<N> {
    /// What a fire algorithm sees at the last step: `Some` only while an
    /// event is on ([`Phase::InEvent`]).
    ///
    /// Not while debouncing (time zero is not confirmed yet) and not once
    /// the event has ended, which includes the step that ended it: the
    /// firmware fires only in an event too. (The evaluator's own reference
    /// predictor also runs while debouncing; see [`DvGate`].) Costs nothing
    /// in [`Evaluator::step`]: it reads the state the step left.
    ///
    /// ```
    /// use rttf_core::{Config, Evaluator};
    /// let mut ev = Evaluator::new(&Config::<1>::new(1.0e-4)).unwrap();
    /// ev.step(-10.0);
    /// ev.step(-10.0);
    /// let i = ev.sensing_input().unwrap();
    /// assert_eq!(i.step, 1);
    /// assert!((i.decel_mps2 - 98.0665).abs() < 1e-3); // positive: slowing
    /// ```
    pub fn sensing_input(&self) -> Option<SensingInput> {
        if self.phase() != Phase::InEvent {
            return None;
        }
        let k = self.kinematics();
        Some(SensingInput {
            step: self.step_index(),
            t_s: self.time_s(),
            period_s: self.sample_period_s(),
            decel_mps2: k.decel,
            delta_v_mps: k.delta_v,
            travel_m: k.travel,
            event: self.events(),
            degraded: self.degraded(),
        })
    }
}

/// A fire algorithm: at every step of an event, fire or not.
///
/// Contract (what [`Sensor`] guarantees its algorithm): [`reset`] before
/// the first step of each event; [`decide`] once per step, in increasing
/// `step` order (a gap skips steps). An implementation must not allocate
/// nor panic on any input, NaN and infinities included, and should be
/// O(1) per step. The answer need not be latched: [`Sensor`] latches it.
///
/// [`reset`]: FireAlgorithm::reset
/// [`decide`]: FireAlgorithm::decide
///
/// ```
/// use rttf_core::sensing::{FireAlgorithm, SensingInput, Sensor};
///
/// /// Fires once the occupant has moved 20 mm: a (poor) algorithm.
/// struct Travel;
/// impl FireAlgorithm for Travel {
///     fn reset(&mut self) {}
///     fn decide(&mut self, input: &SensingInput) -> bool {
///         input.travel_m >= 0.020
///     }
/// }
/// let mut sensor = Sensor::new(Travel);
/// assert!(!sensor.observe(&SensingInput::at(10, 1e-4, 100.0, 0.1, 0.019)));
/// assert!(sensor.observe(&SensingInput::at(11, 1e-4, 100.0, 0.1, 0.021)));
/// // Latched: a later "no" does not un-fire.
/// assert!(sensor.observe(&SensingInput::at(12, 1e-4, 0.0, 0.0, 0.0)));
/// assert_eq!(sensor.fire_step(), Some(11));
/// ```
pub trait FireAlgorithm {
    /// Forgets the event: the state before time zero.
    fn reset(&mut self);

    /// Whether to fire at this step.
    fn decide(&mut self, input: &SensingInput) -> bool;
}

impl<A: FireAlgorithm + ?Sized> FireAlgorithm for &mut A {
    fn reset(&mut self) {
        (**self).reset();
    }
    fn decide(&mut self, input: &SensingInput) -> bool {
        (**self).decide(input)
    }
}

/// Sentinel for "not fired".
const NO_STEP: u32 = u32::MAX;

/// A fire algorithm with its decision latched per event.
///
/// The first step at which the algorithm decides to fire is recorded and
/// the sensor stays fired for the rest of the event: it never un-fires
/// until [`Sensor::reset`] or a new event. A new event is recognised from
/// the input ([`SensingInput::event`] changes, or `step` goes back), and
/// the algorithm is reset then. An input with the same step as the last
/// one is not decided again, so calling [`Sensor::update`] twice after one
/// sample is harmless. Once fired, the algorithm is not consulted again in
/// that event.
#[derive(Clone, Debug)]
pub struct Sensor<A> {
    algorithm: A,
    event: u32,
    last_step: u32,
    seen: bool,
    fire_step: u32,
}

impl<A: FireAlgorithm> Sensor<A> {
    /// A sensor that has seen no event.
    pub const fn new(algorithm: A) -> Self {
        Self {
            algorithm,
            event: 0,
            last_step: 0,
            seen: false,
            fire_step: NO_STEP,
        }
    }

    /// Forgets the event (and the fire) and resets the algorithm.
    pub fn reset(&mut self) {
        self.algorithm.reset();
        self.seen = false;
        self.event = 0;
        self.last_step = 0;
        self.fire_step = NO_STEP;
    }

    /// Feeds one step; returns whether the sensor has fired in this event
    /// (at this step or before).
    pub fn observe(&mut self, input: &SensingInput) -> bool {
        if !self.seen || input.event != self.event || input.step < self.last_step {
            self.reset();
            self.seen = true;
            self.event = input.event;
        } else if input.step == self.last_step {
            return self.fired();
        }
        self.last_step = input.step;
        if self.fire_step == NO_STEP && self.algorithm.decide(input) {
            // `NO_STEP` is `u32::MAX`, a step no event reaches (the
            // evaluator's maximum event length ends it before).
            self.fire_step = input.step.min(NO_STEP - 1);
        }
        self.fired()
    }

    /// Feeds the evaluator's last step when it is in an event
    /// ([`Evaluator::sensing_input`]); otherwise only reports the latch.
    /// Returns whether the sensor has fired in the current (or last) event.
    pub fn update<const N: usize>(&mut self, evaluator: &Evaluator<N>) -> bool {
        match evaluator.sensing_input() {
            Some(input) => self.observe(&input),
            None => self.fired(),
        }
    }

    /// Whether the sensor fired in the current (or last) event.
    pub fn fired(&self) -> bool {
        self.fire_step != NO_STEP
    }

    /// The step of the first fire decision of the current (or last) event.
    pub fn fire_step(&self) -> Option<u32> {
        (self.fire_step != NO_STEP).then_some(self.fire_step)
    }

    /// The algorithm.
    pub fn algorithm(&self) -> &A {
        &self.algorithm
    }

    /// The algorithm, to change its parameters: the sensor is reset, so the
    /// change takes effect from the next event's time zero.
    pub fn algorithm_mut(&mut self) -> &mut A {
        self.reset();
        &mut self.algorithm
    }

    /// The algorithm back.
    pub fn into_inner(self) -> A {
        self.algorithm
    }
}

//! The fire policy: what drives a device's fire line, and when.
//!
//! One rule for every device that fires: the firmware
//! (`firmware-example`), the replay link's software device
//! (`rttf_link::EvaluatorApp`) and the host's mirror of a device
//! (`rttf_sim::hil::DeviceMirror`) all run a [`FireLogic`], so the three
//! cannot drift. After every step (or gap) of the evaluator, [`FireLogic::after`]
//!
//! 1. advances the fire line's hold by the samples elapsed;
//! 2. feeds the fire algorithm's [`Sensor`] **only inside an event**
//!    ([`Phase::InEvent`]; outside one it would only report its latch);
//! 3. adds the reference predictor's flag ([`Evaluator::fire_required`])
//!    when the [`FirePolicy`] says `on_predictor`;
//! 4. fires **once** per event, inside the event, when either decides and
//!    the line is armed: the line is driven, the evaluator records the step
//!    ([`Evaluator::command_fire`]);
//! 5. **holds** the line for the hold time ([`FireLine`]), then keeps it low
//!    until the event ends; it re-arms then (or when the hold is over, if
//!    the event ended during it).
//!
//! A fire command from outside (the replay link's `Fire`) goes through
//! [`FireLogic::command`]: obeyed only when the policy says `on_command`,
//! inside an event, with the line armed; otherwise counted as ignored.
//!
//! ```
//! use rttf_core::sensing::{Algorithm, FireLine, FireLogic, FirePolicy, Sensor, DEFAULT_FIRE_HOLD_S};
//! use rttf_core::{Config, Evaluator};
//!
//! let config = Config::<1>::new(1.0e-4);
//! let mut ev = Evaluator::new(&config).unwrap();
//! let hold = FireLine::hold_steps(DEFAULT_FIRE_HOLD_S, config.sample_period_s);
//! assert_eq!(hold, 20); // 2 ms at 10 kHz
//! let mut logic = FireLogic::new(FirePolicy::default(), FireLine::new(hold));
//! let mut first = None;
//! for i in 0..600u32 {
//!     let out = ev.step(-20.0); // a 20 g square wave
//!     let no_algorithm: Option<&mut Sensor<Algorithm>> = None;
//!     if logic.after(&mut ev, no_algorithm, out, 1) {
//!         first.get_or_insert(i);
//!     }
//! }
//! // Fired once, on the reference predictor, at the step it first flagged.
//! assert_eq!(logic.line().pulses(), 1);
//! let flagged = ev.clearance(0).unwrap().fire_required_step;
//! assert_eq!(ev.fire_step(), flagged);
//! assert_eq!(first, flagged);
//! ```

use crate::evaluator::{Evaluator, Phase, StepOutcome};

use super::{FireAlgorithm, Sensor};

/// How long a fire pulse is held by default, s: 2 ms, a typical squib
/// firing time. The firmware's default, and what the host's mirror and
/// the link's software device assume.
pub const DEFAULT_FIRE_HOLD_S: f32 = 2.0e-3;

/// Which decisions drive the device's fire line (carried by the replay
/// link's `Configure`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FirePolicy {
    /// Fire when the reference predictor requires fire.
    pub on_predictor: bool,
    /// Fire on a `Fire` command from the host.
    pub on_command: bool,
}

impl Default for FirePolicy {
    /// Both: the predictor and a command.
    fn default() -> Self {
        Self {
            on_predictor: true,
            on_command: true,
        }
    }
}

/// Where the fire line is in its cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FireState {
    /// Low, ready to fire.
    Armed,
    /// High for this many more sample periods.
    Holding {
        /// Sample periods left.
        remaining: u32,
    },
    /// Low; fired in this event, waiting for its end.
    Spent,
}

/// The fire line's cycle, counted in sample periods (the sample clock is
/// the device's time base): one pulse per event, held, never cut short.
///
/// ```text
///            fire()                 hold samples elapsed
///   Armed ------------> Holding ----------------------------> Spent
///     ^   (line high)      |        (line low)                  |
///     |                    | event ended during the hold:       |
///     |                    +---- Armed when the hold is over    |
///     +---------------------------------------------------------+
///                  the event ended (or rearm)
/// ```
///
/// A pin is not part of it: a firmware drives its pin from the
/// transitions ([`FireOutput`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FireLine {
    state: FireState,
    hold: u32,
    rearm_after_hold: bool,
    pulses: u32,
}

impl FireLine {
    /// An armed line whose pulse lasts `hold_steps` sample periods (at
    /// least 1).
    pub const fn new(hold_steps: u32) -> Self {
        Self {
            state: FireState::Armed,
            hold: if hold_steps == 0 { 1 } else { hold_steps },
            rearm_after_hold: false,
            pulses: 0,
        }
    }

    /// Sample periods of a pulse of `hold_s` seconds at `period_s`: rounded
    /// up (the pulse is at least the hold time), but not for the rounding
    /// error of the division (2 ms / 0.1 ms is 20.000002 in `f32`); at
    /// least 1, 1 for a non-finite ratio.
    pub fn hold_steps(hold_s: f32, period_s: f32) -> u32 {
        let n = hold_s / period_s;
        if !(n.is_finite() && n > 0.0) {
            return 1;
        }
        if n >= u32::MAX as f32 {
            return u32::MAX;
        }
        let nearest = (n + 0.5) as u32;
        if libm::fabsf(nearest as f32 - n) <= 1.0e-4 * n {
            return nearest.max(1);
        }
        let whole = n as u32;
        if (whole as f32) < n {
            whole.saturating_add(1)
        } else {
            whole.max(1)
        }
    }

    /// The state.
    pub const fn state(&self) -> FireState {
        self.state
    }

    /// Whether the line is driven (held high).
    pub const fn is_high(&self) -> bool {
        matches!(self.state, FireState::Holding { .. })
    }

    /// Pulses driven since construction.
    pub const fn pulses(&self) -> u32 {
        self.pulses
    }

    /// Fires if armed. Returns whether it fired.
    pub fn fire(&mut self) -> bool {
        if self.state != FireState::Armed {
            return false;
        }
        self.pulses = self.pulses.saturating_add(1);
        self.state = FireState::Holding {
            remaining: self.hold,
        };
        self.rearm_after_hold = false;
        true
    }

    /// Advances by `elapsed` sample periods; `event_ended` when the
    /// evaluator ended the event in them.
    pub fn tick(&mut self, elapsed: u32, event_ended: bool) {
        match self.state {
            FireState::Armed => {}
            FireState::Holding { remaining } => {
                self.rearm_after_hold |= event_ended;
                let left = remaining.saturating_sub(elapsed);
                self.state = if left > 0 {
                    FireState::Holding { remaining: left }
                } else if self.rearm_after_hold {
                    FireState::Armed
                } else {
                    FireState::Spent
                };
            }
            FireState::Spent => {
                if event_ended {
                    self.state = FireState::Armed;
                }
            }
        }
    }

    /// Sets the pulse length for the next pulses, sample periods (at least 1).
    pub fn set_hold(&mut self, hold_steps: u32) {
        self.hold = hold_steps.max(1);
    }

    /// Re-arms after a reset or reconfiguration of the evaluator: at once
    /// when the line is low, at the end of a pulse being held.
    pub fn rearm(&mut self) {
        match self.state {
            FireState::Holding { .. } => self.rearm_after_hold = true,
            FireState::Armed | FireState::Spent => self.state = FireState::Armed,
        }
    }
}

/// A fire line as [`FireLogic`] drives it: [`FireLine`] itself, or a
/// firmware's pin driver built on one.
pub trait FireOutput {
    /// The line's state.
    fn state(&self) -> FireState;
    /// Fires if armed; returns whether it fired.
    fn fire(&mut self) -> bool;
    /// Advances by `elapsed` sample periods (`event_ended`: the evaluator
    /// ended the event in them).
    fn tick(&mut self, elapsed: u32, event_ended: bool);
}

impl FireOutput for FireLine {
    fn state(&self) -> FireState {
        FireLine::state(self)
    }
    fn fire(&mut self) -> bool {
        FireLine::fire(self)
    }
    fn tick(&mut self, elapsed: u32, event_ended: bool) {
        FireLine::tick(self, elapsed, event_ended);
    }
}

/// The fire policy applied: a [`FirePolicy`], the line it drives, and the
/// fire commands it ignored (see the module documentation for the rule).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FireLogic<L = FireLine> {
    policy: FirePolicy,
    line: L,
    ignored: u32,
}

impl<L: FireOutput> FireLogic<L> {
    /// `policy` driving `line`.
    pub const fn new(policy: FirePolicy, line: L) -> Self {
        Self {
            policy,
            line,
            ignored: 0,
        }
    }

    /// The policy.
    pub const fn policy(&self) -> FirePolicy {
        self.policy
    }

    /// Sets the policy (a new configuration).
    pub fn set_policy(&mut self, policy: FirePolicy) {
        self.policy = policy;
    }

    /// The line.
    pub const fn line(&self) -> &L {
        &self.line
    }

    /// The line, to re-arm it or change its hold.
    pub fn line_mut(&mut self) -> &mut L {
        &mut self.line
    }

    /// Fire commands ignored since construction or
    /// [`FireLogic::clear_ignored`]: outside an event, after the line was
    /// driven in it, or not allowed by the policy.
    pub const fn commands_ignored(&self) -> u32 {
        self.ignored
    }

    /// Zeroes [`FireLogic::commands_ignored`] (a reset or new configuration).
    pub fn clear_ignored(&mut self) {
        self.ignored = 0;
    }

    /// After the evaluator's last step or gap (its outcome `out`, `elapsed`
    /// sample periods): the line's hold advances, the sensor is fed inside
    /// an event, and the line fires if the sensor or (per policy) the
    /// reference predictor decides. Returns whether it fired now.
    pub fn after<const N: usize, A: FireAlgorithm>(
        &mut self,
        ev: &mut Evaluator<N>,
        sensor: Option<&mut Sensor<A>>,
        out: StepOutcome,
        elapsed: u32,
    ) -> bool {
        self.line.tick(elapsed, out.event_ended);
        let in_event = ev.phase() == Phase::InEvent;
        let sensed = match sensor {
            Some(s) if in_event => s.update(ev),
            _ => false,
        };
        let predicted = self.policy.on_predictor && ev.fire_required();
        (sensed || predicted) && self.line.state() == FireState::Armed && self.fire(ev)
    }

    /// A fire command from outside (the link's `Fire`): fires now if the
    /// policy allows commands, an event is on and the line is armed;
    /// otherwise counted as ignored. Returns whether it fired.
    pub fn command<const N: usize>(&mut self, ev: &mut Evaluator<N>) -> bool {
        let fired = self.policy.on_command && self.fire(ev);
        if !fired {
            self.ignored = self.ignored.saturating_add(1);
        }
        fired
    }

    /// Once per event at most: out of line, off the per-sample path.
    #[cold]
    #[inline(never)]
    fn fire<const N: usize>(&mut self, ev: &mut Evaluator<N>) -> bool {
        if ev.phase() != Phase::InEvent || !self.line.fire() {
            return false;
        }
        ev.command_fire();
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Config;
    use crate::sensing::Algorithm;

    const T: f32 = 1.0e-4;

    fn evaluator() -> Evaluator<1> {
        Evaluator::new(&Config::<1>::new(T)).expect("config")
    }

    fn run(
        logic: &mut FireLogic,
        ev: &mut Evaluator<1>,
        sensor: Option<&mut Sensor<Algorithm>>,
        n: u32,
        g: f32,
    ) -> Option<u32> {
        let mut sensor = sensor;
        let mut fired = None;
        for _ in 0..n {
            let out = ev.step(g);
            if logic.after(ev, sensor.as_deref_mut(), out, 1) {
                fired.get_or_insert(ev.step_index());
            }
        }
        fired
    }

    #[test]
    fn hold_steps_round_up_but_not_for_rounding_error() {
        assert_eq!(FireLine::hold_steps(2.0e-3, 1.0e-4), 20);
        assert_eq!(FireLine::hold_steps(2.05e-3, 1.0e-4), 21);
        assert_eq!(FireLine::hold_steps(0.0, 1.0e-4), 1);
        assert_eq!(FireLine::hold_steps(f32::NAN, 1.0e-4), 1);
        assert_eq!(FireLine::hold_steps(1.0, 0.0), 1);
    }

    #[test]
    fn the_line_holds_then_stays_low_until_the_event_ends() {
        let mut line = FireLine::new(3);
        assert!(line.fire());
        assert!(!line.fire(), "once");
        line.tick(2, false);
        assert_eq!(line.state(), FireState::Holding { remaining: 1 });
        line.tick(1, false);
        assert_eq!(line.state(), FireState::Spent);
        line.tick(1, true);
        assert_eq!(line.state(), FireState::Armed);
        // An event that ends during the hold re-arms at its end.
        line.fire();
        line.tick(1, true);
        assert!(line.is_high());
        line.tick(2, false);
        assert_eq!(line.state(), FireState::Armed);
        assert_eq!(line.pulses(), 2);
    }

    #[test]
    fn the_predictor_fires_once_per_policy() {
        // 20 g: the predictor flags where the travel over T_f reaches the
        // clearance; that step is the fire step.
        let mut ev = evaluator();
        let mut logic = FireLogic::new(FirePolicy::default(), FireLine::new(20));
        let fired = run(&mut logic, &mut ev, None, 800, -20.0);
        let flagged = ev.clearance(0).and_then(|c| c.fire_required_step);
        assert!(flagged.is_some());
        assert_eq!(fired, flagged);
        assert_eq!(ev.fire_step(), flagged);
        assert_eq!(logic.line().pulses(), 1);

        let mut ev = evaluator();
        let policy = FirePolicy {
            on_predictor: false,
            on_command: true,
        };
        let mut logic = FireLogic::new(policy, FireLine::new(20));
        assert_eq!(run(&mut logic, &mut ev, None, 800, -20.0), None);
        assert_eq!(ev.fire_step(), None);
    }

    #[test]
    fn the_sensor_is_fed_only_inside_an_event() {
        // dv = A t: 1.0 m/s at 20 g after 5.099 ms, step 51 (the core's
        // sensing example), long before the predictor.
        let mut ev = evaluator();
        let policy = FirePolicy {
            on_predictor: false,
            on_command: false,
        };
        let mut logic = FireLogic::new(policy, FireLine::new(20));
        let a: Algorithm = "window:window=0.01,threshold=1.0".parse().expect("spec");
        let mut sensor = Sensor::new(a);
        assert_eq!(
            run(&mut logic, &mut ev, Some(&mut sensor), 600, -20.0),
            Some(51)
        );
        assert_eq!(sensor.fire_step(), Some(51));
        // Latched after the clearance: not in an event, so not fed; a
        // later command is ignored.
        let before = sensor.fire_step();
        run(&mut logic, &mut ev, Some(&mut sensor), 5000, 0.0);
        assert_ne!(ev.phase(), Phase::InEvent);
        assert_eq!(sensor.fire_step(), before);
        assert!(!logic.command(&mut ev));
        assert_eq!(logic.commands_ignored(), 1);
    }

    #[test]
    fn a_command_needs_the_policy_an_event_and_an_armed_line() {
        let mut ev = evaluator();
        let policy = FirePolicy {
            on_predictor: false,
            on_command: true,
        };
        let mut logic = FireLogic::new(policy, FireLine::new(20));
        run(&mut logic, &mut ev, None, 100, -20.0);
        assert!(logic.command(&mut ev));
        assert_eq!(ev.fire_step(), Some(99));
        assert!(!logic.command(&mut ev), "the line was driven in this event");
        assert_eq!(logic.commands_ignored(), 1);

        let mut ev = evaluator();
        let policy = FirePolicy {
            on_predictor: false,
            on_command: false,
        };
        let mut logic = FireLogic::new(policy, FireLine::new(20));
        run(&mut logic, &mut ev, None, 100, -20.0);
        assert!(!logic.command(&mut ev));
        assert_eq!(ev.fire_step(), None);
    }
}

//! The fire line on a pin: one pulse per event. The cycle is core's
//! `rttf_core::sensing::FireLine`; this module drives the pin from it.
//!
//! ```text
//!            fire()                 hold samples elapsed
//!   Armed ------------> Holding ----------------------------> Spent
//!     ^   (line high)      |        (line low)                  |
//!     |                    | event ended during the hold:       |
//!     |                    +---- Armed when the hold is over    |
//!     +---------------------------------------------------------+
//!                  the event ended (or reset / reconfigure)
//! ```
//!
//! * **Armed**: the line is low; the first fire decision of an event drives
//!   it high.
//! * **Holding**: the line is held high for the hold time, counted in
//!   sample periods (the sample clock is the firmware's time base); a pulse
//!   is never cut short, not even by the end of the event or a reset.
//! * **Spent**: the line is low again and stays low for the rest of the
//!   event: never a second pulse in the same event.
//! * The line re-arms only once the evaluator reports the event ended (or
//!   after a reset or a new configuration, once any pulse is over). Note that
//!   the evaluator latches an event that reached a clearance until it is
//!   reset: it detects no new event before that, so no second fire can come.
//!
//! A pin error is counted; a failed release is retried on every later
//! sample until the line is low.

use embedded_hal::digital::OutputPin;
pub use rttf_core::sensing::FireState;
use rttf_core::sensing::{FireLine, FireOutput};

/// The fire line on a pin: core's [`FireLine`] cycle (the one the link's
/// software device and the host's mirror run) driving `pin`, with the
/// pin's errors counted and a failed release retried.
#[derive(Debug)]
pub struct FireControl<P> {
    pin: P,
    line: FireLine,
    release_pending: bool,
    pin_errors: u32,
}

impl<P: OutputPin> FireControl<P> {
    /// Drives `pin` low and arms; a pulse lasts `hold_samples` sample
    /// periods (at least 1).
    pub fn new(mut pin: P, hold_samples: u32) -> Self {
        let pin_errors = u32::from(pin.set_low().is_err());
        Self {
            pin,
            line: FireLine::new(hold_samples),
            release_pending: false,
            pin_errors,
        }
    }

    /// The state.
    pub fn state(&self) -> FireState {
        self.line.state()
    }

    /// Whether the line is driven (or being released after a failed write).
    pub fn active(&self) -> bool {
        self.line.is_high() || self.release_pending
    }

    /// Pulses driven since construction.
    pub fn pulses(&self) -> u32 {
        self.line.pulses()
    }

    /// Pin writes that failed.
    pub fn pin_errors(&self) -> u32 {
        self.pin_errors
    }

    /// The pin (for inspection).
    pub fn pin(&self) -> &P {
        &self.pin
    }

    /// Gives the pin back.
    pub fn release(self) -> P {
        self.pin
    }

    /// Fires if armed: drives the line high. Returns whether it fired.
    pub fn fire(&mut self) -> bool {
        if !self.line.fire() {
            return false;
        }
        if self.pin.set_high().is_err() {
            self.pin_errors = self.pin_errors.saturating_add(1);
        }
        true
    }

    /// Advances by `elapsed` sample periods; `event_ended` when the
    /// evaluator ended the event in them.
    pub fn tick(&mut self, elapsed: u32, event_ended: bool) {
        if self.release_pending {
            self.drive_low();
        }
        let was_high = self.line.is_high();
        self.line.tick(elapsed, event_ended);
        if was_high && !self.line.is_high() {
            self.drive_low();
        }
    }

    /// Sets the pulse length for the next pulses, sample periods (at least 1).
    pub fn set_hold(&mut self, hold_samples: u32) {
        self.line.set_hold(hold_samples);
    }

    /// Re-arms after a reset or reconfiguration of the evaluator: at once
    /// when the line is low, at the end of a pulse being held.
    pub fn rearm(&mut self) {
        self.line.rearm();
    }

    fn drive_low(&mut self) {
        if self.pin.set_low().is_ok() {
            self.release_pending = false;
        } else {
            self.pin_errors = self.pin_errors.saturating_add(1);
            self.release_pending = true;
        }
    }
}

impl<P: OutputPin> FireOutput for FireControl<P> {
    fn state(&self) -> FireState {
        FireControl::state(self)
    }
    fn fire(&mut self) -> bool {
        FireControl::fire(self)
    }
    fn tick(&mut self, elapsed: u32, event_ended: bool) {
        FireControl::tick(self, elapsed, event_ended);
    }
}

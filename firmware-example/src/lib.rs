//! # rttf-firmware
//!
//! The board-independent part of an example airbag sensing firmware around
//! [`rttf_core::Evaluator`], generic over the `embedded-hal` 1.0 traits and
//! testable on the host:
//!
//! * [`adxl375`]: an ADXL375 (+-200 g, 13-bit, 49 mg/LSB) driver over
//!   [`embedded_hal::spi::SpiDevice`], with the sensor's mounting in the
//!   vehicle ([`adxl375::Mounting`]).
//! * [`sampler`]: the hand-off of samples from a timer interrupt to the main
//!   loop through a [`heapless::spsc::Queue`]; a full queue is counted and
//!   reaches the evaluator as a gap, never silently.
//! * [`fire`]: the fire line ([`embedded_hal::digital::OutputPin`]): armed,
//!   one pulse of a fixed hold time per event, re-armed only when the event
//!   has ended.
//! * [`firmware`]: the evaluator, the fire line and their policy together
//!   ([`Firmware`]), and the replay-link application ([`ReplayApp`]) that
//!   lets a host stream recorded pulses to the same code over
//!   [`rttf_link`].
//!
//! ## Data flow
//!
//! ```text
//!  timer IRQ (fixed rate)            main loop
//!  ----------------------            ---------
//!  Adxl375::read_vehicle_x_g  -->  spsc queue  -->  Firmware::process
//!  (NaN on a read error)          (full: counted,    Evaluator::report_gap / step
//!                                  a gap follows)    FireControl -> fire line
//! ```
//!
//! The fire decision is the configured fire algorithm's (a latched
//! `rttf_core::sensing::Sensor<Algorithm>` beside the evaluator,
//! [`Firmware::set_algorithm`], or the one the replay link's `Configure`
//! carries), the reference predictor's
//! [`rttf_core::Evaluator::fire_required`] and/or a fire command from the
//! replay link, per [`rttf_link::FirePolicy`]; the first drives the line.
//!
//! `no_std`, no allocation, no panicking path outside tests. The optional
//! `defmt` feature logs through `defmt` on the target; it is refused on a
//! host build.
#![cfg_attr(not(test), no_std)]

#[cfg(all(feature = "defmt", not(target_os = "none")))]
compile_error!("the `defmt` feature is for the target only (thumbv7em-none-eabihf)");

#[macro_use]
mod log;

pub mod adxl375;
pub mod fire;
pub mod firmware;
pub mod sampler;

pub use adxl375::{Adxl375, Axis, DataRate, Mounting};
pub use fire::{FireControl, FireState};
pub use firmware::{FireSettings, Firmware, FirmwareCounters, ReplayApp};
pub use sampler::{Sample, SampleProducer, VehicleAccelerometer};

//! # rttf-core
//!
//! A `no_std`, allocation-free, panic-free evaluator of the airbag **required
//! time to fire** (RTTF) by the "5 in - 30 ms" criterion, and the closed-form
//! crash pulse models it is checked against.
//!
//! The unbelted occupant flies freely while the vehicle decelerates; his
//! travel relative to the vehicle interior is the double integral of the
//! vehicle deceleration `d(t)`,
//!
//! ```text
//! s(t) = integral_0^t dv = integral_0^t (t - u) d(u) du
//! ```
//!
//! and the bag must be fully inflated (inflation time `T_f`, default 30 ms)
//! before `s` reaches the clearance `delta` (default 127 mm):
//! `RTTF = t_delta - T_f`, measured from time zero.
//!
//! * [`Evaluator`]: the streaming core. `f32` throughout (what a Cortex-M4F
//!   has in hardware), O(1) per sample, fixed memory, every fault counted.
//! * [`models`]: closed forms (spring-mass, ESW, TESW, halfsine, haversine,
//!   triangles) in `f64`: they are the reference the streaming core is judged
//!   against, so they carry more precision than it does; and the
//!   lumped-parameter impact models (Kelvin, Maxwell, standard solid,
//!   vehicle-to-vehicle) with their test weight and speed scaling.
//! * [`ridedown`], [`summary`]: the restrained occupant and pulse measures.
//! * [`cfc`]: SAE J211-1 / ISO 6487 channel frequency class filters.
//! * [`sensing`]: the fire-algorithm interface fed by the evaluator, its
//!   per-event latch ([`sensing::Sensor`]) and the built-in algorithms
//!   (`dv-gate`, `window`, `predicted`, `immunity`, `vt-boundary`, `combined`) with their parameter
//!   tables.
//!
//! Units are SI inside (m, s, m/s^2); samples may be in g or m/s^2. Signs
//! follow SAE J211-1 by default: a frontal deceleration is a negative x
//! acceleration. Deceleration `d = -a_x` is positive when the vehicle slows.
//!
//! ```
//! use rttf_core::{Config, Evaluator};
//! // 10 kHz, one clearance of 127 mm, 30 ms inflation, samples in g (J211).
//! let config = Config::<1>::new(1.0e-4);
//! let mut ev = Evaluator::new(&config).unwrap();
//! for _ in 0..2000 {
//!     ev.step(-20.0); // a 20 g square wave
//! }
//! let r = ev.clearance(0).unwrap();
//! // s = A t^2 / 2 = 0.127 m at t = sqrt(2 * 0.127 / (20 g)) = 36.0 ms
//! assert!((r.t_clearance_s.unwrap() - 0.035_986_7).abs() < 1e-6);
//! ```
#![forbid(unsafe_code)]
#![cfg_attr(not(test), no_std)]

pub mod cfc;
pub mod config;
pub mod evaluator;
pub mod faults;
pub mod kinematics;
pub mod models;
pub mod occupant;
mod predictor;
pub mod ridedown;
pub mod sensing;
pub mod solve;
pub mod summary;
pub mod units;

pub use config::{AccelUnit, Config, ConfigError, MAX_CLEARANCES, SignConvention, TimeOrigin};
pub use evaluator::{ClearanceResult, Evaluator, Phase, StepOutcome};
pub use faults::{FaultCounters, SampleFault};
pub use kinematics::Kinematics;

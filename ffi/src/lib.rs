//! # rttf-ffi
//!
//! A C interface to the `rttf-core` streaming evaluator of the airbag
//! **required time to fire** (RTTF, the "5 in - 30 ms" criterion), built as
//! a `no_std` static library (`librttf_ffi.a`) with a cbindgen header
//! (`include/rttf.h`).
//!
//! * No allocator: the caller reserves [`RTTF_EVALUATOR_SIZE`] bytes aligned
//!   to [`RTTF_EVALUATOR_ALIGN`] (the type [`rttf_evaluator_storage`] has
//!   both) and [`api::rttf_init`] builds the evaluator in it. The pointer to
//!   that storage is the handle.
//! * Every failure is a negative [`rttf_status`]: null pointers, misaligned
//!   or too small storage, storage never initialised, out-of-range
//!   arguments, and one code per configuration error of `rttf-core`.
//!   Positive codes are warnings: the call did its work, and a sample fault
//!   was found (from the sample itself, so also once its counter has
//!   saturated) and counted.
//! * The closed-form models the firmware needs (spring-mass, ESW, TESW), in
//!   `double`, through `rttf_model_*`.
//! * Never unwinds into C: `panic = "abort"`, and in a release build the
//!   panic handler refers to a symbol defined nowhere, so the C link fails
//!   while any panic path survives optimisation (see `src/panic.rs`).
//!
//! Units are SI (m, s, m/s^2) except the samples, which are in the unit of
//! the configuration (g by default). Signs follow SAE J211-1 by default: a
//! frontal deceleration is a negative x acceleration; travel, velocity change
//! and deceleration are reported positive when the vehicle slows down.
//! Times are measured from time zero of the event (the first sample by
//! default).
//!
//! `unsafe` is denied crate-wide and allowed only in [`api`] and [`sensor`] (the exported
//! functions, which check and dereference the C pointers) and in the panic
//! handler; each `unsafe` block carries a `// SAFETY:` line.
#![cfg_attr(not(any(test, feature = "std")), no_std)]
// The exported types keep their C names, as the header spells them.
#![allow(non_camel_case_types)]

pub mod api;
mod convert;
pub mod sensor;

#[cfg(not(any(test, feature = "std")))]
mod panic;
pub mod types;

pub use types::*;

use core::mem::{align_of, size_of};

/// Clearances one evaluator can hold: 4, fewer than core's
/// `MAX_CLEARANCES` (8; checked at compile time) so that a C evaluator fits
/// `RTTF_EVALUATOR_SIZE` (512 bytes) and a status its fixed arrays; an
/// ECU has a full-size bag and a face bag, a few more for a sled. (A
/// literal, for the header's `#define`.)
pub const RTTF_MAX_CLEARANCES: usize = 4;

/// Bytes to reserve for one evaluator (see `rttf_evaluator_storage`).
///
/// Covers the evaluator on every supported target (x86_64 and
/// thumbv7em-none-eabihf), the belted occupant's state included, with room
/// to grow; checked at compile time.
pub const RTTF_EVALUATOR_SIZE: usize = 512;

/// Alignment, in bytes, of the storage for one evaluator.
pub const RTTF_EVALUATOR_ALIGN: usize = 8;

/// `RTTF_EVALUATOR_SIZE` in 8-byte words (the storage type's array length).
pub const RTTF_EVALUATOR_WORDS: usize = RTTF_EVALUATOR_SIZE / 8;

/// Sentinel for "no step": a step field that is not known yet.
pub const RTTF_NO_STEP: u32 = u32::MAX;

/// Default clearance (free travel to the deployed bag), m: 5 in.
pub const RTTF_DEFAULT_CLEARANCE_M: f32 = 0.127;

/// Default bag inflation time, s: 30 ms.
pub const RTTF_DEFAULT_INFLATION_S: f32 = 0.030;

/// The evaluator type behind the C handle.
///
/// cbindgen:ignore
pub(crate) type Evaluator = rttf_core::Evaluator<RTTF_MAX_CLEARANCES>;

/// The core configuration type for [`Evaluator`].
///
/// cbindgen:ignore
pub(crate) type CoreConfig = rttf_core::Config<RTTF_MAX_CLEARANCES>;

/// Storage for one evaluator, to be reserved by the caller (statically, on
/// the stack or in a pool) and passed to `rttf_init`. Its size is
/// `RTTF_EVALUATOR_SIZE` and its alignment `RTTF_EVALUATOR_ALIGN`; the
/// contents are private.
#[repr(C)]
pub struct rttf_evaluator_storage {
    /// Opaque: written only by the library.
    pub opaque: [u64; RTTF_EVALUATOR_WORDS],
}

/// An initialised evaluator: the handle given to every function after
/// `rttf_init`. It lives in the caller's `rttf_evaluator_storage` (the
/// handle is the address of that storage) and is opaque to C.
pub struct rttf_evaluator {
    /// [`MAGIC`] once initialised.
    pub(crate) magic: u32,
    pub(crate) inner: Evaluator,
}

/// Bytes to reserve for one fire-algorithm sensor (see
/// `rttf_sensor_storage`); checked at compile time.
pub const RTTF_SENSOR_SIZE: usize = 2048;

/// Alignment, in bytes, of the storage for one sensor.
pub const RTTF_SENSOR_ALIGN: usize = 8;

/// `RTTF_SENSOR_SIZE` in 8-byte words.
pub const RTTF_SENSOR_WORDS: usize = RTTF_SENSOR_SIZE / 8;

/// Most parameters any built-in fire algorithm has.
pub const RTTF_ALGORITHM_MAX_PARAMS: usize = 5;

/// Storage for one fire-algorithm sensor, reserved by the caller and passed
/// to `rttf_sensor_init`. Size `RTTF_SENSOR_SIZE`, alignment
/// `RTTF_SENSOR_ALIGN`; the contents are private.
#[repr(C)]
pub struct rttf_sensor_storage {
    /// Opaque: written only by the library.
    pub opaque: [u64; RTTF_SENSOR_WORDS],
}

/// An initialised sensor: a built-in fire algorithm with its decision
/// latched per event (rttf-core's `Sensor<Algorithm>`). It lives in the
/// caller's `rttf_sensor_storage` and is opaque to C.
pub struct rttf_sensor {
    /// [`SENSOR_MAGIC`] once initialised.
    pub(crate) magic: u32,
    pub(crate) inner: rttf_core::sensing::Sensor<rttf_core::sensing::Algorithm>,
}

/// Marks storage initialised by `rttf_sensor_init`.
pub(crate) const SENSOR_MAGIC: u32 = 0x5253_4E53 ^ ((size_of::<rttf_sensor>() as u32) << 16);

/// Marks storage initialised by `rttf_init` ("RTTF" in ASCII, crossed with
/// the layout so a library with another layout rejects it).
pub(crate) const MAGIC: u32 = 0x5254_5446 ^ ((size_of::<rttf_evaluator>() as u32) << 16);

// Compile-time checks, on every target the library is built for.
const _: () = assert!(size_of::<rttf_evaluator>() <= RTTF_EVALUATOR_SIZE);
const _: () = assert!(align_of::<rttf_evaluator>() <= RTTF_EVALUATOR_ALIGN);
const _: () = assert!(size_of::<rttf_evaluator_storage>() == RTTF_EVALUATOR_SIZE);
const _: () = assert!(align_of::<rttf_evaluator_storage>() == RTTF_EVALUATOR_ALIGN);
const _: () = assert!(RTTF_DEFAULT_CLEARANCE_M == rttf_core::config::DEFAULT_CLEARANCE_M);
const _: () = assert!(RTTF_DEFAULT_INFLATION_S == rttf_core::config::DEFAULT_INFLATION_S);
const _: () = assert!(RTTF_MAX_CLEARANCES <= rttf_core::MAX_CLEARANCES);
const _: () = assert!(size_of::<rttf_sensor>() <= RTTF_SENSOR_SIZE);
const _: () = assert!(align_of::<rttf_sensor>() <= RTTF_SENSOR_ALIGN);
const _: () = assert!(size_of::<rttf_sensor_storage>() == RTTF_SENSOR_SIZE);
const _: () = assert!(align_of::<rttf_sensor_storage>() == RTTF_SENSOR_ALIGN);
const _: () = assert!(RTTF_ALGORITHM_MAX_PARAMS == rttf_core::sensing::AlgorithmKind::MAX_PARAMS);
// The C kinds are rttf-core's codes (one definition: a new or renumbered
// kind breaks the build here).
const _: () = {
    use rttf_core::sensing::AlgorithmKind as K;
    assert!(RTTF_ALGORITHM_DV_GATE == K::DvGate.code() as u32);
    assert!(RTTF_ALGORITHM_WINDOW == K::Window.code() as u32);
    assert!(RTTF_ALGORITHM_PREDICTED == K::Predicted.code() as u32);
    assert!(RTTF_ALGORITHM_IMMUNITY == K::Immunity.code() as u32);
    assert!(RTTF_ALGORITHM_VT_BOUNDARY == K::VtBoundary.code() as u32);
    assert!(RTTF_ALGORITHM_COMBINED == K::Combined.code() as u32);
    assert!(K::ALL.len() == 6);
};
// The layout of rttf_sensing_input (the plug-in ABI's) is asserted where
// it is declared, in rttf-c-abi.

#[cfg(test)]
mod tests;

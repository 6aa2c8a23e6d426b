//! # rttf-link
//!
//! The hardware-in-loop replay protocol between a host (the simulator,
//! `rttf-sim replay`) and a device running [`rttf_core::Evaluator`] (the
//! firmware, or the software [`device::EvaluatorApp`]). It is defined once
//! here and used by both ends: `no_std`, no allocation, no `unsafe`, no
//! panicking code path (indexing, `unwrap` and unchecked arithmetic are
//! denied by lints outside tests).
//!
//! ## Frames
//!
//! Each message is one frame. A frame is encoded with COBS (Consistent
//! Overhead Byte Stuffing, via the [`cobs`] crate), so that its bytes never
//! contain `0x00`, and is followed by a single `0x00` delimiter. Senders may
//! put extra `0x00` bytes between frames (the host sends one before its first
//! frame and before every retransmission, to flush a half-received frame);
//! receivers ignore empty frames. Before COBS encoding a frame is:
//!
//! | offset    | bytes | field                                                        |
//! |-----------|-------|--------------------------------------------------------------|
//! | 0         | 1     | protocol version, [`frame::VERSION`] (= 3)                   |
//! | 1         | 1     | message kind ([`message::Kind`]; bit 7 set: device to host)  |
//! | 2         | 2     | sequence number, `u16` little-endian, the sender's frame counter (wraps) |
//! | 4         | n     | payload, kind-specific, `n` fixed or fixed by a count in it   |
//! | 4 + n     | 4     | CRC-32C (Castagnoli, `CRC_32_ISCSI`) of bytes `0 .. 4 + n`, little-endian |
//!
//! A frame is at most [`frame::MAX_FRAME_LEN`] bytes decoded (below the 254
//! bytes of one COBS block, so the overhead is exactly one byte) and
//! [`frame::MAX_WIRE_LEN`] bytes on the wire with its delimiter. All
//! multi-byte fields are little-endian; `f32` values travel as their IEEE-754
//! bit patterns, so samples are bit-exact. Optional `f32` values use NaN as
//! "none", optional `u32` steps use `u32::MAX`.
//!
//! ## Payloads
//!
//! Host to device:
//!
//! | kind | message     | payload                                                          |
//! |------|-------------|------------------------------------------------------------------|
//! | 0x01 | `Configure` | session `u32`, then [`LinkConfig`]: 12 `f32` (period, inflation, full scale, impact speed, threshold, debounce, end quiet, max event, fire gate, then the restraint: slack m, natural frequency Hz, damping ratio, all 0 without one), unit, sign, origin, flags (bit 0 impact speed given, bit 1 fire on predictor, bit 2 fire on command, bit 3 restraint given: the belted occupant, `rttf_core::occupant`), clearance count `k` (1..=8), `k` `f32` clearances, then the fire algorithm ([`LinkAlgorithm`]): its code (0 none, 1 `dv-gate`, 2 `window`, 3 `predicted`, 4 `immunity`, 5 `vt-boundary`, 6 `combined`: [`rttf_core::sensing::AlgorithmKind::code`]), parameter count `p` (the length of that algorithm's table, 0 for none), `p` `f32` parameters in table order ([`rttf_core::sensing::AlgorithmKind::params`]): `59 + 4k + 4p` bytes |
//! | 0x02 | `Samples`   | [`SampleBlock`]: first sample index `u32`, count `m` (1..=32), `m` `f32` samples: `5 + 4m` bytes |
//! | 0x03 | `Fire`      | empty: the sensing algorithm's fire command at the current step  |
//! | 0x04 | `Reset`     | empty: forget the event and the core's counters, sample index back to 0 |
//!
//! Device to host, one reply to every valid host frame, echoing its sequence number:
//!
//! | kind | message  | payload |
//! |------|----------|---------|
//! | 0x81 | `Status` | [`Status`]: ack seq `u16`, session `u32`, next sample index `u32`, sample digest `u32` ([`SampleDigest`]), step `u32`, phase, flags (bit 0 degraded, bit 1 fire line driven, bit 2 fired in this event), reached mask, fire-required mask, travel `f32`, delta-v `f32`, fire step `u32`, the algorithm's latched fire step `u32` (`Sensor::fire_step`), the algorithm's code `u8` (0 none), fire pulses `u32`, events `u32`, 5 core fault counters (NaN, infinite, saturated, gaps, missing samples), fire commands ignored, 10 link counters ([`LinkStats`], `u32` each), the belted occupant's travel `f32` (NaN without a restraint), clearance count `k`, then per clearance t_clearance `f32`, RTTF `f32`, known step `u32`, fire-required step `u32` (the configured occupant's requirement: belted with a restraint): `116 + 16k` bytes |
//! | 0x82 | `Error`  | [`ErrorReport`]: ack seq `u16`, code, detail: 4 bytes |
//!
//! A fire algorithm in the `Configure` runs on the device beside the
//! evaluator, latched per event (`rttf_core::sensing::Sensor`), and its fire
//! decision drives the fire line (beside the predictor and the `Fire` command
//! as [`FirePolicy`] says). An unknown algorithm code is a typed decode error
//! ([`MessageError::UnknownAlgorithm`], answered [`ErrorCode::UnknownAlgorithm`]),
//! a parameter count that is not the table's is
//! [`MessageError::AlgorithmParamCount`] (answered
//! [`ErrorCode::AlgorithmRejected`], detail `0xff`), and a value outside its
//! table range is refused by the device ([`ErrorCode::AlgorithmRejected`],
//! detail the parameter's index).
//!
//! Versions: 1, the first; 2 adds the fire algorithm to `Configure` and its
//! fire step and code to `Status`; 3 adds the sample digest to `Status`; 4 adds the restraint to `Configure` and the belted occupant's travel to `Status` (the clearance results then follow the belted occupant). A frame of another version is refused
//! ([`ErrorCode::UnsupportedVersion`]).
//!
//! ## Faults
//!
//! Both ends run the same [`frame::FrameDecoder`] (one byte at a time, fit for
//! a UART interrupt) and the same [`stats::SeqTracker`], and count in
//! [`LinkStats`]:
//!
//! * corrupt frames (bad COBS, wrong length, bad CRC) are dropped and counted;
//!   a valid CRC with a bad version, kind or field is counted as malformed and
//!   answered with an [`ErrorReport`];
//! * a gap in the frame sequence numbers counts the lost frames; an older
//!   sequence number is out of order (dropped), a repeat of the last one is a
//!   duplicate (not applied again: the device re-sends its last reply);
//! * a gap in the sample index of `Samples` frames is handed to the device
//!   application as a gap of that many samples, which the evaluator gets as
//!   [`rttf_core::Evaluator::report_gap`]; samples behind the index already
//!   reached are never applied.
//!
//! So a fault either loses samples, which are then reported as missing, or is
//! recovered by a retransmission; it never turns into a wrong sample. Every
//! `Status` carries the [`SampleDigest`] of the samples applied, with which
//! the host proves it: the digest of what it sent must equal the device's.
//!
//! ## Modules
//!
//! * [`frame`]: COBS + CRC framing, streaming decoder.
//! * [`message`]: the messages and their payload encoding.
//! * [`stats`]: counters and sequence tracking.
//! * [`digest`]: the running digest of the samples a device applied.
//! * `inject` (feature `inject`): a fault-injecting [`host::Transport`]
//!   for fault campaigns.
//! * [`device`]: the device end ([`device::DeviceLink`]) over an
//!   [`device::Application`].
//! * [`host`]: the lockstep host session over a byte [`host::Transport`].
#![forbid(unsafe_code)]
#![cfg_attr(not(test), no_std)]
#![cfg_attr(
    not(test),
    deny(
        clippy::indexing_slicing,
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::unreachable,
        clippy::todo,
        clippy::unimplemented,
        clippy::arithmetic_side_effects
    )
)]

#[cfg(feature = "std")]
extern crate std;

pub mod device;
pub mod digest;
pub mod frame;
pub mod host;
#[cfg(feature = "inject")]
pub mod inject;
pub mod message;
pub mod stats;
mod wire;

pub use device::{Application, DeviceLink, EvaluatorApp, Refusal};
pub use digest::SampleDigest;
pub use frame::{FrameDecoder, FrameError, MAX_FRAME_LEN, MAX_WIRE_LEN, RawFrame};
#[cfg(feature = "std")]
pub use host::IoTransport;
pub use host::{
    HostSession, HostStats, Loopback, ReplayOptions, Reply, SessionError, SessionPolicy, Transport,
};
pub use message::{
    AlgorithmRejected, ClearanceStatus, ErrorCode, ErrorReport, FirePolicy, Kind, LinkAlgorithm,
    LinkConfig, LinkPhase, MAX_ALGORITHM_PARAMS, MAX_CLEARANCES, MAX_SAMPLES_PER_FRAME, Message,
    MessageError, SampleBlock, Status, WireError, decode_wire,
};
pub use stats::{LinkStats, SeqCheck, SeqTracker};

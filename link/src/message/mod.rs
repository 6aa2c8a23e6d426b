//! The messages of the replay protocol: their types (here), their payload
//! encoding (`codec.rs`: every message's bytes, [`Message::encode`],
//! [`Message::decode`], [`decode_wire`]) and the configuration a
//! `Configure` carries (`config.rs`: [`LinkConfig`], the mirror of core's
//! [`rttf_core::Config`], and [`LinkAlgorithm`]).

pub use rttf_core::sensing::FirePolicy;
use rttf_core::sensing::{Algorithm, AlgorithmKind};
use rttf_core::{ConfigError, Evaluator, FaultCounters, Phase};

use crate::stats::LinkStats;
use crate::wire::LengthError;

mod codec;
mod config;

pub use crate::frame::MAX_PAYLOAD_LEN;
pub use codec::{WireError, decode_wire};
pub use config::{AlgorithmRejected, LinkAlgorithm, LinkConfig};

/// Most clearances a `Configure` or `Status` carries: core's
/// [`rttf_core::MAX_CLEARANCES`], all an evaluator holds.
pub use rttf_core::MAX_CLEARANCES;
/// Most samples in one `Samples` frame.
pub const MAX_SAMPLES_PER_FRAME: usize = 32;
/// Most fire-algorithm parameters a `Configure` carries (at least the
/// longest table of [`AlgorithmKind::params`], checked at compile time).
pub const MAX_ALGORITHM_PARAMS: usize = 8;
const _: () = assert!(AlgorithmKind::MAX_PARAMS <= MAX_ALGORITHM_PARAMS);

/// Message kinds (byte 1 of a frame). Bit 7 is set on device-to-host kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Kind {
    /// Host to device: build the evaluator.
    Configure = 0x01,
    /// Host to device: samples.
    Samples = 0x02,
    /// Host to device: the sensing algorithm's fire command.
    Fire = 0x03,
    /// Host to device: reset the evaluator.
    Reset = 0x04,
    /// Device to host: state after a request.
    Status = 0x81,
    /// Device to host: a request was refused.
    Error = 0x82,
}

impl Kind {
    /// The kind of a frame's kind byte.
    pub fn from_u8(b: u8) -> Option<Self> {
        Some(match b {
            0x01 => Kind::Configure,
            0x02 => Kind::Samples,
            0x03 => Kind::Fire,
            0x04 => Kind::Reset,
            0x81 => Kind::Status,
            0x82 => Kind::Error,
            _ => return None,
        })
    }

    /// Whether the device sends this kind.
    pub fn from_device(self) -> bool {
        (self as u8) & 0x80 != 0
    }
}

/// Why a frame with a valid CRC was not a valid message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MessageError {
    /// Another protocol version.
    Version(u8),
    /// An unknown message kind.
    UnknownKind(u8),
    /// The payload length does not fit the kind (or its count field).
    Length,
    /// A field holds a value outside its range (an enum code, a count).
    InvalidField,
    /// A `Configure` names a fire algorithm code that is none of
    /// [`AlgorithmKind`]'s (0 is "no algorithm").
    UnknownAlgorithm(u8),
    /// A `Configure`'s parameter count is not the length of the named
    /// algorithm's table.
    AlgorithmParamCount {
        /// The algorithm.
        kind: AlgorithmKind,
        /// The count received.
        got: u8,
    },
}

impl From<LengthError> for MessageError {
    fn from(_: LengthError) -> Self {
        MessageError::Length
    }
}

impl core::fmt::Display for MessageError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            MessageError::Version(v) => write!(f, "unsupported protocol version {v}"),
            MessageError::UnknownKind(k) => write!(f, "unknown message kind 0x{k:02x}"),
            MessageError::Length => f.write_str("payload length does not match the message"),
            MessageError::InvalidField => f.write_str("a field is out of range"),
            MessageError::UnknownAlgorithm(c) => write!(f, "unknown fire algorithm code {c}"),
            MessageError::AlgorithmParamCount { kind, got } => write!(
                f,
                "fire algorithm {kind} has {} parameters, the frame carries {got}",
                kind.params().len()
            ),
        }
    }
}

impl core::error::Error for MessageError {}

/// One to [`MAX_SAMPLES_PER_FRAME`] consecutive samples (`Samples`).
#[derive(Clone, Copy, Debug)]
pub struct SampleBlock {
    /// Index of the first sample in the replayed stream (0 after
    /// `Configure` or `Reset`).
    pub first_index: u32,
    len: u8,
    samples: [f32; MAX_SAMPLES_PER_FRAME],
}

impl PartialEq for SampleBlock {
    /// Bit-exact: NaN payloads compare too.
    fn eq(&self, other: &Self) -> bool {
        self.first_index == other.first_index
            && self.samples().len() == other.samples().len()
            && self
                .samples()
                .iter()
                .zip(other.samples())
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

impl SampleBlock {
    /// A block of 1 to [`MAX_SAMPLES_PER_FRAME`] samples; `None` otherwise.
    pub fn new(first_index: u32, samples: &[f32]) -> Option<Self> {
        if samples.is_empty() || samples.len() > MAX_SAMPLES_PER_FRAME {
            return None;
        }
        let mut buf = [0.0; MAX_SAMPLES_PER_FRAME];
        for (d, s) in buf.iter_mut().zip(samples) {
            *d = *s;
        }
        Some(Self {
            first_index,
            len: samples.len() as u8,
            samples: buf,
        })
    }

    /// The samples.
    pub fn samples(&self) -> &[f32] {
        self.samples.get(..self.len as usize).unwrap_or(&[])
    }

    /// Index one past the last sample.
    pub fn end_index(&self) -> u32 {
        self.first_index.saturating_add(u32::from(self.len))
    }
}

/// The evaluator's phase on the wire, with "not configured".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[repr(u8)]
pub enum LinkPhase {
    /// No valid `Configure` yet.
    #[default]
    NotConfigured = 0,
    /// [`Phase::AwaitingFirstSample`].
    AwaitingFirstSample = 1,
    /// [`Phase::Armed`].
    Armed = 2,
    /// [`Phase::Debouncing`].
    Debouncing = 3,
    /// [`Phase::InEvent`].
    InEvent = 4,
    /// [`Phase::Latched`].
    Latched = 5,
}

impl From<Phase> for LinkPhase {
    fn from(p: Phase) -> Self {
        match p {
            Phase::AwaitingFirstSample => LinkPhase::AwaitingFirstSample,
            Phase::Armed => LinkPhase::Armed,
            Phase::Debouncing => LinkPhase::Debouncing,
            Phase::InEvent => LinkPhase::InEvent,
            Phase::Latched => LinkPhase::Latched,
        }
    }
}

/// One clearance's result in a [`Status`]: the evaluator's requirement,
/// the configured occupant's (the belted one when the `Configure` carried a
/// restraint; `rttf_core::ClearanceResult`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ClearanceStatus {
    /// Time the configured occupant's travel reached the clearance, s from
    /// time zero.
    pub t_clearance_s: Option<f32>,
    /// Required time to fire, s from time zero.
    pub rttf_s: Option<f32>,
    /// Step at which the RTTF became known.
    pub known_step: Option<u32>,
    /// Step at which the reference predictor first required fire.
    pub fire_required_step: Option<u32>,
}

/// The device's state after a request (`Status`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Status {
    /// Sequence number of the host frame this answers.
    pub ack_seq: u16,
    /// Session of the last `Configure` accepted (0 before one).
    pub session: u32,
    /// Sample index the device expects next (samples applied plus gaps).
    pub next_sample: u32,
    /// [`crate::SampleDigest`] of the samples the device applied in this
    /// session (since `Configure` or the last `Reset`).
    pub sample_digest: u32,
    /// Evaluator step index (from time zero).
    pub step_index: u32,
    /// Evaluator phase.
    pub phase: LinkPhase,
    /// A fault touched the current event.
    pub degraded: bool,
    /// The fire line is driven now.
    pub fire_line_active: bool,
    /// The fire line was driven in the current event.
    pub fired: bool,
    /// Bit `i`: clearance `i` reached (by the configured occupant).
    pub reached_mask: u8,
    /// Bit `i`: the reference predictor requires fire for clearance `i`.
    pub fire_required_mask: u8,
    /// Occupant free-flight travel, m.
    pub travel_m: f32,
    /// Velocity change, m/s.
    pub delta_v_mps: f32,
    /// Step of the fire command recorded by the evaluator.
    pub fire_step: Option<u32>,
    /// The configured fire algorithm's latched fire step in the current (or
    /// last) event (`Sensor::fire_step`); `None` before it fired or without
    /// an algorithm.
    pub sensor_fire_step: Option<u32>,
    /// The fire algorithm the device runs (`None`: none configured).
    pub algorithm: Option<AlgorithmKind>,
    /// Fire-line pulses since configuration (should never exceed events).
    pub fire_pulses: u32,
    /// Events started since configuration or reset.
    pub events: u32,
    /// The evaluator's fault counters.
    pub faults: FaultCounters,
    /// Fire commands ignored: outside an event, or after the fire line was
    /// already driven in it.
    pub fire_ignored: u32,
    /// The device's link counters.
    pub link: LinkStats,
    /// The belted occupant's travel relative to the vehicle, m, when the
    /// `Configure` carried a restraint (`None` without one): it is in the
    /// comparison of every status, so the occupant's state is checked step
    /// for step, not only its crossings.
    pub occupant_travel_m: Option<f32>,
    /// Clearances reported.
    pub clearance_count: u8,
    /// Per clearance results; the first `clearance_count` are used.
    pub clearances: [ClearanceStatus; MAX_CLEARANCES],
}

impl Status {
    /// Fills in the fire algorithm's part (its latched fire step and code),
    /// or leaves it empty without one.
    pub fn set_sensor(&mut self, sensor: Option<&rttf_core::sensing::Sensor<Algorithm>>) {
        if let Some(sensor) = sensor {
            self.sensor_fire_step = sensor.fire_step();
            self.algorithm = Some(sensor.algorithm().kind());
        }
    }
}

impl Status {
    /// The evaluator's part of a status (link fields zero, fire line idle).
    pub fn from_evaluator<const N: usize>(ev: &Evaluator<N>) -> Self {
        let mut clearances = [ClearanceStatus::default(); MAX_CLEARANCES];
        let mut count = 0u8;
        for (i, slot) in clearances.iter_mut().enumerate() {
            let Some(r) = ev.clearance(i) else { break };
            *slot = ClearanceStatus {
                t_clearance_s: r.t_clearance_s,
                rttf_s: r.rttf_s,
                known_step: r.known_step,
                fire_required_step: r.fire_required_step,
            };
            count = count.saturating_add(1);
        }
        Self {
            step_index: ev.step_index(),
            phase: ev.phase().into(),
            degraded: ev.degraded(),
            reached_mask: ev.reached_mask(),
            fire_required_mask: ev.fire_required_mask(),
            travel_m: ev.travel(),
            delta_v_mps: ev.delta_v(),
            occupant_travel_m: ev
                .occupant()
                .map(rttf_core::occupant::RestrainedOccupant::travel),
            fire_step: ev.fire_step(),
            events: ev.events(),
            faults: *ev.faults(),
            clearance_count: count,
            clearances,
            ..Self::default()
        }
    }

    /// The clearances reported.
    pub fn clearances(&self) -> &[ClearanceStatus] {
        let n = (self.clearance_count as usize).min(MAX_CLEARANCES);
        self.clearances.get(..n).unwrap_or(&[])
    }
}

/// Why the device refused a request (`Error`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum ErrorCode {
    /// Samples, fire or reset before a valid `Configure`.
    NotConfigured = 1,
    /// The configuration was rejected; the detail is the
    /// [`ConfigError`] discriminant (its declaration order).
    ConfigRejected = 2,
    /// Samples behind the sample index already reached (never applied).
    StaleSamples = 3,
    /// A frame with a valid CRC but an invalid payload; the detail is the
    /// frame's kind byte.
    Malformed = 4,
    /// Another protocol version; the detail is the version received.
    UnsupportedVersion = 5,
    /// An unknown or device-to-host kind; the detail is the kind byte.
    UnsupportedKind = 6,
    /// A `Configure` named an unknown fire algorithm; the detail is its code.
    UnknownAlgorithm = 7,
    /// A `Configure`'s fire algorithm parameters were refused; the detail is
    /// the index of the first parameter out of range in the table, or
    /// `0xff` for a parameter count that is not the table's.
    AlgorithmRejected = 8,
}

impl core::fmt::Display for ErrorCode {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            ErrorCode::NotConfigured => "device not configured",
            ErrorCode::ConfigRejected => "configuration rejected",
            ErrorCode::StaleSamples => "stale samples (behind the sample index)",
            ErrorCode::Malformed => "malformed message",
            ErrorCode::UnsupportedVersion => "unsupported protocol version",
            ErrorCode::UnsupportedKind => "unsupported message kind",
            ErrorCode::UnknownAlgorithm => "unknown fire algorithm",
            ErrorCode::AlgorithmRejected => "fire algorithm parameter rejected",
        })
    }
}

/// A refused request.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ErrorReport {
    /// Sequence number of the host frame this answers.
    pub ack_seq: u16,
    /// What went wrong.
    pub code: ErrorCode,
    /// Code-specific detail (see [`ErrorCode`]).
    pub detail: u8,
}

impl ErrorReport {
    /// A configuration rejected by [`rttf_core::Config::validate`].
    pub fn config_rejected(ack_seq: u16, e: ConfigError) -> Self {
        Self {
            ack_seq,
            code: ErrorCode::ConfigRejected,
            detail: e.code(),
        }
    }
}

impl ErrorReport {
    /// Fire algorithm parameters refused by the device.
    pub fn algorithm_rejected(ack_seq: u16, e: AlgorithmRejected) -> Self {
        Self {
            ack_seq,
            code: ErrorCode::AlgorithmRejected,
            detail: e.index,
        }
    }
}

impl core::fmt::Display for ErrorReport {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{} (detail {}, request {})",
            self.code, self.detail, self.ack_seq
        )
    }
}

/// A protocol message.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // no_std: no box; a message lives on the stack briefly
pub enum Message {
    /// Host to device: start a session and build the evaluator.
    Configure {
        /// Session identifier chosen by the host, echoed in every `Status`:
        /// a `Configure` with a new one always starts a new session, one with
        /// the same sequence number and session is a retransmission.
        session: u32,
        /// The evaluator configuration.
        config: LinkConfig,
    },
    /// Host to device: samples.
    Samples(SampleBlock),
    /// Host to device: fire command.
    Fire,
    /// Host to device: reset.
    Reset,
    /// Device to host: state.
    Status(Status),
    /// Device to host: refusal.
    Error(ErrorReport),
}

impl Message {
    /// This message's kind.
    pub fn kind(&self) -> Kind {
        match self {
            Message::Configure { .. } => Kind::Configure,
            Message::Samples(_) => Kind::Samples,
            Message::Fire => Kind::Fire,
            Message::Reset => Kind::Reset,
            Message::Status(_) => Kind::Status,
            Message::Error(_) => Kind::Error,
        }
    }
}

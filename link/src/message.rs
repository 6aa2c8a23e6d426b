//! The messages of the replay protocol and their payload encoding.

use rttf_core::sensing::{Algorithm, AlgorithmKind, ParamError};
use rttf_core::{
    AccelUnit, Config, ConfigError, Evaluator, FaultCounters, Phase, SignConvention, TimeOrigin,
};

use crate::frame::{self, FrameError, MAX_FRAME_LEN, RawFrame, VERSION};
use crate::stats::{LinkStats, bump};
use crate::wire::{LengthError, Reader, Writer};

/// Most clearances a `Configure` or `Status` carries (the evaluator's limit).
pub const MAX_CLEARANCES: usize = 8;
/// Most samples in one `Samples` frame.
pub const MAX_SAMPLES_PER_FRAME: usize = 32;
/// Most fire-algorithm parameters a `Configure` carries (at least the
/// longest table of [`AlgorithmKind::params`], checked at compile time).
pub const MAX_ALGORITHM_PARAMS: usize = 8;
const _: () = assert!(AlgorithmKind::MAX_PARAMS <= MAX_ALGORITHM_PARAMS);

/// The `Configure`'s fixed part: session, 9 `f32`, unit, sign, origin,
/// flags, clearance count, algorithm code, parameter count.
const CONFIGURE_FIXED_LEN: usize = 4 + 9 * 4 + 5 + 2;
const SAMPLES_FIXED_LEN: usize = 4 + 1;
/// The `Status`'s fixed part (the sensor's fire step and algorithm code
/// included).
const STATUS_FIXED_LEN: usize =
    2 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 1 + 5 * 4 + 4 + LinkStats::WIRE_LEN + 1;
const CLEARANCE_STATUS_LEN: usize = 16;
const ERROR_LEN: usize = 4;

/// Longest payload of any message: exactly the frame's limit.
const LONGEST_PAYLOAD: usize = max(
    max(
        CONFIGURE_FIXED_LEN + 4 * MAX_CLEARANCES + 4 * MAX_ALGORITHM_PARAMS,
        SAMPLES_FIXED_LEN + 4 * MAX_SAMPLES_PER_FRAME,
    ),
    max(
        STATUS_FIXED_LEN + CLEARANCE_STATUS_LEN * MAX_CLEARANCES,
        ERROR_LEN,
    ),
);

const _: () = assert!(LONGEST_PAYLOAD == frame::MAX_PAYLOAD_LEN);
pub use frame::MAX_PAYLOAD_LEN;

const fn max(a: usize, b: usize) -> usize {
    if a > b { a } else { b }
}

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

/// The counters' place in a `Status`, and the count of a message that did
/// not decode: the link statistics as the messages carry them.
impl LinkStats {
    /// Bytes on the wire: ten `u32`.
    pub const WIRE_LEN: usize = 40;

    /// Counts a frame whose message did not decode.
    pub fn record_message_error(&mut self, e: MessageError) {
        match e {
            MessageError::Length => bump(&mut self.length_errors, 1),
            MessageError::Version(_)
            | MessageError::UnknownKind(_)
            | MessageError::InvalidField
            | MessageError::UnknownAlgorithm(_)
            | MessageError::AlgorithmParamCount { .. } => {
                bump(&mut self.malformed, 1);
            }
        }
    }

    pub(crate) fn write(&self, w: &mut Writer<'_>) {
        for v in [
            self.frames,
            self.cobs_errors,
            self.crc_errors,
            self.length_errors,
            self.malformed,
            self.lost_frames,
            self.out_of_order,
            self.duplicates,
            self.sample_gaps,
            self.overruns,
        ] {
            w.u32(v);
        }
    }

    pub(crate) fn read(r: &mut Reader<'_>) -> Result<Self, MessageError> {
        Ok(Self {
            frames: r.u32()?,
            cobs_errors: r.u32()?,
            crc_errors: r.u32()?,
            length_errors: r.u32()?,
            malformed: r.u32()?,
            lost_frames: r.u32()?,
            out_of_order: r.u32()?,
            duplicates: r.u32()?,
            sample_gaps: r.u32()?,
            overruns: r.u32()?,
        })
    }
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

/// Which decisions drive the device's fire line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FirePolicy {
    /// Fire when the reference predictor requires fire.
    pub on_predictor: bool,
    /// Fire on a `Fire` command from the host.
    pub on_command: bool,
}

impl Default for FirePolicy {
    fn default() -> Self {
        Self {
            on_predictor: true,
            on_command: true,
        }
    }
}

/// `LinkConfig::from_config` could not carry the configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkConfigError {
    /// More than [`MAX_CLEARANCES`] clearances (or none).
    ClearanceCount,
}

impl core::fmt::Display for LinkConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("the link carries 1 to 8 clearances")
    }
}

impl core::error::Error for LinkConfigError {}

/// A fire algorithm on the wire: its kind and its parameters in table
/// order ([`AlgorithmKind::params`]), SI units.
///
/// The link holds no copy of the parameter tables: the count and order are
/// the table's, and the values are range-checked by [`Algorithm::set_index`]
/// when the device builds the algorithm ([`LinkAlgorithm::to_algorithm`]).
///
/// ```
/// use rttf_core::sensing::Algorithm;
/// use rttf_link::LinkAlgorithm;
/// let a: Algorithm = "window:window=0.01,threshold=1.5".parse().unwrap();
/// let wire = LinkAlgorithm::from_algorithm(&a);
/// assert_eq!(wire.params(), &[0.01, 1.5]);
/// assert_eq!(wire.to_algorithm().unwrap(), a);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkAlgorithm {
    /// Which built-in.
    pub kind: AlgorithmKind,
    /// The values, in table order; the first `kind.params().len()` are used.
    pub values: [f32; MAX_ALGORITHM_PARAMS],
}

/// [`LinkAlgorithm::to_algorithm`] refused a value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlgorithmRejected {
    /// Index of the parameter in the table.
    pub index: u8,
    /// Why (its range, from the table).
    pub error: ParamError,
}

impl LinkAlgorithm {
    /// The kind with its default parameters.
    pub fn defaults(kind: AlgorithmKind) -> Self {
        Self::from_algorithm(&Algorithm::new(kind))
    }

    /// The kind and parameters of `algorithm`.
    pub fn from_algorithm(algorithm: &Algorithm) -> Self {
        let mut values = [0.0; MAX_ALGORITHM_PARAMS];
        for (d, s) in values.iter_mut().zip(algorithm.param_values()) {
            *d = *s;
        }
        Self {
            kind: algorithm.kind(),
            values,
        }
    }

    /// The parameters in use, in table order.
    pub fn params(&self) -> &[f32] {
        let n = self.kind.params().len().min(MAX_ALGORITHM_PARAMS);
        self.values.get(..n).unwrap_or(&[])
    }

    /// Builds the algorithm, checking every value against its table row.
    pub fn to_algorithm(&self) -> Result<Algorithm, AlgorithmRejected> {
        let mut a = Algorithm::new(self.kind);
        for (i, &v) in self.params().iter().enumerate() {
            a.set_index(i, v).map_err(|error| AlgorithmRejected {
                index: i as u8,
                error,
            })?;
        }
        Ok(a)
    }

    fn write(this: Option<&Self>, w: &mut Writer<'_>) {
        match this {
            None => {
                w.u8(0);
                w.u8(0);
            }
            Some(a) => {
                w.u8(a.kind.code());
                let p = a.params();
                w.u8(p.len() as u8);
                for &v in p {
                    w.f32(v);
                }
            }
        }
    }

    fn read(r: &mut Reader<'_>) -> Result<Option<Self>, MessageError> {
        let code = r.u8()?;
        let count = r.u8()?;
        if code == 0 {
            return if count == 0 {
                Ok(None)
            } else {
                Err(MessageError::InvalidField)
            };
        }
        let kind = AlgorithmKind::from_code(code).ok_or(MessageError::UnknownAlgorithm(code))?;
        let n = kind.params().len();
        if count as usize != n || n > MAX_ALGORITHM_PARAMS {
            return Err(MessageError::AlgorithmParamCount { kind, got: count });
        }
        let mut values = [0.0; MAX_ALGORITHM_PARAMS];
        for v in values.iter_mut().take(n) {
            *v = r.f32()?;
        }
        Ok(Some(Self { kind, values }))
    }
}

/// Everything needed to build the same [`Config`] on both ends (`Configure`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkConfig {
    /// Sample period, s.
    pub sample_period_s: f32,
    /// Unit of the samples.
    pub unit: AccelUnit,
    /// Sign convention of the samples.
    pub sign: SignConvention,
    /// Time origin.
    pub origin: TimeOrigin,
    /// Clearances in use (1 to [`MAX_CLEARANCES`]).
    pub clearance_count: u8,
    /// Clearances, m; the first `clearance_count` are used.
    pub clearances_m: [f32; MAX_CLEARANCES],
    /// Bag inflation time, s.
    pub inflation_s: f32,
    /// Sensor full scale in the input unit (`f32::INFINITY` for none).
    pub full_scale: f32,
    /// Impact speed, m/s, if known.
    pub impact_speed_mps: Option<f32>,
    /// Event threshold, m/s^2.
    pub event_threshold_mps2: f32,
    /// Debounce time, s.
    pub debounce_s: f32,
    /// Quiet time that ends an event, s.
    pub end_quiet_s: f32,
    /// Longest event, s.
    pub max_event_s: f32,
    /// Reference predictor's velocity-change gate, m/s.
    pub fire_gate_mps: f32,
    /// What drives the device's fire line.
    pub fire_policy: FirePolicy,
    /// The fire algorithm the device runs beside the evaluator
    /// (`Sensor<Algorithm>`, latched per event); when given, its decision
    /// drives the fire line too, and every `Status` carries its fire step.
    pub algorithm: Option<LinkAlgorithm>,
}

impl LinkConfig {
    /// Carries `config` (every field), with the default fire policy.
    pub fn from_config<const N: usize>(config: &Config<N>) -> Result<Self, LinkConfigError> {
        let used = config.clearances();
        if used.is_empty() || used.len() > MAX_CLEARANCES || config.clearance_count > N {
            return Err(LinkConfigError::ClearanceCount);
        }
        let mut clearances_m = [0.0; MAX_CLEARANCES];
        for (dst, src) in clearances_m.iter_mut().zip(used) {
            *dst = *src;
        }
        // Every field by name, no `..`: a new core field does not compile
        // here until the link carries it.
        let Config {
            sample_period_s,
            unit,
            sign,
            clearances_m: _,
            clearance_count: _,
            inflation_s,
            full_scale,
            impact_speed_mps,
            origin,
            event_threshold_mps2,
            debounce_s,
            end_quiet_s,
            max_event_s,
            fire_gate_mps,
        } = *config;
        Ok(Self {
            sample_period_s,
            unit,
            sign,
            origin,
            clearance_count: used.len() as u8,
            clearances_m,
            inflation_s,
            full_scale,
            impact_speed_mps,
            event_threshold_mps2,
            debounce_s,
            end_quiet_s,
            max_event_s,
            fire_gate_mps,
            fire_policy: FirePolicy::default(),
            algorithm: None,
        })
    }

    /// Sets the fire algorithm the device runs.
    #[must_use]
    pub fn with_algorithm(mut self, algorithm: &Algorithm) -> Self {
        self.algorithm = Some(LinkAlgorithm::from_algorithm(algorithm));
        self
    }

    /// Sets the fire policy.
    #[must_use]
    pub fn with_fire_policy(mut self, policy: FirePolicy) -> Self {
        self.fire_policy = policy;
        self
    }

    /// The clearances in use, m.
    pub fn clearances(&self) -> &[f32] {
        let n = (self.clearance_count as usize).min(MAX_CLEARANCES);
        self.clearances_m.get(..n).unwrap_or(&[])
    }

    /// The same [`Config`] for an evaluator of capacity `N`. Not validated
    /// here: [`Evaluator::new`] does (more clearances than `N` is its
    /// `TooManyClearances`).
    pub fn to_config<const N: usize>(&self) -> Config<N> {
        // The clearances as the builder records them (a count over `N` is
        // kept for validation to report); every other field by name, with
        // no `..`: a new core field does not compile here.
        let with = Config::<N>::new(self.sample_period_s).with_clearances(self.clearances());
        Config {
            sample_period_s: self.sample_period_s,
            unit: self.unit,
            sign: self.sign,
            clearances_m: with.clearances_m,
            clearance_count: with.clearance_count,
            inflation_s: self.inflation_s,
            full_scale: self.full_scale,
            impact_speed_mps: self.impact_speed_mps,
            origin: self.origin,
            event_threshold_mps2: self.event_threshold_mps2,
            debounce_s: self.debounce_s,
            end_quiet_s: self.end_quiet_s,
            max_event_s: self.max_event_s,
            fire_gate_mps: self.fire_gate_mps,
        }
    }

    fn write(&self, w: &mut Writer<'_>) {
        for v in [
            self.sample_period_s,
            self.inflation_s,
            self.full_scale,
            self.impact_speed_mps.unwrap_or(0.0),
            self.event_threshold_mps2,
            self.debounce_s,
            self.end_quiet_s,
            self.max_event_s,
            self.fire_gate_mps,
        ] {
            w.f32(v);
        }
        w.u8(match self.unit {
            AccelUnit::G => 0,
            AccelUnit::MetrePerSecondSquared => 1,
        });
        w.u8(match self.sign {
            SignConvention::SaeJ211 => 0,
            SignConvention::DecelerationPositive => 1,
        });
        w.u8(match self.origin {
            TimeOrigin::FirstSample => 0,
            TimeOrigin::Threshold => 1,
        });
        w.u8(u8::from(self.impact_speed_mps.is_some())
            | (u8::from(self.fire_policy.on_predictor) << 1)
            | (u8::from(self.fire_policy.on_command) << 2));
        let used = self.clearances();
        w.u8(used.len() as u8);
        for &c in used {
            w.f32(c);
        }
        LinkAlgorithm::write(self.algorithm.as_ref(), w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, MessageError> {
        let mut f = [0.0f32; 9];
        for v in &mut f {
            *v = r.f32()?;
        }
        let [
            sample_period_s,
            inflation_s,
            full_scale,
            v0,
            event_threshold_mps2,
            debounce_s,
            end_quiet_s,
            max_event_s,
            fire_gate_mps,
        ] = f;
        let unit = match r.u8()? {
            0 => AccelUnit::G,
            1 => AccelUnit::MetrePerSecondSquared,
            _ => return Err(MessageError::InvalidField),
        };
        let sign = match r.u8()? {
            0 => SignConvention::SaeJ211,
            1 => SignConvention::DecelerationPositive,
            _ => return Err(MessageError::InvalidField),
        };
        let origin = match r.u8()? {
            0 => TimeOrigin::FirstSample,
            1 => TimeOrigin::Threshold,
            _ => return Err(MessageError::InvalidField),
        };
        let flags = r.u8()?;
        if flags & !0b111 != 0 {
            return Err(MessageError::InvalidField);
        }
        let count = r.u8()?;
        if count == 0 || count as usize > MAX_CLEARANCES {
            return Err(MessageError::InvalidField);
        }
        let mut clearances_m = [0.0; MAX_CLEARANCES];
        for c in clearances_m.iter_mut().take(count as usize) {
            *c = r.f32()?;
        }
        let algorithm = LinkAlgorithm::read(r)?;
        Ok(Self {
            sample_period_s,
            unit,
            sign,
            origin,
            clearance_count: count,
            clearances_m,
            inflation_s,
            full_scale,
            impact_speed_mps: (flags & 1 != 0).then_some(v0),
            event_threshold_mps2,
            debounce_s,
            end_quiet_s,
            max_event_s,
            fire_gate_mps,
            fire_policy: FirePolicy {
                on_predictor: flags & 0b10 != 0,
                on_command: flags & 0b100 != 0,
            },
            algorithm,
        })
    }
}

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

    fn write(&self, w: &mut Writer<'_>) {
        w.u32(self.first_index);
        w.u8(self.len);
        for &x in self.samples() {
            w.f32(x);
        }
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, MessageError> {
        let first_index = r.u32()?;
        let len = r.u8()?;
        if len == 0 || len as usize > MAX_SAMPLES_PER_FRAME {
            return Err(MessageError::InvalidField);
        }
        let mut samples = [0.0; MAX_SAMPLES_PER_FRAME];
        for s in samples.iter_mut().take(len as usize) {
            *s = r.f32()?;
        }
        Ok(Self {
            first_index,
            len,
            samples,
        })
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

impl LinkPhase {
    fn from_u8(b: u8) -> Option<Self> {
        Some(match b {
            0 => LinkPhase::NotConfigured,
            1 => LinkPhase::AwaitingFirstSample,
            2 => LinkPhase::Armed,
            3 => LinkPhase::Debouncing,
            4 => LinkPhase::InEvent,
            5 => LinkPhase::Latched,
            _ => return None,
        })
    }
}

/// One clearance's result in a [`Status`].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ClearanceStatus {
    /// Time the travel reached the clearance, s from time zero.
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
    /// Bit `i`: clearance `i` reached.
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

    fn write(&self, w: &mut Writer<'_>) {
        w.u16(self.ack_seq);
        w.u32(self.session);
        w.u32(self.next_sample);
        w.u32(self.sample_digest);
        w.u32(self.step_index);
        w.u8(self.phase as u8);
        w.u8(u8::from(self.degraded)
            | (u8::from(self.fire_line_active) << 1)
            | (u8::from(self.fired) << 2));
        w.u8(self.reached_mask);
        w.u8(self.fire_required_mask);
        w.f32(self.travel_m);
        w.f32(self.delta_v_mps);
        w.opt_u32(self.fire_step);
        w.opt_u32(self.sensor_fire_step);
        w.u8(self.algorithm.map_or(0, AlgorithmKind::code));
        w.u32(self.fire_pulses);
        w.u32(self.events);
        let f = &self.faults;
        for v in [f.nan, f.infinite, f.saturated, f.gaps, f.missing_samples] {
            w.u32(v);
        }
        w.u32(self.fire_ignored);
        self.link.write(w);
        let used = self.clearances();
        w.u8(used.len() as u8);
        for c in used {
            w.opt_f32(c.t_clearance_s);
            w.opt_f32(c.rttf_s);
            w.opt_u32(c.known_step);
            w.opt_u32(c.fire_required_step);
        }
    }

    // The struct update keeps decoding valid if the core adds a counter.
    #[allow(clippy::needless_update)]
    fn read(r: &mut Reader<'_>) -> Result<Self, MessageError> {
        let ack_seq = r.u16()?;
        let session = r.u32()?;
        let next_sample = r.u32()?;
        let sample_digest = r.u32()?;
        let step_index = r.u32()?;
        let phase = LinkPhase::from_u8(r.u8()?).ok_or(MessageError::InvalidField)?;
        let flags = r.u8()?;
        if flags & !0b111 != 0 {
            return Err(MessageError::InvalidField);
        }
        let reached_mask = r.u8()?;
        let fire_required_mask = r.u8()?;
        let travel_m = r.f32()?;
        let delta_v_mps = r.f32()?;
        let fire_step = r.opt_u32()?;
        let sensor_fire_step = r.opt_u32()?;
        let algorithm = match r.u8()? {
            0 => None,
            c => Some(AlgorithmKind::from_code(c).ok_or(MessageError::UnknownAlgorithm(c))?),
        };
        let fire_pulses = r.u32()?;
        let events = r.u32()?;
        let faults = FaultCounters {
            nan: r.u32()?,
            infinite: r.u32()?,
            saturated: r.u32()?,
            gaps: r.u32()?,
            missing_samples: r.u32()?,
            ..FaultCounters::default()
        };
        let fire_ignored = r.u32()?;
        let link = LinkStats::read(r)?;
        let count = r.u8()?;
        if count as usize > MAX_CLEARANCES {
            return Err(MessageError::InvalidField);
        }
        let mut clearances = [ClearanceStatus::default(); MAX_CLEARANCES];
        for c in clearances.iter_mut().take(count as usize) {
            *c = ClearanceStatus {
                t_clearance_s: r.opt_f32()?,
                rttf_s: r.opt_f32()?,
                known_step: r.opt_u32()?,
                fire_required_step: r.opt_u32()?,
            };
        }
        Ok(Self {
            ack_seq,
            session,
            next_sample,
            sample_digest,
            step_index,
            phase,
            degraded: flags & 1 != 0,
            fire_line_active: flags & 0b10 != 0,
            fired: flags & 0b100 != 0,
            reached_mask,
            fire_required_mask,
            travel_m,
            delta_v_mps,
            fire_step,
            sensor_fire_step,
            algorithm,
            fire_pulses,
            events,
            faults,
            fire_ignored,
            link,
            clearance_count: count,
            clearances,
        })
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

impl ErrorCode {
    fn from_u8(b: u8) -> Option<Self> {
        Some(match b {
            1 => ErrorCode::NotConfigured,
            2 => ErrorCode::ConfigRejected,
            3 => ErrorCode::StaleSamples,
            4 => ErrorCode::Malformed,
            5 => ErrorCode::UnsupportedVersion,
            6 => ErrorCode::UnsupportedKind,
            7 => ErrorCode::UnknownAlgorithm,
            8 => ErrorCode::AlgorithmRejected,
            _ => return None,
        })
    }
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
    /// A configuration rejected by [`Config::validate`].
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

    /// Encodes the message as a complete wire frame with sequence number
    /// `seq` (COBS, then the `0x00` delimiter) into `out`; returns the
    /// number of bytes. `out` of [`frame::MAX_WIRE_LEN`] bytes always
    /// suffices; `None` only for a smaller one.
    pub fn encode(&self, seq: u16, out: &mut [u8]) -> Option<usize> {
        let mut raw = [0u8; MAX_FRAME_LEN];
        let body_len = {
            let mut w = Writer::new(&mut raw[..]);
            w.u8(VERSION);
            w.u8(self.kind() as u8);
            w.u16(seq);
            match self {
                Message::Configure { session, config } => {
                    w.u32(*session);
                    config.write(&mut w);
                }
                Message::Samples(b) => b.write(&mut w),
                Message::Fire | Message::Reset => {}
                Message::Status(s) => s.write(&mut w),
                Message::Error(e) => {
                    w.u16(e.ack_seq);
                    w.u8(e.code as u8);
                    w.u8(e.detail);
                }
            }
            // Room for the CRC is left by MAX_FRAME_LEN.
            let len = w.finish()?;
            if len > MAX_FRAME_LEN.saturating_sub(frame::CRC_LEN) {
                return None;
            }
            len
        };
        frame::seal(&mut raw, body_len, out)
    }

    /// Decodes the message in a frame whose CRC was checked.
    pub fn decode(frame: &RawFrame<'_>) -> Result<Self, MessageError> {
        if frame.version() != VERSION {
            return Err(MessageError::Version(frame.version()));
        }
        let kind = Kind::from_u8(frame.kind()).ok_or(MessageError::UnknownKind(frame.kind()))?;
        let mut r = Reader::new(frame.payload());
        let msg = match kind {
            Kind::Configure => Message::Configure {
                session: r.u32()?,
                config: LinkConfig::read(&mut r)?,
            },
            Kind::Samples => Message::Samples(SampleBlock::read(&mut r)?),
            Kind::Fire => Message::Fire,
            Kind::Reset => Message::Reset,
            Kind::Status => Message::Status(Status::read(&mut r)?),
            Kind::Error => {
                let ack_seq = r.u16()?;
                let code = ErrorCode::from_u8(r.u8()?).ok_or(MessageError::InvalidField)?;
                let detail = r.u8()?;
                Message::Error(ErrorReport {
                    ack_seq,
                    code,
                    detail,
                })
            }
        };
        r.finish()?;
        Ok(msg)
    }
}

/// Why a complete wire frame did not decode (for [`decode_wire`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WireError {
    /// No complete frame in the bytes.
    Incomplete,
    /// The frame was dropped.
    Frame(FrameError),
    /// The frame held no valid message.
    Message(MessageError),
}

/// Decodes the first frame in `bytes` (a convenience for tests and tools;
/// streams use a [`frame::FrameDecoder`]): its sequence number and message.
pub fn decode_wire(bytes: &[u8]) -> Result<(u16, Message), WireError> {
    let mut d = frame::FrameDecoder::new();
    for &b in bytes {
        match d.push(b) {
            None => {}
            Some(Err(e)) => return Err(WireError::Frame(e)),
            Some(Ok(f)) => {
                return Message::decode(&f)
                    .map(|m| (f.seq(), m))
                    .map_err(WireError::Message);
            }
        }
    }
    Err(WireError::Incomplete)
}

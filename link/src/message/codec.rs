//! The payload encoding of every message: little-endian fields, `f32` as
//! IEEE-754 bits, NaN for an absent `f32` and `u32::MAX` for an absent step
//! (the tables are in the crate's documentation). Each type's `write` and
//! `read` are here, beside the frame's size budget they must fit.

use rttf_core::occupant::Restraint;
use rttf_core::sensing::AlgorithmKind;
use rttf_core::{AccelUnit, Config, FaultCounters, SignConvention, TimeOrigin};

use super::{
    ClearanceStatus, ErrorCode, ErrorReport, FirePolicy, Kind, LinkAlgorithm, LinkConfig,
    LinkPhase, MAX_ALGORITHM_PARAMS, MAX_CLEARANCES, MAX_SAMPLES_PER_FRAME, Message, MessageError,
    SampleBlock, Status,
};
use crate::frame::{self, FrameError, MAX_FRAME_LEN, RawFrame, VERSION};
use crate::stats::{LinkStats, bump};
use crate::wire::{Reader, Writer};

/// The `Configure`'s fixed part: session, 9 `f32`, the restraint's 3 `f32`
/// (slack, frequency, damping), unit, sign, origin, flags, clearance count,
/// algorithm code, parameter count.
const CONFIGURE_FIXED_LEN: usize = 4 + 12 * 4 + 5 + 2;
const SAMPLES_FIXED_LEN: usize = 4 + 1;
/// The `Status`'s fixed part (the sensor's fire step and algorithm code
/// included, and the belted occupant's travel).
const STATUS_FIXED_LEN: usize =
    2 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 4 + 1 + 5 * 4 + 4 + LinkStats::WIRE_LEN + 1 + 4;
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

const fn max(a: usize, b: usize) -> usize {
    if a > b { a } else { b }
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

impl LinkAlgorithm {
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

impl LinkConfig {
    /// Every core field by name, no `..`, here and in [`LinkConfig::read`]:
    /// a new field of core's `Config` does not compile until the wire
    /// carries it.
    fn write(&self, w: &mut Writer<'_>) {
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
            occupant,
        } = self.core;
        // No restraint: zeros, flag bit 3 clear.
        let restraint = occupant.map_or([0.0; 3], |r| [r.slack_m(), r.frequency_hz(), r.damping()]);
        for v in [
            sample_period_s,
            inflation_s,
            full_scale,
            impact_speed_mps.unwrap_or(0.0),
            event_threshold_mps2,
            debounce_s,
            end_quiet_s,
            max_event_s,
            fire_gate_mps,
            restraint[0],
            restraint[1],
            restraint[2],
        ] {
            w.f32(v);
        }
        w.u8(match unit {
            AccelUnit::G => 0,
            AccelUnit::MetrePerSecondSquared => 1,
        });
        w.u8(match sign {
            SignConvention::SaeJ211 => 0,
            SignConvention::DecelerationPositive => 1,
        });
        w.u8(match origin {
            TimeOrigin::FirstSample => 0,
            TimeOrigin::Threshold => 1,
        });
        w.u8(u8::from(impact_speed_mps.is_some())
            | (u8::from(self.fire_policy.on_predictor) << 1)
            | (u8::from(self.fire_policy.on_command) << 2)
            | (u8::from(occupant.is_some()) << 3));
        let used = self.clearances();
        w.u8(used.len() as u8);
        for &c in used {
            w.f32(c);
        }
        LinkAlgorithm::write(self.algorithm.as_ref(), w);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, MessageError> {
        let mut f = [0.0f32; 12];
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
            slack_m,
            frequency_hz,
            damping,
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
        if flags & !0b1111 != 0 {
            return Err(MessageError::InvalidField);
        }
        // A restraint out of range cannot be a `Config`'s (a `Restraint` is
        // checked when built): only a corrupt or foreign frame holds one.
        let occupant = if flags & 0b1000 != 0 {
            Some(
                Restraint::new(slack_m, frequency_hz, damping)
                    .map_err(|_| MessageError::InvalidField)?,
            )
        } else if [slack_m, frequency_hz, damping]
            .iter()
            .all(|v| v.to_bits() == 0)
        {
            None
        } else {
            return Err(MessageError::InvalidField);
        };
        // The format's bound (the frame holds 1 to 8 clearances), not the
        // evaluator's rule, which the device's `Config::validate` applies.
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
            core: Config {
                sample_period_s,
                unit,
                sign,
                clearances_m,
                clearance_count: count as usize,
                inflation_s,
                full_scale,
                impact_speed_mps: (flags & 1 != 0).then_some(v0),
                origin,
                event_threshold_mps2,
                debounce_s,
                end_quiet_s,
                max_event_s,
                fire_gate_mps,
                occupant,
            },
            fire_policy: FirePolicy {
                on_predictor: flags & 0b10 != 0,
                on_command: flags & 0b100 != 0,
            },
            algorithm,
        })
    }
}

impl SampleBlock {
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

impl Status {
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
        w.opt_f32(self.occupant_travel_m);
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
        let occupant_travel_m = r.opt_f32()?;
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
            occupant_travel_m,
            clearance_count: count,
            clearances,
        })
    }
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

impl Message {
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

#[cfg(test)]
mod tests {
    //! Round trips of each message through its bytes, the payload lengths
    //! the crate's tables state, and the bytes of one `Configure` held
    //! fixed (the wire format must not move under a refactoring).

    use super::*;
    use rttf_core::sensing::Algorithm;

    fn round_trip(seq: u16, msg: &Message) -> (Vec<u8>, u16, Message) {
        let mut out = [0u8; frame::MAX_WIRE_LEN];
        let n = msg.encode(seq, &mut out).expect("fits");
        let (s, m) = decode_wire(&out[..n]).expect("decodes");
        (out[..n].to_vec(), s, m)
    }

    /// The payload of a message (the frame's bytes 4 .. len - 4).
    fn payload_len(msg: &Message) -> usize {
        let mut raw = [0u8; MAX_FRAME_LEN];
        let mut w = Writer::new(&mut raw[..]);
        match msg {
            Message::Configure { session, config } => {
                w.u32(*session);
                config.write(&mut w);
            }
            Message::Samples(b) => b.write(&mut w),
            Message::Status(s) => s.write(&mut w),
            _ => {}
        }
        w.finish().expect("fits")
    }

    fn configure() -> Message {
        let core = Config::<2>::new(1.0e-4)
            .with_clearances(&[0.127, 0.2])
            .with_impact_speed(15.6)
            .with_origin(TimeOrigin::Threshold);
        let algorithm: Algorithm = "window:window=0.01,threshold=1.5".parse().expect("spec");
        Message::Configure {
            session: 0x5254_0001,
            config: LinkConfig::from_config(&core)
                .expect("carried")
                .with_algorithm(&algorithm),
        }
    }

    #[test]
    fn configure_round_trips_with_its_stated_length() {
        let msg = configure();
        let (_, seq, back) = round_trip(7, &msg);
        assert_eq!((seq, back), (7, msg));
        // 59 + 4k + 4p bytes, k = 2 clearances, p = 2 parameters.
        assert_eq!(payload_len(&msg), 59 + 4 * 2 + 4 * 2);
    }

    /// The wire frame of [`configure`] at sequence 7 (COBS, delimiter).
    /// Version 4: version 3's bytes with the version byte 4, the restraint's
    /// twelve zero bytes (no restraint; COBS `01` each) after the fire gate,
    /// and the CRC.
    const GOLDEN_CONFIGURE: &str = "0404010702010b545217b7d1388fc2f53c011b807f9a9979410f5ceb416f12833a0ad7a33c9a99993ecdcc6c4001010101010101010101010101120107024a0c023ecdcc4c3e02020ad7233c0107c03fa72a278e00";

    #[test]
    fn configure_bytes_are_fixed() {
        // Encoded by the codec before it was split into modules: a
        // refactoring that moves one byte of the format fails here.
        let (bytes, _, _) = round_trip(7, &configure());
        let hex = bytes.iter().fold(String::new(), |mut h, b| {
            use core::fmt::Write as _;
            let _ = write!(h, "{b:02x}");
            h
        });
        assert_eq!(hex, GOLDEN_CONFIGURE);
    }

    #[test]
    fn samples_round_trip_bit_exact() {
        let xs = [1.5_f32, -0.0, f32::from_bits(0x7fc0_0001), f32::INFINITY];
        let msg = Message::Samples(SampleBlock::new(40, &xs).expect("block"));
        let (_, _, back) = round_trip(1, &msg);
        assert_eq!(back, msg);
        assert_eq!(payload_len(&msg), 5 + 4 * xs.len());
    }

    #[test]
    fn status_round_trips_with_its_stated_length() {
        let mut ev =
            rttf_core::Evaluator::new(&Config::<2>::new(1.0e-4).with_clearances(&[0.127, 0.2]))
                .expect("config");
        for _ in 0..400 {
            ev.step(-20.0);
        }
        ev.command_fire();
        let mut s = Status::from_evaluator(&ev);
        s.ack_seq = 9;
        s.algorithm = Some(AlgorithmKind::ALL[0]);
        s.sensor_fire_step = Some(12);
        s.fire_line_active = true;
        s.link.crc_errors = 3;
        let msg = Message::Status(s);
        let (_, _, back) = round_trip(2, &msg);
        assert_eq!(back, msg);
        assert_eq!(payload_len(&msg), 116 + 16 * 2);
    }

    #[test]
    fn error_fire_and_reset_round_trip() {
        for msg in [
            Message::Fire,
            Message::Reset,
            Message::Error(ErrorReport {
                ack_seq: 3,
                code: ErrorCode::AlgorithmRejected,
                detail: 0xff,
            }),
        ] {
            let (_, _, back) = round_trip(u16::MAX, &msg);
            assert_eq!(back, msg);
        }
    }

    #[test]
    fn a_truncated_payload_is_a_length_error() {
        let (bytes, _, _) = round_trip(7, &configure());
        // The payload without its last byte. The frame is COBS-encoded
        // with a 1-byte overhead; decode it to find the payload.
        let mut d = frame::FrameDecoder::new();
        let mut payload = Vec::new();
        for &b in &bytes {
            if let Some(f) = d.push(b) {
                payload = f.expect("valid").payload().to_vec();
                break;
            }
        }
        let mut r = Reader::new(&payload[..payload.len() - 1]);
        let decoded = r
            .u32()
            .map_err(MessageError::from)
            .and_then(|_| LinkConfig::read(&mut r));
        assert_eq!(decoded, Err(MessageError::Length));
    }
}

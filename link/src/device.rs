//! The device end: bytes in, requests applied to an [`Application`], reply
//! bytes out.
//!
//! ```
//! use rttf_link::{DeviceLink, EvaluatorApp, MAX_WIRE_LEN};
//! let mut link = DeviceLink::new();
//! let mut app = EvaluatorApp::<2>::new();
//! let mut reply = [0u8; MAX_WIRE_LEN];
//! # let received: &[u8] = &[];
//! for &b in received {
//!     let n = link.push_byte(b, &mut app, &mut reply);
//!     // send reply[..n] (nothing when n == 0)
//! }
//! ```

use rttf_core::sensing::{Algorithm, DEFAULT_FIRE_HOLD_S, FireLine, FireLogic, Sensor};
use rttf_core::{ConfigError, Evaluator};

use crate::digest::SampleDigest;
use crate::frame::{FrameDecoder, MAX_WIRE_LEN};
use crate::message::{
    ErrorCode, ErrorReport, LinkConfig, LinkPhase, Message, MessageError, Status,
};
use crate::stats::{LinkStats, SeqCheck, SeqTracker};

/// A request the application refused, answered with an `Error` frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Refusal {
    /// What went wrong.
    pub code: ErrorCode,
    /// Code-specific detail.
    pub detail: u8,
}

impl Refusal {
    /// Refusal for a request before a valid configuration.
    pub const NOT_CONFIGURED: Refusal = Refusal {
        code: ErrorCode::NotConfigured,
        detail: 0,
    };

    /// Refusal of a configuration the evaluator rejects (the detail is the
    /// error's stable code, [`ConfigError::code`]).
    pub fn config_rejected(e: ConfigError) -> Self {
        Refusal {
            code: ErrorCode::ConfigRejected,
            detail: e.code(),
        }
    }

    /// The fire algorithm a `Configure` names, or its refusal (the detail
    /// is the index of the parameter out of range): what every device
    /// application does with [`LinkConfig::algorithm`].
    pub fn algorithm_of(config: &LinkConfig) -> Result<Option<Algorithm>, Refusal> {
        config
            .algorithm
            .as_ref()
            .map(|a| {
                a.to_algorithm().map_err(|e| Refusal {
                    code: ErrorCode::AlgorithmRejected,
                    detail: e.index,
                })
            })
            .transpose()
    }
}

/// What runs on the device behind the link: the evaluator and whatever the
/// platform adds (a fire line, sensors...). The link calls it only for new,
/// valid, in-order requests: never twice for the same frame, never for a
/// corrupt one.
pub trait Application {
    /// Builds a new evaluator from `config` (a new session).
    fn configure(&mut self, config: &LinkConfig) -> Result<(), Refusal>;
    /// Applies `missing_before` lost samples (as one gap, when not zero),
    /// then `samples` in order.
    fn samples(&mut self, missing_before: u32, samples: &[f32]) -> Result<(), Refusal>;
    /// The sensing algorithm's fire command at the current step.
    fn fire(&mut self) -> Result<(), Refusal>;
    /// Resets the evaluator (the sample index restarts at 0).
    fn reset(&mut self) -> Result<(), Refusal>;
    /// The application's state; the link fills in the session, sequence,
    /// sample index and link counters.
    fn status(&self) -> Status;
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum LastReply {
    None,
    Status,
    Error(ErrorReport),
}

/// The device end of the link.
#[derive(Debug)]
pub struct DeviceLink {
    decoder: FrameDecoder,
    rx: SeqTracker,
    tx_seq: u16,
    session: u32,
    next_sample: u32,
    digest: SampleDigest,
    stats: LinkStats,
    last_reply: LastReply,
}

impl Default for DeviceLink {
    fn default() -> Self {
        Self::new()
    }
}

impl DeviceLink {
    /// A link waiting for its first frame.
    pub const fn new() -> Self {
        Self {
            decoder: FrameDecoder::new(),
            rx: SeqTracker::new(),
            tx_seq: 0,
            session: 0,
            next_sample: 0,
            digest: SampleDigest::new(),
            stats: LinkStats {
                frames: 0,
                cobs_errors: 0,
                crc_errors: 0,
                length_errors: 0,
                malformed: 0,
                lost_frames: 0,
                out_of_order: 0,
                duplicates: 0,
                sample_gaps: 0,
                overruns: 0,
            },
            last_reply: LastReply::None,
        }
    }

    /// The link counters (reset by every new session).
    pub fn stats(&self) -> &LinkStats {
        &self.stats
    }

    /// Counts `n` receive overruns seen by the platform (a UART overrun
    /// flag, a full queue). The bytes lost show up as a corrupt frame too.
    pub fn record_overruns(&mut self, n: u32) {
        self.stats.record_overruns(n);
    }

    /// The sample index expected next.
    pub fn next_sample(&self) -> u32 {
        self.next_sample
    }

    /// The digest of the samples applied in this session.
    pub fn sample_digest(&self) -> SampleDigest {
        self.digest
    }

    /// The current session (0 before the first `Configure`).
    pub fn session(&self) -> u32 {
        self.session
    }

    /// Feeds one received byte. When it completes a frame that needs an
    /// answer, the reply frame is written to `reply` and its length
    /// returned; otherwise 0.
    pub fn push_byte<A: Application>(
        &mut self,
        byte: u8,
        app: &mut A,
        reply: &mut [u8; MAX_WIRE_LEN],
    ) -> usize {
        let decoded = match self.decoder.push(byte) {
            None => return 0,
            Some(Err(e)) => {
                self.stats.record_frame_error(e);
                return 0;
            }
            Some(Ok(frame)) => (frame.seq(), frame.kind(), Message::decode(&frame)),
        };
        match decoded {
            (seq, kind, Err(e)) => self.on_invalid(seq, kind, e, app, reply),
            (seq, _, Ok(msg)) => self.on_message(seq, &msg, app, reply),
        }
    }

    fn on_invalid<A: Application>(
        &mut self,
        seq: u16,
        kind: u8,
        e: MessageError,
        app: &mut A,
        reply: &mut [u8; MAX_WIRE_LEN],
    ) -> usize {
        self.stats.record_message_error(e);
        // The CRC was valid, so the sequence number can be trusted.
        let check = self.rx.check(seq);
        self.stats.record_seq(check);
        match check {
            SeqCheck::Duplicate => return self.repeat(seq, app, reply),
            SeqCheck::Stale => return 0,
            _ => {}
        }
        let (code, detail) = match e {
            MessageError::Version(v) => (ErrorCode::UnsupportedVersion, v),
            MessageError::UnknownKind(k) => (ErrorCode::UnsupportedKind, k),
            MessageError::Length | MessageError::InvalidField => (ErrorCode::Malformed, kind),
            MessageError::UnknownAlgorithm(c) => (ErrorCode::UnknownAlgorithm, c),
            MessageError::AlgorithmParamCount { .. } => (ErrorCode::AlgorithmRejected, 0xff),
        };
        self.send_error(seq, Refusal { code, detail }, reply)
    }

    fn on_message<A: Application>(
        &mut self,
        seq: u16,
        msg: &Message,
        app: &mut A,
        reply: &mut [u8; MAX_WIRE_LEN],
    ) -> usize {
        let check = self.rx.check(seq);
        if let Message::Configure { session, config } = *msg {
            if check == SeqCheck::Duplicate && session == self.session {
                self.stats.record_frame();
                self.stats.record_seq(check);
                return self.repeat(seq, app, reply);
            }
            // A new session: counters and indices start over.
            self.stats = LinkStats::default();
            self.stats.record_frame();
            self.rx.restart_at(seq);
            self.session = session;
            self.next_sample = 0;
            self.digest = SampleDigest::new();
            return match app.configure(&config) {
                Ok(()) => self.send_status(seq, app, reply),
                Err(r) => self.send_error(seq, r, reply),
            };
        }
        self.stats.record_frame();
        self.stats.record_seq(check);
        match check {
            SeqCheck::Duplicate => return self.repeat(seq, app, reply),
            SeqCheck::Stale => return 0,
            SeqCheck::First | SeqCheck::InOrder | SeqCheck::Gap(_) => {}
        }
        let result = match *msg {
            Message::Samples(block) => {
                if block.first_index < self.next_sample {
                    self.stats.record_stale_samples();
                    Err(Refusal {
                        code: ErrorCode::StaleSamples,
                        detail: 0,
                    })
                } else {
                    let gap = block.first_index.saturating_sub(self.next_sample);
                    let r = app.samples(gap, block.samples());
                    if r.is_ok() {
                        if gap > 0 {
                            self.stats.record_sample_gap();
                        }
                        self.digest.push_block(block.first_index, block.samples());
                        self.next_sample = block.end_index();
                    }
                    r
                }
            }
            Message::Fire => app.fire(),
            Message::Reset => {
                let r = app.reset();
                if r.is_ok() {
                    self.next_sample = 0;
                    self.digest = SampleDigest::new();
                }
                r
            }
            Message::Configure { .. } | Message::Status(_) | Message::Error(_) => Err(Refusal {
                code: ErrorCode::UnsupportedKind,
                detail: msg.kind() as u8,
            }),
        };
        match result {
            Ok(()) => self.send_status(seq, app, reply),
            Err(r) => self.send_error(seq, r, reply),
        }
    }

    /// Answers a repeated frame with the reply it had (the state is
    /// unchanged since: nothing was applied again).
    fn repeat<A: Application>(
        &mut self,
        seq: u16,
        app: &mut A,
        reply: &mut [u8; MAX_WIRE_LEN],
    ) -> usize {
        match self.last_reply {
            LastReply::Error(e) if e.ack_seq == seq => self.send(&Message::Error(e), reply),
            LastReply::None => 0,
            _ => self.send_status(seq, app, reply),
        }
    }

    fn send_status<A: Application>(
        &mut self,
        seq: u16,
        app: &A,
        reply: &mut [u8; MAX_WIRE_LEN],
    ) -> usize {
        let mut s = app.status();
        s.ack_seq = seq;
        s.session = self.session;
        s.next_sample = self.next_sample;
        s.sample_digest = self.digest.value();
        s.link = self.stats;
        self.last_reply = LastReply::Status;
        self.send(&Message::Status(s), reply)
    }

    fn send_error(&mut self, seq: u16, r: Refusal, reply: &mut [u8; MAX_WIRE_LEN]) -> usize {
        let e = ErrorReport {
            ack_seq: seq,
            code: r.code,
            detail: r.detail,
        };
        self.last_reply = LastReply::Error(e);
        self.send(&Message::Error(e), reply)
    }

    fn send(&mut self, msg: &Message, reply: &mut [u8; MAX_WIRE_LEN]) -> usize {
        let seq = self.tx_seq;
        self.tx_seq = self.tx_seq.wrapping_add(1);
        msg.encode(seq, reply).unwrap_or(0)
    }
}

/// The reference device application: an evaluator, and, when the
/// `Configure` names one, a fire algorithm (`Sensor<Algorithm>`), with the
/// fire policy the `Configure` carries applied by core's [`FireLogic`],
/// the very rule the firmware and the host's mirror run.
///
/// **It applies the reference predictor** when the policy says
/// `on_predictor`, as the firmware does: the policy is part of the
/// protocol, so a device that ignored the flag would answer the same
/// `Configure` differently from the firmware, and a replay to it would
/// prove nothing about the firmware's fire step. The fire line is virtual
/// (no pin): it is held for [`DEFAULT_FIRE_HOLD_S`] at the configured
/// sample rate, the firmware's default, and the `Status` reports its
/// pulses, whether it is held and the commands ignored, as the firmware's
/// does. Run it behind a [`crate::Loopback`] to replay without hardware.
#[derive(Clone, Debug, Default)]
pub struct EvaluatorApp<const N: usize> {
    ev: Option<Evaluator<N>>,
    sensor: Option<Sensor<Algorithm>>,
    fire: Option<FireLogic>,
}

impl<const N: usize> EvaluatorApp<N> {
    /// Not configured yet.
    pub const fn new() -> Self {
        Self {
            ev: None,
            sensor: None,
            fire: None,
        }
    }

    /// The evaluator, once configured.
    pub fn evaluator(&self) -> Option<&Evaluator<N>> {
        self.ev.as_ref()
    }

    /// The fire algorithm's sensor, when one is configured.
    pub fn sensor(&self) -> Option<&Sensor<Algorithm>> {
        self.sensor.as_ref()
    }

    /// The fire policy applied and its line, once configured.
    pub fn fire_logic(&self) -> Option<&FireLogic> {
        self.fire.as_ref()
    }

    /// The evaluator, the fire logic and the sensor, once configured.
    #[allow(clippy::type_complexity)]
    fn parts(
        &mut self,
    ) -> Result<
        (
            &mut Evaluator<N>,
            &mut FireLogic,
            Option<&mut Sensor<Algorithm>>,
        ),
        Refusal,
    > {
        match (self.ev.as_mut(), self.fire.as_mut()) {
            (Some(ev), Some(fire)) => Ok((ev, fire, self.sensor.as_mut())),
            _ => Err(Refusal::NOT_CONFIGURED),
        }
    }
}

impl<const N: usize> Application for EvaluatorApp<N> {
    fn configure(&mut self, config: &LinkConfig) -> Result<(), Refusal> {
        self.ev = None;
        self.sensor = None;
        self.fire = None;
        let core = config.to_config::<N>();
        let ev = Evaluator::new(&core).map_err(Refusal::config_rejected)?;
        self.sensor = Refusal::algorithm_of(config)?.map(Sensor::new);
        let hold = FireLine::hold_steps(DEFAULT_FIRE_HOLD_S, core.sample_period_s);
        self.fire = Some(FireLogic::new(config.fire_policy, FireLine::new(hold)));
        self.ev = Some(ev);
        Ok(())
    }

    fn samples(&mut self, missing_before: u32, samples: &[f32]) -> Result<(), Refusal> {
        let (ev, fire, mut sensor) = self.parts()?;
        if missing_before > 0 {
            let out = ev.report_gap(missing_before);
            fire.after(ev, sensor.as_deref_mut(), out, missing_before);
        }
        for &x in samples {
            let out = ev.step(x);
            fire.after(ev, sensor.as_deref_mut(), out, 1);
        }
        Ok(())
    }

    fn fire(&mut self) -> Result<(), Refusal> {
        let (ev, fire, _) = self.parts()?;
        fire.command(ev);
        Ok(())
    }

    fn reset(&mut self) -> Result<(), Refusal> {
        let (ev, fire, sensor) = self.parts()?;
        ev.reset();
        fire.clear_ignored();
        fire.line_mut().rearm();
        if let Some(s) = sensor {
            s.reset();
        }
        Ok(())
    }

    fn status(&self) -> Status {
        match (&self.ev, &self.fire) {
            (Some(ev), Some(fire)) => {
                let mut s = Status::from_evaluator(ev);
                s.fired = ev.fire_step().is_some();
                s.fire_line_active = fire.line().is_high();
                s.fire_pulses = fire.line().pulses();
                s.fire_ignored = fire.commands_ignored();
                s.set_sensor(self.sensor.as_ref());
                s
            }
            _ => Status {
                phase: LinkPhase::NotConfigured,
                ..Status::default()
            },
        }
    }
}

//! Fault injection: corrupt, lost, truncated, duplicated and reordered frames
//! are detected and counted, and never turn into a wrong sample.

use proptest::prelude::*;
use rttf_core::Config;
use rttf_link::{
    Application, DeviceLink, ErrorCode, EvaluatorApp, HostSession, LinkConfig, LinkPhase, Loopback,
    MAX_WIRE_LEN, Message, Refusal, ReplayOptions, SampleBlock, SessionPolicy, Status, Transport,
    decode_wire,
};

/// Records every sample it is given at the index the link says it has.
#[derive(Default)]
struct Recorder {
    configured: bool,
    pos: u64,
    accepted: Vec<(u64, u32)>,
    gaps: Vec<u32>,
    fires: u32,
}

impl Application for Recorder {
    fn configure(&mut self, _: &LinkConfig) -> Result<(), Refusal> {
        *self = Recorder {
            configured: true,
            ..Recorder::default()
        };
        Ok(())
    }
    fn samples(&mut self, missing: u32, xs: &[f32]) -> Result<(), Refusal> {
        if !self.configured {
            return Err(Refusal::NOT_CONFIGURED);
        }
        if missing > 0 {
            self.gaps.push(missing);
            self.pos += u64::from(missing);
        }
        for x in xs {
            self.accepted.push((self.pos, x.to_bits()));
            self.pos += 1;
        }
        Ok(())
    }
    fn fire(&mut self) -> Result<(), Refusal> {
        self.fires += 1;
        Ok(())
    }
    fn reset(&mut self) -> Result<(), Refusal> {
        self.pos = 0;
        Ok(())
    }
    fn status(&self) -> Status {
        Status {
            phase: LinkPhase::InEvent,
            ..Status::default()
        }
    }
}

fn link_config() -> LinkConfig {
    LinkConfig::from_config(&Config::<1>::new(1.0e-4)).unwrap()
}

fn wire(seq: u16, msg: &Message) -> Vec<u8> {
    let mut out = [0u8; MAX_WIRE_LEN];
    let n = msg.encode(seq, &mut out).unwrap();
    out[..n].to_vec()
}

type Frames = Vec<(Vec<u8>, std::ops::Range<usize>)>;

/// A Configure frame, then Samples frames cut from `bits` by `cuts`.
fn frames(seq0: u16, bits: &[u32], cuts: &[usize]) -> (Vec<u8>, Frames) {
    let configure = wire(
        seq0,
        &Message::Configure {
            session: 1,
            config: link_config(),
        },
    );
    let mut out = Vec::new();
    let mut i = 0;
    let mut seq = seq0;
    let mut k = 0;
    while i < bits.len() {
        let len = cuts[k % cuts.len()].clamp(1, 32).min(bits.len() - i);
        k += 1;
        seq = seq.wrapping_add(1);
        let xs: Vec<f32> = bits[i..i + len]
            .iter()
            .map(|&b| f32::from_bits(b))
            .collect();
        let block = SampleBlock::new(i as u32, &xs).unwrap();
        out.push((wire(seq, &Message::Samples(block)), i..i + len));
        i += len;
    }
    (configure, out)
}

struct Run {
    link: DeviceLink,
    app: Recorder,
    replies: Vec<(u16, Message)>,
}

fn run(bytes: &[u8]) -> Run {
    let mut link = DeviceLink::new();
    let mut app = Recorder::default();
    let mut replies = Vec::new();
    let mut reply = [0u8; MAX_WIRE_LEN];
    for &b in bytes {
        let n = link.push_byte(b, &mut app, &mut reply);
        if n > 0 {
            replies.push(decode_wire(&reply[..n]).expect("replies are valid"));
        }
    }
    Run { link, app, replies }
}

/// The invariants every faulty stream must keep.
fn check_no_wrong_sample(r: &Run, bits: &[u32]) -> Result<(), TestCaseError> {
    let mut last = None;
    for &(i, b) in &r.app.accepted {
        prop_assert!(
            (i as usize) < bits.len(),
            "sample index {} beyond the stream",
            i
        );
        prop_assert_eq!(b, bits[i as usize], "wrong sample at {}", i);
        prop_assert!(
            last.is_none_or(|l| i > l),
            "sample {} applied twice or backwards",
            i
        );
        last = Some(i);
    }
    Ok(())
}

#[derive(Clone, Debug)]
enum Fault {
    Flip { frame: usize, bit: usize },
    Drop { frame: usize },
    Duplicate { frame: usize },
    Swap { frame: usize },
    Truncate { frame: usize, keep: usize },
    Garbage { frame: usize, bytes: Vec<u8> },
}

fn any_fault() -> impl Strategy<Value = Fault> {
    prop_oneof![
        (any::<usize>(), any::<usize>()).prop_map(|(frame, bit)| Fault::Flip { frame, bit }),
        any::<usize>().prop_map(|frame| Fault::Drop { frame }),
        any::<usize>().prop_map(|frame| Fault::Duplicate { frame }),
        any::<usize>().prop_map(|frame| Fault::Swap { frame }),
        (any::<usize>(), any::<usize>()).prop_map(|(frame, keep)| Fault::Truncate { frame, keep }),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..40))
            .prop_map(|(frame, bytes)| Fault::Garbage { frame, bytes }),
    ]
}

/// Applies the faults to the sample frames (the last frame, a trailer, is
/// kept intact so that a loss at the end shows as a gap too).
fn inject(frames: &mut Vec<Vec<u8>>, faults: &[Fault]) {
    for f in faults {
        let n = frames.len() - 1; // never touch the trailer
        if n == 0 {
            return;
        }
        match f {
            Fault::Flip { frame, bit } => {
                let fr = &mut frames[frame % n];
                let bit = bit % (fr.len() * 8);
                fr[bit / 8] ^= 1 << (bit % 8);
            }
            Fault::Drop { frame } => {
                frames.remove(frame % n);
            }
            Fault::Duplicate { frame } => {
                let fr = frames[frame % n].clone();
                frames.insert(frame % n, fr);
            }
            Fault::Swap { frame } => {
                if n >= 2 {
                    let i = frame % (n - 1);
                    frames.swap(i, i + 1);
                }
            }
            Fault::Truncate { frame, keep } => {
                let fr = &mut frames[frame % n];
                if fr.len() < 2 {
                    continue;
                }
                let keep = keep % (fr.len() - 1); // drop at least one byte before the delimiter
                fr.truncate(keep);
                fr.push(0);
            }
            Fault::Garbage { frame, bytes } => {
                let fr = &mut frames[frame % n];
                let at = bytes[0] as usize % fr.len();
                for (k, b) in bytes.iter().enumerate() {
                    fr.insert(at + k, *b);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Random faults of every kind, mixed: no sample is ever applied wrong,
    /// twice or out of order, and every sample is either applied or reported
    /// missing.
    #[test]
    fn random_faults_never_make_a_wrong_sample(
        seq0 in any::<u16>(),
        bits in prop::collection::vec(any::<u32>(), 40..300),
        cuts in prop::collection::vec(1usize..=32, 1..8),
        faults in prop::collection::vec(any_fault(), 1..8),
    ) {
        let (configure, fr) = frames(seq0, &bits, &cuts);
        let mut frames: Vec<Vec<u8>> = fr.into_iter().map(|(f, _)| f).collect();
        let clean: Vec<u8> = frames.concat();
        inject(&mut frames, &faults);
        let mut stream = configure.clone();
        let trailer = frames.pop().unwrap();
        stream.extend(frames.concat());
        // After a silence the host sends a delimiter before its next frame
        // (a flipped delimiter could otherwise merge the trailer into a
        // corrupt frame, a loss only the host's timeout can see).
        stream.push(0);
        stream.extend(&trailer);
        frames.push(trailer);
        let r = run(&stream);
        check_no_wrong_sample(&r, &bits)?;
        // Accounting: applied + reported missing = the whole stream (the
        // trailer is intact, so the end is reached).
        let missing: u64 = r.app.gaps.iter().map(|&g| u64::from(g)).sum();
        prop_assert_eq!(r.app.accepted.len() as u64 + missing, bits.len() as u64);
        prop_assert_eq!(r.link.next_sample() as usize, bits.len());
        // Detection: a changed stream is always noticed. An empty frame (a
        // lone delimiter, as a frame cut to nothing or a zero byte inserted
        // at a frame's start leaves) is skipped by a receiver by design (it
        // is what a host sends after a silence), so the streams are compared
        // as the frames between delimiters, empty ones left out.
        let s = r.link.stats();
        let nonempty = |bytes: &[u8]| -> Vec<Vec<u8>> {
            bytes
                .split(|&b| b == 0)
                .filter(|f| !f.is_empty())
                .map(<[u8]>::to_vec)
                .collect()
        };
        if nonempty(&frames.concat()) != nonempty(&clean) {
            prop_assert!(s.faults() > 0, "undetected fault: {:?}", s);
        }
        // Every gap handed to the application is a counted sample gap.
        prop_assert_eq!(s.sample_gaps as usize, r.app.gaps.len());
    }

    /// Bit flips (outside the delimiter): each corrupted frame is dropped as
    /// corrupt and its loss counted as exactly one lost frame.
    #[test]
    fn bit_flips_are_counted(
        seq0 in any::<u16>(),
        bits in prop::collection::vec(any::<u32>(), 60..200),
        victims in prop::collection::btree_set(0usize..8, 1..4),
        flip in any::<usize>(),
    ) {
        let (configure, fr) = frames(seq0, &bits, &[7]);
        let mut frames: Vec<Vec<u8>> = fr.into_iter().map(|(f, _)| f).collect();
        let mut lost = 0u64;
        for &v in &victims {
            let fr = &mut frames[v];
            let bit = flip % ((fr.len() - 1) * 8);
            fr[bit / 8] ^= 1 << (bit % 8);
            lost += 7;
        }
        let mut stream = configure;
        stream.extend(frames.concat());
        let r = run(&stream);
        check_no_wrong_sample(&r, &bits)?;
        let s = r.link.stats();
        prop_assert!(s.corrupt() as usize >= victims.len());
        prop_assert_eq!(s.lost_frames as usize, victims.len());
        let missing: u64 = r.app.gaps.iter().map(|&g| u64::from(g)).sum();
        prop_assert_eq!(missing, lost);
    }
}

#[test]
fn dropped_frames_become_gaps_of_their_samples() {
    let bits: Vec<u32> = (0..100u32).map(|i| (i as f32).to_bits()).collect();
    let (configure, fr) = frames(0xFFF0, &bits, &[10]);
    let mut stream = configure;
    for (k, (f, _)) in fr.iter().enumerate() {
        if k != 2 && k != 3 && k != 6 {
            stream.extend(f);
        }
    }
    let r = run(&stream);
    let s = r.link.stats();
    assert_eq!(s.lost_frames, 3);
    assert_eq!(s.sample_gaps, 2);
    assert_eq!(r.app.gaps, vec![20, 10]);
    assert_eq!(r.app.accepted.len(), 70);
    assert_eq!(s.faults(), 5);
    // One reply per frame received.
    assert_eq!(r.replies.len(), 1 + 7);
}

#[test]
fn duplicates_are_answered_not_applied() {
    let bits: Vec<u32> = (0..40u32).map(|i| (i as f32).to_bits()).collect();
    let (configure, fr) = frames(5, &bits, &[10]);
    let mut stream = configure.clone();
    stream.extend(&configure); // a retransmitted Configure
    for (f, _) in &fr {
        stream.extend(f);
        stream.extend(f);
    }
    let r = run(&stream);
    let s = r.link.stats();
    assert_eq!(s.duplicates, 5);
    assert_eq!(s.faults(), 5);
    assert_eq!(r.app.accepted.len(), 40);
    assert!(r.app.gaps.is_empty());
    // Every frame, repeated or not, gets its reply, echoing its sequence.
    assert_eq!(r.replies.len(), 10);
    let acks: Vec<u16> = r
        .replies
        .iter()
        .map(|(_, m)| match m {
            Message::Status(s) => s.ack_seq,
            _ => panic!("{m:?}"),
        })
        .collect();
    assert_eq!(acks, vec![5, 5, 6, 6, 7, 7, 8, 8, 9, 9]);
}

#[test]
fn reordered_frames_are_dropped_after_the_gap() {
    let bits: Vec<u32> = (0..40u32).map(|i| (i as f32).to_bits()).collect();
    let (configure, fr) = frames(0, &bits, &[10]);
    let mut stream = configure;
    stream.extend(&fr[0].0);
    stream.extend(&fr[2].0);
    stream.extend(&fr[1].0);
    stream.extend(&fr[3].0);
    let r = run(&stream);
    let s = r.link.stats();
    assert_eq!(s.lost_frames, 1);
    assert_eq!(s.out_of_order, 1);
    assert_eq!(r.app.gaps, vec![10]);
    assert_eq!(r.app.accepted.len(), 30);
    // The late frame gets no reply.
    assert_eq!(r.replies.len(), 4);
}

#[test]
fn truncated_and_garbage_frames_are_dropped() {
    let bits: Vec<u32> = (0..30u32).map(|i| (i as f32).to_bits()).collect();
    let (configure, fr) = frames(0, &bits, &[10]);
    let mut stream = configure;
    let mut cut = fr[0].0.clone();
    cut.truncate(5);
    cut.push(0);
    stream.extend(&cut);
    stream.extend([0x13, 0x37, 0x00]); // line noise
    stream.extend(&fr[1].0);
    stream.extend(&fr[2].0);
    let r = run(&stream);
    let s = r.link.stats();
    assert_eq!(s.corrupt(), 2);
    assert_eq!(s.lost_frames, 1);
    assert_eq!(r.app.gaps, vec![10]);
    assert_eq!(r.app.accepted.len(), 20);
}

#[test]
fn stale_samples_and_errors() {
    let mut stream = Vec::new();
    // Samples before Configure: refused, not applied.
    let b = SampleBlock::new(0, &[1.0]).unwrap();
    stream.extend(wire(0, &Message::Samples(b)));
    stream.extend(wire(
        1,
        &Message::Configure {
            session: 9,
            config: link_config(),
        },
    ));
    let b = SampleBlock::new(0, &[1.0, 2.0, 3.0]).unwrap();
    stream.extend(wire(2, &Message::Samples(b)));
    // A new sequence number with old sample indices: stale, never applied.
    let b = SampleBlock::new(1, &[9.0, 9.0]).unwrap();
    stream.extend(wire(3, &Message::Samples(b)));
    // A device-to-host kind sent to the device.
    stream.extend(wire(4, &Message::Status(Status::default())));
    stream.extend(wire(5, &Message::Fire));
    let r = run(&stream);
    let kinds: Vec<String> = r
        .replies
        .iter()
        .map(|(_, m)| match m {
            Message::Status(s) => format!("status {}", s.ack_seq),
            Message::Error(e) => format!("{:?} {}", e.code, e.ack_seq),
            _ => unreachable!(),
        })
        .collect();
    assert_eq!(
        kinds,
        [
            "NotConfigured 0",
            "status 1",
            "status 2",
            "StaleSamples 3",
            "UnsupportedKind 4",
            "status 5"
        ]
    );
    assert_eq!(r.app.accepted.len(), 3);
    assert_eq!(r.app.fires, 1);
    assert_eq!(r.link.stats().out_of_order, 1);
    assert_eq!(r.link.session(), 9);
    let _ = ErrorCode::Malformed;
}

/// A transport that loses and corrupts bytes in both directions, from a
/// seeded generator.
struct Lossy<A> {
    inner: Loopback<A>,
    rng: u64,
    per_mille: u64,
    injected: u32,
}

impl<A> Lossy<A> {
    fn roll(&mut self) -> u64 {
        // xorshift64*
        self.rng ^= self.rng >> 12;
        self.rng ^= self.rng << 25;
        self.rng ^= self.rng >> 27;
        self.rng.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

impl<A: Application> Transport for Lossy<A> {
    type Error = std::convert::Infallible;

    fn write_all(&mut self, bytes: &[u8]) -> Result<(), Self::Error> {
        let r = self.roll();
        if r % 1000 < self.per_mille {
            self.injected += 1;
            match (r >> 10) % 3 {
                0 => return Ok(()), // the whole frame lost
                1 => {
                    let mut b = bytes.to_vec();
                    let i = (r >> 20) as usize % b.len();
                    b[i] ^= 1 << ((r >> 40) % 8);
                    return self.inner.write_all(&b);
                }
                _ => {
                    let keep = (r >> 20) as usize % bytes.len();
                    return self.inner.write_all(&bytes[..keep]);
                }
            }
        }
        self.inner.write_all(bytes)
    }

    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        let n = self.inner.read(buf)?;
        if n > 0 {
            let r = self.roll();
            if r % 1000 < self.per_mille {
                self.injected += 1;
                let i = (r >> 20) as usize % n;
                buf[i] ^= 1 << ((r >> 40) % 8);
            }
        }
        Ok(n)
    }
}

fn pulse() -> Vec<f32> {
    // A 14 mph, c = 10 in spring-mass pulse at 10 kHz, in g, SAE J211.
    let v0 = 14.0 * 0.44704_f64;
    let w = v0 / 0.254;
    (0..1600)
        .map(|i| {
            let t = i as f64 * 1.0e-4;
            let d = if w * t <= std::f64::consts::PI {
                v0 * w * (w * t).sin()
            } else {
                0.0
            };
            (-d / 9.80665) as f32
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Over a lossy link, retransmissions recover every loss: the replay ends
    /// in exactly the state of a clean one, with no sample missing, and the
    /// faults are counted at both ends.
    #[test]
    fn lossy_session_recovers_exactly(seed in 1u64.., per_mille in 20u64..150) {
        let samples = pulse();
        // With a fire algorithm: its latched step survives the losses too.
        let algorithm: rttf_core::sensing::Algorithm = "window:window=0.01,threshold=1.5".parse().unwrap();
        let config = LinkConfig::from_config(&Config::<2>::new(1.0e-4).with_clearances(&[0.127, 0.1524]))
            .unwrap()
            .with_algorithm(&algorithm);
        let options = ReplayOptions { block_len: 13, fire_after: Some(300) };
        let policy = SessionPolicy { idle_polls: 1, retries: 30 };

        let mut clean = HostSession::new(Loopback::new(EvaluatorApp::<2>::new()), policy, 1);
        let want = clean.replay(&config, &samples, &options, |_, _| {}).unwrap();
        prop_assert_eq!(clean.stats().retransmits, 0);

        let lossy = Lossy { inner: Loopback::new(EvaluatorApp::<2>::new()), rng: seed, per_mille, injected: 0 };
        let mut session = HostSession::new(lossy, policy, 2);
        let got = session.replay(&config, &samples, &options, |_, _| {}).unwrap();
        let injected = session.transport().injected;
        let host = *session.stats();
        let dev = *session.transport().inner.link().stats();

        // The evaluator saw exactly the clean stream.
        prop_assert_eq!(got.faults, want.faults);
        prop_assert_eq!(got.faults.missing_samples, 0);
        prop_assert_eq!(got.step_index, want.step_index);
        prop_assert_eq!(got.travel_m.to_bits(), want.travel_m.to_bits());
        prop_assert_eq!(got.fire_step, want.fire_step);
        prop_assert_eq!(got.sensor_fire_step, want.sensor_fire_step);
        prop_assert!(want.sensor_fire_step.is_some());
        prop_assert_eq!(got.clearances(), want.clearances());
        prop_assert_eq!(got.next_sample as usize, samples.len());
        // Faults were seen.
        if injected > 0 {
            prop_assert!(host.retransmits > 0 || host.link.faults() > 0 || dev.faults() > 0);
        }
        prop_assert_eq!(dev.sample_gaps, 0);
    }
}

#[test]
fn loopback_replay_matches_the_evaluator_bit_for_bit() {
    let samples = pulse();
    let core = Config::<2>::new(1.0e-4).with_clearances(&[0.127, 0.1524]);
    let mut ev = rttf_core::Evaluator::new(&core).unwrap();
    for &x in &samples {
        ev.step(x);
    }
    let config = LinkConfig::from_config(&core).unwrap();
    let mut session = HostSession::new(
        Loopback::new(EvaluatorApp::<2>::new()),
        SessionPolicy::default(),
        3,
    );
    let mut statuses = 0;
    let got = session
        .replay(&config, &samples, &ReplayOptions::default(), |_, _| {
            statuses += 1;
        })
        .unwrap();
    assert_eq!(statuses, samples.len().div_ceil(16));
    let want = Status::from_evaluator(&ev);
    assert_eq!(got.clearances(), want.clearances());
    assert_eq!(got.travel_m.to_bits(), want.travel_m.to_bits());
    assert_eq!(got.phase, want.phase);
    // The closed form: 30.8 ms at 5 in, 34.9 ms at 6 in.
    let r0 = got.clearances()[0].rttf_s.unwrap();
    let r1 = got.clearances()[1].rttf_s.unwrap();
    assert!((r0 - 0.0308).abs() < 1e-4, "{r0}");
    assert!((r1 - 0.0349).abs() < 1e-4, "{r1}");
}

#[test]
fn loopback_runs_the_configured_algorithm_latched() {
    use rttf_core::sensing::{Algorithm, AlgorithmKind, Sensor};
    let samples = pulse();
    let core = Config::<2>::new(1.0e-4).with_clearances(&[0.127, 0.1524]);
    for kind in AlgorithmKind::ALL {
        let algorithm = Algorithm::new(kind);
        let mut ev = rttf_core::Evaluator::new(&core).unwrap();
        let mut sensor = Sensor::new(algorithm.clone());
        for &x in &samples {
            ev.step(x);
            if sensor.update(&ev) && ev.fire_step().is_none() {
                ev.command_fire();
            }
        }
        let config = LinkConfig::from_config(&core)
            .unwrap()
            .with_algorithm(&algorithm);
        let mut session = HostSession::new(
            Loopback::new(EvaluatorApp::<2>::new()),
            SessionPolicy::default(),
            4,
        );
        let got = session
            .replay(&config, &samples, &ReplayOptions::default(), |_, _| {})
            .unwrap();
        assert_eq!(got.algorithm, Some(kind));
        assert_eq!(got.sensor_fire_step, sensor.fire_step(), "{kind}");
        assert_eq!(got.fire_step, ev.fire_step(), "{kind}");
    }
    // An out-of-range parameter is refused with its index.
    let mut wire = rttf_link::LinkAlgorithm::defaults(AlgorithmKind::Window);
    wire.values[0] = 10.0;
    let mut config = LinkConfig::from_config(&core).unwrap();
    config.algorithm = Some(wire);
    let mut session = HostSession::new(
        Loopback::new(EvaluatorApp::<2>::new()),
        SessionPolicy::default(),
        5,
    );
    match session.configure(&config) {
        Err(rttf_link::SessionError::Refused(e)) => {
            assert_eq!(e.code, ErrorCode::AlgorithmRejected);
            assert_eq!(e.detail, 0);
        }
        other => panic!("{other:?}"),
    }
}

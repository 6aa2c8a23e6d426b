//! Round trips of every message, and the configuration carried bit-exactly.

use proptest::prelude::*;
use rttf_core::occupant::Restraint;
use rttf_core::sensing::{Algorithm, AlgorithmKind};
use rttf_core::{AccelUnit, Config, Evaluator, FaultCounters, SignConvention, TimeOrigin};
use rttf_link::{
    ClearanceStatus, ErrorCode, ErrorReport, FirePolicy, LinkAlgorithm, LinkConfig, LinkPhase,
    LinkStats, MAX_ALGORITHM_PARAMS, MAX_CLEARANCES, MAX_SAMPLES_PER_FRAME, MAX_WIRE_LEN, Message,
    MessageError, SampleBlock, Status, WireError, decode_wire, frame::MAX_FRAME_LEN,
};

fn round_trip(seq: u16, msg: &Message) -> (u16, Message) {
    let mut out = [0u8; MAX_WIRE_LEN];
    let n = msg.encode(seq, &mut out).expect("fits");
    assert!(n <= MAX_WIRE_LEN);
    assert_eq!(out[n - 1], 0, "delimiter");
    assert!(!out[..n - 1].contains(&0), "no zero inside a frame");
    decode_wire(&out[..n]).expect("decodes")
}

fn any_unit() -> impl Strategy<Value = AccelUnit> {
    prop_oneof![Just(AccelUnit::G), Just(AccelUnit::MetrePerSecondSquared)]
}
fn any_sign() -> impl Strategy<Value = SignConvention> {
    prop_oneof![
        Just(SignConvention::SaeJ211),
        Just(SignConvention::DecelerationPositive)
    ]
}
fn any_origin() -> impl Strategy<Value = TimeOrigin> {
    prop_oneof![Just(TimeOrigin::FirstSample), Just(TimeOrigin::Threshold)]
}
/// Finite values, so that `PartialEq` on the structs is exact.
fn finite() -> impl Strategy<Value = f32> {
    prop::num::f32::NORMAL | prop::num::f32::ZERO | prop::num::f32::SUBNORMAL
}

fn any_kind() -> impl Strategy<Value = AlgorithmKind> {
    prop::sample::select(AlgorithmKind::ALL.to_vec())
}

prop_compose! {
    /// Any kind with any finite values (the link carries them; the device
    /// range-checks).
    fn any_link_algorithm()(
        kind in any_kind(), v in prop::array::uniform8(finite()),
    ) -> LinkAlgorithm {
        let mut values = [0.0; MAX_ALGORITHM_PARAMS];
        let n = kind.params().len();
        values[..n].copy_from_slice(&v[..n]);
        LinkAlgorithm { kind, values }
    }
}

/// Any valid restraint (the only ones a `Config` can hold), free flight's
/// infinite slack included.
fn any_restraint() -> impl Strategy<Value = Restraint> {
    (
        prop_oneof![Just(0.0f32), 0.0f32..=1000.0, Just(f32::INFINITY)],
        0.5f32..=100.0,
        prop_oneof![Just(0.0f32), 0.0f32..1.99],
    )
        .prop_map(|(s, f, z)| Restraint::new(s, f, z).unwrap())
}

prop_compose! {
    fn any_link_config()(
        f in prop::array::uniform9(finite()),
        unit in any_unit(), sign in any_sign(), origin in any_origin(),
        v0 in prop::option::of(finite()),
        count in 1u8..=MAX_CLEARANCES as u8,
        cl in prop::array::uniform8(finite()),
        on_predictor in any::<bool>(), on_command in any::<bool>(),
        algorithm in prop::option::of(any_link_algorithm()),
        occupant in prop::option::of(any_restraint()),
    ) -> LinkConfig {
        let mut clearances_m = [0.0; MAX_CLEARANCES];
        clearances_m[..count as usize].copy_from_slice(&cl[..count as usize]);
        LinkConfig {
            core: Config {
                sample_period_s: f[0], unit, sign, origin, clearance_count: count as usize,
                clearances_m, inflation_s: f[1], full_scale: f[2], impact_speed_mps: v0,
                event_threshold_mps2: f[3], debounce_s: f[4], end_quiet_s: f[5],
                max_event_s: f[6], fire_gate_mps: f[7], occupant,
            },
            fire_policy: FirePolicy { on_predictor, on_command },
            algorithm,
        }
    }
}

prop_compose! {
    fn any_clearance()(
        t in prop::option::of(finite()), r in prop::option::of(finite()),
        k in prop::option::of(0u32..u32::MAX), f in prop::option::of(0u32..u32::MAX),
    ) -> ClearanceStatus {
        ClearanceStatus { t_clearance_s: t, rttf_s: r, known_step: k, fire_required_step: f }
    }
}

fn any_phase() -> impl Strategy<Value = LinkPhase> {
    prop_oneof![
        Just(LinkPhase::NotConfigured),
        Just(LinkPhase::AwaitingFirstSample),
        Just(LinkPhase::Armed),
        Just(LinkPhase::Debouncing),
        Just(LinkPhase::InEvent),
        Just(LinkPhase::Latched),
    ]
}

prop_compose! {
    fn any_status()(
        head in any::<(u16, u32, u32, u32)>(), phase in any_phase(),
        flags in any::<(bool, bool, bool)>(), masks in any::<(u8, u8)>(),
        kin in (finite(), finite()),
        occupant_travel_m in prop::option::of(finite()),
        fire_step in prop::option::of(0u32..u32::MAX),
        sensor_fire_step in prop::option::of(0u32..u32::MAX),
        algorithm in prop::option::of(any_kind()),
        counts in prop::collection::vec(any::<u32>(), 9),
        link in prop::collection::vec(any::<u32>(), 10),
        cl in prop::collection::vec(any_clearance(), 0..=MAX_CLEARANCES),
    ) -> Status {
        let mut clearances = [ClearanceStatus::default(); MAX_CLEARANCES];
        clearances[..cl.len()].copy_from_slice(&cl);
        Status {
            ack_seq: head.0, session: head.1, next_sample: head.2, sample_digest: counts[8],
            step_index: head.3, phase,
            degraded: flags.0, fire_line_active: flags.1, fired: flags.2,
            reached_mask: masks.0, fire_required_mask: masks.1,
            travel_m: kin.0, delta_v_mps: kin.1, fire_step, sensor_fire_step, algorithm,
            fire_pulses: counts[0], events: counts[1],
            faults: FaultCounters {
                nan: counts[2], infinite: counts[3], saturated: counts[4],
                gaps: counts[5], missing_samples: counts[6],
            },
            fire_ignored: counts[7],
            link: LinkStats {
                frames: link[0], cobs_errors: link[1], crc_errors: link[2],
                length_errors: link[3], malformed: link[4], lost_frames: link[5],
                out_of_order: link[6], duplicates: link[7], sample_gaps: link[8],
                overruns: link[9],
            },
            occupant_travel_m,
            clearance_count: cl.len() as u8,
            clearances,
        }
    }
}

fn any_error_code() -> impl Strategy<Value = ErrorCode> {
    prop_oneof![
        Just(ErrorCode::NotConfigured),
        Just(ErrorCode::ConfigRejected),
        Just(ErrorCode::StaleSamples),
        Just(ErrorCode::Malformed),
        Just(ErrorCode::UnsupportedVersion),
        Just(ErrorCode::UnsupportedKind),
        Just(ErrorCode::UnknownAlgorithm),
        Just(ErrorCode::AlgorithmRejected),
    ]
}

proptest! {
    #[test]
    fn configure_round_trips(seq in any::<u16>(), session in any::<u32>(), config in any_link_config()) {
        let msg = Message::Configure { session, config };
        prop_assert_eq!(round_trip(seq, &msg), (seq, msg));
    }

    #[test]
    fn samples_round_trip_bit_exact(
        seq in any::<u16>(), first in any::<u32>(),
        bits in prop::collection::vec(any::<u32>(), 1..=MAX_SAMPLES_PER_FRAME),
    ) {
        // Any bit pattern, NaN payloads and signed zeros included.
        let xs: Vec<f32> = bits.iter().map(|&b| f32::from_bits(b)).collect();
        let msg = Message::Samples(SampleBlock::new(first, &xs).unwrap());
        let (s, back) = round_trip(seq, &msg);
        prop_assert_eq!(s, seq);
        let Message::Samples(b) = back else { panic!("not samples") };
        prop_assert_eq!(b.first_index, first);
        let got: Vec<u32> = b.samples().iter().map(|x| x.to_bits()).collect();
        prop_assert_eq!(got, bits);
    }

    #[test]
    fn status_round_trips(seq in any::<u16>(), status in any_status()) {
        let msg = Message::Status(status);
        prop_assert_eq!(round_trip(seq, &msg), (seq, msg));
    }

    #[test]
    fn error_round_trips(seq in any::<u16>(), ack_seq in any::<u16>(), code in any_error_code(), detail in any::<u8>()) {
        let msg = Message::Error(ErrorReport { ack_seq, code, detail });
        prop_assert_eq!(round_trip(seq, &msg), (seq, msg));
    }
}

#[test]
fn fire_and_reset_round_trip() {
    for msg in [Message::Fire, Message::Reset] {
        for seq in [0, 1, 0x00FF, 0xFF00, 0xFFFF] {
            assert_eq!(round_trip(seq, &msg), (seq, msg));
        }
    }
}

#[test]
fn largest_frames_fit() {
    let mut s = Status {
        clearance_count: MAX_CLEARANCES as u8,
        ..Status::default()
    };
    s.link.frames = u32::MAX;
    let mut out = [0u8; MAX_WIRE_LEN];
    let n = Message::Status(s).encode(1, &mut out).unwrap();
    // A status with every clearance is the longest frame: exactly the limit.
    assert_eq!(n, MAX_WIRE_LEN);
    const { assert!(MAX_FRAME_LEN < 254) };
    // Too small a buffer is refused, not a panic.
    let mut small = [0u8; 16];
    assert_eq!(Message::Status(s).encode(1, &mut small), None);
}

#[test]
fn config_survives_the_link() {
    let config = Config::<3>::new(1.0 / 3200.0)
        .with_clearances(&[0.127, 0.1524, 0.2])
        .with_unit(AccelUnit::MetrePerSecondSquared)
        .with_sign(SignConvention::DecelerationPositive)
        .with_inflation(0.025)
        .with_full_scale(200.0 * 9.80665)
        .with_impact_speed(15.6)
        .with_origin(TimeOrigin::Threshold)
        .with_event_threshold(40.0, 0.5e-3)
        .with_event_end(15.0e-3, 0.25)
        .with_fire_gate(2.5);
    let link = LinkConfig::from_config(&config).unwrap();
    let (_, back) = round_trip(
        9,
        &Message::Configure {
            session: 1,
            config: link,
        },
    );
    let Message::Configure { config: back, .. } = back else {
        panic!()
    };
    assert_eq!(back.to_config::<3>(), config);
    // A wider evaluator gets the same clearances.
    let wide = back.to_config::<8>();
    assert_eq!(wide.clearances(), config.clearances());
    // A narrower one is refused by validation, not truncated.
    assert!(Evaluator::new(&back.to_config::<2>()).is_err());
    // More clearances than the link carries: core's own error, from core's
    // validation (the one check of the count).
    let nine = Config::<9>::new(1.0e-4).with_clearances(&[0.1; 9]);
    assert_eq!(
        LinkConfig::from_config(&nine),
        Err(rttf_core::ConfigError::TooManyClearances)
    );
    // Defaults survive too.
    let d = Config::<1>::new(1.0e-4);
    assert_eq!(LinkConfig::from_config(&d).unwrap().to_config::<1>(), d);
}

/// A frame's bytes (before COBS, CRC included) resealed: a new CRC over
/// the edited body, COBS-encoded with its delimiter.
fn reseal(raw: &[u8]) -> Vec<u8> {
    let body = &raw[..raw.len() - 4];
    let mut f = body.to_vec();
    f.extend_from_slice(&rttf_link::frame::crc32c(body).to_le_bytes());
    let mut enc = vec![0u8; f.len() + 2];
    let m = cobs::try_encode(&f, &mut enc).unwrap();
    enc.truncate(m);
    enc.push(0);
    enc
}

#[test]
fn undecodable_frames() {
    // Valid CRC, bad payloads: each is a message error, not a panic.
    let block = SampleBlock::new(0, &[1.0, 2.0]).unwrap();
    let mut out = [0u8; MAX_WIRE_LEN];
    let n = Message::Samples(block).encode(3, &mut out).unwrap();
    let mut raw = [0u8; MAX_FRAME_LEN];
    let len = cobs::decode(&out[..n - 1], &mut raw).unwrap().frame_size();
    // Count says 3 samples, 2 present.
    let mut bad = raw[..len].to_vec();
    bad[8] = 3;
    assert_eq!(
        decode_wire(&reseal(&bad)),
        Err(WireError::Message(rttf_link::MessageError::Length))
    );
    // Count 0.
    bad[8] = 0;
    assert_eq!(
        decode_wire(&reseal(&bad)),
        Err(WireError::Message(rttf_link::MessageError::InvalidField))
    );
    // Unknown kind, other version.
    let mut bad = raw[..len].to_vec();
    bad[1] = 0x42;
    assert_eq!(
        decode_wire(&reseal(&bad)),
        Err(WireError::Message(rttf_link::MessageError::UnknownKind(
            0x42
        )))
    );
    // A version 1 frame (before the fire algorithm) is refused, typed.
    let mut bad = raw[..len].to_vec();
    bad[0] = 1;
    assert_eq!(
        decode_wire(&reseal(&bad)),
        Err(WireError::Message(rttf_link::MessageError::Version(1)))
    );

    // The fire algorithm's decode errors are typed: an unknown code, and a
    // parameter count that is not the table's.
    let config = LinkConfig::from_config(&Config::<1>::new(1.0e-4))
        .unwrap()
        .with_algorithm(&Algorithm::new(AlgorithmKind::Window));
    let n = Message::Configure { session: 5, config }
        .encode(4, &mut out)
        .unwrap();
    let len = cobs::decode(&out[..n - 1], &mut raw).unwrap().frame_size();
    // Layout: 4 header, 4 session, 48 f32, 5 bytes, 1 clearance, then code,
    // count, 2 parameters, 4 CRC.
    let code_at = 4 + 4 + 48 + 5 + 4;
    assert_eq!(raw[code_at], AlgorithmKind::Window.code());
    assert_eq!(raw[code_at + 1], 2);
    assert_eq!(len, code_at + 2 + 8 + 4);
    let mut bad = raw[..len].to_vec();
    bad[code_at] = 0x33;
    assert_eq!(
        decode_wire(&reseal(&bad)),
        Err(WireError::Message(MessageError::UnknownAlgorithm(0x33)))
    );
    let mut bad = raw[..len].to_vec();
    bad[code_at + 1] = 3;
    assert_eq!(
        decode_wire(&reseal(&bad)),
        Err(WireError::Message(MessageError::AlgorithmParamCount {
            kind: AlgorithmKind::Window,
            got: 3
        }))
    );
    // "No algorithm" with parameters is malformed.
    let mut bad = raw[..len].to_vec();
    bad[code_at] = 0;
    assert_eq!(
        decode_wire(&reseal(&bad)),
        Err(WireError::Message(MessageError::InvalidField))
    );
}

/// The restraint rides in `Configure` (flag bit 3 and three `f32` after the
/// fire gate); a restraint out of range, or restraint values without the
/// flag, are malformed; and the device's `Status` carries the belted
/// travel and the belted requirement of its evaluator.
#[test]
fn the_restraint_survives_the_link() {
    let r = Restraint::new(0.0, 7.8, 0.2).unwrap();
    let core = Config::<1>::new(1.0e-4).with_occupant(Some(r));
    let config = LinkConfig::from_config(&core).unwrap();
    let (_, back) = round_trip(9, &Message::Configure { session: 2, config });
    let Message::Configure { config: got, .. } = back else {
        panic!("not a Configure")
    };
    assert_eq!(got.core.occupant, Some(r));
    assert_eq!(got.to_config::<1>(), core);

    let mut out = [0u8; MAX_WIRE_LEN];
    let mut raw = [0u8; MAX_FRAME_LEN];
    let n = Message::Configure { session: 2, config }
        .encode(4, &mut out)
        .unwrap();
    let len = cobs::decode(&out[..n - 1], &mut raw).unwrap().frame_size();
    // 4 header, 4 session, 9 f32, then slack, frequency, damping.
    let freq_at = 4 + 4 + 9 * 4 + 4;
    assert_eq!(&raw[freq_at..freq_at + 4], &7.8f32.to_le_bytes());
    let flags_at = 4 + 4 + 12 * 4 + 3;
    assert_eq!(raw[flags_at] & 0b1000, 0b1000);
    let mut bad = raw[..len].to_vec();
    bad[freq_at..freq_at + 4].copy_from_slice(&200.0f32.to_le_bytes());
    assert_eq!(
        decode_wire(&reseal(&bad)),
        Err(WireError::Message(MessageError::InvalidField))
    );
    let mut bad = raw[..len].to_vec();
    bad[flags_at] &= !0b1000;
    assert_eq!(
        decode_wire(&reseal(&bad)),
        Err(WireError::Message(MessageError::InvalidField))
    );

    // The status of a belted evaluator: its travel, and its requirement.
    let mut ev = Evaluator::new(&core).unwrap();
    for _ in 0..600 {
        ev.step(-20.0);
    }
    let st = Status::from_evaluator(&ev);
    assert_eq!(st.occupant_travel_m, Some(ev.occupant().unwrap().travel()));
    assert_eq!(
        st.clearances()[0].t_clearance_s,
        ev.clearance(0).unwrap().t_clearance_s
    );
    assert_eq!(st.reached_mask, ev.reached_mask());
    let (_, back) = round_trip(1, &Message::Status(st));
    assert_eq!(back, Message::Status(st));
    let free = Status::from_evaluator(&Evaluator::new(&Config::<1>::new(1.0e-4)).unwrap());
    assert_eq!(free.occupant_travel_m, None);
}

#[test]
fn every_algorithm_survives_the_link() {
    for kind in AlgorithmKind::ALL {
        // Non-default values, in range: the midpoint of each row.
        let mut a = Algorithm::new(kind);
        for (i, p) in kind.params().iter().enumerate() {
            a.set_index(i, 0.5 * (p.min + p.max)).unwrap();
        }
        let config = LinkConfig::from_config(&Config::<1>::new(1.0e-4))
            .unwrap()
            .with_algorithm(&a);
        let (_, back) = round_trip(1, &Message::Configure { session: 2, config });
        let Message::Configure { config: back, .. } = back else {
            panic!()
        };
        let wire = back.algorithm.unwrap();
        assert_eq!(wire.params().len(), kind.params().len());
        assert_eq!(wire.to_algorithm().unwrap(), a, "{kind}");
    }
    // Out of range: refused with the index of the parameter.
    let mut wire = LinkAlgorithm::defaults(AlgorithmKind::Window);
    wire.values[1] = -1.0;
    assert_eq!(wire.to_algorithm().unwrap_err().index, 1);
}

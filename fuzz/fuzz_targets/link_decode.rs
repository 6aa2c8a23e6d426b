//! The link's frame and message decoders on arbitrary bytes: every frame
//! the streaming decoder yields that holds a message re-encodes to a frame
//! that decodes to the same message, and encoding that again gives the
//! same bytes (idempotent bit for bit, NaN payloads included); a `Samples`
//! message carries exactly the payload's index and sample bits; no byte
//! sequence makes either decoder (or `decode_wire`) panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rttf_link::{FrameDecoder, MAX_WIRE_LEN, Message, decode_wire};

fn encode(seq: u16, msg: &Message) -> Vec<u8> {
    let mut out = [0u8; MAX_WIRE_LEN];
    let n = msg
        .encode(seq, &mut out)
        .expect("MAX_WIRE_LEN always suffices");
    out[..n].to_vec()
}

fuzz_target!(|data: &[u8]| {
    let mut dec = FrameDecoder::new();
    for &b in data {
        let Some(Ok(frame)) = dec.push(b) else {
            continue;
        };
        let seq = frame.seq();
        let Ok(msg) = Message::decode(&frame) else {
            continue;
        };
        if let Message::Samples(block) = &msg {
            let p = frame.payload();
            let word = |at: usize| u32::from_le_bytes([p[at], p[at + 1], p[at + 2], p[at + 3]]);
            assert_eq!(block.first_index, word(0));
            assert_eq!(block.samples().len(), usize::from(p[4]));
            for (i, s) in block.samples().iter().enumerate() {
                assert_eq!(s.to_bits(), word(5 + 4 * i), "sample {i} changed");
            }
        }
        let wire = encode(seq, &msg);
        let (seq2, msg2) = decode_wire(&wire).expect("a re-encoded frame decodes");
        assert_eq!(seq2, seq);
        assert_eq!(encode(seq2, &msg2), wire, "encoding is not idempotent");
    }
    let _ = decode_wire(data);
});

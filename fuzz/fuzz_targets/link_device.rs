//! The device end of the link (`DeviceLink`) fed a byte stream built from
//! the input: valid frames (configure, samples with chosen indices and raw
//! `f32` bits, fire, reset, stale and repeated sequence numbers) mixed with
//! raw bytes, flipped bits, truncations and duplicates. Checked after every
//! byte:
//! * never a wrong sample: every sample the application receives, at its
//!   index, is bit for bit the sample at that index of some intact
//!   `Samples` frame of the stream (an oracle that decodes each
//!   `0x00`-delimited chunk on its own);
//! * the application's sample index always equals the link's
//!   `next_sample` (gaps handed over as gaps, never lost or doubled), and the
//!   link's sample digest is the digest of exactly the samples the
//!   application was given in the session;
//! * every reply is a frame that decodes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rttf_core::Config;
use rttf_link::{
    Application, DeviceLink, LinkConfig, MAX_WIRE_LEN, Message, Refusal, SampleBlock, SampleDigest,
    Status, decode_wire,
};

/// Records what the link hands over.
#[derive(Default)]
struct Recorder {
    /// Index of the next sample in the session.
    pos: u64,
    /// `(index, bits)` of every sample applied.
    applied: Vec<(u64, u32)>,
    /// The digest of the samples applied in the session.
    digest: SampleDigest,
}

impl Application for Recorder {
    fn configure(&mut self, _: &LinkConfig) -> Result<(), Refusal> {
        self.pos = 0;
        self.digest = SampleDigest::new();
        Ok(())
    }
    fn samples(&mut self, missing_before: u32, samples: &[f32]) -> Result<(), Refusal> {
        self.pos += u64::from(missing_before);
        for s in samples {
            self.applied.push((self.pos, s.to_bits()));
            self.digest.push(self.pos as u32, *s);
            self.pos += 1;
        }
        Ok(())
    }
    fn fire(&mut self) -> Result<(), Refusal> {
        Ok(())
    }
    fn reset(&mut self) -> Result<(), Refusal> {
        self.pos = 0;
        self.digest = SampleDigest::new();
        Ok(())
    }
    fn status(&self) -> Status {
        Status::default()
    }
}

struct Input<'a>(&'a [u8]);

impl Input<'_> {
    fn byte(&mut self) -> Option<u8> {
        let (&b, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(b)
    }
    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes([
            self.byte()?,
            self.byte()?,
            self.byte()?,
            self.byte()?,
        ]))
    }
}

fn encode(seq: u16, msg: &Message) -> Vec<u8> {
    let mut out = [0u8; MAX_WIRE_LEN];
    let n = msg.encode(seq, &mut out).expect("fits");
    out[..n].to_vec()
}

fuzz_target!(|data: &[u8]| {
    let config = LinkConfig::from_config(&Config::<4>::from_rate_hz(10_000.0)).expect("default");
    let mut input = Input(data);
    let mut stream: Vec<u8> = Vec::new();
    let mut last: Vec<u8> = Vec::new();
    let (mut seq, mut index) = (0u16, 0u32);
    while let Some(op) = input.byte() {
        let frame = match op % 9 {
            0 => {
                let n = input.byte().unwrap_or(0) % 64;
                (0..n).filter_map(|_| input.byte()).collect()
            }
            1 | 2 => {
                let delta = i32::from(input.byte().unwrap_or(0).cast_signed());
                let count = 1 + usize::from(input.byte().unwrap_or(0) % 32);
                let samples: Vec<f32> = (0..count)
                    .map(|_| f32::from_bits(input.u32().unwrap_or(0)))
                    .collect();
                let first = index.saturating_add_signed(delta);
                let block = SampleBlock::new(first, &samples).expect("1..=32");
                index = block.end_index();
                encode(seq, &Message::Samples(block))
            }
            3 => {
                index = 0;
                let session = u32::from(input.byte().unwrap_or(0));
                encode(seq, &Message::Configure { session, config })
            }
            4 => encode(seq, &Message::Fire),
            5 => {
                index = 0;
                encode(seq, &Message::Reset)
            }
            6 => {
                // A bit flipped in the last frame, sent again.
                let mut f = last.clone();
                if !f.is_empty() {
                    let at = usize::from(input.byte().unwrap_or(0)) % f.len();
                    f[at] ^= 1 << (input.byte().unwrap_or(0) % 8);
                }
                f
            }
            7 => last.clone(),
            _ => {
                // The last frame cut short, then a delimiter.
                let keep = usize::from(input.byte().unwrap_or(0)) % (last.len() + 1);
                let mut f = last[..keep].to_vec();
                f.push(0);
                f
            }
        };
        // Sequence numbers: mostly the next, sometimes an old one again.
        match op / 9 % 4 {
            0 => seq = seq.wrapping_sub(u16::from(op % 3)),
            _ => seq = seq.wrapping_add(1),
        }
        stream.extend_from_slice(&frame);
        last = frame;
    }
    // The oracle: each chunk between delimiters decoded on its own.
    let mut offered: Vec<(u64, u32)> = Vec::new();
    for chunk in stream.split(|&b| b == 0) {
        let mut wire = chunk.to_vec();
        wire.push(0);
        if let Ok((_, Message::Samples(b))) = decode_wire(&wire) {
            for (i, s) in b.samples().iter().enumerate() {
                offered.push((u64::from(b.first_index) + i as u64, s.to_bits()));
            }
        }
    }
    offered.sort_unstable();

    let mut link = DeviceLink::new();
    let mut app = Recorder::default();
    let mut reply = [0u8; MAX_WIRE_LEN];
    let mut checked = 0;
    for &b in &stream {
        let n = link.push_byte(b, &mut app, &mut reply);
        if n > 0 {
            decode_wire(&reply[..n]).expect("a reply decodes");
        }
        assert_eq!(
            u64::from(link.next_sample()),
            app.pos,
            "the link's index and the application's differ"
        );
        assert_eq!(
            link.sample_digest(),
            app.digest,
            "the link's sample digest is not that of the samples applied"
        );
        for &(i, bits) in &app.applied[checked..] {
            assert!(
                offered.binary_search(&(i, bits)).is_ok(),
                "sample {i} = {bits:#010x} was never sent intact"
            );
        }
        checked = app.applied.len();
    }
});

//! The host end of the link (`HostSession`) reading arbitrary bytes as the
//! device's replies, while it configures, sends samples, fires and resets.
//! Checked: a reply the session accepts was sent intact (it is, bit for
//! bit, the message of some `0x00`-delimited chunk of the bytes delivered
//! so far, decoded on its own), acknowledges the request it answers, and a status is of this
//! session; the session never hangs (a silent device is a timeout) and
//! never panics.
#![no_main]

use std::collections::VecDeque;

use libfuzzer_sys::fuzz_target;
use rttf_core::Config;
use rttf_link::{
    HostSession, LinkConfig, MAX_WIRE_LEN, Message, SessionError, SessionPolicy, Status, Transport,
    decode_wire,
};

/// Replies from the input, in reads of the sizes the input chooses.
struct Replay {
    bytes: VecDeque<u8>,
    /// What the session was given, in order.
    delivered: Vec<u8>,
    reads: u32,
}

impl Transport for Replay {
    type Error = ();
    fn write_all(&mut self, _: &[u8]) -> Result<(), ()> {
        Ok(())
    }
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, ()> {
        self.reads += 1;
        assert!(self.reads < 1_000_000, "the session does not stop reading");
        let Some(n) = self.bytes.pop_front() else {
            return Ok(0);
        };
        let n = usize::from(n).min(buf.len()).min(self.bytes.len());
        for b in buf.iter_mut().take(n) {
            *b = self.bytes.pop_front().unwrap_or(0);
            self.delivered.push(*b);
        }
        Ok(n)
    }
}

fn encode(seq: u16, msg: &Message) -> Vec<u8> {
    let mut out = [0u8; MAX_WIRE_LEN];
    let n = msg.encode(seq, &mut out).expect("fits");
    out[..n].to_vec()
}

const SESSION: u32 = 0x5eed;

/// Every intact device message in `delivered`, as its own re-encoding.
fn sent(delivered: &[u8]) -> Vec<Vec<u8>> {
    let mut sent = Vec::new();
    for chunk in delivered.split(|&b| b == 0) {
        let mut wire = chunk.to_vec();
        wire.push(0);
        if let Ok((_, msg)) = decode_wire(&wire) {
            sent.push(encode(0, &msg));
        }
    }
    sent
}

fuzz_target!(|data: &[u8]| {
    let config = LinkConfig::from_config(&Config::<4>::from_rate_hz(10_000.0)).expect("default");
    let transport = Replay {
        bytes: data.iter().copied().collect(),
        delivered: Vec::new(),
        reads: 0,
    };
    let policy = SessionPolicy {
        idle_polls: 2,
        retries: 1,
    };
    let mut host = HostSession::new(transport, policy, SESSION);
    let mut index = 0u32;
    for request in 0u16..64 {
        let result: Result<Status, SessionError<()>> = match request % 5 {
            0 => host.configure(&config),
            1 | 2 => {
                let r = host.samples(index, &[0.5, -1.0, f32::from_bits(0x7fc0_0001)]);
                index += 3;
                r
            }
            3 => host.fire(),
            _ => host.reset(),
        };
        match result {
            Ok(status) => {
                assert_eq!(status.session, SESSION, "a status of another session");
                assert_eq!(status.ack_seq, request, "a reply to another request");
                let bits = encode(0, &Message::Status(status));
                assert!(
                    sent(&host.transport().delivered).contains(&bits),
                    "an accepted status that was never sent intact"
                );
            }
            Err(SessionError::Refused(e)) => {
                assert_eq!(e.ack_seq, request, "a refusal of another request");
                let bits = encode(0, &Message::Error(e));
                assert!(
                    sent(&host.transport().delivered).contains(&bits),
                    "an accepted refusal that was never sent intact"
                );
            }
            Err(SessionError::Timeout { .. }) => {
                if host.transport().bytes.is_empty() {
                    break;
                }
            }
            Err(_) => {}
        }
    }
});

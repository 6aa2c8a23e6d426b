//! Framing: CRC-32C, COBS encoding with a `0x00` delimiter, and a streaming
//! decoder fed one byte at a time (see the crate docs for the layout).

/// Protocol version carried in byte 0 of every frame.
pub const VERSION: u8 = 4;
/// Version, kind and sequence number.
pub const HEADER_LEN: usize = 4;
/// CRC-32C at the end of the frame.
pub const CRC_LEN: usize = 4;
/// Shortest valid frame (empty payload).
pub const MIN_FRAME_LEN: usize = HEADER_LEN + CRC_LEN;
/// Longest frame before COBS encoding (a `Status` with 8 clearances).
pub const MAX_FRAME_LEN: usize = HEADER_LEN + MAX_PAYLOAD_LEN + CRC_LEN;
/// Longest payload a frame carries, bytes: the longest message, a `Status`
/// with 8 clearances (the message layer asserts at compile time that its
/// longest message is exactly this).
pub const MAX_PAYLOAD_LEN: usize = 244;
/// Longest frame on the wire: COBS overhead (one byte below 254 bytes) and
/// the `0x00` delimiter.
pub const MAX_WIRE_LEN: usize = cobs::max_encoding_length(MAX_FRAME_LEN) + 1;

// One COBS block: the encoder never needs a chained (0xFF) code byte.
const _: () = assert!(MAX_FRAME_LEN < 254);

const CRC32C: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISCSI);

/// CRC-32C (Castagnoli) of `bytes`.
pub fn crc32c(bytes: &[u8]) -> u32 {
    CRC32C.checksum(bytes)
}

/// CRC-32C of `prefix` followed by `bytes`, from `crc`, the CRC-32C of
/// `prefix` (0 for an empty one): a CRC kept running across calls.
pub fn crc32c_extend(crc: u32, bytes: &[u8]) -> u32 {
    // CRC_32_ISCSI reflects its input and output and inverts the register
    // at both ends: after `prefix` the register is `!crc`, which the
    // catalogue's initial value takes bit-reversed.
    let mut d = CRC32C.digest_with_initial((!crc).reverse_bits());
    d.update(bytes);
    d.finalize()
}

/// Why a received frame was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// The COBS encoding was broken (a delimiter inside a code block).
    Cobs,
    /// More bytes than [`MAX_FRAME_LEN`] before a delimiter.
    TooLong,
    /// Fewer bytes than a header and a CRC.
    TooShort,
    /// The CRC did not match.
    Crc,
}

impl core::fmt::Display for FrameError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            FrameError::Cobs => "invalid COBS encoding",
            FrameError::TooLong => "frame too long",
            FrameError::TooShort => "frame too short",
            FrameError::Crc => "CRC mismatch",
        })
    }
}

impl core::error::Error for FrameError {}

/// A decoded frame whose length and CRC are valid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RawFrame<'a> {
    bytes: &'a [u8],
}

impl<'a> RawFrame<'a> {
    /// Checks the length and CRC of a decoded (un-COBSed) frame.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, FrameError> {
        if bytes.len() < MIN_FRAME_LEN {
            return Err(FrameError::TooShort);
        }
        if bytes.len() > MAX_FRAME_LEN {
            return Err(FrameError::TooLong);
        }
        let (body, crc) = bytes
            .split_last_chunk::<CRC_LEN>()
            .ok_or(FrameError::TooShort)?;
        if crc32c(body) != u32::from_le_bytes(*crc) {
            return Err(FrameError::Crc);
        }
        Ok(Self { bytes: body })
    }

    /// Protocol version (byte 0).
    pub fn version(&self) -> u8 {
        self.bytes.first().copied().unwrap_or(0)
    }

    /// Message kind (byte 1).
    pub fn kind(&self) -> u8 {
        self.bytes.get(1).copied().unwrap_or(0)
    }

    /// The sender's sequence number (bytes 2..4).
    pub fn seq(&self) -> u16 {
        match self.bytes.get(2..4) {
            Some(&[lo, hi]) => u16::from_le_bytes([lo, hi]),
            _ => 0,
        }
    }

    /// The payload (between the header and the CRC).
    pub fn payload(&self) -> &'a [u8] {
        self.bytes.get(HEADER_LEN..).unwrap_or(&[])
    }
}

/// Seals a frame body (header and payload, `body_len` bytes at the start of
/// `raw`) with its CRC and COBS-encodes it, with the delimiter, into `out`.
/// Returns the number of bytes to send, or `None` when a buffer is too small.
pub(crate) fn seal(
    raw: &mut [u8; MAX_FRAME_LEN],
    body_len: usize,
    out: &mut [u8],
) -> Option<usize> {
    let frame_len = body_len.checked_add(CRC_LEN)?;
    let crc = crc32c(raw.get(..body_len)?);
    raw.get_mut(body_len..frame_len)?
        .copy_from_slice(&crc.to_le_bytes());
    let n = cobs::try_encode(raw.get(..frame_len)?, out).ok()?;
    *out.get_mut(n)? = 0;
    n.checked_add(1)
}

/// Streaming frame decoder: feed it every received byte with
/// [`FrameDecoder::push`]; it yields a frame (or the reason one was
/// dropped) at each delimiter. O(1) per byte, no allocation, fit to run in a
/// UART receive interrupt.
///
/// After any error the decoder resynchronises at the next `0x00`: a
/// corrupt frame never swallows the frame after it.
#[derive(Debug)]
pub struct FrameDecoder {
    state: cobs::DecoderState,
    buf: [u8; MAX_FRAME_LEN],
    len: usize,
    discarding: bool,
}

impl Default for FrameDecoder {
    fn default() -> Self {
        Self::new()
    }
}

impl FrameDecoder {
    /// An idle decoder.
    pub const fn new() -> Self {
        Self {
            state: cobs::DecoderState::Idle,
            buf: [0; MAX_FRAME_LEN],
            len: 0,
            discarding: false,
        }
    }

    /// Forgets a partly received frame.
    pub fn reset(&mut self) {
        self.state = cobs::DecoderState::Idle;
        self.len = 0;
        self.discarding = false;
    }

    /// Feeds one received byte. Returns `None` while a frame is incomplete
    /// (and for empty frames, i.e. repeated delimiters), `Some(Ok(frame))`
    /// for a frame with a valid length and CRC, `Some(Err(e))` for a dropped
    /// one.
    pub fn push(&mut self, byte: u8) -> Option<Result<RawFrame<'_>, FrameError>> {
        if self.discarding {
            if byte == 0 {
                self.reset();
                return Some(Err(FrameError::TooLong));
            }
            return None;
        }
        match self.state.feed(byte) {
            // Only a delimiter inside a code block fails; the state machine
            // is idle again, ready for the next frame.
            Err(_) => {
                self.len = 0;
                Some(Err(FrameError::Cobs))
            }
            Ok(cobs::DecodeResult::NoData) => None,
            Ok(cobs::DecodeResult::DataStart) => {
                self.len = 0;
                None
            }
            Ok(cobs::DecodeResult::DataContinue(b)) => {
                if let Some(slot) = self.buf.get_mut(self.len) {
                    *slot = b;
                    self.len = self.len.saturating_add(1);
                } else {
                    // Drop everything up to the next delimiter.
                    self.state = cobs::DecoderState::Idle;
                    self.discarding = true;
                }
                None
            }
            Ok(cobs::DecodeResult::DataComplete) => {
                let len = core::mem::take(&mut self.len);
                let bytes = self.buf.get(..len).unwrap_or(&[]);
                Some(RawFrame::parse(bytes))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wire(body: &[u8]) -> Vec<u8> {
        let mut raw = [0u8; MAX_FRAME_LEN];
        raw[..body.len()].copy_from_slice(body);
        let mut out = [0u8; MAX_WIRE_LEN];
        let n = seal(&mut raw, body.len(), &mut out).unwrap();
        out[..n].to_vec()
    }

    fn decode_all(bytes: &[u8]) -> Vec<Result<Vec<u8>, FrameError>> {
        let mut d = FrameDecoder::new();
        let mut out = Vec::new();
        for &b in bytes {
            if let Some(r) = d.push(b) {
                out.push(r.map(|f| {
                    let mut v = vec![f.version(), f.kind()];
                    v.extend_from_slice(&f.seq().to_le_bytes());
                    v.extend_from_slice(f.payload());
                    v
                }));
            }
        }
        out
    }

    #[test]
    fn crc32c_check_value() {
        // The catalogue's check value for "123456789".
        assert_eq!(crc32c(b"123456789"), 0xE306_9283);
    }

    #[test]
    fn sizes() {
        assert_eq!(MAX_WIRE_LEN, MAX_FRAME_LEN + 2);
    }

    #[test]
    fn round_trip_with_zeros_and_delimiters() {
        let body = [1u8, 2, 0, 0, 0, 0, 7, 0];
        let mut stream = vec![0, 0];
        stream.extend(wire(&body));
        stream.push(0);
        stream.extend(wire(&body));
        let got = decode_all(&stream);
        assert_eq!(got, vec![Ok(body.to_vec()), Ok(body.to_vec())]);
    }

    #[test]
    fn no_zero_inside_encoded_frame() {
        let body: Vec<u8> = (0..(MAX_FRAME_LEN - CRC_LEN) as u8)
            .map(|i| i % 3)
            .collect();
        let w = wire(&body);
        assert_eq!(w.iter().position(|&b| b == 0), Some(w.len() - 1));
        assert_eq!(*w.last().unwrap(), 0);
    }

    #[test]
    fn errors() {
        // Too short: a valid COBS frame of 3 bytes.
        let mut out = [0u8; 8];
        let n = cobs::try_encode(&[1, 2, 3], &mut out).unwrap();
        let mut s = out[..n].to_vec();
        s.push(0);
        assert_eq!(decode_all(&s), vec![Err(FrameError::TooShort)]);
        // Bad CRC.
        let mut w = wire(&[1, 1, 0, 0, 9]);
        w[1] ^= 0x10;
        assert_eq!(decode_all(&w), vec![Err(FrameError::Crc)]);
        // Broken COBS: a delimiter inside a block, then a good frame.
        let good = wire(&[1, 1, 5, 0]);
        let mut s = vec![5, 1, 0];
        s.extend(&good);
        let got = decode_all(&s);
        assert_eq!(got, vec![Err(FrameError::Cobs), Ok(vec![1, 1, 5, 0])]);
        // Too long, then a good frame.
        let mut s = vec![0xFF; 600];
        s.push(0);
        s.extend(&good);
        let got = decode_all(&s);
        assert_eq!(got, vec![Err(FrameError::TooLong), Ok(vec![1, 1, 5, 0])]);
    }
}

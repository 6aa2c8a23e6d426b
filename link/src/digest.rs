//! The sample digest: a running CRC-32C of every sample a device applied,
//! which the device reports in each `Status` so that the host can prove the
//! device integrated exactly the samples it sent, at the indices it sent
//! them (a wrong, doubled, lost or shifted sample changes it).

use crate::frame::crc32c_extend;

/// CRC-32C over the 8-byte records `index u32 LE, sample bits u32 LE` of the
/// samples applied since the session's `Configure` or the last `Reset`, in
/// the order applied; 0 before any. A gap adds nothing: the samples after it
/// carry their own indices.
///
/// ```
/// use rttf_link::SampleDigest;
/// let mut whole = SampleDigest::new();
/// whole.push_block(0, &[1.0, 2.0, 3.0]);
/// let mut cut = SampleDigest::new();
/// cut.push(0, 1.0);
/// cut.push_block(1, &[2.0, 3.0]);
/// assert_eq!(whole, cut);
/// let mut shifted = SampleDigest::new();
/// shifted.push_block(1, &[1.0, 2.0, 3.0]);
/// assert_ne!(whole, shifted);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SampleDigest(u32);

impl SampleDigest {
    /// The digest of no samples.
    pub const fn new() -> Self {
        Self(0)
    }

    /// Adds the sample of index `index`.
    pub fn push(&mut self, index: u32, sample: f32) {
        let [a, b, c, d] = index.to_le_bytes();
        let [e, f, g, h] = sample.to_bits().to_le_bytes();
        self.0 = crc32c_extend(self.0, &[a, b, c, d, e, f, g, h]);
    }

    /// Adds `samples`, the first of index `first` (indices wrap past
    /// `u32::MAX`, as the link's do not: a session ends before).
    pub fn push_block(&mut self, first: u32, samples: &[f32]) {
        let mut index = first;
        for &x in samples {
            self.push(index, x);
            index = index.wrapping_add(1);
        }
    }

    /// The CRC-32C value.
    pub const fn value(self) -> u32 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::crc32c;
    use proptest::prelude::*;

    proptest! {
        /// A digest is the one-shot CRC-32C of its records, however the
        /// samples are cut into blocks.
        #[test]
        fn digest_is_crc_of_records(
            xs in proptest::collection::vec(any::<u32>(), 0..80),
            first in any::<u32>(),
            cut in 0usize..80,
        ) {
            let xs: Vec<f32> = xs.into_iter().map(f32::from_bits).collect();
            let mut records = Vec::new();
            for (i, x) in xs.iter().enumerate() {
                records.extend_from_slice(&first.wrapping_add(i as u32).to_le_bytes());
                records.extend_from_slice(&x.to_bits().to_le_bytes());
            }
            let cut = cut.min(xs.len());
            let mut d = SampleDigest::new();
            d.push_block(first, &xs[..cut]);
            d.push_block(first.wrapping_add(cut as u32), &xs[cut..]);
            prop_assert_eq!(d.value(), crc32c(&records));
        }
    }

    #[test]
    fn check_value() {
        // CRC-32C of "123456789" is 0xE3069283 (the catalogue's check value),
        // extended in two parts.
        assert_eq!(
            crc32c_extend(crc32c_extend(0, b"1234"), b"56789"),
            0xE306_9283
        );
        assert_eq!(SampleDigest::new().value(), 0);
    }
}

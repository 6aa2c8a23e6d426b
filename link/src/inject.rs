//! Fault injection for link campaigns (feature `inject`): a [`Transport`]
//! that flips a bit of, drops or duplicates bytes going either way, at a
//! fixed rate, and tallies what it did. It is a test instrument for the host
//! (`cargo xtask soak --firmware`); a device never needs it.

use rand_core::RngCore;

use crate::host::Transport;

/// One way of the link.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FaultTally {
    /// Bytes that passed the injector (before injection).
    pub bytes: u64,
    /// Bytes with one bit flipped.
    pub flips: u64,
    /// Bytes dropped.
    pub drops: u64,
    /// Bytes sent twice.
    pub duplicates: u64,
    /// Frames (the bytes up to and including a `0x00` delimiter) that had
    /// at least one fault.
    pub frames_hit: u64,
}

impl FaultTally {
    /// Every fault injected.
    pub fn faults(&self) -> u64 {
        self.flips
            .saturating_add(self.drops)
            .saturating_add(self.duplicates)
    }

    fn count(&mut self, fault: Fault) {
        let c = match fault {
            Fault::Flip(_) => &mut self.flips,
            Fault::Drop => &mut self.drops,
            Fault::Duplicate => &mut self.duplicates,
        };
        *c = c.saturating_add(1);
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fault {
    Flip(u8),
    Drop,
    Duplicate,
}

/// Injection state of one way: its tally and whether the frame being
/// passed has been hit.
#[derive(Clone, Copy, Debug, Default)]
struct Way {
    tally: FaultTally,
    frame_hit: bool,
}

impl Way {
    /// Decides the fate of `byte`, then notes the frame boundary.
    fn fault<R: RngCore>(&mut self, rng: &mut R, one_in: u32, byte: u8) -> Option<Fault> {
        self.tally.bytes = self.tally.bytes.saturating_add(1);
        let hit = one_in > 0 && rng.next_u32().is_multiple_of(one_in);
        let fault = hit.then(|| match rng.next_u32().checked_rem(3) {
            Some(0) => Fault::Flip(1u8.rotate_left(rng.next_u32())),
            Some(1) => Fault::Drop,
            _ => Fault::Duplicate,
        });
        if let Some(f) = fault {
            self.tally.count(f);
            self.frame_hit = true;
        }
        if byte == 0 {
            if self.frame_hit {
                self.tally.frames_hit = self.tally.frames_hit.saturating_add(1);
            }
            self.frame_hit = false;
        }
        fault
    }
}

/// A [`Transport`] that injects faults into the bytes `inner` carries:
/// each byte, either way, is hit with probability `1 / one_in` (0: never)
/// by one of a flipped bit (uniform over the 8), a drop or a duplicate
/// (one in three each), drawn from `rng`.
///
/// Written bytes are passed to `inner` one write per call, as the session
/// wrote them, so a frame stays one write; read bytes are altered in place.
#[derive(Debug)]
pub struct FaultInjector<T, R> {
    inner: T,
    rng: R,
    one_in: u32,
    to_device: Way,
    from_device: Way,
    /// A byte duplicated at the end of a read, delivered first by the next.
    pending: Option<u8>,
}

impl<T: Transport, R: RngCore> FaultInjector<T, R> {
    /// Injects into `inner` at 1 in `one_in` bytes.
    pub fn new(inner: T, rng: R, one_in: u32) -> Self {
        Self {
            inner,
            rng,
            one_in,
            to_device: Way::default(),
            from_device: Way::default(),
            pending: None,
        }
    }

    /// What was injected into the bytes written (host to device).
    pub fn to_device(&self) -> &FaultTally {
        &self.to_device.tally
    }

    /// What was injected into the bytes read (device to host).
    pub fn from_device(&self) -> &FaultTally {
        &self.from_device.tally
    }

    /// The transport injected into.
    pub fn inner(&self) -> &T {
        &self.inner
    }

    /// The transport injected into, mutably.
    pub fn inner_mut(&mut self) -> &mut T {
        &mut self.inner
    }
}

/// Longest write after injection: every byte of a frame duplicated.
const WRITE_BUF: usize = 2 * crate::frame::MAX_WIRE_LEN + 2;

impl<T: Transport, R: RngCore> Transport for FaultInjector<T, R> {
    type Error = T::Error;

    fn write_all(&mut self, bytes: &[u8]) -> Result<(), Self::Error> {
        let mut out = [0u8; WRITE_BUF];
        for chunk in bytes.chunks(WRITE_BUF / 2) {
            let mut n: usize = 0;
            {
                let mut put = |b: u8| {
                    if let Some(slot) = out.get_mut(n) {
                        *slot = b;
                        n = n.saturating_add(1);
                    }
                };
                for &b in chunk {
                    let fault = self.to_device.fault(&mut self.rng, self.one_in, b);
                    apply(fault, b, &mut put);
                }
            }
            self.inner.write_all(out.get(..n).unwrap_or(&[]))?;
        }
        Ok(())
    }

    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        let mut n: usize = 0;
        if let Some(b) = self.pending.take() {
            match buf.first_mut() {
                Some(slot) => *slot = b,
                None => return Ok(0),
            }
            n = 1;
        }
        // Leave room for duplicates: read at most half of what is left.
        let mut raw = [0u8; 128];
        let want = (buf.len().saturating_sub(n) / 2).min(raw.len());
        if want == 0 {
            return Ok(n);
        }
        let got = self.inner.read(raw.get_mut(..want).unwrap_or(&mut []))?;
        let pending = &mut self.pending;
        let mut put = |b: u8| {
            if let Some(slot) = buf.get_mut(n) {
                *slot = b;
                n = n.saturating_add(1);
            } else {
                *pending = Some(b);
            }
        };
        for &b in raw.get(..got).unwrap_or(&[]) {
            let fault = self.from_device.fault(&mut self.rng, self.one_in, b);
            apply(fault, b, &mut put);
        }
        Ok(n)
    }
}

/// Passes `b` to `put` as `fault` says: altered, not at all, or twice.
fn apply(fault: Option<Fault>, b: u8, put: &mut impl FnMut(u8)) {
    match fault {
        None => put(b),
        Some(Fault::Flip(mask)) => put(b ^ mask),
        Some(Fault::Drop) => {}
        Some(Fault::Duplicate) => {
            put(b);
            put(b);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{EvaluatorApp, HostSession, LinkConfig, Loopback, SessionPolicy};
    use rand_core::SeedableRng as _;
    use rttf_core::Config;

    /// A fixed-rate rng for the tests: the crate's own is the caller's.
    fn rng(seed: u64) -> rand_xoshiro::Xoshiro256PlusPlus {
        rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed)
    }

    #[test]
    fn never_at_zero_and_tallies_add_up() {
        let mut t = FaultInjector::new(Loopback::new(EvaluatorApp::<1>::new()), rng(1), 0);
        t.write_all(&[1, 2, 3, 0]).unwrap();
        assert_eq!(t.to_device().bytes, 4);
        assert_eq!(t.to_device().faults(), 0);
        let mut t = FaultInjector::new(Loopback::new(EvaluatorApp::<1>::new()), rng(2), 1);
        let bytes = [7u8; 300];
        t.write_all(&bytes).unwrap();
        let d = t.to_device();
        assert_eq!((d.bytes, d.faults()), (300, 300));
        assert!(d.flips > 50 && d.drops > 50 && d.duplicates > 50, "{d:?}");
    }

    /// A lossy loopback session: every status the host accepts carries the
    /// digest of exactly the samples it sent, and faults were counted.
    #[test]
    fn session_survives_faults_with_exact_samples() {
        let inj = FaultInjector::new(Loopback::new(EvaluatorApp::<1>::new()), rng(3), 200);
        let mut session = HostSession::new(
            inj,
            SessionPolicy {
                idle_polls: 2,
                retries: 50,
            },
            9,
        );
        let config = LinkConfig::from_config(&Config::<1>::new(1.0e-4)).unwrap();
        session.configure(&config).unwrap();
        let mut want = crate::SampleDigest::new();
        for k in 0..400u32 {
            let block: Vec<f32> = (0..16).map(|i| -((k * 16 + i) as f32) * 1e-3).collect();
            let s = session.samples(k * 16, &block).unwrap();
            want.push_block(k * 16, &block);
            assert_eq!(s.sample_digest, want.value(), "block {k}");
            assert_eq!(s.next_sample, (k + 1) * 16);
        }
        let t = session.transport();
        let dev = t.inner().link().stats();
        assert!(t.to_device().frames_hit > 5, "{:?}", t.to_device());
        assert!(t.from_device().frames_hit > 5, "{:?}", t.from_device());
        assert!(dev.corrupt() > 0 && dev.duplicates > 0, "{dev:?}");
        assert!(session.stats().link.corrupt() > 0);
    }
}
